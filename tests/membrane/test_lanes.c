/* The lane kernels of the force pass (r2i2_mem_hinge_angle_lanes,
 * r2i2_mem_triangle_lanes) do the operations of the scalar kernels in the same order, so
 * they must agree with them bit for bit (the solver's results did not change when the
 * force pass moved to lanes: docs/performance.md). Checked on random hinges over every
 * branch (flat to folded by 179 degrees, both signs, the series range and beyond it,
 * obtuse x < 0, degenerate wings) and random triangles (stretched, compressed, with and
 * without pressure). Any difference is a failure: the tolerance is zero. Then the
 * solver itself: 120 steps of a sudden inflation of the pillow with bending on the
 * baseline and the AVX2 force pass (where the CPU has AVX2), 1 thread each, must give
 * the same positions bit for bit. */
#include <string.h>

#include "check.h"
#include "meshes.h"
#include "sheet_problem.h"
#include "physics/membrane/kernels.h"
#include "physics/membrane/solver.h"

static unsigned long long rng = 88172645463325252ULL;
static double urand(void) /* xorshift64, uniform in [0, 1) */
{
  rng ^= rng << 13;
  rng ^= rng >> 7;
  rng ^= rng << 17;
  return (double)(rng >> 11) * 0x1.0p-53;
}

static int same(double a, double b) { return (isnan(a) && isnan(b)) || memcmp(&a, &b, sizeof a) == 0; }

/* Positions after 120 steps of the pillow (bending on) with force-pass variant simd. */
static int pillow(int simd, double *xyz, const test_mesh *rm)
{
  r2i2_mem_problem pb;
  test_sheet_problem(&pb, rm);
  pb.set.threads = 1;
  pb.set.ramp_time = 0;
  r2i2_mem *m = NULL;
  CHECK_OK(r2i2_mem_create(&pb, &m));
  if (!m)
    return -1;
  int used = r2i2_mem_simd(m, simd);
  r2i2_mem_status st;
  CHECK_OK(r2i2_mem_relax(m, 8e3, 0, 120, &st));
  r2i2_mem_positions(m, 0, xyz);
  r2i2_mem_positions(m, 1, xyz + 3 * rm->nnodes);
  r2i2_mem_destroy(&m);
  return used;
}

int main(void)
{
  enum { L = R2I2_MEM_HL, NB = 20000 };
  long bad = 0, lanes = 0, nser = 0, nlib = 0, ndeg = 0;
  for (int blk = 0; blk < NB; ++blk) {
    double x[4][3][L], xs[L][4][3];
    for (int l = 0; l < L; ++l) {
      /* edge 2 -> 3 near the x axis, wings on either side, wing 1 rotated by phi about
       * the edge; blocks mix small and large angles */
      double h = 1e-3 * (0.5 + urand());
      double phi = (blk % 4 == 0 ? 3.13 : blk % 4 == 1 ? 1.0 : 0.3) * (2 * urand() - 1);
      double p[4][3] = {{h * (0.2 + 0.6 * urand()), -h * (0.5 + urand()), 1e-4 * (urand() - 0.5)},
                        {h * (0.2 + 0.6 * urand()), h * (0.5 + urand()) * cos(phi), h * sin(phi)},
                        {0, 0, 0},
                        {h * (0.8 + 0.4 * urand()), 1e-4 * (urand() - 0.5), 1e-4 * (urand() - 0.5)}};
      if (blk % 97 == 0 && l == 1) /* degenerate wing: node 0 on the edge */
        memcpy(p[0], p[2], sizeof p[0]);
      double off[3] = {0.01 * urand(), -0.02 * urand(), 0.005 * urand()};
      for (int a = 0; a < 4; ++a)
        for (int d = 0; d < 3; ++d)
          xs[l][a][d] = x[a][d][l] = p[a][d] + off[d];
    }
    double th[L], g[4][3][L];
    r2i2_mem_hinge_angle_lanes(x, th, g);
    for (int l = 0; l < L; ++l) {
      double gs[4][3];
      double t = r2i2_mem_hinge_angle(xs[l], gs);
      int ok = same(t, th[l]);
      for (int a = 0; a < 4; ++a)
        for (int d = 0; d < 3; ++d)
          ok = ok && same(gs[a][d], g[a][d][l]);
      bad += !ok;
      ++lanes;
      if (isnan(t))
        ++ndeg;
      else if (fabs(t) < 0.2449) /* atan(0.25): the series */
        ++nser;
      else
        ++nlib;
    }
  }
  fprintf(stderr, "hinges: %ld lanes (%ld series, %ld library atan2, %ld degenerate), %ld differ\n", lanes, nser, nlib,
          ndeg, bad);
  CHECK(nser > 1000 && nlib > 1000 && ndeg > 100); /* every branch was exercised */
  CHECK(bad == 0);

  const double nu = 0.38;
  const r2i2_mem_law law = {nu, 0};
  long tbad = 0;
  for (int blk = 0; blk < NB; ++blk) {
    double x[3][3][L], b[3][2][L], w[L], c[L], u[L], v[L], f[3][3][L];
    double xs[L][3][3], bs[L][3][2], ps[L];
    int pres[L];
    for (int l = 0; l < L; ++l) {
      double X[3][2] = {{0, 0}, {1e-3 * (0.5 + urand()), 1e-4 * urand()}, {1e-3 * urand(), 1e-3 * (0.5 + urand())}};
      double a2 = (X[1][0] - X[0][0]) * (X[2][1] - X[0][1]) - (X[2][0] - X[0][0]) * (X[1][1] - X[0][1]);
      for (int a = 0; a < 3; ++a) {
        int i = (a + 1) % 3, j = (a + 2) % 3;
        bs[l][a][0] = b[a][0][l] = (X[i][1] - X[j][1]) / a2;
        bs[l][a][1] = b[a][1][l] = (X[j][0] - X[i][0]) / a2;
      }
      double s = 0.9 + 0.2 * urand(); /* compressed to stretched, out of plane */
      for (int a = 0; a < 3; ++a) {
        double p[3] = {s * X[a][0] + 1e-5 * urand(), s * X[a][1], 2e-4 * (urand() - 0.5)};
        for (int d = 0; d < 3; ++d)
          xs[l][a][d] = x[a][d][l] = p[d] + 0.003 * l;
      }
      w[l] = 0.5 * a2 * 1.5e-4 * 6e8;
      pres[l] = urand() < 0.7;
      ps[l] = 2e4 * (urand() - 0.3);
      c[l] = ps[l] / 6.0;
    }
    r2i2_mem_triangle_lanes(nu, x, b, w, c, pres, f, u, v);
    for (int l = 0; l < L; ++l) {
      double fs[3][3] = {{0}};
      double us = r2i2_mem_triangle(&law, xs[l], bs[l], w[l], 1.0, fs, NULL, NULL, NULL);
      double vs = pres[l] ? r2i2_mem_pressure(xs[l], ps[l], fs) : 0.0;
      int ok = same(us, u[l]) && same(vs, v[l]);
      for (int a = 0; a < 3; ++a)
        for (int d = 0; d < 3; ++d)
          ok = ok && same(fs[a][d], f[a][d][l]);
      tbad += !ok;
    }
  }
  fprintf(stderr, "triangles: %d lanes, %ld differ\n", NB * L, tbad);
  CHECK(tbad == 0);

  test_mesh rm = test_rect(0.04, 0.02, 24, 12);
  size_t n = (size_t)rm.nnodes * 6;
  double *a = calloc(n, sizeof(double)), *b = calloc(n, sizeof(double));
  CHECK(pillow(0, a, &rm) == 0);
  int avx2 = pillow(1, b, &rm);
  long ndiff = 0;
  double zmax = 0;
  for (size_t i = 0; i < n; ++i) {
    ndiff += !same(a[i], b[i]);
    if (i % 3 == 2)
      zmax = fmax(zmax, fabs(a[i]));
  }
  fprintf(stderr, "solver: baseline against %s force pass: %ld of %zu coordinates differ (max |z| %.3g m)\n",
          avx2 ? "AVX2" : "baseline (no AVX2 on this CPU)", ndiff, n, zmax);
  CHECK(zmax > 1e-5);
  CHECK(ndiff == 0);
  free(a);
  free(b);
  test_mesh_free(&rm);
  return check_result("test_membrane_lanes");
}
