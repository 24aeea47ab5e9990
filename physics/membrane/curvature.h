/* r2i2 membrane — discrete Gaussian curvature of a triangulated surface (the mid-surface
 * of the inflated sheets): the angle deficit over the mixed (Voronoi/barycentric) area,
 * Meyer, Desbrun, Schroeder & Barr 2003. docs/membrane.md, "Measures". */
#ifndef R2I2_PHYSICS_MEMBRANE_CURVATURE_H
#define R2I2_PHYSICS_MEMBRANE_CURVATURE_H

typedef struct {
  double min, max;     /* over interior nodes, 1/m^2 */
  double mean_abs;     /* area-weighted mean of |K| over interior nodes, 1/m^2 */
  double integral;     /* sum of the interior angle deficits = integral of K dA, rad */
  double boundary_turn;/* sum over boundary nodes of pi - (angle sum) = the turning of the
                        * boundary polygon (integral of k_g ds), rad */
  double area;         /* mixed area of the interior nodes, m^2 */
  int ninterior;
} r2i2_curvature_stats;

/* K[nnodes] at the nodes of triangles tri (3*ntri) with positions x (3*nnodes):
 * K_i = (2 pi - sum_j theta_j) / A_mixed,i at interior nodes. Boundary nodes (on an edge
 * used by one triangle) get K = 0 and are left out of the statistics; their turning
 * angles pi - sum theta_j go into boundary_turn, so that for a disc-like surface
 * integral + boundary_turn = 2 pi (discrete Gauss-Bonnet, exact). Nodes in no triangle
 * get 0. st may be NULL. Returns 0 or R2I2_MEMORY. */
int r2i2_mem_gaussian_curvature(int nnodes, int ntri, const int *tri, const double *x, double *K,
                                r2i2_curvature_stats *st);

/* bnd[nnodes]: 1 at the nodes on an edge used by one triangle (the boundary nodes
 * above), else 0. Returns 0 or R2I2_MEMORY. */
int r2i2_mem_boundary_nodes(int nnodes, int ntri, const int *tri, unsigned char *bnd);

#endif
