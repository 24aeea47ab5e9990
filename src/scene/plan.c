#include "scene/plan.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"

int r2i2_plan_wants_temperatures(const r2i2_case *c)
{
  return c->outputs[R2I2_OUT_TEMPERATURE] || c->outputs[R2I2_OUT_CURRENT] || c->outputs[R2I2_OUT_HEATER_REPORT];
}

int r2i2_plan_wants_seals(const r2i2_case *c)
{
  return c->outputs[R2I2_OUT_SEAL_MAP] || c->outputs[R2I2_OUT_SEAL_WIDTH] || c->outputs[R2I2_OUT_TRANSITION_TIMES];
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

/* The scene's history after stage ps->stage ran p: what the next stage is told. */
static void stage_done(r2i2_plan_stage *ps, const r2i2_stage_plan *p)
{
  const r2i2_stage *st = ps->st;
  int formed = p->run[R2I2_PHYS_SEAL] && ps->vacuum; /* the seal ran with the sheets pressed together */
  ps->heated_before |= ps->hot != NULL;
  ps->thermal_live |= ps->hot != NULL;
  ps->setting |= formed;
  ps->bonded_before |= formed;
  if (st->until == R2I2_UNTIL_SET) {
    ps->setting = 0;
    ps->thermal_live &= r2i2_plan_wants_temperatures(ps->c);
  }
  if (st->until == R2I2_UNTIL_COOLED)
    ps->thermal_live = ps->setting = 0;
}

int r2i2_plan_make(const r2i2_case *c, r2i2_plan *plan)
{
  memset(plan, 0, sizeof *plan);
  plan->stages = calloc((size_t)c->nstages, sizeof *plan->stages);
  R2I2_CHECK(plan->stages, R2I2_MEMORY, "cannot allocate the plan");
  plan->nstages = c->nstages;
  const r2i2_physics_entry *table = r2i2_physics_table();
  r2i2_plan_stage ps = {.c = c, .thermal_live = !isnan(c->initial_temperature)};
  for (int s = 0; s < c->nstages; ++s) {
    r2i2_stage_plan *p = &plan->stages[s];
    ps.stage = s;
    ps.st = &c->stages[s];
    ps.hot = driven_heater(c, ps.st);
    ps.inflated = ps.st->pressure > 0;
    ps.vacuum = ps.st->pressure < 0;
    ps.seal_matters = r2i2_plan_wants_seals(c) || later_inflation_uses_formed_seal(c, s) ||
                      ps.st->until == R2I2_UNTIL_SET || ps.st->until == R2I2_UNTIL_RELEASED;
    ps.run = p->run;
    for (int k = 0; k < R2I2_PHYS_COUNT; ++k) {
      int rc = table[k].ops->plan(&ps, p->why[k], sizeof p->why[k]);
      if (rc < 0) {
        r2i2_plan_free(plan);
        R2I2_CALL(rc);
      }
      p->run[k] = rc > 0;
      plan->used[k] |= p->run[k];
    }
    stage_done(&ps, p);
  }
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
  for (int s = 0; s < plan->nstages; ++s)
    for (int k = 0; k < R2I2_PHYS_COUNT; ++k) {
      r2i2_stage_plan *p = &plan->stages[s];
      if (p->run[k])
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
      fprintf(out, "    %-14s %-4s %s\n", table[k].name, plan->stages[s].run[k] ? "run" : "skip",
              plan->stages[s].why[k]);
  }
}
