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
 *    on their own (test_et_fin, test_et_strip). */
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
    double k = r2i2_material_value(sh, "thermal_conductivity");
    double rc = r2i2_material_value(sh, "density") * r2i2_material_value(sh, "specific_heat");
    double ta = r2i2_material_value(&f.c->materials[R2I2_CARD_ENVIRONMENT], "ambient_temperature");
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
    double ta = r2i2_material_value(&fs.c->materials[R2I2_CARD_ENVIRONMENT], "ambient_temperature");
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
  return check_result("test_et_layered");
}
