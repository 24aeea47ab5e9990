/* The bond law: its parameters from the case, healing kinetics, strength against
 * temperature, set and release, and the cohesive law. */
#include "law/bond.h"

#include <gsl/gsl_interp.h>
#include <math.h>
#include <string.h>

#include "core/error.h"

#define GAS_CONSTANT 8.314462618 /* J/(mol K), CODATA 2018 exact */
#define DEFAULT_LOAD_PRESSURE 7e3 /* Pa: the paper's lower inflation pressure */

int r2i2_bond_params_from_case(const r2i2_case *c, r2i2_bond_params *p)
{
  const r2i2_material *b = &c->materials[R2I2_CARD_BOND];
  memset(p, 0, sizeof *p);
  p->flow_onset = r2i2_material_value(b, R2I2_BOND_FLOW_ONSET);
  p->full_melt = r2i2_material_value(b, R2I2_BOND_FULL_MELT);
  p->activation_energy = r2i2_material_value(b, R2I2_BOND_ACTIVATION_ENERGY);
  p->healing_time = r2i2_material_value(b, R2I2_BOND_HEALING_TIME);
  p->strength = r2i2_material_value(b, R2I2_BOND_COHESIVE_STRENGTH);
  p->energy_ratio = r2i2_material_value(b, R2I2_BOND_FRACTURE_ENERGY_RATIO);
  if (isnan(p->energy_ratio))
    p->energy_ratio = 1.0;
  const r2i2_property *peel = r2i2_material_prop(b, R2I2_BOND_PEEL_TABLE);
  R2I2_CHECK(peel && peel->ntable >= 2 && peel->ntable <= R2I2_BOND_TABLE_MAX, R2I2_CASE,
             "bond card '%s' needs a peel_table of 2 to %d points", b->card, R2I2_BOND_TABLE_MAX);
  p->npeel = peel->ntable;
  for (int i = 0; i < p->npeel; ++i) {
    p->peel_T[i] = peel->x[i];
    p->peel_F[i] = peel->y[i];
  }
  R2I2_CHECK(p->peel_F[0] > 0, R2I2_CASE, "%s: the peel force at the coldest table point must be positive",
             peel->origin);
  double pl = c->solver.seal.load_pressure;
  if (isnan(pl)) {
    pl = 0;
    for (int s = 0; s < c->nstages; ++s)
      pl = fmax(pl, c->stages[s].pressure);
    if (pl <= 0)
      pl = DEFAULT_LOAD_PRESSURE;
  }
  p->load = 2.0 * pl * c->solver.seal.load_radius;
  return 0;
}

double r2i2_bond_peel(const r2i2_bond_params *p, double T)
{
  if (T <= p->peel_T[0])
    return p->peel_F[0];
  if (T >= p->peel_T[p->npeel - 1])
    return p->peel_F[p->npeel - 1];
  size_t i = gsl_interp_bsearch(p->peel_T, T, 0, (size_t)p->npeel - 1);
  double f = (T - p->peel_T[i]) / (p->peel_T[i + 1] - p->peel_T[i]);
  return p->peel_F[i] + f * (p->peel_F[i + 1] - p->peel_F[i]);
}

double r2i2_bond_fracture_energy(const r2i2_bond_params *p, double T, double D, double d)
{
  return p->energy_ratio * 2.0 * r2i2_bond_peel(p, T) * D * (1.0 - d);
}

double r2i2_bond_peak_traction(const r2i2_bond_params *p, double T, double D, double d)
{
  return p->strength * r2i2_bond_peel(p, T) / p->peel_F[0] * D * (1.0 - d);
}

double r2i2_bond_set_temperature(const r2i2_bond_params *p, double D)
{
  /* G_c(T) = load: walk the table for the first crossing from the cold end */
  double g0 = r2i2_bond_fracture_energy(p, p->peel_T[0], D, 0);
  if (g0 < p->load)
    return -INFINITY;
  for (int i = 0; i + 1 < p->npeel; ++i) {
    double ga = r2i2_bond_fracture_energy(p, p->peel_T[i], D, 0);
    double gb = r2i2_bond_fracture_energy(p, p->peel_T[i + 1], D, 0);
    if (ga >= p->load && gb < p->load)
      return p->peel_T[i] + (ga - p->load) / (ga - gb) * (p->peel_T[i + 1] - p->peel_T[i]);
  }
  return INFINITY;
}

/* 1/t_r(T): Arrhenius shift of the healing time from full_melt; 0 below the onset. */
static double healing_rate(const r2i2_bond_params *p, double T)
{
  if (!(T > p->flow_onset))
    return 0.0;
  return exp(-p->activation_energy / GAS_CONSTANT * (1.0 / T - 1.0 / p->full_melt)) / p->healing_time;
}

int r2i2_bond_point_step(const r2i2_bond_params *p, r2i2_bond_point *s, double T0, double T1,
                         double dt, int contact, int loaded)
{
  int released = 0;
  if (contact) {
    double r0 = healing_rate(p, T0), r1 = healing_rate(p, T1);
    if (r0 > 0 || r1 > 0) {
      s->healing += 0.5 * dt * (r0 + r1);
      s->damage = 0.0; /* molten resin re-wets the interface */
      s->opening_max = 0.0;
    }
    s->degree = fmin(1.0, pow(s->healing, 0.25));
  } else if (loaded && s->degree > 0) {
    if (r2i2_bond_fracture_energy(p, T1, s->degree, s->damage) < p->load) {
      /* the peel load opens the weakened bond: it is gone, the sheets separate */
      s->healing = s->degree = s->damage = s->opening_max = 0.0;
      released = 1;
    }
  }
  s->set = s->degree > 0 && r2i2_bond_fracture_energy(p, T1, s->degree, s->damage) >= p->load;
  return released;
}

int r2i2_bond_point_follow(const r2i2_bond_params *p, r2i2_bond_point *s, double T, double d_pair)
{
  int released = 0;
  if (s->degree > 0 && d_pair > s->damage)
    s->damage = fmin(1.0, d_pair); /* the damage of the membrane's pair (irreversible) */
  if (s->degree > 0 && d_pair >= 1.0) {
    /* the membrane's pair has parted completely: the bond is gone, the sheets separate */
    s->healing = s->degree = s->damage = s->opening_max = 0.0;
    released = 1;
  }
  s->set = s->degree > 0 && r2i2_bond_fracture_energy(p, T, s->degree, s->damage) >= p->load;
  return released;
}

double r2i2_bond_cohesive(r2i2_bond_point *s, double delta, double K, double sigma_max, double G_c,
                          double eta, double dt)
{
  if (!(sigma_max > 0) || !(G_c > 0)) {
    s->damage = 1.0;
    return 0.0;
  }
  double d0 = sigma_max / K;            /* opening at the peak */
  double df = 2.0 * G_c / sigma_max;    /* opening at full separation */
  if (df < d0)
    df = d0;                            /* brittle limit: no softening branch */
  if (delta > s->opening_max)
    s->opening_max = delta;
  double dm = s->opening_max, target = 0.0;
  if (dm > d0)
    target = dm >= df ? 1.0 : df * (dm - d0) / (dm * (df - d0));
  /* viscous regularisation, implicit in the step: eta d' = target - d */
  double d = eta > 0 ? (s->damage + dt / eta * target) / (1.0 + dt / eta) : target;
  if (d > s->damage)
    s->damage = fmin(1.0, d);
  return delta > 0 ? (1.0 - s->damage) * K * delta : K * delta; /* closing: contact penalty */
}
