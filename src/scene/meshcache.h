/* r2i2 — a mesh's byte form (the meshing child's reply, the mesh cache's files) and the
 * mesh cache: meshes kept in a folder under the exact inputs that made them (the layout,
 * the mesh options, gmsh's version and the r2i2 executable), so that runs of one layout
 * (a study's points, which change a drive or a solver setting) mesh it once. */
#ifndef R2I2_SCENE_MESHCACHE_H
#define R2I2_SCENE_MESHCACHE_H

#include "core/log.h"
#include "geom/layout.h"
#include "mesh/mesh.h"
#include "scene/checkpoint.h"

int r2i2_mesh_bytes_put(r2i2_ckpt_out *o, const r2i2_mesh *m);
/* The mesh from its byte form; a header or an index out of range is refused naming
 * in->file. */
int r2i2_mesh_bytes_get(r2i2_ckpt_in *in, r2i2_mesh **out);

/* The mesh of (L, o) from the cache folder dir into *out (NULL: not there, or a file that
 * does not hold exactly these inputs: the caller meshes). Never an error: a damaged or
 * foreign cache file is a miss. */
void r2i2_mesh_cache_find(const char *dir, const r2i2_layout *L, const r2i2_mesh_opts *o, r2i2_mesh **out,
                          char *file, size_t nfile);
/* Keep m as the mesh of (L, o) in dir (created when missing; written to a temporary file
 * and renamed, so that processes meshing at once never see half a file). */
int r2i2_mesh_cache_store(const char *dir, const r2i2_layout *L, const r2i2_mesh_opts *o, const r2i2_mesh *m);

#endif
