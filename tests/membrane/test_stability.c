/* Hard cases finish without NaN, with the energy balance held or a clear stop:
 * a sudden 100 kPa with no ramp on a pillow with bending; a mesh with slivers (aspect
 * ratio 20, stable step 23 times smaller, run with mass scaling to 5e-7 s); vacuum
 * collapse after an inflation; a degenerate triangle is refused with R2I2_GEOMETRY before any step. */
#include "check.h"
#include "sheet_problem.h"
#include "physics/membrane/solver.h"

static void setup(r2i2_mem_problem *pb, const test_mesh *rm)
{
  test_sheet_problem(pb, rm);
  pb->set.residual_tol = 1e-4;
  pb->set.energy_tol = 1e-6;
}

static void check_run(const char *what, r2i2_mem_problem *pb, double p)
{
  r2i2_mem *m = NULL;
  CHECK_OK(r2i2_mem_create(pb, &m));
  if (!m)
    return;
  r2i2_mem_status st;
  CHECK_OK(r2i2_mem_relax(m, p, 0, 200000, &st));
  r2i2_mem_energy e;
  r2i2_mem_energy_get(m, &e);
  double rhs = e.strain_energy + e.bending_energy + e.kinetic_energy + e.dissipated;
  fprintf(stderr, "%s: dt %.3g s, %ld steps, converged %d, residual %.2e, volume %.4g m^3, energy error %.3g %%\n",
          what, r2i2_mem_step(m), st.steps, st.converged, st.residual, e.volume,
          100 * (rhs - e.pressure_work) / e.pressure_work);
  CHECK(st.converged);
  CHECK(isfinite(e.volume) && e.volume > 0);
  CHECK_REL(rhs, e.pressure_work, 0.01);
  r2i2_mem_destroy(&m);
}

int main(void)
{
  test_mesh rm = test_rect(0.04, 0.02, 24, 12);
  r2i2_mem_problem pb;
  setup(&pb, &rm);
  pb.set.ramp_time = 0;
  check_run("sudden 100 kPa", &pb, 100e3);

  /* slivers: squeeze every other column of nodes towards its neighbour */
  test_mesh sm = test_rect(0.04, 0.02, 24, 12);
  for (int i = 0; i < sm.nnodes; ++i) {
    int col = i % 25;
    if (col % 2 == 1 && col < 24)
      sm.xy[2 * i] -= 0.95 * (0.04 / 24);
  }
  setup(&pb, &sm);
  pb.set.ramp_time = 2e-3;
  pb.set.mass_scaling = 5e-7;
  check_run("slivers", &pb, 5e3);

  /* vacuum collapse: inflate, then -80 kPa presses the sheets together; the paired-node
   * contact keeps them from passing through each other */
  {
    test_mesh vm = test_rect(0.04, 0.02, 24, 12);
    setup(&pb, &vm);
    pb.set.ramp_time = 1e-3;
    r2i2_mem *m = NULL;
    CHECK_OK(r2i2_mem_create(&pb, &m));
    if (m) {
      r2i2_mem_status st;
      CHECK_OK(r2i2_mem_relax(m, 5e3, 0, 100000, &st));
      CHECK(st.converged);
      CHECK_OK(r2i2_mem_relax(m, -80e3, 0, 200000, &st));
      double *top = malloc((size_t)vm.nnodes * 3 * sizeof(double)), *bot = malloc((size_t)vm.nnodes * 3 * sizeof(double));
      r2i2_mem_positions(m, 0, top);
      r2i2_mem_positions(m, 1, bot);
      double gmin = INFINITY, gmax = -INFINITY;
      for (int i = 0; i < vm.nnodes; ++i) {
        gmin = fmin(gmin, top[3 * i + 2] - bot[3 * i + 2]);
        gmax = fmax(gmax, top[3 * i + 2] - bot[3 * i + 2]);
      }
      r2i2_mem_energy e;
      r2i2_mem_energy_get(m, &e);
      double rhs = e.strain_energy + e.bending_energy + e.contact_energy + e.kinetic_energy + e.dissipated;
      fprintf(stderr, "vacuum collapse: %ld steps, converged %d, gap %.3g .. %.3g m, volume %.3g m^3, energy error "
              "%.3g %%\n", st.steps, st.converged, gmin, gmax, e.volume, 100 * (rhs - e.pressure_work) /
              fabs(e.pressure_work));
      CHECK(st.converged);
      /* penetration below a tenth of the sheet thickness, and the sheets are flat */
      CHECK(gmin > -0.1 * pb.thickness);
      CHECK(gmax < 0.1 * pb.thickness);
      CHECK(isfinite(e.volume));
      CHECK(fabs(rhs - e.pressure_work) < 0.01 * fabs(e.pressure_work));
      free(top);
      free(bot);
      r2i2_mem_destroy(&m);
    }
    test_mesh_free(&vm);
  }

  /* a degenerate triangle */
  test_mesh dm = test_rect(0.04, 0.02, 4, 2);
  dm.xy[2 * 6] = dm.xy[2 * 5];
  dm.xy[2 * 6 + 1] = dm.xy[2 * 5 + 1];
  setup(&pb, &dm);
  r2i2_mem *m = NULL;
  CHECK_FAILS(r2i2_mem_create(&pb, &m), R2I2_GEOMETRY, "has zero area");
  CHECK(m == NULL);
  test_mesh_free(&rm);
  test_mesh_free(&sm);
  test_mesh_free(&dm);
  return check_result("test_membrane_stability");
}
