/* r2i2 — the surface objective of `r2i2 inverse`: how far an inflated mid-surface is from
 * a target surface, measured by the angle between their unit normals at sample points of
 * the flat (reference) sheet.
 *
 * Both surfaces are maps of the same reference plane (the flat actuator's outline), so a
 * sample point (X, Y) of the plane names one point on each. The simulated normal there is
 * the barycentric interpolation of the area-weighted node normals of the deformed
 * mid-surface triangulation, normalised; the target normal comes from a previous run's
 * fields.h5 the same way, or from an analytic surface (a cylinder). The misfit is
 *
 *     E = (1/N) sum_i angle(R a_i, b_i)^2      [deg^2]
 *
 * (a_i simulated, b_i target normals), with R the rotation that best aligns the two sets
 * (Wahba's problem, solved by the SVD of sum b_i a_i^T; Markley 1988) so that a floating
 * actuator's rigid rotation costs nothing, or R = I when alignment is off. sqrt(E) is the
 * RMS normal angle. docs/inverse.md, "The surface objective". */
#ifndef R2I2_OPT_SURFACE_H
#define R2I2_OPT_SURFACE_H

/* A triangulated surface over a planar reference mesh: node reference positions xy
 * (2 nnodes, m), triangles tri (3 ntri, counter-clockwise in the plane), deformed
 * positions x (3 nnodes, m). */
typedef struct {
  int nnodes, ntri;
  double *xy;
  int *tri;
  double *x;
} r2i2_opt_midsurface;

/* The mid-surface of the last output time of a fields.h5 written by a membrane run (the
 * `shape` output): /mesh/coordinates + /steps/K/node/displacement of the largest K that
 * has a displacement. Errors name the file and what is missing. */
int r2i2_opt_midsurface_read(const char *h5_path, r2i2_opt_midsurface *m);
void r2i2_opt_midsurface_free(r2i2_opt_midsurface *m);

/* Unit normals (3 npts) of m at the reference points pts (2 npts). A point outside the
 * reference mesh is an error naming it and what (a label for the message, e.g. the file). */
int r2i2_opt_midsurface_normals(const r2i2_opt_midsurface *m, int npts, const double *pts, double *normals,
                                const char *what);

/* Normals of the reference plane bent into a cylinder of signed radius r about an axis
 * parallel to y through x = x0: with phi = (X - x0) / r, n = (-sin phi, 0, cos phi) (the
 * centre of curvature on the +z side for r > 0, flat sheet normal +z). */
void r2i2_opt_cylinder_normals(int npts, const double *pts, double r, double x0, double *normals);

/* The misfit E above (deg^2) of normals a against b (both 3 n, unit). align: 1 best
 * rotation, 0 none. R (9, row-major, may be NULL) gets the rotation used. Returns E, or
 * NAN for n < 1. */
double r2i2_opt_normal_misfit(int n, const double *a, const double *b, int align, double R[9]);

/* Cell-centre grid of nx x ny points over the box [lo, hi]: pts (2 nx ny). */
void r2i2_opt_grid_points(int nx, int ny, const double lo[2], const double hi[2], double *pts);

#endif
