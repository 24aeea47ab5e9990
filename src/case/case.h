/* r2i2 — a case directory: CASE/case.yaml (schema 1) read, checked and resolved to SI.
 * docs/case-format.md documents every key. */
#ifndef R2I2_CASE_CASE_H
#define R2I2_CASE_CASE_H

#include <stdio.h>

#include "case/material.h"
#include "core/log.h"
#include "geom/layout.h"
#include "mesh/mesh.h"

typedef enum {
  R2I2_DRIVE_OFF,
  R2I2_DRIVE_POWER,
  R2I2_DRIVE_VOLTAGE,
  R2I2_DRIVE_CURRENT
} r2i2_drive_kind;

typedef struct {
  r2i2_drive_kind kind;
  double value;             /* W, V or A */
} r2i2_drive;

typedef enum {
  R2I2_UNTIL_DURATION,      /* run for the duration */
  R2I2_UNTIL_SET,           /* every heater seal of the stage has set */
  R2I2_UNTIL_RELEASED,      /* every reheated seal has released */
  R2I2_UNTIL_CONVERGED,     /* the membrane is at rest */
  R2I2_UNTIL_COOLED,        /* the interface everywhere below until_temperature */
  R2I2_UNTIL_HOT,           /* the interface somewhere above until_temperature */
  R2I2_UNTIL_STEADY         /* electrothermal steady state, held for the duration */
} r2i2_until;

/* The electrothermal integrator's settings of one stage: the case-level
 * solver.electrothermal with the stage's own `solver.electrothermal` keys over it. */
enum { R2I2_STAGE_OWN_RTOL = 1, R2I2_STAGE_OWN_ATOL = 2, R2I2_STAGE_OWN_MAX_STEP = 4, R2I2_STAGE_OWN_SIGMA_TOL = 8 };
typedef struct {
  double rtol, atol, max_step, sigma_tol; /* as r2i2_thermal_settings */
  unsigned own;             /* R2I2_STAGE_OWN_* bits: the keys the stage set itself */
} r2i2_stage_thermal;

typedef struct {
  char name[64];
  int line;                 /* where it was written, for messages */
  r2i2_stage_thermal thermal;
  double pressure;          /* gauge, Pa; < 0 is vacuum pressing the sheets together */
  r2i2_drive *drive;        /* per heater (layout order) */
  int *prescribed;          /* per heater: 1 if its region is taken as an already set seal */
  double duration;          /* s; with an event, the longest the stage may last */
  r2i2_until until;
  double until_temperature; /* K, for COOLED and HOT */
  /* `supply`: the chamber fills from a source at the stage pressure through a tube
   * (physics/membrane/fill.h); tube_length 0: the pressure is applied as given */
  double tube_length, tube_diameter; /* m */
  double gas_viscosity;     /* Pa s */
} r2i2_stage;

/* Outputs a case can ask for; each is provided by one physics (see scene). */
#define R2I2_OUTPUT_LIST(X)                                                     \
  X(MESH, "mesh", "the mesh and its region tags")                               \
  X(TEMPERATURE, "temperature", "temperature fields and probe time series")    \
  X(CURRENT, "current", "potential, current density and Joule heat")           \
  X(HEATER_REPORT, "heater_report", "resistance, voltage, current, power")      \
  X(SEAL_MAP, "seal_map", "bond degree, strength and set state")                \
  X(SEAL_WIDTH, "seal_width", "effective seal width across each trace")         \
  X(TRANSITION_TIMES, "transition_times", "formation and release times")       \
  X(SHAPE, "shape", "the inflated shape (displacement field)")                  \
  X(BEND_ANGLE, "bend_angle", "bend angle of the end arms")                     \
  X(TWIST_ANGLE, "twist_angle", "twist between the end sections")               \
  X(VOLUME, "volume", "enclosed volume per chamber")                            \
  X(CURVATURE, "curvature", "discrete Gaussian curvature")                      \
  X(STRESS, "stress", "principal stresses and the wrinkle map")

typedef enum {
#define R2I2_OUTPUT_ENUM(id, name, text) R2I2_OUT_##id,
  R2I2_OUTPUT_LIST(R2I2_OUTPUT_ENUM)
#undef R2I2_OUTPUT_ENUM
  R2I2_OUT_COUNT
} r2i2_output;

const char *r2i2_output_name(r2i2_output o);

typedef enum { R2I2_FIDELITY_LUMPED, R2I2_FIDELITY_SHEET, R2I2_FIDELITY_LAYERED } r2i2_fidelity;
typedef enum { R2I2_CONVECTION_CONSTANT, R2I2_CONVECTION_NATURAL } r2i2_convection;
typedef enum { R2I2_SEALMODE_FUSED, R2I2_SEALMODE_COHESIVE } r2i2_seal_mode;
typedef enum { R2I2_DAMPING_KINETIC, R2I2_DAMPING_RAYLEIGH } r2i2_damping;
typedef enum { R2I2_WRINKLE_RESOLVED, R2I2_WRINKLE_TENSION_FIELD } r2i2_wrinkle_mode;
/* Membrane chambers: every unsealed region takes the stage pressure (connected), or only
 * the one the geometry's inlet feeds and the others keep their gas (inlet). */
typedef enum { R2I2_CHAMBERS_CONNECTED, R2I2_CHAMBERS_INLET } r2i2_chamber_mode;
/* the membrane's equilibrium: explicit dynamic relaxation, or Newton on the energy
 * with load continuation (docs/membrane.md, "Quasi-static solver") */
typedef enum { R2I2_MEMBRANE_EXPLICIT, R2I2_MEMBRANE_QUASISTATIC } r2i2_membrane_method;

typedef struct {
  r2i2_fidelity fidelity;
  r2i2_convection convection[2]; /* top, bottom face; the edges always use convection_edge */
  double sigma_tol;         /* re-solve the current when an element's sigma moved this much */
  double rtol;              /* relative tolerance of the time integrator */
  double atol;              /* absolute temperature tolerance, K */
  double max_step;          /* s */
  int layers;               /* through-thickness cells per sheet for "layered" */
  int order;                /* "sheet" heat elements: 1 linear, 2 quadratic */
} r2i2_thermal_settings;

typedef struct {
  r2i2_seal_mode mode;
  double load_pressure;     /* Pa: the inflation pressure the seal must hold (NAN: the
                             * largest stage pressure of the case, 7 kPa if none) */
  double load_radius;       /* m: radius of the inflated section at the seam root */
  double viscosity;         /* s: viscous regularisation of the cohesive damage */
} r2i2_seal_settings;

typedef struct {
  r2i2_damping damping;
  r2i2_wrinkle_mode wrinkles;
  double mass_scaling;      /* target stable step, s (0: no mass scaling) */
  double ramp_time;         /* load ramp, s */
  double residual_tol;      /* residual force / (p * area) */
  double energy_tol;        /* kinetic / internal energy */
  double imperfection;      /* seeded out-of-plane bow amplitude, m (< 0: bowed down) */
  long max_steps;
  int threads;
  r2i2_chamber_mode chambers;
  int increments;           /* load continuation: each relaxation raises the pressure in
                             * this many equal increments, each relaxed to the tolerances
                             * (1: one ramp, the default) */
  int heater_laminate;      /* 1: the bonded heater fabric stiffens and weighs its sheet
                             * (docs/membrane.md, "Heater laminate"); 0: heaters massless */
  r2i2_membrane_method method;
  int bending;              /* 1: the sheets' bending stiffness (physical); 0: membrane only
                             * (for membrane-theory verification) */
  int certify;              /* 1: an explicit equilibrium's stability is checked by the
                             * quasi-static solver's Hessian (docs/membrane.md) */
  int coarse_levels;        /* quasi-static nested iteration: the load path on a mesh this
                             * many halvings coarser, its shape carried level by level to
                             * the case mesh (0: the path on the case mesh itself) */
  long coarse_smoothing;    /* nested iteration: explicit relaxation steps at the stage pressure
                             * after each shape carried to a finer mesh (0: none) */
  double handoff_tol;       /* method quasistatic, a seal pattern changed while inflated: the
                             * explicit transition hands its state to Newton once the residual
                             * and kinetic/internal energy are below this (<= residual_tol:
                             * explicit to its own tolerances) */
} r2i2_membrane_settings;

/* The membrane settings a case gets when it writes none (docs/case-format.md). */
r2i2_membrane_settings r2i2_membrane_settings_default(void);

typedef struct {
  double output_interval;   /* s between field outputs (0: stage ends only) */
  double coupling_step;     /* s: macro-step of physics advancing together in a stage */
  double checkpoint_interval; /* s of wall time between checkpoints inside explicit stages (0: none) */
  long checkpoint_steps;      /* explicit steps between checkpoints (0: none) */
  r2i2_thermal_settings thermal;
  r2i2_seal_settings seal;
  r2i2_membrane_settings membrane;
} r2i2_solver_settings;

/* A named point where the temperature is reported (case key `probes`). */
typedef struct {
  char name[64];
  int line;                 /* where it was written, for messages */
  double x, y;              /* m, in the plane of the layout */
} r2i2_probe;

/* Budgets a case must stay within, checked when it is read (before any meshing). */
typedef struct {
  double max_triangles;       /* refuse a case whose mesh estimate exceeds this */
  double triangles_estimate;  /* the estimate, from the outline area and mesh sizes */
  double max_wall_time;       /* s: refuse a run estimated longer, stop one that runs longer (0: none) */
  double max_explicit_steps;  /* refuse explicit stages estimated to need more steps (0: none) */
  double triangle_step_cost;  /* s of wall time per membrane triangle and step (for the estimate) */
} r2i2_limits;

typedef struct {
  char dir[1024];
  char file[1100];          /* CASE/case.yaml */
  char name[128];
  char description[1024];
  r2i2_layout layout;
  r2i2_material materials[R2I2_CARD_KIND_COUNT];
  r2i2_mesh_opts mesh;
  r2i2_limits limits;
  int nstages;
  r2i2_stage *stages;
  int dropped_stages;          /* stages after `stop_after`, read, checked and not run */
  int outputs[R2I2_OUT_COUNT]; /* 1 if wanted */
  r2i2_solver_settings solver;
  int nprobes;
  r2i2_probe *probes;       /* `probes: {NAME: [x, y], ...}` in the order written */
  double initial_temperature; /* K, the laminate's temperature when the schedule starts;
                               * NAN when not given (the environment's ambient) */
  r2i2_tree *tree;          /* the case as read, quantities rewritten to SI */
} r2i2_case;

/* Read CASE_DIR/case.yaml, apply "key=value" overrides, check and resolve everything.
 * Errors: R2I2_MISSING (no such directory or case.yaml or a referenced file),
 * R2I2_CASE / R2I2_UNIT / R2I2_GEOMETRY with file, line, key, value, expectation. */
int r2i2_case_load(const char *case_dir, int nsets, const char *const *sets, r2i2_log *log,
                   r2i2_case **c);
void r2i2_case_destroy(r2i2_case **c);

/* Write resolved.yaml: the case with every quantity in SI, then the resolved materials
 * (value, unit, source, where it came from). */
int r2i2_case_write_resolved(const r2i2_case *c, FILE *out);

/* Triangles the mesh of layout L with options o will have, about (within a factor of 2
 * for gmsh's Frontal-Delaunay): equilateral triangles of the local size, size_min at
 * heater and seal edges growing linearly to size_max over grading on both sides, size_max
 * elsewhere in the outline. */
double r2i2_case_triangles_estimate(const r2i2_layout *L, const r2i2_mesh_opts *o);

/* Index of a heater by name, -1 if none. */
int r2i2_case_heater_index(const r2i2_case *c, const char *name);

#endif
