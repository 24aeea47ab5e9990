/* Bend and twist measures on synthetic mid-surfaces of a 120 x 60 mm strip: a V fold of
 * deflection phi about the mid line gives included = 180 - phi exactly and no twist; a
 * uniform twist rate tau about the axis gives included = 180 and a twist equal to the
 * rotation between the two arm centres, tau (0.82 - 0.18) L, to the 1 % a best-fit plane
 * through a helicoid patch allows, with the sign of tau (right-handed about +x for tau > 0,
 * and its mirror image y -> -y the opposite); a straight strip gives 180 and 0. */
#include "check.h"
#include "meshes.h"
#include "physics/membrane/measures.h"

int main(void)
{
  const double L = 0.12, W = 0.06, phi = 41.3 * M_PI / 180, tau = 0.4 / L;
  test_mesh rm = test_rect(L, W, 48, 24);
  double *mid = malloc((size_t)rm.nnodes * 3 * sizeof(double));
  r2i2_bend_measure b;
  for (int shape = 0; shape < 4; ++shape) {
    for (int i = 0; i < rm.nnodes; ++i) {
      double x = rm.xy[2 * i] - 0.5 * L, y = rm.xy[2 * i + 1];
      if (shape == 0) { /* V: each half rotated by phi/2 about the y axis, ends lifted */
        double a = 0.5 * phi * (x < 0 ? -1 : 1);
        mid[3 * i] = x * cos(a);
        mid[3 * i + 1] = y;
        mid[3 * i + 2] = x * sin(a);
      } else if (shape == 1 || shape == 3) { /* twist about the x axis; 3: the mirror image */
        double a = (shape == 1 ? tau : -tau) * x;
        mid[3 * i] = x;
        mid[3 * i + 1] = y * cos(a);
        mid[3 * i + 2] = y * sin(a);
      } else {
        mid[3 * i] = x + 0.0123;
        mid[3 * i + 1] = y;
        mid[3 * i + 2] = 0.002;
      }
    }
    CHECK(r2i2_mem_bend_measure(rm.nnodes, rm.xy, mid, &b) == 0);
    fprintf(stderr, "shape %d: included %.9f deg, deflection %.9f deg, twist %.6f deg (signed %.6f) (%d, %d nodes)\n",
            shape, b.included, b.deflection, b.twist, b.twist_signed, b.nleft, b.nright);
    CHECK(b.nleft > 10 && b.nright > 10);
    if (shape == 0) {
      CHECK_ABS(b.included, 180 - phi * 180 / M_PI, 1e-9);
      CHECK_ABS(b.deflection, phi * 180 / M_PI, 1e-9);
      CHECK_ABS(b.twist, 0, 1e-9);
    } else if (shape == 1) {
      CHECK_ABS(b.included, 180, 1e-9);
      CHECK_REL(b.twist, tau * 0.64 * L * 180 / M_PI, 0.01);
      CHECK(b.twist_signed == b.twist);
    } else if (shape == 3) {
      CHECK_ABS(b.included, 180, 1e-9);
      CHECK_REL(b.twist_signed, -tau * 0.64 * L * 180 / M_PI, 0.01);
    } else {
      CHECK_ABS(b.included, 180, 1e-9);
      CHECK_ABS(b.twist, 0, 1e-9);
    }
  }
  free(mid);
  test_mesh_free(&rm);
  return check_result("test_membrane_measures");
}
