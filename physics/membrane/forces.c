/* r2i2 membrane — the force pass (mem_private.h, docs/membrane.md): the elements and
 * hinges add their nodal forces into the dofs' sums (each thread its own part of the
 * items; the dofs on the parts' borders through slots summed afterwards, every sum in one
 * fixed order, so the result does not depend on the number of OpenMP threads), L items at
 * a time through the lane kernels of kernels.h, in a baseline and an AVX2 variant; the
 * energy sums, and the packed copies of the items the pass reads (r2i2_mem_pack_items).
 * Built at -O3 -fno-math-errno (CMakeLists.txt). */
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "physics/membrane/mem_private.h"

void r2i2_mem_gather_x(const r2i2_mem *m, const int *n, int cnt, double x[][3])
{
  for (int a = 0; a < cnt; ++a) {
    x[a][0] = m->x[n[a]];
    x[a][1] = m->y[n[a]];
    x[a][2] = m->z[n[a]];
  }
}

double r2i2_mem_element_volume(const r2i2_mem *m, int e)
{
  double x[3][3], f[3][3];
  r2i2_mem_gather_x(m, &m->en[3 * e], 3, x);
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
      v[m->ech[e]] += r2i2_mem_element_volume(m, e);
  for (int c = 0; c < nch; ++c)
    if (m->ciso[c] == CH_GAS)
      m->cp[c] = r2i2_chamber_gauge(m->cgas[c], v[c], m->p.p_atm);
}

/* What the item loops of the force pass read and write (r2i2_mem_element_forces). */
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
#if !defined(R2I2_NO_VECTOR_EXT) && (defined(__clang__) || (defined(__GNUC__) && __GNUC__ >= 12))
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
 * (elem_blocks, hinge_blocks). Each thread runs one part of the items
 * (r2i2_mem_pack_items) and adds their forces into the sums of the dofs only its part
 * touches; the border dofs' slots are summed afterwards, in the same order: the sums do
 * not depend on the number of threads. The volume is summed per chunk of elements in
 * the element loop (cvol, rv), the energy sums are left to r2i2_mem_sum_energy (the
 * relaxation needs them only near convergence). */
void r2i2_mem_element_forces(r2i2_mem *m, double p, int advance, double dt)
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
        r2i2_mem_gather_x(m, pe[e].n, 3, x);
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
void r2i2_mem_sum_energy(r2i2_mem *m)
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
  r2i2_mem_element_forces(m, p, 0, 0.0);
  r2i2_mem_sum_energy(m);
  m->pres = p;
}

/* The packed copies of the elements and hinges that r2i2_mem_element_forces reads, and
 * where each of their nodal forces goes. The items are split into nparts parts (one per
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

/* r2i2_mem_pack_items for one item (an element: k = 3 dofs n, a hinge: k = 4): mark its
 * dofs' owner part (-1 untouched, -2 several), count its border-dof contributions
 * (own <= -3: border dof -3 - own), and point its nodal forces t at the dof's force half
 * or at the next slot line s, listed in its border dof's slots (sp, si, fill) in item
 * order. */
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

int r2i2_mem_pack_items(r2i2_mem *m)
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
