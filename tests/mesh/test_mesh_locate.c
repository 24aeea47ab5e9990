/* Point location: linear fields are interpolated exactly (P1 reproduces them), every
 * node is found, points outside the outline are reported as outside, and the nearest
 * point of the mesh to an outside point is its projection on the outline (the
 * interpolation of x and y there gives the projection: 60 mm, y; x, -30 mm). */
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "mesh/locate.h"
#include "mesh_fixture.h"

int main(void)
{
  r2i2_layout L;
  fix_layout(&L);
  r2i2_mesh_opts o;
  r2i2_mesh_opts_default(&o);
  o.size_min = 1e-3;
  o.size_max = 3e-3;
  r2i2_mesh *m = NULL;
  r2i2_locator *loc = NULL;
  CHECK_OK(r2i2_mesh_generate(&L, &o, NULL, &m));
  CHECK_OK(r2i2_locator_create(m, &loc));
  if (m && loc) {
    double *f = malloc((size_t)m->nnodes * sizeof *f);
    for (int i = 0; i < m->nnodes; ++i)
      f[i] = 3.0 + 2.385 * m->xy[2 * i] - 1.25 * m->xy[2 * i + 1];
    /* deterministic scatter over the outline, 60 x 30 mm half-extents */
    unsigned seed = 12345u;
    int found = 0;
    for (int k = 0; k < 2000; ++k) {
      seed = seed * 1103515245u + 12345u;
      double x = -0.06 + 0.12 * ((seed >> 8) & 0xffff) / 65535.0;
      seed = seed * 1103515245u + 12345u;
      double y = -0.03 + 0.06 * ((seed >> 8) & 0xffff) / 65535.0;
      double v;
      if (r2i2_locator_sample(loc, f, x, y, &v) == 0) {
        ++found;
        CHECK_ABS(v, 3.0 + 2.385 * x - 1.25 * y, 1e-13); /* round-off of O(1) values */
      }
    }
    CHECK(found == 2000); /* the outline is the whole box */
    for (int i = 0; i < m->nnodes; ++i) {
      double w[3];
      CHECK(r2i2_locator_find(loc, m->xy[2 * i], m->xy[2 * i + 1], w) >= 0);
    }
    double w[3];
    CHECK(r2i2_locator_find(loc, 0.0601, 0.0, w) == -1);
    CHECK(r2i2_locator_find(loc, 0.0, -0.031, w) == -1);
    const double outside[2][4] = {{0.0601, 0.0123, 0.06, 0.0123}, {-0.0217, -0.031, -0.0217, -0.03}};
    for (int k = 0; k < 2; ++k) {
      int t = r2i2_locator_nearest(loc, outside[k][0], outside[k][1], w);
      CHECK(t >= 0);
      if (t < 0)
        continue;
      const int *v = &m->tri[3 * t];
      double px = 0, py = 0;
      for (int a = 0; a < 3; ++a) {
        px += w[a] * m->xy[2 * v[a]];
        py += w[a] * m->xy[2 * v[a] + 1];
      }
      CHECK_ABS(px, outside[k][2], 1e-12);
      CHECK_ABS(py, outside[k][3], 1e-12);
    }
    int t_in = r2i2_locator_find(loc, 0.01, 0.005, w);
    double w2[3];
    CHECK(r2i2_locator_nearest(loc, 0.01, 0.005, w2) == t_in); /* inside: the triangle under it */
    free(f);
  }
  r2i2_locator_destroy(&loc);
  r2i2_locator_destroy(&loc);
  r2i2_mesh_destroy(&m);
  fix_layout_free(&L);
  return check_result("test_mesh_locate");
}
