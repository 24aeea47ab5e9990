/* r2i2 electrothermal — temperatures at points between the nodes (P2: the quadratic
 * field of the state itself; P1: the recovery below).
 *
 * Linear interpolation of the P1 field loses the curvature between nodes: at the centre of
 * a heated trace (T'' ~ m^2 theta, m = sqrt(H/G) ~ 300 1/m) a point 0.25 mm from the nearest
 * node reads 0.5-0.8 K low, more than the nodal error of the solution itself. A probe
 * therefore fits a quadratic by least squares to the nodes of the patch around the
 * triangle holding the point (its vertices and their neighbours, 10-20 nodes) and
 * evaluates it there (recovery in the manner of Zienkiewicz and Zhu): exact for
 * quadratics, so its error is the solution's own O(h^2) error without the interpolation
 * error on top. */
#include <math.h>
#include <string.h>

#include "core/error.h"
#include "mesh/locate.h"
#include "physics/electrothermal/et_private.h"

enum { PATCH_MAX = 96 };

/* Solve the 6 x 6 system A x = b in place (partial pivoting); 0 when it is singular. */
static int solve6(double A[6][6], double b[6])
{
  for (int c = 0; c < 6; ++c) {
    int p = c;
    for (int r = c + 1; r < 6; ++r)
      if (fabs(A[r][c]) > fabs(A[p][c]))
        p = r;
    if (!(fabs(A[p][c]) > 1e-14))
      return 0;
    if (p != c) {
      for (int k = 0; k < 6; ++k) {
        double t = A[c][k];
        A[c][k] = A[p][k];
        A[p][k] = t;
      }
      double t = b[c];
      b[c] = b[p];
      b[p] = t;
    }
    for (int r = c + 1; r < 6; ++r) {
      double f = A[r][c] / A[c][c];
      for (int k = c; k < 6; ++k)
        A[r][k] -= f * A[c][k];
      b[r] -= f * b[c];
    }
  }
  for (int c = 5; c >= 0; --c) {
    for (int k = c + 1; k < 6; ++k)
      b[c] -= A[c][k] * b[k];
    b[c] /= A[c][c];
  }
  return 1;
}

/* P2: the quadratic field itself (the vertex and edge dofs of state y) at the point. */
static double p2_value(const r2i2_et *et, const double *y, int tri, double l1, double l2)
{
  double l[3] = {1 - l1 - l2, l1, l2}, v = 0;
  const int *d = &et->tdof[6 * tri];
  for (int k = 0; k < 3; ++k)
    v += l[k] * (2 * l[k] - 1) * y[d[k]] + 4 * l[k] * l[(k + 1) % 3] * y[d[3 + k]];
  return v;
}

double et_field_value(const r2i2_et *et, const double *y, const double *T, int tri, const double bary[3])
{
  if (et->npe == 6)
    return p2_value(et, y, tri, bary[1], bary[2]);
  const int *v = &et->m->tri[3 * tri];
  return bary[0] * T[v[0]] + bary[1] * T[v[1]] + bary[2] * T[v[2]];
}

double et_point_value(const r2i2_et *et, const double *T, int tri, double px, double py)
{
  const r2i2_mesh *m = et->m;
  const int *v = &m->tri[3 * tri];
  if (et->npe == 6) {
    double x0 = m->xy[2 * v[0]], y0 = m->xy[2 * v[0] + 1];
    double x1 = m->xy[2 * v[1]] - x0, y1 = m->xy[2 * v[1] + 1] - y0;
    double x2 = m->xy[2 * v[2]] - x0, y2 = m->xy[2 * v[2] + 1] - y0;
    double d = x1 * y2 - x2 * y1, qx = px - x0, qy = py - y0;
    return p2_value(et, et->y, tri, (qx * y2 - x2 * qy) / d, (x1 * qy - qx * y1) / d);
  }
  int patch[PATCH_MAX], np = 0;
  for (int k = 0; k < 3; ++k)
    for (int p = et->rowptr[v[k]]; p < et->rowptr[v[k] + 1] && np < PATCH_MAX; ++p) {
      int j = et->colind[p], seen = 0;
      for (int q = 0; q < np && !seen; ++q)
        seen = patch[q] == j;
      if (!seen)
        patch[np++] = j;
    }
  /* the P1 value, the answer when the fit is not determined */
  double x0 = m->xy[2 * v[0]], y0 = m->xy[2 * v[0] + 1];
  double x1 = m->xy[2 * v[1]] - x0, y1 = m->xy[2 * v[1] + 1] - y0;
  double x2 = m->xy[2 * v[2]] - x0, y2 = m->xy[2 * v[2] + 1] - y0;
  double d = x1 * y2 - x2 * y1, qx = px - x0, qy = py - y0;
  double l1 = (qx * y2 - x2 * qy) / d, l2 = (x1 * qy - qx * y1) / d;
  double linear = (1 - l1 - l2) * T[v[0]] + l1 * T[v[1]] + l2 * T[v[2]];
  if (np < 8)
    return linear;
  double s = sqrt(fabs(d)), A[6][6] = {{0}}, b[6] = {0};
  for (int q = 0; q < np; ++q) {
    int j = patch[q];
    double u = (m->xy[2 * j] - px) / s, w = (m->xy[2 * j + 1] - py) / s;
    double phi[6] = {1, u, w, u * u, u * w, w * w};
    for (int r = 0; r < 6; ++r) {
      b[r] += phi[r] * T[j];
      for (int c = 0; c < 6; ++c)
        A[r][c] += phi[r] * phi[c];
    }
  }
  return solve6(A, b) ? b[0] : linear;
}

int r2i2_et_probe(const r2i2_et *et, double x, double y, double *T)
{
  r2i2_locator *loc = NULL;
  R2I2_CALL(r2i2_locator_create(et->m, &loc));
  double bary[3];
  int t = r2i2_locator_find(loc, x, y, bary);
  r2i2_locator_destroy(&loc);
  R2I2_CHECK(t >= 0, R2I2_USAGE, "the point (%.4g, %.4g) mm is outside the mesh", 1e3 * x, 1e3 * y);
  *T = et_point_value(et, et->temperature, t, x, y);
  return 0;
}
