/* The potential's elements follow the heat's order (solver.electrothermal.order 2: P2 on
 * the same vertex and edge dofs), checked on a straight strip (30 x 4 mm, electrodes
 * across its ends, tcr 0.0039 /K) under a prescribed temperature T(x) along it. The
 * current then flows along x with j = I / w at every x, so phi' = j rho(x) with
 * rho = R_s (1 + alpha (T - T0)), and
 *   R = (1 / w) int rho dx,   q = sigma |grad phi|^2 = j^2 rho(x).
 * 1. T linear in x: phi is quadratic, in the P2 space, and it satisfies the discrete
 *    equations exactly whatever the quadrature of sigma (sigma phi' = j is constant and
 *    the rule integrates the linear v' exactly), so R and the element heats must come out
 *    exact to round-off (limit 1e-11); P1 cannot hold a quadratic phi (its error printed).
 * 2. T = T0 + t1 + t2 cos(pi x / L) (not a polynomial): at h = 1, 0.5, 0.25 mm the error
 *    of R falls at the energy norm's rate, h^4 for P2 (ratios ~16, limit > 10 each) and h^2
 *    for P1 (ratio ~4); the element-mean Joule heat's L2 error falls by ~5.8 per halving for
 *    P2 (order ~2.5: phi' is second order, its element means a little better; limit > 4.5,
 *    order > 2.2) where P1's falls by 1.4-1.8 (first order at best). */
#include <math.h>

#include "check.h"
#include "et_fixture.h"
#include "physics/electrothermal/et_private.h"

static const char *const yaml =
    "schema: 1\nname: p2-current\ngeometry:\n  units: mm\n"
    "  outline: {shape: rectangle, size: [40, 10], seal_width: 1 mm}\n"
    "  heaters:\n"
    "    - name: strip\n      side: top\n      shape: strip\n      from: [-15, 0]\n      to: [15, 0]\n      width: 4 mm\n"
    "      electrodes:\n        - {name: w, segment: [[-15, -2], [-15, 2]]}\n"
    "        - {name: e, segment: [[15, -2], [15, 2]]}\n"
    "materials:\n  overrides:\n    heater: {tcr: 0.0039 1/K}\n"
    "stages:\n  - {name: heat, heaters: {strip: 1 V}, duration: 1 s}\n"
    "outputs: [temperature]\n";

static const double L = 30e-3, W = 4e-3;

typedef struct {
  double t1, t2, beta; /* T - T0 = t1 + t2 cos(pi x / L) + beta x */
} profile;

static double theta(const profile *p, double x)
{
  return p->t1 + p->t2 * cos(M_PI * x / L) + p->beta * x;
}

/* int rho dx over the strip, exact */
static double rho_integral(const profile *p, double rs, double alpha)
{
  return rs * (L * (1 + alpha * p->t1) + alpha * p->t2 * 2 * L / M_PI);
}

/* x of heat dof d (a vertex, or the middle of a P2 edge) */
static double dof_x(const r2i2_et *et, int d)
{
  const double *xy = et->m->xy;
  if (d < et->nnodes)
    return xy[2 * d];
  const int *v = &et->edge_v[2 * (d - et->nnodes)];
  return 0.5 * (xy[2 * v[0]] + xy[2 * v[1]]);
}

/* Solve the current at the profile on a uniform h_mm mesh with order `order`: the
 * relative error of R and the relative L2 error of the element-mean Joule heat. */
static void solve(double h_mm, int order, const profile *p, double *r_err, double *q_err)
{
  et_fix f;
  *r_err = *q_err = NAN;
  CHECK_OK(et_fix_open_uniform(&f, yaml, h_mm, order));
  if (!f.et) {
    et_fix_close(&f);
    return;
  }
  r2i2_et *et = f.et;
  double t_end;
  CHECK_OK(r2i2_et_advance(et, 0, 0.0, 1e-9, &t_end)); /* begins the stage: its drive is on */
  const r2i2_material *card = &f.c->materials[R2I2_CARD_HEATER];
  double rs = r2i2_material_value(card, R2I2_HEATER_SHEET_RESISTANCE), alpha = r2i2_material_value(card, R2I2_HEATER_TCR);
  double t0 = r2i2_material_value(card, R2I2_HEATER_REFERENCE_TEMPERATURE);
  for (int d = 0; d < et->nd; ++d)
    et->y[d] = t0 + theta(p, dof_x(et, d));
  CHECK_OK(et_current_at(et, et->y));
  const et_heater *H = &et->heaters[0];
  double R = rho_integral(p, rs, alpha) / W;
  *r_err = H->r_unit / R - 1;
  /* at 1 V: j = 1 / (R w); the element's mean heat j^2 <rho>_e, <rho>_e by the 6-point
   * rule on the exact rho (degree 4: error far below the discretisation's) */
  double j2 = 1 / (R * W) / (R * W), lq[6][3], wq[6], num = 0, den = 0;
  et_p2_rule(lq, wq);
  for (int e = 0; e < H->ne; ++e) {
    int t = H->elem[e];
    const int *v = &f.m->tri[3 * t];
    double mean = 0;
    for (int q = 0; q < 6; ++q) {
      double x = 0;
      for (int k = 0; k < 3; ++k)
        x += lq[q][k] * f.m->xy[2 * v[k]];
      mean += wq[q] * rs * (1 + alpha * theta(p, x));
    }
    double a = et->g.area[t], d = H->q_unit[e] - j2 * mean;
    num += d * d * a;
    den += j2 * mean * j2 * mean * a;
  }
  *q_err = sqrt(num / den);
  et_fix_close(&f);
}

int main(void)
{
  double re, qe;
  const profile lin = {150.0, 0.0, 4e3}; /* 150 K at the centre, 90 to 210 K along the strip */
  solve(1.0, 2, &lin, &re, &qe);
  printf("linear T, P2, 1 mm: R rel. error %.3e, element heats L2 rel. error %.3e\n", re, qe);
  CHECK(fabs(re) < 1e-11);
  CHECK(qe < 1e-11);
  solve(1.0, 1, &lin, &re, &qe);
  printf("linear T, P1, 1 mm: R rel. error %.3e, element heats L2 rel. error %.3e\n", re, qe);

  const profile cosine = {20.0, 200.0, 0.0};
  const double hs[3] = {1.0, 0.5, 0.25};
  for (int order = 1; order <= 2; ++order) {
    double r[3], q[3];
    for (int k = 0; k < 3; ++k) {
      solve(hs[k], order, &cosine, &r[k], &q[k]);
      printf("cosine T, P%d, %g mm: R rel. error %.3e, element heats L2 rel. error %.3e\n", order, hs[k], r[k],
             q[k]);
    }
    double rr1 = fabs(r[0] / r[1]), rr2 = fabs(r[1] / r[2]), qr1 = q[0] / q[1], qr2 = q[1] / q[2];
    printf("P%d ratios: R %.2f, %.2f; heat %.2f, %.2f\n", order, rr1, rr2, qr1, qr2);
    if (order == 2) {
      CHECK(rr1 > 10 && rr2 > 10);
      CHECK(qr1 > 4.5 && qr2 > 4.5);
      CHECK(fabs(r[2]) < 1e-8);
    } else {
      CHECK(rr1 > 3 && rr1 < 5.5 && rr2 > 3 && rr2 < 5.5); /* P1: second order */
    }
  }
  return check_result("test_et_current_p2");
}
