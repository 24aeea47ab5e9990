/* A heated strip in a sheet against the fin solution of DESIGN.md section 6 (and, second,
 * with the heater's own sheet conductance G_h = 1.46e-4 W/K added on the strip, the
 * two-conductance fin: inside q/H + A cosh(m1 x), m1 = sqrt(H / (G + G_h)), outside
 * B cosh(m2 (X - |x|)), m2 = sqrt(H / G), temperature and flux continuous at the edge):
 * G theta'' - H theta + q 1{|x| < w/2} = 0 with G = 2 k h (heater sheet conductance 0),
 * H = h_top + h_bottom (emissivities 0), q = P / (L w) (tcr 0: uniform current). The
 * heater spans the whole 4 mm height of a 20 mm wide sheet with insulated edges
 * (convection_edge 0), so the exact solution is 1D; on the finite width 2X it is
 *   inside  theta = q/H + A cosh(m x),  outside theta = B cosh(m (X - |x|)),
 * which agrees with the infinite fin of section 6 to 1e-4 here. The steady sheet model
 * (Newton + CHOLMOD) must match within 1 % and converge at second order: the maximum
 * nodal error falls by about 4 per halving of the element size; with P2 elements
 * (solver.electrothermal.order 2) by about 8. */
#include "check.h"
#include "et_fixture.h"

static const char *const yaml =
    "schema: 1\nname: fin\ngeometry:\n  units: mm\n"
    "  outline: {shape: rectangle, size: [20, 4], seal_width: 0.5 mm}\n"
    "  heaters:\n"
    "    - name: strip\n      side: top\n      shape: strip\n      from: [0, -2]\n      to: [0, 2]\n      width: 2 mm\n"
    "      electrodes:\n        - {name: s, segment: [[-1, -2], [1, -2]]}\n"
    "        - {name: n, segment: [[-1, 2], [1, 2]]}\n"
    "materials:\n  overrides:\n"
    "    heater: {tcr: 0 1/K, sheet_conductance: 0 W/K, emissivity: 0}\n"
    "    sheet: {emissivity: 0}\n"
    "    environment: {convection_edge: 0 W/m^2/K}\n"
    "stages:\n  - {name: heat, heaters: {strip: 0.0137 W}, duration: 1 s}\n"
    "outputs: [temperature]\n";

/* Maximum nodal error relative to the peak rise, for element size h_mm. */
static double fin_error(double h_mm, int heater_conductance, int order, double *peak)
{
  char s1[64], s2[64], s3[64];
  snprintf(s1, sizeof s1, "mesh.size_min=%g mm", h_mm);
  snprintf(s2, sizeof s2, "mesh.size_max=%g mm", h_mm);
  snprintf(s3, sizeof s3, "solver.electrothermal.order=%d", order);
  const char *sets[] = {s1, s2, s3, "materials.overrides.heater.sheet_conductance=1.46e-4 W/K"};
  et_fix f;
  double err = NAN;
  CHECK_OK(et_fix_open(&f, yaml, heater_conductance ? 4 : 3, sets));
  if (f.et) {
    const r2i2_material *sh = &f.c->materials[R2I2_CARD_SHEET], *env = &f.c->materials[R2I2_CARD_ENVIRONMENT];
    double G = 2 * r2i2_material_value(sh, R2I2_SHEET_THERMAL_CONDUCTIVITY) * r2i2_material_value(sh, R2I2_SHEET_THICKNESS);
    double Gh = r2i2_material_value(&f.c->materials[R2I2_CARD_HEATER], R2I2_HEATER_SHEET_CONDUCTANCE);
    double H = r2i2_material_value(env, R2I2_ENV_CONVECTION_TOP) + r2i2_material_value(env, R2I2_ENV_CONVECTION_BOTTOM);
    double ta = r2i2_material_value(env, R2I2_ENV_AMBIENT_TEMPERATURE);
    double w = 2e-3, X = 10e-3, q = 0.0137 / (4e-3 * w), m1 = sqrt(H / (G + Gh)), m2 = sqrt(H / G), a = w / 2;
    /* q/H + A cosh(m1 a) = B cosh(m2 (X - a)),  (G + Gh) m1 A sinh(m1 a) = -G m2 B sinh(m2 (X - a)) */
    double c1 = cosh(m1 * a), s1h = (G + Gh) * m1 * sinh(m1 * a), c2 = cosh(m2 * (X - a)),
           s2h = G * m2 * sinh(m2 * (X - a));
    double A = -(q / H) / (c1 + s1h * c2 / s2h), B = -A * s1h / s2h;
    double fin0 = q / H + A;
    if (!heater_conductance) {
      double inf0 = q / H * (1 - exp(-m2 * a));
      CHECK_REL(fin0, inf0, 1e-4); /* the finite sheet is wide enough to be the fin of section 6 */
    }
    CHECK_OK(r2i2_et_steady(f.et, 0));
    const double *T = r2i2_et_temperature(f.et);
    err = 0;
    for (int i = 0; i < f.m->nnodes; ++i) {
      double x = fabs(f.m->xy[2 * i]);
      double want = x < a ? q / H + A * cosh(m1 * x) : B * cosh(m2 * (X - x));
      err = fmax(err, fabs(T[i] - ta - want));
    }
    *peak = fin0;
    err /= fin0;
    printf("P%d, G_h = %.3g W/K, h = %.3g mm: %d nodes, peak rise %.6g K, max nodal error %.3e of the peak\n", order,
           Gh, h_mm, f.m->nnodes, fin0, err);
  }
  et_fix_close(&f);
  return err;
}

int main(void)
{
  double peak, e[3];
  const double h[3] = {0.4, 0.2, 0.1};
  for (int gh = 0; gh < 2; ++gh) {
    for (int k = 0; k < 3; ++k)
      e[k] = fin_error(h[k], gh, 1, &peak);
    CHECK(e[2] < 0.01);
    for (int k = 0; k < 2; ++k) {
      double ratio = e[k] / e[k + 1];
      printf("error ratio %.3g -> %.3g mm: %.3f\n", h[k], h[k + 1], ratio);
      CHECK(ratio > 3.0 && ratio < 5.5);
    }
  }
  /* P2 (solver.electrothermal.order 2): third order at the nodes, the error falls by about
   * 8 per halving (measured 7.6, 7.5 and, with G_h, 5.6, 8.7: each ratio above 5 and the
   * two together above 40, an order of at least 2.66) */
  const double h2[3] = {0.4, 0.2, 0.1};
  for (int gh = 0; gh < 2; ++gh) {
    for (int k = 0; k < 3; ++k)
      e[k] = fin_error(h2[k], gh, 2, &peak);
    for (int k = 0; k < 2; ++k) {
      double ratio = e[k] / e[k + 1];
      printf("P2 error ratio %.3g -> %.3g mm: %.3f\n", h2[k], h2[k + 1], ratio);
      CHECK(ratio > 5.0 && ratio < 12.0);
    }
    CHECK(e[0] / e[2] > 40.0);
    CHECK(e[2] < 1e-6);
  }
  return check_result("test_et_fin");
}
