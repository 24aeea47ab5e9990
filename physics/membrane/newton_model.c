/* r2i2 membrane — the quasi-static solver's model (newton_private.h): the pattern of
 * the Hessian (once per model), the rigid-motion constraints, the tension shift, and the
 * energy with its gradient and Hessian in one pass over elements and hinges (the kernels of hessian.h), factored and solved through src/la/spd. */
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "physics/membrane/hessian.h"
#include "physics/membrane/newton_private.h"

/* ---- the pattern ---- */

typedef struct {
  int lo, hi;
} node_pair;

static int pair_cmp(const void *a, const void *b)
{
  const node_pair *p = a, *q = b;
  if (p->hi != q->hi)
    return p->hi < q->hi ? -1 : 1;
  return (p->lo > q->lo) - (p->lo < q->lo);
}

static int rank_of(const r2i2_mem_newton *q, int a, int b)
{
  int lo = a < b ? a : b, hi = a < b ? b : a;
  int l = q->lowp[hi], r = q->lowp[hi + 1] - 1;
  while (l <= r) {
    int mid = (l + r) / 2;
    if (q->lowi[mid] == lo)
      return mid - q->lowp[hi];
    if (q->lowi[mid] < lo)
      l = mid + 1;
    else
      r = mid - 1;
  }
  return -1;
}

/* the item's node pairs a < b in order (0,1), (0,2), ..., (k-2,k-1) */
static int item_pairs(const int *dof, int k, node_pair *out)
{
  int c = 0;
  for (int a = 0; a < k; ++a)
    for (int b = a + 1; b < k; ++b) {
      int i = dof[a], j = dof[b];
      if (i == j)
        return -1;
      out[c++] = (node_pair){i < j ? i : j, i < j ? j : i};
    }
  return c;
}

static int build_pattern(r2i2_mem_newton *q)
{
  const r2i2_mem *m = q->m;
  const int nd = q->nd;
  size_t np = 3 * (size_t)m->ne + 6 * (size_t)m->nh, c = 0;
  node_pair *pr = malloc((np + 1) * sizeof *pr);
  R2I2_CHECK(pr, R2I2_MEMORY, "cannot allocate %zu node pairs", np);
  int bad = 0;
  for (int e = 0; e < m->ne && !bad; ++e) {
    int k = item_pairs(&m->en[3 * e], 3, &pr[c]);
    bad = k < 0;
    c += k > 0 ? (size_t)k : 0;
  }
  for (int h = 0; h < m->nh && !bad; ++h) {
    int k = item_pairs(&m->hn[4 * h], 4, &pr[c]);
    bad = k < 0;
    c += k > 0 ? (size_t)k : 0;
  }
  if (bad) {
    free(pr);
    R2I2_FAIL(R2I2_INTERNAL, "membrane quasi-static: an element or hinge uses one node twice");
  }
  qsort(pr, c, sizeof *pr, pair_cmp);
  size_t u = 0;
  for (size_t i = 0; i < c; ++i)
    if (u == 0 || pr[i].lo != pr[u - 1].lo || pr[i].hi != pr[u - 1].hi)
      pr[u++] = pr[i];
  q->lowp = calloc((size_t)nd + 1, sizeof(int));
  q->lowi = malloc((u + 1) * sizeof(int));
  q->colp = malloc(((size_t)q->n + 1) * sizeof(int));
  q->diag = malloc((size_t)q->n * sizeof(int));
  if (!q->lowp || !q->lowi || !q->colp || !q->diag) {
    free(pr);
    R2I2_FAIL(R2I2_MEMORY, "cannot allocate the Hessian pattern (%zu node pairs)", u);
  }
  for (size_t i = 0; i < u; ++i) {
    q->lowp[pr[i].hi + 1]++;
    q->lowi[i] = pr[i].lo;
  }
  free(pr);
  for (int j = 0; j < nd; ++j)
    q->lowp[j + 1] += q->lowp[j];
  /* column 3j + kb: the lower neighbours' three rows each, then rows 3j .. 3j + kb */
  q->colp[0] = 0;
  for (int j = 0; j < nd; ++j)
    for (int kb = 0; kb < 3; ++kb) {
      int col = 3 * j + kb, nl = q->lowp[j + 1] - q->lowp[j];
      q->colp[col + 1] = q->colp[col] + 3 * nl + kb + 1;
    }
  int nnz = q->colp[q->n];
  q->rowi = malloc((size_t)nnz * sizeof(int));
  R2I2_CHECK(q->rowi, R2I2_MEMORY, "cannot allocate the Hessian pattern (%d entries)", nnz);
  for (int j = 0; j < nd; ++j)
    for (int kb = 0; kb < 3; ++kb) {
      int col = 3 * j + kb, r = q->colp[col];
      for (int s = q->lowp[j]; s < q->lowp[j + 1]; ++s)
        for (int ka = 0; ka < 3; ++ka)
          q->rowi[r++] = 3 * q->lowi[s] + ka;
      for (int ka = 0; ka <= kb; ++ka)
        q->rowi[r++] = 3 * j + ka;
      q->diag[col] = r - 1;
    }
  /* the pair ranks of every item */
  q->erank = malloc((3 * (size_t)m->ne + 1) * sizeof(int));
  q->hrank = malloc((6 * (size_t)m->nh + 1) * sizeof(int));
  R2I2_CHECK(q->erank && q->hrank, R2I2_MEMORY, "cannot allocate the item pair ranks");
  for (int e = 0; e < m->ne; ++e) {
    const int *n = &m->en[3 * e];
    for (int a = 0, k = 0; a < 3; ++a)
      for (int b = a + 1; b < 3; ++b)
        q->erank[3 * e + k++] = rank_of(q, n[a], n[b]);
  }
  for (int h = 0; h < m->nh; ++h) {
    const int *n = &m->hn[4 * h];
    for (int a = 0, k = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b)
        q->hrank[6 * h + k++] = rank_of(q, n[a], n[b]);
  }
  return 0;
}

/* Rigid-motion constraints of a free device: node A (nearest the centroid) fixed, node
 * B (farthest from A) kept on the line through A along the nearer axis, node C (farthest
 * from that line) in the plane: six constraints, none on the deformation. */
static void hold_rigid(r2i2_mem_newton *q)
{
  const r2i2_mem *m = q->m;
  const int nd = q->nd;
  double cx = 0, cy = 0;
  for (int d = 0; d < nd; ++d) {
    cx += m->x[d];
    cy += m->y[d];
  }
  cx /= nd;
  cy /= nd;
  int A = 0, B = 0, C = 0;
  double best = INFINITY;
  for (int d = 0; d < nd; ++d) {
    double r = hypot(m->x[d] - cx, m->y[d] - cy);
    if (r < best) {
      best = r;
      A = d;
    }
  }
  best = -1;
  for (int d = 0; d < nd; ++d) {
    double r = hypot(m->x[d] - m->x[A], m->y[d] - m->y[A]);
    if (r > best) {
      best = r;
      B = d;
    }
  }
  double ux = m->x[B] - m->x[A], uy = m->y[B] - m->y[A], ul = hypot(ux, uy);
  best = -1;
  for (int d = 0; d < nd; ++d) {
    double r = fabs((m->x[d] - m->x[A]) * uy - (m->y[d] - m->y[A]) * ux) / ul;
    if (r > best) {
      best = r;
      C = d;
    }
  }
  q->fixed[3 * A] = q->fixed[3 * A + 1] = q->fixed[3 * A + 2] = 1;
  q->fixed[3 * B + (fabs(ux) >= fabs(uy) ? 1 : 0)] = 1;
  q->fixed[3 * B + 2] = 1;
  q->fixed[3 * C + 2] = 1;
}

static void add_item(const r2i2_mem_newton *q, double *vals, const int *dof, int k, const int *rank, const double *H);

/* The shift matrix of the modified Newton step: the stiffness of a unit isotropic
 * tension in every element (weight A0 h_e/h b_a . b_b I on node pair a, b): a Laplacian
 * on each coordinate, positive definite on the free coordinates. A step shifted by it
 * is smooth where the sheets are slack (a flat tension-field membrane has no stiffness
 * at all), unlike a step shifted by the diagonal. */
static int build_shift(r2i2_mem_newton *q)
{
  const r2i2_mem *m = q->m;
  q->nnz = q->colp[q->n];
  q->hv = calloc((size_t)q->nnz, sizeof(double));
  q->lap = calloc((size_t)q->nnz, sizeof(double));
  R2I2_CHECK(q->hv && q->lap, R2I2_MEMORY, "cannot allocate the Hessian values (%d entries)", q->nnz);
  for (int e = 0; e < m->ne; ++e) {
    const double *b = &m->eb[6 * e];
    double wt = m->ew[e] / (m->k * m->p.thickness), Hl[9][9] = {{0}};
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c) {
        double v = wt * (b[2 * a] * b[2 * c] + b[2 * a + 1] * b[2 * c + 1]);
        for (int d = 0; d < 3; ++d)
          Hl[3 * a + d][3 * c + d] = v;
      }
    add_item(q, q->lap, &m->en[3 * e], 3, &q->erank[3 * e], &Hl[0][0]);
  }
  return 0;
}

void r2i2_mem_newton_destroy(r2i2_mem_newton **pq)
{
  if (!pq || !*pq)
    return;
  r2i2_mem_newton *q = *pq;
  void *arrays[] = {q->fixed, q->lowp, q->lowi, q->colp, q->rowi, q->diag, q->erank, q->hrank, q->hv, q->lap,
                    q->x, q->xs, q->xt, q->g, q->d, q->gv, q->t, q->v, q->w, q->tan};
  for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; ++i)
    free(arrays[i]);
  r2i2_la_spd_destroy(&q->spd);
  free(q);
  *pq = NULL;
}

int r2i2_mem_newton_create(r2i2_mem *m, r2i2_mem_newton **out)
{
  *out = NULL;
  R2I2_CHECK(m->coh.n == 0, R2I2_CASE,
             "membrane: the quasi-static solver does not model cohesive seal pairs (%d here; their damage is a "
             "history, not an energy); use solver.membrane.method: explicit for cohesive seals",
             m->coh.n);
  r2i2_mem_newton *q = calloc(1, sizeof *q);
  R2I2_CHECK(q, R2I2_MEMORY, "cannot allocate the quasi-static solver");
  q->m = m;
  q->nd = m->ndof;
  q->n = 3 * m->ndof;
  size_t n = (size_t)q->n;
  q->fixed = calloc(n, 1);
  double **vec[] = {&q->x, &q->xs, &q->xt, &q->g, &q->d, &q->gv, &q->t, &q->v, &q->w, &q->tan};
  int ok = q->fixed != NULL;
  for (size_t i = 0; i < sizeof vec / sizeof vec[0]; ++i)
    ok = (*vec[i] = calloc(n, sizeof(double))) != NULL && ok;
  int rc = ok ? 0 : R2I2_MEMORY;
  if (rc < 0) {
    r2i2_mem_newton_destroy(&q);
    R2I2_FAIL(R2I2_MEMORY, "cannot allocate the quasi-static solver's vectors (%zu unknowns)", n);
  }
  int nclamped = 0;
  if (m->p.clamped)
    for (int i = 0; i < m->nn; ++i)
      if (m->p.clamped[i]) {
        int ids[2] = {m->top[i], m->bot[i]};
        for (int s = 0; s < 2; ++s)
          for (int k = 0; k < 3; ++k)
            q->fixed[3 * ids[s] + k] = 1;
        ++nclamped;
      }
  if (nclamped == 0)
    hold_rigid(q);
  q->area = m->area_p;
  rc = build_pattern(q);
  if (rc == 0)
    rc = build_shift(q);
  if (rc == 0)
    rc = r2i2_la_spd_create(q->n, q->colp, q->rowi, R2I2_LA_SPD_SUPERNODAL, &q->spd);
  if (rc < 0) {
    r2i2_mem_newton_destroy(&q);
    return r2i2_error_trace(rc, __FILE__, __LINE__, __func__);
  }
  *out = q;
  return 0;
}

/* ---- the energy, its gradient and Hessian ---- */

/* Adds the k-node item's local Hessian H (3k x 3k, row-major) into the upper triangle. */
static void add_item(const r2i2_mem_newton *q, double *vals, const int *dof, int k, const int *rank, const double *H)
{
  const int *cp = q->colp;
  const unsigned char *fx = q->fixed;
  const int s = 3 * k;
  for (int a = 0; a < k; ++a) {
    int j = dof[a], nl = q->lowp[j + 1] - q->lowp[j];
    for (int kb = 0; kb < 3; ++kb)
      for (int ka = 0; ka <= kb; ++ka)
        if (!fx[3 * j + ka] && !fx[3 * j + kb])
          vals[cp[3 * j + kb] + 3 * nl + ka] += H[(3 * a + ka) * s + 3 * a + kb];
  }
  for (int a = 0, pi = 0; a < k; ++a)
    for (int b = a + 1; b < k; ++b, ++pi) {
      int i = dof[a], j = dof[b], r = rank[pi];
      int lo = i < j ? a : b, hi = i < j ? b : a; /* local indices of the lower and the upper node */
      int nlo = dof[lo], nhi = dof[hi];
      for (int kb = 0; kb < 3; ++kb)
        for (int ka = 0; ka < 3; ++ka)
          if (!fx[3 * nlo + ka] && !fx[3 * nhi + kb])
            vals[cp[3 * nhi + kb] + 3 * r + ka] += H[(3 * lo + ka) * s + 3 * hi + kb];
    }
}

static void gather(const double *x, const int *dof, int k, double out[][3])
{
  for (int a = 0; a < k; ++a)
    for (int d = 0; d < 3; ++d)
      out[a][d] = x[3 * dof[a] + d];
}

static void scatter(double *g, const int *dof, int k, const double in[][3])
{
  for (int a = 0; a < k; ++a)
    for (int d = 0; d < 3; ++d)
      g[3 * dof[a] + d] += in[a][d];
}

/* Pi at coordinates x and pressure p; with g (and vals) also its gradient (and Hessian).
 * gv gets grad V of the pressurised volume when g is given. Returns NAN for a
 * degenerate hinge or a non-finite term. */
double r2i2_mem_newton_energy(r2i2_mem_newton *q, const double *x, double p, double *g, double *vals)
{
  const r2i2_mem *m = q->m;
  const int n = q->n;
  if (g) {
    memset(g, 0, (size_t)n * sizeof(double));
    memset(q->gv, 0, (size_t)n * sizeof(double));
  }
  if (vals)
    memset(vals, 0, (size_t)q->colp[n] * sizeof(double));
  double um = 0, ub = 0, vol = 0;
  for (int e = 0; e < m->ne; ++e) {
    const int *dof = &m->en[3 * e];
    double xe[3][3], ge[3][3], He[9][9];
    gather(x, dof, 3, xe);
    const double(*b)[2] = (const double(*)[2]) & m->eb[6 * e];
    if (g) {
      um += r2i2_mem_triangle_hessian(&m->law, xe, b, m->ew[e], ge, He);
      scatter(g, dof, 3, ge);
      if (vals)
        add_item(q, vals, dof, 3, &q->erank[3 * e], &He[0][0]);
    } else {
      double f[3][3] = {{0}};
      um += r2i2_mem_triangle(&m->law, xe, b, m->ew[e], 1.0, f, NULL, NULL, NULL);
    }
    if (m->ep[e]) { /* a face of a chamber fed at p (create refuses trapped gas): -p V */
      if (g) {
        vol += r2i2_mem_pressure_hessian(xe, 1.0, ge, He); /* -grad V, -d2V */
        for (int a = 0; a < 3; ++a)
          for (int d = 0; d < 3; ++d) {
            g[3 * dof[a] + d] += p * ge[a][d];
            q->gv[3 * dof[a] + d] -= ge[a][d];
          }
        if (vals) {
          for (int i = 0; i < 9; ++i)
            for (int j = 0; j < 9; ++j)
              He[i][j] *= p;
          add_item(q, vals, dof, 3, &q->erank[3 * e], &He[0][0]);
        }
      } else {
        double f[3][3];
        vol += r2i2_mem_pressure(xe, 0.0, f);
      }
    }
  }
  for (int h = 0; h < m->nh; ++h) {
    const int *dof = &m->hn[4 * h];
    double xh[4][3], gh[4][3], Hh[12][12];
    gather(x, dof, 4, xh);
    if (g) {
      ub += r2i2_mem_hinge_hessian(xh, m->hk[h], gh, Hh);
      scatter(g, dof, 4, gh);
      if (vals)
        add_item(q, vals, dof, 4, &q->hrank[6 * h], &Hh[0][0]);
    } else {
      double gg[4][3], th = r2i2_mem_hinge_angle(xh, gg);
      ub += 0.5 * m->hk[h] * th * th;
    }
  }
  q->vol = vol;
  if (g)
    for (int i = 0; i < n; ++i)
      if (q->fixed[i])
        g[i] = q->gv[i] = 0.0;
  if (vals) {
    double s = 0;
    int cnt = 0;
    for (int i = 0; i < n; ++i)
      if (!q->fixed[i]) {
        s += fabs(vals[q->diag[i]]);
        ++cnt;
      }
    q->dscale = cnt > 0 && s > 0 ? s / cnt : 1.0;
    for (int i = 0; i < n; ++i)
      if (q->fixed[i])
        vals[q->diag[i]] = q->dscale;
  }
  double pi = um + ub - p * vol;
  return isfinite(pi) ? pi : NAN;
}

/* y = H x with the assembled upper triangle */
void r2i2_mem_newton_hess_mult(const r2i2_mem_newton *q, const double *x, double *y)
{
  const int n = q->n;
  const double *hv = q->hv;
  memset(y, 0, (size_t)n * sizeof(double));
  for (int j = 0; j < n; ++j)
    for (int s = q->colp[j]; s < q->colp[j + 1]; ++s) {
      int i = q->rowi[s];
      y[i] += hv[s] * x[j];
      if (i != j)
        y[j] += hv[s] * x[i];
    }
}

/* Factor H + shift: R2I2_NEWTON_SHIFT_TENSION adds tau tref times the tension matrix (Newton's
 * modified Hessian), R2I2_NEWTON_SHIFT_UNIFORM tau dscale on the diagonal (the same eigenvectors
 * as H, for the eigenvalue). */
int r2i2_mem_newton_factor(r2i2_mem_newton *q, double tau, int kind, int *posdef, r2i2_mem_newton_status *st)
{
  double *vals = r2i2_la_spd_values(q->spd);
  memcpy(vals, q->hv, (size_t)q->nnz * sizeof(double));
  if (tau > 0 && kind == R2I2_NEWTON_SHIFT_TENSION)
    for (int k = 0; k < q->nnz; ++k)
      vals[k] += tau * q->tref * q->lap[k];
  else if (tau > 0)
    for (int i = 0; i < q->n; ++i)
      if (!q->fixed[i])
        vals[q->diag[i]] += tau * q->dscale;
  double t0 = r2i2_newton_clock();
  int rc = r2i2_la_spd_try_factor(q->spd, posdef, NULL);
  st->t_factor += r2i2_newton_clock() - t0;
  st->factorizations++;
  return rc;
}

int r2i2_mem_newton_apply_inverse(r2i2_mem_newton *q, const double *b, double *x, r2i2_mem_newton_status *st)
{
  double t0 = r2i2_newton_clock();
  int rc = r2i2_la_spd_solve(q->spd, b, x);
  for (int i = 0; i < q->n; ++i)
    if (q->fixed[i])
      x[i] = 0.0;
  st->t_solve += r2i2_newton_clock() - t0;
  return rc;
}

void r2i2_mem_newton_random_free(const r2i2_mem_newton *q, unsigned long seed, double *v)
{
  unsigned long s = seed;
  for (int i = 0; i < q->n; ++i) { /* a 64-bit linear congruential sequence, top 53 bits */
    s = s * 6364136223846793005ul + 1442695040888963407ul;
    v[i] = q->fixed[i] ? 0.0 : (double)(s >> 11) / 9007199254740992.0 - 0.5;
  }
}

/* The lowest eigenvalue of H (and its eigenvector in q->v) by inverse iteration with
 * the last factor: of H itself, or of H + sigma I (the same eigenvectors) when H is
 * indefinite. */
int r2i2_mem_newton_lowest_eigen(r2i2_mem_newton *q, int iters, double *lambda, r2i2_mem_newton_status *st)
{
  double t0 = r2i2_newton_clock();
  const int n = q->n;
  r2i2_mem_newton_random_free(q, 2385u, q->v); /* a fixed start: the same bits every run */
  double nv = r2i2_newton_norm2(q->v, n), lam = NAN;
  for (int i = 0; i < n; ++i)
    q->v[i] /= nv;
  for (int it = 0; it < iters; ++it) {
    R2I2_CALL(r2i2_mem_newton_apply_inverse(q, q->v, q->w, st));
    double nw = r2i2_newton_norm2(q->w, n);
    if (!(nw > 0))
      break;
    for (int i = 0; i < n; ++i)
      q->v[i] = q->w[i] / nw;
  }
  r2i2_mem_newton_hess_mult(q, q->v, q->w);
  lam = r2i2_newton_dot(q->v, q->w, n);
  *lambda = lam;
  st->t_eigen += r2i2_newton_clock() - t0;
  return 0;
}

