/* r2i2 — the named fields through which physics exchange data ("temperature" on
 * nodes, "bond_degree" on nodes, "displacement" on nodes with 3 components, ...; the
 * names, with location, components and publisher, are in scene/fields.h).
 * The store owns the arrays; a physics publishes a field once and updates it in
 * place; readers look it up by name and check its location and size. */
#ifndef R2I2_SCENE_STORE_H
#define R2I2_SCENE_STORE_H

typedef enum { R2I2_ON_NODES, R2I2_ON_CELLS } r2i2_location;

typedef struct r2i2_store r2i2_store;

int r2i2_store_create(int nnodes, int ncells, r2i2_store **s);
void r2i2_store_destroy(r2i2_store **s);
/* Create (zeroed) or return the existing field; a second publish with another
 * location or component count is an R2I2_INTERNAL error naming both. */
int r2i2_store_publish(r2i2_store *s, const char *name, r2i2_location loc, int ncomp, double **data);
/* NULL if no physics published it. */
double *r2i2_store_get(const r2i2_store *s, const char *name, r2i2_location loc, int ncomp);
int r2i2_store_count(const r2i2_store *s);
const char *r2i2_store_name(const r2i2_store *s, int i);
/* Field i's location, component count and data (for checkpoints); data NULL if no i. */
double *r2i2_store_field(const r2i2_store *s, int i, r2i2_location *loc, int *ncomp, int *nvalues);

#endif
