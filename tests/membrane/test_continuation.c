/* Load continuation (solver.membrane.increments): Hencky's clamped disc (test_hencky.c:
 * one sheet, no bending, q = p a/(E h) = 0.003, 16 rings) inflated in one ramp and in 5
 * equal increments, each relaxed to the tolerances before the next.
 *
 * - The disc has one equilibrium (a convex tension problem), so both paths end at the
 *   same centre deflection: within 0.05 % of each other (both stop at a residual of 1e-5
 *   of p A and a kinetic/internal energy of 1e-7; measured 4.6e-5, so 0.05 % is a margin
 *   of 10 while a path that ended elsewhere, e.g. an increment stopped before it is at
 *   rest, is off by the ~0.2 % of one increment's ramp) and within 2 % of Hencky's
 *   w0 = 0.6320 a q^(1/3) (the test_hencky tolerance).
 * - Energy balance W = U + KE + D within 1 % on both paths (docs/membrane.md).
 * - The status reports 5 increments; the final pressure is the target exactly.
 * - A checkpoint taken by the step hook inside the third increment and resumed in a
 *   fresh solver ends bit for bit where the uninterrupted run ends (the increment and
 *   the pseudo-time of the call are in the state, r2i2_mem_state_get/set). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "sheet_problem.h"
#include "physics/membrane/solver.h"

static const double A = 0.05, E = 510e6, H = 1.5e-4, NU = 0.38, Q = 0.003;

static void problem(const test_mesh *dm, int increments, r2i2_mem_problem *pb)
{
  r2i2_mem_problem_default(pb);
  test_clamped_disc_problem(pb, dm);
  pb->E = E;
  pb->nu = NU;
  pb->thickness = H;
  pb->density = 1100;
  pb->set.increments = increments;
}

static double balance(const r2i2_mem *m)
{
  r2i2_mem_energy e;
  r2i2_mem_energy_get(m, &e);
  return (e.strain_energy + e.bending_energy + e.contact_energy + e.kinetic_energy + e.dissipated) /
             e.pressure_work - 1;
}

int main(void)
{
  const double p = Q * E * H / A, want = 0.6320 * A * cbrt(Q);
  test_mesh dm = test_disc(A, 16);
  double *xyz = malloc((size_t)dm.nnodes * 3 * sizeof(double));
  double w0[2] = {0, 0};
  long steps5 = 0;
  for (int run = 0; run < 2; ++run) {
    int n = run == 0 ? 1 : 5;
    r2i2_mem_problem pb;
    problem(&dm, n, &pb);
    r2i2_mem *m = NULL;
    CHECK_OK(r2i2_mem_create(&pb, &m));
    if (!m)
      break;
    r2i2_mem_status st;
    CHECK_OK(r2i2_mem_relax(m, p, 0, 400000, &st));
    CHECK(st.converged);
    CHECK(st.increments == n);
    r2i2_mem_positions(m, 0, xyz);
    w0[run] = xyz[2];
    double bal = balance(m);
    const double *rows;
    int nr = r2i2_mem_history(m, &rows);
    fprintf(stderr, "continuation %d increment(s): %ld steps, w0 = %.9g m (Hencky %.6g, %+.3f %%), energy balance "
                    "%.3g, final pressure %.17g of %.17g Pa\n",
            n, st.steps, w0[run], want, 100 * (w0[run] - want) / want, bal, rows[5 * (nr - 1) + 2], p);
    CHECK_REL(w0[run], want, 0.02);
    CHECK(fabs(bal) < 0.01);
    CHECK(rows[5 * (nr - 1) + 2] == p);
    if (n == 5)
      steps5 = st.steps;
    r2i2_mem_destroy(&m);
  }
  fprintf(stderr, "continuation: w0(5) / w0(1) - 1 = %.3g\n", w0[1] / w0[0] - 1);
  CHECK_REL(w0[1], w0[0], 5e-4);
  /* checkpoint inside the third increment, resumed in a fresh solver */
  if (steps5 > 0) {
    r2i2_mem_problem pb;
    problem(&dm, 5, &pb);
    r2i2_mem *a = NULL, *b = NULL;
    CHECK_OK(r2i2_mem_create(&pb, &a));
    CHECK_OK(r2i2_mem_create(&pb, &b));
    test_snap sc = {steps5 / 2, 0, NULL, 0};
    if (a && b) {
      r2i2_mem_set_hook(a, test_snap_hook, &sc);
      r2i2_mem_status sa, sb;
      CHECK_OK(r2i2_mem_relax(a, p, 0, 400000, &sa));
      CHECK(sc.snap != NULL);
      if (sc.snap) {
        int inc = (int)sc.snap[22];
        CHECK_OK(r2i2_mem_state_set(b, sc.snap, sc.n));
        CHECK_OK(r2i2_mem_relax(b, p, 0, 400000, &sb));
        size_t nn = (size_t)dm.nnodes * 3;
        double *xb = malloc(nn * sizeof(double)), dmax = 0;
        r2i2_mem_positions(a, 0, xyz);
        r2i2_mem_positions(b, 0, xb);
        for (size_t i = 0; i < nn; ++i)
          dmax = fmax(dmax, fabs(xyz[i] - xb[i]));
        r2i2_mem_energy ea, eb;
        r2i2_mem_energy_get(a, &ea);
        r2i2_mem_energy_get(b, &eb);
        fprintf(stderr, "restart at step %ld (increment %d): %ld + %ld steps against %ld, max position "
                        "difference %.3g m\n",
                sc.at, inc, sc.at, sb.steps, sa.steps, dmax);
        CHECK(inc >= 2 && inc <= 4);
        CHECK(sa.converged && sb.converged && sb.increments == 5);
        CHECK(sa.steps == sb.steps);
        CHECK(dmax == 0.0);
        CHECK(ea.pressure_work == eb.pressure_work && ea.dissipated == eb.dissipated);
        free(xb);
      }
    }
    free(sc.snap);
    r2i2_mem_destroy(&a);
    r2i2_mem_destroy(&b);
  }
  free(xyz);
  test_mesh_free(&dm);
  return check_result("test_membrane_continuation");
}
