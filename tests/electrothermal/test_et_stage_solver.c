/* Solver settings per stage (`stages[k].solver.electrothermal.{rtol, atol, max_step,
 * sigma_tolerance}` over the case-level solver.electrothermal).
 * 1. Accuracy: a 20 mm square heater over the whole laminate at constant power, tcr 0, no
 *    radiation or edge loss: the laminate stays uniform and follows DESIGN.md section 6,
 *    theta(t) = theta_inf (1 - exp(-t / tau)), theta_inf = P / H, tau = C / H (C, H from
 *    the cards by r2i2_et_lumped_constants). Stage `rest` (unpowered, at ambient: exact
 *    whatever the tolerance) then stage `heat` for 200 s. The case says rtol 1e-3, atol
 *    1e-2 K, max_step 1000 s; `heat` sets rtol 1e-9, atol 1e-9 K of its own, and its
 *    error at tau/2, tau, 3 tau must follow those (below 1e-6; measured 1.3e-8), where the
 *    case-level settings alone leave 2.7e-3 (the same run without the stage's keys, which
 *    must be at least 100x worse: else the keys did nothing).
 * 2. max_step: a third stage `hold` with its own max_step 0.25 s over 10 s must take at
 *    least 40 steps (the bound is exact: no step is longer), where `heat`, on the case's
 *    1000 s, takes fewer than 200 s / 0.25 s = 800.
 * 3. resolved.yaml echoes each stage's settings and where each comes from.
 * 4. Bad input: a structural key (order) in a stage, an out-of-range rtol, an unknown key
 *    and a physics without stage settings get R2I2_CASE naming the key and the value. */
#include "check.h"
#include "et_fixture.h"

static const char *const head =
    "schema: 1\nname: stage-solver\ngeometry:\n  units: mm\n"
    "  outline: {shape: rectangle, size: [20, 20], seal_width: 2 mm}\n"
    "  heaters:\n"
    "    - name: sq\n      side: top\n      shape: rectangle\n      size: [20, 20]\n"
    "      electrodes:\n        - {name: w, segment: [[-10, -10], [-10, 10]]}\n"
    "        - {name: e, segment: [[10, -10], [10, 10]]}\n"
    "materials:\n  overrides:\n    heater: {emissivity: 0, tcr: 0 1/K}\n    sheet: {emissivity: 0}\n"
    "    environment: {convection_edge: 0 W/m^2/K}\n"
    "mesh: {size_max: 4 mm, size_min: 4 mm}\n"
    "outputs: [temperature]\n"
    "solver:\n  electrothermal: {fidelity: sheet, rtol: 1e-3, atol: 1e-2 K, max_step: 1000 s}\n";

static char *with_stages(const char *stages)
{
  static char buf[4096];
  snprintf(buf, sizeof buf, "%sstages:\n%s", head, stages);
  return buf;
}

/* Max relative error of theta at tau/2, tau, 3 tau in stage 1 (after the rest); steps of
 * stages 1 and 2. */
static double run(int own, long *steps_heat, long *steps_hold, et_fix *keep)
{
  char st[1024];
  snprintf(st, sizeof st,
           "  - {name: rest, pressure: -80 kPa, duration: 5 s}\n"
           "  - {name: heat, pressure: -80 kPa, heaters: {sq: 0.3 W}, duration: 200 s%s}\n"
           "  - {name: hold, pressure: -80 kPa, heaters: {sq: 0.3 W}, duration: 10 s,"
           " solver: {electrothermal: {max_step: 0.25 s}}}\n",
           own ? ", solver: {electrothermal: {rtol: 1e-9, atol: 1e-9 K}}" : "");
  et_fix f;
  double err = NAN;
  CHECK_OK(et_fix_open(&f, with_stages(st), 0, NULL));
  if (f.et) {
    double C, H, R0, alpha, t_end,
        ta = r2i2_material_value(&f.c->materials[R2I2_CARD_ENVIRONMENT], R2I2_ENV_AMBIENT_TEMPERATURE);
    CHECK_OK(r2i2_et_lumped_constants(f.et, 0, &C, &H, &R0, &alpha));
    double tau = C / H, tinf = 0.3 / H, t0 = 5.0, marks[3] = {0.5 * tau, tau, 3 * tau};
    CHECK(3 * tau < 200);
    CHECK_OK(r2i2_et_advance(f.et, 0, 0, t0, &t_end));
    err = 0;
    double t = t0;
    for (int k = 0; k < 3; ++k) {
      CHECK_OK(r2i2_et_advance(f.et, 1, t, t0 + marks[k], &t_end));
      t = t0 + marks[k];
      double want = tinf * (1 - exp(-marks[k] / tau));
      for (int i = 0; i < f.m->nnodes; ++i)
        err = fmax(err, fabs((r2i2_et_temperature(f.et)[i] - ta) / want - 1));
    }
    CHECK_OK(r2i2_et_advance(f.et, 1, t, t0 + 200, &t_end));
    long solves;
    r2i2_et_stage_stats(f.et, steps_heat, &solves);
    CHECK_OK(r2i2_et_advance(f.et, 2, t0 + 200, t0 + 210, &t_end));
    r2i2_et_stage_stats(f.et, steps_hold, &solves);
    printf("%s: tau %.4g s, max rel. error of theta %.3e; steps: heat %ld, hold %ld\n",
           own ? "heat with its own rtol 1e-9" : "heat on the case's rtol 1e-3", tau, err, *steps_heat, *steps_hold);
  }
  if (keep)
    *keep = f;
  else
    et_fix_close(&f);
  return err;
}

static void bad(const char *stage_solver, const char *needle)
{
  char st[512];
  snprintf(st, sizeof st, "  - {name: heat, pressure: -80 kPa, heaters: {sq: 0.3 W}, duration: 10 s, solver: %s}\n",
           stage_solver);
  et_fix f;
  r2i2_error_clear();
  int rc = et_fix_open(&f, with_stages(st), 0, NULL);
  printf("refused (%d): %s\n", rc, r2i2_error_message());
  CHECK(rc == R2I2_CASE);
  CHECK(strstr(r2i2_error_message(), needle) != NULL);
  r2i2_error_clear();
  et_fix_close(&f);
}

int main(void)
{
  long heat_own, hold_own, heat_case, hold_case;
  et_fix f;
  double own = run(1, &heat_own, &hold_own, &f), loose = run(0, &heat_case, &hold_case, NULL);
  CHECK(own < 1e-6);
  CHECK(loose > 100 * own);
  CHECK(hold_own >= 40 && hold_case >= 40);
  CHECK(heat_case < 800);

  if (f.c) { /* resolved.yaml: the stage's own keys and the inherited ones, named */
    char *text = NULL;
    size_t len = 0;
    FILE *mem = open_memstream(&text, &len);
    CHECK(mem != NULL);
    if (mem) {
      CHECK_OK(r2i2_case_write_resolved(f.c, mem));
      fclose(mem);
      const char *h = strstr(text, "  - stage: \"heat\"");
      CHECK(h != NULL);
      if (h) {
        CHECK(strstr(h, "rtol: 1e-09 # the stage's own") != NULL);
        CHECK(strstr(h, "max_step: 1000 s # solver.electrothermal") != NULL);
      }
      const char *hold = strstr(text, "  - stage: \"hold\"");
      CHECK(hold && strstr(hold, "max_step: 0.25 s # the stage's own"));
      CHECK(hold && strstr(hold, "rtol: 0.001 # solver.electrothermal"));
    }
    free(text);
  }
  et_fix_close(&f);

  bad("{electrothermal: {order: 2}}", "stages[0].solver.electrothermal.order");
  bad("{electrothermal: {order: 2}}", "set solver.electrothermal.order");
  bad("{electrothermal: {rtol: 2}}", "stages[0].solver.electrothermal.rtol");
  bad("{electrothermal: {rtoll: 1e-6}}", "rtoll");
  bad("{membrane: {threads: 2}}", "membrane");
  return check_result("test_et_stage_solver");
}
