/* Which stages run the seal, and why (the ops' plan; scene/plan.h). */
#include <stdio.h>

#include "physics/seal/seal.h"
#include "scene/plan.h"

int r2i2_seal_plan(const r2i2_plan_stage *ps, char *why, size_t n)
{
  int et = ps->run[R2I2_PHYS_ELECTROTHERMAL]; /* the temperature changes in this stage */
  int cohesive = ps->c->solver.seal.mode == R2I2_SEALMODE_COHESIVE;
  if (et && ps->vacuum && ps->seal_matters) {
    snprintf(why, n, "the vacuum presses the sheets together while they are hot: bonds form");
    return 1;
  }
  if (et && ps->inflated && ps->bonded_before && ps->hot) {
    snprintf(why, n, "a formed seal is reheated while inflated: it may release");
    return 1;
  }
  if (et && ps->setting && ps->seal_matters) {
    snprintf(why, n, "formed bonds gain strength as the resin cools");
    return 1;
  }
  if (ps->inflated && ps->bonded_before && cohesive) {
    snprintf(why, n, "cohesive seals carry the inflation load and may open");
    return 1;
  }
  if (!et)
    snprintf(why, n, "%s",
             ps->bonded_before ? "no thermal change: the set seals enter the membrane as fused regions"
                               : "no thermal change in this stage: seals stay as they are");
  else if (!ps->seal_matters)
    snprintf(why, n, "no output or later stage depends on formed seals");
  else
    snprintf(why, n, "the sheets are not pressed together and no seal was formed");
  return 0;
}
