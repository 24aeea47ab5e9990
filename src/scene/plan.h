/* r2i2 — the scene planner: which physics each stage runs, and why.
 *
 * Derived from what the stage applies (heater drives, pressure or vacuum, prescribed
 * seals) and from the outputs the case asks for, so that only the effects a scene
 * calls for are simulated: a cool-down study never builds the membrane solver, an
 * inflation with prescribed seals never builds the electrothermal one. */
#ifndef R2I2_SCENE_PLAN_H
#define R2I2_SCENE_PLAN_H

#include <stdio.h>

#include "case/case.h"
#include "scene/physics.h"

typedef struct {
  int run[R2I2_PHYS_COUNT];          /* 1 if the stage runs this physics */
  char why[R2I2_PHYS_COUNT][256];    /* the reason, run or not */
} r2i2_stage_plan;

typedef struct {
  int nstages;
  r2i2_stage_plan *stages;
  int used[R2I2_PHYS_COUNT];         /* 1 if any stage runs it */
  int missing[R2I2_PHYS_COUNT];      /* used but not part of this build */
} r2i2_plan;

int r2i2_plan_make(const r2i2_case *c, r2i2_plan *plan);
void r2i2_plan_free(r2i2_plan *plan);
/* The no-planner baseline (`r2i2 run --all-physics`): every physics that is part of the
 * build runs in every stage; the reason says what the planner would have done. For
 * measuring the time the planner saves, not for results. */
void r2i2_plan_force_all(r2i2_plan *plan);
/* Human-readable plan, one block per stage. */
void r2i2_plan_print(const r2i2_case *c, const r2i2_plan *plan, FILE *out);

#endif
