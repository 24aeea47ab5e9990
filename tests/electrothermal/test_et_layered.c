/* The `layered` fidelity.
 * 1. Thick slab, early times: a heater covering the whole sheet (no in-plane gradients),
 *    no losses, a 5 mm thick top sheet: the heated face follows the semi-infinite solid
 *    under a surface flux q, theta_s = 2 q sqrt(t / (pi k rho c)), while the heat has not
 *    reached the back (penetration sqrt(alpha t) = 1.2 mm at 10 s). With 64 linear cells
 *    (dz = 0.078 mm) the face temperature must agree within 1 % at t = 10 s, and the error
 *    must fall when the cells are halved (second order in dz at fixed t).
 * 2. Thin limit: with 20 um sheets the through-thickness drop vanishes, and the layered
 *    interface temperature must match the `sheet` model at every node within 0.5 % of the
 *    peak rise. The heater covers the whole sheet (uniform source, faces convecting and
 *    radiating, edges insulated), so neither model has an in-plane gradient and the
 *    comparison holds the through-thickness model alone: the in-plane discretisations
 *    differ (`sheet` uses consistent matrices, `layered` lumped ones) and are verified
 *    on their own (test_et_fin, test_et_strip).
 * 3. Through-thickness steady state: the heater over the whole sheet on the top face
 *    (source q = P / A on level 0), convection h_t = 10 on the top and h_b = 4 W/m^2K on
 *    the bottom face, no radiation, insulated edges, sheets pressed together. With
 *    R = 2 h / k + 1 / h_c (two sheets of thickness h in series with the contact
 *    conductance h_c = 1e6 W/m^2K, the model's stated value) the exact 1D balance is
 *      q_b = h_b theta_t / (1 + h_b R),  q_t = h_t theta_t,  q_t + q_b = q,
 *      theta_t - theta_b = q_b R,  interface (mean of the inner faces)
 *      = (theta_t - q_b h / k + theta_b + q_b h / k) / 2,
 *    whose conduction profile is piecewise linear, so linear cells hold it exactly: after
 *    35 time constants (e^-35 ~ 6e-16) the top face, the bottom face and the interface must
 *    match within 1e-5 K (the integrator's atol 1e-7 K, rtol 1e-9) and the difference
 *    between the faces within 1e-4 of itself. The `sheet` model's answer q / (h_t + h_b)
 *    lies between the faces; the layered top face (the heater's) is above it. */
#include "check.h"
#include "et_fixture.h"

static const char *const slab_yaml =
    "schema: 1\nname: slab\ngeometry:\n  units: mm\n"
    "  outline: {shape: rectangle, size: [6, 3], seal_width: 0.5 mm}\n"
    "  heaters:\n"
    "    - name: sheet\n      side: top\n      shape: rectangle\n      size: [6, 3]\n"
    "      electrodes:\n        - {name: w, segment: [[-3, -1.5], [-3, 1.5]]}\n"
    "        - {name: e, segment: [[3, -1.5], [3, 1.5]]}\n"
    "materials:\n  overrides:\n"
    "    heater: {tcr: 0 1/K, sheet_conductance: 0 W/K, emissivity: 0, areal_mass: 0.0001 kg/m^2,"
    " specific_heat: 1 J/kg/K}\n"
    "    sheet: {emissivity: 0, thickness: 5 mm}\n"
    "    environment: {convection_top: 0 W/m^2/K, convection_bottom: 0 W/m^2/K, convection_edge: 0 W/m^2/K}\n"
    "mesh: {size_max: 1.5 mm, size_min: 1.5 mm}\n"
    "stages:\n  - {name: heat, pressure: -80 kPa, heaters: {sheet: 0.018 W}, duration: 10 s}\n"
    "outputs: [temperature]\n"
    "solver:\n  electrothermal: {fidelity: layered, rtol: 1e-7, atol: 1e-5 K, max_step: 0.05 s}\n";

static const char *const thin_yaml =
    "schema: 1\nname: thin\ngeometry:\n  units: mm\n"
    "  outline: {shape: rectangle, size: [16, 8], seal_width: 1 mm}\n"
    "  heaters:\n"
    "    - name: sheet\n      side: top\n      shape: rectangle\n      size: [16, 8]\n"
    "      electrodes:\n        - {name: w, segment: [[-8, -4], [-8, 4]]}\n"
    "        - {name: e, segment: [[8, -4], [8, 4]]}\n"
    "materials:\n  overrides:\n    sheet: {thickness: 0.02 mm}\n"
    "    heater: {tcr: 0 1/K}\n    environment: {convection_edge: 0 W/m^2/K}\n"
    "mesh: {size_max: 2 mm, size_min: 2 mm}\n"
    "stages:\n  - {name: heat, pressure: -80 kPa, heaters: {sheet: 0.2 W}, duration: 8 s}\n"
    "outputs: [temperature]\n";

static const char *const through_yaml =
    "schema: 1\nname: through\ngeometry:\n  units: mm\n"
    "  outline: {shape: rectangle, size: [6, 3], seal_width: 0.5 mm}\n"
    "  heaters:\n"
    "    - name: sheet\n      side: top\n      shape: rectangle\n      size: [6, 3]\n"
    "      electrodes:\n        - {name: w, segment: [[-3, -1.5], [-3, 1.5]]}\n"
    "        - {name: e, segment: [[3, -1.5], [3, 1.5]]}\n"
    "materials:\n  overrides:\n"
    "    heater: {tcr: 0 1/K, emissivity: 0}\n"
    "    sheet: {emissivity: 0}\n"
    "    environment: {convection_top: 10 W/m^2/K, convection_bottom: 4 W/m^2/K, convection_edge: 0 W/m^2/K}\n"
    "mesh: {size_max: 1.5 mm, size_min: 1.5 mm}\n"
    "stages:\n  - {name: heat, pressure: -80 kPa, heaters: {sheet: 0.0252 W}, duration: 1500 s}\n"
    "outputs: [temperature]\n"
    "solver:\n  electrothermal: {fidelity: layered, layers: 3, rtol: 1e-9, atol: 1e-7 K, max_step: 50 s}\n";

static void through_thickness(void)
{
  et_fix f;
  CHECK_OK(et_fix_open(&f, through_yaml, 0, NULL));
  if (f.et) {
    const r2i2_material *sh = &f.c->materials[R2I2_CARD_SHEET], *env = &f.c->materials[R2I2_CARD_ENVIRONMENT];
    double k = r2i2_material_value(sh, R2I2_SHEET_THERMAL_CONDUCTIVITY), h = r2i2_material_value(sh, R2I2_SHEET_THICKNESS);
    double ta = r2i2_material_value(env, R2I2_ENV_AMBIENT_TEMPERATURE);
    double ht = r2i2_material_value(env, R2I2_ENV_CONVECTION_TOP), hb = r2i2_material_value(env, R2I2_ENV_CONVECTION_BOTTOM);
    double q = 0.0252 / (6e-3 * 3e-3), R = 2 * h / k + 1 / 1e6;
    double theta_t = q / (ht + hb / (1 + hb * R)), qb = hb * theta_t / (1 + hb * R), theta_b = qb / hb;
    double inter = 0.5 * (theta_t - qb * h / k + theta_b + qb * h / k), sheet = q / (ht + hb);
    double t_end;
    CHECK_OK(r2i2_et_advance(f.et, 0, 0, 1500, &t_end));
    double worst[3] = {0, 0, 0}, dworst = 0;
    for (int i = 0; i < f.m->nnodes; ++i) {
      double top = r2i2_et_face_temperature(f.et, i, 0) - ta, bot = r2i2_et_face_temperature(f.et, i, 1) - ta;
      double mid = r2i2_et_temperature(f.et)[i] - ta;
      worst[0] = fmax(worst[0], fabs(top - theta_t));
      worst[1] = fmax(worst[1], fabs(bot - theta_b));
      worst[2] = fmax(worst[2], fabs(mid - inter));
      dworst = fmax(dworst, fabs((top - bot) / (qb * R) - 1));
    }
    printf("through-thickness: exact top %.6f, bottom %.6f, interface %.6f K (sheet model %.6f K); worst "
           "node errors %.2e, %.2e, %.2e K; face difference %.6f K, rel. error %.2e\n",
           theta_t, theta_b, inter, sheet, worst[0], worst[1], worst[2], qb * R, dworst);
    CHECK(worst[0] < 1e-5 && worst[1] < 1e-5 && worst[2] < 1e-5);
    CHECK(dworst < 1e-4);
  }
  et_fix_close(&f);
}

static double slab_error(int cells, double *got, double *want)
{
  char s1[64];
  snprintf(s1, sizeof s1, "solver.electrothermal.layers=%d", cells);
  const char *sets[] = {s1};
  et_fix f;
  double err = NAN;
  CHECK_OK(et_fix_open(&f, slab_yaml, 1, sets));
  if (f.et) {
    const r2i2_material *sh = &f.c->materials[R2I2_CARD_SHEET];
    double k = r2i2_material_value(sh, R2I2_SHEET_THERMAL_CONDUCTIVITY);
    double rc = r2i2_material_value(sh, R2I2_SHEET_DENSITY) * r2i2_material_value(sh, R2I2_SHEET_SPECIFIC_HEAT);
    double ta = r2i2_material_value(&f.c->materials[R2I2_CARD_ENVIRONMENT], R2I2_ENV_AMBIENT_TEMPERATURE);
    double q = 0.018 / (6e-3 * 3e-3), t_end;
    CHECK_OK(r2i2_et_advance(f.et, 0, 0, 10, &t_end));
    *want = 2 * q * sqrt(10.0 / (M_PI * k * rc));
    *got = r2i2_et_face_temperature(f.et, 0, 0) - ta;
    err = fabs(*got / *want - 1);
    printf("slab, %d cells: face rise %.6g K, semi-infinite %.6g K, rel error %.3e\n", cells, *got, *want, err);
  }
  et_fix_close(&f);
  return err;
}

int main(void)
{
  double got, want;
  double e32 = slab_error(32, &got, &want), e64 = slab_error(64, &got, &want);
  CHECK(e64 < 0.01);
  printf("slab error ratio 32 -> 64 cells: %.3f\n", e32 / e64);
  CHECK(e32 / e64 > 3.0 && e32 / e64 < 5.0);

  et_fix fs, fl;
  const char *layered[] = {"solver.electrothermal.fidelity=layered", "solver.electrothermal.layers=2"};
  CHECK_OK(et_fix_open(&fs, thin_yaml, 0, NULL));
  CHECK_OK(et_fix_open(&fl, thin_yaml, 2, layered));
  if (fs.et && fl.et) {
    double t_end, peak = 0, diff = 0;
    CHECK_OK(r2i2_et_advance(fs.et, 0, 0, 8, &t_end));
    CHECK_OK(r2i2_et_advance(fl.et, 0, 0, 8, &t_end));
    double ta = r2i2_material_value(&fs.c->materials[R2I2_CARD_ENVIRONMENT], R2I2_ENV_AMBIENT_TEMPERATURE);
    for (int i = 0; i < fs.m->nnodes; ++i) {
      double a = r2i2_et_temperature(fs.et)[i], b = r2i2_et_temperature(fl.et)[i];
      peak = fmax(peak, a - ta);
      diff = fmax(diff, fabs(a - b));
    }
    printf("thin limit: peak rise %.4f K, max |layered - sheet| %.4f K (%.3e of the peak)\n", peak, diff, diff / peak);
    CHECK(diff < 5e-3 * peak);
  }
  et_fix_close(&fs);
  et_fix_close(&fl);
  through_thickness();
  return check_result("test_et_layered");
}
