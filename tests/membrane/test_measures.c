/* Bend and twist measures on synthetic mid-surfaces of a 120 x 60 mm strip: a V fold of
 * deflection phi about the mid line gives included = 180 - phi exactly and no twist; a
 * uniform twist rate tau about the axis gives included = 180 and a twist equal to the
 * rotation between the two arm centres, tau (0.82 - 0.18) L, to the 1 % a best-fit plane
 * through a helicoid patch allows, with the sign of tau (right-handed about +x for tau > 0,
 * and its mirror image y -> -y the opposite); a straight strip gives 180 and 0. The twist
 * is the rotation about the axis only: an in-plane turn of the arms is not counted (below). */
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
  /* Graded node density (the nodes crowd towards y = +W/2 and x = 0 as a mesh refined at a
   * heater does) on a flat sheet, a sheet sheared in its plane, x -> x + g y, and a sheet
   * bent in its plane (each half turned by +-psi about z): the arms' transverse directions
   * turn only in the plane, so the twist about the axis is 0 (to rounding, 1e-9 deg). The
   * transverse direction is a least-squares slope d(mid)/dY, exact for these affine arms
   * whatever the node density (the principal axes of the node cloud read 0.1-0.7 deg on
   * the flat case meshes and 86 deg on a 300 x 60 mm one). The twist tau on that graded
   * mesh is still tau (0.82 - 0.18) L within the 1 % of the helicoid fit. */
  for (int i = 0; i < rm.nnodes; ++i) {
    double x = rm.xy[2 * i] / L, y = rm.xy[2 * i + 1] / W + 0.5; /* 0..1 */
    rm.xy[2 * i] = L * (x + 0.15 * sin(2 * M_PI * x) / (2 * M_PI) * 2);
    rm.xy[2 * i + 1] = W * (sqrt(y) - 0.5);
  }
  const double g = 0.3, psi = 7.0 * M_PI / 180;
  for (int shape = 0; shape < 4; ++shape) {
    for (int i = 0; i < rm.nnodes; ++i) {
      double x = rm.xy[2 * i] - 0.5 * L, y = rm.xy[2 * i + 1], *m = &mid[3 * i];
      if (shape == 0) {
        m[0] = x, m[1] = y, m[2] = 0;
      } else if (shape == 1) {
        m[0] = x + g * y, m[1] = y, m[2] = 0;
      } else if (shape == 2) {
        double a = psi * (x < 0 ? -1 : 1);
        m[0] = x * cos(a) - y * sin(a), m[1] = x * sin(a) + y * cos(a), m[2] = 0;
      } else {
        m[0] = x, m[1] = y * cos(tau * x), m[2] = y * sin(tau * x);
      }
    }
    CHECK(r2i2_mem_bend_measure(rm.nnodes, rm.xy, mid, &b) == 0);
    fprintf(stderr, "graded mesh, shape %d: included %.9f deg, twist %.9f deg (signed %.9f)\n", shape, b.included,
            b.twist, b.twist_signed);
    if (shape < 3)
      CHECK_ABS(b.twist, 0, 1e-9);
    else {
      /* the rotation between the node centroids of the two bands (graded: not 0.18/0.82 L) */
      double xs[2] = {0, 0};
      int ns[2] = {0, 0};
      for (int i = 0; i < rm.nnodes; ++i) {
        double x = rm.xy[2 * i];
        int k = x >= 0.06 * L && x <= 0.30 * L ? 0 : x >= 0.70 * L && x <= 0.94 * L ? 1 : -1;
        if (k >= 0)
          xs[k] += x, ns[k]++;
      }
      double sep = xs[1] / ns[1] - xs[0] / ns[0];
      fprintf(stderr, "graded mesh: band centroids %.4f L apart\n", sep / L);
      CHECK(fabs(sep - 0.64 * L) > 0.02 * L); /* the grading moves them */
      CHECK_REL(b.twist_signed, tau * sep * 180 / M_PI, 0.01);
    }
  }
  free(mid);
  test_mesh_free(&rm);
  return check_result("test_membrane_measures");
}
