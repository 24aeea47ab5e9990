/* Bond formation and strength: isothermal healing follows D = (t / t_r(T))^(1/4) with
 * the Arrhenius t_r of the card (exact: the trapezoidal rule integrates a constant
 * rate exactly); no growth out of contact or below the flow onset; the strength ratio
 * between 23 degC and 180 degC is the paper's 7 : 1; the set temperature of a full bond
 * solves 2 F(T) = G_load on the linear peel table. */
#include <math.h>

#include "check.h"
#include "seal_fixture.h"

int main(void)
{
  r2i2_bond_params p;
  const double load = 2 * 15e3 * 0.02; /* G = 2 p R at 15 kPa, R = 20 mm */
  CHECK_OK(seal_fixture(&p, load));
  const double R = 8.314462618, T = 448.15; /* 175 degC */
  double tr = p.healing_time * exp(p.activation_energy / R * (1 / T - 1 / p.full_melt));
  r2i2_bond_point s = {0};
  double t = 0, dt = 0.0125;
  for (int i = 0; i < 8; ++i) {
    r2i2_bond_point_step(&p, &s, T, T, dt, 1, 0);
    t += dt;
    if (t < tr)
      CHECK_REL(s.degree, pow(t / tr, 0.25), 1e-12);
  }
  /* slope of log D against log t is 1/4 */
  r2i2_bond_point a = {0}, b = {0};
  r2i2_bond_point_step(&p, &a, T, T, 0.01, 1, 0);
  r2i2_bond_point_step(&p, &b, T, T, 0.04, 1, 0);
  CHECK_REL(log(b.degree / a.degree) / log(4.0), 0.25, 1e-12);
  /* full bond after t_r, and never above 1 */
  r2i2_bond_point full = {0};
  r2i2_bond_point_step(&p, &full, T, T, 3 * tr, 1, 0);
  CHECK(full.degree == 1.0);
  /* no growth out of contact, none below the onset */
  r2i2_bond_point o = {0};
  r2i2_bond_point_step(&p, &o, T, T, 10.0, 0, 0);
  CHECK(o.degree == 0.0 && o.healing == 0.0);
  r2i2_bond_point_step(&p, &o, p.flow_onset - 0.01, p.flow_onset - 0.01, 100.0, 1, 0);
  CHECK(o.degree == 0.0);
  /* ramp through the onset: only the part above it counts (trapezoid of a rate that is
   * 0 at T0 below the onset): healing = dt/2 * rate(T1) */
  r2i2_bond_point r = {0};
  r2i2_bond_point_step(&p, &r, 400.0, p.full_melt, 1.0, 1, 0);
  CHECK_REL(r.healing, 0.5 / p.healing_time, 1e-12);

  /* the paper's 7 : 1 */
  CHECK_REL(r2i2_bond_fracture_energy(&p, 296.15, 1, 0) / r2i2_bond_fracture_energy(&p, 453.15, 1, 0), 7.0, 1e-12);
  CHECK_REL(r2i2_bond_peak_traction(&p, 296.15, 1, 0) / r2i2_bond_peak_traction(&p, 453.15, 1, 0), 7.0, 1e-12);
  /* G_c scales with D and (1 - d) */
  CHECK_REL(r2i2_bond_fracture_energy(&p, 300, 0.5, 0.2), 0.4 * r2i2_bond_fracture_energy(&p, 300, 1, 0), 1e-12);
  /* set temperature: 2 F(T) = load with F linear between the card's two table points */
  double Fc = p.peel_F[0], Fh = p.peel_F[1], Tc = p.peel_T[0], Th = p.peel_T[1];
  CHECK(p.npeel == 2 && Tc == 296.15 && Th == 453.15);
  double Tset = Tc + (Fc - load / 2) / (Fc - Fh) * (Th - Tc);
  CHECK_REL(r2i2_bond_set_temperature(&p, 1.0), Tset, 1e-12);
  /* a full bond above Tset does not hold, below it does */
  r2i2_bond_point q = full;
  r2i2_bond_point_step(&p, &q, Tset + 1, Tset + 1, 0.1, 0, 0);
  CHECK(!q.set);
  r2i2_bond_point_step(&p, &q, Tset - 1, Tset - 1, 0.1, 0, 0);
  CHECK(q.set);
  return check_result("test_seal_kinetics");
}
