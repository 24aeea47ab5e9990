/* r2i2 — finding the triangle under a point of the plane, for sampling node fields
 * along lines (seal width across a trace, probes). A uniform grid of buckets over the
 * mesh's bounding box, each listing the triangles whose box overlaps it. */
#ifndef R2I2_MESH_LOCATE_H
#define R2I2_MESH_LOCATE_H

#include "mesh/mesh.h"

typedef struct r2i2_locator r2i2_locator;

int r2i2_locator_create(const r2i2_mesh *m, r2i2_locator **loc);
void r2i2_locator_destroy(r2i2_locator **loc);
/* Triangle containing (x, y) (boundary included, tolerance 1e-12 relative), with its
 * barycentric coordinates; -1 when the point is outside the mesh. */
int r2i2_locator_find(const r2i2_locator *loc, double x, double y, double bary[3]);
/* The triangle nearest to (x, y) and the barycentric coordinates of its point nearest to
 * it (the triangle under it when there is one): for points just outside a polygonal
 * boundary, such as a curved outline meshed at another resolution. -1 for an empty mesh. */
int r2i2_locator_nearest(const r2i2_locator *loc, double x, double y, double bary[3]);
/* Linear interpolation of a node field at (x, y); returns 0, or -1 outside the mesh. */
int r2i2_locator_sample(const r2i2_locator *loc, const double *node_field, double x, double y,
                        double *value);

#endif
