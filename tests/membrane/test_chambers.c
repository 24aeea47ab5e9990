/* Chambers (pV = const for isolated regions).
 *
 * Two pillows side by side, 38 x 30 mm each, separated by a 5 mm seal band across the
 * middle of an 80 x 30 mm rectangle whose rim is fused.
 * 1. Closure: two chambers are found; with an analytic lens z = +-f(x, y) on the left
 *    one (f = 0 on its border) the chamber volume equals 2 sum_T A_T mean(f) exactly
 *    (round-off, 1e-12) and does not change under a rigid translation of both sheets
 *    (a closed surface: the sum of x0.(x1 x x2)/6 is translation invariant only then).
 * 2. Both pillows at 5 kPa (no inlet); then the left one gets the inlet and is raised
 *    to 10 kPa while the right one is isolated: its absolute pressure times its volume
 *    stays (5 kPa + p_atm) V_1 to 1e-6 (the solver's chamber pressure is computed from
 *    the volume of the current positions: this checks that the isolated chamber's
 *    pressure comes from its own gas and volume alone), its work equals the isothermal
 *    integral n ln(V2/V1) - p_atm (V2 - V1) within 1e-3 of the total work, its volume
 *    in the solver equals the chamber sum on the sheet positions (1e-12), and the energy
 *    balance (pressure work of both chambers = U + U_b + KE + D) holds within 1 %.
 * 3. The right pillow isolated from the start (an empty pocket: no gas; its sheets
 *    share their nodes): it encloses nothing (|V| < 1e-12 of the left volume) while the
 *    left one inflates to 10 kPa; energy within 1 %.
 * 4. One chamber (the pillow of test_membrane_energy): with an inlet the results are
 *    bit-identical to no inlet, and equal to the numbers of the solver before chambers
 *    were added (volume, pressure work, steps; recorded from commit 5a1ac75). */
#include "check.h"
#include "meshes.h"
#include "physics/membrane/chambers.h"
#include "physics/membrane/solver.h"

/* recorded with the pre-chamber solver; filled in below */
#define BASE_STEPS 2802L
#define BASE_VOLUME 2.43011799995159789e-06
#define BASE_WORK 5.91151037523381887e-03

static const double LX = 0.08, LY = 0.03;

static unsigned char *band(const test_mesh *rm)
{
  unsigned char *s = calloc((size_t)rm->ntri, 1);
  for (int t = 0; t < rm->ntri; ++t) {
    const int *v = &rm->tri[3 * t];
    double cx = (rm->xy[2 * v[0]] + rm->xy[2 * v[1]] + rm->xy[2 * v[2]]) / 3;
    s[t] = fabs(cx - 0.5 * LX) < 0.0025;
  }
  return s;
}

static void closure(void)
{
  test_mesh rm = test_rect(LX, LY, 32, 12);
  unsigned char *sealed = band(&rm);
  r2i2_chambers ch;
  CHECK_OK(r2i2_chambers_find(rm.ntri, rm.tri, rm.xy, sealed, &ch));
  CHECK(ch.n == 2);
  double *top = malloc((size_t)rm.nnodes * 3 * sizeof(double)), *bot = malloc((size_t)rm.nnodes * 3 * sizeof(double));
  double *f = calloc((size_t)rm.nnodes, sizeof(double));
  for (int i = 0; i < rm.nnodes; ++i) {
    double x = rm.xy[2 * i], y = rm.xy[2 * i + 1];
    if (x < 0.0375)
      f[i] = 0.004 * sin(M_PI * x / 0.0375) * cos(M_PI * y / LY) * (1 + 0.3 * x / 0.0375);
    top[3 * i] = bot[3 * i] = x;
    top[3 * i + 1] = bot[3 * i + 1] = y;
    top[3 * i + 2] = f[i];
    bot[3 * i + 2] = -f[i];
  }
  double want = 0;
  for (int t = 0; t < rm.ntri; ++t) {
    const int *v = &rm.tri[3 * t];
    if (ch.of_tri[t] != ch.of_tri[0])
      continue;
    double a = 0.5 * fabs((rm.xy[2 * v[1]] - rm.xy[2 * v[0]]) * (rm.xy[2 * v[2] + 1] - rm.xy[2 * v[0] + 1]) -
                          (rm.xy[2 * v[2]] - rm.xy[2 * v[0]]) * (rm.xy[2 * v[1] + 1] - rm.xy[2 * v[0] + 1]));
    want += 2 * a * (f[v[0]] + f[v[1]] + f[v[2]]) / 3;
  }
  double V[2], V2[2];
  r2i2_chambers_volumes(&ch, rm.ntri, rm.tri, top, bot, V);
  for (int i = 0; i < rm.nnodes; ++i) {
    const double s[3] = {0.0137, -0.0211, 0.0071};
    for (int d = 0; d < 3; ++d) {
      top[3 * i + d] += s[d];
      bot[3 * i + d] += s[d];
    }
  }
  r2i2_chambers_volumes(&ch, rm.ntri, rm.tri, top, bot, V2);
  int left = ch.of_tri[0];
  fprintf(stderr, "closure: %d chambers, areas %.6g %.6g m^2; lens volume %.12e (exact %.12e), translated %.12e, "
          "other chamber %.3g\n",
          ch.n, ch.area[0], ch.area[1], V[left], want, V2[left], V[1 - left]);
  CHECK_REL(ch.area[0], 0.0375 * LY, 1e-12);
  CHECK_REL(V[left], want, 1e-12);
  CHECK_REL(V2[left], want, 1e-12);
  CHECK_ABS(V[1 - left], 0.0, 1e-20);
  CHECK_ABS(V2[1 - left], 0.0, 1e-12 * want);
  r2i2_chambers_free(&ch);
  free(top);
  free(bot);
  free(f);
  free(sealed);
  test_mesh_free(&rm);
}

static void problem(r2i2_mem_problem *pb, const test_mesh *rm, const unsigned char *sealed)
{
  r2i2_mem_problem_default(pb);
  pb->nnodes = rm->nnodes;
  pb->xy = rm->xy;
  pb->ntri = rm->ntri;
  pb->tri = rm->tri;
  pb->fused = rm->boundary;
  pb->sealed = sealed;
  pb->E = 510e6;
  pb->nu = 0.38;
  pb->thickness = 1.5e-4;
  pb->density = 1100;
  pb->set.ramp_time = 2e-3;
  pb->set.residual_tol = 1e-4;
  pb->set.energy_tol = 1e-6;
}

static double balance(const r2i2_mem *m, const char *what)
{
  r2i2_mem_energy e;
  r2i2_mem_energy_get(m, &e);
  double rhs = e.strain_energy + e.bending_energy + e.contact_energy + e.kinetic_energy + e.dissipated;
  fprintf(stderr, "  %s: W_p %.6e J = U %.6e + U_b %.4e + U_c %.3e + KE %.2e + D %.6e (%+.4f %%)\n", what,
          e.pressure_work, e.strain_energy, e.bending_energy, e.contact_energy, e.kinetic_energy, e.dissipated,
          100 * (rhs / e.pressure_work - 1));
  return rhs / e.pressure_work - 1;
}

static void isolated_with_gas(void)
{
  test_mesh rm = test_rect(LX, LY, 32, 12);
  unsigned char *sealed = band(&rm);
  r2i2_mem_problem pb;
  problem(&pb, &rm, sealed);
  r2i2_mem *m = NULL;
  CHECK_OK(r2i2_mem_create(&pb, &m));
  if (!m)
    return;
  CHECK(r2i2_mem_chambers(m) == 2);
  r2i2_mem_status st;
  CHECK_OK(r2i2_mem_relax(m, 5000, 0, 300000, &st));
  CHECK(st.converged);
  const double inlet[2] = {-0.002, 0.0}; /* left end, in the rim */
  int left = r2i2_mem_chamber_of(m)[0], right = 1 - left;
  r2i2_mem_chamber c1;
  r2i2_mem_chamber_get(m, right, &c1);
  CHECK_OK(r2i2_mem_set_inlet(m, inlet));
  r2i2_mem_chamber g;
  r2i2_mem_chamber_get(m, right, &g);
  CHECK(g.isolated);
  CHECK_REL(g.gas, (5000 + R2I2_P_ATM) * c1.volume, 1e-15);
  CHECK_OK(r2i2_mem_relax(m, 10000, 0, 300000, &st));
  CHECK(st.converged);
  r2i2_mem_chamber a, b;
  r2i2_mem_chamber_get(m, left, &a);
  r2i2_mem_chamber_get(m, right, &b);
  double pv = (b.pressure + R2I2_P_ATM) * b.volume, pv0 = (5000 + R2I2_P_ATM) * c1.volume;
  double wiso = pv0 * log(b.volume / c1.volume) - R2I2_P_ATM * (b.volume - c1.volume);
  r2i2_mem_energy e;
  r2i2_mem_energy_get(m, &e);
  fprintf(stderr, "isolated with gas: %ld steps; left %.1f Pa, V %.6e m^3; right %.4f Pa (from 5000), V %.6e -> "
          "%.6e m^3 (%+.4f %%)\n",
          st.steps, a.pressure, a.volume, b.pressure, c1.volume, b.volume, 100 * (b.volume / c1.volume - 1));
  fprintf(stderr, "  p_abs V: %.12e J, start %.12e J (%.2e); right work %.6e J (stage 2: %.6e, isothermal %.6e)\n",
          pv, pv0, pv / pv0 - 1, b.work, b.work - c1.work, wiso);
  CHECK_REL(a.pressure, 10000, 1e-12);
  CHECK_REL(pv, pv0, 1e-6);
  CHECK(fabs(b.pressure - 5000) < 2500); /* it does not follow the inlet */
  CHECK_ABS(b.work - c1.work, wiso, 1e-3 * fabs(e.pressure_work));
  CHECK_REL(a.work + b.work, e.pressure_work, 1e-9);
  /* the solver's chamber volume is the chamber sum on the sheet positions */
  double *top = malloc((size_t)rm.nnodes * 3 * sizeof(double)), *bot = malloc((size_t)rm.nnodes * 3 * sizeof(double));
  r2i2_mem_positions(m, 0, top);
  r2i2_mem_positions(m, 1, bot);
  r2i2_chambers ch;
  CHECK_OK(r2i2_chambers_find(rm.ntri, rm.tri, rm.xy, sealed, &ch));
  double V[2];
  r2i2_chambers_volumes(&ch, rm.ntri, rm.tri, top, bot, V);
  CHECK_REL(V[right], b.volume, 1e-12);
  CHECK_REL(V[left], a.volume, 1e-12);
  CHECK(fabs(balance(m, "energy")) < 0.01);
  r2i2_chambers_free(&ch);
  free(top);
  free(bot);
  r2i2_mem_destroy(&m);
  free(sealed);
  test_mesh_free(&rm);
}

static void isolated_empty(void)
{
  test_mesh rm = test_rect(LX, LY, 32, 12);
  unsigned char *sealed = band(&rm);
  r2i2_mem_problem pb;
  problem(&pb, &rm, sealed);
  const double inlet[2] = {-0.002, 0.0};
  pb.inlet = inlet;
  r2i2_mem *m = NULL;
  CHECK_OK(r2i2_mem_create(&pb, &m));
  if (!m)
    return;
  r2i2_mem_status st;
  CHECK_OK(r2i2_mem_relax(m, 10000, 0, 300000, &st));
  int left = r2i2_mem_chamber_of(m)[0], right = 1 - left;
  r2i2_mem_chamber a, b;
  r2i2_mem_chamber_get(m, left, &a);
  r2i2_mem_chamber_get(m, right, &b);
  fprintf(stderr, "isolated empty: %ld steps, converged %d; left %.1f Pa, V %.6e m^3; right %.1f Pa, V %.3e m^3\n",
          st.steps, st.converged, a.pressure, a.volume, b.pressure, b.volume);
  CHECK(st.converged);
  CHECK(b.isolated && b.empty && b.gas == 0);
  CHECK_REL(b.pressure, -R2I2_P_ATM, 1e-15);
  CHECK(fabs(b.volume) < 1e-12 * a.volume);
  CHECK(fabs(balance(m, "energy")) < 0.01);
  r2i2_mem_destroy(&m);
  free(sealed);
  test_mesh_free(&rm);
}

static void single_chamber(void)
{
  const double inlet[2] = {-0.001, 0.0};
  double vol[2], work[2];
  long steps[2];
  for (int k = 0; k < 2; ++k) {
    test_mesh rm = test_rect(0.04, 0.02, 24, 12);
    r2i2_mem_problem pb;
    problem(&pb, &rm, NULL);
    pb.inlet = k ? inlet : NULL;
    r2i2_mem *m = NULL;
    CHECK_OK(r2i2_mem_create(&pb, &m));
    if (!m)
      return;
    r2i2_mem_status st;
    CHECK_OK(r2i2_mem_relax(m, 5000, 0, 300000, &st));
    r2i2_mem_energy e;
    r2i2_mem_energy_get(m, &e);
    vol[k] = e.volume;
    work[k] = e.pressure_work;
    steps[k] = st.steps;
    fprintf(stderr, "single chamber (%s): %d chamber, %ld steps, V %.15e m^3, W %.15e J\n", k ? "inlet" : "no inlet",
            r2i2_mem_chambers(m), st.steps, e.volume, e.pressure_work);
    CHECK(r2i2_mem_chambers(m) == 1);
    r2i2_mem_destroy(&m);
    test_mesh_free(&rm);
  }
  CHECK(steps[0] == steps[1] && vol[0] == vol[1] && work[0] == work[1]);
  /* the solver before chambers (commit 5a1ac75), same problem */
  CHECK(steps[0] == BASE_STEPS);
  CHECK_REL(vol[0], BASE_VOLUME, 1e-9);
  CHECK_REL(work[0], BASE_WORK, 1e-9);
}

int main(void)
{
  closure();
  isolated_with_gas();
  isolated_empty();
  single_chamber();
  return check_result("test_membrane_chambers");
}
