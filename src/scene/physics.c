#include "scene/physics.h"

#include <string.h>

#include "core/error.h"
#include "physics/electrothermal/electrothermal.h"
#include "physics/membrane/membrane.h"
#include "physics/seal/seal.h"

/* The compile-time physics list. Each physics module, when it lands, provides its ops
 * table (physics/<name>/) and is named here. */
static const r2i2_physics_entry physics_table[R2I2_PHYS_COUNT] = {
    {R2I2_PHYS_ELECTROTHERMAL, "electrothermal",
     "Joule heating in the heater fabric and heat flow in the laminate", &r2i2_electrothermal_ops},
    {R2I2_PHYS_SEAL, "seal", "bond formation and the temperature-dependent cohesive seal", &r2i2_seal_ops},
    {R2I2_PHYS_MEMBRANE, "membrane", "explicit membrane inflation of the two sheets", &r2i2_membrane_ops},
};

const r2i2_physics_entry *r2i2_physics_table(void) { return physics_table; }

const r2i2_physics_entry *r2i2_physics_find(const char *name)
{
  for (int i = 0; i < R2I2_PHYS_COUNT; ++i)
    if (strcmp(physics_table[i].name, name) == 0)
      return &physics_table[i];
  r2i2_error_set(R2I2_CASE, __FILE__, __LINE__, __func__,
                 "no physics named '%s'; r2i2 knows electrothermal, seal and membrane", name);
  return NULL;
}
