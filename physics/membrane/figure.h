/* r2i2 membrane — the figure of a stage's inflated shape (results/shape_<stage>.png). */
#ifndef R2I2_PHYSICS_MEMBRANE_FIGURE_H
#define R2I2_PHYSICS_MEMBRANE_FIGURE_H

#include "physics/membrane/solver.h"
#include "scene/scene.h"

/* When the case's outputs include shape or curvature: results/shape_<stage>.png, the
 * mid-surface mid (3 per node of the scene mesh) in an oblique view, coloured by its
 * Gaussian curvature K (per node, 1/m^2; the boundary nodes have none: K is not defined
 * there, curvature.h), titled with the case, the stage, its pressure, the bend angle and
 * the volume of m. Characters of the stage's name other than letters, digits, '.', '-'
 * and '_' become '_' in the file name. */
int r2i2_mem_shape_figure(r2i2_scene *scene, const r2i2_stage *stage, const r2i2_mem *m, const double *mid,
                          const double *K);

#endif
