/* r2i2 — the bond law of the interface between the sheets, shared by the seal (which
 * forms, sets and releases bonds) and the membrane (whose cohesive seals part by it):
 * healing kinetics while the sheets are pressed together above the resin's flow onset,
 * strength that falls with temperature (the paper's T-peel 7 : 1 between 23 and
 * 180 degC), the set and release criteria against the peel load of inflation, and a
 * bilinear cohesive law with irreversible damage. Pure functions of their arguments,
 * owned by neither physics. Theory: docs/seal.md. */
#ifndef R2I2_LAW_BOND_H
#define R2I2_LAW_BOND_H

#include "case/case.h"

enum { R2I2_BOND_TABLE_MAX = 32 };

/* Resolved parameters (SI). */
typedef struct {
  double flow_onset;         /* K: below it the resin does not flow and no bond grows */
  double full_melt;          /* K: reference temperature of the healing time */
  double activation_energy;  /* J/mol */
  double healing_time;       /* s: t_r at full_melt */
  int npeel;                 /* peel table: force per width against temperature */
  double peel_T[R2I2_BOND_TABLE_MAX];
  double peel_F[R2I2_BOND_TABLE_MAX]; /* N/m */
  double energy_ratio;       /* G_c / (2 F/b) */
  double strength;           /* Pa: peak traction of a cold, fully bonded seal */
  double load;               /* J/m^2: peel load of inflation G = 2 p R */
} r2i2_bond_params;

/* Build the parameters from the case (bond card, solver.seal). */
int r2i2_bond_params_from_case(const r2i2_case *c, r2i2_bond_params *p);

/* Peel force per width F(T) (N/m), linear in the table, constant beyond its ends. */
double r2i2_bond_peel(const r2i2_bond_params *p, double T);
/* Fracture energy of a bond of degree D with damage d at temperature T (J/m^2). */
double r2i2_bond_fracture_energy(const r2i2_bond_params *p, double T, double D, double d);
/* Peak traction (Pa): strength scaled by F(T)/F(T_cold), D and (1 - d). */
double r2i2_bond_peak_traction(const r2i2_bond_params *p, double T, double D, double d);
/* The temperature below which a full bond carries the load (K); -INFINITY if it never
 * does, +INFINITY if it always does within the table. */
double r2i2_bond_set_temperature(const r2i2_bond_params *p, double D);

/* The bond state of one interface point. */
typedef struct {
  double healing;   /* integral of dt / t_r(T) while in contact above the flow onset */
  double degree;    /* D = min(1, healing^(1/4)) */
  double damage;    /* d in [0, 1] */
  double opening_max; /* largest effective opening seen by the cohesive law, m */
  int set;          /* strength at the current temperature carries the load */
} r2i2_bond_point;

/* Advance one point over dt with the temperature going linearly from T0 to T1 (healing
 * integrated by the trapezoidal rule on 1/t_r). contact: the sheets are pressed
 * together (vacuum); loaded: the chamber is inflated, so a bonded point whose strength
 * falls below the load releases (damage 1, bond gone). In contact above the flow
 * onset the molten resin re-wets the interface: damage heals. Returns 1 if the point
 * released in this step. */
int r2i2_bond_point_step(const r2i2_bond_params *p, r2i2_bond_point *s, double T0, double T1,
                         double dt, int contact, int loaded);

/* A point whose release the membrane decides (a cohesive seal in a loaded stage where the
 * membrane runs, docs/scene.md "The coupled release"): no peel-load rule; the point takes
 * the damage d_pair of its membrane pair (if larger: irreversible) and releases (bond
 * gone, as r2i2_bond_point_step's release) once d_pair >= 1; set is updated at T.
 * Returns 1 if the point released now. */
int r2i2_bond_point_follow(const r2i2_bond_params *p, r2i2_bond_point *s, double T, double d_pair);

/* Bilinear traction-separation with irreversible damage and viscous regularisation.
 * delta: effective opening (m), K: penalty stiffness (Pa/m), sigma_max (Pa) and G_c
 * (J/m^2) at the point's temperature, eta: viscosity (s, 0 for none). Updates
 * s->opening_max and s->damage; returns the traction (Pa). The stable stiffness for the
 * explicit step is K. */
double r2i2_bond_cohesive(r2i2_bond_point *s, double delta, double K, double sigma_max,
                          double G_c, double eta, double dt);

#endif
