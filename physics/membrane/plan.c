/* Which stages run the membrane, and why (the ops' plan; scene/plan.h). */
#include <stdio.h>

#include "physics/membrane/membrane.h"
#include "scene/plan.h"

/* The outputs measured on the inflated shape. */
static int wants_shape(const r2i2_case *c)
{
  const int *o = c->outputs;
  return o[R2I2_OUT_SHAPE] || o[R2I2_OUT_BEND_ANGLE] || o[R2I2_OUT_TWIST_ANGLE] || o[R2I2_OUT_VOLUME] ||
         o[R2I2_OUT_CURVATURE] || o[R2I2_OUT_STRESS] || o[R2I2_OUT_TRANSITION_TIMES];
}

int r2i2_membrane_plan(const r2i2_plan_stage *ps, char *why, size_t n)
{
  const r2i2_case *c = ps->c;
  int sl = ps->run[R2I2_PHYS_SEAL]; /* the seal state changes in this stage */
  int cohesive = c->solver.seal.mode == R2I2_SEALMODE_COHESIVE;
  int converged = ps->st->until == R2I2_UNTIL_CONVERGED;
  if (ps->inflated && sl && ps->hot && !cohesive && !converged) {
    /* a fused seal reheated while inflated: the seal's peel-load rule releases it point
     * by point; each partial release would restart the membrane from flat, and the
     * shape is not needed for the rule. The released shape is relaxed by the next
     * inflation stage that runs the membrane. */
    snprintf(why, n, "%s",
             "fused seals reheated while inflated release by the peel load 2 p R, which needs no shape; a later "
             "inflation stage relaxes the released shape (solver.seal.mode cohesive couples them)");
    return 0;
  }
  if (ps->inflated && (wants_shape(c) || converged || (sl && cohesive))) {
    snprintf(why, n, "the stage inflates to %.6g Pa%s", ps->st->pressure,
             sl && cohesive ? " and cohesive seals open under the inflated shape" : "");
    return 1;
  }
  if (ps->vacuum && c->outputs[R2I2_OUT_SHAPE]) {
    snprintf(why, n, "the case wants the shape under vacuum");
    return 1;
  }
  if (ps->inflated)
    snprintf(why, n, "%s",
             sl ? "inflated, but fused seals take the peel load 2 p R without the shape"
                : "inflated, but nothing asks for the shape");
  else
    snprintf(why, n, "%s",
             ps->vacuum ? "under vacuum the sheets lie flat against each other"
                        : "no pressure applied: the sheets stay flat");
  return 0;
}
