/* r2i2 — the one conforming planar triangle mesh that carries every physics.
 *
 * Built with the gmsh C API from a layout: every region boundary (outline, perimeter
 * band, heaters, seals, pads) and every electrode segment is embedded, so each
 * triangle lies in exactly one cell of the layout's arrangement and carries region
 * tags; element size is graded from size_min at heater edges to size_max. */
#ifndef R2I2_MESH_MESH_H
#define R2I2_MESH_MESH_H

#include "core/log.h"
#include "geom/layout.h"

/* Region tag bits of a triangle (FREE is 0). */
enum {
  R2I2_REGION_FREE = 0,
  R2I2_REGION_PERIMETER = 1u << 0,   /* inside the sealed perimeter band */
  R2I2_REGION_SEAL = 1u << 1,        /* inside a pre-patterned seal */
  R2I2_REGION_HEATER_TOP = 1u << 2,  /* under a top heater */
  R2I2_REGION_HEATER_BOTTOM = 1u << 3,
  R2I2_REGION_PAD = 1u << 4          /* under an electrode pad */
};

/* A rectangle of the plane meshed at a size of its own (mesh.refine). */
typedef struct {
  double x0, y0, x1, y1;  /* corners, m (x0 < x1, y0 < y1) */
  double size;            /* element size inside, m */
} r2i2_mesh_box;

enum { R2I2_MESH_MAX_BOXES = 16 };

typedef struct {
  double size_max;      /* element size far from heaters, m */
  double size_min;      /* element size at heater and seal edges, m */
  double grading;       /* distance over which size goes from size_min to size_max, m */
  double min_angle_warn;/* warn when the smallest angle is below this, degrees */
  int optimize;         /* run gmsh's optimiser (0/1) */
  int threads;          /* gmsh threads (1 for reproducibility) */
  int algorithm;        /* gmsh Mesh.Algorithm: R2I2_MESH_FRONTAL (default) or R2I2_MESH_DELAUNAY,
                           the fallback when gmsh fails on a layout */
  int nboxes;           /* refinement boxes: inside each the size is at most its own, growing
                           to size_max over grading outside it */
  r2i2_mesh_box boxes[R2I2_MESH_MAX_BOXES];
} r2i2_mesh_opts;

enum { R2I2_MESH_DELAUNAY = 5, R2I2_MESH_FRONTAL = 6 };

/* Defaults: size_max 2 mm, size_min 0.5 mm, grading 5 mm, min_angle_warn 20, optimize 1,
 * Frontal-Delaunay. */
void r2i2_mesh_opts_default(r2i2_mesh_opts *o);

typedef struct {
  int nnodes;
  double *xy;            /* 2*nnodes, m */
  int ntri;
  int *tri;              /* 3*ntri, counter-clockwise */
  unsigned *region;      /* ntri region bit sets */
  int *heater_top;       /* ntri: index into layout heaters, or -1 */
  int *heater_bottom;    /* ntri: index, or -1 */
  int *seal;             /* ntri: index into layout seals, or -1 */
  /* Electrodes: nodes on electrode e are elec_nodes[elec_ptr[e] .. elec_ptr[e+1]-1];
   * electrodes are numbered heater by heater in layout order. */
  int nelec;
  int *elec_ptr;         /* nelec+1 */
  int *elec_nodes;
  int *elec_heater;      /* nelec: heater index */
  /* Embedded edges (mesh edges lying on a layout boundary or electrode segment). */
  int nedges;
  int *edges;            /* 2*nedges node pairs */
  double min_angle;      /* smallest triangle angle, degrees */
  double h_min, h_max;   /* shortest and longest edge, m */
} r2i2_mesh;

/* The mesh's log lines: its size and quality (origin appended, "" for a fresh mesh), and a
 * warning when its smallest angle is below o->min_angle_warn. */
void r2i2_mesh_log_summary(const r2i2_mesh *m, const r2i2_mesh_opts *o, const char *origin, r2i2_log *log);

int r2i2_mesh_generate(const r2i2_layout *L, const r2i2_mesh_opts *o, r2i2_log *log,
                       r2i2_mesh **mesh);
void r2i2_mesh_destroy(r2i2_mesh **mesh);

/* Sum of triangle areas whose region contains all bits of mask (mask 0: all). */
double r2i2_mesh_area(const r2i2_mesh *m, unsigned mask);
/* 1 if (a, b) is an edge of some triangle. */
int r2i2_mesh_has_edge(const r2i2_mesh *m, int a, int b);

/* The gmsh version string, for --version. */
const char *r2i2_mesh_gmsh_version(void);

#endif
