/* OpenMP force assembly gives the same result on 1 and 2 threads: the items are split
 * into parts, one per thread; each part adds into the sums of the dofs only it touches,
 * and the dofs on the parts' borders sum their slot lines in a fixed order after the
 * parts (mem_private.h), so every node sums its contributions in one order whatever the
 * thread count. Positions after 120 steps of a sudden inflation of the pillow with
 * bending must agree to round-off (here: exactly, since only the reductions of scalar
 * norms differ). Few steps: on an oversubscribed machine every barrier of a 2-thread run
 * can wait a time slice. */
#include "check.h"
#include "meshes.h"
#include "sheet_problem.h"
#include "physics/membrane/solver.h"

static void run(int threads, double *xyz, const test_mesh *rm)
{
  r2i2_mem_problem pb;
  test_sheet_problem(&pb, rm);
  pb.set.threads = threads;
  pb.set.ramp_time = 0;
  r2i2_mem *m = NULL;
  CHECK_OK(r2i2_mem_create(&pb, &m));
  if (!m)
    return;
  r2i2_mem_status st;
  CHECK_OK(r2i2_mem_relax(m, 8e3, 0, 120, &st));
  CHECK(st.steps == 120 || st.converged);
  r2i2_mem_positions(m, 0, xyz);
  r2i2_mem_positions(m, 1, xyz + 3 * rm->nnodes);
  r2i2_mem_destroy(&m);
}

int main(void)
{
  test_mesh rm = test_rect(0.04, 0.02, 24, 12);
  size_t n = (size_t)rm.nnodes * 6;
  double *a = calloc(n, sizeof(double)), *b = calloc(n, sizeof(double));
  run(1, a, &rm);
  run(2, b, &rm);
  double diff = 0, zmax = 0;
  for (size_t i = 0; i < n; ++i) {
    diff = fmax(diff, fabs(a[i] - b[i]));
    if (i % 3 == 2)
      zmax = fmax(zmax, fabs(a[i]));
  }
  fprintf(stderr, "threads: max |x1 - x2| = %.3g m, max |z| = %.3g m\n", diff, zmax);
  CHECK(zmax > 1e-5);
  CHECK(diff <= 1e-14 * zmax);
  free(a);
  free(b);
  test_mesh_free(&rm);
  return check_result("test_membrane_threads");
}
