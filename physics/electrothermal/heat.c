/* r2i2 electrothermal — heat in the laminate.
 *
 * `sheet`: P1 on every mesh node, lumped (row-sum) heat capacity,
 *   C_i T_i' = S_i - sum_j K_ij T_j - (Gc_i + Ge_i)(T_i - Ta) - Gr_i (T_i^4 - Ta^4),
 * with K the in-plane conductance matrix, S the Joule load, Gc face convection (sum over
 * the exposed faces of A_f h_f, h_f constant or natural: convection.c), Ge edge convection
 * and Gr radiation (sigma_SB eps A). `lumped`: one temperature per heater,
 * C T' = P(T) - Qc(T) - Hr (T - Ta). Four more unknowns integrate the Joule input and the
 * three losses so that the energy balance is checked with the integrator's accuracy. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "physics/electrothermal/et_private.h"

static int cmp_pair(const void *a, const void *b)
{
  const int *p = a, *q = b;
  if (p[0] != q[0])
    return p[0] < q[0] ? -1 : 1;
  return (p[1] > q[1]) - (p[1] < q[1]);
}

/* Outline edges (edges of one triangle only): half their length goes to each end. */
static int outline_edges(r2i2_et *et, int *pairs)
{
  const r2i2_mesh *m = et->m;
  int ne = 3 * m->ntri;
  for (int t = 0; t < m->ntri; ++t)
    for (int k = 0; k < 3; ++k) {
      int a = m->tri[3 * t + k], b = m->tri[3 * t + (k + 1) % 3];
      pairs[2 * (3 * t + k)] = a < b ? a : b;
      pairs[2 * (3 * t + k) + 1] = a < b ? b : a;
    }
  qsort(pairs, (size_t)ne, 2 * sizeof *pairs, cmp_pair); /* repeats kept: they are interior edges */
  for (int k = 0; k < ne;) {
    int r = k + 1;
    while (r < ne && pairs[2 * r] == pairs[2 * k] && pairs[2 * r + 1] == pairs[2 * k + 1])
      ++r;
    if (r - k == 1) {
      int a = pairs[2 * k], b = pairs[2 * k + 1];
      double len = hypot(m->xy[2 * a] - m->xy[2 * b], m->xy[2 * a + 1] - m->xy[2 * b + 1]);
      et->edge_len[a] += 0.5 * len;
      et->edge_len[b] += 0.5 * len;
      et->oe[2 * et->noe] = a;
      et->oe[2 * et->noe + 1] = b;
      et->oelen[et->noe++] = len;
    }
    k = r;
  }
  return 0;
}

static int cmp_triple(const void *a, const void *b)
{
  const int *p = a, *q = b;
  if (p[0] != q[0])
    return p[0] < q[0] ? -1 : 1;
  return (p[1] > q[1]) - (p[1] < q[1]);
}

int et_dofs_build(r2i2_et *et, int order)
{
  const r2i2_mesh *m = et->m;
  size_t nt = (size_t)m->ntri;
  et->order = order;
  et->npe = order == 2 ? 6 : 3;
  et->tdof = malloc((size_t)et->npe * nt * sizeof *et->tdof);
  R2I2_CHECK(et->tdof, R2I2_MEMORY, "cannot allocate the element dofs of %d triangles", m->ntri);
  for (size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k)
      et->tdof[et->npe * t + k] = m->tri[3 * t + k];
  et->nd = m->nnodes;
  if (order != 2)
    return 0;
  /* P2: a dof at the middle of every edge, numbered after the vertices in the order of
   * the sorted (min, max) vertex pairs; local node 3 + k sits on edge (v_k, v_k+1) */
  int *tr = malloc(3 * 3 * nt * sizeof *tr);
  R2I2_CHECK(tr, R2I2_MEMORY, "cannot allocate the edges of %d triangles", m->ntri);
  for (size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      int a = m->tri[3 * t + k], b = m->tri[3 * t + (k + 1) % 3], *e = &tr[3 * (3 * t + k)];
      e[0] = a < b ? a : b;
      e[1] = a < b ? b : a;
      e[2] = (int)(3 * t + (size_t)k);
    }
  qsort(tr, 3 * nt, 3 * sizeof *tr, cmp_triple);
  int ne = 0;
  for (size_t k = 0; k < 3 * nt; ++k)
    ne += k == 0 || tr[3 * k] != tr[3 * (k - 1)] || tr[3 * k + 1] != tr[3 * (k - 1) + 1];
  et->nedge = ne;
  et->edge_v = malloc(2 * (size_t)ne * sizeof *et->edge_v);
  if (!et->edge_v) {
    free(tr);
    R2I2_FAIL(R2I2_MEMORY, "cannot allocate %d edges", ne);
  }
  for (size_t k = 0, id = (size_t)-1; k < 3 * nt; ++k) {
    if (k == 0 || tr[3 * k] != tr[3 * (k - 1)] || tr[3 * k + 1] != tr[3 * (k - 1) + 1]) {
      ++id;
      et->edge_v[2 * id] = tr[3 * k];
      et->edge_v[2 * id + 1] = tr[3 * k + 1];
    }
    int t = tr[3 * k + 2] / 3, kk = tr[3 * k + 2] % 3;
    et->tdof[6 * t + 3 + kk] = m->nnodes + (int)id;
  }
  free(tr);
  et->nd = m->nnodes + ne;
  return 0;
}

/* The midpoint dof of the edge (a, b) (P2). */
static int edge_dof(const r2i2_et *et, int a, int b)
{
  int lo = 0, hi = et->nedge - 1, x = a < b ? a : b, y = a < b ? b : a;
  while (lo < hi) {
    int mid = (lo + hi) / 2;
    const int *e = &et->edge_v[2 * mid];
    if (e[0] < x || (e[0] == x && e[1] < y))
      lo = mid + 1;
    else
      hi = mid;
  }
  return et->nnodes + lo;
}

int et_sheet_build(r2i2_et *et)
{
  const r2i2_mesh *m = et->m;
  size_t n = (size_t)m->nnodes, nt = (size_t)m->ntri, nd = (size_t)et->nd, pe = (size_t)et->npe;
  int *pairs = malloc(2 * (pe * pe > 9 ? pe * pe : 9) * nt * sizeof *pairs);
  et->edge_len = calloc(n, sizeof *et->edge_len);
  et->rowptr = calloc(nd + 1, sizeof *et->rowptr);
  et->diag = malloc(nd * sizeof *et->diag);
  et->kmap = malloc(pe * pe * nt * sizeof *et->kmap);
  et->oe = malloc(2 * 3 * nt * sizeof *et->oe);
  et->oelen = malloc(3 * nt * sizeof *et->oelen);
  int rc = 0;
  R2I2_CHECK_GOTO(rc, done, pairs && et->edge_len && et->rowptr && et->diag && et->kmap && et->oe && et->oelen, R2I2_MEMORY,
                  "cannot allocate the heat model for %d nodes", m->nnodes);
  R2I2_CALL_GOTO(rc, done, outline_edges(et, pairs));
  int np = 0;
  for (size_t t = 0; t < nt; ++t)
    for (size_t i = 0; i < pe; ++i)
      for (size_t j = 0; j < pe; ++j) {
        pairs[2 * np] = et->tdof[pe * t + i];
        pairs[2 * np + 1] = et->tdof[pe * t + j];
        ++np;
      }
  int nu = et_sort_unique_pairs(pairs, np, 0);
  et->colind = malloc((size_t)nu * sizeof *et->colind);
  et->kval = calloc((size_t)nu * (size_t)et->levels, sizeof *et->kval);
  R2I2_CHECK_GOTO(rc, done, et->colind && et->kval, R2I2_MEMORY, "cannot allocate the conductance matrix (%d)", nu);
  for (int k = 0; k < nu; ++k) {
    et->colind[k] = pairs[2 * k + 1];
    et->rowptr[pairs[2 * k] + 1]++;
  }
  for (size_t i = 0; i < nd; ++i)
    et->rowptr[i + 1] += et->rowptr[i];
  for (size_t i = 0; i < nd; ++i)
    for (int k = et->rowptr[i]; k < et->rowptr[i + 1]; ++k)
      if (et->colind[k] == (int)i)
        et->diag[i] = k;
  for (size_t t = 0; t < nt; ++t)
    for (size_t i = 0; i < pe; ++i)
      for (size_t j = 0; j < pe; ++j) {
        int r = et->tdof[pe * t + i], col = et->tdof[pe * t + j], lo = et->rowptr[r], hi = et->rowptr[r + 1] - 1;
        while (lo < hi) {
          int mid = (lo + hi) / 2;
          if (et->colind[mid] < col)
            lo = mid + 1;
          else
            hi = mid;
        }
        et->kmap[pe * pe * t + pe * i + j] = lo;
      }
  if (et->fidelity == R2I2_FIDELITY_SHEET) {
    et->mval = calloc((size_t)nu, sizeof *et->mval);
    et->fval = calloc(2 * (size_t)nu, sizeof *et->fval);
    et->rval = calloc((size_t)nu, sizeof *et->rval);
    et->eval = calloc((size_t)nu, sizeof *et->eval);
    et->jval = calloc((size_t)nu, sizeof *et->jval);
    et->gnode = calloc(4 * nd, sizeof *et->gnode);
    R2I2_CHECK_GOTO(rc, done, et->mval && et->fval && et->rval && et->eval && et->jval && et->gnode, R2I2_MEMORY,
                    "cannot allocate the consistent matrices (%d entries)", nu);
  }
done:
  free(pairs);
  return rc;
}

void et_sheet_free(r2i2_et *et)
{
  free(et->edge_len);
  free(et->rowptr);
  free(et->colind);
  free(et->diag);
  free(et->kmap);
  free(et->kval);
  free(et->oe);
  free(et->oelen);
  free(et->mval);
  free(et->fval);
  free(et->rval);
  free(et->eval);
  free(et->jval);
  free(et->gnode);
  free(et->tdof);
  free(et->edge_v);
}

/* CSR index of (r, c) on the node adjacency; the pair must be in it. */
static int csr_index(const r2i2_et *et, int r, int c)
{
  int lo = et->rowptr[r], hi = et->rowptr[r + 1] - 1;
  while (lo < hi) {
    int mid = (lo + hi) / 2;
    if (et->colind[mid] < c)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo;
}

/* The laminate's coefficients on one triangle. */
typedef struct {
  double sheet_cap, sheet_cond, sheet_eps;     /* one sheet: rho c h, k h, eps */
  double heater_cap, heater_cond, heater_eps;  /* the heater fabric */
} et_laminate;

static inline void laminate_kernel(const et_laminate *L, int top, int bottom, int separated, int side_top,
                                   double *cap, double *cond, double *expose, double *emis)
{
  if (!separated) {
    *cap = 2 * L->sheet_cap + (top + bottom) * L->heater_cap;
    *cond = 2 * L->sheet_cond + (top + bottom) * L->heater_cond;
    expose[0] = expose[1] = 1;
    *emis = (top ? L->heater_eps : L->sheet_eps) + (bottom ? L->heater_eps : L->sheet_eps);
    return;
  }
  /* inflated: the heater-side sheet alone, its inner face insulated by the gap */
  int heated = side_top ? top : bottom;
  *cap = L->sheet_cap + heated * L->heater_cap;
  *cond = L->sheet_cond + heated * L->heater_cond;
  expose[0] = side_top;
  expose[1] = !side_top;
  *emis = heated ? L->heater_eps : L->sheet_eps;
}

/* Layered: per triangle and sheet, N linear cells through the thickness with row-sum
 * lumped capacity; level weights dz/2 at the faces of a sheet and dz inside. */
static void layered_coefficients(r2i2_et *et, const r2i2_stage *st, const et_laminate *L, double h_s, double k_s)
{
  const r2i2_mesh *m = et->m;
  int nl = et->levels, N = et->ncell, nnz = et->rowptr[et->nnodes];
  double dz = h_s / N, rho_c = L->sheet_cap / h_s;
  int inflated = st->pressure > 0;
  for (int t = 0; t < m->ntri; ++t) {
    int top = m->heater_top[t] >= 0, bottom = m->heater_bottom[t] >= 0;
    int sealed = (m->region[t] & (R2I2_REGION_SEAL | R2I2_REGION_PERIMETER)) != 0 ||
                 (top && st->prescribed[m->heater_top[t]]) || (bottom && st->prescribed[m->heater_bottom[t]]);
    double a = et->g.area[t], a3 = a / 3.0;
    const double *bx = &et->g.gx[3 * t], *by = &et->g.gy[3 * t];
    double contact = inflated && !sealed ? 0.0 : et->h_contact;
    for (int l = 0; l < nl; ++l) {
      int inner = l % (N + 1);                     /* 0 .. N within its sheet */
      double w = (inner == 0 || inner == N) ? 0.5 * dz : dz;
      double cap = rho_c * w, cond = k_s * w, em = 0;
      int face = -1;
      if (l == 0) {
        cap += top * L->heater_cap;
        cond += top * L->heater_cond;
        face = 0;
        em = top ? L->heater_eps : L->sheet_eps;
      } else if (l == nl - 1) {
        cap += bottom * L->heater_cap;
        cond += bottom * L->heater_cond;
        face = 1;
        em = bottom ? L->heater_eps : L->sheet_eps;
      }
      for (int i = 0; i < 3; ++i) {
        int v = m->tri[3 * t + i], d = v * nl + l;
        et->cap[d] += cap * a3;
        if (face >= 0)
          et->aface[2 * d + face] += a3;
        et->grad[d] += ET_STEFAN_BOLTZMANN * em * a3;
        if (l < nl - 1)
          et->gv[v * (nl - 1) + l] += (l == N ? contact : k_s / dz) * a3;
        for (int j = 0; j < 3; ++j)
          et->kval[(size_t)l * nnz + et->kmap[9 * t + 3 * i + j]] += cond * a * (bx[i] * bx[j] + by[i] * by[j]);
      }
    }
    laminate_kernel(L, top, bottom, 0, 1, &et->coef.cap[t], &et->coef.cond[t], &et->coef.expose[2 * t], &et->coef.emis[t]);
  }
  /* edge convection on each level's share of the thickness */
  for (int v = 0; v < m->nnodes; ++v)
    for (int l = 0; l < nl; ++l) {
      int inner = l % (N + 1);
      double w = (inner == 0 || inner == N) ? 0.5 * dz : dz;
      et->gedge[v * nl + l] = et->h_edge * w * et->edge_len[v];
    }
}

/* P2 on a straight triangle: stiffness S = int grad phi_a . grad phi_b, mass
 * M = int phi_a phi_b and w = int phi_a, by the 6-point degree-4 rule (exact for both);
 * local nodes 0-2 the vertices, 3 + k the middle of edge (v_k, v_k+1). */
void et_p2_rule(double L[6][3], double W[6])
{
  static const double qa = 0.445948490915965, qb = 0.108103018168070, qc = 0.091576213509771, qd = 0.816847572980459;
  static const double qw1 = 0.223381589678011, qw2 = 0.109951743655322;
  const double l[6][3] = {{qb, qa, qa}, {qa, qb, qa}, {qa, qa, qb}, {qd, qc, qc}, {qc, qd, qc}, {qc, qc, qd}};
  const double w[6] = {qw1, qw1, qw1, qw2, qw2, qw2};
  memcpy(L, l, sizeof l);
  memcpy(W, w, sizeof w);
}

static void p2_element(const double *gx, const double *gy, double area, double S[36], double M[36], double w[6])
{
  double L[6][3], W[6];
  et_p2_rule(L, W);
  memset(S, 0, 36 * sizeof *S);
  memset(M, 0, 36 * sizeof *M);
  memset(w, 0, 6 * sizeof *w);
  for (int q = 0; q < 6; ++q) {
    const double *l = L[q];
    double phi[6], dx[6], dy[6];
    et_p2_shape(l, gx, gy, phi, dx, dy);
    double wq = W[q] * area;
    for (int a = 0; a < 6; ++a) {
      w[a] += wq * phi[a];
      for (int b = 0; b < 6; ++b) {
        S[6 * a + b] += wq * (dx[a] * dx[b] + dy[a] * dy[b]);
        M[6 * a + b] += wq * phi[a] * phi[b];
      }
    }
  }
}

void et_sheet_coefficients(r2i2_et *et, int stage)
{
  const r2i2_case *c = et->c;
  const r2i2_mesh *m = et->m;
  const r2i2_stage *st = &c->stages[stage];
  const r2i2_material *sh = &c->materials[R2I2_CARD_SHEET], *ht = &c->materials[R2I2_CARD_HEATER];
  double h_s = r2i2_material_value(sh, R2I2_SHEET_THICKNESS);
  et_laminate L = {
      .sheet_cap = r2i2_material_value(sh, R2I2_SHEET_DENSITY) * r2i2_material_value(sh, R2I2_SHEET_SPECIFIC_HEAT) * h_s,
      .sheet_cond = r2i2_material_value(sh, R2I2_SHEET_THERMAL_CONDUCTIVITY) * h_s,
      .sheet_eps = r2i2_material_value(sh, R2I2_SHEET_EMISSIVITY),
      .heater_cap = r2i2_material_value(ht, R2I2_HEATER_AREAL_MASS) * r2i2_material_value(ht, R2I2_HEATER_SPECIFIC_HEAT),
      .heater_cond = r2i2_material_value(ht, R2I2_HEATER_SHEET_CONDUCTANCE),
      .heater_eps = r2i2_material_value(ht, R2I2_HEATER_EMISSIVITY),
  };
  int inflated = st->pressure > 0, side_top = 1;
  for (int h = 0; h < et->nh; ++h)
    if (st->drive[h].kind != R2I2_DRIVE_OFF) {
      side_top = c->layout.heaters[h].side == R2I2_SIDE_TOP;
      break;
    }
  size_t n = (size_t)m->nnodes, nd = (size_t)et->nd * (size_t)et->levels;
  memset(et->cap, 0, nd * sizeof *et->cap);
  memset(et->aface, 0, 2 * nd * sizeof *et->aface);
  memset(et->grad, 0, nd * sizeof *et->grad);
  memset(et->gedge, 0, nd * sizeof *et->gedge);
  memset(et->gv, 0, n * (size_t)et->levels * sizeof *et->gv);
  memset(et->kval, 0, (size_t)et->rowptr[et->nd] * (size_t)et->levels * sizeof *et->kval);
  if (et->mval) {
    size_t nz = (size_t)et->rowptr[et->nd];
    memset(et->mval, 0, nz * sizeof *et->mval);
    memset(et->fval, 0, 2 * nz * sizeof *et->fval);
    memset(et->rval, 0, nz * sizeof *et->rval);
    memset(et->eval, 0, nz * sizeof *et->eval);
  }
  if (et->fidelity == R2I2_FIDELITY_LAYERED) {
    layered_coefficients(et, st, &L, h_s, r2i2_material_value(sh, R2I2_SHEET_THERMAL_CONDUCTIVITY));
    return;
  }
  for (int t = 0; t < m->ntri; ++t) {
    int top = m->heater_top[t] >= 0, bottom = m->heater_bottom[t] >= 0;
    int sealed = (m->region[t] & (R2I2_REGION_SEAL | R2I2_REGION_PERIMETER)) != 0 ||
                 (top && st->prescribed[m->heater_top[t]]) || (bottom && st->prescribed[m->heater_bottom[t]]);
    double *cap = &et->coef.cap[t], *cond = &et->coef.cond[t], *ex = &et->coef.expose[2 * t], *em = &et->coef.emis[t];
    laminate_kernel(&L, top, bottom, inflated && !sealed, side_top, cap, cond, ex, em);
    double a3 = et->g.area[t] / 3.0, a12 = et->g.area[t] / 12.0;
    const double *bx = &et->g.gx[3 * t], *by = &et->g.gy[3 * t];
    if (et->npe == 6) {
      double S[36], M[36], w[6];
      p2_element(bx, by, et->g.area[t], S, M, w);
      for (int i = 0; i < 6; ++i) {
        int v = et->tdof[6 * t + i];
        et->cap[v] += *cap * w[i];
        et->aface[2 * v] += ex[0] * w[i];
        et->aface[2 * v + 1] += ex[1] * w[i];
        et->grad[v] += ET_STEFAN_BOLTZMANN * *em * w[i];
        for (int j = 0; j < 6; ++j) {
          int k = et->kmap[36 * t + 6 * i + j];
          et->kval[k] += *cond * S[6 * i + j];
          et->mval[k] += *cap * M[6 * i + j];
          et->fval[2 * k] += ex[0] * M[6 * i + j];
          et->fval[2 * k + 1] += ex[1] * M[6 * i + j];
          et->rval[k] += ET_STEFAN_BOLTZMANN * *em * M[6 * i + j];
        }
      }
      continue;
    }
    for (int i = 0; i < 3; ++i) {
      int v = m->tri[3 * t + i];
      et->cap[v] += *cap * a3;
      et->aface[2 * v] += ex[0] * a3;
      et->aface[2 * v + 1] += ex[1] * a3;
      et->grad[v] += ET_STEFAN_BOLTZMANN * *em * a3;
      for (int j = 0; j < 3; ++j) {
        int k = et->kmap[9 * t + 3 * i + j];
        double w = (i == j ? 2.0 : 1.0) * a12; /* the P1 mass matrix A/12 (1 + delta_ij) */
        et->kval[k] += *cond * et->g.area[t] * (bx[i] * bx[j] + by[i] * by[j]);
        if (!et->mval)
          continue;
        et->mval[k] += *cap * w;
        et->fval[2 * k] += ex[0] * w;
        et->fval[2 * k + 1] += ex[1] * w;
        et->rval[k] += ET_STEFAN_BOLTZMANN * *em * w;
      }
    }
  }
  for (size_t i = 0; i < n; ++i)
    et->gedge[i] = et->h_edge * et->thickness * et->edge_len[i];
  /* edge convection with the 1D mass matrix len/6 (1 + delta_ij) on the outline edges */
  double he = et->h_edge * et->thickness;
  for (int e = 0; et->npe == 6 && e < et->noe; ++e) {
    /* P2: the 1D quadratic mass len/30 [4 2 -1; 2 16 2; -1 2 4] on (a, middle, b) */
    int d[3] = {et->oe[2 * e], edge_dof(et, et->oe[2 * e], et->oe[2 * e + 1]), et->oe[2 * e + 1]};
    static const double M1[9] = {4, 2, -1, 2, 16, 2, -1, 2, 4};
    double w = he * et->oelen[e] / 30.0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        et->eval[csr_index(et, d[i], d[j])] += w * M1[3 * i + j];
  }
  for (int e = 0; et->mval && et->npe == 3 && e < et->noe; ++e) {
    int a = et->oe[2 * e], b = et->oe[2 * e + 1];
    double w = he * et->oelen[e] / 6.0;
    et->eval[et->diag[a]] += 2 * w;
    et->eval[et->diag[b]] += 2 * w;
    et->eval[csr_index(et, a, b)] += w;
    et->eval[csr_index(et, b, a)] += w;
  }
}

void et_sources(r2i2_et *et)
{
  const r2i2_mesh *m = et->m;
  memset(et->src, 0, (size_t)et->nd * (size_t)et->levels * sizeof *et->src);
  memset(et->joule, 0, (size_t)m->ntri * sizeof *et->joule);
  for (int h = 0; h < et->nh; ++h) {
    const et_heater *H = &et->heaters[h];
    double v2 = H->voltage * H->voltage;
    int nl = et->levels, lev = et_heater_level(et, h);
    for (int e = 0; e < H->ne; ++e) {
      int t = H->elem[e];
      double q = v2 * H->q_unit[e];
      et->joule[t] += q;
      if (et->npe == 6) /* P2: int q phi_a of the quadratic potential's heat */
        for (int k = 0; k < 6; ++k)
          et->src[et->tdof[6 * t + k]] += q * H->pw[6 * e + k];
      else
        for (int k = 0; k < 3; ++k)
          et->src[m->tri[3 * t + k] * nl + lev] += q * et->g.area[t] / 3.0;
    }
  }
}

int et_heater_level(const r2i2_et *et, int h)
{
  return et->levels > 1 && et->c->layout.heaters[h].side == R2I2_SIDE_BOTTOM ? et->levels - 1 : 0;
}

void et_element_temperatures(r2i2_et *et, const double *T, int level)
{
  const int *tri = et->m->tri;
  int nl = et->levels;
  if (et->npe == 6) { /* the mean of the quadratic field over the triangle: its edge dofs' mean */
    for (int t = 0; t < et->ntri; ++t) {
      const int *d = &et->tdof[6 * t + 3];
      et->tel[t] = (T[d[0]] + T[d[1]] + T[d[2]]) / 3.0;
    }
    return;
  }
  for (int t = 0; t < et->ntri; ++t)
    et->tel[t] = (T[tri[3 * t] * nl + level] + T[tri[3 * t + 1] * nl + level] + T[tri[3 * t + 2] * nl + level]) / 3.0;
}

void et_lumped_constants(r2i2_et *et)
{
  double ta3 = et->t_amb * et->t_amb * et->t_amb;
  for (int h = 0; h < et->nh; ++h) {
    const et_heater *H = &et->heaters[h];
    et->lc[h] = et->la[2 * h] = et->la[2 * h + 1] = et->lh_rad[h] = 0;
    for (int e = 0; e < H->ne; ++e) {
      int t = H->elem[e];
      double a = et->g.area[t];
      et->lc[h] += et->coef.cap[t] * a;
      et->la[2 * h] += et->coef.expose[2 * t] * a;
      et->la[2 * h + 1] += et->coef.expose[2 * t + 1] * a;
      et->lh_rad[h] += 4.0 * ET_STEFAN_BOLTZMANN * et->coef.emis[t] * ta3 * a;
    }
  }
}

/* Lumped heater: R(theta) = R0 (1 + alpha' theta) referred to ambient. */
static inline double lumped_power(const r2i2_drive *d, double R)
{
  switch (d->kind) {
  case R2I2_DRIVE_POWER: return d->value;
  case R2I2_DRIVE_VOLTAGE: return d->value * d->value / R;
  case R2I2_DRIVE_CURRENT: return d->value * d->value * R;
  case R2I2_DRIVE_OFF: return 0;
  }
  return 0;
}

static inline double lumped_dpower(const r2i2_drive *d, double R, double dR)
{
  switch (d->kind) {
  case R2I2_DRIVE_VOLTAGE: return -d->value * d->value * dR / (R * R);
  case R2I2_DRIVE_CURRENT: return d->value * d->value * dR;
  default: return 0;
  }
}

int r2i2_et_lumped_constants(const r2i2_et *et, int h, double *C, double *H, double *R0, double *alpha)
{
  R2I2_CHECK(h >= 0 && h < et->nh, R2I2_USAGE, "no heater %d", h);
  const et_heater *hh = &et->heaters[h];
  double f = 1.0 + hh->tcr * (et->t_amb - hh->t_ref);
  *C = et->lc[h];
  *H = et->lh_rad[h];
  for (int s = 0; s < 2; ++s)
    if (!et->conv.natural[s])
      *H += et->conv.h[s] * et->la[2 * h + s];
  *R0 = hh->r_squares * hh->rs0 * f;
  *alpha = hh->tcr / f;
  return 0;
}

int et_rhs(double t, const double *y, double *ydot, void *user)
{
  r2i2_et *et = user;
  double ta = et->t_amb, ta4 = ta * ta * ta * ta;
  double rate[ET_NENERGY] = {0};
  if (et->fidelity == R2I2_FIDELITY_LUMPED) {
    const r2i2_stage *st = &et->c->stages[et->stage];
    for (int h = 0; h < et->nh; ++h) {
      double C, H, R0, al;
      r2i2_et_lumped_constants(et, h, &C, &H, &R0, &al);
      double th = y[h] - ta, P = lumped_power(&st->drive[h], R0 * (1 + al * th)), dq;
      double conv = et_lumped_conv(et, h, y[h], &dq), rad = et->lh_rad[h] * th;
      ydot[h] = (P - conv - rad) / C;
      rate[0] += P;
      rate[1] += conv;
      rate[2] += rad;
    }
  } else {
    int nl = et->levels, nnz = et->rowptr[et->nnodes];
    for (int i = 0; i < et->nnodes; ++i)
      for (int l = 0; l < nl; ++l) {
        int d = i * nl + l;
        double T = y[d], ku = 0;
        const double *kv = &et->kval[(size_t)l * nnz];
        for (int k = et->rowptr[i]; k < et->rowptr[i + 1]; ++k)
          ku += kv[k] * y[et->colind[k] * nl + l];
        if (l > 0)
          ku += et->gv[i * (nl - 1) + l - 1] * (T - y[d - 1]);
        if (l < nl - 1)
          ku += et->gv[i * (nl - 1) + l] * (T - y[d + 1]);
        double dq, conv = et_conv_loss(et, d, T, &dq), rad = et->grad[d] * (T * T * T * T - ta4),
               edge = et->gedge[d] * (T - ta);
        ydot[d] = (et->src[d] - ku - conv - rad - edge) / et->cap[d];
        rate[0] += et->src[d];
        rate[1] += conv;
        rate[2] += rad;
        rate[3] += edge;
      }
  }
  int n = et->neq - ET_NENERGY;
  for (int k = 0; k < ET_NENERGY; ++k)
    ydot[n + k] = rate[k];
  return isfinite(rate[1]) && isfinite(rate[2]) ? 0 : 1; /* 1: recoverable, CVODE retries smaller */
}

int et_jac_nnz(const r2i2_et *et)
{
  if (et->fidelity == R2I2_FIDELITY_LUMPED)
    return et->nh + ET_NENERGY;
  return et->levels * et->rowptr[et->nnodes] + 2 * et->nnodes * (et->levels - 1) + ET_NENERGY;
}

/* The energy rows are left out of the Jacobian (zero diagonal): they depend on the
 * temperatures only, so the Newton iteration still converges for them exactly. */
int et_jac(double t, const double *y, int64_t *rowptr, int64_t *colind, double *val, void *user)
{
  r2i2_et *et = user;
  int n = et->neq - ET_NENERGY, k = 0;
  if (et->fidelity == R2I2_FIDELITY_LUMPED) {
    const r2i2_stage *st = &et->c->stages[et->stage];
    for (int h = 0; h < et->nh; ++h) {
      double C, H, R0, al;
      r2i2_et_lumped_constants(et, h, &C, &H, &R0, &al);
      double R = R0 * (1 + al * (y[h] - et->t_amb)), dq;
      et_lumped_conv(et, h, y[h], &dq);
      rowptr[h] = k;
      colind[k] = h;
      val[k++] = (lumped_dpower(&st->drive[h], R, R0 * al) - dq - et->lh_rad[h]) / C;
    }
  } else {
    /* rows node-major; in row (i, l) the columns (j, l) in node order with (i, l -+ 1)
     * around the diagonal: sorted, since j < i gives j nl + l < i nl + l - 1 */
    int nl = et->levels, nnz = et->rowptr[et->nnodes];
    for (int i = 0; i < et->nnodes; ++i)
      for (int l = 0; l < nl; ++l) {
        int d = i * nl + l;
        double inv = 1.0 / et->cap[d], T = y[d], dq;
        double dn = l > 0 ? et->gv[i * (nl - 1) + l - 1] : 0, up = l < nl - 1 ? et->gv[i * (nl - 1) + l] : 0;
        const double *kv = &et->kval[(size_t)l * nnz];
        et_conv_loss(et, d, T, &dq);
        rowptr[d] = k;
        for (int p = et->rowptr[i]; p < et->rowptr[i + 1]; ++p) {
          int j = et->colind[p];
          if (j == i && l > 0) {
            colind[k] = d - 1;
            val[k++] = dn * inv;
          }
          colind[k] = j * nl + l;
          val[k] = -kv[p] * inv;
          if (j == i)
            val[k] -= (dq + 4.0 * et->grad[d] * T * T * T + et->gedge[d] + dn + up) * inv;
          ++k;
          if (j == i && l < nl - 1) {
            colind[k] = d + 1;
            val[k++] = up * inv;
          }
        }
      }
  }
  for (int e = 0; e < ET_NENERGY; ++e) {
    rowptr[n + e] = k;
    colind[k] = n + e;
    val[k++] = 0;
  }
  rowptr[n + ET_NENERGY] = k;
  return 0;
}

/* The interface for layered (mean of the two inner faces), else every unknown. */
static inline double reported(const r2i2_et *et, const double *y, int i)
{
  if (et->levels == 1)
    return y[i];
  const double *v = &y[i * et->levels + et->ncell];
  return 0.5 * (v[0] + v[1]);
}

double et_max_temperature(const r2i2_et *et, const double *y, int *where)
{
  /* P2: the edge middles are nodes of the quadratic field too (the peak of a trace is
   * often nearer one of them than a vertex); `where` may then be an edge dof >= nnodes */
  int n = et->fidelity == R2I2_FIDELITY_LUMPED ? et->nh : et->nd, at = 0;
  double tmax = -INFINITY;
  for (int i = 0; i < n; ++i) {
    double v = reported(et, y, i);
    if (!(v <= tmax)) { /* NaN wins, so that it is reported */
      tmax = v;
      at = i;
      if (isnan(tmax))
        break;
    }
  }
  if (where)
    *where = at;
  return tmax;
}

double et_stored(const r2i2_et *et, const double *y)
{
  double s = 0;
  if (et->fidelity == R2I2_FIDELITY_LUMPED)
    for (int h = 0; h < et->nh; ++h)
      s += et->lc[h] * (y[h] - et->t_amb);
  else
    for (int i = 0; i < et->nd * et->levels; ++i)
      s += et->cap[i] * (y[i] - et->t_amb);
  return s;
}

void et_temperature_from_state(r2i2_et *et, const double *y)
{
  if (et->fidelity != R2I2_FIDELITY_LUMPED) {
    for (int i = 0; i < et->nnodes; ++i)
      et->temperature[i] = reported(et, y, i);
    return;
  }
  for (int i = 0; i < et->nnodes; ++i)
    et->temperature[i] = et->t_amb;
  for (int h = 0; h < et->nh; ++h)
    for (int i = 0; i < et->heaters[h].nn; ++i)
      et->temperature[et->heaters[h].node[i]] = y[h];
}

int et_psetup(double t, const double *y, double gamma, void *user)
{
  r2i2_et *et = user;
  int nl = et->levels, nnz = et->rowptr[et->nnodes];
  for (int i = 0; i < et->nnodes; ++i)
    for (int l = 0; l < nl; ++l) {
      int d = i * nl + l;
      double inv = 1.0 / et->cap[d], T = y[d], dq;
      double dn = l > 0 ? et->gv[i * (nl - 1) + l - 1] : 0, up = l < nl - 1 ? et->gv[i * (nl - 1) + l] : 0;
      et_conv_loss(et, d, T, &dq);
      double jd = -(et->kval[(size_t)l * nnz + et->diag[i]] + dq + 4.0 * et->grad[d] * T * T * T +
                    et->gedge[d] + dn + up) * inv;
      double a = -gamma * dn * inv, b = 1.0 - gamma * jd, c = -gamma * up * inv;
      double piv = l > 0 ? b - a * et->pc[d - 1] : b;
      if (!(fabs(piv) > 0))
        return 1; /* recoverable: CVODE retries with a smaller step */
      et->pa[d] = a;
      et->pm[d] = 1.0 / piv;
      et->pc[d] = c / piv;
    }
  return 0;
}

int et_psolve(const double *r, double *z, void *user)
{
  r2i2_et *et = user;
  int nl = et->levels;
  for (int i = 0; i < et->nnodes; ++i) {
    int d0 = i * nl;
    z[d0] = r[d0] * et->pm[d0];
    for (int l = 1; l < nl; ++l)
      z[d0 + l] = (r[d0 + l] - et->pa[d0 + l] * z[d0 + l - 1]) * et->pm[d0 + l];
    for (int l = nl - 2; l >= 0; --l)
      z[d0 + l] -= et->pc[d0 + l] * z[d0 + l + 1];
  }
  for (int k = et->neq - ET_NENERGY; k < et->neq; ++k)
    z[k] = r[k];
  return 0;
}

/* ---- `sheet` with consistent matrices (integrated by IDA, ida.c) ----
 * C T' = S(T) - K T - sum_f A_f g_f(T) - R (T^4 - Ta^4) - E (T - Ta), the face losses in
 * group form (nodal g_f = h_f(T) (T - Ta) times the consistent area matrix A_f), so that
 * every term is the standard P1 Galerkin one to second order; the row sums of C, A_f, R
 * and E are the lumped cap, aface, grad and gedge, so the energy totals are unchanged. */

static void face_g(r2i2_et *et, const double *y)
{
  double ta = et->t_amb;
  for (int j = 0; j < et->nd; ++j) {
    double T = y[j], th = T - ta;
    for (int f = 0; f < 2; ++f) {
      double dh, h = et_face_h(&et->conv, f, T, ta, &dh, NULL);
      et->gnode[4 * j + f] = h * th;
      et->gnode[4 * j + 2 + f] = h + th * dh;
    }
  }
}

/* flux[i] = S_i - (K T)_i - losses_i; rate = input, convection, radiation, edge (W). */
static void sheet_flux(r2i2_et *et, const double *y, double *flux, double rate[ET_NENERGY])
{
  double ta = et->t_amb, ta4 = ta * ta * ta * ta;
  face_g(et, y);
  for (int k = 0; k < ET_NENERGY; ++k)
    rate[k] = 0;
  for (int i = 0; i < et->nd; ++i) {
    double ku = 0, conv = 0, rad = 0, edge = 0;
    for (int p = et->rowptr[i]; p < et->rowptr[i + 1]; ++p) {
      int j = et->colind[p];
      double T = y[j];
      ku += et->kval[p] * T;
      conv += et->fval[2 * p] * et->gnode[4 * j] + et->fval[2 * p + 1] * et->gnode[4 * j + 1];
      rad += et->rval[p] * (T * T * T * T - ta4);
      edge += et->eval[p] * (T - ta);
    }
    flux[i] = et->src[i] - ku - conv - rad - edge;
    rate[0] += et->src[i];
    rate[1] += conv;
    rate[2] += rad;
    rate[3] += edge;
  }
}

int et_res(double t, const double *y, const double *yp, double *r, void *user)
{
  r2i2_et *et = user;
  int n = et->nd;
  if (et_current_at(et, y) < 0)
    return -1;
  double rate[ET_NENERGY];
  sheet_flux(et, y, r, rate);
  for (int i = 0; i < n; ++i) {
    double cy = 0;
    for (int p = et->rowptr[i]; p < et->rowptr[i + 1]; ++p)
      cy += et->mval[p] * yp[et->colind[p]];
    r[i] = cy - r[i];
  }
  for (int k = 0; k < ET_NENERGY; ++k)
    r[n + k] = yp[n + k] - rate[k];
  return isfinite(rate[1]) && isfinite(rate[2]) ? 0 : 1; /* 1: recoverable, IDA retries smaller */
}

/* d q_e / d T_e of a heater element under its drive, the derivative the whole heater would
 * have if it warmed uniformly: + q alpha / f at fixed current (q = J^2 / sigma), - at fixed
 * voltage (q = V^2 sigma |grad phi_1|^2 with the resistance rising), 0 at fixed power. */
static inline double joule_slope(r2i2_drive_kind kind, double q, double tcr, double f)
{
  double s = q * tcr / f;
  return kind == R2I2_DRIVE_CURRENT ? s : kind == R2I2_DRIVE_VOLTAGE ? -s : 0.0;
}

void et_sheet_jacobian(r2i2_et *et, double cj, const double *y, int symmetric)
{
  face_g(et, y);
  for (int i = 0; i < et->nd; ++i)
    for (int p = et->rowptr[i]; p < et->rowptr[i + 1]; ++p) {
      int j = et->colind[p];
      double g0 = et->gnode[4 * j + 2], g1 = et->gnode[4 * j + 3], T = y[j], r4 = 4 * T * T * T;
      if (symmetric) {
        double Ti = y[i];
        g0 = 0.5 * (g0 + et->gnode[4 * i + 2]);
        g1 = 0.5 * (g1 + et->gnode[4 * i + 3]);
        r4 = 0.5 * (r4 + 4 * Ti * Ti * Ti);
      }
      et->jval[p] = cj * et->mval[p] + et->kval[p] + et->fval[2 * p] * g0 + et->fval[2 * p + 1] * g1 +
                    et->rval[p] * r4 + et->eval[p];
    }
  if (et->stage < 0)
    return;
  const r2i2_stage *st = &et->c->stages[et->stage];
  const int *tri = et->m->tri;
  for (int h = 0; h < et->nh; ++h) {
    const et_heater *H = &et->heaters[h];
    if (H->tcr == 0 || st->drive[h].kind == R2I2_DRIVE_OFF || st->drive[h].kind == R2I2_DRIVE_POWER)
      continue;
    double v2 = H->voltage * H->voltage;
    for (int e = 0; e < H->ne; ++e) {
      int t = H->elem[e];
      const int *td = et->npe == 6 ? &et->tdof[6 * t + 3] : &tri[3 * t];
      double Te = (y[td[0]] + y[td[1]] + y[td[2]]) / 3.0;
      double f = fmax(1.0 + H->tcr * (Te - H->t_ref), 0.01);
      double c = joule_slope(st->drive[h].kind, v2 * H->q_unit[e], H->tcr, f) * et->g.area[t] / 9.0;
      if (et->npe == 6) /* the source and T_e (their mean) both on the edge dofs */
        for (int i = 3; i < 6; ++i)
          for (int j = 3; j < 6; ++j)
            et->jval[et->kmap[36 * t + 6 * i + j]] -= c;
      else
        for (int k = 0; k < 9; ++k)
          et->jval[et->kmap[9 * t + k]] -= c;
    }
  }
}

int et_resjac(double t, double cj, const double *y, int64_t *rowptr, int64_t *colind, double *val, void *user)
{
  r2i2_et *et = user;
  int n = et->nd, nz = et->rowptr[n];
  et_sheet_jacobian(et, cj, y, 0);
  for (int i = 0; i <= n; ++i)
    rowptr[i] = et->rowptr[i];
  for (int p = 0; p < nz; ++p) {
    colind[p] = et->colind[p];
    val[p] = et->jval[p];
  }
  for (int e = 0; e < ET_NENERGY; ++e) {
    colind[nz + e] = n + e;
    val[nz + e] = cj;
    rowptr[n + e + 1] = nz + e + 1;
  }
  return 0;
}
