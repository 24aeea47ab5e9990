/* sigma(T) coupling of the current, re-solved to a tolerance (solver.electrothermal.
 * sigma_tolerance), in the `sheet` model. A 20 mm square heater covering the whole
 * laminate, current driven, no radiation and no edge loss: the temperature stays uniform,
 * R(theta) = R0 (1 + alpha' theta) exactly, and the FEM model must follow DESIGN.md
 * section 6: theta(t) = theta_inf (1 - exp(-t/tau)), theta_inf = I^2 R0 / (H - I^2 R0 alpha'),
 * tau = C / (H - I^2 R0 alpha'), with C, H, R0 computed here from the cards. The
 * resistance rise is large (I^2 R0 alpha' / H = 0.37), so a lagged source shows.
 * Required: within 0.5 % at tau/2, tau, 3 tau at the default tolerance 1e-3; the error
 * must shrink with the tolerance (1e-2 > 4 x 1e-3, and > 1e-4), and be below 5e-4 at 1e-5
 * (the floor of the scheme: the source is frozen within each integrator step). */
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
    "solver:\n  electrothermal: {fidelity: sheet, rtol: 1e-8, atol: 1e-6 K}\n";

int main(void)
{
  const char *tols[] = {"1e-2", "1e-3", "1e-4", "1e-5"};
  double err[4] = {0};
  for (int k = 0; k < 4; ++k) {
    char set[96];
    snprintf(set, sizeof set, "solver.electrothermal.sigma_tolerance=%s", tols[k]);
    const char *sets[] = {set};
    et_fix f;
    CHECK_OK(et_fix_open(&f, yaml, 1, sets));
    if (!f.et) {
      et_fix_close(&f);
      continue;
    }
    const r2i2_material *sh = &f.c->materials[R2I2_CARD_SHEET], *ht = &f.c->materials[R2I2_CARD_HEATER],
                        *env = &f.c->materials[R2I2_CARD_ENVIRONMENT];
    double A = 4e-4, ta = r2i2_material_value(env, "ambient_temperature"), I = 3.9;
    double C = A * (2 * r2i2_material_value(sh, "density") * r2i2_material_value(sh, "specific_heat") *
                        r2i2_material_value(sh, "thickness") +
                    r2i2_material_value(ht, "areal_mass") * r2i2_material_value(ht, "specific_heat"));
    double H = A * (r2i2_material_value(env, "convection_top") + r2i2_material_value(env, "convection_bottom"));
    double al0 = r2i2_material_value(ht, "tcr"), f0 = 1 + al0 * (ta - r2i2_material_value(ht, "reference_temperature"));
    double R0 = r2i2_material_value(ht, "sheet_resistance") * f0, al = al0 / f0; /* one square */
    double D = H - I * I * R0 * al, th_inf = I * I * R0 / D, tau = C / D;
    double t = 0, t_end;
    const double times[] = {0.5 * tau, tau, 3 * tau};
    for (int j = 0; j < 3; ++j) {
      CHECK_OK(r2i2_et_advance(f.et, 0, t, times[j], &t_end));
      t = t_end;
      double want = th_inf * (1 - exp(-times[j] / tau)), worst = 0;
      for (int i = 0; i < r2i2_et_nnodes(f.et); ++i)
        worst = fmax(worst, fabs((r2i2_et_temperature(f.et)[i] - ta) / want - 1));
      err[k] = fmax(err[k], worst);
    }
    long ns, nj, nc;
    r2i2_et_stats(f.et, &ns, &nj, &nc);
    printf("sigma_tolerance %s: theta_inf %.5g K, tau %.5g s, gain/H %.3f; max rel. error %.3e; %ld steps, %ld "
           "current solves\n",
           tols[k], th_inf, tau, I * I * R0 * al / H, err[k], ns, nc);
    et_fix_close(&f);
  }
  CHECK(err[1] < 5e-3);
  CHECK(err[0] > 4 * err[1] && err[0] > err[2]); /* proportional to the tolerance above the floor */
  CHECK(err[3] < 5e-4);
  return check_result("test_et_sigma");
}
