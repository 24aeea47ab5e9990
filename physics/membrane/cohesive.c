/* r2i2 membrane — cohesive seal pairs (see cohesive.h and docs/membrane.md). */
#include "physics/membrane/cohesive.h"

#include <math.h>
#include <stdlib.h>

void r2i2_coh_free(r2i2_coh *c)
{
  void *arr[] = {c->node, c->dt, c->db, c->area, c->K, c->gc, c->smax, c->pt, c->u, c->pair_of,
                 c->tri, c->etop, c->ebot, c->open};
  for (size_t i = 0; i < sizeof arr / sizeof arr[0]; ++i)
    free(arr[i]);
  *c = (r2i2_coh){0};
}

double r2i2_coh_opening(const double d[3])
{
  double dn = d[2] > 0 ? d[2] : 0.0;
  return sqrt(d[0] * d[0] + d[1] * d[1] + dn * dn);
}

double r2i2_coh_pair_force(const r2i2_coh *c, int q, const double d[3], double f[3])
{
  double kA = c->K[q] * c->area[q], ks = (1.0 - c->pt[q].damage) * kA;
  double kz = d[2] > 0 ? ks : kA; /* closing: contact, undamaged */
  f[0] = -ks * d[0];
  f[1] = -ks * d[1];
  f[2] = -kz * d[2];
  return 0.5 * (ks * (d[0] * d[0] + d[1] * d[1]) + kz * d[2] * d[2]);
}

double r2i2_coh_update(r2i2_coh *c, const double *x, const double *y, const double *z, double dt, double eta,
                       int *grew)
{
  double diss = 0;
  *grew = 0;
  for (int q = 0; q < c->n; ++q) {
    int t = c->dt[q], b = c->db[q];
    double d[3] = {x[t] - x[b], y[t] - y[b], z[t] - z[b]};
    double de = r2i2_coh_opening(d);
    r2i2_bond_point *s = &c->pt[q];
    if (s->damage >= 1.0)
      continue;
    double d0 = s->damage;
    r2i2_bond_cohesive(s, de, c->K[q], c->smax[q], c->gc[q], eta, dt);
    if (s->damage > 1.0 - R2I2_COH_SNAP)
      s->damage = 1.0; /* the viscous approach to 1 is asymptotic: snap the last 1e-6 */
    if (s->damage > d0) {
      diss += 0.5 * c->K[q] * c->area[q] * de * de * (s->damage - d0);
      if (s->damage - d0 > 1e-9)
        *grew = 1;
    }
  }
  return diss;
}

int r2i2_coh_open(r2i2_coh *c, const int *tri, int *newly)
{
  int k = 0;
  for (int j = 0; j < c->nt; ++j) {
    if (c->open[j])
      continue;
    const int *v = &tri[3 * c->tri[j]];
    int any = 0, all = 1;
    for (int a = 0; a < 3; ++a) {
      int q = c->pair_of[v[a]];
      if (q < 0)
        continue; /* a fused node (the perimeter seam): the crack stops there */
      any = 1;
      all = all && c->pt[q].damage >= 1.0;
    }
    if (any && all) {
      c->open[j] = 1;
      newly[k++] = j;
    }
  }
  return k;
}
