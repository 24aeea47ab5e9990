/* r2i2 membrane — the model both solvers work on (mem_private.h, docs/membrane.md
 * "Model"): from an r2i2_mem_problem, the two sheets' dofs numbered along a Hilbert curve
 * over the flat sheet, the elements (laminates where sealed, bonded heaters), the hinges,
 * the chambers, the contact and cohesive pairs, the lumped masses, the stable step and
 * the mass scaling; create and destroy. Data are structures of arrays allocated once
 * here; the force pass's packed copies are made by r2i2_mem_pack_items (forces.c). */
#include "physics/membrane/solver.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "physics/membrane/mem_private.h"

static const double STEP_SAFETY = 0.8;

void r2i2_mem_problem_default(r2i2_mem_problem *p)
{
  memset(p, 0, sizeof *p);
  p->nu = 0.3;
  p->bending = 1;
  p->bending_scale = 1.0;
  p->p_atm = R2I2_P_ATM;
  p->set = r2i2_membrane_settings_default();
}

void r2i2_mem_destroy(r2i2_mem **mp)
{
  if (!mp || !*mp)
    return;
  r2i2_mem *m = *mp;
  void *arrays[] = {m->top, m->bot, m->x, m->y, m->z, m->vx, m->vy, m->vz, m->mass, m->minv, m->en, m->eb, m->ew,
                    m->ep, m->ebot, m->eu, m->cvol, m->rv, m->crun, m->rch, m->cp6, m->hn, m->hk, m->hu, m->bd,
                    m->sp, m->si, m->ct, m->cb, m->ck, m->cu, m->pk, m->pe, m->ph,
                    m->ech, m->eo, m->ek, m->pech, m->dcan, m->ciso, m->cp, m->cv, m->cgas, m->cw, m->cp0, m->cv0, m->cs};
  for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; ++i)
    free(arrays[i]);
  r2i2_chambers_free(&m->ch);
  r2i2_coh_free(&m->coh);
  free(m->coh_new);
  free(m->fp);
  free(m->copies);
  free(m);
  *mp = NULL;
}

/* Reference shape-function gradients of triangle (a, b, c) into b6; returns the signed area. */
static double ref_gradients(const double *xy, int a, int b, int c, double *b6)
{
  double x0 = xy[2 * a], y0 = xy[2 * a + 1], x1 = xy[2 * b], y1 = xy[2 * b + 1], x2 = xy[2 * c], y2 = xy[2 * c + 1];
  double a2 = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
  b6[0] = (y1 - y2) / a2;
  b6[1] = (x2 - x1) / a2;
  b6[2] = (y2 - y0) / a2;
  b6[3] = (x0 - x2) / a2;
  b6[4] = (y0 - y1) / a2;
  b6[5] = (x1 - x0) / a2;
  return 0.5 * a2;
}

typedef struct {
  int lo, hi, tri, a, b; /* undirected key, triangle, directed edge a -> b */
} half_edge;

static int half_edge_cmp(const void *pa, const void *pb)
{
  const half_edge *a = pa, *b = pb;
  if (a->lo != b->lo)
    return a->lo < b->lo ? -1 : 1;
  if (a->hi != b->hi)
    return a->hi < b->hi ? -1 : 1;
  return a->tri < b->tri ? -1 : (a->tri > b->tri);
}

static int third_node(const int *t, int a, int b)
{
  for (int i = 0; i < 3; ++i)
    if (t[i] != a && t[i] != b)
      return t[i];
  return -1;
}

/* Interior edges with consistently oriented neighbours: fills hinge node lists (planar
 * numbering) and returns their count, or a negative code. */
static int find_hinges(const r2i2_mem_problem *p, int **quad, int **tris)
{
  int nhe = 3 * p->ntri;
  half_edge *he = malloc((size_t)nhe * sizeof *he);
  int *q = malloc((size_t)(2 * nhe + 4) * sizeof *q);
  int *tt = malloc((size_t)(nhe + 2) * sizeof *tt);
  if (!he || !q || !tt) {
    free(he);
    free(q);
    free(tt);
    R2I2_FAIL(R2I2_MEMORY, "cannot allocate the edge list of %d triangles", p->ntri);
  }
  for (int t = 0; t < p->ntri; ++t)
    for (int i = 0; i < 3; ++i) {
      int a = p->tri[3 * t + i], b = p->tri[3 * t + (i + 1) % 3];
      he[3 * t + i] = (half_edge){a < b ? a : b, a < b ? b : a, t, a, b};
    }
  qsort(he, (size_t)nhe, sizeof *he, half_edge_cmp);
  int n = 0;
  for (int i = 0; i + 1 < nhe; ++i) {
    if (he[i].lo != he[i + 1].lo || he[i].hi != he[i + 1].hi)
      continue;
    const half_edge *e1 = &he[i], *e2 = &he[i + 1];
    if (!(e1->a == e2->b && e1->b == e2->a))
      continue; /* inconsistent orientation: no hinge */
    int c = third_node(&p->tri[3 * e1->tri], e1->a, e1->b), d = third_node(&p->tri[3 * e2->tri], e1->a, e1->b);
    q[4 * n] = c;
    q[4 * n + 1] = d;
    q[4 * n + 2] = e1->a;
    q[4 * n + 3] = e1->b;
    tt[2 * n] = e1->tri;
    tt[2 * n + 1] = e2->tri;
    ++n;
    ++i;
  }
  free(he);
  *quad = q;
  *tris = tt;
  return n;
}

/* Cache-aware numbering. The force pass gathers the positions of each item's nodes and
 * scatters its forces back; with the nodes and items in mesh-generator order those
 * accesses jump over the whole node array, which leaves the cache on fine meshes. Sorting
 * nodes and items along a Hilbert curve over the flat sheet keeps an item's nodes close
 * to each other in memory and to the previous item's. */
enum { CURVE_BITS = 16 };

/* Index of cell (x, y) along the Hilbert curve over a 2^CURVE_BITS square grid */
static uint64_t hilbert_index(uint32_t x, uint32_t y)
{
  const uint32_t n = 1u << CURVE_BITS;
  uint64_t d = 0;
  for (uint32_t s = n / 2; s > 0; s /= 2) {
    uint32_t rx = (x & s) > 0, ry = (y & s) > 0;
    d += (uint64_t)s * s * ((3u * rx) ^ ry);
    if (ry == 0) { /* rotate the quadrant */
      if (rx == 1) {
        x = n - 1 - x;
        y = n - 1 - y;
      }
      uint32_t t = x;
      x = y;
      y = t;
    }
  }
  return d;
}

typedef struct {
  uint64_t key;
  int id;
} curve_item;

static int curve_item_cmp(const void *pa, const void *pb)
{
  const curve_item *a = pa, *b = pb;
  if (a->key != b->key)
    return a->key < b->key ? -1 : 1;
  return a->id < b->id ? -1 : (a->id > b->id); /* ties: the plain order */
}

/* The order along the curve of n points given by the mean of cnt planar nodes each
 * (pts[cnt*i..], stride ld): order[k] = the k-th point. box: xmin, ymin, 1/size. */
static int curve_order(const double *xy, const double box[3], int n, const int *pts, int cnt, int ld, int *order)
{
  curve_item *it = malloc((size_t)(n > 0 ? n : 1) * sizeof *it);
  R2I2_CHECK(it, R2I2_MEMORY, "cannot allocate the curve order of %d items", n);
  const double top = (double)((1u << CURVE_BITS) - 1);
  for (int i = 0; i < n; ++i) {
    double cx = 0, cy = 0;
    for (int a = 0; a < cnt; ++a) {
      int v = pts ? pts[(size_t)ld * i + a] : i;
      cx += xy[2 * v];
      cy += xy[2 * v + 1];
    }
    double u = (cx / cnt - box[0]) * box[2] * top, w = (cy / cnt - box[1]) * box[2] * top;
    u = u > 0 ? (u < top ? u : top) : 0; /* also a NaN coordinate: 0 */
    w = w > 0 ? (w < top ? w : top) : 0;
    it[i] = (curve_item){hilbert_index((uint32_t)u, (uint32_t)w), i};
  }
  qsort(it, (size_t)n, sizeof *it, curve_item_cmp);
  for (int k = 0; k < n; ++k)
    order[k] = it[k].id;
  free(it);
  return 0;
}

static int alloc_all(r2i2_mem *m, int nh_max)
{
  size_t nd = (size_t)m->ndof, ne = (size_t)m->ne, nh = (size_t)nh_max;
  m->x = calloc(nd, sizeof(double));
  m->y = calloc(nd, sizeof(double));
  m->z = calloc(nd, sizeof(double));
  m->vx = calloc(nd, sizeof(double));
  m->vy = calloc(nd, sizeof(double));
  m->vz = calloc(nd, sizeof(double));
  m->mass = calloc(nd, sizeof(double));
  m->minv = calloc(nd, sizeof(double));
  m->en = calloc(3 * ne, sizeof(int));
  m->eb = calloc(6 * ne, sizeof(double));
  m->ew = calloc(ne, sizeof(double));
  m->ep = calloc(ne, 1);
  m->ebot = calloc((size_t)m->p.ntri, sizeof(int));
  m->eu = calloc(ne, sizeof(double));
  m->hn = calloc(4 * nh + 4, sizeof(int));
  m->hk = calloc(nh + 1, sizeof(double));
  m->hu = calloc(nh + 1, sizeof(double));
  m->ct = calloc((size_t)m->nn + 1, sizeof(int));
  m->cb = calloc((size_t)m->nn + 1, sizeof(int));
  m->ck = calloc((size_t)m->nn + 1, sizeof(double));
  m->cu = calloc((size_t)m->nn + 1, sizeof(double));
  m->ech = calloc(ne + 1, sizeof(int));
  R2I2_CHECK(m->x && m->ech && m->y && m->z && m->vx && m->vy && m->vz && m->mass && m->minv && m->en && m->eb && m->ew &&
                 m->ep && m->ebot && m->eu && m->hn && m->hk && m->hu &&
                 m->ct && m->cb && m->ck && m->cu,
             R2I2_MEMORY, "cannot allocate the membrane solver (%d nodes, %d elements)", m->ndof, m->ne);
  return 0;
}

/* Cohesive pairs: every planar node of a cohesive triangle whose two sheets have their
 * own dofs; tributary area 1/3 of its cohesive triangles; penalty K (given, or 1/4 of
 * the larger stiffness bound of the pair per area, as the contact penalty); the pair
 * adds 2 K A to both nodes' stiffness bounds (the stable step includes it). */
static int build_cohesive(r2i2_mem *m, double *stiff)
{
  const r2i2_mem_problem *p = &m->p;
  const int nn = p->nnodes, nt = p->ntri;
  r2i2_coh *c = &m->coh;
  c->pair_of = malloc((size_t)nn * sizeof(int));
  double *area = calloc((size_t)nn, sizeof(double));
  R2I2_CHECK(c->pair_of && area, R2I2_MEMORY, "cannot allocate the cohesive pairs of %d nodes", nn);
  int ntc = 0;
  for (int t = 0; t < nt; ++t)
    if (p->cohesive[t]) {
      const int *v = &p->tri[3 * t];
      double b6[6], a = fabs(ref_gradients(p->xy, v[0], v[1], v[2], b6));
      for (int k = 0; k < 3; ++k)
        area[v[k]] += a / 3.0;
      m->area_p += 2.0 * a; /* the residual's scale counts them from the start (fixed: restarts) */
      ++ntc;
    }
  int np = 0;
  for (int i = 0; i < nn; ++i)
    np += area[i] > 0 && m->top[i] != m->bot[i];
  c->n = np;
  c->nt = ntc;
  size_t n1 = (size_t)np + 1, t1 = (size_t)ntc + 1;
  c->node = malloc(n1 * sizeof(int));
  c->dt = malloc(n1 * sizeof(int));
  c->db = malloc(n1 * sizeof(int));
  c->area = malloc(n1 * sizeof(double));
  c->K = malloc(n1 * sizeof(double));
  c->gc = calloc(n1, sizeof(double));
  c->smax = calloc(n1, sizeof(double));
  c->pt = calloc(n1, sizeof(r2i2_bond_point));
  c->u = calloc(n1, sizeof(double));
  c->tri = malloc(t1 * sizeof(int));
  c->etop = malloc(t1 * sizeof(int));
  c->ebot = malloc(t1 * sizeof(int));
  c->open = calloc(t1, 1);
  m->coh_new = malloc(t1 * sizeof(int));
  m->fp = calloc(3 * (size_t)m->ndof + 3, sizeof(double));
  int ok = c->node && c->dt && c->db && c->area && c->K && c->gc && c->smax && c->pt && c->u && c->tri && c->etop &&
           c->ebot && c->open && m->coh_new && m->fp;
  if (!ok) {
    free(area);
    R2I2_FAIL(R2I2_MEMORY, "cannot allocate %d cohesive pairs", np);
  }
  int q = 0;
  for (int i = 0; i < nn; ++i) {
    c->pair_of[i] = -1;
    if (!(area[i] > 0) || m->top[i] == m->bot[i])
      continue;
    c->pair_of[i] = q;
    c->node[q] = i;
    c->dt[q] = m->top[i];
    c->db[q] = m->bot[i];
    c->area[q] = area[i];
    c->K[q] = p->coh_penalty > 0 ? p->coh_penalty : 0.25 * fmax(stiff[m->top[i]], stiff[m->bot[i]]) / area[i];
    c->gc[q] = p->coh_gc ? p->coh_gc[i] : 0.0;
    c->smax[q] = p->coh_smax ? p->coh_smax[i] : 0.0;
    ++q;
  }
  for (q = 0; q < np; ++q) {
    double kA = c->K[q] * c->area[q];
    stiff[c->dt[q]] += 2.0 * kA;
    stiff[c->db[q]] += 2.0 * kA;
  }
  free(area);
  int j = 0;
  for (int t = 0; t < nt; ++t)
    if (p->cohesive[t]) {
      c->tri[j] = t;
      c->etop[j] = t;
      c->ebot[j] = m->ebot[t];
      ++j;
    }
  return 0;
}

double r2i2_mem_laminate_bending(const r2i2_mem_problem *p, int nsheets, int top, int bottom)
{
  /* layers from the bottom face up: [heater] sheet (sheet) [heater]; E t and E t z sums */
  double E[4], t[4], z[4], zc = 0, a = 0, b = 0, d = 0;
  int n = 0;
  if (bottom)
    E[n] = p->lam_E, t[n++] = p->lam_h;
  for (int k = 0; k < nsheets; ++k)
    E[n] = p->E, t[n++] = p->thickness;
  if (top)
    E[n] = p->lam_E, t[n++] = p->lam_h;
  for (int k = 0; k < n; ++k) {
    z[k] = zc + 0.5 * t[k];
    zc += t[k];
    a += E[k] * t[k];
    b += E[k] * t[k] * z[k];
  }
  const double zn = b / a;
  for (int k = 0; k < n; ++k)
    d += E[k] * (t[k] * t[k] * t[k] / 12.0 + t[k] * (z[k] - zn) * (z[k] - zn));
  return d / (1.0 - p->nu * p->nu);
}

/* Builds the chambers and their state (with an inlet, all but the inlet's start empty). */
static int build_chambers(r2i2_mem *m)
{
  const r2i2_mem_problem *p = &m->p;
  const int nt = p->ntri;
  const unsigned char *coh = p->cohesive;
  R2I2_CHECK(!coh || !p->inlet, R2I2_CASE,
             "membrane: cohesive seals need every chamber at the stage pressure (solver.membrane.chambers: connected); "
             "cohesive seals with an inlet are not built");
  {
    unsigned char *sep = NULL;
    if (coh) { /* closed cohesive triangles separate chambers */
      sep = malloc((size_t)nt);
      R2I2_CHECK(sep, R2I2_MEMORY, "cannot allocate %d triangle flags", nt);
      for (int t = 0; t < nt; ++t)
        sep[t] = (unsigned char)((p->sealed && p->sealed[t]) || coh[t]);
    }
    int rcf = r2i2_chambers_find(nt, p->tri, p->xy, sep ? sep : p->sealed, &m->ch);
    free(sep);
    R2I2_CALL(rcf);
  }
  {
    size_t nc1 = (size_t)m->ch.n + 1;
    m->ciso = calloc(nc1, 1);
    double **arr[] = {&m->cp, &m->cv, &m->cgas, &m->cw, &m->cp0, &m->cv0, &m->cs};
    int ok = m->ciso != NULL;
    for (size_t i = 0; i < sizeof arr / sizeof arr[0]; ++i)
      ok = (*arr[i] = calloc(nc1, sizeof(double))) != NULL && ok;
    R2I2_CHECK(ok, R2I2_MEMORY, "cannot allocate the state of %d chambers", m->ch.n);
  }
  /* isolated from the start: the flat sheets hold no gas (an empty pocket); the
   * atmosphere keeps its sheets together, so they share their nodes and carry no
   * pressure (docs/membrane.md, "Chambers") */
  if (p->inlet && !m->single) {
    int in = r2i2_chambers_at(&m->ch, nt, p->tri, p->xy, p->inlet[0], p->inlet[1]);
    for (int c = 0; c < m->ch.n; ++c)
      if (c != in)
        m->ciso[c] = CH_EMPTY;
  }
  return 0;
}

/* Marks the fused nodes (fz: both sheets share one dof); returns the sealed triangles' count. */
static int mark_fused(const r2i2_mem *m, unsigned char *fz)
{
  const r2i2_mem_problem *p = &m->p;
  const int nn = p->nnodes, nt = p->ntri;
  for (int t = 0; t < nt; ++t)
    if (m->ch.of_tri[t] >= 0 && m->ciso[m->ch.of_tri[t]] == CH_EMPTY)
      for (int a = 0; a < 3; ++a)
        fz[p->tri[3 * t + a]] = 1;
  for (int i = 0; i < nn; ++i)
    fz[i] |= (p->fused && p->fused[i]) || (p->clamped && p->clamped[i]);
  int nsealed = 0;
  for (int t = 0; t < nt; ++t)
    if (p->sealed && p->sealed[t]) {
      ++nsealed;
      for (int a = 0; a < 3; ++a)
        fz[p->tri[3 * t + a]] = 1;
    }
  return nsealed;
}

/* Builds the flat sheet's box for curve_order: xmin, ymin, 1/size. */
static void curve_box(const r2i2_mem_problem *p, double box[3])
{
  double bx1 = -INFINITY, by1 = -INFINITY;
  box[0] = INFINITY;
  box[1] = INFINITY;
  box[2] = 0;
  for (int i = 0; i < p->nnodes; ++i) {
    box[0] = fmin(box[0], p->xy[2 * i]);
    box[1] = fmin(box[1], p->xy[2 * i + 1]);
    bx1 = fmax(bx1, p->xy[2 * i]);
    by1 = fmax(by1, p->xy[2 * i + 1]);
  }
  box[2] = fmax(bx1 - box[0], by1 - box[1]) > 0 ? 1.0 / fmax(bx1 - box[0], by1 - box[1]) : 0.0;
}

/* Numbers the dofs along the curve, a node's bottom copy right after its top (order: workspace). */
static int number_dofs(r2i2_mem *m, const double box[3], const unsigned char *fz, int nsealed, int *order)
{
  const r2i2_mem_problem *p = &m->p;
  const int nn = p->nnodes, nt = p->ntri;
  int rco = curve_order(p->xy, box, nn, NULL, 1, 1, order);
  if (rco < 0)
    R2I2_FAIL(rco, "cannot order the %d membrane nodes", nn);
  int nd = 0;
  for (int k = 0; k < nn; ++k) {
    int i = order[k];
    m->top[i] = nd++;
    m->bot[i] = (m->single || fz[i]) ? m->top[i] : nd++;
  }
  m->ndof = nd;
  m->dcan = malloc((size_t)nd * sizeof(int));
  R2I2_CHECK(m->dcan, R2I2_MEMORY, "cannot allocate %d dof maps", nd);
  for (int i = 0, c = nn; i < nn; ++i) {
    m->dcan[m->top[i]] = i;
    if (m->bot[i] != m->top[i])
      m->dcan[m->bot[i]] = c++;
  }
  m->ne = m->single ? nt : 2 * nt - nsealed;
  return 0;
}

/* Finds the hinges and their order along the curve (horder); returns their count. */
static int order_hinges(const r2i2_mem *m, const double box[3], int **quad, int **qtri, int **horder)
{
  const r2i2_mem_problem *p = &m->p;
  int nq = 0;
  if (p->bending) {
    nq = find_hinges(p, quad, qtri);
    if (nq < 0)
      return nq;
  }
  *horder = malloc((size_t)(nq > 0 ? nq : 1) * sizeof **horder);
  int rc = *horder ? curve_order(p->xy, box, nq, *quad ? *quad + 2 : NULL, 2, 4, *horder) : R2I2_MEMORY;
  return rc < 0 ? rc : nq;
}

/* Builds the elements and lumped masses; a bonded heater adds its equivalent thickness and mass. */
static int build_elements(r2i2_mem *m)
{
  const r2i2_mem_problem *p = &m->p;
  const int nt = p->ntri;
  double h = p->thickness, rho = p->density;
  const unsigned char *cov = p->cover;
  const double hl = cov ? p->lam_E * p->lam_h / p->E : 0.0, ml = cov ? p->lam_areal_mass : 0.0;
  int e = 0;
  m->area_p = 0;
  for (int t = 0; t < nt; ++t) {
    const int *tn = &p->tri[3 * t];
    int sealed = p->sealed && p->sealed[t];
    double area = fabs(ref_gradients(p->xy, tn[0], tn[1], tn[2], &m->eb[6 * e]));
    if (!(area > 0) || !isfinite(area))
      R2I2_FAIL(R2I2_GEOMETRY, "membrane: triangle %d (nodes %d, %d, %d) has zero area; remesh", t, tn[0], tn[1],
                tn[2]);
    double he = sealed && !m->single ? 2 * h : h;
    int nlam = cov ? ((cov[t] & 1) != 0) + (sealed && !m->single && (cov[t] & 2) != 0) : 0; /* faces covered */
    for (int a = 0; a < 3; ++a)
      m->en[3 * e + a] = m->top[tn[a]];
    m->ew[e] = area * (he + nlam * hl) * m->k;
    m->ech[e] = m->ch.of_tri[t];
    m->ep[e] = !sealed && m->ech[e] >= 0 && m->ciso[m->ech[e]] != CH_EMPTY;
    if (m->ep[e])
      m->area_p += area;
    for (int a = 0; a < 3; ++a)
      m->mass[m->en[3 * e + a]] += (rho * he + nlam * ml) * area / 3.0;
    m->ebot[t] = -1;
    ++e;
  }
  if (!m->single)
    for (int t = 0; t < nt; ++t) {
      if (p->sealed && p->sealed[t])
        continue;
      const int *tn = &p->tri[3 * t];
      int rev[3] = {tn[0], tn[2], tn[1]};
      double area = fabs(ref_gradients(p->xy, rev[0], rev[1], rev[2], &m->eb[6 * e]));
      int nlam = cov && (cov[t] & 2) != 0;
      for (int a = 0; a < 3; ++a)
        m->en[3 * e + a] = m->bot[rev[a]];
      m->ew[e] = area * (h + nlam * hl) * m->k;
      m->ech[e] = m->ch.of_tri[t];
      m->ep[e] = m->ech[e] >= 0 && m->ciso[m->ech[e]] != CH_EMPTY;
      if (m->ep[e])
        m->area_p += area;
      for (int a = 0; a < 3; ++a)
        m->mass[m->en[3 * e + a]] += (rho * h + nlam * ml) * area / 3.0;
      m->ebot[t] = e;
      ++e;
    }
  return 0;
}

/* Builds the hinges along the curve: per sheet, laminate-laminate hinges once. */
static void build_hinges(r2i2_mem *m, const int *quad, const int *qtri, const int *horder, int nq)
{
  const r2i2_mem_problem *p = &m->p;
  const double h = p->thickness;
  const unsigned char *cov = p->cover;
  double d1 = p->bending_scale * p->E * h * h * h / (12.0 * (1.0 - p->nu * p->nu));
  int nh = 0;
  for (int j = 0; j < nq; ++j) {
    const int q = horder[j];
    const int *c = &quad[4 * q];
    int s1 = p->sealed && p->sealed[qtri[2 * q]], s2 = p->sealed && p->sealed[qtri[2 * q + 1]];
    double dx = p->xy[2 * c[3]] - p->xy[2 * c[2]], dy = p->xy[2 * c[3] + 1] - p->xy[2 * c[2] + 1];
    double b6[6];
    double a1 = fabs(ref_gradients(p->xy, c[0], c[2], c[3], b6)), a2 = fabs(ref_gradients(p->xy, c[1], c[3], c[2], b6));
    double kq = 2.0 * (dx * dx + dy * dy) / (a1 + a2);
    int both = s1 && s2 && !m->single;
    int nsheets = (m->single || both) ? 1 : 2;
    const int c1 = cov ? cov[qtri[2 * q]] : 0, c2 = cov ? cov[qtri[2 * q + 1]] : 0;
    for (int s = 0; s < nsheets; ++s) {
      const int *map = s == 0 ? m->top : m->bot;
      int *hq = &m->hn[4 * nh];
      hq[0] = map[c[0]];
      hq[1] = map[c[1]];
      hq[2] = map[s == 0 ? c[2] : c[3]];
      hq[3] = map[s == 0 ? c[3] : c[2]];
      double dh = both ? 8.0 * d1 : d1;
      if (c1 | c2) { /* a heater on either side: the mean of the two triangles' stacks */
        int top1 = s == 0 || both ? c1 & 1 : 0, bot1 = s == 1 || both ? c1 & 2 : 0;
        int top2 = s == 0 || both ? c2 & 1 : 0, bot2 = s == 1 || both ? c2 & 2 : 0;
        dh = 0.5 * p->bending_scale *
             (r2i2_mem_laminate_bending(p, both ? 2 : 1, top1, bot1) + r2i2_mem_laminate_bending(p, both ? 2 : 1, top2, bot2));
      }
      m->hk[nh] = kq * dh;
      ++nh;
    }
  }
  m->nh = nh;
}

/* Builds the elements' packed order: along the curve, a bottom element after its top one. */
static int order_elements(r2i2_mem *m, const double box[3], int *order)
{
  const r2i2_mem_problem *p = &m->p;
  const int nt = p->ntri;
  m->eo = malloc((size_t)(m->ne + 1) * sizeof(int));
  m->ek = malloc((size_t)(m->ne + 1) * sizeof(int));
  int rc = m->eo && m->ek ? curve_order(p->xy, box, nt, p->tri, 3, 3, order) : R2I2_MEMORY;
  if (rc < 0)
    R2I2_FAIL(rc, "cannot order the %d membrane elements", m->ne);
  for (int j = 0, k = 0; j < nt; ++j) {
    int t = order[j];
    m->eo[k++] = t;
    if (m->ebot[t] >= 0)
      m->eo[k++] = m->ebot[t];
  }
  for (int k = 0; k < m->ne; ++k)
    m->ek[m->eo[k]] = k;
  return 0;
}

/* Sets the positions at rest plus the seeded imperfection (both sheets alike). */
static void rest_positions(r2i2_mem *m)
{
  const r2i2_mem_problem *p = &m->p;
  const int nn = p->nnodes;
  double xmin = INFINITY, xmax = -INFINITY;
  for (int i = 0; i < nn; ++i) {
    xmin = fmin(xmin, p->xy[2 * i]);
    xmax = fmax(xmax, p->xy[2 * i]);
  }
  for (int i = 0; i < nn; ++i) {
    double zi = 0;
    if (p->set.imperfection != 0 && xmax > xmin && !(p->clamped && p->clamped[i]))
      zi = p->set.imperfection * cos(M_PI * (p->xy[2 * i] - 0.5 * (xmin + xmax)) / (xmax - xmin));
    int ids[2] = {m->top[i], m->bot[i]};
    for (int s = 0; s < 2; ++s) {
      m->x[ids[s]] = p->xy[2 * i];
      m->y[ids[s]] = p->xy[2 * i + 1];
      m->z[ids[s]] = zi;
    }
  }
}

/* Adds the elements' and hinges' stiffness bounds: omega^2 <= max_i sum_{e ni i} lambda_e / m_i. */
static void stiffness_bounds(const r2i2_mem *m, double *stiff)
{
  const r2i2_mem_problem *p = &m->p;
  for (int el = 0; el < m->ne; ++el) {
    double sb = 0;
    for (int j = 0; j < 6; ++j)
      sb += m->eb[6 * el + j] * m->eb[6 * el + j];
    double lam = m->ew[el] * (1.0 + 0.5 * (1.0 - p->nu)) * sb;
    for (int a = 0; a < 3; ++a)
      stiff[m->en[3 * el + a]] += lam;
  }
  for (int hh = 0; hh < m->nh; ++hh) {
    double x[4][3], g[4][3];
    const int *hq = &m->hn[4 * hh];
    for (int a = 0; a < 4; ++a) {
      x[a][0] = m->x[hq[a]];
      x[a][1] = m->y[hq[a]];
      x[a][2] = 0;
    }
    r2i2_mem_hinge_angle(x, g);
    double g2 = 0;
    for (int a = 0; a < 4; ++a)
      g2 += r2i2_mem_dot(g[a], g[a]);
    for (int a = 0; a < 4; ++a)
      stiff[hq[a]] += m->hk[hh] * g2;
  }
}

/* Sets the stable step and the step taken, scaling the masses up to reach mass_scaling. */
static void stable_step(r2i2_mem *m, const double *stiff)
{
  const int nd = m->ndof;
  double dts = INFINITY, target = m->p.set.mass_scaling, m0 = 0, m1 = 0;
  for (int d = 0; d < nd; ++d)
    if (stiff[d] > 0 && m->mass[d] > 0)
      dts = fmin(dts, STEP_SAFETY * 2.0 * sqrt(m->mass[d] / stiff[d]));
  m->dt_stable = dts;
  m->dt = dts;
  if (target > dts) {
    for (int d = 0; d < nd; ++d) {
      m0 += m->mass[d];
      double need = stiff[d] * (target / (2.0 * STEP_SAFETY)) * (target / (2.0 * STEP_SAFETY));
      if (need > m->mass[d])
        m->mass[d] = need;
      m1 += m->mass[d];
    }
    m->dt = target;
    m->added_mass = m1 / m0 - 1.0;
  }
}

/* Builds the contact pairs and the step with contact on (a pair adds 2 k_c to both nodes). */
static void contact_pairs(r2i2_mem *m, const double *stiff)
{
  m->nc = 0;
  for (int i = 0; i < m->nn; ++i)
    if (m->top[i] != m->bot[i]) {
      m->ct[m->nc] = m->top[i];
      m->cb[m->nc] = m->bot[i];
      m->ck[m->nc] = 0.25 * fmax(stiff[m->top[i]], stiff[m->bot[i]]);
      m->nc++;
    }
  m->dt_contact = m->dt;
  for (int q = 0; q < m->nc; ++q)
    for (int s2 = 0; s2 < 2; ++s2) {
      int d = s2 ? m->cb[q] : m->ct[q];
      if (m->mass[d] > 0)
        m->dt_contact = fmin(m->dt_contact, STEP_SAFETY * 2.0 * sqrt(m->mass[d] / (stiff[d] + 2.0 * m->ck[q])));
    }
}

/* Sets the inverse masses (0 where clamped) and the starting forces, pressures and energies. */
static int start_state(r2i2_mem *m)
{
  const r2i2_mem_problem *p = &m->p;
  for (int d = 0; d < m->ndof; ++d)
    m->minv[d] = m->mass[d] > 0 ? 1.0 / m->mass[d] : 0.0;
  if (p->clamped)
    for (int i = 0; i < m->nn; ++i)
      if (p->clamped[i])
        m->minv[m->top[i]] = m->minv[m->bot[i]] = 0.0;
  R2I2_CHECK(isfinite(m->dt) && m->dt > 0, R2I2_NUMERIC, "no stable step: the mesh has no element with stiffness");
  m->hist_every = 10;
  r2i2_mem_element_forces(m, 0.0, 0, 0.0);
  for (int c = 0; c < m->ch.n; ++c)
    if (m->ciso[c] == CH_EMPTY)
      m->cp[c] = -p->p_atm;
  r2i2_mem_sum_energy(m);
  return 0;
}

/* The model from m->p, phase by phase: arrays in m are freed by r2i2_mem_destroy (also after
 * a failure), the workspaces here. */
static int build(r2i2_mem *m)
{
  const r2i2_mem_problem *p = &m->p;
  const int nn = p->nnodes, nt = p->ntri;
  int rc = 0, nsealed = 0, nq = 0;
  unsigned char *fz = NULL;
  int *order = NULL, *quad = NULL, *qtri = NULL, *horder = NULL;
  double *stiff = NULL, box[3];
  m->nn = nn;
  m->single = p->single_sheet;
  m->law = (r2i2_mem_law){p->nu, p->set.wrinkles == R2I2_WRINKLE_TENSION_FIELD};
  m->k = p->E / (1.0 - p->nu * p->nu);
  m->top = malloc((size_t)nn * sizeof(int));
  m->bot = malloc((size_t)nn * sizeof(int));
  R2I2_CALL_GOTO(rc, fail, build_chambers(m));
  fz = calloc((size_t)nn, 1);
  R2I2_CHECK_GOTO(rc, fail, m->top && m->bot && fz, R2I2_MEMORY, "cannot allocate %d node maps", nn);
  nsealed = mark_fused(m, fz);
  curve_box(p, box);
  order = malloc((size_t)(nn > nt ? nn : nt) * sizeof *order);
  R2I2_CHECK_GOTO(rc, fail, order, R2I2_MEMORY, "cannot order the %d membrane nodes", nn);
  R2I2_CALL_GOTO(rc, fail, number_dofs(m, box, fz, nsealed, order));
  R2I2_CALL_GOTO(rc, fail, order_hinges(m, box, &quad, &qtri, &horder));
  nq = rc;
  R2I2_CALL_GOTO(rc, fail, alloc_all(m, 2 * nq));
  R2I2_CALL_GOTO(rc, fail, build_elements(m));
  build_hinges(m, quad, qtri, horder, nq);
  R2I2_CALL_GOTO(rc, fail, order_elements(m, box, order));
  rest_positions(m);
  R2I2_CALL_GOTO(rc, fail, r2i2_mem_pack_items(m));
  stiff = calloc((size_t)m->ndof, sizeof(double));
  R2I2_CHECK_GOTO(rc, fail, stiff, R2I2_MEMORY, "cannot allocate %d stiffness bounds", m->ndof);
  stiffness_bounds(m, stiff);
  if (p->cohesive && !m->single)
    R2I2_CALL_GOTO(rc, fail, build_cohesive(m, stiff));
  stable_step(m, stiff);
  contact_pairs(m, stiff);
  R2I2_CALL_GOTO(rc, fail, start_state(m));
fail:
  free(stiff);
  free(horder);
  free(qtri);
  free(quad);
  free(order);
  free(fz);
  return rc;
}

int r2i2_mem_set_inlet(r2i2_mem *m, const double *inlet)
{
  const r2i2_mem_problem *p = &m->p;
  R2I2_CHECK(!inlet || m->coh.n == 0, R2I2_CASE,
             "membrane: cohesive seals with an inlet (isolated chambers) are not built; use chambers: connected");
  int in = inlet ? r2i2_chambers_at(&m->ch, p->ntri, p->tri, p->xy, inlet[0], inlet[1]) : -1;
  m->any_iso = 0;
  for (int c = 0; c < m->ch.n; ++c) {
    if (m->ciso[c] == CH_EMPTY)
      continue; /* an empty pocket stays one: its sheets share their nodes */
    int iso = inlet && c != in && !m->single;
    if (iso && !m->ciso[c])
      m->cgas[c] = (m->cp[c] + p->p_atm) * (m->cv[c] > 0 ? m->cv[c] : 0.0);
    m->ciso[c] = iso ? CH_GAS : CH_FED;
    m->any_iso |= iso;
  }
  r2i2_mem_element_forces(m, m->pres, 0, 0.0);
  return 0;
}

int r2i2_mem_chambers(const r2i2_mem *m) { return m->ch.n; }
const int *r2i2_mem_chamber_of(const r2i2_mem *m) { return m->ch.of_tri; }

void r2i2_mem_chamber_get(const r2i2_mem *m, int c, r2i2_mem_chamber *out)
{
  memset(out, 0, sizeof *out);
  if (c < 0 || c >= m->ch.n)
    return;
  *out = (r2i2_mem_chamber){m->ciso[c] != CH_FED, m->ciso[c] == CH_EMPTY, m->cv[c], m->cp[c], m->cgas[c], m->cw[c],
                            m->ch.area[c]};
}

/* bytes of src (NULL: none) copied to *block, which moves on; the copy, or NULL */
static const void *copy_into(char **block, const void *src, size_t bytes)
{
  if (!src)
    return NULL;
  void *dst = memcpy(*block, src, bytes);
  *block += bytes;
  return dst;
}

/* m->p's arrays pointed at copies in one block (doubles, then ints, then bytes, so each
 * piece is aligned for its type): the caller's arrays need not outlive create. */
static int copy_arrays(r2i2_mem *m)
{
  r2i2_mem_problem *p = &m->p;
  size_t nn = (size_t)p->nnodes, nt = (size_t)p->ntri;
  size_t total = (2 + (p->coh_gc ? 1 : 0) + (p->coh_smax ? 1 : 0)) * nn * sizeof(double) + 3 * nt * sizeof(int) +
                 (p->sealed ? nt : 0) + (p->fused ? nn : 0) + (p->clamped ? nn : 0) + (p->cohesive ? nt : 0);
  char *block = malloc(total);
  R2I2_CHECK(block, R2I2_MEMORY, "cannot copy the membrane mesh (%d nodes, %d triangles)", p->nnodes, p->ntri);
  m->copies = block;
  p->xy = copy_into(&block, p->xy, 2 * nn * sizeof(double));
  p->coh_gc = copy_into(&block, p->coh_gc, nn * sizeof(double));
  p->coh_smax = copy_into(&block, p->coh_smax, nn * sizeof(double));
  p->tri = copy_into(&block, p->tri, 3 * nt * sizeof(int));
  p->sealed = copy_into(&block, p->sealed, nt);
  p->fused = copy_into(&block, p->fused, nn);
  p->clamped = copy_into(&block, p->clamped, nn);
  p->cohesive = copy_into(&block, p->cohesive, nt);
  return 0;
}

int r2i2_mem_create(const r2i2_mem_problem *p, r2i2_mem **out)
{
  *out = NULL;
  R2I2_CHECK(p->nnodes > 2 && p->ntri > 0 && p->xy && p->tri, R2I2_INTERNAL, "membrane: empty mesh");
  R2I2_CHECK(p->E > 0 && p->thickness > 0 && p->density > 0 && p->nu >= 0 && p->nu < 0.5, R2I2_CASE,
             "membrane: sheet needs E > 0, thickness > 0, density > 0 and 0 <= nu < 0.5 (got E = %g Pa, h = %g m, "
             "rho = %g kg/m^3, nu = %g)",
             p->E, p->thickness, p->density, p->nu);
  R2I2_CHECK(!p->cover || (p->lam_E > 0 && p->lam_h > 0 && p->lam_areal_mass >= 0), R2I2_CASE,
             "membrane: a bonded heater needs E > 0, thickness > 0 and areal mass >= 0 (got E = %g Pa, h = %g m, "
             "%g kg/m^2)",
             p->lam_E, p->lam_h, p->lam_areal_mass);
  r2i2_mem *m = calloc(1, sizeof *m);
  R2I2_CHECK(m, R2I2_MEMORY, "cannot allocate the membrane solver");
  m->p = *p;
  if (m->p.set.threads < 1)
    m->p.set.threads = 1;
  int rc = copy_arrays(m);
  if (rc < 0) {
    free(m);
    return rc;
  }
  r2i2_mem_simd(m, 1);
  rc = build(m);
  m->p.inlet = NULL; /* read by build only (then the chambers' state, r2i2_mem_set_inlet) */
  m->p.cover = NULL; /* read by build only: in the element stiffnesses and masses */
  if (rc < 0) {
    r2i2_mem_destroy(&m);
    return rc;
  }
  *out = m;
  return 0;
}
