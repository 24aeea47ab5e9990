/* The bilinear cohesive law: a monotonic opening to full separation dissipates G_c per
 * unit area (trapezoidal integration of t d(delta) on 20000 steps: the law is piecewise
 * linear, so the only error is at the two kinks, O(1/n^2) -> 0.5 % is generous), at
 * several temperatures; unloading follows the damaged secant stiffness; damage never
 * heals by closing; viscous regularisation only delays damage. */
#include <math.h>

#include "check.h"
#include "seal_fixture.h"

int main(void)
{
  r2i2_bond_params p;
  CHECK_OK(seal_fixture(&p, 600.0));
  const double K = 1e12; /* Pa/m: penalty stiffness */
  const double temps[] = {296.15, 350.0, 400.0, 453.15};
  for (size_t k = 0; k < sizeof temps / sizeof temps[0]; ++k) {
    double T = temps[k];
    double smax = r2i2_bond_peak_traction(&p, T, 1.0, 0.0), Gc = r2i2_bond_fracture_energy(&p, T, 1.0, 0.0);
    double df = 2 * Gc / smax;
    r2i2_bond_point s = {0};
    const int n = 20000;
    double work = 0, t_prev = 0, d_prev = 0;
    for (int i = 1; i <= n; ++i) {
      double d = 1.1 * df * i / n;
      double t = r2i2_bond_cohesive(&s, d, K, smax, Gc, 0.0, 0.0);
      work += 0.5 * (t + t_prev) * (d - d_prev);
      t_prev = t;
      d_prev = d;
    }
    CHECK_REL(work, Gc, 5e-3);
    CHECK(s.damage == 1.0);
  }
  /* unloading from the softening branch follows (1 - d) K delta, and reloading does
   * not heal */
  {
    double T = 296.15, smax = r2i2_bond_peak_traction(&p, T, 1, 0), Gc = r2i2_bond_fracture_energy(&p, T, 1, 0);
    double d0 = smax / K, df = 2 * Gc / smax, d1 = d0 + 0.4 * (df - d0);
    r2i2_bond_point s = {0};
    double t1 = r2i2_bond_cohesive(&s, d1, K, smax, Gc, 0.0, 0.0);
    CHECK_REL(t1, smax * (df - d1) / (df - d0), 1e-12); /* on the softening line */
    double dmg = s.damage;
    double t_half = r2i2_bond_cohesive(&s, 0.5 * d1, K, smax, Gc, 0.0, 0.0);
    CHECK_REL(t_half, (1 - dmg) * K * 0.5 * d1, 1e-12);
    CHECK(s.damage == dmg);
    double t_back = r2i2_bond_cohesive(&s, d1, K, smax, Gc, 0.0, 0.0);
    CHECK_REL(t_back, t1, 1e-12);
  }
  /* viscous regularisation: a sudden opening past separation damages gradually */
  {
    double T = 296.15, smax = r2i2_bond_peak_traction(&p, T, 1, 0), Gc = r2i2_bond_fracture_energy(&p, T, 1, 0);
    r2i2_bond_point s = {0};
    double eta = 1e-3, dt = 1e-4, df = 2 * Gc / smax;
    (void)r2i2_bond_cohesive(&s, 2 * df, K, smax, Gc, eta, dt);
    CHECK_REL(s.damage, (dt / eta) / (1 + dt / eta), 1e-12); /* implicit step of eta d' = 1 - d */
    for (int i = 0; i < 200; ++i)
      (void)r2i2_bond_cohesive(&s, 2 * df, K, smax, Gc, eta, dt);
    CHECK(s.damage > 0.999999);
  }
  return check_result("test_seal_cohesive");
}
