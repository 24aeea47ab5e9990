/* r2i2 membrane — the chamber's fill through a tube (fill.h). */
#include "physics/membrane/fill.h"

#include <math.h>

double r2i2_tube_conductance(const r2i2_tube *t)
{
  return M_PI * pow(t->diameter, 4) / (256.0 * t->viscosity * t->length);
}

/* dt/du over one segment where V = va + s (P - Pa): with u = -ln(P_s - P) the integrand
 * d(P V)/(C (P_s^2 - P^2)) becomes (V + P s) / (C (P_s + P)) du, smooth up to P_s. */
static double segment_time(double Pa, double Pb, double va, double vb, double Ps, double C)
{
  if (!(Pb > Pa))
    return 0.0;
  const double s = (vb - va) / (Pb - Pa), ua = -log(Ps - Pa), ub = -log(Ps - Pb);
  const int m = 256; /* composite Simpson: the integrand is a ratio of low-order terms in e^-u */
  const double h = (ub - ua) / m;
  double sum = 0.0;
  for (int i = 0; i <= m; ++i) {
    double u = ua + i * h, P = Ps - exp(-u), V = va + s * (P - Pa);
    double g = (V + P * s) / (C * (Ps + P));
    sum += (i == 0 || i == m ? 1.0 : i % 2 ? 4.0 : 2.0) * g;
  }
  return sum * h / 3.0;
}

int r2i2_fill_time(int n, const double *p, const double *v, double p0, double v0, double ps, double p_atm, double C,
                   double f, double gas_constant_t, r2i2_fill_result *out)
{
  if (n < 1 || !(ps > p0) || !(f > 0 && f < 1) || !(C > 0))
    return -1;
  for (int k = 1; k < n; ++k)
    if (!(p[k] > p[k - 1]))
      return -1;
  const double Ps = ps + p_atm, pe = f * ps;
  if (!(pe > p0))
    return -1;
  double t = 0.0, pa = p0, va = v0;
  for (int k = 0; k <= n && pa < pe; ++k) {
    double pb = k < n ? p[k] : pe, vb = k < n ? v[k] : va; /* past the last equilibrium: its volume */
    if (pb <= pa)
      continue;
    if (pb > pe) { /* the end falls inside this segment */
      vb = va + (vb - va) * (pe - pa) / (pb - pa);
      pb = pe;
    }
    t += segment_time(pa + p_atm, pb + p_atm, va, vb, Ps, C);
    pa = pb;
    va = vb;
  }
  const double P0 = p0 + p_atm;
  *out = (r2i2_fill_result){t, pe, gas_constant_t > 0 ? C * (Ps * Ps - P0 * P0) / gas_constant_t : NAN};
  return 0;
}
