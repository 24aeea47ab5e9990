/* Energy balance of the explicit solver: the pressure work (integral of p dV, trapezoidal
 * in time) equals strain + bending + kinetic energy + dissipation (kinetic-damping resets
 * or Rayleigh work) within 1 %. The leapfrog scheme conserves energy to O(dt^2) per unit
 * time; the accounting of kinetic-energy resets at half steps is O(dt). Run on the two-
 * sheet pillow with bending, once with kinetic damping, once with Rayleigh damping.
 * Also: stable step printed and positive, and mass scaling reaches its target step. */
#include "check.h"
#include "meshes.h"
#include "physics/membrane/solver.h"

static void run(r2i2_damping damping, double mass_scaling)
{
  const double W = 0.02, L = 0.04, p = 5000;
  test_mesh rm = test_rect(L, W, 24, 12);
  r2i2_mem_problem pb;
  r2i2_mem_problem_default(&pb);
  pb.nnodes = rm.nnodes;
  pb.xy = rm.xy;
  pb.ntri = rm.ntri;
  pb.tri = rm.tri;
  pb.fused = rm.boundary;
  pb.E = 510e6;
  pb.nu = 0.38;
  pb.thickness = 1.5e-4;
  pb.density = 1100;
  pb.bending = 1;
  pb.set.damping = damping;
  pb.set.mass_scaling = mass_scaling;
  pb.rayleigh_alpha = 4000;
  pb.set.ramp_time = 2e-3;
  pb.set.residual_tol = 1e-4;
  pb.set.energy_tol = 1e-6;
  r2i2_mem *m = NULL;
  CHECK_OK(r2i2_mem_create(&pb, &m));
  if (!m)
    return;
  r2i2_mem_status st;
  CHECK_OK(r2i2_mem_relax(m, p, 0, 300000, &st));
  r2i2_mem_energy e;
  r2i2_mem_energy_get(m, &e);
  double rhs = e.strain_energy + e.bending_energy + e.kinetic_energy + e.dissipated;
  fprintf(stderr, "%s (dt %.3g s, stable %.3g s, added mass %.3g): %ld steps, converged %d\n",
          damping == R2I2_DAMPING_KINETIC ? "kinetic" : "rayleigh", r2i2_mem_step(m), r2i2_mem_stable_step(m),
          r2i2_mem_added_mass(m), st.steps, st.converged);
  fprintf(stderr, "  W_p %.6e J = U %.6e + U_b %.6e + KE %.3e + D %.6e  (rel err %.3g %%)\n", e.pressure_work,
          e.strain_energy, e.bending_energy, e.kinetic_energy, e.dissipated,
          100 * (rhs - e.pressure_work) / e.pressure_work);
  CHECK(st.converged);
  CHECK(r2i2_mem_stable_step(m) > 0);
  if (mass_scaling > 0)
    CHECK_REL(r2i2_mem_step(m), mass_scaling, 1e-12);
  CHECK(e.bending_energy > 0);
  CHECK(e.pressure_work > 0);
  CHECK_REL(rhs, e.pressure_work, 0.01);
  r2i2_mem_destroy(&m);
  test_mesh_free(&rm);
}

int main(void)
{
  run(R2I2_DAMPING_KINETIC, 0);
  run(R2I2_DAMPING_RAYLEIGH, 0);
  run(R2I2_DAMPING_KINETIC, 5e-6);
  return check_result("test_membrane_energy");
}
