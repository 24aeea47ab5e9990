/* r2i2 — the one physics interface and the compile-time list of physics.
 *
 * A physics is an ops table (name, plan, setup, advance, write, destroy) and a content
 * pointer it owns. Physics never include each other: they exchange named fields
 * through the scene's field store (scene/store.h; the names in scene/fields.h). */
#ifndef R2I2_SCENE_PHYSICS_H
#define R2I2_SCENE_PHYSICS_H

#include "case/case.h"
#include "scene/checkpoint.h"

typedef struct r2i2_scene r2i2_scene;
typedef struct r2i2_plan_stage r2i2_plan_stage; /* scene/plan.h */

/* The compile-time list of physics, in coupling order: X(ID, name, summary, ops), ops
 * being the physics' r2i2_physics_ops (physics/<name>/). It generates r2i2_physics_id
 * (R2I2_PHYS_<ID>) and the registry of src/scene/physics.c: a new physics is its folder
 * and one line here. */
#define R2I2_PHYSICS_LIST(X)                                                                              \
  X(ELECTROTHERMAL, "electrothermal", "Joule heating in the heater fabric and heat flow in the laminate", \
    r2i2_electrothermal_ops)                                                                              \
  X(SEAL, "seal", "bond formation and the temperature-dependent cohesive seal", r2i2_seal_ops)            \
  X(MEMBRANE, "membrane", "explicit membrane inflation of the two sheets", r2i2_membrane_ops)

#define R2I2_PHYSICS_ENUM(id, name, summary, ops) R2I2_PHYS_##id,
typedef enum { R2I2_PHYSICS_LIST(R2I2_PHYSICS_ENUM) R2I2_PHYS_COUNT } r2i2_physics_id;
#undef R2I2_PHYSICS_ENUM

typedef struct {
  const char *name;
  const char *summary;
  /* Does stage ps->stage need this physics, and why: 1 (run) or 0 (skip) with the reason
   * in why (n bytes; both are printed in the plan), negative on failure. Called by the
   * planner before any physics is built, in coupling order; ps says what the stage
   * applies, what earlier stages did and what the physics before this one decided for
   * this stage (scene/plan.h). */
  int (*plan)(const r2i2_plan_stage *ps, char *why, size_t n);
  /* Build solver state for the scene's mesh and case. */
  int (*setup)(r2i2_scene *scene, void **content);
  /* Advance over [t0, t1] of stage `stage`. Returns 0 when it reached t1 with no event,
   * 1 when the stage's event (`until`) happened: then *t_end (<= t1) is when; a
   * negative code on failure (R2I2_NUMERIC on divergence). *t_end arrives set to t1.
   * A *t_end below t1 with return 0 also counts as an event. */
  int (*advance)(r2i2_scene *scene, void *content, int stage, double t0, double t1, double *t_end);
  /* Write fields for the current output time and scalars into the summary. */
  int (*write)(r2i2_scene *scene, void *content);
  void (*destroy)(void **content);
  /* Optional (may be NULL): the stage this physics ran in has ended at time t, whether
   * at its duration or at an event of any physics — the place for per-stage fields and
   * measures. */
  int (*stage_end)(r2i2_scene *scene, void *content, int stage, double t);
  /* Optional (may be NULL): put into a checkpoint everything needed to continue, and
   * take it back into a freshly set-up content (scene/checkpoint.h). Called at stage
   * boundaries, and inside a stage when the physics asks for it through
   * r2i2_scene_poll(). A physics without them makes the scene skip the stage-boundary
   * checkpoints while it is built (docs/robustness.md says which physics have them). */
  int (*checkpoint_write)(r2i2_scene *scene, void *content, r2i2_ckpt_out *out);
  int (*checkpoint_read)(r2i2_scene *scene, void *content, r2i2_ckpt_in *in);
} r2i2_physics_ops;

/* The product's physics, in coupling order (R2I2_PHYSICS_LIST); each entry's ops are its
 * folder's (a physics is planned by its own plan op, so every listed one is built). */
typedef struct {
  r2i2_physics_id id;
  const char *name;
  const char *summary;
  const r2i2_physics_ops *ops;
} r2i2_physics_entry;

const r2i2_physics_entry *r2i2_physics_table(void);
/* Entry by name; NULL (with an R2I2_CASE error listing the known names) if unknown. */
const r2i2_physics_entry *r2i2_physics_find(const char *name);

#endif
