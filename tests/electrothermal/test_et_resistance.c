/* Resistance of heater shapes against DESIGN.md section 6: strip R = R_s L / w, annulus
 * R = R_s ln(r2/r1) / (2 pi) (polygonal edges: the chord tolerance is 3 um, so the
 * polygon's radii differ from the circle's by < 0.08 % and its resistance by < 0.1 %), and a linearly tapered trace
 * against R_s times the integral of ds / w(s). Each also checks sum q_e A_e = V I. */
#include "check.h"
#include "et_fixture.h"

static const char *const strip_yaml =
    "schema: 1\nname: r-strip\ngeometry:\n  units: mm\n"
    "  outline: {shape: rectangle, size: [50, 20], seal_width: 2 mm}\n"
    "  heaters:\n"
    "    - name: strip\n      side: top\n      shape: strip\n      from: [-13.7, 0.4]\n      to: [13.7, 0.4]\n      width: 3.3 mm\n"
    "      electrodes:\n        - {name: w, segment: [[-13.7, -1.25], [-13.7, 2.05]]}\n"
    "        - {name: e, segment: [[13.7, -1.25], [13.7, 2.05]]}\n"
    "mesh: {size_max: 2 mm, size_min: 0.5 mm}\n"
    "stages:\n  - {name: heat, heaters: {strip: 1.7 V}, duration: 1 s}\n"
    "outputs: [temperature]\n";

static const char *const annulus_yaml =
    "schema: 1\nname: r-annulus\ngeometry:\n  units: mm\n  tolerance: 0.003 mm\n"
    "  outline: {shape: rectangle, size: [50, 50], seal_width: 2 mm}\n"
    "  heaters:\n"
    "    - name: ring\n      side: top\n      shape: annulus\n      inner_radius: 4 mm\n      outer_radius: 12.5 mm\n"
    "      electrodes:\n"
    "        - {name: inner, pad: {shape: annulus, inner_radius: 4 mm, outer_radius: 4.5 mm}}\n"
    "        - {name: outer, pad: {shape: annulus, inner_radius: 12 mm, outer_radius: 12.5 mm}}\n"
    "mesh: {size_max: 0.5 mm, size_min: 0.3 mm}\n"
    "stages:\n  - {name: heat, heaters: {ring: 2 A}, duration: 1 s}\n"
    "outputs: [temperature]\n";

static const char *const taper_yaml =
    "schema: 1\nname: r-taper\ngeometry:\n  units: mm\n"
    "  outline: {shape: rectangle, size: [60, 20], seal_width: 2 mm}\n"
    "  heaters:\n"
    "    - name: taper\n      side: top\n      shape: trace\n      points: [[-20, 0], [20, 0]]\n      widths: [3 mm, 5 mm]\n"
    "      electrodes:\n        - {name: w, segment: [[-20, -1.5], [-20, 1.5]]}\n"
    "        - {name: e, segment: [[20, -2.5], [20, 2.5]]}\n"
    "mesh: {size_max: 2 mm, size_min: 0.25 mm}\n"
    "stages:\n  - {name: heat, heaters: {taper: 0.8 W}, duration: 1 s}\n"
    "outputs: [temperature]\n";

/* Drive the heater with stage 0 for a moment and check the Joule integral. */
static double measure(et_fix *f, double *joule_err)
{
  double t_end;
  CHECK_OK(r2i2_et_advance(f->et, 0, 0.0, 1e-6, &t_end));
  r2i2_et_heater hs;
  CHECK_OK(r2i2_et_heater_state(f->et, 0, &hs));
  *joule_err = fabs(hs.joule_integral - hs.power) / hs.power;
  double C, H, R0, alpha;
  CHECK_OK(r2i2_et_lumped_constants(f->et, 0, &C, &H, &R0, &alpha));
  /* R0 is referred to ambient: back to the reference temperature */
  const r2i2_material *ht = &f->c->materials[R2I2_CARD_HEATER];
  double ta = r2i2_material_value(&f->c->materials[R2I2_CARD_ENVIRONMENT], R2I2_ENV_AMBIENT_TEMPERATURE);
  return R0 / (1 + r2i2_material_value(ht, R2I2_HEATER_TCR) * (ta - r2i2_material_value(ht, R2I2_HEATER_REFERENCE_TEMPERATURE)));
}

int main(void)
{
  et_fix f;
  double jerr, rs = 0.05;

  CHECK_OK(et_fix_open(&f, strip_yaml, 0, NULL));
  if (f.et) {
    double R = measure(&f, &jerr);
    printf("strip: R = %.9g ohm, want %.9g; |sum qA - VI|/VI = %.2e\n", R, rs * 27.4 / 3.3, jerr);
    CHECK_REL(R, rs * 27.4 / 3.3, 2e-3);
    CHECK(jerr < 1e-10);
  }
  et_fix_close(&f);

  CHECK_OK(et_fix_open(&f, annulus_yaml, 0, NULL));
  if (f.et) {
    double R = measure(&f, &jerr), want = rs * log(12.0 / 4.5) / (2 * M_PI);
    printf("annulus: R = %.9g ohm, want %.9g (rel %.2e); |sum qA - VI|/VI = %.2e\n", R, want, R / want - 1, jerr);
    CHECK_REL(R, want, 2e-3);
    CHECK(jerr < 1e-10);
  }
  et_fix_close(&f);

  CHECK_OK(et_fix_open(&f, taper_yaml, 0, NULL));
  if (f.et) {
    /* w(s) = 3 + 2 s / 40 mm: integral of ds / w = L ln(w2/w1) / (w2 - w1) */
    double R = measure(&f, &jerr), want = rs * 40.0 * log(5.0 / 3.0) / 2.0;
    printf("taper: R = %.9g ohm, want %.9g (rel %.2e); |sum qA - VI|/VI = %.2e\n", R, want, R / want - 1, jerr);
    CHECK_REL(R, want, 2e-3);
    CHECK(jerr < 1e-10);
  }
  et_fix_close(&f);
  return check_result("test_et_resistance");
}
