/* r2i2 membrane — cohesive seals: the two sheets of a heater-seal triangle keep their
 * own elements, and each top/bottom node pair of such triangles is joined by a spring
 * with the seal's bilinear, irreversible, viscously regularised cohesive law
 * (src/law/bond.c, r2i2_bond_cohesive). Theory and the gas-entry rule:
 * docs/membrane.md, "Cohesive seals". */
#ifndef R2I2_PHYSICS_MEMBRANE_COHESIVE_H
#define R2I2_PHYSICS_MEMBRANE_COHESIVE_H

#include "law/bond.h"

/* damage within this of 1 counts as fully damaged (the viscous law approaches 1 only
 * asymptotically; the residual traction 1e-6 K delta is negligible) */
#define R2I2_COH_SNAP 1e-6

typedef struct {
  int n;                  /* node pairs */
  int *node;              /* planar node of each pair */
  int *dt, *db;           /* top and bottom dof */
  double *area;           /* tributary area: 1/3 of its cohesive triangles, m^2 */
  double *K;              /* law penalty, Pa/m (node spring = K area) */
  double *gc, *smax;      /* J/m^2, Pa at the node's current temperature */
  r2i2_bond_point *pt;    /* damage and largest opening (the per-step state) */
  double *u;              /* elastic energy of the pair, J (from the last force pass) */
  int *pair_of;           /* planar node -> pair (-1: none) */
  /* cohesive triangles: planar id, top and bottom element, open (pressure on) */
  int nt;
  int *tri, *etop, *ebot;
  unsigned char *open;
} r2i2_coh;

void r2i2_coh_free(r2i2_coh *c);

/* Traction of one pair with its stored damage on the opening Delta = x_top - x_bot:
 * the effective opening is sqrt(Dx^2 + Dy^2 + <Dz>^2) (the seal lies nearly flat: z is
 * its normal); opening and shear carry (1 - d) K, closing (Dz < 0) the undamaged K
 * (contact). Writes the force on the top node (the bottom gets the opposite) and
 * returns the elastic energy, both times the tributary area. */
double r2i2_coh_pair_force(const r2i2_coh *c, int q, const double delta[3], double f_top[3]);

/* The effective opening of a pair (m). */
double r2i2_coh_opening(const double delta[3]);

/* Advance the damage of every pair from the openings at the current positions over
 * the step dt (viscosity eta, s). Returns the energy dissipated in the step,
 * sum 1/2 K delta^2 (d_new - d_old) area (the exact dissipation of the damage model
 * for a change of d at fixed opening), and sets *grew when any damage grew by more than
 * 1e-9 (the relaxation is not at rest while the damage still moves). */
double r2i2_coh_update(r2i2_coh *c, const double *x, const double *y, const double *z, double dt, double eta,
                       int *grew);

/* The gas-entry rule: a closed cohesive triangle opens (takes pressure) when every one
 * of its unfused nodes is fully damaged. Marks them in open[] and returns how many
 * opened now; their ids are written to newly (nt entries at most). */
int r2i2_coh_open(r2i2_coh *c, const int *tri, int *newly);

#endif
