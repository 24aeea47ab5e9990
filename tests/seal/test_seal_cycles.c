/* The paper's reconfigurability test at the point level: 50 cycles of forming under
 * vacuum (180 degC for 3 s), cooling until set, inflating, reheating while inflated
 * until the seal releases, and re-forming. Every cycle must form the same bond, set at
 * the same temperature and release: nothing drifts (exact equality, since each cycle
 * starts from a released, fully reset point). */
#include <math.h>

#include "check.h"
#include "seal_fixture.h"

int main(void)
{
  r2i2_bond_params p;
  CHECK_OK(seal_fixture(&p, 2 * 7e3 * 0.05)); /* 7 kPa, R = 50 mm: 700 J/m^2 */
  r2i2_bond_point s = {0};
  double first_cold = NAN, first_set_T = NAN;
  int released_all = 1;
  for (int cycle = 0; cycle < 50; ++cycle) {
    /* form: heat to 180 degC in contact for 3 s (steps of 0.1 s) */
    for (int i = 0; i < 30; ++i)
      r2i2_bond_point_step(&p, &s, 453.15, 453.15, 0.1, 1, 0);
    CHECK(s.degree == 1.0);
    /* cool under vacuum at 5 K per 0.1 s until set */
    double T = 453.15, set_T = NAN;
    while (T > 296.15) {
      double Tn = fmax(296.15, T - 5.0);
      r2i2_bond_point_step(&p, &s, T, Tn, 0.1, 1, 0);
      T = Tn;
      if (s.set && isnan(set_T))
        set_T = T;
    }
    double cold = r2i2_bond_fracture_energy(&p, 296.15, s.degree, s.damage);
    if (cycle == 0) {
      first_cold = cold;
      first_set_T = set_T;
    }
    CHECK(cold == first_cold);
    CHECK(set_T == first_set_T);
    /* inflate cold: it holds */
    CHECK(r2i2_bond_point_step(&p, &s, 296.15, 296.15, 0.1, 0, 1) == 0);
    CHECK(s.set);
    /* reheat while inflated until it releases */
    int released = 0;
    for (T = 296.15; T < 480 && !released; T += 5.0)
      released = r2i2_bond_point_step(&p, &s, T, T + 5.0, 0.1, 0, 1);
    released_all &= released;
    CHECK(s.degree == 0.0 && !s.set);
  }
  CHECK(released_all);
  CHECK_REL(first_cold, 2 * p.peel_F[0], 1e-12);
  return check_result("test_seal_cycles");
}
