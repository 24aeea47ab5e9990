/* The arm-axis bend measure (r2i2_mem_bend_axis) on synthetic mid-surfaces of a 120 x 60 mm
 * strip meshed 48 x 24 (2.5 mm columns; the mesh is mirror-symmetric in y, so every column's
 * lumped weights are symmetric and sum to the same value):
 * - a V fold of deflection phi: both arms are straight, included = 180 - phi exactly;
 * - a circular arc of radius R (inextensible, arc length = X - xm): the area-weighted slope
 *   over a band whose nodes are symmetric about their centre is the tangent there, so the
 *   included angle is 180 deg - (s_right - s_left)/R with the band-node centres at
 *   xm -+ 38.75 mm (nodes 7.5..35 mm and 85..112.5 mm), and each arm turns by 15 mm / R
 *   between its halves (node centres 13.75 and 28.75 mm from the end);
 * - a twist about the axis and a straight strip: 180, arms not turning.
 * Tolerances 1e-9 deg: every expectation is exact up to rounding. */
#include "check.h"
#include "meshes.h"
#include "physics/membrane/measures.h"

int main(void)
{
  const double L = 0.12, W = 0.06, phi = 41.3 * M_PI / 180, tau = 0.4 / L, R = 0.1;
  test_mesh rm = test_rect(L, W, 48, 24);
  double *mid = malloc((size_t)rm.nnodes * 3 * sizeof(double));
  r2i2_bend_axis b;
  for (int shape = 0; shape < 4; ++shape) {
    for (int i = 0; i < rm.nnodes; ++i) {
      double x = rm.xy[2 * i] - 0.5 * L, y = rm.xy[2 * i + 1];
      double *m = &mid[3 * i];
      if (shape == 0) { /* V: each half rotated by phi/2 about the y axis */
        double a = 0.5 * phi * (x < 0 ? -1 : 1);
        m[0] = x * cos(a), m[1] = y, m[2] = x * sin(a);
      } else if (shape == 1) { /* arc of radius R about a line parallel to y */
        m[0] = R * sin(x / R), m[1] = y, m[2] = R * (1 - cos(x / R));
      } else if (shape == 2) { /* twist about the x axis */
        double a = tau * x;
        m[0] = x, m[1] = y * cos(a), m[2] = y * sin(a);
      } else {
        m[0] = x + 0.0123, m[1] = y, m[2] = 0.002;
      }
    }
    CHECK(r2i2_mem_bend_axis(rm.nnodes, rm.xy, rm.ntri, rm.tri, mid, &b) == 0);
    fprintf(stderr, "shape %d: included %.12f deg, deflection %.12f deg, arm turn %.12f %.12f deg\n", shape, b.included,
            b.deflection, b.arm_turn[0], b.arm_turn[1]);
    double included = 180, turn = 0;
    if (shape == 0)
      included = 180 - phi * 180 / M_PI;
    else if (shape == 1) {
      included = 180 - 0.0775 / R * 180 / M_PI;
      turn = 0.015 / R * 180 / M_PI;
    }
    CHECK_ABS(b.included, included, 1e-9);
    CHECK_ABS(b.deflection, 180 - included, 1e-9);
    CHECK_ABS(b.arm_turn[0], turn, 1e-9);
    CHECK_ABS(b.arm_turn[1], turn, 1e-9);
  }
  /* a mesh without area in the bands is refused */
  CHECK(r2i2_mem_bend_axis(rm.nnodes, rm.xy, 0, rm.tri, mid, &b) == R2I2_MEM_NOT_MEASURABLE);
  free(mid);
  test_mesh_free(&rm);
  return check_result("test_membrane_measures_axis");
}
