/* r2i2 electrothermal — Joule heating in the heater fabric and heat flow in the
 * laminate (docs/electrothermal.md has the equations, assumptions and verification).
 *
 * The scene uses the ops table; tests and studies may drive a model directly:
 *
 *   r2i2_et *et;  r2i2_et_create(case, mesh, log, &et);
 *   r2i2_et_advance(et, stage, t0, t1, &t_end);   // CVODE over [t0, t1], stops on events
 *   r2i2_et_heater_state(et, h, &hs);            // R, V, I, P now
 *   r2i2_et_destroy(&et);
 *
 * Temperatures are K, times s, powers W; the model owns its arrays. */
#ifndef R2I2_ELECTROTHERMAL_H
#define R2I2_ELECTROTHERMAL_H

#include "case/case.h"
#include "core/log.h"
#include "mesh/mesh.h"
#include "scene/physics.h"

/* The physics ops table named "electrothermal" in src/scene/physics.c. */
extern const r2i2_physics_ops r2i2_electrothermal_ops;
/* Its plan op (plan.c): a heater is driven, the laminate cools, a temperature event. */
int r2i2_et_plan(const r2i2_plan_stage *ps, char *why, size_t n);

typedef struct r2i2_et r2i2_et;

typedef struct {
  double resistance;        /* ohm, at the present temperatures */
  double voltage;           /* V */
  double current;           /* A */
  double power;             /* W, V I */
  double joule_integral;    /* W, the sum over elements of sigma |grad phi|^2 A_e */
} r2i2_et_heater;

/* Energy since the model was created, J: Joule input, the change of stored heat,
 * and the losses by face convection, radiation and edge convection. */
typedef struct {
  double input, stored, convection, radiation, edge;
} r2i2_et_energy;

/* Called at every sample time (every solver.output_interval, or 1/200 of a stage when
 * it is 0, at events and at stage ends) with the node temperatures. */
typedef int (*r2i2_et_sample_fn)(void *ctx, int stage, double t, const double *temperature);

int r2i2_et_create(const r2i2_case *c, const r2i2_mesh *m, r2i2_log *log, r2i2_et **et);
void r2i2_et_destroy(r2i2_et **et);
void r2i2_et_set_sampler(r2i2_et *et, r2i2_et_sample_fn fn, void *ctx, double interval);

/* Integrate stage `stage` over [t0, t1]. A call whose stage or t0 differs from where the
 * last one ended starts the stage (drives, contact state, integrator restart). Stops at
 * the stage's event (until: cooled, hot, set) and sets *t_end; R2I2_NUMERIC on runaway. */
int r2i2_et_advance(r2i2_et *et, int stage, double t0, double t1, double *t_end);
/* When the seal physics runs in the stage it owns `until: set` (strength against the
 * peel load); the thermal stand-in (hottest point below the flow onset) is then off. */
void r2i2_et_defer_set_event(r2i2_et *et, int defer);
/* Steady state of the `sheet` model under stage `stage`'s drives (Newton with CHOLMOD). */
int r2i2_et_steady(r2i2_et *et, int stage);

int r2i2_et_nnodes(const r2i2_et *et);
/* Node temperatures, K: `sheet` the laminate, `layered` the interface (mean of the two
 * inner faces), `lumped` each heater's nodes at its temperature and the others at ambient. */
const double *r2i2_et_temperature(const r2i2_et *et);
/* Joule heat per area on the cells, W/m^2 (zero off heaters). */
const double *r2i2_et_joule(const r2i2_et *et);
/* `layered`: temperature of node `node` on its top (face 0) or bottom (face 1) outer face;
 * other fidelities: the node temperature. */
double r2i2_et_face_temperature(const r2i2_et *et, int node, int face);
int r2i2_et_heater_state(const r2i2_et *et, int h, r2i2_et_heater *out);
void r2i2_et_energy_get(const r2i2_et *et, r2i2_et_energy *e);
/* Integrator steps, Jacobian evaluations and current re-solves so far (all stages). */
void r2i2_et_stats(const r2i2_et *et, long *steps, long *jac_evals, long *current_solves);
/* Integrator steps and current solves of the present (or last) stage. */
void r2i2_et_stage_stats(const r2i2_et *et, long *steps, long *current_solves);
/* Temperature at the point (x, y), m, from a quadratic fitted to the nodes around it
 * (probe.c); R2I2_USAGE outside the mesh. */
int r2i2_et_probe(const r2i2_et *et, double x, double y, double *T);
/* The present stage's first times (s, absolute) at which the hottest point rose / fell
 * through the flow onset, from the integrator's root finding; NAN when it did not. */
void r2i2_et_crossings(const r2i2_et *et, double *up, double *down);
/* Lumped model constants of heater h: C (J/K), H (W/K), R0 at ambient (ohm) and the
 * TCR referred to ambient alpha' (1/K): R(theta) = R0 (1 + alpha' theta). H holds the
 * linearised radiation and the faces with constant convection only (a natural face's
 * coefficient depends on theta: r2i2_et_face_h). */
int r2i2_et_lumped_constants(const r2i2_et *et, int h, double *C, double *H, double *R0, double *alpha);

/* Face convection coefficient of face 0 (top) / 1 (bottom) at surface temperature T, K:
 * *h in W/m^2/K and *dh = dh/dT (may be NULL); constant faces give the card value. */
int r2i2_et_face_h(const r2i2_et *et, int face, double T, double *h, double *dh);
/* Characteristic length L = A / P of the outline used by natural convection, m. */
double r2i2_et_convection_length(const r2i2_et *et);

#endif
