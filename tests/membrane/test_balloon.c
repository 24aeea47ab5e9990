/* The Mylar balloon: two discs of radius a sealed at the rim and inflated. The
 * inextensible limit (Paulsen 1994; Mladenov & Oprea 2003) has rim radius 0.7628 a,
 * thickness on the axis 0.9139 a and volume 1.2185 a^3. Inextensible here means
 * p a / (E h) = 6.5e-4 (strains below 0.1 %). The rim contracts by 24 %, so the sheets
 * wrinkle circumferentially: run in tension-field mode (compression-free membrane,
 * which is what the inextensible theory assumes). Resolved mode on this mesh does not
 * buckle into hoop wrinkles and stays near the flat radius (docs/membrane.md).
 * Tolerance 1.5 % on each measure (16 rings). */
#include "check.h"
#include "meshes.h"
#include "physics/membrane/solver.h"

static void balloon(int tension_field, int bending)
{
  const double a = 0.05, E = 510e6, h = 1.5e-4, nu = 0.38, p = 1000;
  test_mesh dm = test_disc(a, 16);
  r2i2_mem_problem pb;
  r2i2_mem_problem_default(&pb);
  pb.nnodes = dm.nnodes;
  pb.xy = dm.xy;
  pb.ntri = dm.ntri;
  pb.tri = dm.tri;
  pb.fused = dm.boundary;
  pb.E = E;
  pb.nu = nu;
  pb.thickness = h;
  pb.density = 1100;
  pb.bending = bending;
  pb.set.wrinkles = tension_field ? R2I2_WRINKLE_TENSION_FIELD : R2I2_WRINKLE_RESOLVED;
  pb.set.ramp_time = 5e-3;
  pb.set.imperfection = 0;
  pb.set.residual_tol = 1e-4;
  pb.set.energy_tol = 1e-6;
  r2i2_mem *m = NULL;
  CHECK_OK(r2i2_mem_create(&pb, &m));
  if (!m)
    return;
  r2i2_mem_status st;
  CHECK_OK(r2i2_mem_relax(m, p, 0, 600000, &st));
  double *top = malloc((size_t)dm.nnodes * 3 * sizeof(double)), *bot = malloc((size_t)dm.nnodes * 3 * sizeof(double));
  r2i2_mem_positions(m, 0, top);
  r2i2_mem_positions(m, 1, bot);
  double rim = 0;
  int nb = 0;
  for (int i = 0; i < dm.nnodes; ++i)
    if (dm.boundary[i]) {
      rim += hypot(top[3 * i], top[3 * i + 1]);
      ++nb;
    }
  rim /= nb;
  r2i2_mem_energy en;
  r2i2_mem_energy_get(m, &en);
  double thick = top[2] - bot[2];
  fprintf(stderr, "balloon (%s%s): %ld steps, converged %d, residual %.2e, KE/IE %.2e\n",
          tension_field ? "tension field" : "resolved", bending ? " + bending" : "", st.steps, st.converged,
          st.residual, st.energy_ratio);
  fprintf(stderr, "  rim %.5f a (0.7628), thickness %.5f a (0.9139), volume %.5f a^3 (1.2185)\n", rim / a,
          thick / a, en.volume / (a * a * a));
  CHECK(st.converged);
  CHECK_REL(rim / a, 0.7628, 0.015);
  CHECK_REL(thick / a, 0.9139, 0.015);
  CHECK_REL(en.volume / (a * a * a), 1.2185, 0.015);
  free(top);
  free(bot);
  r2i2_mem_destroy(&m);
  test_mesh_free(&dm);
}

int main(void)
{
  balloon(1, 0);
  return check_result("test_membrane_balloon");
}
