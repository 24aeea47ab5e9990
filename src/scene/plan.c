#include "scene/plan.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"

static int wants(const r2i2_case *c, r2i2_output o) { return c->outputs[o]; }

static int wants_thermal(const r2i2_case *c)
{
  return wants(c, R2I2_OUT_TEMPERATURE) || wants(c, R2I2_OUT_CURRENT) || wants(c, R2I2_OUT_HEATER_REPORT);
}

static int wants_seal(const r2i2_case *c)
{
  return wants(c, R2I2_OUT_SEAL_MAP) || wants(c, R2I2_OUT_SEAL_WIDTH) || wants(c, R2I2_OUT_TRANSITION_TIMES);
}

static int wants_shape(const r2i2_case *c)
{
  return wants(c, R2I2_OUT_SHAPE) || wants(c, R2I2_OUT_BEND_ANGLE) || wants(c, R2I2_OUT_TWIST_ANGLE) ||
         wants(c, R2I2_OUT_VOLUME) || wants(c, R2I2_OUT_CURVATURE) || wants(c, R2I2_OUT_STRESS) ||
         wants(c, R2I2_OUT_TRANSITION_TIMES);
}

static const char *driven_heater(const r2i2_case *c, const r2i2_stage *s)
{
  for (int h = 0; h < c->layout.nheaters; ++h)
    if (s->drive[h].kind != R2I2_DRIVE_OFF)
      return c->layout.heaters[h].name;
  return NULL;
}

/* Does a later stage inflate with a heater seal it does not prescribe (so the seal
 * physics must form it now)? */
static int later_inflation_uses_formed_seal(const r2i2_case *c, int s)
{
  for (int k = s + 1; k < c->nstages; ++k) {
    if (c->stages[k].pressure <= 0)
      continue;
    for (int h = 0; h < c->layout.nheaters; ++h)
      if (!c->stages[k].prescribed[h])
        return 1;
  }
  return 0;
}

int r2i2_plan_make(const r2i2_case *c, r2i2_plan *plan)
{
  memset(plan, 0, sizeof *plan);
  plan->stages = calloc((size_t)c->nstages, sizeof *plan->stages);
  R2I2_CHECK(plan->stages, R2I2_MEMORY, "cannot allocate the plan");
  plan->nstages = c->nstages;
  int heated_before = 0;       /* an earlier stage drove a heater */
  int thermal_live = !isnan(c->initial_temperature); /* the laminate may still be away from ambient */
  int setting = 0;             /* bonds formed and have not yet been cooled until set */
  int bonded_before = 0;       /* an earlier stage could have formed a seal */
  for (int s = 0; s < c->nstages; ++s) {
    const r2i2_stage *st = &c->stages[s];
    r2i2_stage_plan *p = &plan->stages[s];
    const char *hot = driven_heater(c, st);
    int inflated = st->pressure > 0, vacuum = st->pressure < 0;
    int seal_matters = wants_seal(c) || later_inflation_uses_formed_seal(c, s) || st->until == R2I2_UNTIL_SET ||
                       st->until == R2I2_UNTIL_RELEASED;

    /* electrothermal */
    int et = 0;
    if (hot) {
      et = 1;
      snprintf(p->why[R2I2_PHYS_ELECTROTHERMAL], 256, "heater '%s' is driven", hot);
    } else if (thermal_live && ((setting && seal_matters) || wants_thermal(c) || st->until == R2I2_UNTIL_COOLED)) {
      et = 1;
      snprintf(p->why[R2I2_PHYS_ELECTROTHERMAL], 256, "the laminate cools after heating%s",
               setting && seal_matters ? " and the seals set as it cools" : " and the case wants temperatures");
    } else if (st->until == R2I2_UNTIL_COOLED || st->until == R2I2_UNTIL_HOT) {
      et = 1;
      snprintf(p->why[R2I2_PHYS_ELECTROTHERMAL], 256, "the stage ends on a temperature event");
    } else if (st->until == R2I2_UNTIL_STEADY) {
      et = 1;
      snprintf(p->why[R2I2_PHYS_ELECTROTHERMAL], 256, "the stage asks for the thermal steady state");
    } else {
      snprintf(p->why[R2I2_PHYS_ELECTROTHERMAL], 256, "%s",
               heated_before ? "no heater driven and nothing asks for temperatures"
                             : "no heater driven and nothing heated before");
    }

    /* seal */
    int sl = 0;
    if (et && vacuum && seal_matters) {
      sl = 1;
      snprintf(p->why[R2I2_PHYS_SEAL], 256, "the vacuum presses the sheets together while they are hot: bonds form");
    } else if (et && inflated && bonded_before && hot) {
      sl = 1;
      snprintf(p->why[R2I2_PHYS_SEAL], 256, "a formed seal is reheated while inflated: it may release");
    } else if (et && setting && seal_matters) {
      sl = 1;
      snprintf(p->why[R2I2_PHYS_SEAL], 256, "formed bonds gain strength as the resin cools");
    } else if (inflated && bonded_before && c->solver.seal.mode == R2I2_SEALMODE_COHESIVE) {
      sl = 1;
      snprintf(p->why[R2I2_PHYS_SEAL], 256, "cohesive seals carry the inflation load and may open");
    } else if (!et) {
      snprintf(p->why[R2I2_PHYS_SEAL], 256, "%s", bonded_before ? "no thermal change: the set seals enter the membrane as fused regions"
                                                               : "no thermal change in this stage: seals stay as they are");
    } else if (!seal_matters) {
      snprintf(p->why[R2I2_PHYS_SEAL], 256, "no output or later stage depends on formed seals");
    } else {
      snprintf(p->why[R2I2_PHYS_SEAL], 256, "the sheets are not pressed together and no seal was formed");
    }

    /* membrane */
    int mb = 0;
    int cohesive = c->solver.seal.mode == R2I2_SEALMODE_COHESIVE;
    if (inflated && sl && hot && !cohesive && st->until != R2I2_UNTIL_CONVERGED) {
      /* a fused seal reheated while inflated: the seal's peel-load rule releases it point
       * by point; each partial release would restart the membrane from flat, and the
       * shape is not needed for the rule. The released shape is relaxed by the next
       * inflation stage that runs the membrane. */
      snprintf(p->why[R2I2_PHYS_MEMBRANE], 256, "%s",
               "fused seals reheated while inflated release by the peel load 2 p R, which needs no shape; a later "
               "inflation stage relaxes the released shape (solver.seal.mode cohesive couples them)");
    } else if (inflated && (wants_shape(c) || st->until == R2I2_UNTIL_CONVERGED || (sl && cohesive))) {
      mb = 1;
      snprintf(p->why[R2I2_PHYS_MEMBRANE], 256, "the stage inflates to %.6g Pa%s", st->pressure,
               sl && cohesive ? " and cohesive seals open under the inflated shape" : "");
    } else if (vacuum && wants(c, R2I2_OUT_SHAPE)) {
      mb = 1;
      snprintf(p->why[R2I2_PHYS_MEMBRANE], 256, "the case wants the shape under vacuum");
    } else if (inflated) {
      snprintf(p->why[R2I2_PHYS_MEMBRANE], 256, "%s", sl ? "inflated, but fused seals take the peel load 2 p R without the shape"
                                                         : "inflated, but nothing asks for the shape");
    } else {
      snprintf(p->why[R2I2_PHYS_MEMBRANE], 256, "%s", vacuum ? "under vacuum the sheets lie flat against each other"
                                                             : "no pressure applied: the sheets stay flat");
    }

    p->run[R2I2_PHYS_ELECTROTHERMAL] = et;
    p->run[R2I2_PHYS_SEAL] = sl;
    p->run[R2I2_PHYS_MEMBRANE] = mb;
    heated_before |= hot != NULL;
    thermal_live |= hot != NULL;
    setting |= sl && vacuum;
    bonded_before |= sl && vacuum;
    if (st->until == R2I2_UNTIL_SET) {
      setting = 0;
      thermal_live &= wants_thermal(c);
    }
    if (st->until == R2I2_UNTIL_COOLED)
      thermal_live = setting = 0;
    for (int k = 0; k < R2I2_PHYS_COUNT; ++k)
      plan->used[k] |= p->run[k];
  }
  const r2i2_physics_entry *table = r2i2_physics_table();
  for (int k = 0; k < R2I2_PHYS_COUNT; ++k)
    plan->missing[k] = plan->used[k] && !table[k].ops;
  return 0;
}

void r2i2_plan_free(r2i2_plan *plan)
{
  if (!plan)
    return;
  free(plan->stages);
  plan->stages = NULL;
  plan->nstages = 0;
}

void r2i2_plan_force_all(r2i2_plan *plan)
{
  const r2i2_physics_entry *table = r2i2_physics_table();
  for (int s = 0; s < plan->nstages; ++s)
    for (int k = 0; k < R2I2_PHYS_COUNT; ++k) {
      r2i2_stage_plan *p = &plan->stages[s];
      if (p->run[k] || !table[k].ops)
        continue;
      char why[256];
      snprintf(why, sizeof why, "forced by --all-physics (the planner skips it: %.190s)", p->why[k]);
      snprintf(p->why[k], sizeof p->why[k], "%s", why);
      p->run[k] = 1;
      plan->used[k] = 1;
    }
}

void r2i2_plan_print(const r2i2_case *c, const r2i2_plan *plan, FILE *out)
{
  const r2i2_physics_entry *table = r2i2_physics_table();
  fprintf(out, "plan (which physics each stage runs, and why):\n");
  for (int s = 0; s < plan->nstages; ++s) {
    const r2i2_stage *st = &c->stages[s];
    fprintf(out, "  stage %d '%s': pressure %.6g Pa, duration %.6g s", s + 1, st->name, st->pressure, st->duration);
    for (int h = 0; h < c->layout.nheaters; ++h)
      if (st->drive[h].kind != R2I2_DRIVE_OFF)
        fprintf(out, ", %s %.6g %s", c->layout.heaters[h].name, st->drive[h].value,
                st->drive[h].kind == R2I2_DRIVE_POWER ? "W" : st->drive[h].kind == R2I2_DRIVE_VOLTAGE ? "V" : "A");
    fputc('\n', out);
    for (int k = 0; k < R2I2_PHYS_COUNT; ++k)
      fprintf(out, "    %-14s %-4s %s%s\n", table[k].name, plan->stages[s].run[k] ? "run" : "skip",
              plan->stages[s].why[k], plan->stages[s].run[k] && !table[k].ops ? " [not built in this version]" : "");
  }
}
