/* r2i2 — the one physics interface and the compile-time list of physics.
 *
 * A physics is an ops table (name, what it needs, setup, advance, write, destroy) and a
 * content pointer it owns. Physics never include each other: they exchange named
 * fields through the scene's field store (scene/store.h). */
#ifndef R2I2_SCENE_PHYSICS_H
#define R2I2_SCENE_PHYSICS_H

#include "case/case.h"
#include "scene/checkpoint.h"

typedef struct r2i2_scene r2i2_scene;

typedef enum {
  R2I2_PHYS_ELECTROTHERMAL,
  R2I2_PHYS_SEAL,
  R2I2_PHYS_MEMBRANE,
  R2I2_PHYS_COUNT
} r2i2_physics_id;

typedef struct {
  const char *name;
  const char *summary;
  /* Physics whose fields this one reads (bit set of 1u << r2i2_physics_id). */
  unsigned needs;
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

/* The product's physics, in coupling order. An entry whose ops is NULL is known but
 * not part of this build; a case that needs it is told so. */
typedef struct {
  r2i2_physics_id id;
  const char *name;
  const char *summary;
  const r2i2_physics_ops *ops;   /* NULL: not built */
} r2i2_physics_entry;

const r2i2_physics_entry *r2i2_physics_table(void);
/* Entry by name; NULL (with an R2I2_CASE error listing the known names) if unknown. */
const r2i2_physics_entry *r2i2_physics_find(const char *name);

#endif
