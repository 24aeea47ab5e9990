/* Seal width across a trace: on a strip heater, a tent field f = 1 - |y| / a (y across
 * the trace) crosses 0.5 at |y| = a / 2, where f is linear, so P1 interpolation is exact
 * there and every station must measure a (to round-off, 1e-9 m with the marching
 * interpolation); stations keep clear of the ends. */
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "strip_layout.h"
#include "geom/geom.h"
#include "mesh/locate.h"
#include "physics/seal/width.h"

int main(void)
{
  r2i2_layout L;
  strip_layout(&L);
  r2i2_mesh_opts o;
  r2i2_mesh_opts_default(&o);
  o.size_min = 0.25e-3;
  o.size_max = 3e-3;
  r2i2_mesh *m = NULL;
  r2i2_locator *loc = NULL;
  CHECK_OK(r2i2_mesh_generate(&L, &o, NULL, &m));
  CHECK_OK(r2i2_locator_create(m, &loc));
  if (m && loc) {
    const double a = 2.4e-3;
    double *f = malloc((size_t)m->nnodes * sizeof *f);
    for (int i = 0; i < m->nnodes; ++i)
      f[i] = fmax(0.0, 1.0 - fabs(m->xy[2 * i + 1]) / a);
    r2i2_polyline c = {2, (r2i2_point[]){{-0.015, 0}, {0.015, 0}}};
    double s[256], w[256];
    int n = 0;
    CHECK_OK(r2i2_seal_width_profile(loc, f, R2I2_ON_NODES, &c, 0, 1e-3, 4e-3, 0.25 * m->h_min, 8e-3, 256, s, w, &n));
    CHECK(n == 23); /* (30 - 2 x 4) mm usable, 1 mm apart: 23 stations */
    for (int k = 0; k < n; ++k) {
      CHECK_ABS(w[k], a, 1e-9);
      CHECK(s[k] >= 4e-3 - 1e-12 && s[k] <= 26e-3 + 1e-12);
    }
    /* a zero field: zero width */
    for (int i = 0; i < m->nnodes; ++i)
      f[i] = 0;
    CHECK_OK(r2i2_seal_width_profile(loc, f, R2I2_ON_NODES, &c, 0, 1e-3, 4e-3, 0.25 * m->h_min, 8e-3, 256, s, w, &n));
    CHECK(n == 23 && w[0] == 0.0);
    free(f);
  }
  r2i2_locator_destroy(&loc);
  r2i2_mesh_destroy(&m);
  r2i2_layout_free(&L);
  return check_result("test_seal_width");
}
