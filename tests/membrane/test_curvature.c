/* Discrete Gaussian curvature (Meyer et al. 2003 angle deficit over the mixed area):
 * - sphere cap of radius R, opening angle 1.1 rad, 24 rings: K = 1/R^2 at interior nodes
 *   (area-weighted mean of |K| R^2 within 0.5 %, every node within 5 %: angle-deficit K
 *   converges pointwise only on regular meshes, and the ring mesh has six seams of
 *   irregular valence); the interior deficits sum to (their mixed area)/R^2 within 0.5 %
 *   (the interior nodes' areas stop half a ring short of the rim, so the continuum
 *   2 pi (1 - cos alpha) of the whole cap is not the reference);
 * - discrete Gauss-Bonnet on the same cap: interior deficits + boundary turning = 2 pi,
 *   exact up to round-off (1e-12), a conservation check on any disc-like mesh;
 * - a cylinder (rectangle rolled about x) and a tilted plane with perturbed nodes: K = 0
 *   to round-off (the cylinder mesh's quads are planar, so it is exactly developable). */
#include "check.h"
#include "meshes.h"
#include "physics/membrane/curvature.h"

static void sphere_cap(void)
{
  const double R = 0.0437, alpha = 1.1;
  test_mesh dm = test_disc(1.0, 24);
  double *x = malloc((size_t)dm.nnodes * 3 * sizeof(double)), *K = malloc((size_t)dm.nnodes * sizeof(double));
  for (int i = 0; i < dm.nnodes; ++i) {
    double px = dm.xy[2 * i], py = dm.xy[2 * i + 1], r = hypot(px, py), th = atan2(py, px), phi = alpha * r;
    x[3 * i] = R * sin(phi) * cos(th);
    x[3 * i + 1] = R * sin(phi) * sin(th);
    x[3 * i + 2] = R * cos(phi);
  }
  r2i2_curvature_stats st;
  CHECK_OK(r2i2_mem_gaussian_curvature(dm.nnodes, dm.ntri, dm.tri, x, K, &st));
  double worst = 0;
  for (int i = 0; i < dm.nnodes; ++i)
    if (!dm.boundary[i])
      worst = fmax(worst, fabs(K[i] * R * R - 1.0));
  double want = 2 * M_PI * (1 - cos(alpha));
  fprintf(stderr, "sphere cap: %d interior nodes, K R^2 in [%.5f, %.5f], mean |K| R^2 %.6f, worst node %.3g\n",
          st.ninterior, st.min * R * R, st.max * R * R, st.mean_abs * R * R, worst);
  fprintf(stderr, "  integral K dA %.9f, mixed area / R^2 %.9f (%+.3g %%)\n", st.integral, st.area / (R * R),
          100 * (st.integral * R * R / st.area - 1));
  fprintf(stderr, "  integral K dA %.9f (continuum 2 pi (1 - cos a) = %.9f, %+.3g %%), + boundary turning %.9f = "
          "%.15f (2 pi = %.15f)\n",
          st.integral, want, 100 * (st.integral / want - 1), st.boundary_turn, st.integral + st.boundary_turn,
          2 * M_PI);
  CHECK(st.ninterior == dm.nnodes - 6 * 24);
  CHECK_REL(st.mean_abs * R * R, 1.0, 0.005);
  CHECK(worst < 0.05);
  CHECK_REL(st.integral, st.area / (R * R), 0.005);
  CHECK_ABS(st.integral + st.boundary_turn, 2 * M_PI, 1e-12);
  free(x);
  free(K);
  test_mesh_free(&dm);
}

static void cylinder(void)
{
  const double R = 0.0213;
  test_mesh rm = test_rect(0.06, 0.05, 24, 20);
  double *x = malloc((size_t)rm.nnodes * 3 * sizeof(double)), *K = malloc((size_t)rm.nnodes * sizeof(double));
  for (int i = 0; i < rm.nnodes; ++i) {
    double y = rm.xy[2 * i + 1];
    x[3 * i] = rm.xy[2 * i];
    x[3 * i + 1] = R * sin(y / R);
    x[3 * i + 2] = R * cos(y / R);
  }
  r2i2_curvature_stats st;
  CHECK_OK(r2i2_mem_gaussian_curvature(rm.nnodes, rm.ntri, rm.tri, x, K, &st));
  double kmax = fmax(fabs(st.min), fabs(st.max)) * R * R;
  fprintf(stderr, "cylinder: %d interior nodes, max |K| R^2 = %.3g, Gauss-Bonnet %.15f\n", st.ninterior, kmax,
          st.integral + st.boundary_turn);
  CHECK(st.ninterior == 23 * 19);
  CHECK(kmax < 1e-9);
  CHECK_ABS(st.integral + st.boundary_turn, 2 * M_PI, 1e-12);
  free(x);
  free(K);
  test_mesh_free(&rm);
}

static void plane(void)
{
  test_mesh dm = test_disc(0.03, 8);
  double *x = malloc((size_t)dm.nnodes * 3 * sizeof(double)), *K = malloc((size_t)dm.nnodes * sizeof(double));
  for (int i = 0; i < dm.nnodes; ++i) {
    double px = dm.xy[2 * i], py = dm.xy[2 * i + 1];
    if (!dm.boundary[i]) { /* deterministic in-plane perturbation, a tenth of a ring spacing */
      px += 3.75e-4 * sin(2.385 * i);
      py += 3.75e-4 * cos(1.731 * i);
    }
    x[3 * i] = px;
    x[3 * i + 1] = 0.6 * py;
    x[3 * i + 2] = 0.8 * py + 0.3 * px; /* a tilted plane */
  }
  r2i2_curvature_stats st;
  CHECK_OK(r2i2_mem_gaussian_curvature(dm.nnodes, dm.ntri, dm.tri, x, K, &st));
  double kmax = fmax(fabs(st.min), fabs(st.max));
  fprintf(stderr, "plane: max |K| = %.3g 1/m^2 (ring spacing 3.75 mm: 1/h^2 = %.3g), boundary turning %.15f\n",
          kmax, 1 / (3.75e-3 * 3.75e-3), st.boundary_turn);
  CHECK(kmax * 3.75e-3 * 3.75e-3 < 1e-10);
  CHECK_ABS(st.boundary_turn, 2 * M_PI, 1e-12);
  free(x);
  free(K);
  test_mesh_free(&dm);
}

int main(void)
{
  sphere_cap();
  cylinder();
  plane();
  return check_result("test_membrane_curvature");
}
