/* r2i2 — effective seal width across heater traces, three measures of it:
 *
 *   bonded  the band where the P1-interpolated bond degree is >= 0.5;
 *   set     the band where the P1-interpolated set flag is >= 0.5;
 *   fused   the triangles the membrane seals from the seal physics: the cell field
 *           seal_set (1 where all three nodes are set), the field the membrane reads.
 *
 * A node field that is 1 on a triangle's nodes and 0 beyond crosses 0.5 half way across
 * the next triangle out, so bonded and set reach about half an element past the
 * triangles whose three nodes qualify on each side; fused is the seal the membrane
 * carries, to the triangle. Stations along each heater's centreline give the width
 * across the trace (along its normal) of all three; fused also has the width that
 * closes its area: the fused area along the centreline over the centreline's length. */
#ifndef R2I2_PHYSICS_SEAL_WIDTH_H
#define R2I2_PHYSICS_SEAL_WIDTH_H

#include "case/case.h"
#include "mesh/locate.h"
#include "mesh/mesh.h"
#include "scene/checkpoint.h"
#include "scene/scene.h"

/* Width profile across one centreline: at stations `spacing` apart along each segment,
 * keeping `margin` clear of its vertices (corners change the field), the length of the
 * region inside the seal that contains the centreline point, found by marching along
 * the normal in steps of `step` to `reach` each side. On nodes (where R2I2_ON_NODES)
 * the seal is where the interpolated field is >= 0.5 and its edge is the crossing,
 * interpolated linearly; on cells (R2I2_ON_CELLS) it is the triangles whose value is
 * > 0.5 and its edge the boundary of those, bisected to 1e-6 of a step. Writes at most
 * max_st stations: arc length s[k] (m from the first vertex) and width w[k] (m). */
int r2i2_seal_width_profile(const r2i2_locator *loc, const double *field, r2i2_location where,
                            const r2i2_polyline *centre, int closed, double spacing, double margin, double step,
                            double reach, int max_st, double *s, double *w, int *nst);

/* The area of the triangles where cell > 0.5 that belong to each heater's seal (m^2,
 * area[h] for every heater; 0 for a heater without a centreline): those whose centroid
 * is nearer to heater h's centreline than to any other's, within the stations' reach of
 * it (3 trace widths), and, for an open centreline, not beyond either end (the seal
 * round a trace's end is not along its length). Divided by the centreline's length
 * (r2i2_seal_width_length) it is the fused width. */
void r2i2_seal_width_fused_area(const r2i2_mesh *m, const double *cell, const r2i2_layout *L, double *area);
/* Length of a heater's centreline (m), the closing segment included when it is closed. */
double r2i2_seal_width_length(const r2i2_heater *H);

typedef struct r2i2_seal_width r2i2_seal_width;

int r2i2_seal_width_create(const r2i2_case *c, const r2i2_mesh *m, r2i2_seal_width **w);
void r2i2_seal_width_destroy(r2i2_seal_width **w);
/* Measure every heater at the end of a stage and record the three measures in the
 * summary under seal_width.HEATER.STAGE.{bonded,set,fused}.{mean,min,max,nominal,
 * stations} (fused also .area), and what they mean under seal_width.meaning. degree
 * and set_node are node fields, seal_set the cell field. For bonded and set, mean is
 * the stations' mean; for fused, the fused area over the centreline length. The
 * profiles of the stage with the widest set seal of the run are kept for the CSV and
 * plot. */
int r2i2_seal_width_measure(r2i2_seal_width *w, r2i2_scene *scene, const char *stage, const double *degree,
                            const double *set_node, const double *seal_set);
/* The kept profiles of each heater: seal_width_HEATER.csv (arc length, bonded, set,
 * fused) and .png. */
int r2i2_seal_width_write(r2i2_seal_width *w, r2i2_scene *scene);
/* Checkpoints: the profiles measured so far (what write() reports). */
int r2i2_seal_width_save(const r2i2_seal_width *w, r2i2_ckpt_out *o);
int r2i2_seal_width_load(r2i2_seal_width *w, r2i2_ckpt_in *in);

#endif
