/* The lumped heater with TCR against DESIGN.md section 6: C theta' = I^2 R0 (1 + alpha
 * theta) - H theta, theta_inf = I^2 R0 / (H - I^2 R0 alpha), tau = C / (H - I^2 R0 alpha).
 * C, H and R0 are computed here from the cards and the strip's area (not taken from the
 * model); theta(t) is compared at t = tau and t = 8 tau within 0.5 %. Then the runaway
 * diagnostic: a current above the threshold sqrt(H / (R0 alpha)) must stop the run with
 * R2I2_NUMERIC naming the heater, in the lumped and in the sheet model. */
#include "check.h"
#include "et_fixture.h"

static const char *const yaml =
    "schema: 1\nname: lumped\ngeometry:\n  units: mm\n"
    "  outline: {shape: rectangle, size: [50, 20], seal_width: 2 mm}\n"
    "  heaters:\n"
    "    - name: strip\n      side: top\n      shape: strip\n      from: [-12.5, 0]\n      to: [12.5, 0]\n"
    "      width: 3.5 mm\n"
    "      electrodes:\n        - {name: w, segment: [[-12.5, -1.75], [-12.5, 1.75]]}\n"
    "        - {name: e, segment: [[12.5, -1.75], [12.5, 1.75]]}\n"
    "mesh: {size_max: 2 mm, size_min: 0.5 mm}\n"
    "stages:\n  - {name: heat, heaters: {strip: 0.6 A}, duration: 1000 s}\n"
    "  - {name: hot, heaters: {strip: 3 A}, duration: 1000 s}\n"
    "outputs: [temperature]\n"
    "solver:\n  electrothermal: {fidelity: lumped, rtol: 1e-8, atol: 1e-6 K}\n";

int main(void)
{
  et_fix f;
  CHECK_OK(et_fix_open(&f, yaml, 0, NULL));
  if (f.et) {
    const r2i2_material *sh = &f.c->materials[R2I2_CARD_SHEET], *ht = &f.c->materials[R2I2_CARD_HEATER],
                        *env = &f.c->materials[R2I2_CARD_ENVIRONMENT];
    double A = 25e-3 * 3.5e-3, ta = r2i2_material_value(env, R2I2_ENV_AMBIENT_TEMPERATURE);
    double C = A * (2 * r2i2_material_value(sh, R2I2_SHEET_DENSITY) * r2i2_material_value(sh, R2I2_SHEET_SPECIFIC_HEAT) *
                        r2i2_material_value(sh, R2I2_SHEET_THICKNESS) +
                    r2i2_material_value(ht, R2I2_HEATER_AREAL_MASS) * r2i2_material_value(ht, R2I2_HEATER_SPECIFIC_HEAT));
    double H = A * (r2i2_material_value(env, R2I2_ENV_CONVECTION_TOP) + r2i2_material_value(env, R2I2_ENV_CONVECTION_BOTTOM) +
                    4 * 5.670374419e-8 * ta * ta * ta *
                        (r2i2_material_value(ht, R2I2_HEATER_EMISSIVITY) + r2i2_material_value(sh, R2I2_SHEET_EMISSIVITY)));
    double al0 = r2i2_material_value(ht, R2I2_HEATER_TCR), f0 = 1 + al0 * (ta - r2i2_material_value(ht, R2I2_HEATER_REFERENCE_TEMPERATURE));
    double R0 = r2i2_material_value(ht, R2I2_HEATER_SHEET_RESISTANCE) * 25.0 / 3.5 * f0, al = al0 / f0, I = 0.6;
    double D = H - I * I * R0 * al, th_inf = I * I * R0 / D, tau = C / D;
    double Cm, Hm, R0m, alm;
    CHECK_OK(r2i2_et_lumped_constants(f.et, 0, &Cm, &Hm, &R0m, &alm));
    printf("C %.6g (model %.6g) J/K, H %.6g (%.6g) W/K, R0 %.6g (%.6g) ohm; theta_inf %.6g K, tau %.6g s\n", C, Cm, H,
           Hm, R0, R0m, th_inf, tau);
    double t_end, t = 0;
    const double times[2] = {tau, 8 * tau};
    for (int k = 0; k < 2; ++k) {
      CHECK_OK(r2i2_et_advance(f.et, 0, t, times[k], &t_end));
      t = t_end;
      double th = -INFINITY, want = th_inf * (1 - exp(-times[k] / tau));
      for (int i = 0; i < r2i2_et_nnodes(f.et); ++i)
        th = fmax(th, r2i2_et_temperature(f.et)[i]);
      th -= ta;
      printf("t = %.4g s: theta %.6g K, want %.6g K (rel %.2e)\n", times[k], th, want, th / want - 1);
      CHECK_REL(th, want, 5e-3);
    }
    /* 3 A is far above the threshold: the stage must refuse to start */
    CHECK_FAILS(r2i2_et_advance(f.et, 1, t, t + 10, &t_end), R2I2_NUMERIC, "heater 'strip' runs away");
  }
  et_fix_close(&f);

  /* the same in the sheet model: stops when the hottest node passes 1000 K */
  const char *sets[] = {"solver.electrothermal.fidelity=sheet", "solver.electrothermal.rtol=1e-5",
                        "solver.electrothermal.atol=0.01 K"};
  CHECK_OK(et_fix_open(&f, yaml, 3, sets));
  if (f.et) {
    double t_end;
    int rc = r2i2_et_advance(f.et, 1, 0, 1000, &t_end);
    long ns, nj, nc;
    r2i2_et_stats(f.et, &ns, &nj, &nc);
    printf("sheet: %ld steps, %ld Jacobians, %ld current solves: %s\n", ns, nj, nc, r2i2_error_message());
    CHECK(rc == R2I2_NUMERIC && strstr(r2i2_error_message(), "above the sheet's max_temperature") &&
          strstr(r2i2_error_message(), "runs away"));
    r2i2_error_clear();
  }
  et_fix_close(&f);

  /* constant power, tcr 0: no runaway, only too hot. The message names the card's limit
   * and its source and says how to raise it; raised to 1500 K the same stage runs. */
  static const char *const hot_yaml =
      "schema: 1\nname: hot\ngeometry:\n  units: mm\n"
      "  outline: {shape: rectangle, size: [30, 12], seal_width: 2 mm}\n"
      "  heaters:\n"
      "    - name: strip\n      side: top\n      shape: strip\n      from: [-10, 0]\n      to: [10, 0]\n"
      "      width: 3 mm\n      electrodes:\n        - {name: w, segment: [[-10, -1.5], [-10, 1.5]]}\n"
      "        - {name: e, segment: [[10, -1.5], [10, 1.5]]}\n"
      "materials:\n  overrides:\n    heater: {tcr: 0 1/K}\n"
      "mesh: {size_max: 2 mm, size_min: 1 mm}\n"
      "stages:\n  - {name: burn, pressure: -80 kPa, heaters: {strip: 6 W}, duration: 20 s}\n"
      "outputs: [temperature]\n";
  CHECK_OK(et_fix_open(&f, hot_yaml, 0, NULL));
  if (f.et) {
    double t_end;
    int rc = r2i2_et_advance(f.et, 0, 0, 20, &t_end);
    printf("6 W, tcr 0: %s\n", r2i2_error_message());
    CHECK(rc == R2I2_NUMERIC && strstr(r2i2_error_message(), "max_temperature 723.15 K (assumed: nylon 6,6") &&
          strstr(r2i2_error_message(), "materials.overrides.sheet.max_temperature") &&
          !strstr(r2i2_error_message(), "runs away"));
    r2i2_error_clear();
  }
  et_fix_close(&f);
  const char *raise[] = {"materials.overrides.sheet.max_temperature=1500 K"};
  CHECK_OK(et_fix_open(&f, hot_yaml, 1, raise));
  if (f.et) {
    double t_end;
    CHECK_OK(r2i2_et_advance(f.et, 0, 0, 20, &t_end));
    double tmax = 0;
    for (int i = 0; i < r2i2_et_nnodes(f.et); ++i)
      tmax = fmax(tmax, r2i2_et_temperature(f.et)[i]);
    printf("6 W with max_temperature 1500 K: T_max %.1f K after 20 s\n", tmax);
    CHECK(tmax > 723.15 && tmax < 1500);
  }
  et_fix_close(&f);
  return check_result("test_et_lumped");
}
