/* r2i2 membrane — shape measures of an inflated actuator, from the mid-surface (the
 * mean of the top and bottom sheet positions of each planar node). */
#ifndef R2I2_PHYSICS_MEMBRANE_MEASURES_H
#define R2I2_PHYSICS_MEMBRANE_MEASURES_H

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
 * Returns 0, or -1 when an arm has fewer than 3 centreline nodes. */
int r2i2_mem_bend_measure(int nnodes, const double *xy, const double *mid, r2i2_bend_measure *b);

/* Dominant unit direction (largest principal axis) of n points p[3*i] (weights none)
 * and the second one; the centroid into c. Used by the bend measure; exposed for tests. */
void r2i2_mem_principal_axes(int n, const double *p, double c[3], double d1[3], double d2[3]);

#endif
