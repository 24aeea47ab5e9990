/* The seal half-width under a long strip heater against the fin formula of DESIGN.md
 * section 6. A 2 mm strip crosses a 20 x 12 mm sheet with insulated edges (so the steady
 * temperature is the 1D fin on the finite width 2X: inside q/H + A cosh(m x), outside
 * B cosh(m (X - |x|))); after a long vacuum dwell at that temperature the bond is full
 * wherever T exceeds the flow onset and absent elsewhere, so the seal is 2 x* wide with
 * B cosh(m (X - x*)) = T_onset - T_ambient. The measured width (P1 field of bond degrees,
 * 0.5 crossing) lies within one element of it: the mesh error of a step sampled at
 * nodes (h = 0.2 mm); the steady temperature's own error (1e-3 of the rise) moves x* by
 * micrometres. */
#include <math.h>

#include "check.h"
#include "electrothermal/et_fixture.h"
#include "mesh/locate.h"
#include "physics/seal/seal.h"
#include "physics/seal/width.h"

static const char *const yaml =
    "schema: 1\nname: seal-fin\ngeometry:\n  units: mm\n"
    "  outline: {shape: rectangle, size: [20, 12], seal_width: 0.5 mm}\n"
    "  heaters:\n"
    "    - name: strip\n      side: top\n      shape: strip\n      from: [0, -6]\n      to: [0, 6]\n      width: 2 mm\n"
    "      electrodes:\n        - {name: s, segment: [[-1, -6], [1, -6]]}\n"
    "        - {name: n, segment: [[-1, 6], [1, 6]]}\n"
    "mesh: {size_min: 0.2 mm, size_max: 0.2 mm}\n"
    "materials:\n  overrides:\n"
    "    heater: {tcr: 0 1/K, sheet_conductance: 0 W/K, emissivity: 0}\n"
    "    sheet: {emissivity: 0}\n"
    "    environment: {convection_edge: 0 W/m^2/K}\n"
    "stages:\n  - {name: heat, pressure: -80 kPa, heaters: {strip: 0.46 W}, duration: 1000 s}\n"
    "outputs: [seal_width]\n";

int main(void)
{
  et_fix f;
  CHECK_OK(et_fix_open(&f, yaml, 0, NULL));
  r2i2_bond_params p;
  r2i2_locator *loc = NULL;
  if (f.et) {
    CHECK_OK(r2i2_bond_params_from_case(f.c, &p));
    const r2i2_material *sh = &f.c->materials[R2I2_CARD_SHEET], *env = &f.c->materials[R2I2_CARD_ENVIRONMENT];
    double G = 2 * r2i2_material_value(sh, R2I2_SHEET_THERMAL_CONDUCTIVITY) * r2i2_material_value(sh, R2I2_SHEET_THICKNESS);
    double H = r2i2_material_value(env, R2I2_ENV_CONVECTION_TOP) + r2i2_material_value(env, R2I2_ENV_CONVECTION_BOTTOM);
    double ta = r2i2_material_value(env, R2I2_ENV_AMBIENT_TEMPERATURE);
    double w = 2e-3, X = 10e-3, q = 0.46 / (12e-3 * w), m = sqrt(H / G), a = w / 2;
    double A = -(q / H) / (cosh(m * a) + sinh(m * a) / tanh(m * (X - a)));
    double B = -A * sinh(m * a) / sinh(m * (X - a));
    double theta_on = p.flow_onset - ta;
    CHECK(B * cosh(m * (X - a)) > theta_on); /* the onset is crossed outside the trace */
    double xstar = X - acosh(theta_on / B) / m;
    /* the infinite fin of section 6 gives nearly the same crossing */
    double xinf = log((q / H) * sinh(m * a) / theta_on) / m;
    printf("fin: onset crossed at x* = %.4f mm (finite sheet), %.4f mm (section 6)\n", 1e3 * xstar, 1e3 * xinf);
    CHECK_ABS(xstar, xinf, 0.05e-3);

    CHECK_OK(r2i2_et_steady(f.et, 0));
    const double *T = r2i2_et_temperature(f.et);
    double *D = malloc((size_t)f.m->nnodes * sizeof *D);
    for (int i = 0; i < f.m->nnodes; ++i) {
      r2i2_bond_point s = {0};
      r2i2_bond_point_step(&p, &s, T[i], T[i], 1000.0, 1, 0);
      D[i] = s.degree;
    }
    CHECK_OK(r2i2_locator_create(f.m, &loc));
    const r2i2_heater *Hh = &f.c->layout.heaters[0];
    double s[64], wd[64];
    int n = 0;
    CHECK_OK(r2i2_seal_width_profile(loc, D, R2I2_ON_NODES, &Hh->centreline, 0, 1e-3, 3e-3, 0.25 * f.m->h_min, 8e-3, 64, s, wd, &n));
    CHECK(n >= 5);
    double h = 0.2e-3;
    for (int k = 0; k < n; ++k) {
      CHECK_ABS(wd[k], 2 * xstar, h);
      if (k == 0)
        printf("seal width %.4f mm at the first station against 2 x* = %.4f mm (mesh h = %.2f mm)\n", 1e3 * wd[k],
               2e3 * xstar, 1e3 * h);
    }
    free(D);
  }
  r2i2_locator_destroy(&loc);
  et_fix_close(&f);
  return check_result("test_seal_fin");
}
