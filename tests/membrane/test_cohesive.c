/* Cohesive seals in the membrane (docs/membrane.md, "Cohesive seals").
 *
 * Geometry: a 60 x 20 mm rectangle, rim fused, with a 5 mm band |y| < 2.5 mm across its
 * whole length held by the cohesive law: two flat tubes of width w = 7.5 mm side by side.
 * Tension-field mode, no bending, so that away from the ends each tube's section is a
 * circle of radius R = w / pi whose sheets leave the band at right angles: a T-peel with
 * the arm tension N = p R, peel load G_load = 2 p R (docs/seal.md).
 * (a) Peel: a weak band (G_c = 20 J/m^2) under pressure steps of 10 % of the predicted
 *     opening pressure p_c = G_c / (2 R): closed (no triangle open) at 0.8 p_c, open
 *     (every band triangle open) by the step the test states below.
 * (b) A strong (cold seal card) band at 5 kPa: volume and mid-band opening equal the
 *     fused band's within the stated tolerances (the penalty is stiff).
 * (c) Energy balance of the opening run, W = U + U_coh + D_coh + KE + D, within 1 %;
 *     the dissipated cohesive energy equals G_c times the opened area within 10 %.
 * (d) Stability: a sudden pressure step (no ramp) on the weak band: no NaN, finite
 *     energies, the band opens.
 * The geometry of the text: tubes w = 15 mm (WT), graded mesh (docs/membrane.md has the
 * study at w = 7.5 mm and sigma_max = 40 kPa that explains the tolerance of (a)). */
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "sheet_problem.h"
#include "physics/membrane/solver.h"

static double LX = 0.06, BAND = 0.0025, WT = 0.015;
static int NB = 10, NC = 10; /* cells across the band and across each tube */

/* The rectangle, its y graded: NB cells across the band, NC across each tube. */
static test_mesh mesh(int nx)
{
  int ny = NB + 2 * NC;
  test_mesh rm = test_rect(LX, (double)ny, nx, ny);
  for (int i = 0; i < rm.nnodes; ++i) {
    double j = rm.xy[2 * i + 1] + 0.5 * ny; /* cell index 0..ny */
    double y = j <= NC ? -BAND - WT + WT * j / NC
             : j <= NC + NB ? -BAND + 2 * BAND * (j - NC) / NB
                            : BAND + WT * (j - NC - NB) / NC;
    rm.xy[2 * i + 1] = y;
  }
  return rm;
}

static unsigned char *band(const test_mesh *rm)
{
  unsigned char *s = calloc((size_t)rm->ntri, 1);
  for (int t = 0; t < rm->ntri; ++t) {
    const int *v = &rm->tri[3 * t];
    double cy = (rm->xy[2 * v[0] + 1] + rm->xy[2 * v[1] + 1] + rm->xy[2 * v[2] + 1]) / 3;
    s[t] = fabs(cy) < BAND;
  }
  return s;
}

static void problem(r2i2_mem_problem *pb, const test_mesh *rm)
{
  test_sheet_problem(pb, rm);
  pb->bending = 0;
  pb->set.wrinkles = R2I2_WRINKLE_TENSION_FIELD;
  pb->set.imperfection = 0;
  pb->set.ramp_time = 1e-3;
  pb->set.residual_tol = 1e-4;
  pb->set.energy_tol = 1e-6;
  pb->coh_viscosity = 1e-5;
}

static double balance(const r2i2_mem *m, const char *what)
{
  r2i2_mem_energy e;
  r2i2_mem_energy_get(m, &e);
  double rhs = e.strain_energy + e.bending_energy + e.contact_energy + e.kinetic_energy + e.dissipated +
               e.cohesive_energy + e.cohesive_dissipated;
  fprintf(stderr, "  %s: W_p %.6e J = U %.6e + U_coh %.3e + D_coh %.4e + KE %.2e + D %.6e (%+.4f %%)\n", what,
          e.pressure_work, e.strain_energy, e.cohesive_energy, e.cohesive_dissipated, e.kinetic_energy, e.dissipated,
          100 * (rhs / e.pressure_work - 1));
  return rhs / e.pressure_work - 1;
}

static int nband(const unsigned char *b, int n)
{
  int k = 0;
  for (int t = 0; t < n; ++t)
    k += b[t];
  return k;
}

/* (a), (c) */
static void peel(int nx)
{
  const double R = WT / M_PI, Gc = 20.0, smax = 20e3, pc = Gc / (2 * R);
  test_mesh rm = mesh(nx);
  unsigned char *coh = band(&rm);
  double *gc = malloc((size_t)rm.nnodes * sizeof(double)), *sm = malloc((size_t)rm.nnodes * sizeof(double));
  for (int i = 0; i < rm.nnodes; ++i) {
    gc[i] = Gc;
    sm[i] = smax;
  }
  r2i2_mem_problem pb;
  problem(&pb, &rm);
  pb.cohesive = coh;
  pb.coh_gc = gc;
  pb.coh_smax = sm;
  r2i2_mem *m = NULL;
  CHECK_OK(r2i2_mem_create(&pb, &m));
  if (!m)
    return;
  int nb = nband(coh, rm.ntri);
  fprintf(stderr, "(a) peel, %d band triangles, %d pairs; R = w/pi = %.4g mm, delta_f = 2 G_c/sigma = %.3g mm, "
          "p_c = G_c/(2R) = %.1f Pa\n", nb, r2i2_mem_cohesive_pairs(m), 1e3 * R, 2e3 * Gc / smax, pc);
  const double f[] = {0.9, 1.1, 1.3, 1.5};
  double p_open = NAN;
  int open_09 = -1;
  for (int k = 0; k < 4; ++k) {
    r2i2_mem_status st;
    CHECK_OK(r2i2_mem_relax(m, f[k] * pc, 0, 400000, &st));
    r2i2_mem_energy e;
    r2i2_mem_energy_get(m, &e);
    int no = r2i2_mem_cohesive_open(m);
    fprintf(stderr, "  p = %.2f p_c: %s in %ld steps, open %d / %d, V %.4e m^3, D_coh %.3e J\n", f[k],
            st.converged ? "converged" : "stopped", st.steps, no, nb, e.volume, e.cohesive_dissipated);
    CHECK(st.converged);
    if (k == 0)
      open_09 = no;
    if (no == nb) {
      p_open = f[k] * pc;
      break;
    }
  }
  fprintf(stderr, "  band fully open at %.3g p_c\n", p_open / pc);
  CHECK(open_09 == 0);
  CHECK(p_open >= 1.0 * pc && p_open <= 1.5 * pc);
  /* (c) */
  double err = balance(m, "(c) energy after the opening");
  CHECK_ABS(err, 0.0, 0.01);
  r2i2_mem_energy e;
  r2i2_mem_energy_get(m, &e);
  double area = 0;
  double *d = malloc((size_t)rm.nnodes * sizeof(double));
  r2i2_mem_cohesive_damage(m, d);
  for (int t = 0; t < rm.ntri; ++t)
    if (coh[t]) {
      const int *v = &rm.tri[3 * t];
      double a = 0.5 * fabs((rm.xy[2 * v[1]] - rm.xy[2 * v[0]]) * (rm.xy[2 * v[2] + 1] - rm.xy[2 * v[0] + 1]) -
                            (rm.xy[2 * v[2]] - rm.xy[2 * v[0]]) * (rm.xy[2 * v[1] + 1] - rm.xy[2 * v[0] + 1]));
      for (int j = 0; j < 3; ++j)
        if (d[v[j]] >= 0)
          area += a / 3 * d[v[j]];
    }
  fprintf(stderr, "  D_coh / (G_c x damaged pair area %.4g m^2) = %.4f\n", area, e.cohesive_dissipated / (Gc * area));
  /* at least G_c per damaged area; the viscous excess depends on the dynamic path of the
   * opening, which round-off alone moves: the same run with the elements summed in four
   * different orders (the plain and the cache-aware numbering, each also reversed) gave
   * 1.152, 1.155, 1.204 and 1.219 (docs/performance.md, "The explicit solver's force
   * pass"), hence the bound 1.25 */
  CHECK(e.cohesive_dissipated >= 0.99 * Gc * area && e.cohesive_dissipated <= 1.25 * Gc * area);
  free(d);
  free(gc);
  free(sm);
  free(coh);
  r2i2_mem_destroy(&m);
  test_mesh_free(&rm);
}

/* (b): a cold seal (G_c = 1400 J/m^2, sigma_max = 2 MPa, the bond card at 23 degC) at
 * 5 kPa against the same band fused (laminate). */
static void strong(int nx)
{
  const double p = 5000;
  (void)nx; /* a coarser mesh (6 cells across the band and each tube, 20 along): it also
             * runs in sanitizer builds */
  const int nb0 = NB, nc0 = NC;
  NB = NC = 6;
  test_mesh rm = mesh(20);
  NB = nb0;
  NC = nc0;
  unsigned char *coh = band(&rm);
  double *gc = malloc((size_t)rm.nnodes * sizeof(double)), *sm = malloc((size_t)rm.nnodes * sizeof(double));
  for (int i = 0; i < rm.nnodes; ++i) {
    gc[i] = 1400;
    sm[i] = 2e6;
  }
  double vol[2], mid[2];
  for (int k = 0; k < 2; ++k) {
    r2i2_mem_problem pb;
    problem(&pb, &rm);
    if (k == 0) {
      pb.cohesive = coh;
      pb.coh_gc = gc;
      pb.coh_smax = sm;
    } else {
      pb.sealed = coh;
    }
    r2i2_mem *m = NULL;
    CHECK_OK(r2i2_mem_create(&pb, &m));
    if (!m)
      return;
    r2i2_mem_status st;
    CHECK_OK(r2i2_mem_relax(m, p, 0, 400000, &st));
    CHECK(st.converged);
    r2i2_mem_energy e;
    r2i2_mem_energy_get(m, &e);
    vol[k] = e.volume;
    /* the largest gap between the sheets on the band */
    double *top = malloc((size_t)rm.nnodes * 3 * sizeof(double)), *bot = malloc((size_t)rm.nnodes * 3 * sizeof(double));
    r2i2_mem_positions(m, 0, top);
    r2i2_mem_positions(m, 1, bot);
    double gmax = 0, zmax = 0;
    for (int i = 0; i < rm.nnodes; ++i) {
      zmax = fmax(zmax, top[3 * i + 2]);
      if (fabs(rm.xy[2 * i + 1]) < BAND + 1e-9)
        gmax = fmax(gmax, fabs(top[3 * i + 2] - bot[3 * i + 2]));
    }
    mid[k] = zmax;
    fprintf(stderr, "(b) %s band at %.0f Pa: %ld steps, V %.6e m^3, top z_max %.5g mm, largest gap inside the band "
            "%.3g um, open %d, stable step %.3g s\n", k ? "fused" : "cold cohesive", p, st.steps, e.volume, 1e3 * zmax,
            1e6 * gmax, r2i2_mem_cohesive_open(m), r2i2_mem_stable_step(m));
    if (k == 0) {
      CHECK(r2i2_mem_cohesive_open(m) == 0);
      CHECK(gmax < 10e-6); /* 10 um: the penalty holds the sheets together */
      CHECK(fabs(balance(m, "(b) energy")) < 0.01);
    }
    free(top);
    free(bot);
    r2i2_mem_destroy(&m);
  }
  fprintf(stderr, "(b) cohesive/fused: volume %+.4f %%, height %+.4f %%\n", 100 * (vol[0] / vol[1] - 1),
          100 * (mid[0] / mid[1] - 1));
  CHECK_REL(vol[0], vol[1], 0.005);
  CHECK_REL(mid[0], mid[1], 0.005);
  free(gc);
  free(sm);
  free(coh);
  test_mesh_free(&rm);
}

/* (d): the weak band under a sudden 2 p_c (no ramp). */
static void sudden(int nx)
{
  const double R = WT / M_PI, Gc = 20.0, pc = Gc / (2 * R);
  (void)nx; /* the coarser mesh of (b) */
  const int nb0 = NB, nc0 = NC;
  NB = NC = 6;
  test_mesh rm = mesh(20);
  NB = nb0;
  NC = nc0;
  unsigned char *coh = band(&rm);
  double *gc = malloc((size_t)rm.nnodes * sizeof(double)), *sm = malloc((size_t)rm.nnodes * sizeof(double));
  for (int i = 0; i < rm.nnodes; ++i) {
    gc[i] = Gc;
    sm[i] = 20e3;
  }
  r2i2_mem_problem pb;
  problem(&pb, &rm);
  pb.cohesive = coh;
  pb.coh_gc = gc;
  pb.coh_smax = sm;
  pb.set.ramp_time = 0;
  r2i2_mem *m = NULL;
  CHECK_OK(r2i2_mem_create(&pb, &m));
  if (!m)
    return;
  r2i2_mem_status st;
  CHECK_OK(r2i2_mem_relax(m, 2 * pc, 0, 200000, &st));
  r2i2_mem_energy e;
  r2i2_mem_energy_get(m, &e);
  fprintf(stderr, "(d) sudden 2 p_c: %s in %ld steps, open %d / %d, V %.4e m^3\n", st.converged ? "converged" : "stopped",
          st.steps, r2i2_mem_cohesive_open(m), nband(coh, rm.ntri), e.volume);
  CHECK(isfinite(e.volume) && isfinite(e.strain_energy) && isfinite(e.cohesive_energy));
  CHECK(r2i2_mem_cohesive_open(m) == nband(coh, rm.ntri));
  CHECK(fabs(balance(m, "(d) energy")) < 0.01);
  free(gc);
  free(sm);
  free(coh);
  r2i2_mem_destroy(&m);
  test_mesh_free(&rm);
}

/* (r) restart: the sudden-step run snapshotted by the step hook while the band opens and
 * resumed in a fresh solver ends bit for bit where the uninterrupted run ends (the
 * per-pair damage, opening, strength and D_coh are in the state). */
typedef struct {
  test_snap s;
  int open_at_snap;
} snap_ctx;

static int snap_hook(void *ctx, r2i2_mem *m)
{
  snap_ctx *c = ctx;
  test_snap_hook(&c->s, m);
  if (c->s.calls == c->s.at)
    c->open_at_snap = r2i2_mem_cohesive_open(m);
  return 0;
}

static void restart(int nx)
{
  const double R = WT / M_PI, Gc = 20.0, pc = Gc / (2 * R);
  (void)nx; /* the coarser mesh of (b) */
  const int nb0 = NB, nc0 = NC;
  NB = NC = 6;
  test_mesh rm = mesh(20);
  NB = nb0;
  NC = nc0;
  unsigned char *coh = band(&rm);
  double *gc = malloc((size_t)rm.nnodes * sizeof(double)), *sm = malloc((size_t)rm.nnodes * sizeof(double));
  for (int i = 0; i < rm.nnodes; ++i) {
    gc[i] = Gc;
    sm[i] = 20e3;
  }
  r2i2_mem_problem pb;
  problem(&pb, &rm);
  pb.cohesive = coh;
  pb.coh_gc = gc;
  pb.coh_smax = sm;
  pb.set.ramp_time = 0;
  r2i2_mem *a = NULL, *b = NULL;
  CHECK_OK(r2i2_mem_create(&pb, &a));
  CHECK_OK(r2i2_mem_create(&pb, &b));
  if (!a || !b)
    return;
  snap_ctx sc = {{6000, 0, NULL, 0}, 0};
  r2i2_mem_set_hook(a, snap_hook, &sc);
  r2i2_mem_status sa, sb;
  CHECK_OK(r2i2_mem_relax(a, 2 * pc, 0, 200000, &sa));
  CHECK(sc.s.snap != NULL);
  if (sc.s.snap) {
    CHECK_OK(r2i2_mem_state_set(b, sc.s.snap, sc.s.n));
    CHECK_OK(r2i2_mem_relax(b, 2 * pc, 0, 200000, &sb));
    size_t nn = (size_t)rm.nnodes * 3;
    double *xa = malloc(nn * sizeof(double)), *xb = malloc(nn * sizeof(double));
    double dmax = 0;
    for (int s2 = 0; s2 < 2; ++s2) {
      r2i2_mem_positions(a, s2, xa);
      r2i2_mem_positions(b, s2, xb);
      for (size_t i = 0; i < nn; ++i)
        dmax = fmax(dmax, fabs(xa[i] - xb[i]));
    }
    r2i2_mem_energy ea, eb;
    r2i2_mem_energy_get(a, &ea);
    r2i2_mem_energy_get(b, &eb);
    fprintf(stderr, "(r) restart at step 6000 (%d band triangles open then): %ld / %ld steps, max position "
            "difference %.3g m, D_coh %.17g / %.17g J, open %d / %d\n", sc.open_at_snap, sa.steps, sb.steps, dmax,
            ea.cohesive_dissipated, eb.cohesive_dissipated, r2i2_mem_cohesive_open(a), r2i2_mem_cohesive_open(b));
    CHECK(sa.steps == sb.steps);
    CHECK(dmax == 0.0);
    CHECK(ea.cohesive_dissipated == eb.cohesive_dissipated && ea.pressure_work == eb.pressure_work);
    CHECK(r2i2_mem_cohesive_open(a) == r2i2_mem_cohesive_open(b));
    free(xa);
    free(xb);
  }
  free(sc.s.snap);
  free(gc);
  free(sm);
  free(coh);
  r2i2_mem_destroy(&a);
  r2i2_mem_destroy(&b);
  test_mesh_free(&rm);
}

/* argv[1]: the parts to run (a peel and energy, b cold seal = fused, d sudden step, r restart) */
int main(int argc, char **argv)
{
  const int nx = 30;
  const char *only = argc > 1 ? argv[1] : "abd";
  if (strchr(only, 'b'))
    strong(nx);
  if (strchr(only, 'd'))
    sudden(nx);
  if (strchr(only, 'a'))
    peel(nx);
  if (strchr(only, 'r'))
    restart(nx);
  return check_result("test_membrane_cohesive");
}
