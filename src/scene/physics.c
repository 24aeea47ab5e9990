#include "scene/physics.h"

#include <string.h>

#include "core/error.h"

/* Each physics' ops table, defined in its folder physics/<name>/. */
#define PHYSICS_OPS(id, name, summary, ops) extern const r2i2_physics_ops ops;
R2I2_PHYSICS_LIST(PHYSICS_OPS)

#define PHYSICS_ENTRY(id, name, summary, ops) {R2I2_PHYS_##id, name, summary, &ops},
static const r2i2_physics_entry physics_table[R2I2_PHYS_COUNT] = {R2I2_PHYSICS_LIST(PHYSICS_ENTRY)};

const r2i2_physics_entry *r2i2_physics_table(void) { return physics_table; }

const r2i2_physics_entry *r2i2_physics_find(const char *name)
{
  for (int i = 0; i < R2I2_PHYS_COUNT; ++i)
    if (strcmp(physics_table[i].name, name) == 0)
      return &physics_table[i];
  char known[256] = "";
  size_t len = 0;
  for (int i = 0; i < R2I2_PHYS_COUNT && len < sizeof known; ++i) {
    const char *sep = i == 0 ? "" : i + 1 < R2I2_PHYS_COUNT ? ", " : " and ";
    len += (size_t)snprintf(known + len, sizeof known - len, "%s%s", sep, physics_table[i].name);
  }
  r2i2_error_set(R2I2_CASE, __FILE__, __LINE__, __func__, "no physics named '%s'; r2i2 knows %s", name, known);
  return NULL;
}
