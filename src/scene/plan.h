/* r2i2 — the scene planner: which physics each stage runs, and why.
 *
 * Derived from what the stage applies (heater drives, pressure or vacuum, prescribed
 * seals) and from the outputs the case asks for, so that only the effects a scene
 * calls for are simulated: a cool-down study never builds the membrane solver, an
 * inflation with prescribed seals never builds the electrothermal one. The planner
 * asks each physics of the registry (scene/physics.c), in coupling order, through its
 * ops' plan: the rules are in physics/<name>/plan.c. */
#ifndef R2I2_SCENE_PLAN_H
#define R2I2_SCENE_PLAN_H

#include <stdio.h>

#include "case/case.h"
#include "scene/physics.h"

enum { R2I2_PLAN_WHY = 256 };

/* What a physics' plan op is told about one stage. */
struct r2i2_plan_stage {
  const r2i2_case *c;
  int stage;                 /* index into c->stages */
  const r2i2_stage *st;      /* &c->stages[stage] */
  const char *hot;           /* the first heater the stage drives; NULL if none */
  int inflated, vacuum;      /* pressure > 0, pressure < 0 */
  /* an output, a later inflation on a seal it does not prescribe, or the stage's event
   * (set, released) depends on formed seals */
  int seal_matters;
  /* what the earlier stages did */
  int heated_before;         /* an earlier stage drove a heater */
  int thermal_live;          /* the laminate may still be away from ambient */
  int setting;               /* bonds formed and have not yet been cooled until set */
  int bonded_before;         /* an earlier stage formed bonds (ran the seal under vacuum) */
  /* run[k] of this stage for the physics before the one asked, in coupling order (the
   * later ones are 0: not decided yet) */
  const int *run;
};

/* Output groups of the case the rules of several physics and the planner ask about. */
int r2i2_plan_wants_temperatures(const r2i2_case *c); /* temperature, current, heater report */
int r2i2_plan_wants_seals(const r2i2_case *c);        /* seal map, seal width, transition times */

typedef struct {
  int run[R2I2_PHYS_COUNT];          /* 1 if the stage runs this physics */
  char why[R2I2_PHYS_COUNT][R2I2_PLAN_WHY];    /* the reason, run or not */
} r2i2_stage_plan;

typedef struct {
  int nstages;
  r2i2_stage_plan *stages;
  int used[R2I2_PHYS_COUNT];         /* 1 if any stage runs it */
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
