/* An inextensible flat tube: two rectangles W x L (L = 8 W) sealed along their whole
 * boundary and inflated. Away from the ends the section is a circle of perimeter 2 W,
 * diameter 2 W / pi. Tension-field mode (the ends wrinkle), p W / (E h) = 2.6e-4.
 * Tolerance 1 %: 12 cells across W make a 24-gon, 0.29 % from the circle. */
#include "check.h"
#include "meshes.h"
#include "sheet_problem.h"
#include "physics/membrane/solver.h"

int main(void)
{
  const double W = 0.02, L = 8 * W, p = 1000;
  const int nx = 64, ny = 12;
  test_mesh rm = test_rect(L, W, nx, ny);
  r2i2_mem_problem pb;
  test_inextensible_problem(&pb, &rm, 2e-3); /* the sheet card: E 510 MPa, nu 0.38, h 0.15 mm */
  r2i2_mem *m = NULL;
  CHECK_OK(r2i2_mem_create(&pb, &m));
  if (!m)
    return check_result("test_membrane_tube");
  r2i2_mem_status st;
  CHECK_OK(r2i2_mem_relax(m, p, 0, 600000, &st));
  CHECK(st.converged);
  double *top = malloc((size_t)rm.nnodes * 3 * sizeof(double)), *bot = malloc((size_t)rm.nnodes * 3 * sizeof(double));
  r2i2_mem_positions(m, 0, top);
  r2i2_mem_positions(m, 1, bot);
  const double want = 2 * W / M_PI;
  int i = nx / 2;
  int c = (ny / 2) * (nx + 1) + i, s0 = i, s1 = ny * (nx + 1) + i;
  double thick = top[3 * c + 2] - bot[3 * c + 2];
  double width = top[3 * s1 + 1] - top[3 * s0 + 1];
  /* every section node at distance D/2 from the section's centre */
  double yc = 0.5 * (top[3 * s1 + 1] + top[3 * s0 + 1]), zc = 0.5 * (top[3 * s0 + 2] + top[3 * s1 + 2]);
  double dev = 0;
  for (int j = 0; j <= ny; ++j) {
    int n = j * (nx + 1) + i;
    for (int s = 0; s < 2; ++s) {
      const double *q = s ? &bot[3 * n] : &top[3 * n];
      dev = fmax(dev, fabs(hypot(q[1] - yc, q[2] - zc) - 0.5 * want) / (0.5 * want));
    }
  }
  fprintf(stderr, "tube: %ld steps, residual %.2e; thickness %.5f W, width %.5f W (2/pi = %.5f), radius deviation "
          "%.3g %%\n", st.steps, st.residual, thick / W, width / W, 2 / M_PI, 100 * dev);
  CHECK_REL(thick, want, 0.01);
  CHECK_REL(width, want, 0.01);
  CHECK(dev < 0.01);
  free(top);
  free(bot);
  r2i2_mem_destroy(&m);
  test_mesh_free(&rm);
  return check_result("test_membrane_tube");
}
