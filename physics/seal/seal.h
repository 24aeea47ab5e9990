/* r2i2 — the seal physics: the bond state of every interface point, formed, set and
 * released by the bond law (law/bond.h) at the temperature the electrothermal
 * publishes; the seal_set field the membrane reads. Theory: docs/seal.md. */
#ifndef R2I2_PHYSICS_SEAL_H
#define R2I2_PHYSICS_SEAL_H

#include "case/case.h"
#include "law/bond.h"
#include "scene/physics.h"

extern const r2i2_physics_ops r2i2_seal_ops;
/* Its plan op (plan.c): bonds form, set, release or carry the load. */
int r2i2_seal_plan(const r2i2_plan_stage *ps, char *why, size_t n);

#endif
