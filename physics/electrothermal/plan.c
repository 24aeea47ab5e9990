/* Which stages run the electrothermal, and why (the ops' plan; scene/plan.h). */
#include <stdio.h>

#include "physics/electrothermal/electrothermal.h"
#include "scene/plan.h"

int r2i2_et_plan(const r2i2_plan_stage *ps, char *why, size_t n)
{
  const r2i2_case *c = ps->c;
  r2i2_until until = ps->st->until;
  if (ps->hot) {
    snprintf(why, n, "heater '%s' is driven", ps->hot);
    return 1;
  }
  int setting = ps->setting && ps->seal_matters;
  if (ps->thermal_live && (setting || r2i2_plan_wants_temperatures(c) || until == R2I2_UNTIL_COOLED)) {
    snprintf(why, n, "the laminate cools after heating%s",
             setting ? " and the seals set as it cools" : " and the case wants temperatures");
    return 1;
  }
  if (until == R2I2_UNTIL_COOLED || until == R2I2_UNTIL_HOT) {
    snprintf(why, n, "the stage ends on a temperature event");
    return 1;
  }
  if (until == R2I2_UNTIL_STEADY) {
    snprintf(why, n, "the stage asks for the thermal steady state");
    return 1;
  }
  snprintf(why, n, "%s",
           ps->heated_before ? "no heater driven and nothing asks for temperatures"
                             : "no heater driven and nothing heated before");
  return 0;
}
