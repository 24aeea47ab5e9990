/* r2i2 electrothermal — P1 geometry and the current in each heater:
 * -div(sigma grad phi) = 0 on the heater's triangles, phi = 1 on positive and 0 on
 * negative electrode nodes, natural (no current) elsewhere; solved at unit voltage
 * with the SPD solver, then scaled to the drive. The potential has the heat's order:
 * P1, or P2 on the heat's vertex and edge dofs (solver.electrothermal.order 2). */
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
static int heater_pattern(et_heater *H)
{
  int pe = H->npe, pe2 = pe * pe;
  int *pairs = malloc(2 * (size_t)pe2 * (size_t)H->ne * sizeof *pairs);
  int *colptr = calloc((size_t)H->nfree + 1, sizeof *colptr);
  int np = 0, rc = 0;
  R2I2_CHECK_GOTO(rc, done, pairs && colptr, R2I2_MEMORY, "cannot allocate the current matrix pattern");
  for (int e = 0; e < H->ne; ++e) {
    const int *v = &H->edof[pe * e];
    for (int i = 0; i < pe; ++i)
      for (int j = 0; j < pe; ++j) {
        int di = H->dof[v[i]], dj = H->dof[v[j]];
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
    const int *v = &H->edof[pe * e];
    for (int i = 0; i < pe; ++i)
      for (int j = 0; j < pe; ++j) {
        int di = H->dof[v[i]], dj = H->dof[v[j]], at = -1;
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
        H->emap[pe2 * e + pe * i + j] = at;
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
  H->rs0 = r2i2_material_value(card, R2I2_HEATER_SHEET_RESISTANCE);
  H->tcr = r2i2_material_value(card, R2I2_HEATER_TCR);
  H->t_ref = r2i2_material_value(card, R2I2_HEATER_REFERENCE_TEMPERATURE);
  /* the potential has the heat's elements: P2 on the heat's P2 dofs */
  H->npe = et->npe;
  H->nq = et->npe == 6 ? 6 : 1;
  int pe = H->npe;
  H->local = malloc((size_t)et->nd * sizeof *H->local);
  R2I2_CHECK(H->local, R2I2_MEMORY, "cannot allocate heater '%s'", lh->name);
  for (int i = 0; i < et->nd; ++i)
    H->local[i] = -1;
  for (int t = 0; t < m->ntri; ++t)
    if (in_heater(m, t, h)) {
      H->ne++;
      for (int k = 0; k < pe; ++k)
        if (H->local[et->tdof[pe * t + k]] < 0)
          H->local[et->tdof[pe * t + k]] = H->nn++;
    }
  R2I2_CHECK(H->ne > 0, R2I2_GEOMETRY, "heater '%s' has no triangles in the mesh", lh->name);
  size_t nn = (size_t)H->nn, ne = (size_t)H->ne, npe = (size_t)pe;
  H->node = malloc(nn * sizeof *H->node);
  H->elem = malloc(ne * sizeof *H->elem);
  H->edof = malloc(npe * ne * sizeof *H->edof);
  H->dof = malloc(nn * sizeof *H->dof);
  H->bc = calloc(nn, sizeof *H->bc);
  H->positive = calloc(nn, sizeof *H->positive);
  H->emap = malloc(npe * npe * ne * sizeof *H->emap);
  H->rhs = calloc(nn, sizeof *H->rhs);
  H->x = calloc(nn, sizeof *H->x);
  H->phi = calloc(nn, sizeof *H->phi);
  H->sigma = malloc((size_t)H->nq * ne * sizeof *H->sigma);
  H->q_unit = calloc(ne, sizeof *H->q_unit);
  H->pw = pe == 6 ? calloc(6 * ne, sizeof *H->pw) : NULL;
  int *on = calloc(nn, sizeof *on); /* P2: 1 + the electrode of a vertex dof, 0 none */
  R2I2_CHECK(H->node && H->elem && H->edof && H->dof && H->bc && H->positive && H->emap && H->rhs && H->x &&
                 H->phi && H->sigma && H->q_unit && (pe == 3 || H->pw) && on,
             R2I2_MEMORY, "cannot allocate heater '%s' (%d nodes)", lh->name, H->nn);
  for (int i = 0; i < et->nd; ++i)
    if (H->local[i] >= 0)
      H->node[H->local[i]] = i;
  for (int t = 0, e = 0; t < m->ntri; ++t)
    if (in_heater(m, t, h)) {
      for (int k = 0; k < pe; ++k)
        H->edof[npe * (size_t)e + (size_t)k] = H->local[et->tdof[pe * t + k]];
      H->elem[e++] = t;
    }
  for (size_t i = 0; i < nn; ++i)
    H->dof[i] = 0;
  /* electrode nodes: the mesh numbers electrodes heater by heater in layout order */
  int first = 0, npos = 0, nneg = 0, rc = 0;
  for (int k = 0; k < h; ++k)
    first += et->c->layout.heaters[k].nelectrodes;
  for (int k = 0; k < lh->nelectrodes; ++k) {
    int e = first + k, term = lh->electrodes[k].terminal;
    R2I2_CHECK_GOTO(rc, done, e < m->nelec && m->elec_heater[e] == h, R2I2_INTERNAL,
                    "electrode %d of heater '%s' is not in the mesh's electrode list", k, lh->name);
    if (term == 0)
      continue;
    for (int p = m->elec_ptr[e]; p < m->elec_ptr[e + 1]; ++p) {
      int loc = H->local[m->elec_nodes[p]];
      R2I2_CHECK_GOTO(rc, done, loc >= 0, R2I2_GEOMETRY, "electrode '%s' of heater '%s' has a node off the heater",
                      lh->electrodes[k].name, lh->name);
      R2I2_CHECK_GOTO(rc, done, H->dof[loc] == 0 || H->bc[loc] == (term > 0 ? 1.0 : 0.0), R2I2_GEOMETRY,
                      "electrodes of opposite terminals of heater '%s' share a node at (%.3f, %.3f) mm", lh->name,
                      1e3 * m->xy[2 * m->elec_nodes[p]], 1e3 * m->xy[2 * m->elec_nodes[p] + 1]);
      H->dof[loc] = -1;
      H->bc[loc] = term > 0 ? 1.0 : 0.0;
      H->positive[loc] = term > 0;
      on[loc] = 1 + e;
      npos += term > 0;
      nneg += term < 0;
    }
  }
  /* P2: the middle of an edge whose two ends are on one electrode is on it too (the
   * electrode segments are embedded, so such an edge lies along the segment) */
  for (int e = 0; pe == 6 && e < H->ne; ++e)
    for (int k = 0; k < 3; ++k) {
      int a = H->edof[6 * e + k], b = H->edof[6 * e + (k + 1) % 3], mid = H->edof[6 * e + 3 + k];
      if (on[a] && on[a] == on[b]) {
        H->dof[mid] = -1;
        H->bc[mid] = H->bc[a];
        H->positive[mid] = H->positive[a];
      }
    }
  R2I2_CHECK_GOTO(rc, done, npos > 0 && nneg > 0, R2I2_GEOMETRY,
                  "heater '%s' needs mesh nodes on a positive and a negative electrode (found %d and %d)", lh->name,
                  npos, nneg);
  for (size_t i = 0; i < nn; ++i)
    H->dof[i] = H->dof[i] < 0 ? -1 : H->nfree++;
  R2I2_CHECK_GOTO(rc, done, H->nfree > 0, R2I2_GEOMETRY, "heater '%s' is all electrode", lh->name);
  R2I2_CALL_GOTO(rc, done, heater_pattern(H));
  et_heater_sigma(H, NULL, NULL);
  R2I2_CALL_GOTO(rc, done, et_heater_solve(et, h));
  H->r_squares = H->r_unit / H->rs0;
done:
  free(on);
  return rc;
}

void et_heater_free(et_heater *H)
{
  r2i2_la_spd_destroy(&H->spd);
  free(H->node);
  free(H->local);
  free(H->edof);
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

void et_heater_sigma_p2(et_heater *H, const r2i2_et *et, const double *y)
{
  double L[6][3], W[6];
  et_p2_rule(L, W);
  for (int e = 0; e < H->ne; ++e) {
    const int *d = &et->tdof[6 * H->elem[e]];
    for (int q = 0; q < 6; ++q) {
      const double *l = L[q];
      double T = 0;
      for (int k = 0; k < 3; ++k)
        T += l[k] * (2 * l[k] - 1) * y[d[k]] + 4 * l[k] * l[(k + 1) % 3] * y[d[3 + k]];
      H->sigma[6 * e + q] = sheet_conductance(H, T);
    }
  }
}

void et_heater_sigma(et_heater *H, const double *tel, double *max_change)
{
  double worst = 0;
  for (int e = 0; e < H->ne; ++e) {
    double s = sheet_conductance(H, tel ? tel[H->elem[e]] : H->t_ref);
    for (int q = 0; q < H->nq; ++q) {
      double *sq = &H->sigma[H->nq * e + q];
      if (max_change) {
        double d = fabs(s / *sq - 1.0);
        worst = d > worst ? d : worst;
      } else {
        *sq = s;
      }
    }
  }
  if (max_change)
    *max_change = worst;
}

/* The element's conductance matrix at the conductances of the last et_heater_sigma*:
 * P1 sigma A grad phi_i . grad phi_j; P2 the same integrand by the 6-point rule (exact
 * for constant sigma; with sigma(T) it integrates sigma at the points). */
static void element_stiffness(const et_heater *H, const et_geometry *g, int e, double *k)
{
  int t = H->elem[e];
  const double *bx = &g->gx[3 * t], *by = &g->gy[3 * t];
  if (H->npe == 3) {
    double sa = H->sigma[e] * g->area[t];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        k[3 * i + j] = sa * (bx[i] * bx[j] + by[i] * by[j]);
    return;
  }
  double L[6][3], W[6];
  et_p2_rule(L, W);
  memset(k, 0, 36 * sizeof *k);
  for (int q = 0; q < 6; ++q) {
    double phi[6], dx[6], dy[6], w = W[q] * g->area[t] * H->sigma[6 * e + q];
    et_p2_shape(L[q], bx, by, phi, dx, dy);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j)
        k[6 * i + j] += w * (dx[i] * dx[j] + dy[i] * dy[j]);
  }
}

/* The element's Joule heat at unit voltage from the solved potential: q_unit (its mean
 * per area) and, P2, pw_a = int q phi_a / q_unit with q = sigma |grad phi|^2 at the
 * quadrature points (a degree-4 polynomial with constant sigma: exact). */
static void element_joule(et_heater *H, const et_geometry *g, int e)
{
  int t = H->elem[e];
  const double *bx = &g->gx[3 * t], *by = &g->gy[3 * t];
  const int *v = &H->edof[H->npe * e];
  if (H->npe == 3) {
    double ex = 0, ey = 0;
    for (int i = 0; i < 3; ++i) {
      ex += H->phi[v[i]] * bx[i];
      ey += H->phi[v[i]] * by[i];
    }
    H->q_unit[e] = H->sigma[e] * (ex * ex + ey * ey);
    return;
  }
  double L[6][3], W[6], acc[6] = {0}, total = 0, area = g->area[t];
  et_p2_rule(L, W);
  for (int q = 0; q < 6; ++q) {
    double phi[6], dx[6], dy[6], ex = 0, ey = 0;
    et_p2_shape(L[q], bx, by, phi, dx, dy);
    for (int a = 0; a < 6; ++a) {
      ex += H->phi[v[a]] * dx[a];
      ey += H->phi[v[a]] * dy[a];
    }
    double wq = W[q] * area * H->sigma[6 * e + q] * (ex * ex + ey * ey);
    total += wq;
    for (int a = 0; a < 6; ++a)
      acc[a] += wq * phi[a];
  }
  H->q_unit[e] = total / area;
  for (int a = 0; a < 6; ++a) /* no heat (a triangle at one potential): the weights of a constant */
    H->pw[6 * e + a] = total > 0 ? acc[a] / H->q_unit[e] : (a < 3 ? 0.0 : area / 3.0);
}

int et_heater_solve(r2i2_et *et, int h)
{
  et_heater *H = &et->heaters[h];
  const et_geometry *g = &et->g;
  int pe = H->npe, pe2 = pe * pe;
  double k[36];
  double *val = r2i2_la_spd_values(H->spd);
  memset(val, 0, (size_t)H->nnz * sizeof *val);
  memset(H->rhs, 0, (size_t)H->nfree * sizeof *H->rhs);
  for (int e = 0; e < H->ne; ++e) {
    const int *v = &H->edof[pe * e];
    element_stiffness(H, g, e, k);
    for (int i = 0; i < pe; ++i) {
      int di = H->dof[v[i]];
      if (di < 0)
        continue;
      for (int j = 0; j < pe; ++j) {
        if (H->dof[v[j]] < 0)
          H->rhs[di] -= k[pe * i + j] * H->bc[v[j]];
        else if (H->emap[pe2 * e + pe * i + j] >= 0)
          val[H->emap[pe2 * e + pe * i + j]] += k[pe * i + j];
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
    const int *v = &H->edof[pe * e];
    element_joule(H, g, e);
    joule += H->q_unit[e] * g->area[H->elem[e]];
    element_stiffness(H, g, e, k);
    for (int i = 0; i < pe; ++i)
      if (H->positive[v[i]])
        for (int j = 0; j < pe; ++j)
          current += k[pe * i + j] * H->phi[v[j]];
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
