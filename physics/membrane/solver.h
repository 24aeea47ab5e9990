/* r2i2 membrane — the explicit two-sheet solver behind the "membrane" physics, usable on
 * its own (tests drive it with meshes they build).
 *
 * Two sheets are copies of one planar mesh, z = 0 at rest. Node i of the top sheet and
 * node i of the bottom sheet are one node (fused) when i touches a sealed triangle or is
 * flagged fused; a sealed triangle is one laminate element of double thickness with no
 * pressure. Central differences with lumped mass, dynamic relaxation to rest.
 * model.c builds the model (mem_private.h), forces.c has the force pass, explicit.c the
 * relaxation, the checkpoint state and the accessors.
 * docs/membrane.md has the theory, the parameters and the verification. */
#ifndef R2I2_PHYSICS_MEMBRANE_SOLVER_H
#define R2I2_PHYSICS_MEMBRANE_SOLVER_H

#include "case/case.h"

typedef struct {
  int nnodes;
  const double *xy;              /* 2*nnodes, m */
  int ntri;
  const int *tri;                /* 3*ntri, counter-clockwise */
  const unsigned char *sealed;   /* ntri (or NULL): 1 = laminate, no pressure */
  const unsigned char *fused;    /* nnodes (or NULL): 1 = top and bottom share the node */
  const unsigned char *clamped;  /* nnodes (or NULL): 1 = node held at rest */
  int single_sheet;              /* 1: the top sheet only (clamped membrane problems) */
  double E, nu, thickness, density;  /* Pa, -, m, kg/m^3 */
  int bending;                   /* 1: discrete-hinge bending */
  double bending_scale;          /* multiplies D (1 = physical) */
  r2i2_membrane_settings set;    /* damping, wrinkles, mass scaling, ramp, tolerances */
  double rayleigh_alpha;         /* mass-proportional damping, 1/s (rayleigh damping) */
  /* Chambers (chambers.h): with inlet = NULL every chamber takes the applied pressure;
   * with an inlet point [x, y] only the chamber it feeds does, and every other chamber
   * keeps its gas, p_abs V = const. A chamber isolated from the start holds the gas
   * of its flat volume, none: it is an empty pocket whose two sheets share their nodes
   * (the atmosphere holds them together) and carry no pressure (reported at -p_atm). */
  const double *inlet;
  double p_atm;                  /* Pa, default R2I2_P_ATM */
  /* Cohesive seals (cohesive.h, docs/membrane.md "Cohesive seals"): per planar triangle
   * (or NULL) 1 = a heater seal held by the cohesive law: both sheets keep their own
   * elements there and every unfused node of such a triangle joins its top and bottom
   * copy by a cohesive spring; the triangle carries pressure only once all its unfused
   * nodes are fully damaged. Needs chambers connected (no inlet). */
  const unsigned char *cohesive;
  const double *coh_gc, *coh_smax; /* nnodes (or NULL: 0, no bond): G_c (J/m^2), sigma_max (Pa) */
  double coh_penalty;            /* law penalty K, Pa/m (0: 1/4 of the pair's stiffness bound per area) */
  double coh_viscosity;          /* s: viscous regularisation of the damage (pseudo-time) */
  /* Bonded heater fabric (docs/membrane.md, "Heater laminate"): per planar triangle (or
   * NULL) bit 1 = a heater is bonded to the outer face of the top sheet there, bit 2 = of
   * the bottom sheet. A covered element is a laminate of the sheet(s) and the heater
   * fabric(s): its membrane stiffness gains lam_E lam_h (the sheet's Poisson ratio), its
   * bending stiffness is the laminate's about its own neutral axis
   * (r2i2_mem_laminate_bending), its mass gains lam_areal_mass per covered face. */
  const unsigned char *cover;
  double lam_E, lam_h, lam_areal_mass; /* Pa, m, kg/m^2 */
} r2i2_mem_problem;

/* Bending stiffness D (N m) about its neutral axis of a stack of nsheets (1 or 2) sheets
 * of p->E, p->thickness with a heater fabric of p->lam_E, p->lam_h bonded on the top
 * and/or the bottom face: sum E_i/(1-nu^2) (t_i^3/12 + t_i (z_i - z_n)^2), z_n the
 * stiffness-weighted centre (the membrane-bending coupling of an unsymmetric stack is
 * left out). Without heaters: E (n h)^3 / 12(1-nu^2). */
double r2i2_mem_laminate_bending(const r2i2_mem_problem *p, int nsheets, int top, int bottom);

/* Defaults: the case's default settings (r2i2_membrane_settings_default), bending on with scale 1, no clamps. */
void r2i2_mem_problem_default(r2i2_mem_problem *p);

typedef struct {
  int converged;
  int stopped;            /* 1: the step budget or the pseudo-time ended the relaxation */
  long steps;             /* steps taken in this call */
  int increments;         /* load increments completed (settings.increments; 1 without continuation) */
  double time;            /* solver pseudo-time at the end, s */
  double residual;        /* |f|_2 / (p A) */
  double energy_ratio;    /* kinetic / internal */
} r2i2_mem_status;

typedef struct {
  double pressure_work;   /* integral of p dV, J */
  double strain_energy;   /* membrane strain energy, J */
  double bending_energy;  /* hinge energy, J */
  double contact_energy;  /* penalty energy of the sheets pressed together, J */
  double kinetic_energy;  /* J */
  double dissipated;      /* kinetic damping resets + Rayleigh work, J */
  double volume;          /* enclosed volume, m^3 */
  double cohesive_energy; /* elastic energy of the cohesive seal springs, J */
  double cohesive_dissipated; /* energy dissipated by cohesive damage (G_c per opened area), J */
} r2i2_mem_energy;

typedef struct r2i2_mem r2i2_mem;

/* Build the solver for problem p. Nothing of p is borrowed: the arrays the solver reads
 * later (xy, tri, sealed, fused, clamped, cohesive, coh_gc, coh_smax) are copied, and
 * inlet and cover are read here only (the inlet then is the chambers' state, changed by
 * r2i2_mem_set_inlet), so the caller may free or reuse its arrays once this returns. */
int r2i2_mem_create(const r2i2_mem_problem *p, r2i2_mem **m);
void r2i2_mem_destroy(r2i2_mem **m);

/* Ramp the pressure from its current value to p over set.ramp_time and relax until
 * converged, until the pseudo-time advanced by max_time (<= 0: no limit) or until
 * max_steps steps. A non-finite energy stops with R2I2_NUMERIC naming the step, the
 * element and the energy ratio. While p or the starting pressure is negative (vacuum)
 * the sheets are kept apart by a penalty on z_top - z_bot < 0 at each unfused node
 * (paired-node contact, valid while the sheets lie nearly flat on each other). */
int r2i2_mem_relax(r2i2_mem *m, double p, double max_time, long max_steps, r2i2_mem_status *st);
/* Quasi-static coupling (off by default; the membrane physics turns it on in coupled
 * stages with cohesive seals): a relaxation towards the pressure the state already has
 * (p equal to the current pressure) has no ramp, so it may converge as soon as the
 * tolerances hold instead of after set.ramp_time of pseudo-time; and with cohesive
 * pairs the rigid-body part of the velocities (the free device's drift under the small
 * net force of a not yet closed pressurised surface) is removed every step, its kinetic
 * energy counted as dissipated. Without it the solver is bit for bit as before. */
void r2i2_mem_set_quasi_static(r2i2_mem *m, int on);
/* The rest tolerances of the next relaxations: residual |f|_2 / (p A) and kinetic /
 * internal energy (built with the case's solver.membrane.residual_tol and energy_tol). */
void r2i2_mem_set_tolerances(r2i2_mem *m, double residual_tol, double energy_tol);

double r2i2_mem_stable_step(const r2i2_mem *m);      /* without mass scaling, s */
/* Instruction set of the force pass: mode 0 the baseline, else AVX2 where the CPU has it
 * (the default). Returns 1 when AVX2 is used. The results are the same bits either way. */
int r2i2_mem_simd(r2i2_mem *m, int mode);
double r2i2_mem_step(const r2i2_mem *m);             /* the step used, s */
double r2i2_mem_added_mass(const r2i2_mem *m);       /* mass scaling: added / physical */
int r2i2_mem_triangles(const r2i2_mem *m);           /* membrane elements (both sheets) */
int r2i2_mem_hinges(const r2i2_mem *m);
void r2i2_mem_energy_get(const r2i2_mem *m, r2i2_mem_energy *e);

/* Node positions of one sheet (0 top, 1 bottom), planar node order, into xyz[3*nnodes]. */
void r2i2_mem_positions(const r2i2_mem *m, int sheet, double *xyz);
/* Per planar triangle of one sheet: principal stresses s1 >= s2 (Pa, second
 * Piola-Kirchhoff) and the wrinkle state (0 taut, 1 wrinkled, 2 slack; in resolved mode
 * 1 when s2 < 0). Any output may be NULL. */
void r2i2_mem_stresses(const r2i2_mem *m, int sheet, double *s1, double *s2, double *wrinkle);

/* Chambers: count; per planar triangle its chamber (-1 sealed); the state of one. */
typedef struct {
  int isolated;           /* 1: keeps its gas (pV = const), 0: follows the applied pressure */
  int empty;              /* isolated from the start: no gas, sheets share their nodes */
  double volume;          /* m^3 */
  double pressure;        /* gauge, Pa */
  double gas;             /* isolated: p_abs V, J (0: empty) */
  double work;            /* integral of p dV on the sheets, J */
  double area;            /* reference area of one sheet, m^2 */
} r2i2_mem_chamber;
int r2i2_mem_chambers(const r2i2_mem *m);
const int *r2i2_mem_chamber_of(const r2i2_mem *m);
void r2i2_mem_chamber_get(const r2i2_mem *m, int c, r2i2_mem_chamber *out);
/* Change the inlet between relaxations (NULL: every chamber follows the applied
 * pressure). A chamber that becomes isolated keeps the gas it holds now:
 * p_abs V = (p + p_atm) V at its current pressure and volume. */
int r2i2_mem_set_inlet(r2i2_mem *m, const double *inlet);

/* Cohesive seals: the strength of every planar node (G_c J/m^2, sigma_max Pa; nodes
 * without a cohesive pair are ignored), to be changed between relaxations as the
 * temperature changes (a changed value marks the damage as moving, so the next
 * relaxation takes at least one damage step before it may converge); the damage per
 * planar node (-1 where there is no pair); the number of cohesive pairs and of opened
 * cohesive triangles. */
int r2i2_mem_cohesive_strength(r2i2_mem *m, const double *gc, const double *smax);
void r2i2_mem_cohesive_damage(const r2i2_mem *m, double *d);
int r2i2_mem_cohesive_pairs(const r2i2_mem *m);
int r2i2_mem_cohesive_open(const r2i2_mem *m);
/* The cohesive triangles' state for the fields: 1 closed, 2 open, 0 not cohesive. */
void r2i2_mem_cohesive_cells(const r2i2_mem *m, double *cell);

/* History: samples of (step, time, pressure, residual, kinetic/internal energy). */
int r2i2_mem_history(const r2i2_mem *m, const double **rows);   /* returns the count, 5 per row */

/* Checkpoint and restart. The hook (NULL: none) is called inside r2i2_mem_relax at every
 * step boundary, where the state can be taken with in_relax = 1 and resumed exactly: a
 * negative return stops the relaxation with that code. The state is a flat array of
 * r2i2_mem_state_size() doubles (positions, velocities, step count, pseudo-time,
 * ramp, energy accumulators, kinetic-damping state, history rows, cohesive damage); after state_set
 * with in_relax = 1 the next r2i2_mem_relax (same target pressure) continues that
 * relaxation step for step. state_set refuses a state of another mesh or seal pattern. */
typedef int (*r2i2_mem_hook_fn)(void *ctx, r2i2_mem *m);
void r2i2_mem_set_hook(r2i2_mem *m, r2i2_mem_hook_fn hook, void *ctx);
size_t r2i2_mem_state_size(const r2i2_mem *m);
void r2i2_mem_state_get(const r2i2_mem *m, int in_relax, double *buf);
int r2i2_mem_state_set(r2i2_mem *m, const double *buf, size_t n);

#endif
