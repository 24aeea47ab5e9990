/* Energy balance of the sheet model over heat-and-cool (radiation, edge convection and
 * sigma(T) all on): integral of P dt = stored + convected + radiated + edge losses within
 * 0.5 % of the input, and the input equals P times the heating time (power drive).
 * Then the events: `until: hot` must stop where the hottest node reaches
 * until_temperature, and `until: cooled` where it falls below (within 0.05 K). Last, an
 * inflated stage (one sheet outside the seals): the balance must still close; then
 * `until: set` must stop where the hottest node falls below the bond's flow_onset. */
#include "check.h"
#include "et_fixture.h"

/* the 40 x 30 mm sheet with a 20 x 3 mm strip heater both cases below use */
#define STRIP_SHEET                                                                                             \
  "geometry:\n  units: mm\n"                                                                                    \
  "  outline: {shape: rectangle, size: [40, 30], seal_width: 3 mm}\n"                                          \
  "  heaters:\n"                                                                                               \
  "    - name: strip\n      side: top\n      shape: strip\n      from: [-10, 0]\n      to: [10, 0]\n      width: 3 mm\n" \
  "      electrodes:\n        - {name: w, segment: [[-10, -1.5], [-10, 1.5]]}\n"                               \
  "        - {name: e, segment: [[10, -1.5], [10, 1.5]]}\n"                                                     \
  "mesh: {size_max: 2 mm, size_min: 0.4 mm}\n"

static const char *const yaml =
    "schema: 1\nname: energy\n" STRIP_SHEET
    "stages:\n  - {name: heat, pressure: -80 kPa, heaters: {strip: 1.3 W}, duration: 20 s}\n"
    "  - {name: cool, pressure: -80 kPa, duration: 25 s}\n"
    "  - {name: hot, pressure: -80 kPa, heaters: {strip: 1.3 W}, until: hot, until_temperature: 120 degC, duration: 30 s}\n"
    "  - {name: cooled, pressure: -80 kPa, until: cooled, until_temperature: 60 degC, duration: 60 s}\n"
    "  - {name: inflated, pressure: 10 kPa, heaters: {strip: 1.3 W}, duration: 10 s}\n"
    "  - {name: set, pressure: -80 kPa, until: set, duration: 60 s}\n"
    "outputs: [temperature]\n";

static double tmax_of(const et_fix *f)
{
  double t = -INFINITY;
  for (int i = 0; i < f->m->nnodes; ++i)
    t = fmax(t, r2i2_et_temperature(f->et)[i]);
  return t;
}

int main(void)
{
  et_fix f;
  CHECK_OK(et_fix_open(&f, yaml, 0, NULL));
  if (f.et) {
    double t_end, t = 0;
    CHECK_OK(r2i2_et_advance(f.et, 0, 0, 20, &t_end));
    double peak = tmax_of(&f);
    CHECK_OK(r2i2_et_advance(f.et, 1, 20, 45, &t_end));
    r2i2_et_energy e;
    r2i2_et_energy_get(f.et, &e);
    double losses = e.convection + e.radiation + e.edge, err = (e.input - e.stored - losses) / e.input;
    printf("peak %.2f K; in %.6g J, stored %.6g, convection %.6g, radiation %.6g, edge %.6g J; balance error %.2e\n",
           peak, e.input, e.stored, e.convection, e.radiation, e.edge, err);
    CHECK_REL(e.input, 1.3 * 20, 1e-9);
    CHECK(fabs(err) < 5e-3);
    /* the heat has not reached the outline (diffusion length sqrt(k t / rho c) = 2.4 mm at
     * 45 s, the outline 13.5 mm from the strip): the edge loss is nil to round-off and
     * the small dip of the consistent capacity ahead of the front (below ambient) */
    CHECK(e.radiation > 0 && e.convection > 0 && fabs(e.edge) < 1e-6 * e.input);
    t = t_end;
    CHECK_OK(r2i2_et_advance(f.et, 2, t, t + 30, &t_end));
    printf("until hot: stopped after %.4f s at T_max %.4f K (want 393.15)\n", t_end - t, tmax_of(&f));
    CHECK(t_end < t + 30);
    CHECK_ABS(tmax_of(&f), 393.15, 0.05);
    t = t_end;
    CHECK_OK(r2i2_et_advance(f.et, 3, t, t + 60, &t_end));
    printf("until cooled: stopped after %.4f s at T_max %.4f K (want 333.15)\n", t_end - t, tmax_of(&f));
    CHECK(t_end < t + 60);
    CHECK_ABS(tmax_of(&f), 333.15, 0.05);
    t = t_end;
    r2i2_et_energy e0;
    r2i2_et_energy_get(f.et, &e0);
    CHECK_OK(r2i2_et_advance(f.et, 4, t, t + 10, &t_end));
    r2i2_et_energy_get(f.et, &e);
    double din = e.input - e0.input;
    double dbal = din - (e.stored - e0.stored) - (e.convection - e0.convection) - (e.radiation - e0.radiation) -
                  (e.edge - e0.edge);
    printf("inflated: in %.6g J, balance error %.2e, T_max %.2f K\n", din, dbal / din, tmax_of(&f));
    CHECK_REL(din, 13.0, 1e-9);
    CHECK(fabs(dbal) < 5e-3 * din);
    t = t_end;
    double onset = r2i2_material_value(&f.c->materials[R2I2_CARD_BOND], R2I2_BOND_FLOW_ONSET);
    CHECK_OK(r2i2_et_advance(f.et, 5, t, t + 60, &t_end));
    printf("until set: stopped after %.4f s at T_max %.4f K (flow onset %.2f K)\n", t_end - t, tmax_of(&f), onset);
    CHECK(t_end < t + 60);
    CHECK_ABS(tmax_of(&f), onset, 0.05);
  }
  et_fix_close(&f);

  /* accuracy does not depend on a stage's place: the same 10 s heat-up from ambient as the
   * first stage, and as the fourth after 20 s heating, 25 s cooling and an unpowered
   * until: steady stage (which returns the laminate to ambient exactly) must give the same
   * temperatures (the energy integrals restart per stage, so the error norm is the same);
   * the earlier cumulative integrals made the fifth stage of a schedule 0.6 K off at rtol
   * 1e-8 */
  static const char *const place_yaml =
      "schema: 1\nname: place\n" STRIP_SHEET
      "stages:\n  - {name: heat, pressure: -80 kPa, heaters: {strip: 1.3 W}, duration: 20 s}\n"
      "  - {name: cool, pressure: -80 kPa, duration: 25 s}\n"
      "  - {name: rest, pressure: -80 kPa, until: steady, duration: 1 s}\n"
      "  - {name: again, pressure: -80 kPa, heaters: {strip: 1.3 W}, duration: 10 s}\n"
      "outputs: [temperature]\n"
      "solver:\n  electrothermal: {rtol: 1e-8}\n";
  et_fix a, b;
  CHECK_OK(et_fix_open(&a, place_yaml, 0, NULL));
  CHECK_OK(et_fix_open(&b, place_yaml, 0, NULL));
  if (a.et && b.et) {
    double t_end, ta = r2i2_material_value(&a.c->materials[R2I2_CARD_ENVIRONMENT], R2I2_ENV_AMBIENT_TEMPERATURE), far = 0;
    CHECK_OK(r2i2_et_advance(a.et, 3, 0, 10, &t_end));
    CHECK_OK(r2i2_et_advance(b.et, 0, 0, 20, &t_end));
    CHECK_OK(r2i2_et_advance(b.et, 1, 20, 45, &t_end));
    CHECK_OK(r2i2_et_advance(b.et, 2, 45, 46, &t_end));
    for (int i = 0; i < b.m->nnodes; ++i)
      far = fmax(far, fabs(r2i2_et_temperature(b.et)[i] - ta));
    CHECK_OK(r2i2_et_advance(b.et, 3, 46, 56, &t_end));
    double diff = 0;
    for (int i = 0; i < a.m->nnodes; ++i)
      diff = fmax(diff, fabs(r2i2_et_temperature(a.et)[i] - r2i2_et_temperature(b.et)[i]));
    printf("stage place: after the steady rest max |T - Ta| = %.2e K; 10 s heat-up first and fourth differ by %.2e K "
           "at most (T_max %.4f K)\n", far, diff, tmax_of(&a));
    CHECK(far < 1e-9);
    CHECK(diff < 1e-6);
  }
  et_fix_close(&a);
  et_fix_close(&b);

  /* until_temperature on a stage without a temperature event: the message says what the
   * key needs, not that it is unknown */
  const char *bad[] = {"stages[0].until_temperature=100 degC"};
  CHECK_FAILS(et_fix_open(&f, yaml, 1, bad), R2I2_CASE, "until_temperature needs 'until: hot' or 'until: cooled'");
  r2i2_error_clear();
  et_fix_close(&f);
  return check_result("test_et_energy");
}
