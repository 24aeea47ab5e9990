/* r2i2 membrane — shape measures of an inflated actuator, from the mid-surface (the
 * mean of the top and bottom sheet positions of each planar node). */
#ifndef R2I2_PHYSICS_MEMBRANE_MEASURES_H
#define R2I2_PHYSICS_MEMBRANE_MEASURES_H

/* A measure's status when the shape does not allow it (a status, not an error: errors,
 * such as R2I2_MEMORY, are negative) */
enum { R2I2_MEM_NOT_MEASURABLE = 1 };

typedef struct {
  double included;     /* angle between the two end arms, deg: 180 when straight */
  double deflection;   /* 180 - included, deg: 0 when straight */
  double twist;        /* angle between the transverse directions of the two arms, deg */
  double twist_signed; /* the same with its sense: > 0 right-handed about the axis from the
                        * left end (smallest planar x) to the right end, deg */
  int nleft, nright;   /* centreline nodes fitted in each arm */
} r2i2_bend_measure;

/* A long actuator along x: the arms are the reference bands x in [x0 + 0.06 L, x0 + 0.30 L]
 * and its mirror; the centreline is |y - yc| <= 0.15 W. Lines are fitted by principal
 * components to the mid-surface points; directions point from the middle outward.
 * Returns 0, R2I2_MEM_NOT_MEASURABLE when an arm has fewer than 3 centreline nodes, or
 * R2I2_MEMORY. */
int r2i2_mem_bend_measure(int nnodes, const double *xy, const double *mid, r2i2_bend_measure *b);

/* The arm-axis bend measure (an additional, wrinkle-robust definition of the same
 * angle; docs/membrane.md, "Mesh convergence with load continuation"). Each arm's direction is the
 * area-weighted least-squares slope of the mid-surface position with respect to the
 * reference axial coordinate over the whole width of the same bands as above,
 *   a = sum_i w_i (X_i - Xbar) (m_i - mbar) / |...|,
 * w_i = a third of the reference area of each triangle at node i: the mean axial tangent
 * of the arm. No centreline strip, no principal-axis choice; waves across the width
 * average out. arm_turn[s] = angle between the slopes of the outer (0.06-0.18 L) and
 * inner (0.18-0.30 L) halves of arm s (0 for straight arms). */
typedef struct {
  double included;    /* deg: 180 when straight */
  double deflection;  /* 180 - included */
  double arm_turn[2]; /* deg: left and right arm, outer half against inner half */
} r2i2_bend_axis;

/* xy: nnodes reference points; tri: 3*ntri node indices; mid: 3*nnodes mid-surface points.
 * Returns 0, R2I2_MEM_NOT_MEASURABLE when a band (or half band) holds no area or no axial
 * extent, or R2I2_MEMORY. */
int r2i2_mem_bend_axis(int nnodes, const double *xy, int ntri, const int *tri, const double *mid, r2i2_bend_axis *b);

/* Dominant unit direction (largest principal axis) of n points p[3*i] (weights none)
 * and the second one; the centroid into c. Used by the bend measure; exposed for tests. */
void r2i2_mem_principal_axes(int n, const double *p, double c[3], double d1[3], double d2[3]);

#endif
