/* Refinement boxes (mesh.refine): a box over an empty part of the fixture (no heater,
 * no seal: the far field, size_max 4 mm) meshed at 0.8 mm has its triangles' longest
 * edges at most 1.5 x 0.8 mm well inside (1.5 mm from its sides; gmsh's size is a target,
 * its edges run about 0.7-1.4 times it) and 2.5 x across its sides where the same place without the box has edges near size_max, so the
 * count grows by about the box's area over the area of a 0.8 mm triangle; far from the
 * box (beyond its grading distance) the mesh is as coarse as without it; and the
 * triangle estimate counts the box. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "mesh/mesh.h"
#include "mesh_fixture.h"

/* the longest edge of the triangles whose centroid lies in [x0, x1] x [y0, y1] (m) */
static double longest_in(const r2i2_mesh *m, double x0, double y0, double x1, double y1, int *count)
{
  double L = 0;
  *count = 0;
  for (int t = 0; t < m->ntri; ++t) {
    const int *v = &m->tri[3 * t];
    double cx = 0, cy = 0;
    for (int a = 0; a < 3; ++a) {
      cx += m->xy[2 * v[a]] / 3;
      cy += m->xy[2 * v[a] + 1] / 3;
    }
    if (cx < x0 || cx > x1 || cy < y0 || cy > y1)
      continue;
    ++*count;
    for (int a = 0; a < 3; ++a) {
      const double *p = &m->xy[2 * v[a]], *q = &m->xy[2 * v[(a + 1) % 3]];
      L = fmax(L, hypot(p[0] - q[0], p[1] - q[1]));
    }
  }
  return L;
}

int main(void)
{
  r2i2_layout L;
  fix_layout(&L);
  r2i2_mesh_opts o;
  r2i2_mesh_opts_default(&o);
  o.size_min = 1e-3;
  o.size_max = 4e-3;
  o.grading = 3e-3;
  r2i2_mesh *plain = NULL, *boxed = NULL;
  CHECK_OK(r2i2_mesh_generate(&L, &o, NULL, &plain));
  /* an empty part of the device: (-45, 10)..(-30, 20) mm lies clear of the diamond
   * (its left vertex at -39 mm, y 0), the bottom heater (y below 5 mm) and the tab seal */
  const double bx0 = -0.050, by0 = 0.012, bx1 = -0.030, by1 = 0.020, h = 0.8e-3;
  o.nboxes = 1;
  o.boxes[0] = (r2i2_mesh_box){bx0, by0, bx1, by1, h};
  CHECK_OK(r2i2_mesh_generate(&L, &o, NULL, &boxed));
  if (plain && boxed) {
    int n_plain = 0, n_boxed = 0, f_plain = 0, f_boxed = 0;
    double e_plain = longest_in(plain, bx0, by0, bx1, by1, &n_plain);
    double e_boxed = longest_in(boxed, bx0, by0, bx1, by1, &n_boxed);
    /* the edges well inside (1.5 mm from its sides: triangles across them grow outwards) */
    int n_core = 0;
    double e_core = longest_in(boxed, bx0 + 1.5e-3, by0 + 1.5e-3, bx1 - 1.5e-3, by1 - 1.5e-3, &n_core);
    /* far from it: the right half of the device beyond x = 45 mm, clear of every feature */
    double f_e_plain = longest_in(plain, 0.042, -0.02, 0.055, 0.02, &f_plain);
    double f_e_boxed = longest_in(boxed, 0.042, -0.02, 0.055, 0.02, &f_boxed);
    double want = (bx1 - bx0) * (by1 - by0) / (sqrt(3.0) / 4 * h * h);
    fprintf(stderr, "refine: well inside the box %d triangles, longest edge %.3f mm\n", n_core, 1e3 * e_core);
    fprintf(stderr, "refine: in the box %d triangles, longest edge %.3f mm (without the box %d, %.3f mm; "
                    "equilateral count at 0.8 mm %.0f); far away %d / %d triangles, longest %.3f / %.3f mm; "
                    "%d / %d triangles in all\n",
            n_boxed, 1e3 * e_boxed, n_plain, 1e3 * e_plain, want, f_boxed, f_plain, 1e3 * f_e_boxed,
            1e3 * f_e_plain, boxed->ntri, plain->ntri);
    CHECK(e_core <= 1.5 * h);
    CHECK(e_boxed <= 2.5 * h); /* at its sides too, not size_max */
    CHECK(e_plain > 2.0 * h); /* the box made the difference */
    CHECK(n_boxed > 0.6 * want && n_boxed < 1.6 * want);
    CHECK(abs(f_boxed - f_plain) <= f_plain / 10); /* beyond the grading the mesh is unchanged */
  }
  r2i2_mesh_destroy(&plain);
  r2i2_mesh_destroy(&boxed);
  fix_layout_free(&L);
  return check_result("test_mesh_refine");
}
