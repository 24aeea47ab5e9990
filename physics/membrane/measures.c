#include "physics/membrane/measures.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"

/* Largest eigenvector of a symmetric 3x3 matrix by power iteration from a fixed start. */
static void power(const double A[3][3], const double start[3], double v[3])
{
  double x[3] = {start[0], start[1], start[2]};
  for (int it = 0; it < 200; ++it) {
    double y[3];
    for (int i = 0; i < 3; ++i)
      y[i] = A[i][0] * x[0] + A[i][1] * x[1] + A[i][2] * x[2];
    double n = sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
    if (!(n > 0))
      break;
    for (int i = 0; i < 3; ++i)
      x[i] = y[i] / n;
  }
  memcpy(v, x, sizeof x);
}

void r2i2_mem_principal_axes(int n, const double *p, double c[3], double d1[3], double d2[3])
{
  c[0] = c[1] = c[2] = 0;
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d)
      c[d] += p[3 * i + d] / n;
  double A[3][3] = {{0}};
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        A[a][b] += (p[3 * i + a] - c[a]) * (p[3 * i + b] - c[b]);
  power(A, (const double[3]){1.0, 0.37, 0.21}, d1);
  double l1 = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      l1 += d1[a] * A[a][b] * d1[b];
  double B[3][3];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      B[a][b] = A[a][b] - l1 * d1[a] * d1[b];
  power(B, (const double[3]){0.29, 1.0, 0.13}, d2);
}

static double angle_deg(const double a[3], const double b[3])
{
  double c = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  double x[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  return atan2(sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]), c) * 180.0 / M_PI;
}

int r2i2_mem_bend_measure(int nnodes, const double *xy, const double *mid, r2i2_bend_measure *b)
{
  memset(b, 0, sizeof *b);
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (int i = 0; i < nnodes; ++i) {
    x0 = fmin(x0, xy[2 * i]);
    x1 = fmax(x1, xy[2 * i]);
    y0 = fmin(y0, xy[2 * i + 1]);
    y1 = fmax(y1, xy[2 * i + 1]);
  }
  double L = x1 - x0, W = y1 - y0, yc = 0.5 * (y0 + y1), xm = 0.5 * (x0 + x1);
  double *pts = malloc((size_t)nnodes * 3 * sizeof(double));
  R2I2_CHECK(pts, R2I2_MEMORY, "cannot allocate the bend measure's %d points", nnodes);
  double dir[2][3], trans[2][3], centre[2][3];
  int rc = 0;
  for (int side = 0; side < 2; ++side) {
    double lo = side == 0 ? x0 + 0.06 * L : x1 - 0.30 * L, hi = side == 0 ? x0 + 0.30 * L : x1 - 0.06 * L;
    int n = 0;
    double inner[3] = {0}, outer[3] = {0};
    int ni = 0, no = 0;
    /* sums for the least-squares fit mid = c + gx (X - Xbar) + gy (Y - Ybar) over the band */
    double s1 = 0, sX = 0, sY = 0, sXX = 0, sXY = 0, sYY = 0, sm[3] = {0}, sXm[3] = {0}, sYm[3] = {0};
    for (int i = 0; i < nnodes; ++i) {
      double x = xy[2 * i];
      if (x < lo || x > hi)
        continue;
      double X = x - xm, Y = xy[2 * i + 1] - yc;
      s1 += 1;
      sX += X;
      sY += Y;
      sXX += X * X;
      sXY += X * Y;
      sYY += Y * Y;
      for (int d = 0; d < 3; ++d) {
        sm[d] += mid[3 * i + d];
        sXm[d] += X * mid[3 * i + d];
        sYm[d] += Y * mid[3 * i + d];
      }
      if (fabs(xy[2 * i + 1] - yc) > 0.15 * W)
        continue;
      memcpy(&pts[3 * n++], &mid[3 * i], 3 * sizeof(double));
      int out = fabs(x - xm) > 0.5 * (fabs(lo - xm) + fabs(hi - xm));
      for (int d = 0; d < 3; ++d)
        (out ? outer : inner)[d] += mid[3 * i + d];
      out ? ++no : ++ni;
    }
    if (side == 0)
      b->nleft = n;
    else
      b->nright = n;
    if (n < 3 || ni == 0 || no == 0) {
      rc = R2I2_MEM_NOT_MEASURABLE;
      break;
    }
    double c[3], d1[3], d2[3];
    r2i2_mem_principal_axes(n, pts, c, d1, d2);
    double s = 0;
    for (int d = 0; d < 3; ++d)
      s += d1[d] * (outer[d] / no - inner[d] / ni);
    for (int d = 0; d < 3; ++d)
      dir[side][d] = s < 0 ? -d1[d] : d1[d];
    /* transverse direction: the least-squares slope d(mid)/dY of the whole band (the
     * mean transverse tangent; exact for an affine map whatever the node density, and
     * (0, 1, 0) on the flat sheet) */
    double cXX = sXX - sX * sX / s1, cXY = sXY - sX * sY / s1, cYY = sYY - sY * sY / s1;
    double det = cXX * cYY - cXY * cXY;
    if (!(det > 0)) {
      rc = R2I2_MEM_NOT_MEASURABLE;
      break;
    }
    for (int d = 0; d < 3; ++d) {
      double cXm = sXm[d] - sX * sm[d] / s1, cYm = sYm[d] - sY * sm[d] / s1;
      trans[side][d] = (cXX * cYm - cXY * cXm) / det;
      centre[side][d] = sm[d] / s1;
    }
  }
  if (rc == 0) {
    b->included = angle_deg(dir[0], dir[1]);
    b->deflection = 180.0 - b->included;
    /* the rotation of the transverse tangent about the axis from the left arm's centre
     * to the right's: both tangents projected on the plane normal to that axis (an
     * in-plane turn of the arms, from shear or a bend about z, is not a twist), signed
     * right-handed about the axis */
    double ax[3], u[2][3], na2 = 0;
    for (int d = 0; d < 3; ++d) {
      ax[d] = centre[1][d] - centre[0][d];
      na2 += ax[d] * ax[d];
    }
    for (int k = 0; k < 2; ++k) {
      double ta = (trans[k][0] * ax[0] + trans[k][1] * ax[1] + trans[k][2] * ax[2]) / na2;
      for (int d = 0; d < 3; ++d)
        u[k][d] = trans[k][d] - ta * ax[d];
    }
    double cr[3] = {u[0][1] * u[1][2] - u[0][2] * u[1][1], u[0][2] * u[1][0] - u[0][0] * u[1][2],
                    u[0][0] * u[1][1] - u[0][1] * u[1][0]};
    b->twist = angle_deg(u[0], u[1]);
    b->twist_signed = cr[0] * ax[0] + cr[1] * ax[1] + cr[2] * ax[2] < 0 ? -b->twist : b->twist;
  }
  free(pts);
  return rc;
}

/* Area-weighted slope d(mid)/dX over reference x in [lo, hi], unit, oriented towards
 * increasing |X - xm| (outward). Returns 0, or -1 without area or axial extent. */
static int arm_slope(int nnodes, const double *xy, const double *w, const double *mid, double lo, double hi,
                     double xm, double g[3])
{
  double sw = 0, sx = 0, sm[3] = {0};
  for (int i = 0; i < nnodes; ++i) {
    double x = xy[2 * i];
    if (x < lo || x > hi || !(w[i] > 0))
      continue;
    sw += w[i];
    sx += w[i] * x;
    for (int d = 0; d < 3; ++d)
      sm[d] += w[i] * mid[3 * i + d];
  }
  if (!(sw > 0))
    return R2I2_MEM_NOT_MEASURABLE;
  double xb = sx / sw, sxx = 0;
  g[0] = g[1] = g[2] = 0;
  for (int i = 0; i < nnodes; ++i) {
    double x = xy[2 * i];
    if (x < lo || x > hi || !(w[i] > 0))
      continue;
    sxx += w[i] * (x - xb) * (x - xb);
    for (int d = 0; d < 3; ++d)
      g[d] += w[i] * (x - xb) * (mid[3 * i + d] - sm[d] / sw);
  }
  double n = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  if (!(sxx > 0) || !(n > 0))
    return R2I2_MEM_NOT_MEASURABLE;
  double s = xb < xm ? -1.0 : 1.0; /* the left arm points to -x */
  for (int d = 0; d < 3; ++d)
    g[d] *= s / n;
  return 0;
}

int r2i2_mem_bend_axis(int nnodes, const double *xy, int ntri, const int *tri, const double *mid, r2i2_bend_axis *b)
{
  memset(b, 0, sizeof *b);
  double x0 = INFINITY, x1 = -INFINITY;
  for (int i = 0; i < nnodes; ++i) {
    x0 = fmin(x0, xy[2 * i]);
    x1 = fmax(x1, xy[2 * i]);
  }
  double L = x1 - x0, xm = 0.5 * (x0 + x1);
  double *w = calloc((size_t)nnodes, sizeof(double));
  R2I2_CHECK(w, R2I2_MEMORY, "cannot allocate the arm-axis measure's %d weights", nnodes);
  for (int t = 0; t < ntri; ++t) {
    const int *v = &tri[3 * t];
    double A = 0.5 * fabs((xy[2 * v[1]] - xy[2 * v[0]]) * (xy[2 * v[2] + 1] - xy[2 * v[0] + 1]) -
                          (xy[2 * v[2]] - xy[2 * v[0]]) * (xy[2 * v[1] + 1] - xy[2 * v[0] + 1]));
    for (int k = 0; k < 3; ++k)
      w[v[k]] += A / 3;
  }
  /* bands as fractions of L from each end: whole arm, outer half, inner half */
  static const double band[3][2] = {{0.06, 0.30}, {0.06, 0.18}, {0.18, 0.30}};
  double g[3][2][3];
  int rc = 0;
  for (int k = 0; k < 3 && rc == 0; ++k)
    for (int side = 0; side < 2 && rc == 0; ++side) {
      double lo = side == 0 ? x0 + band[k][0] * L : x1 - band[k][1] * L;
      double hi = side == 0 ? x0 + band[k][1] * L : x1 - band[k][0] * L;
      rc = arm_slope(nnodes, xy, w, mid, lo, hi, xm, g[k][side]);
    }
  if (rc == 0) {
    b->included = angle_deg(g[0][0], g[0][1]);
    b->deflection = 180.0 - b->included;
    for (int side = 0; side < 2; ++side)
      b->arm_turn[side] = angle_deg(g[1][side], g[2][side]);
  }
  free(w);
  return rc;
}
