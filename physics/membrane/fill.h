/* r2i2 membrane — filling the chamber through a tube (a stage's `supply`, docs/membrane.md
 * "Filling through the inlet"): the time the gas takes to reach the stage's pressure.
 *
 * The source holds the gauge pressure p_s; a tube of length L and diameter d carries
 * isothermal laminar (Hagen–Poiseuille) compressible flow into a chamber whose volume at
 * gauge pressure p is V(p) (the quasi-static load path's equilibria):
 *
 *   d(P V)/dt = C (P_s^2 - P^2),   C = pi d^4 / (256 mu L),   P = p + p_atm
 *
 * (the ideal gas at one temperature: P V = m R_s T, and the tube's mass flow
 * m' = pi d^4 (P_s^2 - P^2) / (256 mu L R_s T)). The chamber fills quasi-statically (its
 * shape is the equilibrium at the pressure it holds), so t(p) = integral of d(P V(P)) /
 * (C (P_s^2 - P^2)); it reaches p_s only in infinite time, and the fill time is the time to
 * reach a fraction f of the gauge pressure. */
#ifndef R2I2_PHYSICS_MEMBRANE_FILL_H
#define R2I2_PHYSICS_MEMBRANE_FILL_H

/* The settling criterion: the fill ends at this fraction of the supply's gauge pressure. */
#define R2I2_FILL_FRACTION 0.99

typedef struct {
  double length;    /* m */
  double diameter;  /* m */
  double viscosity; /* Pa s, of the gas */
} r2i2_tube;

/* C of d(P V)/dt = C (P_s^2 - P^2), m^3 / (Pa s). */
double r2i2_tube_conductance(const r2i2_tube *t);

typedef struct {
  double time;      /* s: from p0 to f p_s */
  double p_end;     /* Pa (gauge): f p_s */
  double mass_flow_max; /* kg/s, at the start (the largest pressure difference) */
} r2i2_fill_result;

/* The fill from gauge pressure p0 (and volume V(p0)) to f p_s along the equilibria
 * (p[k], v[k]), k < n, p increasing (V linear between them; below p[0] V goes linearly to
 * v0 at p0). gas_constant_t = R_s T (J/kg) only scales the reported mass flow. Returns 0,
 * or -1 when the data cannot describe a fill (n < 1, p_s <= p0, f outside (0, 1), p not
 * increasing). */
int r2i2_fill_time(int n, const double *p, const double *v, double p0, double v0, double ps, double p_atm, double C,
                   double f, double gas_constant_t, r2i2_fill_result *out);

#endif
