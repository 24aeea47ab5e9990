/* r2i2 electrothermal — face convection: the card's constant coefficients, or natural
 * convection from a horizontal plate (docs/electrothermal.md, "Face convection"):
 *
 *   Nu = C Ra^(1/4),  C = 0.54 for a heated face up (or a cooled face down),
 *                     C = 0.27 for a heated face down (or a cooled face up),
 *   Ra = g beta |T - Ta| L^3 / (nu alpha),  beta = 1 / T_f,  L = A / P of the outline,
 *   h = Nu k / L, air properties (k, nu = mu / rho, alpha = nu / Pr) at T_f = (T + Ta) / 2.
 *
 * |dT|^(1/4) is replaced below ET_NATURAL_DT0 by x0^(1/4) (7/4 u - 3/4 u^2), u = |dT| / x0,
 * which matches its value and slope at x0 and is 0 at dT = 0: h -> 0 and the loss
 * h dT has a zero, continuous slope there, so the Jacobian stays bounded. */
#include <math.h>
#include <string.h>

#include "core/error.h"
#include "physics/electrothermal/et_private.h"

static const char *const face_names[2] = {"top", "bottom"};
static const r2i2_prop_id air_props[4] = {R2I2_ENV_AIR_CONDUCTIVITY, R2I2_ENV_AIR_VISCOSITY, R2I2_ENV_AIR_DENSITY,
                                          R2I2_ENV_AIR_PRANDTL};

/* Piecewise linear, held constant outside the table; *slope is its derivative. */
static double table_eval(const et_table *t, double x, double *slope)
{
  if (x <= t->x[0] || t->n == 1) {
    *slope = 0;
    return t->y[0];
  }
  if (x >= t->x[t->n - 1]) {
    *slope = 0;
    return t->y[t->n - 1];
  }
  int k = 0;
  while (x > t->x[k + 1])
    ++k;
  *slope = (t->y[k + 1] - t->y[k]) / (t->x[k + 1] - t->x[k]);
  return t->y[k] + *slope * (x - t->x[k]);
}

double et_face_h(const et_convection *cv, int face, double T, double ta, double *dh, double *ra)
{
  if (ra)
    *ra = 0;
  if (!cv->natural[face]) {
    *dh = 0;
    return cv->h[face];
  }
  double th = T - ta, x = fabs(th), tf = ta + 0.5 * th;
  /* heated face up or cooled face down: the buoyant plume leaves the face freely */
  int free_plume = (face == 0) == (th > 0);
  double C = free_plume ? ET_NATURAL_C_UP : ET_NATURAL_C_DOWN;
  double k, dk, mu, dmu, rho, drho, pr, dpr;
  k = table_eval(&cv->air[0], tf, &dk);
  mu = table_eval(&cv->air[1], tf, &dmu);
  rho = table_eval(&cv->air[2], tf, &drho);
  pr = table_eval(&cv->air[3], tf, &dpr);
  double nu = mu / rho, alpha = nu / pr, L = cv->length;
  double dlnnu = dmu / mu - drho / rho, dlnal = dlnnu - dpr / pr;
  double G = ET_GRAVITY / tf * L * L * L / (nu * alpha); /* Ra per kelvin */
  double base = C * k / L * pow(G, 0.25);
  double dlnbase = dk / k + 0.25 * (-1.0 / tf - dlnnu - dlnal); /* d ln(base) / d T_f */
  double x0 = ET_NATURAL_DT0, f, df;
  if (x >= x0) {
    f = pow(x, 0.25);
    df = 0.25 * f / x;
  } else {
    double u = x / x0, r = pow(x0, 0.25);
    f = r * (1.75 * u - 0.75 * u * u);
    df = r * (1.75 - 1.5 * u) / x0;
  }
  double sgn = th > 0 ? 1.0 : th < 0 ? -1.0 : 0.0;
  *dh = base * (0.5 * dlnbase * f + df * sgn);
  if (ra)
    *ra = G * x;
  return base * f;
}

double et_conv_loss(const r2i2_et *et, int d, double T, double *dq)
{
  double q = 0, th = T - et->t_amb;
  *dq = 0;
  for (int f = 0; f < 2; ++f) {
    double a = et->aface[2 * d + f];
    if (a == 0)
      continue;
    double dh, h = et_face_h(&et->conv, f, T, et->t_amb, &dh, NULL);
    q += a * h * th;
    *dq += a * (h + th * dh);
  }
  return q;
}

double et_lumped_conv(const r2i2_et *et, int h, double T, double *dq)
{
  double q = 0, th = T - et->t_amb;
  *dq = 0;
  for (int f = 0; f < 2; ++f) {
    double a = et->la[2 * h + f], dh, hf = et_face_h(&et->conv, f, T, et->t_amb, &dh, NULL);
    q += a * hf * th;
    *dq += a * (hf + th * dh);
  }
  return q;
}

int et_convection_setup(r2i2_et *et)
{
  const r2i2_case *c = et->c;
  const r2i2_material *env = &c->materials[R2I2_CARD_ENVIRONMENT];
  et_convection *cv = &et->conv;
  memset(cv, 0, sizeof *cv);
  cv->h[0] = r2i2_material_value(env, R2I2_ENV_CONVECTION_TOP);
  cv->h[1] = r2i2_material_value(env, R2I2_ENV_CONVECTION_BOTTOM);
  for (int f = 0; f < 2; ++f)
    cv->natural[f] = c->solver.thermal.convection[f] == R2I2_CONVECTION_NATURAL;
  for (int i = 0; i < et->ntri; ++i)
    cv->area += et->g.area[i];
  for (int i = 0; i < et->nnodes; ++i)
    cv->perimeter += et->edge_len[i];
  cv->length = cv->perimeter > 0 ? cv->area / cv->perimeter : 0;
  if (!cv->natural[0] && !cv->natural[1]) {
    r2i2_log_info(et->log, "electrothermal: face convection constant: top %.4g, bottom %.4g W/m^2/K (card '%s')",
                  cv->h[0], cv->h[1], env->card);
    return 0;
  }
  for (int p = 0; p < 4; ++p) {
    const r2i2_property *pr = r2i2_material_prop(env, air_props[p]);
    R2I2_CHECK(pr && pr->ntable >= 1, R2I2_CASE,
               "solver.electrothermal.convection 'natural' needs the air property tables air_conductivity, "
               "air_viscosity, air_density and air_prandtl (against temperature) in the environment card '%s' "
               "(%s); '%s' is missing (materials/still-air.yaml has them, from Incropera Table A.4)",
               env->card, env->file, r2i2_prop_name(air_props[p]));
    cv->air[p].n = pr->ntable;
    memcpy(cv->air[p].x, pr->x, (size_t)pr->ntable * sizeof *pr->x);
    memcpy(cv->air[p].y, pr->y, (size_t)pr->ntable * sizeof *pr->y);
  }
  R2I2_CHECK(cv->length > 0, R2I2_CASE, "natural convection: the outline has no perimeter (mesh without boundary)");
  double ta = et->t_amb;
  for (int f = 0; f < 2; ++f) {
    if (!cv->natural[f]) {
      r2i2_log_info(et->log, "electrothermal: %s face: constant convection %.4g W/m^2/K", face_names[f], cv->h[f]);
      continue;
    }
    double dh, ra10, ra100, h10 = et_face_h(cv, f, ta + 10, ta, &dh, &ra10), h100 = et_face_h(cv, f, ta + 100, ta, &dh, &ra100);
    r2i2_log_info(et->log,
                  "electrothermal: %s face: natural convection, Nu = %.2f Ra^(1/4) when heated (%.2f when cooled), "
                  "L = A/P = %.4g mm (A = %.4g mm^2, P = %.4g mm); 10 K above ambient Ra = %.3g, h = %.3g W/m^2/K; "
                  "100 K above Ra = %.3g, h = %.3g W/m^2/K",
                  face_names[f], f == 0 ? ET_NATURAL_C_UP : ET_NATURAL_C_DOWN,
                  f == 0 ? ET_NATURAL_C_DOWN : ET_NATURAL_C_UP, 1e3 * cv->length, 1e6 * cv->area, 1e3 * cv->perimeter,
                  ra10, h10, ra100, h100);
    /* the temperature rises where Ra crosses the laminar range, with Ra/dT taken at 100 K */
    double lo = ET_NATURAL_RA_MIN / (ra100 / 100), hi = ET_NATURAL_RA_MAX / (ra100 / 100);
    r2i2_log_msg(et->log, lo > 100 || hi < 10 ? R2I2_LOG_WARN : R2I2_LOG_INFO,
                 "electrothermal: %s face: the correlation's laminar range %.0e < Ra < %.0e is about %.3g K < "
                 "T - Ta < %.3g K here; outside it the same power law is applied (extrapolated)",
                 face_names[f], ET_NATURAL_RA_MIN, ET_NATURAL_RA_MAX, lo, hi);
  }
  return 0;
}

int r2i2_et_face_h(const r2i2_et *et, int face, double T, double *h, double *dh)
{
  R2I2_CHECK(face == 0 || face == 1, R2I2_USAGE, "face %d: 0 (top) or 1 (bottom)", face);
  double d;
  *h = et_face_h(&et->conv, face, T, et->t_amb, &d, NULL);
  if (dh)
    *dh = d;
  return 0;
}

double r2i2_et_convection_length(const r2i2_et *et) { return et->conv.length; }
