/* r2i2 membrane — the quasi-static solver (newton.h, docs/membrane.md "Quasi-static
 * solver"). Three parts: the pattern of the Hessian (once per model), the energy with
 * its gradient and Hessian (one pass over elements, hinges and contact pairs, the
 * kernels of hessian.h), and the path: load levels, Newton with a line search and a
 * diagonal shift at each, the stability of each equilibrium from the factorisation and
 * inverse iteration, and a branch switch along the critical mode where it is lost. */
#include "physics/membrane/newton.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/error.h"
#include "la/rotation.h"
#include "la/spd.h"
#include "physics/membrane/hessian.h"
#include "physics/membrane/mem_private.h"

struct r2i2_mem_newton {
  r2i2_mem *m;
  int nd, n;                   /* model dofs (nodes), coordinates 3 nd */
  unsigned char *fixed;        /* n: 1 = held (clamped, or a rigid-motion constraint) */
  int *lowp, *lowi;            /* node j's neighbours i < j: lowi[lowp[j] .. lowp[j+1]-1], sorted */
  int *colp, *rowi;            /* the Hessian's upper triangle, compressed columns */
  int *diag;                   /* n: where each diagonal entry is */
  int *erank, *hrank, *crank;  /* per item pair (a < b): rank of the lower node among the upper's */
  int nnz;
  double *hv;                  /* nnz: the assembled Hessian (upper triangle) */
  double *lap;                 /* nnz: the stiffness of a unit isotropic tension on the flat sheets (the shift) */
  double tref;                 /* N/m: the tension scale of the shift at the current level */
  double *x, *xs, *xt, *g, *d, *gv, *t, *v, *w, *tan;  /* n each; tan: dx/dp at the last equilibrium */
  double area;                 /* reference area under pressure, m^2 */
  double dscale;               /* mean |diagonal| of the last assembly, N/m */
  double vol;                  /* volume under pressure at the last evaluation, m^3 */
  r2i2_la_spd *spd;
  double tau;                  /* the last Newton shift */
};

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void r2i2_mem_newton_settings_default(r2i2_mem_newton_settings *s)
{
  *s = (r2i2_mem_newton_settings){1e-8, 1e-4, 40, 1.0 / 64.0, 200, 2000, 8.0, 30, NULL, NULL};
}

static void note(const r2i2_mem_newton_settings *set, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void note(const r2i2_mem_newton_settings *set, const char *fmt, ...)
{
  if (!set->note)
    return;
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  set->note(set->note_ctx, buf);
}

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
  size_t np = 3 * (size_t)m->ne + 6 * (size_t)m->nh + (size_t)m->nc, c = 0;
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
  for (int k = 0; k < m->nc && !bad; ++k) {
    int dd[2] = {m->ct[k], m->cb[k]};
    c += (size_t)item_pairs(dd, 2, &pr[c]);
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
  q->crank = malloc(((size_t)m->nc + 1) * sizeof(int));
  R2I2_CHECK(q->erank && q->hrank && q->crank, R2I2_MEMORY, "cannot allocate the item pair ranks");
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
  for (int k = 0; k < m->nc; ++k)
    q->crank[k] = rank_of(q, m->ct[k], m->cb[k]);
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
  void *arrays[] = {q->fixed, q->lowp, q->lowi, q->colp, q->rowi, q->diag, q->erank, q->hrank, q->crank, q->hv, q->lap,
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
    rc = r2i2_la_spd_create(q->n, q->colp, q->rowi, 1, &q->spd);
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
static double evaluate(r2i2_mem_newton *q, const double *x, double p, double *g, double *vals)
{
  const r2i2_mem *m = q->m;
  const int n = q->n;
  if (g) {
    memset(g, 0, (size_t)n * sizeof(double));
    memset(q->gv, 0, (size_t)n * sizeof(double));
  }
  if (vals)
    memset(vals, 0, (size_t)q->colp[n] * sizeof(double));
  double um = 0, ub = 0, uc = 0, vol = 0;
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
  if (p < 0) /* vacuum: the sheets kept apart by the explicit solver's penalty */
    for (int k = 0; k < m->nc; ++k) {
      int dt = m->ct[k], db = m->cb[k];
      double gap = x[3 * dt + 2] - x[3 * db + 2];
      if (gap >= 0)
        continue;
      uc += 0.5 * m->ck[k] * gap * gap;
      if (g) {
        g[3 * dt + 2] += m->ck[k] * gap;
        g[3 * db + 2] -= m->ck[k] * gap;
      }
      if (vals) {
        int dof[2] = {dt, db};
        double H[36] = {0};
        H[2 * 6 + 2] = H[5 * 6 + 5] = m->ck[k];
        H[2 * 6 + 5] = H[5 * 6 + 2] = -m->ck[k];
        add_item(q, vals, dof, 2, &q->crank[k], H);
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
  double pi = um + ub + uc - p * vol;
  return isfinite(pi) ? pi : NAN;
}

static double norm2(const double *a, int n)
{
  double s = 0;
  for (int i = 0; i < n; ++i)
    s += a[i] * a[i];
  return sqrt(s);
}

static double dot(const double *a, const double *b, int n)
{
  double s = 0;
  for (int i = 0; i < n; ++i)
    s += a[i] * b[i];
  return s;
}

/* y = H x with the assembled upper triangle */
static void hess_mult(const r2i2_mem_newton *q, const double *x, double *y)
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

enum { SHIFT_TENSION, SHIFT_UNIFORM };

/* Factor H + shift: SHIFT_TENSION adds tau tref times the tension matrix (Newton's
 * modified Hessian), SHIFT_UNIFORM tau dscale on the diagonal (the same eigenvectors
 * as H, for the eigenvalue). */
static int factor_shifted(r2i2_mem_newton *q, double tau, int kind, int *posdef, r2i2_mem_newton_status *st)
{
  double *vals = r2i2_la_spd_values(q->spd);
  memcpy(vals, q->hv, (size_t)q->nnz * sizeof(double));
  if (tau > 0 && kind == SHIFT_TENSION)
    for (int k = 0; k < q->nnz; ++k)
      vals[k] += tau * q->tref * q->lap[k];
  else if (tau > 0)
    for (int i = 0; i < q->n; ++i)
      if (!q->fixed[i])
        vals[q->diag[i]] += tau * q->dscale;
  double t0 = now();
  int rc = r2i2_la_spd_try_factor(q->spd, posdef, NULL);
  st->t_factor += now() - t0;
  st->factorizations++;
  return rc;
}

static int solve(r2i2_mem_newton *q, const double *b, double *x, r2i2_mem_newton_status *st)
{
  double t0 = now();
  int rc = r2i2_la_spd_solve(q->spd, b, x);
  for (int i = 0; i < q->n; ++i)
    if (q->fixed[i])
      x[i] = 0.0;
  st->t_solve += now() - t0;
  return rc;
}

/* The lowest eigenvalue of H (and its eigenvector in q->v) by inverse iteration with
 * the factor of H + sigma I (sigma = shift dscale, 0 when H itself factored). */
static int lowest_eigen(r2i2_mem_newton *q, double shift, int iters, double *lambda, r2i2_mem_newton_status *st)
{
  double t0 = now();
  const int n = q->n;
  unsigned long s = 2385u;
  for (int i = 0; i < n; ++i) { /* a fixed pseudo-random start (deterministic) */
    s = s * 6364136223846793005ul + 1442695040888963407ul;
    q->v[i] = q->fixed[i] ? 0.0 : (double)(s >> 11) / 9007199254740992.0 - 0.5;
  }
  double nv = norm2(q->v, n), lam = NAN;
  for (int i = 0; i < n; ++i)
    q->v[i] /= nv;
  for (int it = 0; it < iters; ++it) {
    R2I2_CALL(solve(q, q->v, q->w, st));
    double nw = norm2(q->w, n);
    if (!(nw > 0))
      break;
    for (int i = 0; i < n; ++i)
      q->v[i] = q->w[i] / nw;
  }
  hess_mult(q, q->v, q->w);
  lam = dot(q->v, q->w, n);
  (void)shift;
  *lambda = lam;
  st->t_eigen += now() - t0;
  return 0;
}

/* ---- Newton at one load level ---- */

typedef struct {
  int converged, iterations;
  int factored_unshifted;       /* the last Newton step's Hessian factored without a shift */
  double residual, energy;
} level_result;

static int newton_level(r2i2_mem_newton *q, double p, double pscale, double tol, int max_it,
                        const r2i2_mem_newton_settings *set, r2i2_mem_newton_status *st, level_result *lr)
{
  const int n = q->n;
  *lr = (level_result){0, 0, 0, NAN, NAN};
  q->tref = fabs(p) * sqrt(q->area > 0 ? q->area : 1e-4);
  for (int it = 0; it <= max_it; ++it) {
    double t0 = now();
    double pi = evaluate(q, q->x, p, q->g, q->hv);
    st->t_assembly += now() - t0;
    double res = norm2(q->g, n) / pscale;
    lr->residual = res;
    lr->energy = pi;
    if (!isfinite(pi) || !isfinite(res))
      return 0; /* a degenerate state: the caller cuts the step */
    if (res <= tol) {
      lr->converged = 1;
      return 0;
    }
    if (it == max_it)
      return 0;
    lr->iterations++;
    st->iterations++;
    /* the modified Hessian: the smallest tension shift (up by tens) that factors */
    double tau = q->tau > 0 ? q->tau / 4.0 : 0.0;
    int pd = 0;
    for (int tries = 0; tries < 30; ++tries) {
      if (tau > 0 && tau < 1e-8)
        tau = 1e-8;
      R2I2_CALL(factor_shifted(q, tau, SHIFT_TENSION, &pd, st));
      if (pd)
        break;
      tau = tau > 0 ? 10.0 * tau : 1e-8;
    }
    R2I2_CHECK(pd, R2I2_NUMERIC,
               "membrane quasi-static: no tension shift up to %.3g N/m makes the Hessian positive definite at %.6g Pa",
               tau * q->tref, p);
    q->tau = tau < 1e-8 ? 0.0 : tau;
    lr->factored_unshifted = q->tau == 0.0;
    for (int i = 0; i < n; ++i)
      q->t[i] = -q->g[i];
    R2I2_CALL(solve(q, q->t, q->d, st));
    double slope = dot(q->g, q->d, n);
    if (!(slope < 0))
      return 0;
    /* backtracking on Pi (Armijo), with round-off room near the minimum */
    double alpha = 1.0, eround = 1e-12 * (fabs(pi) + fabs(p * q->vol));
    /* a full step whose predicted decrease is below the energy's round-off: accepted
     * (the quadratic range, where the residual, not Pi, measures progress) */
    int accepted = -slope <= 1e-11 * (fabs(pi) + fabs(p * q->vol));
    if (accepted)
      for (int i = 0; i < n; ++i)
        q->xt[i] = q->x[i] + q->d[i];
    for (int ls = 0; ls < 40 && !accepted; ++ls) {
      for (int i = 0; i < n; ++i)
        q->xt[i] = q->x[i] + alpha * q->d[i];
      t0 = now();
      double pt = evaluate(q, q->xt, p, NULL, NULL);
      st->t_assembly += now() - t0;
      if (isfinite(pt) && pt <= pi + 1e-4 * alpha * slope + eround) {
        accepted = 1;
        break;
      }
      alpha *= 0.5;
    }
    if (!accepted)
      return 0;
    memcpy(q->x, q->xt, (size_t)n * sizeof(double));
  }
  return 0;
}

/* After a converged level (its Hessian assembled at q->x): the unshifted factorisation
 * decides stability; the lowest eigenvalue comes from inverse iteration. */
static int certify(r2i2_mem_newton *q, int eigen_iterations, r2i2_mem_newton_status *st, int *stable, double *lambda,
                   double *sigma)
{
  int pd = 0;
  R2I2_CALL(factor_shifted(q, 0.0, SHIFT_UNIFORM, &pd, st));
  *stable = pd;
  *sigma = 0.0;
  if (!pd) { /* a uniform shift that factors, for the eigenvector of H */
    double s = 1e-6;
    for (int tries = 0; tries < 30 && !pd; ++tries, s *= 4.0)
      R2I2_CALL(factor_shifted(q, s, SHIFT_UNIFORM, &pd, st));
    R2I2_CHECK(pd, R2I2_NUMERIC, "membrane quasi-static: the Hessian is too indefinite to factor with a shift");
    *sigma = s / 4.0;
  }
  *lambda = NAN;
  if (eigen_iterations > 0 || !*stable)
    R2I2_CALL(lowest_eigen(q, *sigma, eigen_iterations > 0 ? eigen_iterations : 30, lambda, st));
  return 0;
}

/* A free device's equilibrium is defined up to a rigid motion; the one written is
 * the best fit (least squares over the nodes) to the flat reference sheets, the
 * placement the explicit solver keeps for a symmetric device (no net force or moment):
 * centroids matched, then the rotation of Wahba's problem. */
static void place(const r2i2_mem_newton *q, const double *x, double *out)
{
  const r2i2_mem *m = q->m;
  const int nd = q->nd;
  if (m->p.clamped) {
    memcpy(out, x, 3 * (size_t)nd * sizeof(double));
    return;
  }
  double *ref = q->t; /* scratch: the reference positions, then the centred current ones */
  for (int i = 0; i < m->nn; ++i) {
    int ids[2] = {m->top[i], m->bot[i]};
    for (int s = 0; s < 2; ++s) {
      ref[3 * ids[s]] = m->p.xy[2 * i];
      ref[3 * ids[s] + 1] = m->p.xy[2 * i + 1];
      ref[3 * ids[s] + 2] = 0.0;
    }
  }
  double cx[3] = {0, 0, 0}, cr[3] = {0, 0, 0};
  for (int d = 0; d < nd; ++d)
    for (int k = 0; k < 3; ++k) {
      cx[k] += x[3 * d + k] / nd;
      cr[k] += ref[3 * d + k] / nd;
    }
  for (int d = 0; d < nd; ++d)
    for (int k = 0; k < 3; ++k) {
      ref[3 * d + k] -= cr[k];
      out[3 * d + k] = x[3 * d + k] - cx[k];
    }
  double R[9];
  r2i2_la_best_rotation(nd, out, ref, NULL, R);
  for (int d = 0; d < nd; ++d) {
    double u[3] = {out[3 * d], out[3 * d + 1], out[3 * d + 2]};
    for (int k = 0; k < 3; ++k)
      out[3 * d + k] = R[3 * k] * u[0] + R[3 * k + 1] * u[1] + R[3 * k + 2] * u[2] + cr[k];
  }
}

static void write_back(r2i2_mem_newton *q, const double *x, double p)
{
  r2i2_mem *m = q->m;
  place(q, x, q->w);
  x = q->w;
  for (int d = 0; d < q->nd; ++d) {
    m->x[d] = x[3 * d];
    m->y[d] = x[3 * d + 1];
    m->z[d] = x[3 * d + 2];
    m->vx[d] = m->vy[d] = m->vz[d] = 0.0;
  }
  m->ke = 0.0;
  m->contact = p < 0 && m->nc > 0;
  r2i2_mem_refresh(m, p);
}

int r2i2_mem_newton_gradient(r2i2_mem_newton *q, double p, double *grad, double *energy)
{
  const r2i2_mem *m = q->m;
  for (int d = 0; d < q->nd; ++d) {
    q->x[3 * d] = m->x[d];
    q->x[3 * d + 1] = m->y[d];
    q->x[3 * d + 2] = m->z[d];
  }
  *energy = evaluate(q, q->x, p, grad, NULL);
  return 0;
}

double r2i2_mem_newton_hessian_error(r2i2_mem_newton *q, double p, double h)
{
  const r2i2_mem *m = q->m;
  const int n = q->n;
  for (int d = 0; d < q->nd; ++d) {
    q->x[3 * d] = m->x[d];
    q->x[3 * d + 1] = m->y[d];
    q->x[3 * d + 2] = m->z[d];
  }
  unsigned long s = 7919u;
  for (int i = 0; i < n; ++i) { /* a fixed pseudo-random direction on the free coordinates */
    s = s * 6364136223846793005ul + 1442695040888963407ul;
    q->v[i] = q->fixed[i] ? 0.0 : (double)(s >> 11) / 9007199254740992.0 - 0.5;
  }
  evaluate(q, q->x, p, q->g, q->hv);
  hess_mult(q, q->v, q->w);
  for (int i = 0; i < n; ++i)
    q->xt[i] = q->x[i] + h * q->v[i];
  evaluate(q, q->xt, p, q->d, NULL);
  for (int i = 0; i < n; ++i)
    q->xt[i] = q->x[i] - h * q->v[i];
  evaluate(q, q->xt, p, q->t, NULL);
  double err = 0, ref = 0;
  for (int i = 0; i < n; ++i) {
    double fd = (q->d[i] - q->t[i]) / (2 * h);
    err = fmax(err, fabs(fd - q->w[i]));
    ref = fmax(ref, fabs(q->w[i]));
  }
  return err / ref;
}

int r2i2_mem_newton_certify(r2i2_mem_newton *q, double p, int eigen_iterations, r2i2_mem_newton_status *st)
{
  const r2i2_mem *m = q->m;
  double t_start = now();
  memset(st, 0, sizeof *st);
  st->lambda_min = NAN;
  st->p_bifurcation = NAN;
  for (int i = 0; i < q->n; ++i)
    st->unknowns += !q->fixed[i];
  for (int d = 0; d < q->nd; ++d) {
    q->x[3 * d] = m->x[d];
    q->x[3 * d + 1] = m->y[d];
    q->x[3 * d + 2] = m->z[d];
  }
  double t0 = now();
  double pi = evaluate(q, q->x, p, q->g, q->hv);
  st->t_assembly = now() - t0;
  R2I2_CHECK(isfinite(pi), R2I2_NUMERIC, "membrane: the state to certify has a non-finite energy");
  st->energy = pi;
  st->residual = norm2(q->g, q->n) / (fabs(p) * (q->area > 0 ? q->area : 1.0));
  double sigma = 0.0;
  R2I2_CALL(certify(q, eigen_iterations, st, &st->stable, &st->lambda_min, &sigma));
  st->lambda_scale = q->dscale;
  st->converged = 1;
  st->factor_nnz = r2i2_la_spd_factor_nnz(q->spd);
  st->t_total = now() - t_start;
  return 0;
}

/* The pressure work over [pa, pb] from the volumes and, where known, their slopes dV/dp
 * (cubic Hermite V(p)): W = pb Vb - pa Va - int V dp. */
static double level_work(double pa, double pb, double va, double vb, double sa, double sb)
{
  double h = pb - pa, iv = 0.5 * h * (va + vb);
  if (isfinite(sa) && isfinite(sb))
    iv += h * h / 12.0 * (sa - sb);
  return pb * vb - pa * va - iv;
}

int r2i2_mem_newton_solve(r2i2_mem_newton *q, double p, const r2i2_mem_newton_settings *set,
                          r2i2_mem_newton_status *st)
{
  r2i2_mem *m = q->m;
  const int n = q->n;
  double t_start = now();
  memset(st, 0, sizeof *st);
  st->lambda_min = NAN;
  st->p_bifurcation = NAN;
  st->unknowns = 0;
  for (int i = 0; i < n; ++i)
    st->unknowns += !q->fixed[i];
  for (int c = 0; c < m->ch.n; ++c)
    R2I2_CHECK(m->ciso[c] != CH_GAS, R2I2_CASE,
               "membrane: the quasi-static solver holds every chamber at the applied pressure; chamber %d keeps "
               "trapped gas (an inlet cut it off); use solver.membrane.method: explicit for this stage",
               c);
  for (int d = 0; d < q->nd; ++d) {
    q->x[3 * d] = m->x[d];
    q->x[3 * d + 1] = m->y[d];
    q->x[3 * d + 2] = m->z[d];
  }
  const double p0 = m->pres;
  const double pscale = fmax(fabs(p), fabs(p0)) * (q->area > 0 ? q->area : 1.0);
  R2I2_CHECK(pscale > 0 && q->area > 0, R2I2_CASE, "membrane quasi-static: no pressure and no pressurised area to load the sheets");
  double lam = 0.0, growth = 2.0;      /* load fraction reached, next ratio */
  double first = p0 == 0.0 ? set->first_fraction : 1.0; /* the first level's fraction */
  int tried_whole = first >= 1.0;
  double pl = p0, vl = NAN, sl = NAN;  /* the last equilibrium's pressure, volume, dV/dp */
  int have_tangent = 0;
  memcpy(q->xs, q->x, (size_t)n * sizeof(double));
  {
    double pi0 = evaluate(q, q->x, p0, NULL, NULL);
    R2I2_CHECK(isfinite(pi0), R2I2_NUMERIC, "membrane quasi-static: the starting state has a non-finite energy");
    vl = q->vol;
  }
  level_result lr = {0};
  while (st->load_steps + st->cut_steps < set->max_load_steps) {
    if (st->iterations >= set->max_total_iterations) {
      write_back(q, q->xs, pl);
      st->t_total = now() - t_start;
      R2I2_FAIL(R2I2_NUMERIC,
                "membrane quasi-static: %d Newton iterations (the budget) took the load only to %.6g Pa of %.6g Pa "
                "(%d load steps, %d cut); the shape at %.6g Pa is kept",
                st->iterations, pl, p, st->load_steps, st->cut_steps, pl);
    }
    double next = lam == 0.0 ? first : fmin(1.0, lam * growth);
    if (next > 1.0 - 1e-12)
      next = 1.0;
    double pn = p0 + next * (p - p0);
    /* predictor along the tangent dx/dp = H^-1 grad V of the last equilibrium */
    if (have_tangent) {
      for (int i = 0; i < n; ++i)
        q->xt[i] = q->x[i] + (pn - pl) * q->tan[i];
      double a = evaluate(q, q->x, pn, NULL, NULL), b = evaluate(q, q->xt, pn, NULL, NULL);
      if (isfinite(b) && b < a)
        memcpy(q->x, q->xt, (size_t)n * sizeof(double));
    }
    const int final = next >= 1.0;
    const double tol = final ? set->residual_tol : fmax(set->residual_tol, set->path_tol);
    /* the first level from rest finds the shape (an inextensible sheet takes nearly its
     * whole shape at any pressure): it may take several times the iterations of a step */
    const int max_it = lam == 0.0 ? 5 * set->max_iterations : set->max_iterations;
    R2I2_CALL(newton_level(q, pn, fmax(fabs(pn), 1e-3 * pscale / q->area) * q->area, tol, max_it, set, st, &lr));
    if (!lr.converged) { /* cut the step: back to the last equilibrium, a smaller ratio */
      st->cut_steps++;
      memcpy(q->x, q->xs, (size_t)n * sizeof(double));
      q->tau = 0.0;
      note(set, "membrane quasi-static: Newton did not converge at %.6g Pa in %d iterations (residual %.3e); "
                "the load step is cut",
           pn, lr.iterations, lr.residual);
      if (lam == 0.0) { /* the whole load once (a slack sheet's shape barely depends on it), then smaller */
        first = tried_whole || first >= 1.0 ? (first >= 1.0 ? set->first_fraction : first) * 0.25 : 1.0;
        tried_whole |= first >= 1.0;
        R2I2_CHECK(first > 1e-9, R2I2_NUMERIC,
                   "membrane quasi-static: no first load step converges (residual %.3e at %.6g Pa)", lr.residual, pn);
        continue;
      }
      growth = sqrt(growth);
      if (growth < 1.0 + 1e-4) {
        write_back(q, q->xs, pl);
        R2I2_FAIL(R2I2_NUMERIC,
                  "membrane quasi-static: the load path cannot be followed beyond %.6g Pa (of %.6g Pa): Newton "
                  "fails on every step from there (last residual %.3e); the shape at %.6g Pa is kept",
                  pl, p, lr.residual, pl);
      }
      continue;
    }
    /* an equilibrium: stable or not, and a branch switch where it is not */
    /* on the path, the last Newton step's unshifted LL^T (a step away from the
     * equilibrium) stands for its inertia; the final state is certified at itself */
    int stable = lr.factored_unshifted && !final && lr.iterations > 0;
    double lambda = NAN, sigma = 0.0;
    if (!stable)
      R2I2_CALL(certify(q, final ? set->eigen_iterations : 0, st, &stable, &lambda, &sigma));
    for (int sw = 0; !stable && sw < 3; ++sw) {
      if (st->bifurcations == 0)
        st->p_bifurcation = pn;
      st->bifurcations++;
      double vmax = 0, box = sqrt(q->area > 0 ? q->area : 1e-4);
      for (int i = 0; i < n; ++i)
        vmax = fmax(vmax, fabs(q->v[i]));
      double eps = 1e-3 * box / (vmax > 0 ? vmax : 1.0), best = INFINITY, pi_saddle = lr.energy;
      int way = 0;
      memcpy(q->xs, q->x, (size_t)n * sizeof(double));
      double *bestx = q->w; /* the better branch's state (w is free until the next certify) */
      for (int s = -1; s <= 1; s += 2) {
        for (int i = 0; i < n; ++i)
          q->x[i] = q->xs[i] + s * eps * q->v[i];
        q->tau = 0.0;
        level_result lb;
        R2I2_CALL(newton_level(q, pn, fmax(fabs(pn), 1e-3 * pscale / q->area) * q->area, tol, set->max_iterations,
                               set, st, &lb));
        if (lb.converged && lb.energy < best) {
          best = lb.energy;
          way = s;
          memcpy(bestx, q->x, (size_t)n * sizeof(double));
        }
      }
      if (way == 0) {
        memcpy(q->x, q->xs, (size_t)n * sizeof(double));
        note(set, "membrane quasi-static: the equilibrium at %.6g Pa is unstable (lowest eigenvalue %.3g N/m) and "
                  "neither way along its critical mode converged; the path goes on from it",
             pn, lambda);
        break;
      }
      memcpy(q->x, bestx, (size_t)n * sizeof(double));
      m->diss += pi_saddle - best; /* a snap: the energy the jump releases */
      note(set, "membrane quasi-static: at %.6g Pa the equilibrium on the path is unstable (lowest Hessian "
                "eigenvalue %.3g N/m); it leaves along the critical mode (%s side) to a state %.4g mJ lower",
           pn, lambda, way > 0 ? "+" : "-", 1e3 * (pi_saddle - best));
      double pi = evaluate(q, q->x, pn, q->g, q->hv);
      lr.energy = pi;
      lr.residual = norm2(q->g, n) / (fmax(fabs(pn), 1e-3 * pscale / q->area) * q->area);
      R2I2_CALL(certify(q, final ? set->eigen_iterations : 0, st, &stable, &lambda, &sigma));
    }
    /* the tangent and dV/dp at this equilibrium (from the factor of H when stable) */
    double vn = q->vol, sn = NAN;
    have_tangent = 0;
    if (stable) {
      R2I2_CALL(solve(q, q->gv, q->tan, st));
      sn = dot(q->gv, q->tan, n);
      have_tangent = isfinite(sn);
    }
    m->work += level_work(pl, pn, vl, vn, sl, sn);
    pl = pn;
    vl = vn;
    sl = sn;
    lam = next;
    st->load_steps++;
    st->residual = lr.residual;
    st->energy = lr.energy;
    st->stable = stable;
    st->lambda_min = lambda;
    st->lambda_scale = q->dscale;
    memcpy(q->xs, q->x, (size_t)n * sizeof(double));
    if (lr.iterations <= 2)
      growth = fmin(set->max_growth, growth * growth);
    else if (lr.iterations <= 4)
      growth = fmin(set->max_growth, growth * 1.5);
    else if (lr.iterations >= 8)
      growth = fmax(1.1, sqrt(growth));
    if (lam >= 1.0) {
      st->converged = 1;
      break;
    }
  }
  write_back(q, q->x, pl);
  st->factor_nnz = r2i2_la_spd_factor_nnz(q->spd);
  st->t_total = now() - t_start;
  if (!st->converged)
    note(set, "membrane quasi-static: the load path stopped at %.6g Pa of %.6g Pa after %d load steps", pl, p,
         st->load_steps + st->cut_steps);
  return 0;
}
