/* The quasi-static solver's kernels (physics/membrane/hessian.h) against central finite
 * differences: each gradient against the difference of its energy, each Hessian
 * against the difference of its gradient, on deformed states of every branch (taut,
 * compressed, wrinkled and slack triangles; nearly flat and strongly folded hinges), and
 * each gradient against the explicit kernel's force (one energy, two solvers).
 *
 * Tolerances: central differences with step h have truncation error ~ h^2 f''' and
 * round-off ~ eps f / h; with h = 1e-6 of the coordinates' scale both are below 1e-7
 * of the entry scale, so 1e-6 relative to the largest entry is a safe bound that a wrong
 * term (of the entry scale) fails by orders of magnitude. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "physics/membrane/hessian.h"

typedef double (*energy_fn)(const void *ctx, const double *x, double *grad, double *H);

/* checks grad against d energy and H against d grad for n coordinates at x */
static void check_derivatives(const char *what, energy_fn f, const void *ctx, double *x, int n, double h)
{
  double g[12], H[144], gp[12], gm[12], Hd[144];
  f(ctx, x, g, H);
  double gmax = 0, hmax = 0, gerr = 0, herr = 0, asym = 0;
  for (int i = 0; i < n; ++i) {
    gmax = fmax(gmax, fabs(g[i]));
    for (int j = 0; j < n; ++j)
      hmax = fmax(hmax, fabs(H[i * n + j]));
  }
  for (int j = 0; j < n; ++j) {
    double xj = x[j];
    x[j] = xj + h;
    double ep = f(ctx, x, gp, Hd);
    x[j] = xj - h;
    double em = f(ctx, x, gm, Hd);
    x[j] = xj;
    gerr = fmax(gerr, fabs((ep - em) / (2 * h) - g[j]));
    for (int i = 0; i < n; ++i)
      herr = fmax(herr, fabs((gp[i] - gm[i]) / (2 * h) - H[i * n + j]));
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      asym = fmax(asym, fabs(H[i * n + j] - H[j * n + i]));
  printf("%-34s |g| %.3e  gradient err %.2e  |H| %.3e  Hessian err %.2e  asym %.1e\n", what, gmax, gerr / gmax, hmax,
         herr / hmax, asym / hmax);
  CHECK(gmax > 0 && hmax > 0);
  CHECK(gerr <= 1e-6 * gmax);
  CHECK(herr <= 1e-6 * hmax);
  CHECK(asym <= 1e-12 * hmax);
}

typedef struct {
  r2i2_mem_law law;
  double b[3][2], w;
  int state;
} tri_ctx;

static double tri_energy(const void *c, const double *x, double *grad, double *H)
{
  const tri_ctx *t = c;
  double xx[3][3], gg[3][3], HH[9][9];
  for (int a = 0; a < 3; ++a)
    for (int d = 0; d < 3; ++d)
      xx[a][d] = x[3 * a + d];
  double u = r2i2_mem_triangle_hessian(&t->law, xx, t->b, t->w, gg, HH);
  for (int i = 0; i < 9; ++i) {
    grad[i] = gg[i / 3][i % 3];
    for (int j = 0; j < 9; ++j)
      H[9 * i + j] = HH[i][j];
  }
  return u;
}

static double pres_energy(const void *c, const double *x, double *grad, double *H)
{
  double p = *(const double *)c, xx[3][3], gg[3][3], HH[9][9];
  for (int a = 0; a < 3; ++a)
    for (int d = 0; d < 3; ++d)
      xx[a][d] = x[3 * a + d];
  double v = r2i2_mem_pressure_hessian(xx, p, gg, HH);
  for (int i = 0; i < 9; ++i) {
    grad[i] = gg[i / 3][i % 3];
    for (int j = 0; j < 9; ++j)
      H[9 * i + j] = HH[i][j];
  }
  return -p * v;
}

static double hinge_energy(const void *c, const double *x, double *grad, double *H)
{
  double k = *(const double *)c, xx[4][3], gg[4][3], HH[12][12];
  for (int a = 0; a < 4; ++a)
    for (int d = 0; d < 3; ++d)
      xx[a][d] = x[3 * a + d];
  double u = r2i2_mem_hinge_hessian(xx, k, gg, HH);
  for (int i = 0; i < 12; ++i) {
    grad[i] = gg[i / 3][i % 3];
    for (int j = 0; j < 12; ++j)
      H[12 * i + j] = HH[i][j];
  }
  return u;
}

/* a reference triangle and its gradients (as solver.c's ref_gradients) */
static void ref_triangle(const double X[3][2], double b[3][2], double *area)
{
  double a2 = (X[1][0] - X[0][0]) * (X[2][1] - X[0][1]) - (X[2][0] - X[0][0]) * (X[1][1] - X[0][1]);
  b[0][0] = (X[1][1] - X[2][1]) / a2, b[0][1] = (X[2][0] - X[1][0]) / a2;
  b[1][0] = (X[2][1] - X[0][1]) / a2, b[1][1] = (X[0][0] - X[2][0]) / a2;
  b[2][0] = (X[0][1] - X[1][1]) / a2, b[2][1] = (X[1][0] - X[0][0]) / a2;
  *area = 0.5 * a2;
}

/* The triangle deformed by F (3x2 map of the reference plane) plus a rigid lift. */
static void deform(const double X[3][2], const double F[3][2], double x[9])
{
  for (int a = 0; a < 3; ++a)
    for (int d = 0; d < 3; ++d)
      x[3 * a + d] = F[d][0] * X[a][0] + F[d][1] * X[a][1] + 0.0127 * (d == 2);
}

static void triangle_cases(void)
{
  const double X[3][2] = {{0.0013, -0.0004}, {0.0021, 0.0017}, {-0.0008, 0.0011}};
  tri_ctx t = {{0.38, 0}, {{0}}, 0, 0};
  double area;
  ref_triangle(X, t.b, &area);
  t.w = area * 1.5e-4 * 510e6 / (1 - 0.38 * 0.38);
  struct {
    const char *name;
    int tf;
    double F[3][2];
    int want_state;
  } cases[] = {
      {"triangle, SVK, stretched", 0, {{1.0031, 0.0012}, {0.0007, 0.9987}, {0.031, -0.022}}, 0},
      {"triangle, SVK, compressed", 0, {{0.9911, 0.0043}, {-0.0021, 0.9937}, {0.012, 0.041}}, 0},
      {"triangle, tension field, taut", 1, {{1.0031, 0.0012}, {0.0007, 1.0017}, {0.031, -0.022}}, 0},
      {"triangle, tension field, wrinkled", 1, {{1.0043, 0.0021}, {-0.0013, 0.9931}, {0.027, 0.013}}, 1},
      {"triangle, tension field, slack", 1, {{0.9911, 0.0013}, {0.0009, 0.9937}, {0.012, 0.041}}, 2},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
    double x[9];
    deform(X, cases[i].F, x);
    t.law.tension_field = cases[i].tf;
    /* the branch this case is meant to test, and the explicit force as -gradient */
    double xx[3][3], f[3][3] = {{0}}, g[3][3], H[9][9];
    for (int a = 0; a < 9; ++a)
      xx[a / 3][a % 3] = x[a];
    int st;
    double u1 = r2i2_mem_triangle(&t.law, xx, t.b, t.w, 1.0, f, &st, NULL, NULL);
    double u2 = r2i2_mem_triangle_hessian(&t.law, xx, t.b, t.w, g, H);
    CHECK(st == cases[i].want_state);
    CHECK_REL(u2, u1, 1e-14);
    double fe = 0, fm = 0;
    for (int a = 0; a < 3; ++a)
      for (int d = 0; d < 3; ++d) {
        fe = fmax(fe, fabs(f[a][d] + g[a][d]));
        fm = fmax(fm, fabs(f[a][d]));
      }
    CHECK(fe <= 1e-13 * fm || (fm == 0 && st == 2));
    if (st == 2) { /* slack: energy, gradient and Hessian vanish */
      CHECK(u2 == 0.0);
      CHECK(fm == 0.0);
      continue;
    }
    check_derivatives(cases[i].name, tri_energy, &t, x, 9, 1e-9);
  }
}

static void pressure_case(void)
{
  double p = 14873.0;
  double x[9] = {0.0013, -0.0004, 0.0021, 0.0521, 0.0017, -0.0032, -0.0108, 0.0411, 0.0093};
  check_derivatives("pressure face", pres_energy, &p, x, 9, 1e-7);
}

static void hinge_cases(void)
{
  double k = 3.71e-3;
  /* wings x0, x1 on either side of the edge x2 -> x3 */
  double flat[12] = {0.0004, 0.0011, 0.00002, 0.0013, -0.0009, -0.00003, -0.0002, -0.0001, 0.0, 0.0019, 0.0003, 0.00001};
  double fold[12] = {0.0004, 0.0009, 0.0007, 0.0011, -0.0006, 0.0009, -0.0002, -0.0001, 0.0, 0.0019, 0.0003, 0.00001};
  double back[12] = {0.0004, 0.0006, -0.0009, 0.0012, -0.0004, -0.0011, -0.0002, -0.0001, 0.0, 0.0019, 0.0003, 0.00001};
  double *xs[] = {flat, fold, back};
  const char *names[] = {"hinge, nearly flat", "hinge, folded 100 deg", "hinge, folded the other way"};
  for (int i = 0; i < 3; ++i) {
    double xx[4][3], g[4][3], gh[4][3], H[12][12];
    for (int a = 0; a < 12; ++a)
      xx[a / 3][a % 3] = xs[i][a];
    double th = r2i2_mem_hinge_angle(xx, g);
    double u = r2i2_mem_hinge_hessian(xx, k, gh, H);
    printf("%-34s theta %+.4f rad\n", names[i], th);
    CHECK_REL(u, 0.5 * k * th * th, 1e-14);
    for (int a = 0; a < 4; ++a)
      for (int d = 0; d < 3; ++d)
        CHECK_REL(gh[a][d], k * th * g[a][d], 1e-14);
    check_derivatives(names[i], hinge_energy, &k, xs[i], 12, 1e-9);
  }
  /* a wing on the edge's line: no angle, and nothing added */
  double deg[4][3] = {{0.125, 0.0, 0.0}, {0.0625, -0.5, 0.0}, {0.0, 0.0, 0.0}, {0.25, 0.0, 0.0}};
  double gh[4][3], H[12][12];
  CHECK(isnan(r2i2_mem_hinge_hessian(deg, k, gh, H)));
  CHECK(gh[0][0] == 0.0 && H[0][0] == 0.0);
}

int main(void)
{
  triangle_cases();
  pressure_case();
  hinge_cases();
  return check_result("test_membrane_hessian");
}
