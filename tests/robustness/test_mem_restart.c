/* Membrane checkpoint state (solver.h, r2i2_mem_state_get/set) and the divergence guard:
 *
 * - a relaxation of the balloon (two discs sealed at the rim, 1 kPa, docs/membrane.md)
 *   snapshotted by the step hook at step 700 and resumed in a fresh solver ends in the
 *   same state, bit for bit, as the one never stopped: same step count, positions,
 *   pressure work, dissipated energy and history rows (the resumed step is the same
 *   central-difference step with the same data);
 * - a state of another mesh is refused with R2I2_CASE naming the mismatch;
 * - a non-finite state trips the divergence guard, which names the step, the
 *   pseudo-time and the element. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "membrane/sheet_problem.h"
#include "physics/membrane/solver.h"

static void problem(const test_mesh *dm, r2i2_mem_problem *pb)
{
  test_sheet_problem(pb, dm);
  pb->set.ramp_time = 5e-3;
  pb->set.residual_tol = 1e-4;
  pb->set.energy_tol = 1e-6;
}

int main(void)
{
  test_mesh dm = test_disc(0.05, 8);
  r2i2_mem_problem pb;
  problem(&dm, &pb);
  r2i2_mem *a = NULL, *b = NULL;
  CHECK_OK(r2i2_mem_create(&pb, &a));
  CHECK_OK(r2i2_mem_create(&pb, &b));
  if (!a || !b)
    return check_result("test_membrane_restart");
  test_snap sc = {700, 0, NULL, 0};
  r2i2_mem_set_hook(a, test_snap_hook, &sc);
  r2i2_mem_status sa, sb;
  CHECK_OK(r2i2_mem_relax(a, 1000, 0, 200000, &sa));
  CHECK(sc.snap != NULL && sa.steps > 700);
  if (sc.snap) {
    CHECK_OK(r2i2_mem_state_set(b, sc.snap, sc.n));
    CHECK_OK(r2i2_mem_relax(b, 1000, 0, 200000, &sb));
    r2i2_mem_energy ea, eb;
    r2i2_mem_energy_get(a, &ea);
    r2i2_mem_energy_get(b, &eb);
    size_t nn = (size_t)dm.nnodes * 3;
    double *xa = malloc(nn * sizeof(double)), *xb = malloc(nn * sizeof(double));
    double dmax = 0;
    for (int s = 0; s < 2; ++s) {
      r2i2_mem_positions(a, s, xa);
      r2i2_mem_positions(b, s, xb);
      for (size_t i = 0; i < nn; ++i)
        dmax = fmax(dmax, fabs(xa[i] - xb[i]));
    }
    const double *ha, *hb;
    int na = r2i2_mem_history(a, &ha), nb = r2i2_mem_history(b, &hb);
    fprintf(stderr, "balloon: %ld steps uninterrupted, %ld resumed from step 700; max position difference %.3g m, "
                    "work %.17g / %.17g J, %d / %d history rows\n",
            sa.steps, sb.steps, dmax, ea.pressure_work, eb.pressure_work, na, nb);
    CHECK(sa.converged && sb.converged);
    CHECK(sa.steps == sb.steps);
    CHECK(dmax == 0.0);
    CHECK(ea.pressure_work == eb.pressure_work && ea.dissipated == eb.dissipated && ea.volume == eb.volume);
    CHECK(na == nb && memcmp(ha, hb, (size_t)na * 5 * sizeof(double)) == 0);
    /* another mesh: refused */
    test_mesh dm2 = test_disc(0.05, 6);
    r2i2_mem_problem pb2;
    problem(&dm2, &pb2);
    r2i2_mem *c = NULL;
    CHECK_OK(r2i2_mem_create(&pb2, &c));
    if (c)
      CHECK_FAILS(r2i2_mem_state_set(c, sc.snap, sc.n), R2I2_CASE, "another mesh");
    r2i2_mem_destroy(&c);
    test_mesh_free(&dm2);
    /* a non-finite position: the guard names step, pseudo-time and element */
    size_t nd = (sc.n - 24 - 5 * (size_t)sc.snap[3] - 3) / 6; /* STATE_HEAD 24, one chamber */
    sc.snap[24 + 2 * nd] = NAN; /* z of dof 0 */
    r2i2_mem_destroy(&b);
    CHECK_OK(r2i2_mem_create(&pb, &b));
    if (b) {
      CHECK_OK(r2i2_mem_state_set(b, sc.snap, sc.n));
      int rc = r2i2_mem_relax(b, 1000, 0, 200000, &sb);
      const char *msg = r2i2_error_message();
      fprintf(stderr, "guard: %s\n", msg);
      CHECK(rc == R2I2_NUMERIC && strstr(msg, "diverged at step 700") && strstr(msg, "pseudo-time") &&
            strstr(msg, "element"));
      r2i2_error_clear();
    }
    free(xa);
    free(xb);
  }
  free(sc.snap);
  r2i2_mem_destroy(&a);
  r2i2_mem_destroy(&b);
  test_mesh_free(&dm);
  return check_result("test_membrane_restart");
}
