/* r2i2 membrane — nested iteration for the quasi-static solver (newton.h): the shape of
 * a model on one mesh carried to a model of the same layout on another, so that the load
 * path is followed where a factorisation is cheap and the case mesh sees Newton at the
 * stage pressure only (docs/membrane.md, "Nested iteration"). */
#include <math.h>

#include "core/error.h"
#include "mesh/locate.h"
#include "physics/membrane/mem_private.h"
#include "physics/membrane/newton.h"

int r2i2_mem_take_shape(r2i2_mem *to, const r2i2_mem *from, const r2i2_mesh *from_mesh)
{
  R2I2_CHECK(from->nn == from_mesh->nnodes, R2I2_INTERNAL, "the coarse model (%d nodes) is not on its mesh (%d nodes)",
             from->nn, from_mesh->nnodes);
  r2i2_locator *loc = NULL;
  R2I2_CALL(r2i2_locator_create(from_mesh, &loc));
  for (int i = 0; i < to->nn; ++i) {
    double w[3], px = to->p.xy[2 * i], py = to->p.xy[2 * i + 1];
    int t = r2i2_locator_find(loc, px, py, w);
    if (t < 0) /* just outside a curved outline meshed coarser */
      t = r2i2_locator_nearest(loc, px, py, w);
    const int *v = &from_mesh->tri[3 * t];
    double s[2][3] = {{0, 0, 0}, {0, 0, 0}}; /* the top and the bottom sheet there */
    for (int k = 0; k < 3; ++k) {
      int a = from->top[v[k]], b = from->bot[v[k]];
      s[0][0] += w[k] * from->x[a];
      s[0][1] += w[k] * from->y[a];
      s[0][2] += w[k] * from->z[a];
      s[1][0] += w[k] * from->x[b];
      s[1][1] += w[k] * from->y[b];
      s[1][2] += w[k] * from->z[b];
    }
    int a = to->top[i], b = to->bot[i];
    if (to->p.clamped && to->p.clamped[i]) { /* held at rest */
      s[0][0] = px;
      s[0][1] = py;
      s[0][2] = 0.0;
    } else if (a == b) { /* fused here: the mean of the two sheets */
      s[0][0] = 0.5 * (s[0][0] + s[1][0]);
      s[0][1] = 0.5 * (s[0][1] + s[1][1]);
      s[0][2] = 0.5 * (s[0][2] + s[1][2]);
    }
    to->x[a] = s[0][0];
    to->y[a] = s[0][1];
    to->z[a] = s[0][2];
    if (b != a) {
      to->x[b] = s[1][0];
      to->y[b] = s[1][1];
      to->z[b] = s[1][2];
    }
  }
  r2i2_locator_destroy(&loc);
  for (int d = 0; d < to->ndof; ++d)
    to->vx[d] = to->vy[d] = to->vz[d] = 0.0;
  to->ke = 0.0;
  to->contact = 0;
  to->work = from->work;
  to->diss = from->diss;
  to->pres = from->pres;
  r2i2_mem_refresh(to, from->pres);
  return 0;
}

int r2i2_mem_at_rest_flat(const r2i2_mem *m) { return m->pres == 0.0 && m->step_count == 0 && m->work == 0.0; }

int r2i2_mem_inflated(const r2i2_mem *m) { return m->pres > 0.0; }

double r2i2_mem_held_pressure(const r2i2_mem *m) { return m->pres; }

int r2i2_mem_take_state(r2i2_mem *to, const r2i2_mem *from, const r2i2_mesh *from_mesh, double zip_gap,
                        double *gap)
{
  R2I2_CHECK(to->nn == from->nn, R2I2_INTERNAL, "a state taken across a seal change needs one mesh (%d and %d nodes)",
             to->nn, from->nn);
  /* the widest gap between from's two sheets at a node that to fuses */
  *gap = 0.0;
  for (int i = 0; i < to->nn; ++i) {
    int a = from->top[i], b = from->bot[i];
    if (to->top[i] != to->bot[i])
      continue;
    double dx = from->x[a] - from->x[b], dy = from->y[a] - from->y[b], dz = from->z[a] - from->z[b];
    *gap = fmax(*gap, sqrt(dx * dx + dy * dy + dz * dz));
  }
  if (*gap > zip_gap)
    return 0;
  double held = from->u_m + from->u_b + from->u_c + from->u_coh + from->ke + from->d_coh;
  R2I2_CALL(r2i2_mem_take_shape(to, from, from_mesh));
  to->d_coh = 0.0; /* to's cohesive pairs start undamaged */
  to->diss += held - (to->u_m + to->u_b + to->u_c + to->u_coh + to->ke);
  return 1;
}
