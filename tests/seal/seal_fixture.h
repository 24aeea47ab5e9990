/* r2i2 tests — seal parameters from the bundled bond card (tpu-bond), with a peel load. */
#ifndef R2I2_TESTS_SEAL_FIXTURE_H
#define R2I2_TESTS_SEAL_FIXTURE_H

#include <string.h>

#include "case/material.h"
#include "law/bond.h"

static inline int seal_fixture(r2i2_bond_params *p, double load)
{
  r2i2_material m;
  int rc = r2i2_material_load(R2I2_SOURCE_DIR, "tpu-bond", R2I2_CARD_BOND, NULL, "materials.bond", &m);
  if (rc < 0)
    return rc;
  memset(p, 0, sizeof *p);
  p->flow_onset = r2i2_material_value(&m, R2I2_BOND_FLOW_ONSET);
  p->full_melt = r2i2_material_value(&m, R2I2_BOND_FULL_MELT);
  p->activation_energy = r2i2_material_value(&m, R2I2_BOND_ACTIVATION_ENERGY);
  p->healing_time = r2i2_material_value(&m, R2I2_BOND_HEALING_TIME);
  p->strength = r2i2_material_value(&m, R2I2_BOND_COHESIVE_STRENGTH);
  p->energy_ratio = r2i2_material_value(&m, R2I2_BOND_FRACTURE_ENERGY_RATIO);
  const r2i2_property *peel = r2i2_material_prop(&m, R2I2_BOND_PEEL_TABLE);
  p->npeel = peel->ntable;
  for (int i = 0; i < p->npeel; ++i) {
    p->peel_T[i] = peel->x[i];
    p->peel_F[i] = peel->y[i];
  }
  p->load = load;
  return 0;
}

#endif
