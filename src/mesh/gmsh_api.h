/* r2i2 — private to src/mesh: the gmsh C API seen through r2i2's error conventions.
 *
 * Every function returns 0 or a negative code; a gmsh failure (non-zero ierr) becomes
 * R2I2_LIBRARY with the call's name and gmsh's last error text. Arrays come back in
 * malloc'd memory owned by the caller (free them with free), never gmsh memory. */
#ifndef R2I2_MESH_GMSH_API_H
#define R2I2_MESH_GMSH_API_H

#include <stddef.h>

/* Start gmsh for one meshing job; terminal 1 lets gmsh print its own messages. */
int r2i2_gmsh_initialize(int terminal);
int r2i2_gmsh_finalize(void);
int r2i2_gmsh_set_number(const char *name, double value);

/* Built-in ("geo") geometry: points, straight lines, curve loops of signed line tags
 * in order (not reoriented), plane surfaces from an outer loop and hole loops. */
int r2i2_gmsh_add_point(double x, double y, int *tag);
int r2i2_gmsh_add_line(int start, int end, int *tag);
int r2i2_gmsh_add_curve_loop(const int *curves, int n, int *tag);
int r2i2_gmsh_add_plane_surface(const int *loops, int n, int *tag);
int r2i2_gmsh_synchronize(void);
/* Embed lines in a surface (after synchronize): the mesh conforms to them. */
int r2i2_gmsh_embed_lines(const int *lines, int n, int surface);
/* Model entities of one dimension: *tags (malloc'd) holds *n tags. */
int r2i2_gmsh_entities(int dim, int **tags, int *n);
/* End points (x, y) of a curve. */
int r2i2_gmsh_curve_ends(int curve, double a[2], double b[2]);

/* Mesh size fields. */
int r2i2_gmsh_field_add(const char *type, int *tag);
int r2i2_gmsh_field_set_number(int field, const char *option, double value);
int r2i2_gmsh_field_set_numbers(int field, const char *option, const double *values, int n);
int r2i2_gmsh_field_background(int field);

int r2i2_gmsh_generate(int dim);
int r2i2_gmsh_optimize(const char *method, int niter);

/* All mesh nodes: *tags (n) and *xy (2n), malloc'd. */
int r2i2_gmsh_nodes(size_t **tags, double **xy, size_t *n);
/* Elements of one type (1: 2-node line, 2: 3-node triangle) on entity tag of the
 * element's dimension: *nodes (malloc'd) holds nodes_per_element * *nelem tags. */
int r2i2_gmsh_elements(int type, int tag, size_t **nodes, size_t *nelem);

/* Version of the gmsh API r2i2 was compiled against. */
const char *r2i2_gmsh_api_version(void);

#endif
