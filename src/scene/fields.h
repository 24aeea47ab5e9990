/* r2i2 — the names of the fields physics exchange through the scene's store
 * (scene/store.h): every field a physics publishes is here, with its location,
 * component count, unit and publisher. A physics publishes and looks fields up by these
 * names only; a new field is a line here. The names are also those the checkpoints
 * keep. */
#ifndef R2I2_SCENE_FIELDS_H
#define R2I2_SCENE_FIELDS_H

/* electrothermal. nodes, 1, K: the interface temperature between the sheets (in the
 * layered model the mean of the two inner faces, docs/electrothermal.md; in the others
 * the laminate temperature) */
#define R2I2_FIELD_TEMPERATURE "temperature"

/* seal. nodes, 1: bond degree D, 0 to 1 */
#define R2I2_FIELD_BOND_DEGREE "bond_degree"
/* seal. nodes, 1, J/m^2: fracture energy of the bond at the current temperature */
#define R2I2_FIELD_SEAL_STRENGTH "seal_strength"
/* seal. nodes, 1: 1 where the bond has set (carries the peel load), else 0 */
#define R2I2_FIELD_SEAL_SET_NODE "seal_set_node"
/* seal. cells, 1: 1 where the triangle's seal has set (the membrane fuses it), else 0 */
#define R2I2_FIELD_SEAL_SET "seal_set"

/* membrane. nodes, 3, m: displacement of the mid-surface of the two sheets */
#define R2I2_FIELD_DISPLACEMENT "displacement"
/* membrane, cohesive mode. nodes, 1: damage of the node's cohesive pair, -1 where the
 * node has none (docs/scene.md, "The coupled release") */
#define R2I2_FIELD_COHESIVE_DAMAGE "cohesive_damage"

#endif
