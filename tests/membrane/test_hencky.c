/* Hencky's clamped membrane disc: radius a, pressure p, q = p a / (E h); centre
 * deflection w0 = 0.6320 a q^(1/3) for nu = 0.38 (Hencky 1915, the series as corrected
 * by Fichter 1997). One sheet, edge clamped, bending off (the theory is a membrane
 * theory), q = 0.003 so w0/a = 0.091 <= 0.1. Linear triangles converge as h^2: with 16
 * rings (h = a/16) the discretisation error is well below the 2 % tolerance. */
#include "check.h"
#include "meshes.h"
#include "sheet_problem.h"
#include "physics/membrane/solver.h"

int main(void)
{
  const double a = 0.05, E = 510e6, h = 1.5e-4, nu = 0.38, q = 0.003;
  const double p = q * E * h / a;
  test_mesh dm = test_disc(a, 16);
  r2i2_mem_problem pb;
  r2i2_mem_problem_default(&pb);
  test_clamped_disc_problem(&pb, &dm);
  pb.E = E;
  pb.nu = nu;
  pb.thickness = h;
  pb.density = 1100;
  r2i2_mem *m = NULL;
  CHECK_OK(r2i2_mem_create(&pb, &m));
  if (!m)
    return check_result("test_membrane_hencky");
  r2i2_mem_status st;
  CHECK_OK(r2i2_mem_relax(m, p, 0, 400000, &st));
  CHECK(st.converged);
  double *xyz = malloc((size_t)dm.nnodes * 3 * sizeof(double));
  r2i2_mem_positions(m, 0, xyz);
  double w0 = xyz[2], want = 0.6320 * a * cbrt(q);
  fprintf(stderr, "hencky: %d triangles, dt %.3g s, %ld steps, residual %.2e, KE/IE %.2e\n", r2i2_mem_triangles(m),
          r2i2_mem_step(m), st.steps, st.residual, st.energy_ratio);
  fprintf(stderr, "hencky: w0 = %.6g m, theory %.6g m, rel err %.3g %%, w0/a = %.4f\n", w0, want,
          100 * (w0 - want) / want, w0 / a);
  CHECK(w0 / a <= 0.1);
  CHECK_REL(w0, want, 0.02);
  free(xyz);
  r2i2_mem_destroy(&m);
  test_mesh_free(&dm);
  return check_result("test_membrane_hencky");
}
