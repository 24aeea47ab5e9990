/* The surface objective of `r2i2 inverse` (src/opt/surface.c) against analytic cases:
 * a surface equal to the target gives 0; a rigidly rotated one gives the rotation angle
 * without alignment and 0 with it; a flat sheet against a cylinder gives the analytic
 * mean squared bend angle; the normals of a triangulated cylinder converge to the
 * analytic ones; the mid-surface round trip through fields.h5. */
#include <gsl/gsl_rng.h>
#include <stdlib.h>
#include <unistd.h>

#include "io/fields.h"
#include "opt/surface.h"
#include "tests/check.h"

/* A structured (nx x ny quads, two triangles each, alternating diagonals) mesh of
 * [-L/2, L/2] x [-W/2, W/2] bent onto a cylinder of radius r about the y axis (r = 0:
 * flat), then rotated by Q (row-major, may be NULL). */
static void cylinder_mesh(int nx, int ny, double L, double W, double r, const double *Q, r2i2_opt_midsurface *m)
{
  m->nnodes = (nx + 1) * (ny + 1);
  m->ntri = 2 * nx * ny;
  m->xy = malloc((size_t)m->nnodes * 2 * sizeof *m->xy);
  m->x = malloc((size_t)m->nnodes * 3 * sizeof *m->x);
  m->tri = malloc((size_t)m->ntri * 3 * sizeof *m->tri);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      int k = j * (nx + 1) + i;
      double X = -L / 2 + L * i / nx, Y = -W / 2 + W * j / ny;
      m->xy[2 * k] = X;
      m->xy[2 * k + 1] = Y;
      double p[3] = {X, Y, 0};
      if (r != 0) {
        p[0] = r * sin(X / r);
        p[2] = r * (1 - cos(X / r));
      }
      for (int c = 0; c < 3; ++c)
        m->x[3 * k + c] = Q ? Q[3 * c] * p[0] + Q[3 * c + 1] * p[1] + Q[3 * c + 2] * p[2] : p[c];
    }
  int t = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 2, d = a + nx + 1;
      int *q = &m->tri[6 * t++];
      if ((i + j) % 2 == 0) {
        q[0] = a, q[1] = b, q[2] = c, q[3] = a, q[4] = c, q[5] = d;
      } else {
        q[0] = a, q[1] = b, q[2] = d, q[3] = b, q[4] = c, q[5] = d;
      }
    }
}

/* Rotation by angle about the unit axis k (Rodrigues), row-major. */
static void rotation(const double k[3], double angle, double Q[9])
{
  double c = cos(angle), s = sin(angle), v = 1 - c;
  double K[9] = {0, -k[2], k[1], k[2], 0, -k[0], -k[1], k[0], 0};
  for (int r = 0; r < 3; ++r)
    for (int q = 0; q < 3; ++q)
      Q[3 * r + q] = (r == q ? c : 0) + s * K[3 * r + q] + v * k[r] * k[q];
}

static void rotate(int n, const double *Q, const double *a, double *out)
{
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < 3; ++r)
      out[3 * i + r] = Q[3 * r] * a[3 * i] + Q[3 * r + 1] * a[3 * i + 1] + Q[3 * r + 2] * a[3 * i + 2];
}

int main(void)
{
  enum { N = 400 };
  static double a[3 * N], b[3 * N], pts[2 * N];
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 5);
  for (int i = 0; i < N; ++i) {
    double z = 2 * gsl_rng_uniform(rng) - 1, phi = 2 * M_PI * gsl_rng_uniform(rng), s = sqrt(1 - z * z);
    b[3 * i] = s * cos(phi), b[3 * i + 1] = s * sin(phi), b[3 * i + 2] = z;
  }

  /* 1. equal to the target: 0 with and without alignment (only rounding: each angle
   * below 1e-7 deg, its square below 1e-14 deg^2), and the alignment is the identity */
  {
    double R[9];
    double e0 = r2i2_opt_normal_misfit(N, b, b, 0, NULL), e1 = r2i2_opt_normal_misfit(N, b, b, 1, R);
    printf("equal: E = %.3g, aligned %.3g deg^2\n", e0, e1);
    CHECK(e0 < 1e-14 && e1 < 1e-14);
    for (int k = 0; k < 9; ++k)
      CHECK_ABS(R[k], k % 4 == 0, 1e-12);
    CHECK(isnan(r2i2_opt_normal_misfit(0, b, b, 1, NULL)));
  }

  /* 2. rigidly rotated: every normal of a flat sheet turned by alpha about x is alpha
   * from the target, so E = alpha^2 without alignment; aligned, 0 and R = Q^-1. Random
   * normals turned by an arbitrary Q: aligned 0 again. */
  {
    double alpha = 7.0, Q[9], R[9];
    rotation((double[3]){1, 0, 0}, alpha * M_PI / 180, Q);
    double flat[3 * N];
    for (int i = 0; i < N; ++i)
      flat[3 * i] = 0, flat[3 * i + 1] = 0, flat[3 * i + 2] = 1;
    rotate(N, Q, flat, a);
    double e0 = r2i2_opt_normal_misfit(N, a, flat, 0, NULL), e1 = r2i2_opt_normal_misfit(N, a, flat, 1, NULL);
    printf("flat turned by %g deg: E = %.12g (want %g), aligned %.3g\n", alpha, e0, alpha * alpha, e1);
    CHECK_REL(e0, alpha * alpha, 1e-12);
    /* a flat set of normals fixes only two of three rotation angles; the residual is 0 */
    CHECK(e1 < 1e-14);
    double k[3] = {0.3, -0.8, 0.52}, kn = sqrt(0.09 + 0.64 + 0.2704);
    for (int c = 0; c < 3; ++c)
      k[c] /= kn;
    rotation(k, 1.9, Q);
    rotate(N, Q, b, a);
    double e2 = r2i2_opt_normal_misfit(N, a, b, 1, R);
    printf("random normals turned by 109 deg: aligned E = %.3g deg^2\n", e2);
    CHECK(e2 < 1e-14);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        double s = 0;
        for (int q = 0; q < 3; ++q)
          s += R[3 * r + q] * Q[3 * q + c];
        CHECK_ABS(s, r == c, 1e-12);
      }
  }

  /* 3. flat against a cylinder of radius r over length L, nx cell-centre samples in x:
   * the angle at X is |X| / r, and the mean of X^2 over the cell centres is
   * L^2 (1 - 1/nx^2) / 12 exactly, so E = (180/pi)^2 L^2 (1 - 1/nx^2) / (12 r^2). By the
   * mirror symmetry the best rotation is the identity: the same E aligned. */
  {
    int nx = 40, ny = 10;
    double L = 0.12, W = 0.06, r = 0.08, lo[2] = {-L / 2, -W / 2}, hi[2] = {L / 2, W / 2};
    r2i2_opt_grid_points(nx, ny, lo, hi, pts);
    r2i2_opt_cylinder_normals(nx * ny, pts, r, 0, b);
    for (int i = 0; i < nx * ny; ++i)
      a[3 * i] = 0, a[3 * i + 1] = 0, a[3 * i + 2] = 1;
    double want = pow(180 / M_PI, 2) * L * L * (1 - 1.0 / (nx * nx)) / (12 * r * r);
    double e0 = r2i2_opt_normal_misfit(nx * ny, a, b, 0, NULL), e1 = r2i2_opt_normal_misfit(nx * ny, a, b, 1, NULL);
    printf("flat vs cylinder r = 80 mm, L = 120 mm: E = %.10g, aligned %.10g, analytic %.10g deg^2\n", e0, e1,
           want);
    CHECK_REL(e0, want, 1e-12);
    CHECK_REL(e1, want, 1e-9);
    /* the cylinder's own normals: the angle between the ends is L / r */
    CHECK_ABS(atan2(b[0], b[2]) - atan2(b[3 * (nx - 1)], b[3 * (nx - 1) + 2]),
              L * (1 - 1.0 / nx) / r, 1e-12);
  }

  /* 4. the normals of a triangulated cylinder (r = 80 mm, bent by L/r = 86 deg) at the
   * sample points, against the analytic ones: interpolating unit node normals is
   * second order, so E (a squared angle) falls by ~16 per halving of h; a turned copy
   * gives the same E once aligned. Flat mesh against the analytic cylinder: case 3's
   * value. */
  {
    double L = 0.12, W = 0.06, r = 0.08, lo[2] = {-L / 2, -W / 2}, hi[2] = {L / 2, W / 2};
    int nx = 30, ny = 12;
    r2i2_opt_grid_points(nx, ny, lo, hi, pts);
    r2i2_opt_cylinder_normals(nx * ny, pts, r, 0, b);
    double e[3];
    for (int lvl = 0; lvl < 3; ++lvl) {
      r2i2_opt_midsurface m;
      int mx = 12 << lvl, my = 6 << lvl;
      cylinder_mesh(mx, my, L, W, r, NULL, &m);
      CHECK_OK(r2i2_opt_midsurface_normals(&m, nx * ny, pts, a, "test cylinder"));
      e[lvl] = r2i2_opt_normal_misfit(nx * ny, a, b, 0, NULL);
      printf("cylinder mesh %d x %d: E = %.4g deg^2 (RMS %.4g deg)\n", mx, my, e[lvl], sqrt(e[lvl]));
      r2i2_opt_midsurface_free(&m);
    }
    /* measured RMS 0.83, 0.28, 0.046 deg (E ratios 8.9, 36). On 12 x 6 the angle between
     * neighbouring nodes is dphi = h / r = 7.2 deg; one normal per triangle (first order)
     * would give an RMS of about dphi / sqrt(12) = 2.1 deg, so the interpolated normals
     * must do better than 0.2 dphi, and each halving must gain at least 8x in E (order
     * >= 1.5 in the angle) */
    CHECK(sqrt(e[0]) < 0.2 * (L / 12) / r * 180 / M_PI);
    CHECK(e[1] < e[0] / 8 && e[2] < e[1] / 8);
    double Q[9];
    rotation((double[3]){0, 0.6, 0.8}, 0.7, Q);
    r2i2_opt_midsurface m;
    cylinder_mesh(48, 24, L, W, r, Q, &m);
    CHECK_OK(r2i2_opt_midsurface_normals(&m, nx * ny, pts, a, "turned cylinder"));
    double et = r2i2_opt_normal_misfit(nx * ny, a, b, 1, NULL), eu = r2i2_opt_normal_misfit(nx * ny, a, b, 0, NULL);
    printf("turned cylinder 48 x 24: aligned E = %.4g (untouched %.4g), not aligned %.4g deg^2\n", et, e[2], eu);
    CHECK_REL(et, e[2], 0.05);
    CHECK(eu > 100);
    r2i2_opt_midsurface_free(&m);
    cylinder_mesh(12, 6, L, W, 0, NULL, &m);
    CHECK_OK(r2i2_opt_midsurface_normals(&m, nx * ny, pts, a, "flat"));
    double ef = r2i2_opt_normal_misfit(nx * ny, a, b, 1, NULL);
    CHECK_REL(ef, pow(180 / M_PI, 2) * L * L * (1 - 1.0 / (nx * nx)) / (12 * r * r), 1e-9);
    /* a point off the mesh is an error naming it */
    CHECK_FAILS(r2i2_opt_midsurface_normals(&m, 1, (double[2]){0.07, 0}, a, "flat"), R2I2_GEOMETRY,
                "(70, 0) mm is outside");
    r2i2_opt_midsurface_free(&m);
  }

  /* 5. fields.h5 round trip: planar coordinates, a step without and two with the
   * displacement; the reader takes the last, positions = reference + displacement */
  {
    char dir[] = "/tmp/r2i2-surface-XXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    char h5[64], xdmf[64];
    snprintf(h5, sizeof h5, "%s/fields.h5", dir);
    snprintf(xdmf, sizeof xdmf, "%s/fields.xdmf", dir);
    r2i2_opt_midsurface c;
    cylinder_mesh(6, 3, 0.12, 0.06, 0.1, NULL, &c);
    double *u = malloc((size_t)c.nnodes * 3 * sizeof *u);
    r2i2_fields *f = NULL;
    CHECK_OK(r2i2_fields_create(h5, xdmf, 2, c.nnodes, c.xy, c.ntri, c.tri, &f));
    CHECK_OK(r2i2_fields_begin_step(f, 0));
    for (int i = 0; i < c.nnodes; ++i)
      u[3 * i] = 1, u[3 * i + 1] = 2, u[3 * i + 2] = 3;
    CHECK_OK(r2i2_fields_begin_step(f, 1));
    CHECK_OK(r2i2_fields_node(f, "displacement", 3, u));
    for (int i = 0; i < c.nnodes; ++i)
      for (int k = 0; k < 3; ++k)
        u[3 * i + k] = c.x[3 * i + k] - (k < 2 ? c.xy[2 * i + k] : 0);
    CHECK_OK(r2i2_fields_begin_step(f, 2));
    CHECK_OK(r2i2_fields_node(f, "displacement", 3, u));
    CHECK_OK(r2i2_fields_close(&f));
    r2i2_opt_midsurface m;
    CHECK_OK(r2i2_opt_midsurface_read(h5, &m));
    CHECK(m.nnodes == c.nnodes && m.ntri == c.ntri);
    double dmax = 0;
    for (int i = 0; m.x && i < 3 * c.nnodes; ++i)
      dmax = fmax(dmax, fabs(m.x[i] - c.x[i]));
    for (int i = 0; m.tri && i < 3 * c.ntri; ++i)
      CHECK(m.tri[i] == c.tri[i]);
    CHECK(dmax < 1e-15);
    r2i2_opt_midsurface_free(&m);
    /* no displacement anywhere, no file, not HDF5 */
    CHECK_OK(r2i2_fields_create(h5, xdmf, 2, c.nnodes, c.xy, c.ntri, c.tri, &f));
    CHECK_OK(r2i2_fields_begin_step(f, 0));
    CHECK_OK(r2i2_fields_close(&f));
    CHECK_FAILS(r2i2_opt_midsurface_read(h5, &m), R2I2_CASE, "shape output");
    CHECK_FAILS(r2i2_opt_midsurface_read("/nonexistent/fields.h5", &m), R2I2_MISSING, "no such file");
    CHECK_FAILS(r2i2_opt_midsurface_read(xdmf, &m), R2I2_IO, "not an HDF5 file");
    remove(h5);
    remove(xdmf);
    rmdir(dir);
    free(u);
    r2i2_opt_midsurface_free(&c);
  }
  gsl_rng_free(rng);
  return check_result("test_opt_surface");
}
