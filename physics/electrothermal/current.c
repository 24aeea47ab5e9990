/* r2i2 electrothermal — P1 geometry and the current in each heater:
 * -div(sigma grad phi) = 0 on the heater's triangles, phi = 1 on positive and 0 on
 * negative electrode nodes, natural (no current) elsewhere; solved at unit voltage
 * with the SPD solver, then scaled to the drive. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "physics/electrothermal/et_private.h"

int et_geometry_build(const r2i2_mesh *m, et_geometry *g)
{
  g->area = malloc((size_t)m->ntri * sizeof *g->area);
  g->gx = malloc(3 * (size_t)m->ntri * sizeof *g->gx);
  g->gy = malloc(3 * (size_t)m->ntri * sizeof *g->gy);
  R2I2_CHECK(g->area && g->gx && g->gy, R2I2_MEMORY, "cannot allocate the geometry of %d triangles", m->ntri);
  for (int t = 0; t < m->ntri; ++t) {
    const int *v = &m->tri[3 * t];
    double x[3], y[3];
    for (int k = 0; k < 3; ++k) {
      x[k] = m->xy[2 * v[k]];
      y[k] = m->xy[2 * v[k] + 1];
    }
    double twice = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
    R2I2_CHECK(twice > 0, R2I2_INTERNAL, "triangle %d is degenerate or clockwise (2A = %g m^2)", t, twice);
    g->area[t] = 0.5 * twice;
    for (int k = 0; k < 3; ++k) {
      int a = (k + 1) % 3, b = (k + 2) % 3;
      g->gx[3 * t + k] = (y[a] - y[b]) / twice;
      g->gy[3 * t + k] = (x[b] - x[a]) / twice;
    }
  }
  return 0;
}

void et_geometry_free(et_geometry *g)
{
  free(g->area);
  free(g->gx);
  free(g->gy);
  memset(g, 0, sizeof *g);
}

static int in_heater(const r2i2_mesh *m, int t, int h)
{
  return m->heater_top[t] == h || m->heater_bottom[t] == h;
}

/* Upper-triangle CSC pattern of the free unknowns and the element map into it. */
static int heater_pattern(et_heater *H, const r2i2_mesh *m)
{
  int *pairs = malloc(2 * 9 * (size_t)H->ne * sizeof *pairs);
  int *colptr = calloc((size_t)H->nfree + 1, sizeof *colptr);
  int np = 0, rc = 0;
  R2I2_CHECK_GOTO(rc, done, pairs && colptr, R2I2_MEMORY, "cannot allocate the current matrix pattern");
  for (int e = 0; e < H->ne; ++e) {
    const int *v = &m->tri[3 * H->elem[e]];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        int di = H->dof[H->local[v[i]]], dj = H->dof[H->local[v[j]]];
        if (di >= 0 && dj >= 0 && di <= dj) {
          pairs[2 * np] = di;
          pairs[2 * np + 1] = dj;
          ++np;
        }
      }
  }
  int nu = et_sort_unique_pairs(pairs, np, 1);
  int *rowind = malloc((size_t)nu * sizeof *rowind);
  R2I2_CHECK_GOTO(rc, done, rowind, R2I2_MEMORY, "cannot allocate the current matrix pattern");
  for (int k = 0; k < nu; ++k) {
    rowind[k] = pairs[2 * k];
    colptr[pairs[2 * k + 1] + 1]++;
  }
  for (int j = 0; j < H->nfree; ++j)
    colptr[j + 1] += colptr[j];
  for (int e = 0; e < H->ne; ++e) {
    const int *v = &m->tri[3 * H->elem[e]];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        int di = H->dof[H->local[v[i]]], dj = H->dof[H->local[v[j]]], at = -1;
        if (di >= 0 && dj >= 0 && di <= dj) {
          int lo = colptr[dj], hi = colptr[dj + 1] - 1;
          while (lo <= hi) {
            int mid = (lo + hi) / 2;
            if (rowind[mid] == di) {
              at = mid;
              break;
            }
            if (rowind[mid] < di)
              lo = mid + 1;
            else
              hi = mid - 1;
          }
        }
        H->emap[9 * e + 3 * i + j] = at;
      }
  }
  H->nnz = nu;
  rc = r2i2_la_spd_create(H->nfree, colptr, rowind, R2I2_LA_SPD_SIMPLICIAL, &H->spd);
  free(rowind);
done:
  free(pairs);
  free(colptr);
  return rc;
}

int et_heater_build(r2i2_et *et, int h)
{
  const r2i2_mesh *m = et->m;
  const r2i2_heater *lh = &et->c->layout.heaters[h];
  const r2i2_material *card = &et->c->materials[R2I2_CARD_HEATER];
  et_heater *H = &et->heaters[h];
  H->rs0 = r2i2_material_value(card, "sheet_resistance");
  H->tcr = r2i2_material_value(card, "tcr");
  H->t_ref = r2i2_material_value(card, "reference_temperature");
  H->local = malloc((size_t)m->nnodes * sizeof *H->local);
  R2I2_CHECK(H->local, R2I2_MEMORY, "cannot allocate heater '%s'", lh->name);
  for (int i = 0; i < m->nnodes; ++i)
    H->local[i] = -1;
  for (int t = 0; t < m->ntri; ++t)
    if (in_heater(m, t, h)) {
      H->ne++;
      for (int k = 0; k < 3; ++k)
        if (H->local[m->tri[3 * t + k]] < 0)
          H->local[m->tri[3 * t + k]] = H->nn++;
    }
  R2I2_CHECK(H->ne > 0, R2I2_GEOMETRY, "heater '%s' has no triangles in the mesh", lh->name);
  size_t nn = (size_t)H->nn, ne = (size_t)H->ne;
  H->node = malloc(nn * sizeof *H->node);
  H->elem = malloc(ne * sizeof *H->elem);
  H->dof = malloc(nn * sizeof *H->dof);
  H->bc = calloc(nn, sizeof *H->bc);
  H->positive = calloc(nn, sizeof *H->positive);
  H->emap = malloc(9 * ne * sizeof *H->emap);
  H->rhs = calloc(nn, sizeof *H->rhs);
  H->x = calloc(nn, sizeof *H->x);
  H->phi = calloc(nn, sizeof *H->phi);
  H->sigma = malloc(ne * sizeof *H->sigma);
  H->q_unit = calloc(ne, sizeof *H->q_unit);
  R2I2_CHECK(H->node && H->elem && H->dof && H->bc && H->positive && H->emap && H->rhs && H->x && H->phi &&
                 H->sigma && H->q_unit,
             R2I2_MEMORY, "cannot allocate heater '%s' (%d nodes)", lh->name, H->nn);
  for (int i = 0; i < m->nnodes; ++i)
    if (H->local[i] >= 0)
      H->node[H->local[i]] = i;
  for (int t = 0, e = 0; t < m->ntri; ++t)
    if (in_heater(m, t, h))
      H->elem[e++] = t;
  for (size_t i = 0; i < nn; ++i)
    H->dof[i] = 0;
  /* electrode nodes: the mesh numbers electrodes heater by heater in layout order */
  int first = 0, npos = 0, nneg = 0;
  for (int k = 0; k < h; ++k)
    first += et->c->layout.heaters[k].nelectrodes;
  for (int k = 0; k < lh->nelectrodes; ++k) {
    int e = first + k, term = lh->electrodes[k].terminal;
    R2I2_CHECK(e < m->nelec && m->elec_heater[e] == h, R2I2_INTERNAL,
               "electrode %d of heater '%s' is not in the mesh's electrode list", k, lh->name);
    if (term == 0)
      continue;
    for (int p = m->elec_ptr[e]; p < m->elec_ptr[e + 1]; ++p) {
      int loc = H->local[m->elec_nodes[p]];
      R2I2_CHECK(loc >= 0, R2I2_GEOMETRY, "electrode '%s' of heater '%s' has a node off the heater",
                 lh->electrodes[k].name, lh->name);
      R2I2_CHECK(H->dof[loc] == 0 || H->bc[loc] == (term > 0 ? 1.0 : 0.0), R2I2_GEOMETRY,
                 "electrodes of opposite terminals of heater '%s' share a node at (%.3f, %.3f) mm", lh->name,
                 1e3 * m->xy[2 * m->elec_nodes[p]], 1e3 * m->xy[2 * m->elec_nodes[p] + 1]);
      H->dof[loc] = -1;
      H->bc[loc] = term > 0 ? 1.0 : 0.0;
      H->positive[loc] = term > 0;
      npos += term > 0;
      nneg += term < 0;
    }
  }
  R2I2_CHECK(npos > 0 && nneg > 0, R2I2_GEOMETRY,
             "heater '%s' needs mesh nodes on a positive and a negative electrode (found %d and %d)", lh->name, npos,
             nneg);
  for (size_t i = 0; i < nn; ++i)
    H->dof[i] = H->dof[i] < 0 ? -1 : H->nfree++;
  R2I2_CHECK(H->nfree > 0, R2I2_GEOMETRY, "heater '%s' is all electrode", lh->name);
  R2I2_CALL(heater_pattern(H, m));
  et_heater_sigma(H, NULL, NULL);
  R2I2_CALL(et_heater_solve(et, h));
  H->r_squares = H->r_unit / H->rs0;
  return 0;
}

void et_heater_free(et_heater *H)
{
  r2i2_la_spd_destroy(&H->spd);
  free(H->node);
  free(H->local);
  free(H->elem);
  free(H->dof);
  free(H->bc);
  free(H->positive);
  free(H->emap);
  free(H->rhs);
  free(H->x);
  free(H->phi);
  free(H->sigma);
  free(H->q_unit);
  free(H->pw);
  memset(H, 0, sizeof *H);
}

/* sigma = 1 / (R_s0 (1 + alpha (T - T0))), the factor kept positive so that a heater
 * far below T0 does not flip sign (R_s never falls below 1 % of R_s0). */
static inline double sheet_conductance(const et_heater *H, double T)
{
  double f = 1.0 + H->tcr * (T - H->t_ref);
  return 1.0 / (H->rs0 * (f > 0.01 ? f : 0.01));
}

/* P2 heat elements: sigma(T(x)) at the 6 quadrature points of the quadratic field y; the
 * element conductance is their mean (the P1 potential's gradient is constant on the
 * element, so this is the exact conductance of the element at fixed field), and the
 * Joule heat sigma(T(x)) |grad phi|^2 is distributed on the element's dofs by
 * pw_a = int sigma(T) phi_a / sigma_e (sum_a pw_a = A, so sum q A = V I still holds). */
int et_heater_sigma_p2(et_heater *H, const r2i2_et *et, const double *y)
{
  if (!H->pw) {
    H->pw = malloc(6 * (size_t)H->ne * sizeof *H->pw);
    R2I2_CHECK(H->pw, R2I2_MEMORY, "cannot allocate the P2 Joule weights of %d triangles", H->ne);
  }
  double L[6][3], W[6];
  et_p2_rule(L, W);
  for (int e = 0; e < H->ne; ++e) {
    int t = H->elem[e];
    const int *d = &et->tdof[6 * t];
    double area = et->g.area[t], sbar = 0, acc[6] = {0};
    for (int q = 0; q < 6; ++q) {
      double phi[6], T = 0;
      for (int k = 0; k < 3; ++k) {
        phi[k] = L[q][k] * (2 * L[q][k] - 1);
        phi[3 + k] = 4 * L[q][k] * L[q][(k + 1) % 3];
      }
      for (int a = 0; a < 6; ++a)
        T += phi[a] * y[d[a]];
      double sq = sheet_conductance(H, T) * W[q];
      sbar += sq;
      for (int a = 0; a < 6; ++a)
        acc[a] += sq * phi[a];
    }
    H->sigma[e] = sbar;
    for (int a = 0; a < 6; ++a)
      H->pw[6 * e + a] = area * acc[a] / sbar;
  }
  return 0;
}

void et_heater_sigma(et_heater *H, const double *tel, double *max_change)
{
  double worst = 0;
  for (int e = 0; e < H->ne; ++e) {
    double s = sheet_conductance(H, tel ? tel[H->elem[e]] : H->t_ref);
    if (max_change) {
      double d = fabs(s / H->sigma[e] - 1.0);
      worst = d > worst ? d : worst;
    } else {
      H->sigma[e] = s;
    }
  }
  if (max_change)
    *max_change = worst;
}

int et_heater_solve(r2i2_et *et, int h)
{
  et_heater *H = &et->heaters[h];
  const r2i2_mesh *m = et->m;
  const et_geometry *g = &et->g;
  double *val = r2i2_la_spd_values(H->spd);
  memset(val, 0, (size_t)H->nnz * sizeof *val);
  memset(H->rhs, 0, (size_t)H->nfree * sizeof *H->rhs);
  for (int e = 0; e < H->ne; ++e) {
    int t = H->elem[e];
    const int *v = &m->tri[3 * t];
    const double *bx = &g->gx[3 * t], *by = &g->gy[3 * t];
    double sa = H->sigma[e] * g->area[t];
    for (int i = 0; i < 3; ++i) {
      int li = H->local[v[i]], di = H->dof[li];
      if (di < 0)
        continue;
      for (int j = 0; j < 3; ++j) {
        int lj = H->local[v[j]];
        double k = sa * (bx[i] * bx[j] + by[i] * by[j]);
        if (H->dof[lj] < 0)
          H->rhs[di] -= k * H->bc[lj];
        else if (H->emap[9 * e + 3 * i + j] >= 0)
          val[H->emap[9 * e + 3 * i + j]] += k;
      }
    }
  }
  R2I2_CALL(r2i2_la_spd_factor(H->spd, et->c->layout.heaters[h].name));
  R2I2_CALL(r2i2_la_spd_solve(H->spd, H->rhs, H->x));
  for (int i = 0; i < H->nn; ++i)
    H->phi[i] = H->dof[i] < 0 ? H->bc[i] : H->x[H->dof[i]];
  /* current into the positive electrode (the reaction there) and the Joule heat */
  double current = 0, joule = 0;
  for (int e = 0; e < H->ne; ++e) {
    int t = H->elem[e];
    const int *v = &m->tri[3 * t];
    const double *bx = &g->gx[3 * t], *by = &g->gy[3 * t];
    double ex = 0, ey = 0, p[3];
    for (int i = 0; i < 3; ++i) {
      p[i] = H->phi[H->local[v[i]]];
      ex += p[i] * bx[i];
      ey += p[i] * by[i];
    }
    H->q_unit[e] = H->sigma[e] * (ex * ex + ey * ey);
    joule += H->q_unit[e] * g->area[t];
    for (int i = 0; i < 3; ++i)
      if (H->positive[H->local[v[i]]])
        current += H->sigma[e] * g->area[t] * (bx[i] * ex + by[i] * ey);
  }
  R2I2_CHECK(current > 0 && isfinite(current), R2I2_NUMERIC,
             "heater '%s': no current flows between its electrodes (I = %g A at 1 V)", et->c->layout.heaters[h].name,
             current);
  H->r_unit = 1.0 / current;
  H->joule_unit = joule;
  return 0;
}

void et_heater_drive(et_heater *H, const r2i2_drive *d)
{
  double R = H->r_unit, V = 0;
  switch (d->kind) {
  case R2I2_DRIVE_VOLTAGE: V = d->value; break;
  case R2I2_DRIVE_CURRENT: V = d->value * R; break;
  case R2I2_DRIVE_POWER: V = sqrt(d->value * R); break;
  case R2I2_DRIVE_OFF: V = 0; break;
  }
  H->voltage = V;
  H->current = V / R;
  H->power = V * V / R;
}
