/* r2i2 membrane — the "membrane" physics: explicit inflation of the two sheets, with
 * fused seals, follower pressure, hinge bending and dynamic relaxation to rest.
 *
 * Reads: the stage's pressure and prescribed heater seals, and the cell field
 * "seal_set" (1 component, > 0.5 = set) when the seal physics published it.
 * Publishes: node field "displacement" (3 components, the mid-surface: the mean of the
 * top and bottom sheet node positions minus the reference position).
 * Theory, parameters and verification: docs/membrane.md. */
#ifndef R2I2_PHYSICS_MEMBRANE_MEMBRANE_H
#define R2I2_PHYSICS_MEMBRANE_MEMBRANE_H

#include "scene/physics.h"

extern const r2i2_physics_ops r2i2_membrane_ops;
/* Its plan op (plan.c): the stage inflates and something asks for the shape. */
int r2i2_membrane_plan(const r2i2_plan_stage *ps, char *why, size_t n);

#endif
