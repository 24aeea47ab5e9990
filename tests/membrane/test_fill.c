/* The fill through a tube (physics/membrane/fill.h) against closed forms and a brute-force
 * quadrature. A rigid vessel (V constant) obeys V dP/dt = C (P_s^2 - P^2), so
 * t = V / (C P_s) (atanh(P_e / P_s) - atanh(P_0 / P_s)) in absolute pressures; a volume
 * linear in p, and a three-segment path whose first segment starts at V = 0 (the flat
 * sheets), against the midpoint rule in P with 1e6 intervals per segment (the integrand
 * d(P V) / (C (P_s^2 - P^2)) is smooth on each and bounded below f p_s < p_s: the rule's
 * error is below 1e-9 relative). The time scales as 1/d^4 and as L; bad data is refused. */
#include "check.h"
#include "physics/membrane/fill.h"

static double brute(int n, const double *p, const double *v, double p0, double v0, double ps, double pa, double C,
                    double f)
{
  const double Ps = ps + pa, pe = f * ps;
  const long m = 1000000; /* per segment, so that no interval straddles a kink of V(p) */
  double t = 0.0, qa = p0, va = v0;
  for (int k = 0; k <= n && qa < pe; ++k) {
    double qb = k < n ? p[k] : pe, vb = k < n ? v[k] : va;
    if (qb > pe) {
      vb = va + (vb - va) * (pe - qa) / (qb - qa);
      qb = pe;
    }
    const double h = (qb - qa) / m, dV = (vb - va) / (qb - qa);
    for (long i = 0; i < m; ++i) {
      double q = qa + (i + 0.5) * h, P = q + pa, V = va + dV * (q - qa);
      t += (V + P * dV) * h / (C * (Ps * Ps - P * P));
    }
    qa = qb;
    va = vb;
  }
  return t;
}

int main(void)
{
  const double pa = 101325.0, ps = 15000.0, f = 0.99;
  const r2i2_tube tube = {1.0, 1e-3, 1.81e-5};
  const double C = r2i2_tube_conductance(&tube);
  CHECK_REL(C, M_PI * 1e-12 / (256.0 * 1.81e-5), 1e-15);
  r2i2_fill_result r;

  /* rigid vessel of 40 cm^3 */
  const double V = 4e-5, pr[1] = {ps}, vr[1] = {V};
  CHECK(r2i2_fill_time(1, pr, vr, 0.0, V, ps, pa, C, f, 287.05 * 293.15, &r) == 0);
  const double Ps = ps + pa, want = V / (C * Ps) * (atanh((f * ps + pa) / Ps) - atanh(pa / Ps));
  printf("rigid vessel: %.12g s, closed form %.12g s\n", r.time, want);
  CHECK_REL(r.time, want, 1e-9);
  CHECK_REL(r.p_end, f * ps, 1e-15);
  CHECK_REL(r.mass_flow_max, C * (Ps * Ps - pa * pa) / (287.05 * 293.15), 1e-12);

  /* volume linear in p, from 10 cm^3 at 0 Pa to 40 cm^3 at p_s */
  const double vl[1] = {V};
  CHECK(r2i2_fill_time(1, pr, vl, 0.0, 1e-5, ps, pa, C, f, 0.0, &r) == 0);
  double b = brute(1, pr, vl, 0.0, 1e-5, ps, pa, C, f);
  printf("linear volume: %.12g s, quadrature %.12g s\n", r.time, b);
  CHECK_REL(r.time, b, 1e-8);

  /* the flat sheets: V from 0 to most of its value over the first 1/64 of the load */
  const double p2[3] = {ps / 64, ps / 4, ps}, v2[3] = {0.8 * V, 0.95 * V, V};
  CHECK(r2i2_fill_time(3, p2, v2, 0.0, 0.0, ps, pa, C, f, 0.0, &r) == 0);
  b = brute(3, p2, v2, 0.0, 0.0, ps, pa, C, f);
  printf("from flat: %.12g s, quadrature %.12g s\n", r.time, b);
  CHECK_REL(r.time, b, 1e-8);
  const double t1 = r.time;

  /* a half bore: 16 times the time; twice the length: twice */
  r2i2_tube half = tube;
  half.diameter *= 0.5;
  CHECK(r2i2_fill_time(3, p2, v2, 0.0, 0.0, ps, pa, r2i2_tube_conductance(&half), f, 0.0, &r) == 0);
  CHECK_REL(r.time, 16.0 * t1, 1e-12);
  r2i2_tube longer = tube;
  longer.length *= 2.0;
  CHECK(r2i2_fill_time(3, p2, v2, 0.0, 0.0, ps, pa, r2i2_tube_conductance(&longer), f, 0.0, &r) == 0);
  CHECK_REL(r.time, 2.0 * t1, 1e-12);

  /* refused: no path, the source below the start, f outside (0, 1), pressures not increasing */
  CHECK(r2i2_fill_time(0, p2, v2, 0.0, 0.0, ps, pa, C, f, 0.0, &r) == -1);
  CHECK(r2i2_fill_time(3, p2, v2, ps, V, ps, pa, C, f, 0.0, &r) == -1);
  CHECK(r2i2_fill_time(3, p2, v2, 0.0, 0.0, ps, pa, C, 1.0, 0.0, &r) == -1);
  const double bad[3] = {ps / 4, ps / 64, ps};
  CHECK(r2i2_fill_time(3, bad, v2, 0.0, 0.0, ps, pa, C, f, 0.0, &r) == -1);
  return check_result("test_membrane_fill");
}
