/* r2i2 — effective seal width across heater traces: stations along each heater's
 * centreline, the width of the set region measured along the trace normal. */
#ifndef R2I2_PHYSICS_SEAL_WIDTH_H
#define R2I2_PHYSICS_SEAL_WIDTH_H

#include "case/case.h"
#include "mesh/locate.h"
#include "mesh/mesh.h"
#include "scene/checkpoint.h"
#include "scene/scene.h"

/* Width profile across one centreline: at stations `spacing` apart along each segment,
 * keeping `margin` clear of its vertices (corners change the field), the length of the
 * region where the interpolated node field is >= 0.5 that contains the centreline
 * point, found by marching along the normal in steps of `step` to `reach` each side
 * and interpolating the crossing linearly. Writes at most max_st stations: arc length
 * s[k] (m from the first vertex) and width w[k] (m). */
int r2i2_seal_width_profile(const r2i2_locator *loc, const double *field, const r2i2_polyline *centre,
                            int closed, double spacing, double margin, double step, double reach, int max_st,
                            double *s, double *w, int *nst);

typedef struct r2i2_seal_width r2i2_seal_width;

int r2i2_seal_width_create(const r2i2_case *c, const r2i2_mesh *m, r2i2_seal_width **w);
void r2i2_seal_width_destroy(r2i2_seal_width **w);
/* Measure every heater on a node field (>= 0.5 inside the seal) and record mean, min,
 * max in the summary under seal_width.HEATER.STAGE.WHAT ("bonded" or "set"). The
 * profile of the widest "set" measure of the run is kept for the CSV and plot. */
int r2i2_seal_width_measure(r2i2_seal_width *w, r2i2_scene *scene, const char *stage, const char *what,
                            const double *field);
/* The widest set profile of each heater: seal_width_HEATER.csv and .png. */
int r2i2_seal_width_write(r2i2_seal_width *w, r2i2_scene *scene);
/* Checkpoints: the profiles measured so far (what write() reports). */
int r2i2_seal_width_save(const r2i2_seal_width *w, r2i2_ckpt_out *o);
int r2i2_seal_width_load(r2i2_seal_width *w, r2i2_ckpt_in *in);

#endif
