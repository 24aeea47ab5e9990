/* r2i2 membrane — the explicit two-sheet solver (see solver.h and docs/membrane.md).
 *
 * Data are structures of arrays allocated once in create. A step is a few loops with
 * no allocation: the positions advance and are packed, elements and hinges add their
 * nodal forces into the dofs' sums (each thread its own part of the items; the dofs on
 * the parts' borders through slots summed afterwards, every sum in one fixed order, so
 * the result does not depend on the number of OpenMP threads), and the velocities are
 * updated by central differences. */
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
  p->set = (r2i2_membrane_settings){R2I2_DAMPING_KINETIC, R2I2_WRINKLE_RESOLVED, 0, 0.02, 1e-6, 1e-8, 1e-5, 2000000, 1,
                                    R2I2_CHAMBERS_CONNECTED, 1, 0, R2I2_MEMBRANE_EXPLICIT, 1, 1};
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

static void gather_x(const r2i2_mem *m, const int *n, int cnt, double x[][3])
{
  for (int a = 0; a < cnt; ++a) {
    x[a][0] = m->x[n[a]];
    x[a][1] = m->y[n[a]];
    x[a][2] = m->z[n[a]];
  }
}

static double element_volume(const r2i2_mem *m, int e)
{
  double x[3][3], f[3][3];
  gather_x(m, &m->en[3 * e], 3, x);
  return r2i2_mem_pressure(x, 0.0, f);
}

/* Chamber pressures at applied pressure p: the connected chambers take p, the isolated
 * ones the pressure of their gas at their volume in the current positions. */
static void chamber_pressures(r2i2_mem *m, double p)
{
  const int nch = m->ch.n;
  for (int c = 0; c < nch; ++c)
    if (!m->ciso[c])
      m->cp[c] = p;
  if (!m->any_iso) /* no chamber with gas */
    return;
  double *v = m->cs; /* chamber volumes at the current positions */
  for (int c = 0; c < nch; ++c)
    v[c] = 0;
  for (int e = 0; e < m->ne; ++e)
    if (m->ep[e] && m->ech[e] >= 0 && m->ciso[m->ech[e]] == CH_GAS)
      v[m->ech[e]] += element_volume(m, e);
  for (int c = 0; c < nch; ++c)
    if (m->ciso[c] == CH_GAS)
      m->cp[c] = r2i2_chamber_gauge(m->cgas[c], v[c], m->p.p_atm);
}

/* What the item loops of the force pass read and write (element_forces). */
typedef struct {
  const double *pk;                /* the positions (pk) */
  double *pf, *eu, *hu, *cvol, *rv; /* pf: the forces, pk again (the offsets mem_elem.t) */
  const mem_elem *pe;
  const mem_hinge *ph;
  const double *cp, *cp6;
  const int *ech, *crun;
  r2i2_mem_law law;
  double p;
  int ne, nh;
} force_ctx;

enum { L = R2I2_MEM_HL, FBLK = 64 }; /* lanes; blocks per call of the item loops */

/* The moves between the dofs' lines in pk and the lanes of the kernels: gather_lanes
 * x[d][l] = pk[PK idx[l] + d] (d < 3), scatter_lanes pf[off[a][l] + d] += y[a][d][l]
 * lane after lane (l < cnt; a lane's own dofs are distinct, so the sums of every dof
 * are in item order as in the scalar loops). With GCC >= 12 or clang they are whole
 * 32-byte lines and 4 x 4 transposes in registers (vector extensions: the same moves in
 * any instruction set, two 16-byte halves without AVX), where GCC's scalar loops stored
 * the lanes one double at a time and the kernels' vector loads could not take them from
 * the store buffer; the fourth double of a line is not used (its sum adds 0). Moves
 * only: the same bits either way. */
#if defined(__clang__) || (defined(__GNUC__) && __GNUC__ >= 12)
typedef double v4d __attribute__((vector_size(32)));
_Static_assert(L == 4, "the transposes are written for 4 lanes");
static inline __attribute__((always_inline)) void gather_lanes(const double *restrict pk, const int idx[L],
                                                               double x[3][L])
{
  v4d r0, r1, r2, r3;
  memcpy(&r0, &pk[PK * idx[0]], sizeof r0);
  memcpy(&r1, &pk[PK * idx[1]], sizeof r1);
  memcpy(&r2, &pk[PK * idx[2]], sizeof r2);
  memcpy(&r3, &pk[PK * idx[3]], sizeof r3);
  v4d t0 = __builtin_shufflevector(r0, r1, 0, 4, 2, 6), t1 = __builtin_shufflevector(r0, r1, 1, 5, 3, 7);
  v4d t2 = __builtin_shufflevector(r2, r3, 0, 4, 2, 6), t3 = __builtin_shufflevector(r2, r3, 1, 5, 3, 7);
  v4d cx = __builtin_shufflevector(t0, t2, 0, 1, 4, 5), cy = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
  v4d cz = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
  memcpy(x[0], &cx, sizeof cx);
  memcpy(x[1], &cy, sizeof cy);
  memcpy(x[2], &cz, sizeof cz);
}

/* o[j][l] = q[l][j] for j < 8: two 32-byte loads per lane and two 4 x 4 transposes */
static inline __attribute__((always_inline)) void gather8_lanes(const double *const q[L], double o[8][L])
{
  for (int h = 0; h < 2; ++h) {
    v4d r0, r1, r2, r3;
    memcpy(&r0, q[0] + 4 * h, sizeof r0);
    memcpy(&r1, q[1] + 4 * h, sizeof r1);
    memcpy(&r2, q[2] + 4 * h, sizeof r2);
    memcpy(&r3, q[3] + 4 * h, sizeof r3);
    v4d t0 = __builtin_shufflevector(r0, r1, 0, 4, 2, 6), t1 = __builtin_shufflevector(r0, r1, 1, 5, 3, 7);
    v4d t2 = __builtin_shufflevector(r2, r3, 0, 4, 2, 6), t3 = __builtin_shufflevector(r2, r3, 1, 5, 3, 7);
    v4d c0 = __builtin_shufflevector(t0, t2, 0, 1, 4, 5), c1 = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
    v4d c2 = __builtin_shufflevector(t0, t2, 2, 3, 6, 7), c3 = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
    memcpy(o[4 * h], &c0, sizeof c0);
    memcpy(o[4 * h + 1], &c1, sizeof c1);
    memcpy(o[4 * h + 2], &c2, sizeof c2);
    memcpy(o[4 * h + 3], &c3, sizeof c3);
  }
}

/* o[l] = v[l]: built in a register and stored whole (so that a vector load takes it
 * from the store buffer) */
static inline __attribute__((always_inline)) void lanes_set(double o[L], double v0, double v1, double v2, double v3)
{
  v4d r = {v0, v1, v2, v3};
  memcpy(o, &r, sizeof r);
}

static inline __attribute__((always_inline)) void scatter_lanes(double *restrict pf, int na, const int off[][L],
                                                                const double y[][3][L], int cnt)
{
  v4d r[4][L], zero = {0, 0, 0, 0};
  for (int a = 0; a < na; ++a) {
    v4d cx, cy, cz;
    memcpy(&cx, y[a][0], sizeof cx);
    memcpy(&cy, y[a][1], sizeof cy);
    memcpy(&cz, y[a][2], sizeof cz);
    v4d t0 = __builtin_shufflevector(cx, cy, 0, 4, 2, 6), t1 = __builtin_shufflevector(cx, cy, 1, 5, 3, 7);
    v4d t2 = __builtin_shufflevector(cz, zero, 0, 4, 2, 6), t3 = __builtin_shufflevector(cz, zero, 1, 5, 3, 7);
    r[a][0] = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
    r[a][1] = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
    r[a][2] = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
    r[a][3] = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
  }
  for (int l = 0; l < cnt; ++l)
    for (int a = 0; a < na; ++a) {
      double *o = &pf[off[a][l]];
      v4d s;
      memcpy(&s, o, sizeof s);
      s += r[a][l];
      memcpy(o, &s, sizeof s);
    }
}
#else
static inline void gather8_lanes(const double *const q[L], double o[8][L])
{
  for (int l = 0; l < L; ++l)
    for (int j = 0; j < 8; ++j)
      o[j][l] = q[l][j];
}

static inline void lanes_set(double o[L], double v0, double v1, double v2, double v3)
{
  o[0] = v0;
  o[1] = v1;
  o[2] = v2;
  o[3] = v3;
}

static inline void gather_lanes(const double *restrict pk, const int idx[L], double x[3][L])
{
  for (int l = 0; l < L; ++l)
    for (int d = 0; d < 3; ++d)
      x[d][l] = pk[PK * idx[l] + d];
}

static inline void scatter_lanes(double *restrict pf, int na, const int off[][L], const double y[][3][L], int cnt)
{
  for (int l = 0; l < cnt; ++l)
    for (int a = 0; a < na; ++a)
      for (int d = 0; d < 3; ++d)
        pf[off[a][l] + d] += y[a][d][l];
}
#endif

/* Element volume v of chamber ch into the chunk's runs of one chamber (elem_blocks):
 * a new chamber closes the current run (rv[r]) and starts the next. */
static inline __attribute__((always_inline)) void volume_run_add(int ch, double v, int *cur, int *r, double *acc,
                                                                 double *restrict rv)
{
  if (ch != *cur) {
    rv[(*r)++] = *acc;
    *cur = ch;
    *acc = 0;
  }
  *acc += v;
}

/* Elements of blocks b0..b1-1 (L elements a block, the last one padded): chunk
 * b0 / FBLK (b1 - b0 <= FBLK), whose volume sums it writes (cvol, rv) */
static inline __attribute__((always_inline)) void elem_blocks(const force_ctx *cx, int b0, int b1)
{
  const double *restrict pk = cx->pk, *restrict cp = cx->cp, *restrict cp6 = cx->cp6;
  double *restrict pf = cx->pf, *restrict eu = cx->eu, *restrict rv = cx->rv;
  const mem_elem *restrict pe = cx->pe;
  const int *restrict ech = cx->ech;
  const r2i2_mem_law law = cx->law;
  const double p = cx->p, p6 = p / 6.0;
  const int ne = cx->ne;
  /* the chunk's volume and its runs of one chamber, added up element by element */
  int r = cx->crun[b0 / FBLK], cur = ech[L * b0];
  double vs = 0, acc = 0;
  for (int eb = b0; eb < b1; ++eb) {
    const int e0 = L * eb, cnt = ne - e0 < L ? ne - e0 : L;
    double f[3][3][L];
    int idx[3][L], tg[3][L];
    for (int l = 0; l < L; ++l) {
      const mem_elem *el = &pe[e0 + (l < cnt ? l : 0)]; /* padding lanes repeat the first */
      for (int a = 0; a < 3; ++a) {
        idx[a][l] = el->n[a];
        tg[a][l] = el->t[a];
      }
    }
    if (!law.tension_field) { /* the taut law: L elements at once */
      double x[3][3][L], bw[8][L], c[L], u[L], v[L], cl[L];
      int pres[L];
      for (int a = 0; a < 3; ++a)
        gather_lanes(pk, idx[a], x[a]);
      /* b[0..5] and w of mem_elem lie together: bw[2a+k] = b[a][k], bw[6] = w (bw[7]
       * the next 8 bytes, not used) */
      const double *q[L];
      for (int l = 0; l < L; ++l) {
        const int e = e0 + (l < cnt ? l : 0);
        q[l] = pe[e].b;
        pres[l] = pe[e].pres;
        cl[l] = ech[e] >= 0 ? cp6[ech[e]] : p6; /* -1: opened cohesive */
      }
      gather8_lanes(q, bw);
      lanes_set(c, cl[0], cl[1], cl[2], cl[3]);
      r2i2_mem_triangle_lanes(law.nu, x, (const double(*)[2][L])bw, bw[6], c, pres, f, u, v);
      if (cnt == L && ech[e0] == cur && ech[e0 + 1] == cur && ech[e0 + 2] == cur && ech[e0 + 3] == cur) {
        memcpy(&eu[e0], u, sizeof u); /* the common block: all in the current run */
        for (int l = 0; l < L; ++l) {
          vs += v[l];
          acc += v[l];
        }
      } else
        for (int l = 0; l < cnt; ++l) {
          eu[e0 + l] = u[l];
          vs += v[l];
          volume_run_add(ech[e0 + l], v[l], &cur, &r, &acc, rv);
        }
    } else {
      memset(f, 0, sizeof f); /* (the padding lanes: scatter_lanes moves whole lines) */
      for (int l = 0; l < cnt; ++l) {
        const int e = e0 + l;
        const mem_elem *el = &pe[e];
        double x[3][3], fe[3][3] = {{0}}, b[3][2];
        for (int a = 0; a < 3; ++a) {
          const double *q = &pk[PK * el->n[a]];
          x[a][0] = q[0];
          x[a][1] = q[1];
          x[a][2] = q[2];
          b[a][0] = el->b[2 * a];
          b[a][1] = el->b[2 * a + 1];
        }
        eu[e] = r2i2_mem_triangle(&law, x, b, el->w, 1.0, fe, NULL, NULL, NULL);
        double ve = el->pres ? r2i2_mem_pressure(x, ech[e] >= 0 ? cp[ech[e]] : p, fe) : 0.0;
        vs += ve;
        volume_run_add(ech[e], ve, &cur, &r, &acc, rv);
        for (int a = 0; a < 3; ++a)
          for (int d = 0; d < 3; ++d)
            f[a][d][l] = fe[a][d];
      }
    }
    scatter_lanes(pf, 3, tg, f, cnt);
  }
  rv[r] = acc;
  cx->cvol[b0 / FBLK] = vs;
}

/* Hinges of blocks b0..b1-1 (L hinges a block, the last one padded) */
static inline __attribute__((always_inline)) void hinge_blocks(const force_ctx *cx, int b0, int b1)
{
  const double *restrict pk = cx->pk;
  double *restrict pf = cx->pf, *restrict hu = cx->hu;
  const mem_hinge *restrict ph = cx->ph;
  const int nh = cx->nh;
  for (int hb = b0; hb < b1; ++hb) {
    const int h0 = L * hb, cnt = nh - h0 < L ? nh - h0 : L;
    double x[4][3][L], g[4][3][L], y[4][3][L], th[L], k[L], cf[L], kl[L];
    int idx[4][L], tg[4][L];
    for (int l = 0; l < L; ++l) {
      const mem_hinge *hg = &ph[h0 + (l < cnt ? l : 0)]; /* padding lanes repeat the first */
      kl[l] = hg->k;
      for (int a = 0; a < 4; ++a) {
        idx[a][l] = hg->n[a];
        tg[a][l] = hg->t[a];
      }
    }
    lanes_set(k, kl[0], kl[1], kl[2], kl[3]);
    for (int a = 0; a < 4; ++a)
      gather_lanes(pk, idx[a], x[a]);
    r2i2_mem_hinge_angle_lanes(x, th, g);
    for (int l = 0; l < L; ++l)
      cf[l] = -k[l] * th[l];
    for (int a = 0; a < 4; ++a)
      for (int d = 0; d < 3; ++d)
        for (int l = 0; l < L; ++l)
          y[a][d][l] = cf[l] * g[a][d][l];
    for (int l = 0; l < cnt; ++l)
      hu[h0 + l] = 0.5 * k[l] * th[l] * th[l];
    scatter_lanes(pf, 4, tg, y, cnt);
  }
}

/* The item loops for the baseline instruction set and, on x86-64 with GCC or clang, for
 * AVX2 (4 lanes in one register), chosen at run time (r2i2_mem_simd). Both do the same
 * IEEE operations in the same order (AVX2 without FMA; C17 mode does not contract), so
 * they give the same bits (test_membrane_lanes): the speed depends on the CPU, the
 * results do not. */
typedef void (*blocks_fn)(const force_ctx *, int, int);
static void elem_blocks_base(const force_ctx *cx, int b0, int b1) { elem_blocks(cx, b0, b1); }
static void hinge_blocks_base(const force_ctx *cx, int b0, int b1) { hinge_blocks(cx, b0, b1); }
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define R2I2_MEM_AVX2 1
__attribute__((target("avx2"))) static void elem_blocks_avx2(const force_ctx *cx, int b0, int b1)
{
  elem_blocks(cx, b0, b1);
}
__attribute__((target("avx2"))) static void hinge_blocks_avx2(const force_ctx *cx, int b0, int b1)
{
  hinge_blocks(cx, b0, b1);
}
#endif

int r2i2_mem_simd(r2i2_mem *m, int mode)
{
  m->avx2 = 0;
#ifdef R2I2_MEM_AVX2
  if (mode != 0) {
    __builtin_cpu_init();
    m->avx2 = __builtin_cpu_supports("avx2") ? 1 : 0;
  }
#else
  (void)mode;
#endif
  return m->avx2;
}

/* Element and hinge forces into the force half of pk (pf: fx fy fz of dof d at
 * pf[PK d]) at applied pressure p (chamber pressures from chamber_pressures); per-item
 * energies (eu, hu, cu) and the enclosed volume. With advance, the positions first move
 * by dt v (the position update of the step, in the same pass as their packing). The hot
 * loop works on packed copies: node positions in pk (x y z . fx fy fz . per dof), element
 * and hinge data in pe, ph, dofs and items along one Hilbert curve (curve_order) so that
 * neighbours are visited together and lie close in memory, L items at a time
 * (elem_blocks, hinge_blocks). Each thread runs one part of the items (pack_items) and
 * adds their forces into the sums of the dofs only its part touches; the border dofs'
 * slots are summed afterwards, in the same order: the sums do not depend on the number
 * of threads. The volume is summed per chunk of elements in the element loop (cvol,
 * rv), the energy sums are left to sum_energy (the relaxation needs them only near
 * convergence). */
static void element_forces(r2i2_mem *m, double p, int advance, double dt)
{
  chamber_pressures(m, p);
  const int nd = m->ndof, ne = m->ne, nh = m->nh, nt = m->p.set.threads, nch = m->ch.n;
  const int np = m->nparts, nb = m->nbd, nbs = m->nbslot;
  double *restrict pk = m->pk; /* dof d: position at PK d, force sums at PK d + 4 */
  const int *restrict bd = m->bd, *restrict sp = m->sp, *restrict si = m->si;
  double *restrict xs = m->x, *restrict ys = m->y, *restrict zs = m->z;
  const double *restrict vx = m->vx, *restrict vy = m->vy, *restrict vz = m->vz;
  const mem_elem *restrict pe = m->pe;
  const double *restrict cp = m->cp;
  const int *restrict ech = m->pech; /* packed order */
  for (int c = 0; c < nch; ++c)
    m->cp6[c] = m->cp[c] / 6.0;
  const force_ctx cx = {m->pk, m->pk,  m->eu,   m->hu,   m->cvol, m->rv, m->pe, m->ph,
                        m->cp, m->cp6, ech,     m->crun, m->law,  p,     ne,    nh};
  blocks_fn efn = elem_blocks_base, hfn = hinge_blocks_base;
#ifdef R2I2_MEM_AVX2
  if (m->avx2) {
    efn = elem_blocks_avx2;
    hfn = hinge_blocks_avx2;
  }
#endif
  const int nhb = (nh + L - 1) / L, neb = (ne + L - 1) / L; /* blocks of L items */
  const int nhc = (nhb + FBLK - 1) / FBLK, nec = (neb + FBLK - 1) / FBLK; /* calls of FBLK blocks */
#pragma omp parallel num_threads(nt)
  {
#pragma omp for schedule(static) nowait
    for (int s = 0; s < nbs; ++s) {
      double *o = &pk[PK * (size_t)nd + 4 * (size_t)s];
      o[0] = o[1] = o[2] = o[3] = 0.0;
    }
#pragma omp for schedule(static)
    for (int d = 0; d < nd; ++d) {
      double *q = &pk[PK * d];
      if (advance) { /* the position update x += dt v of r2i2_mem_relax */
        xs[d] += dt * vx[d];
        ys[d] += dt * vy[d];
        zs[d] += dt * vz[d];
      }
      q[0] = xs[d];
      q[1] = ys[d];
      q[2] = zs[d];
      q[4] = q[5] = q[6] = 0.0;
    }
#pragma omp for schedule(static)
    for (int t = 0; t < np; ++t) { /* part t: its element chunks, then its hinge chunks */
      for (int c = (int)((long)t * nec / np); c < (int)((long)(t + 1) * nec / np); ++c)
        efn(&cx, FBLK * c, FBLK * (c + 1) < neb ? FBLK * (c + 1) : neb);
      for (int c = (int)((long)t * nhc / np); c < (int)((long)(t + 1) * nhc / np); ++c)
        hfn(&cx, FBLK * c, FBLK * (c + 1) < nhb ? FBLK * (c + 1) : nhb);
    }
    if (nb > 0) {
#pragma omp for schedule(static)
      for (int i = 0; i < nb; ++i) {
        double sx = 0, sy = 0, sz = 0;
        for (int j = sp[i]; j < sp[i + 1]; ++j) {
          const double *o = &pk[si[j]];
          sx += o[0];
          sy += o[1];
          sz += o[2];
        }
        double *o = &pk[PK * bd[i] + 4];
        o[0] = sx;
        o[1] = sy;
        o[2] = sz;
      }
    }
    if (m->contact) { /* every pair its own two dofs */
#pragma omp for schedule(static)
      for (int q = 0; q < m->nc; ++q) {
        double g = zs[m->ct[q]] - zs[m->cb[q]];
        double fc = g < 0 ? -m->ck[q] * g : 0.0;
        m->cu[q] = 0.5 * fc * (g < 0 ? -g : 0.0);
        pk[PK * m->ct[q] + 6] += fc;
        pk[PK * m->cb[q] + 6] -= fc;
      }
    }
  }
  if (m->coh.n > 0) { /* the pressure forces alone, for the work (the open seam: below) */
    memset(m->fp, 0, 3 * (size_t)nd * sizeof(double));
    for (int e = 0; e < ne; ++e)
      if (pe[e].pres) {
        double x[3][3], f[3][3] = {{0}};
        gather_x(m, pe[e].n, 3, x);
        r2i2_mem_pressure(x, ech[e] >= 0 ? cp[ech[e]] : p, f);
        for (int a = 0; a < 3; ++a)
          for (int k = 0; k < 3; ++k)
            m->fp[3 * pe[e].n[a] + k] += f[a][k];
      }
  }
  for (int q = 0; q < m->coh.n; ++q) { /* cohesive seal pairs (few: serial) */
    int t = m->coh.dt[q], b = m->coh.db[q];
    double d[3] = {xs[t] - xs[b], ys[t] - ys[b], zs[t] - zs[b]}, f[3];
    m->coh.u[q] = r2i2_coh_pair_force(&m->coh, q, d, f);
    for (int k = 0; k < 3; ++k) {
      pk[PK * t + 4 + k] += f[k];
      pk[PK * b + 4 + k] -= f[k];
    }
  }
  /* the volume: the chunks' sums in chunk order, and the runs into their chambers */
  double v = 0;
  for (int c = 0; c < nec; ++c)
    v += m->cvol[c];
  for (int c = 0; c < nch; ++c)
    m->cv[c] = 0;
  for (int r = 0; r < m->crun[nec]; ++r)
    if (m->rch[r] >= 0)
      m->cv[m->rch[r]] += m->rv[r];
  m->vol = v;
}

/* Strain, bending and contact energy from the per-item energies of the last force pass. */
static void sum_energy(r2i2_mem *m)
{
  double um = 0, ub = 0, uc = 0;
  for (int e = 0; e < m->ne; ++e)
    um += m->eu[e];
  for (int h = 0; h < m->nh; ++h)
    ub += m->hu[h];
  if (m->contact)
    for (int q = 0; q < m->nc; ++q)
      uc += m->cu[q];
  m->u_m = um;
  m->u_b = ub;
  m->u_c = uc;
  double uk = 0;
  for (int q = 0; q < m->coh.n; ++q)
    uk += m->coh.u[q];
  m->u_coh = uk;
}

void r2i2_mem_refresh(r2i2_mem *m, double p)
{
  element_forces(m, p, 0, 0.0);
  sum_energy(m);
  m->pres = p;
}

/* The packed copies of the elements and hinges that element_forces reads, and where
 * each of their nodal forces goes. The items are split into nparts parts (one per
 * thread): part t takes the element chunks t nec / nparts .. (t+1) nec / nparts - 1 and
 * the hinge chunks alike (chunks of FBLK blocks of L items). A dof touched by one part
 * only gets its forces added straight into its sums (pk, the force half of its line) by
 * that part, elements then hinges in packed order; a dof touched by several parts (the
 * parts' borders) gets every contribution in a slot line of its own (after the nd lines
 * of pk), summed afterwards in the same order (sp, si). So every dof's sum is the same
 * sequence of additions for any number of parts: results do not depend on the number of
 * threads, and one thread (one part) has no slots at all. */
static int part_of(int c, int nchunk, int np)
{
  int t = np - 1;
  while (t > 0 && (long)t * nchunk / np > c)
    --t;
  return t;
}

/* pack_items for one item (an element: k = 3 dofs n, a hinge: k = 4): mark its dofs'
 * owner part (-1 untouched, -2 several), count its border-dof contributions (own <= -3:
 * border dof -3 - own), and point its nodal forces t at the dof's force half or at the
 * next slot line s, listed in its border dof's slots (sp, si, fill) in item order. */
static void item_mark_owner(int *own, const int *n, int k, int part)
{
  for (int a = 0; a < k; ++a)
    own[n[a]] = own[n[a]] == -1 || own[n[a]] == part ? part : -2;
}

static int item_count_border(const int *own, const int *n, int k, int *sp)
{
  int c = 0;
  for (int a = 0; a < k; ++a)
    if (own[n[a]] <= -3) {
      ++c;
      if (sp)
        sp[-3 - own[n[a]] + 1]++;
    }
  return c;
}

static void item_targets(const r2i2_mem *m, const int *own, const int *n, int *t, int k, int *fill, int *s)
{
  for (int a = 0; a < k; ++a) {
    const int d = n[a], b = -3 - own[d];
    if (own[d] > -3)
      t[a] = PK * d + 4;
    else {
      t[a] = PK * m->ndof + 4 * *s;
      m->si[m->sp[b] + fill[b]++] = PK * m->ndof + 4 * (*s)++;
    }
  }
}

static int pack_items(r2i2_mem *m)
{
  const int nd = m->ndof, ne = m->ne, nh = m->nh, np = m->p.set.threads > 1 ? m->p.set.threads : 1;
  const int nec = ((ne + L - 1) / L + FBLK - 1) / FBLK, nhc = ((nh + L - 1) / L + FBLK - 1) / FBLK;
  m->nparts = np;
  m->pe = malloc(sizeof(mem_elem) * (size_t)(ne + 1));
  m->ph = malloc(sizeof(mem_hinge) * (size_t)(nh + 1));
  m->pech = malloc(sizeof(int) * (size_t)(ne + 1));
  R2I2_CHECK(m->pe && m->ph && m->pech, R2I2_MEMORY,
             "cannot allocate the packed membrane arrays (%d nodes, %d elements, %d hinges)", nd, ne, nh);
  int *own = malloc(sizeof(int) * (size_t)(nd + 1)); /* -1 untouched, its part, -2 several */
  R2I2_CHECK(own, R2I2_MEMORY, "cannot allocate the owners of %d dofs", nd);
  for (int k = 0; k < ne; ++k) { /* in the curve order */
    const int e = m->eo[k];
    mem_elem *el = &m->pe[k];
    memcpy(el->b, &m->eb[6 * e], sizeof el->b);
    el->w = m->ew[e];
    for (int a = 0; a < 3; ++a)
      el->n[a] = m->en[3 * e + a];
    el->pres = m->ep[e];
    m->pech[k] = m->ech[e];
  }
  for (int h = 0; h < nh; ++h) {
    mem_hinge *hg = &m->ph[h];
    hg->k = m->hk[h];
    for (int a = 0; a < 4; ++a)
      hg->n[a] = m->hn[4 * h + a];
  }
  /* the part of every item, and the dofs on the parts' borders */
  for (int d = 0; d < nd; ++d)
    own[d] = -1;
  for (int e = 0; e < ne; ++e)
    item_mark_owner(own, m->pe[e].n, 3, part_of(e / (L * FBLK), nec, np));
  for (int h = 0; h < nh; ++h)
    item_mark_owner(own, m->ph[h].n, 4, part_of(h / (L * FBLK), nhc, np));
  /* border dofs: their slots, elements then hinges in packed order (the order of the sums) */
  int nb = 0, ns = 0;
  for (int d = 0; d < nd; ++d)
    if (own[d] == -2)
      own[d] = -3 - nb++; /* border dof number nb */
  for (int e = 0; e < ne; ++e)
    ns += item_count_border(own, m->pe[e].n, 3, NULL);
  for (int h = 0; h < nh; ++h)
    ns += item_count_border(own, m->ph[h].n, 4, NULL);
  m->nbd = nb;
  m->nbslot = ns;
  m->pk = aligned_alloc(64, sizeof(double) * (((size_t)PK * (size_t)(nd > 0 ? nd : 1) + 4 * (size_t)ns + 7) / 8 * 8));
  m->bd = malloc(sizeof(int) * (size_t)(nb + 1));
  m->sp = calloc((size_t)nb + 2, sizeof(int));
  m->si = malloc(sizeof(int) * (size_t)(ns + 1));
  int *fill = calloc((size_t)nb + 1, sizeof *fill);
  if (!m->pk || !m->bd || !m->sp || !m->si || !fill) {
    free(own);
    free(fill);
    R2I2_FAIL(R2I2_MEMORY, "cannot allocate the force sums of %d dofs (%d slots)", nd, ns);
  }
  memset(m->pk, 0, sizeof(double) * ((size_t)PK * (size_t)nd + 4 * (size_t)ns));
  for (int d = 0; d < nd; ++d)
    if (own[d] <= -3)
      m->bd[-3 - own[d]] = d;
  for (int e = 0; e < ne; ++e)
    item_count_border(own, m->pe[e].n, 3, m->sp);
  for (int h = 0; h < nh; ++h)
    item_count_border(own, m->ph[h].n, 4, m->sp);
  for (int i = 0; i < nb; ++i)
    m->sp[i + 1] += m->sp[i];
  /* targets: the dof's force half, or the next slot line (numbered in item order) */
  int s = 0;
  for (int e = 0; e < ne; ++e)
    item_targets(m, own, m->pe[e].n, m->pe[e].t, 3, fill, &s);
  for (int h = 0; h < nh; ++h)
    item_targets(m, own, m->ph[h].n, m->ph[h].t, 4, fill, &s);
  free(fill);
  free(own);

  /* the volume sums of elem_blocks: per chunk of FBLK blocks its runs of one chamber */
  int nrun = 0;
  for (int e = 0; e < ne; ++e)
    nrun += e % (L * FBLK) == 0 || m->pech[e] != m->pech[e - 1];
  m->cvol = calloc((size_t)nec + 1, sizeof(double));
  m->crun = calloc((size_t)nec + 2, sizeof(int));
  m->rch = calloc((size_t)nrun + 1, sizeof(int));
  m->rv = calloc((size_t)nrun + 1, sizeof(double));
  m->cp6 = calloc((size_t)m->ch.n + 1, sizeof(double));
  R2I2_CHECK(m->cvol && m->crun && m->rch && m->rv && m->cp6, R2I2_MEMORY,
             "cannot allocate the volume sums of %d elements", ne);
  nrun = 0;
  for (int e = 0; e < ne; ++e) {
    if (e % (L * FBLK) == 0)
      m->crun[e / (L * FBLK)] = nrun;
    if (e % (L * FBLK) == 0 || m->pech[e] != m->pech[e - 1])
      m->rch[nrun++] = m->pech[e];
  }
  m->crun[nec] = nrun;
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
  c->pt = calloc(n1, sizeof(r2i2_seal_point));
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

/* Damage from the openings at the current positions (once per step, before the
 * forces), and the gas-entry rule: newly opened cohesive triangles take the pressure;
 * their volume at this moment is added to the reference of the pressure work (gas
 * enters the gap: no work jump). */
static void cohesive_step(r2i2_mem *m, double dt)
{
  m->d_coh += r2i2_coh_update(&m->coh, m->x, m->y, m->z, dt, m->p.coh_viscosity, &m->coh_grew);
  int k = r2i2_coh_open(&m->coh, m->p.tri, m->coh_new);
  for (int i = 0; i < k; ++i) {
    int j = m->coh_new[i], es[2] = {m->coh.etop[j], m->coh.ebot[j]};
    for (int s2 = 0; s2 < 2; ++s2) {
      int e = es[s2];
      m->ep[e] = m->pe[m->ek[e]].pres = 1;
      m->vol += element_volume(m, e);
    }
  }
  if (k > 0)
    m->coh_grew = 1;
}

/* Cohesive mode: the pressure forces times the displacement of the step (dt v). While
 * a seal pair has parted but its triangles have not opened, the pressurised surface
 * is not closed and the follower load is not p grad V of the volume sum: its work is
 * summed from the forces (trapezoid in time) instead. */
static double pressure_power(const r2i2_mem *m, double dt)
{
  double w = 0;
  for (int d = 0; d < m->ndof; ++d)
    w += m->fp[3 * d] * m->vx[d] + m->fp[3 * d + 1] * m->vy[d] + m->fp[3 * d + 2] * m->vz[d];
  return w * dt;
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

static int build(r2i2_mem *m)
{
  const r2i2_mem_problem *p = &m->p;
  int nn = p->nnodes, nt = p->ntri;
  m->nn = nn;
  m->single = p->single_sheet;
  m->law = (r2i2_mem_law){p->nu, p->set.wrinkles == R2I2_WRINKLE_TENSION_FIELD};
  m->k = p->E / (1.0 - p->nu * p->nu);
  m->top = malloc((size_t)nn * sizeof(int));
  m->bot = malloc((size_t)nn * sizeof(int));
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
  unsigned char *fz = calloc((size_t)nn, 1);
  R2I2_CHECK(m->top && m->bot && fz, R2I2_MEMORY, "cannot allocate %d node maps", nn);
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
  /* dofs along the curve, the bottom copy of a node right after its top copy */
  double box[3] = {INFINITY, INFINITY, 0}, bx1 = -INFINITY, by1 = -INFINITY;
  for (int i = 0; i < nn; ++i) {
    box[0] = fmin(box[0], p->xy[2 * i]);
    box[1] = fmin(box[1], p->xy[2 * i + 1]);
    bx1 = fmax(bx1, p->xy[2 * i]);
    by1 = fmax(by1, p->xy[2 * i + 1]);
  }
  box[2] = fmax(bx1 - box[0], by1 - box[1]) > 0 ? 1.0 / fmax(bx1 - box[0], by1 - box[1]) : 0.0;
  int *order = malloc((size_t)(nn > nt ? nn : nt) * sizeof *order);
  int rco = order ? curve_order(p->xy, box, nn, NULL, 1, 1, order) : R2I2_MEMORY;
  if (rco < 0) {
    free(fz);
    free(order);
    R2I2_FAIL(rco, "cannot order the %d membrane nodes", nn);
  }
  int nd = 0;
  for (int k = 0; k < nn; ++k) {
    int i = order[k];
    m->top[i] = nd++;
    m->bot[i] = (m->single || fz[i]) ? m->top[i] : nd++;
  }
  free(fz);
  m->ndof = nd;
  m->dcan = malloc((size_t)nd * sizeof(int));
  if (!m->dcan) {
    free(order);
    R2I2_FAIL(R2I2_MEMORY, "cannot allocate %d dof maps", nd);
  }
  for (int i = 0, c = nn; i < nn; ++i) {
    m->dcan[m->top[i]] = i;
    if (m->bot[i] != m->top[i])
      m->dcan[m->bot[i]] = c++;
  }
  m->ne = m->single ? nt : 2 * nt - nsealed;
  int *quad = NULL, *qtri = NULL;
  int nq = 0;
  if (p->bending) {
    nq = find_hinges(p, &quad, &qtri);
    R2I2_CALL(nq);
  }
  int *horder = malloc((size_t)(nq > 0 ? nq : 1) * sizeof *horder);
  int rc = horder ? curve_order(p->xy, box, nq, quad ? quad + 2 : NULL, 2, 4, horder) : R2I2_MEMORY; /* edge midpoints */
  if (rc >= 0)
    rc = alloc_all(m, 2 * nq);
  if (rc < 0) {
    free(quad);
    free(qtri);
    free(horder);
    free(order);
    return rc;
  }
  /* elements; a bonded heater adds its equivalent sheet thickness hl (same E) and mass */
  double h = p->thickness, rho = p->density;
  const unsigned char *cov = p->cover;
  const double hl = cov ? p->lam_E * p->lam_h / p->E : 0.0, ml = cov ? p->lam_areal_mass : 0.0;
  int e = 0;
  m->area_p = 0;
  for (int t = 0; t < nt; ++t) {
    const int *tn = &p->tri[3 * t];
    int sealed = p->sealed && p->sealed[t];
    double area = fabs(ref_gradients(p->xy, tn[0], tn[1], tn[2], &m->eb[6 * e]));
    if (!(area > 0) || !isfinite(area)) {
      free(quad);
      free(qtri);
      free(horder);
      free(order);
      R2I2_FAIL(R2I2_GEOMETRY, "membrane: triangle %d (nodes %d, %d, %d) has zero area; remesh", t, tn[0], tn[1],
                tn[2]);
    }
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
  /* hinges along the curve: per sheet, laminate-laminate hinges once */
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
  free(quad);
  free(qtri);
  free(horder);
  /* the packed order of the elements: planar triangles along the curve (centroids), the
   * bottom element of a triangle right after its top one */
  m->eo = malloc((size_t)(m->ne + 1) * sizeof(int));
  m->ek = malloc((size_t)(m->ne + 1) * sizeof(int));
  rc = m->eo && m->ek ? curve_order(p->xy, box, nt, p->tri, 3, 3, order) : R2I2_MEMORY;
  if (rc < 0) {
    free(order);
    R2I2_FAIL(rc, "cannot order the %d membrane elements", m->ne);
  }
  for (int j = 0, k = 0; j < nt; ++j) {
    int t = order[j];
    m->eo[k++] = t;
    if (m->ebot[t] >= 0)
      m->eo[k++] = m->ebot[t];
  }
  free(order);
  for (int k = 0; k < m->ne; ++k)
    m->ek[m->eo[k]] = k;
  /* positions at rest plus the seeded imperfection (both sheets alike) */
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
  R2I2_CALL(pack_items(m));
  /* stable step: omega^2 <= max_i sum_{e ni i} lambda_e / m_i (element bound) */
  double *stiff = calloc((size_t)nd, sizeof(double));
  R2I2_CHECK(stiff, R2I2_MEMORY, "cannot allocate %d stiffness bounds", nd);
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
  if (coh && !m->single)
    R2I2_CALL(build_cohesive(m, stiff));
  double dts = INFINITY, target = p->set.mass_scaling, m0 = 0, m1 = 0;
  for (int d = 0; d < nd; ++d)
    if (stiff[d] > 0 && m->mass[d] > 0)
      dts = fmin(dts, STEP_SAFETY * 2.0 * sqrt(m->mass[d] / stiff[d]));
  m->dt_stable = dts;
  m->nc = 0;
  for (int i = 0; i < nn; ++i)
    if (m->top[i] != m->bot[i]) {
      m->ct[m->nc] = m->top[i];
      m->cb[m->nc] = m->bot[i];
      m->ck[m->nc] = 0.25 * fmax(stiff[m->top[i]], stiff[m->bot[i]]);
      m->nc++;
    }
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
  /* with contact active each pair adds 2 k_c to both of its nodes */
  m->dt_contact = m->dt;
  for (int q = 0; q < m->nc; ++q)
    for (int s2 = 0; s2 < 2; ++s2) {
      int d = s2 ? m->cb[q] : m->ct[q];
      if (m->mass[d] > 0)
        m->dt_contact = fmin(m->dt_contact, STEP_SAFETY * 2.0 * sqrt(m->mass[d] / (stiff[d] + 2.0 * m->ck[q])));
    }
  free(stiff);
  for (int d = 0; d < nd; ++d)
    m->minv[d] = m->mass[d] > 0 ? 1.0 / m->mass[d] : 0.0;
  if (p->clamped)
    for (int i = 0; i < nn; ++i)
      if (p->clamped[i])
        m->minv[m->top[i]] = m->minv[m->bot[i]] = 0.0;
  R2I2_CHECK(isfinite(m->dt) && m->dt > 0, R2I2_NUMERIC, "no stable step: the mesh has no element with stiffness");
  m->hist_every = 10;
  element_forces(m, 0.0, 0, 0.0);
  for (int c = 0; c < m->ch.n; ++c)
    if (m->ciso[c] == CH_EMPTY)
      m->cp[c] = -p->p_atm;
  sum_energy(m);
  return 0;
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
  element_forces(m, m->pres, 0, 0.0);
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
  r2i2_mem_simd(m, 1);
  int rc = build(m);
  m->p.inlet = NULL; /* read by build only; the caller's arrays need not outlive create */
  m->p.cover = NULL;
  if (rc < 0) {
    r2i2_mem_destroy(&m);
    return rc;
  }
  *out = m;
  return 0;
}

static void record(r2i2_mem *m, double res, double ratio)
{
  if (m->nhist == HIST_CAP) {
    for (int i = 0; i < HIST_CAP / 2; ++i)
      memcpy(&m->hist[HIST_COLS * i], &m->hist[HIST_COLS * 2 * i], HIST_COLS * sizeof(double));
    m->nhist = HIST_CAP / 2;
    m->hist_every *= 2;
  }
  double *r = &m->hist[HIST_COLS * m->nhist++];
  r[0] = (double)m->step_count;
  r[1] = m->t;
  r[2] = m->pres;
  r[3] = res;
  r[4] = ratio;
}

/* Load continuation: the pressure at the end of increment k of n on the way from ps to p
 * (exactly p at k = n, so one increment is the plain ramp). */
static double increment_end(double ps, double p, int k, int n)
{
  return k >= n ? p : ps + (p - ps) * ((double)k / n);
}

static double ramp(double p0, double p1, double tau, double T)
{
  if (T <= 0 || tau >= T)
    return p1;
  return p0 + (p1 - p0) * 0.5 * (1.0 - cos(M_PI * tau / T));
}

/* The element with the largest strain energy density (for the divergence message). */
static int worst_element(const r2i2_mem *m, double *dens)
{
  int w = -1;
  double best = -1;
  for (int k = 0; k < m->ne; ++k) { /* packed order: eu[k] is element eo[k]'s */
    double d = m->eu[k] / m->pe[k].w;
    if (!isfinite(d) || d > best) {
      best = d;
      w = m->eo[k];
      if (!isfinite(d))
        break;
    }
  }
  *dens = best;
  return w;
}

/* Quasi-static coupling: the device floats free (nothing holds it), and while a cohesive
 * pair has parted but its triangles have not opened the pressurised surface is not
 * closed, so the pressure has a small net force and moment that would carry the whole
 * device off as a rigid body (measured: 0.5 m and a large in-plane turn over 0.6 s of
 * pseudo-time, cases/release-strip). A quasi-static shape has no rigid motion: remove
 * the rigid part (translation and rotation about the centre of mass) of the velocities;
 * returns the kinetic energy removed (counted as dissipated). */
static double remove_rigid(r2i2_mem *m)
{
  const int nd = m->ndof;
  double M = 0, c[3] = {0, 0, 0}, P[3] = {0, 0, 0};
  for (int d = 0; d < nd; ++d) {
    if (m->minv[d] == 0)
      continue;
    double w = m->mass[d];
    M += w;
    c[0] += w * m->x[d];
    c[1] += w * m->y[d];
    c[2] += w * m->z[d];
    P[0] += w * m->vx[d];
    P[1] += w * m->vy[d];
    P[2] += w * m->vz[d];
  }
  if (!(M > 0))
    return 0.0;
  double V[3], Lm[3] = {0, 0, 0}, I[3][3] = {{0}};
  for (int a = 0; a < 3; ++a) {
    c[a] /= M;
    V[a] = P[a] / M;
  }
  for (int d = 0; d < nd; ++d) {
    if (m->minv[d] == 0)
      continue;
    double w = m->mass[d], r[3] = {m->x[d] - c[0], m->y[d] - c[1], m->z[d] - c[2]};
    double u[3] = {m->vx[d] - V[0], m->vy[d] - V[1], m->vz[d] - V[2]};
    Lm[0] += w * (r[1] * u[2] - r[2] * u[1]);
    Lm[1] += w * (r[2] * u[0] - r[0] * u[2]);
    Lm[2] += w * (r[0] * u[1] - r[1] * u[0]);
    double rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        I[a][b] += w * ((a == b ? rr : 0.0) - r[a] * r[b]);
  }
  /* omega = I^-1 L (Cramer; I is symmetric positive definite for a sheet that is not a line) */
  double det = I[0][0] * (I[1][1] * I[2][2] - I[1][2] * I[2][1]) - I[0][1] * (I[1][0] * I[2][2] - I[1][2] * I[2][0]) +
               I[0][2] * (I[1][0] * I[2][1] - I[1][1] * I[2][0]);
  double om[3] = {0, 0, 0};
  if (det > 0) {
    double inv[3][3] = {{I[1][1] * I[2][2] - I[1][2] * I[2][1], I[0][2] * I[2][1] - I[0][1] * I[2][2],
                         I[0][1] * I[1][2] - I[0][2] * I[1][1]},
                        {I[1][2] * I[2][0] - I[1][0] * I[2][2], I[0][0] * I[2][2] - I[0][2] * I[2][0],
                         I[0][2] * I[1][0] - I[0][0] * I[1][2]},
                        {I[1][0] * I[2][1] - I[1][1] * I[2][0], I[0][1] * I[2][0] - I[0][0] * I[2][1],
                         I[0][0] * I[1][1] - I[0][1] * I[1][0]}};
    for (int a = 0; a < 3; ++a)
      om[a] = (inv[a][0] * Lm[0] + inv[a][1] * Lm[1] + inv[a][2] * Lm[2]) / det;
  }
  double ke0 = 0, ke1 = 0;
  for (int d = 0; d < nd; ++d) {
    if (m->minv[d] == 0)
      continue;
    double w = m->mass[d], r[3] = {m->x[d] - c[0], m->y[d] - c[1], m->z[d] - c[2]};
    ke0 += 0.5 * w * (m->vx[d] * m->vx[d] + m->vy[d] * m->vy[d] + m->vz[d] * m->vz[d]);
    m->vx[d] -= V[0] + om[1] * r[2] - om[2] * r[1];
    m->vy[d] -= V[1] + om[2] * r[0] - om[0] * r[2];
    m->vz[d] -= V[2] + om[0] * r[1] - om[1] * r[0];
    ke1 += 0.5 * w * (m->vx[d] * m->vx[d] + m->vy[d] * m->vy[d] + m->vz[d] * m->vz[d]);
  }
  return ke0 - ke1;
}

/* The velocity update of a step from the force sums (element_forces): v <- ((1 - cr) v +
 * dt f / m) / (1 + cr) with Rayleigh damping (damped = 1: cr = alpha dt / 2, and the work
 * it dissipates), v + dt f / m without (damped = 0, a constant at each call: the same
 * bits as cr = 0, without its factors 1 and 0); |f|^2 and the kinetic energy summed. */
static inline __attribute__((always_inline)) void velocity_update(r2i2_mem *m, double dt, double cr, int damped,
                                                                  double *r2_out, double *ke_out, double *dis_out)
{
  const double *restrict pf = m->pk + 4; /* the force sums (element_forces) */
  double *restrict vx = m->vx, *restrict vy = m->vy, *restrict vz = m->vz;
  const double *restrict minv = m->minv, *restrict mass = m->mass;
  const int nd = m->ndof;
  double r2 = 0, ke = 0, dis = 0;
#pragma omp parallel for schedule(static) num_threads(m->p.set.threads) reduction(+ : r2, ke, dis)
  for (int d = 0; d < nd; ++d) {
    double fx = pf[PK * d], fy = pf[PK * d + 1], fz = pf[PK * d + 2];
    double mi = minv[d];
    if (mi == 0)
      continue;
    r2 += fx * fx + fy * fy + fz * fz;
    double ux = vx[d], uy = vy[d], uz = vz[d], wx, wy, wz;
    if (damped) {
      wx = ((1 - cr) * ux + dt * mi * fx) / (1 + cr);
      wy = ((1 - cr) * uy + dt * mi * fy) / (1 + cr);
      wz = ((1 - cr) * uz + dt * mi * fz) / (1 + cr);
    } else {
      wx = ux + dt * mi * fx;
      wy = uy + dt * mi * fy;
      wz = uz + dt * mi * fz;
    }
    vx[d] = wx;
    vy[d] = wy;
    vz[d] = wz;
    ke += 0.5 * mass[d] * (wx * wx + wy * wy + wz * wz);
    if (damped) {
      double ax = 0.5 * (ux + wx), ay = 0.5 * (uy + wy), az = 0.5 * (uz + wz);
      dis += 2.0 * cr * mass[d] * (ax * ax + ay * ay + az * az);
    }
  }
  *r2_out = r2;
  *ke_out = ke;
  *dis_out = dis;
}

int r2i2_mem_relax(r2i2_mem *m, double p, double max_time, long max_steps, r2i2_mem_status *st)
{
  memset(st, 0, sizeof *st);
  const r2i2_membrane_settings *set = &m->p.set;
  R2I2_CHECK(!m->resume || m->rx_p == p, R2I2_INTERNAL,
             "membrane: the relaxation resumed from a checkpoint was towards %.6g Pa, not %.6g Pa", m->rx_p, p);
  /* ps -> p in ninc increments; increment k ramps p0 -> pk over T and relaxes to the
   * tolerances before the next one starts (one increment: the plain ramp) */
  const double ps = m->resume ? m->rx_p0 : m->pres;
  /* quasi-static coupling: towards the pressure the state already has there is no ramp,
   * so the relaxation may converge as soon as it is at rest (not after a ramp_time) */
  const double T = m->quasi_static && ps == p ? 0.0 : set->ramp_time;
  const int ninc = set->increments > 1 && ps != p ? set->increments : 1;
  int k = m->resume ? m->rx_inc : 1;
  R2I2_CHECK(k >= 1 && k <= ninc, R2I2_INTERNAL, "membrane: the checkpoint resumes load increment %d of %d", k, ninc);
  double p0 = increment_end(ps, p, k - 1, ninc), pk = increment_end(ps, p, k, ninc);
  int iso_vacuum = 0;
  for (int c = 0; c < m->ch.n; ++c)
    iso_vacuum |= m->ciso[c] == CH_GAS && m->cp[c] < 0;
  m->contact = (p < 0 || ps < 0 || iso_vacuum) && m->nc > 0;
  const double dt = m->contact ? m->dt_contact : m->dt;
  const int rayleigh = set->damping == R2I2_DAMPING_RAYLEIGH, nd = m->ndof;
  const double cr = rayleigh ? 0.5 * m->p.rayleigh_alpha * dt : 0.0;
  double pscale = fmax(fabs(pk), fabs(p0)) * m->area_p;
  /* tau: pseudo-time in the increment (the ramp); el: in this call (max_time) */
  double tau = m->resume ? m->rx_tau : 0, el = m->resume ? m->rx_el : 0, pn = ramp(p0, pk, tau, T);
  element_forces(m, pn, 0, 0.0);
  double ke_prev = m->resume ? m->rx_ke_prev : m->ke, res = INFINITY, ratio = INFINITY;
  long n = m->resume ? m->rx_n : 0;
  const long n_start = n;
  m->resume = 0;
  for (;;) {
    if (m->hook && n > n_start) { /* a step boundary: the state a checkpoint can resume from */
      m->rx_p0 = ps;
      m->rx_p = p;
      m->rx_inc = k;
      m->rx_el = el;
      m->rx_tau = tau;
      m->rx_ke_prev = ke_prev;
      m->rx_n = n;
      R2I2_CALL(m->hook(m->hook_ctx, m));
    }
    /* gather, residual, velocity update */
    double r2, ke, dis;
    if (rayleigh)
      velocity_update(m, dt, cr, 1, &r2, &ke, &dis);
    else
      velocity_update(m, dt, 0.0, 0, &r2, &ke, &dis);
    if (m->quasi_static && m->coh.n > 0) { /* the free device's rigid drift (cohesive seals) */
      double rig = remove_rigid(m);
      m->diss += rig;
      ke -= rig;
    }
    m->diss += dis;
    res = pscale > 0 ? sqrt(r2) / pscale : 0.0;
    /* the energies are summed only where they are read: the convergence test once the
     * residual passes, the history sample, and a non-finite force */
    int sample = m->step_count % m->hist_every == 0;
    int finite = isfinite(ke) && isfinite(r2);
    ratio = NAN;
    if (sample || !finite || (tau >= T && res < set->residual_tol) || n >= max_steps ||
        (max_time > 0 && el >= max_time)) {
      sum_energy(m);
      double u = m->u_m + m->u_b + m->u_c + m->u_coh;
      ratio = u > 0 ? ke / u : (ke > 0 ? INFINITY : 0.0);
      finite = finite && isfinite(u);
    }
    if (!finite) {
      double dens;
      int w = worst_element(m, &dens);
      R2I2_FAIL(R2I2_NUMERIC,
                "membrane diverged at step %ld (pseudo-time %.6g s, dt %.3g s): kinetic/internal energy %.3g, "
                "element %d (strain energy density %.3g); lower solver.membrane.mass_scaling or add a ramp_time",
                m->step_count, m->t, dt, ratio, w, dens);
    }
    if (sample)
      record(m, res, ratio);
    if (tau >= T && res < set->residual_tol && ratio < set->energy_tol && !m->coh_grew) {
      if (k == ninc) {
        st->converged = 1;
        break;
      }
      ++k; /* this increment is at rest: start the next one from here */
      p0 = pk;
      pk = increment_end(ps, p, k, ninc);
      pscale = fmax(fabs(pk), fabs(p0)) * m->area_p;
      tau = 0;
    }
    if (n >= max_steps || (max_time > 0 && el >= max_time)) {
      st->stopped = 1;
      break;
    }
    /* kinetic damping: a kinetic energy peak has passed, stop every node */
    if (!rayleigh && ke < ke_prev) {
      m->diss += ke;
      memset(m->vx, 0, (size_t)nd * sizeof(double));
      memset(m->vy, 0, (size_t)nd * sizeof(double));
      memset(m->vz, 0, (size_t)nd * sizeof(double));
      ke = 0;
    }
    ke_prev = ke;
    m->ke = ke;
    /* x += dt v: in the force pass's packing loop, unless something reads the positions
     * before it (the cohesive damage update, the isolated chambers' volumes) */
    const int fuse = m->coh.n == 0 && !m->any_iso;
    if (!fuse) {
      double *restrict xs = m->x, *restrict ys = m->y, *restrict zs = m->z;
      const double *restrict vx = m->vx, *restrict vy = m->vy, *restrict vz = m->vz;
#pragma omp parallel for schedule(static) num_threads(set->threads)
      for (int d = 0; d < nd; ++d) {
        xs[d] += dt * vx[d];
        ys[d] += dt * vy[d];
        zs[d] += dt * vz[d];
      }
    }
    tau += dt;
    el += dt;
    m->t += dt;
    ++n;
    ++m->step_count;
    double wf = 0; /* cohesive mode: trapezoid of the pressure forces on the step */
    if (m->coh.n > 0) {
      wf = 0.5 * pressure_power(m, dt);
      cohesive_step(m, dt);
    }
    double pn1 = ramp(p0, pk, tau, T), v0 = m->vol;
    memcpy(m->cp0, m->cp, (size_t)m->ch.n * sizeof(double));
    memcpy(m->cv0, m->cv, (size_t)m->ch.n * sizeof(double));
    element_forces(m, pn1, fuse, dt);
    if (m->coh.n > 0)
      wf += 0.5 * pressure_power(m, dt);
    double dw = 0;
    for (int c = 0; c < m->ch.n; ++c) {
      double dwc = 0.5 * (m->cp0[c] + m->cp[c]) * (m->cv[c] - m->cv0[c]);
      m->cw[c] += dwc;
      dw += dwc;
    }
    /* one pressure everywhere: the single-chamber sum, as before chambers existed */
    if (m->coh.n > 0)
      m->work += wf;
    else
      m->work += m->any_iso ? dw : 0.5 * (pn + pn1) * (m->vol - v0);
    pn = pn1;
    m->pres = pn;
  }
  m->pres = pn;
  sum_energy(m);
  record(m, res, ratio);
  st->steps = n;
  st->increments = k - (st->converged ? 0 : 1);
  st->time = m->t;
  st->residual = res;
  st->energy_ratio = ratio;
  return 0;
}

double r2i2_mem_stable_step(const r2i2_mem *m) { return m->dt_stable; }
double r2i2_mem_step(const r2i2_mem *m) { return m->dt; }
double r2i2_mem_added_mass(const r2i2_mem *m) { return m->added_mass; }
double r2i2_mem_pressure_area(const r2i2_mem *m) { return m->area_p; }
int r2i2_mem_triangles(const r2i2_mem *m) { return m->ne; }
int r2i2_mem_hinges(const r2i2_mem *m) { return m->nh; }

void r2i2_mem_energy_get(const r2i2_mem *m, r2i2_mem_energy *e)
{
  e->pressure_work = m->work;
  e->strain_energy = m->u_m;
  e->bending_energy = m->u_b;
  e->contact_energy = m->u_c;
  e->kinetic_energy = m->ke;
  e->dissipated = m->diss;
  e->volume = m->vol;
  e->cohesive_energy = m->u_coh;
  e->cohesive_dissipated = m->d_coh;
}

int r2i2_mem_cohesive_strength(r2i2_mem *m, const double *gc, const double *smax)
{
  for (int q = 0; q < m->coh.n; ++q) {
    int i = m->coh.node[q];
    R2I2_CHECK(isfinite(gc[i]) && gc[i] >= 0 && isfinite(smax[i]) && smax[i] >= 0, R2I2_NUMERIC,
               "membrane: cohesive strength at node %d is G_c = %g J/m^2, sigma_max = %g Pa; expected finite and >= 0",
               i, gc[i], smax[i]);
    if (m->coh.gc[q] != gc[i] || m->coh.smax[q] != smax[i])
      m->coh_grew = 1; /* new strengths: the damage may move, the state is not known at rest */
    m->coh.gc[q] = gc[i];
    m->coh.smax[q] = smax[i];
  }
  return 0;
}

void r2i2_mem_set_quasi_static(r2i2_mem *m, int on) { m->quasi_static = on != 0; }

void r2i2_mem_cohesive_damage(const r2i2_mem *m, double *d)
{
  for (int i = 0; i < m->nn; ++i)
    d[i] = -1.0;
  for (int q = 0; q < m->coh.n; ++q)
    d[m->coh.node[q]] = m->coh.pt[q].damage;
}

int r2i2_mem_cohesive_pairs(const r2i2_mem *m) { return m->coh.n; }

int r2i2_mem_cohesive_open(const r2i2_mem *m)
{
  int k = 0;
  for (int j = 0; j < m->coh.nt; ++j)
    k += m->coh.open[j];
  return k;
}

void r2i2_mem_cohesive_cells(const r2i2_mem *m, double *cell)
{
  for (int t = 0; t < m->p.ntri; ++t)
    cell[t] = 0;
  for (int j = 0; j < m->coh.nt; ++j)
    cell[m->coh.tri[j]] = m->coh.open[j] ? 2.0 : 1.0;
}

void r2i2_mem_positions(const r2i2_mem *m, int sheet, double *xyz)
{
  const int *map = sheet == 0 ? m->top : m->bot;
  for (int i = 0; i < m->nn; ++i) {
    xyz[3 * i] = m->x[map[i]];
    xyz[3 * i + 1] = m->y[map[i]];
    xyz[3 * i + 2] = m->z[map[i]];
  }
}

void r2i2_mem_stresses(const r2i2_mem *m, int sheet, double *s1, double *s2, double *wrinkle)
{
  for (int t = 0; t < m->p.ntri; ++t) {
    int e = (sheet == 0 || m->single || m->ebot[t] < 0) ? t : m->ebot[t];
    double x[3][3], f[3][3] = {{0}}, b[3][2], sig[3];
    gather_x(m, &m->en[3 * e], 3, x);
    for (int a = 0; a < 3; ++a) {
      b[a][0] = m->eb[6 * e + 2 * a];
      b[a][1] = m->eb[6 * e + 2 * a + 1];
    }
    int state = 0;
    r2i2_mem_triangle(&m->law, x, b, m->ew[e], m->k, f, &state, NULL, sig);
    double sm = 0.5 * (sig[0] + sig[1]), sd = 0.5 * (sig[0] - sig[1]);
    double sr = sqrt(sd * sd + sig[2] * sig[2]);
    if (s1)
      s1[t] = sm + sr;
    if (s2)
      s2[t] = sm - sr;
    if (wrinkle)
      wrinkle[t] = m->law.tension_field ? state : (sm - sr < 0 ? 1.0 : 0.0);
  }
}

int r2i2_mem_history(const r2i2_mem *m, const double **rows)
{
  *rows = m->hist;
  return m->nhist;
}

/* ---------------------------------------------------------------- checkpoint state */

void r2i2_mem_set_hook(r2i2_mem *m, r2i2_mem_hook_fn hook, void *ctx)
{
  m->hook = hook;
  m->hook_ctx = ctx;
}

enum { STATE_HEAD = 24 };

/* cohesive seals (none in the fused path: the layout is unchanged there): per pair
 * damage, largest opening, G_c, sigma_max; then the dissipation and the moving flag */
static size_t coh_state_size(const r2i2_mem *m) { return m->coh.n > 0 ? 4 * (size_t)m->coh.n + 2 : 0; }

size_t r2i2_mem_state_size(const r2i2_mem *m)
{
  return STATE_HEAD + 6 * (size_t)m->ndof + HIST_COLS * (size_t)m->nhist + 3 * (size_t)m->ch.n + coh_state_size(m);
}

/* Layout (doubles): ndof, ne, nh, nhist, hist_every, step_count, t, pres, ke, u_m, u_b,
 * u_c, vol, work, diss, in_relax, p0 (start of the load path), p, tau, ke_prev, n,
 * contact, load increment, pseudo-time in the relaxation; then x y z vx vy vz, the
 * history rows, and per chamber its state (fed/gas/empty), gas amount and work; with
 * cohesive seals then per pair damage, largest opening, G_c, sigma_max, and D_coh and the
 * damage-moving flag. in_relax = 1 when taken from the hook (inside a relaxation). */
void r2i2_mem_state_get(const r2i2_mem *m, int in_relax, double *b)
{
  const double head[STATE_HEAD] = {m->ndof, m->ne, m->nh, m->nhist, m->hist_every, (double)m->step_count,
                                   m->t, m->pres, m->ke, m->u_m, m->u_b, m->u_c, m->vol, m->work, m->diss,
                                   in_relax, m->rx_p0, m->rx_p, m->rx_tau, m->rx_ke_prev, (double)m->rx_n,
                                   m->contact, m->rx_inc, m->rx_el};
  memcpy(b, head, sizeof head);
  size_t nd = (size_t)m->ndof;
  const double *arr[6] = {m->x, m->y, m->z, m->vx, m->vy, m->vz};
  for (int k = 0; k < 6; ++k) /* in the plain dof order (dcan): the curve order stays inside */
    for (size_t d = 0; d < nd; ++d)
      b[STATE_HEAD + k * nd + (size_t)m->dcan[d]] = arr[k][d];
  memcpy(b + STATE_HEAD + 6 * nd, m->hist, HIST_COLS * (size_t)m->nhist * sizeof(double));
  double *cb = b + STATE_HEAD + 6 * nd + HIST_COLS * (size_t)m->nhist;
  for (int c = 0; c < m->ch.n; ++c) {
    cb[3 * c] = m->ciso[c];
    cb[3 * c + 1] = m->cgas[c];
    cb[3 * c + 2] = m->cw[c];
  }
  if (m->coh.n > 0) {
    double *kb = cb + 3 * (size_t)m->ch.n;
    for (int q = 0; q < m->coh.n; ++q) {
      kb[4 * q] = m->coh.pt[q].damage;
      kb[4 * q + 1] = m->coh.pt[q].opening_max;
      kb[4 * q + 2] = m->coh.gc[q];
      kb[4 * q + 3] = m->coh.smax[q];
    }
    kb[4 * (size_t)m->coh.n] = m->d_coh;
    kb[4 * (size_t)m->coh.n + 1] = m->coh_grew;
  }
}

int r2i2_mem_state_set(r2i2_mem *m, const double *b, size_t n)
{
  R2I2_CHECK(n >= STATE_HEAD && b[0] == m->ndof && b[1] == m->ne && b[2] == m->nh && b[3] >= 0 &&
                 b[3] <= HIST_CAP && b[4] >= 1 &&
                 n == STATE_HEAD + 6 * (size_t)m->ndof + HIST_COLS * (size_t)b[3] + 3 * (size_t)m->ch.n +
                          coh_state_size(m),
             R2I2_CASE,
             "membrane checkpoint: it holds %.0f dofs, %.0f elements and %.0f hinges (%zu values), the solver has "
             "%d, %d and %d: the checkpoint is of another mesh or seal pattern",
             n >= 3 ? b[0] : -1.0, n >= 3 ? b[1] : -1.0, n >= 3 ? b[2] : -1.0, n, m->ndof, m->ne, m->nh);
  m->nhist = (int)b[3];
  m->hist_every = (int)b[4];
  m->step_count = (long)b[5];
  m->t = b[6];
  m->pres = b[7];
  m->ke = b[8];
  m->u_m = b[9];
  m->u_b = b[10];
  m->u_c = b[11];
  m->vol = b[12];
  m->work = b[13];
  m->diss = b[14];
  m->resume = b[15] != 0;
  m->rx_p0 = b[16];
  m->rx_p = b[17];
  m->rx_tau = b[18];
  m->rx_ke_prev = b[19];
  m->rx_n = (long)b[20];
  m->contact = b[21] != 0;
  m->rx_inc = (int)b[22];
  m->rx_el = b[23];
  size_t nd = (size_t)m->ndof;
  double *arr[6] = {m->x, m->y, m->z, m->vx, m->vy, m->vz};
  for (int k = 0; k < 6; ++k)
    for (size_t d = 0; d < nd; ++d)
      arr[k][d] = b[STATE_HEAD + k * nd + (size_t)m->dcan[d]];
  memcpy(m->hist, b + STATE_HEAD + 6 * nd, HIST_COLS * (size_t)m->nhist * sizeof(double));
  const double *cb = b + STATE_HEAD + 6 * nd + HIST_COLS * (size_t)m->nhist;
  for (int c = 0; c < m->ch.n; ++c) /* empty pockets are fixed when the solver is built */
    R2I2_CHECK((cb[3 * c] == CH_EMPTY) == (m->ciso[c] == CH_EMPTY), R2I2_CASE,
               "membrane checkpoint: chamber %d is %s in the checkpoint but not in the solver", c,
               cb[3 * c] == CH_EMPTY ? "an empty pocket" : "gas-filled or fed");
  m->any_iso = 0;
  for (int c = 0; c < m->ch.n; ++c) {
    m->ciso[c] = (unsigned char)cb[3 * c];
    m->cgas[c] = cb[3 * c + 1];
    m->cw[c] = cb[3 * c + 2];
    m->any_iso |= m->ciso[c] == CH_GAS;
  }
  if (m->coh.n > 0) {
    const double *kb = cb + 3 * (size_t)m->ch.n;
    for (int q = 0; q < m->coh.n; ++q) {
      m->coh.pt[q].damage = kb[4 * q];
      m->coh.pt[q].opening_max = kb[4 * q + 1];
      m->coh.gc[q] = kb[4 * q + 2];
      m->coh.smax[q] = kb[4 * q + 3];
    }
    m->d_coh = kb[4 * (size_t)m->coh.n];
    m->coh_grew = kb[4 * (size_t)m->coh.n + 1] != 0;
    /* the open triangles follow from the damage: close all, then apply the rule */
    for (int j = 0; j < m->coh.nt; ++j)
      if (m->coh.open[j]) {
        m->coh.open[j] = 0;
        int es[2] = {m->coh.etop[j], m->coh.ebot[j]};
        for (int s2 = 0; s2 < 2; ++s2)
          m->ep[es[s2]] = m->pe[m->ek[es[s2]]].pres = 0;
      }
    int k = r2i2_coh_open(&m->coh, m->p.tri, m->coh_new);
    for (int i = 0; i < k; ++i) {
      int j = m->coh_new[i], es[2] = {m->coh.etop[j], m->coh.ebot[j]};
      for (int s2 = 0; s2 < 2; ++s2)
        m->ep[es[s2]] = m->pe[m->ek[es[s2]]].pres = 1;
    }
  }
  element_forces(m, m->pres, 0, 0.0); /* energies and volume of the restored positions */
  return 0;
}
