/* sigma(T) coupling of the current in the `sheet` model: the current is re-solved at the
 * temperatures of every residual evaluation (exact source) and the Joule slope is in the
 * Jacobian. A 20 mm square heater covering the whole laminate, current driven, no
 * radiation and no edge loss: the temperature stays uniform, R(theta) = R0 (1 + alpha'
 * theta) exactly, and the FEM model must follow DESIGN.md section 6:
 * theta(t) = theta_inf (1 - exp(-t/tau)), theta_inf = I^2 R0 / (H - I^2 R0 alpha'),
 * tau = C / (H - I^2 R0 alpha'), with C, H, R0 computed here from the cards. The
 * resistance rise is large (I^2 R0 alpha' / H = 0.37), so a lagged source would show
 * (the previous scheme, re-solving after steps to sigma_tolerance, had an error floor of
 * 2e-4). Required at tau/2, tau, 3 tau: the error follows the integrator's tolerance
 * (below 1e-4 at rtol 1e-6, below 1e-6 at rtol 1e-8), and R(T) costs no more than 1.5x
 * the steps of the same run with tcr 0 (against its own exponential). */
#include "check.h"
#include "et_fixture.h"

static const char *const yaml =
    "schema: 1\nname: sigma\ngeometry:\n  units: mm\n"
    "  outline: {shape: rectangle, size: [20, 20], seal_width: 2 mm}\n"
    "  heaters:\n"
    "    - name: sq\n      side: top\n      shape: rectangle\n      size: [20, 20]\n"
    "      electrodes:\n        - {name: w, segment: [[-10, -10], [-10, 10]]}\n"
    "        - {name: e, segment: [[10, -10], [10, 10]]}\n"
    "materials:\n  overrides:\n    heater: {emissivity: 0}\n    sheet: {emissivity: 0}\n"
    "    environment: {convection_edge: 0 W/m^2/K}\n"
    "mesh: {size_max: 4 mm, size_min: 4 mm}\n"
    "stages:\n  - {name: heat, pressure: -80 kPa, heaters: {sq: 3.9 A}, duration: 1000 s}\n"
    "outputs: [temperature]\n"
    "solver:\n  electrothermal: {fidelity: sheet, atol: 1e-6 K}\n";

/* Max relative error of theta at tau/2, tau, 3 tau; *steps the integrator's steps. */
static double run(const char *rtol, int tcr_on, long *steps)
{
  char s1[96];
  snprintf(s1, sizeof s1, "solver.electrothermal.rtol=%s", rtol);
  /* max_step off the step sizes' way, so that the tolerance alone sets them */
  const char *sets[] = {s1, "solver.electrothermal.max_step=1000 s", "materials.overrides.heater.tcr=0 1/K"};
  et_fix f;
  double err = 0;
  CHECK_OK(et_fix_open(&f, yaml, tcr_on ? 2 : 3, sets));
  if (!f.et) {
    et_fix_close(&f);
    return NAN;
  }
  const r2i2_material *sh = &f.c->materials[R2I2_CARD_SHEET], *ht = &f.c->materials[R2I2_CARD_HEATER],
                      *env = &f.c->materials[R2I2_CARD_ENVIRONMENT];
  double A = 4e-4, ta = r2i2_material_value(env, R2I2_ENV_AMBIENT_TEMPERATURE), I = 3.9;
  double C = A * (2 * r2i2_material_value(sh, R2I2_SHEET_DENSITY) * r2i2_material_value(sh, R2I2_SHEET_SPECIFIC_HEAT) *
                      r2i2_material_value(sh, R2I2_SHEET_THICKNESS) +
                  r2i2_material_value(ht, R2I2_HEATER_AREAL_MASS) * r2i2_material_value(ht, R2I2_HEATER_SPECIFIC_HEAT));
  double H = A * (r2i2_material_value(env, R2I2_ENV_CONVECTION_TOP) + r2i2_material_value(env, R2I2_ENV_CONVECTION_BOTTOM));
  double al0 = r2i2_material_value(ht, R2I2_HEATER_TCR), f0 = 1 + al0 * (ta - r2i2_material_value(ht, R2I2_HEATER_REFERENCE_TEMPERATURE));
  double R0 = r2i2_material_value(ht, R2I2_HEATER_SHEET_RESISTANCE) * f0, al = al0 / f0; /* one square */
  double D = H - I * I * R0 * al, th_inf = I * I * R0 / D, tau = C / D;
  double t = 0, t_end;
  const double times[] = {0.5 * tau, tau, 3 * tau};
  for (int j = 0; j < 3; ++j) {
    CHECK_OK(r2i2_et_advance(f.et, 0, t, times[j], &t_end));
    t = t_end;
    double want = th_inf * (1 - exp(-times[j] / tau)), worst = 0;
    for (int i = 0; i < r2i2_et_nnodes(f.et); ++i)
      worst = fmax(worst, fabs((r2i2_et_temperature(f.et)[i] - ta) / want - 1));
    err = fmax(err, worst);
  }
  long nj, nc;
  r2i2_et_stats(f.et, steps, &nj, &nc);
  printf("tcr %s, rtol %s: theta_inf %.5g K, tau %.5g s, gain/H %.3f; max rel. error %.3e; %ld steps, %ld current "
         "solves\n",
         tcr_on ? "on" : "0", rtol, th_inf, tau, I * I * R0 * al / H, err, *steps, nc);
  et_fix_close(&f);
  return err;
}

/* until: steady under three drives against the lumped balance of section 6 (the square is
 * uniform, so the FEM steady state is the lumped one): current I: theta = I^2 R0 / (H -
 * I^2 R0 alpha'); voltage V: H alpha' theta^2 + H theta - V^2 / R0 = 0; power P: theta =
 * P / H. Within 1e-9 relative, in at most 60 Newton iterations. */
static void steady(const char *drive, int kind)
{
  char s1[96];
  snprintf(s1, sizeof s1, "stages[0].heaters.sq=%s", drive);
  const char *sets[] = {s1, "stages[0].until=steady"};
  et_fix f;
  CHECK_OK(et_fix_open(&f, yaml, 2, sets));
  if (f.et) {
    const r2i2_material *ht = &f.c->materials[R2I2_CARD_HEATER], *env = &f.c->materials[R2I2_CARD_ENVIRONMENT];
    double A = 4e-4, ta = r2i2_material_value(env, R2I2_ENV_AMBIENT_TEMPERATURE), x = f.c->stages[0].drive[0].value;
    double H = A * (r2i2_material_value(env, R2I2_ENV_CONVECTION_TOP) + r2i2_material_value(env, R2I2_ENV_CONVECTION_BOTTOM));
    double al0 = r2i2_material_value(ht, R2I2_HEATER_TCR), f0 = 1 + al0 * (ta - r2i2_material_value(ht, R2I2_HEATER_REFERENCE_TEMPERATURE));
    double R0 = r2i2_material_value(ht, R2I2_HEATER_SHEET_RESISTANCE) * f0, al = al0 / f0, want;
    if (kind == 0)
      want = x * x * R0 / (H - x * x * R0 * al);
    else if (kind == 1)
      want = (-H + sqrt(H * H + 4 * H * al * x * x / R0)) / (2 * H * al);
    else
      want = x / H;
    double t_end;
    CHECK_OK(r2i2_et_advance(f.et, 0, 0, 1000, &t_end));
    double worst = 0;
    for (int i = 0; i < r2i2_et_nnodes(f.et); ++i)
      worst = fmax(worst, fabs((r2i2_et_temperature(f.et)[i] - ta) / want - 1));
    long ns, nc;
    r2i2_et_stage_stats(f.et, &ns, &nc);
    printf("until: steady at %s: theta %.6g K, max rel. error %.2e, %ld current solves, %ld steps\n", drive, want,
           worst, nc, ns);
    CHECK(worst < 1e-9);
    CHECK(ns == 0 && nc <= 60);
  }
  et_fix_close(&f);
}

int main(void)
{
  steady("3.9 A", 0);
  steady("0.2 V", 1);
  steady("1.9 W", 2);
  long s6, s8, s0;
  double e6 = run("1e-6", 1, &s6), e8 = run("1e-8", 1, &s8), e0 = run("1e-6", 0, &s0);
  CHECK(e6 < 1e-4);
  CHECK(e8 < 1e-6);
  CHECK(e0 < 1e-4);
  CHECK(s6 <= 1.5 * s0); /* sigma(T) in the residual and the Jacobian: no extra steps */
  return check_result("test_et_sigma");
}
