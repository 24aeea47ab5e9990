/* r2i2 membrane — the figure of a stage's inflated shape (see figure.h). */
#include "physics/membrane/figure.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "core/error.h"
#include "physics/membrane/curvature.h"
#include "physics/membrane/measures.h"
#include "plot/surface.h"

/* shape_<stage>.png with the stage's name made safe for a file name. */
static void figure_name(char *buf, size_t n, const char *stage)
{
  int len = snprintf(buf, n, "shape_%s.png", stage);
  for (int i = 6; i < len - 4 && (size_t)i < n; ++i)
    if (!isalnum((unsigned char)buf[i]) && buf[i] != '.' && buf[i] != '-' && buf[i] != '_')
      buf[i] = '_';
}

/* The second line: bend angle and volume. */
static int figure_subtitle(const r2i2_mesh *mesh, const r2i2_mem *m, const double *mid, char *buf, size_t n)
{
  r2i2_mem_energy e;
  r2i2_mem_energy_get(m, &e);
  r2i2_bend_measure bm;
  int rc = r2i2_mem_bend_measure(mesh->nnodes, mesh->xy, mid, &bm);
  R2I2_CALL(rc < 0 ? rc : 0);
  if (rc == 0)
    snprintf(buf, n,
             "bend angle %.2f\xc2\xb0 included (%.2f\xc2\xb0 deflection), twist %+.2f\xc2\xb0, volume %.4g cm\xc2\xb3",
             bm.included, bm.deflection, bm.twist_signed, 1e6 * e.volume);
  else
    snprintf(buf, n, "bend angle not measurable (an arm without centreline nodes), volume %.4g cm\xc2\xb3",
             1e6 * e.volume);
  return 0;
}

int r2i2_mem_shape_figure(r2i2_scene *scene, const r2i2_stage *stage, const r2i2_mem *m, const double *mid,
                          const double *K)
{
  const r2i2_case *c = r2i2_scene_case(scene);
  if (!c->outputs[R2I2_OUT_SHAPE] && !c->outputs[R2I2_OUT_CURVATURE])
    return 0;
  const r2i2_mesh *mesh = r2i2_scene_mesh(scene);
  size_t nn = (size_t)mesh->nnodes;
  double *k = malloc(nn * sizeof *k);
  unsigned char *bnd = malloc(nn);
  int rc = 0;
  R2I2_CHECK_GOTO(rc, done, k && bnd, R2I2_MEMORY, "cannot allocate the shape figure of %zu nodes", nn);
  R2I2_CALL_GOTO(rc, done, r2i2_mem_boundary_nodes(mesh->nnodes, mesh->ntri, mesh->tri, bnd));
  for (size_t i = 0; i < nn; ++i)
    k[i] = bnd[i] ? NAN : K[i];
  char title[300], sub[300], name[128], path[1200];
  snprintf(title, sizeof title, "%s: stage '%s' at %.4g kPa", c->name, stage->name, 1e-3 * stage->pressure);
  R2I2_CALL_GOTO(rc, done, figure_subtitle(mesh, m, mid, sub, sizeof sub));
  figure_name(name, sizeof name, stage->name);
  /* the seams fold the mid-surface: |K| there is the discrete fold's (docs/membrane.md,
   * "Measures"), so the colour range leaves the 5 % largest |K| out */
  r2i2_surface_opts o = {
      .title = title, .subtitle = sub, .value_name = "Gaussian curvature K", .value_unit = "1/m\xc2\xb2", .clip = 0.05};
  R2I2_CALL_GOTO(rc, done,
                 r2i2_plot_surface(r2i2_scene_path(scene, name, path, sizeof path), &o, mesh->nnodes, mid, mesh->ntri,
                                   mesh->tri, k));
  r2i2_log_info(r2i2_scene_log(scene), "membrane: stage '%s': the shape in %s", stage->name, name);
done:
  free(k);
  free(bnd);
  return rc;
}
