#include "mesh/locate.h"

#include <math.h>
#include <stdlib.h>

#include "core/error.h"

struct r2i2_locator {
  const r2i2_mesh *m;
  double x0, y0, cell;
  int nx, ny;
  int *start;   /* nx*ny + 1 */
  int *tris;
};

static void tri_box(const r2i2_mesh *m, int t, double lo[2], double hi[2])
{
  lo[0] = lo[1] = INFINITY;
  hi[0] = hi[1] = -INFINITY;
  for (int k = 0; k < 3; ++k) {
    const double *p = &m->xy[2 * m->tri[3 * t + k]];
    lo[0] = fmin(lo[0], p[0]);
    lo[1] = fmin(lo[1], p[1]);
    hi[0] = fmax(hi[0], p[0]);
    hi[1] = fmax(hi[1], p[1]);
  }
}

static int clampi(int v, int lo, int hi) { return v < lo ? lo : v > hi ? hi : v; }

int r2i2_locator_create(const r2i2_mesh *m, r2i2_locator **out)
{
  *out = NULL;
  R2I2_CHECK(m && m->ntri > 0, R2I2_INTERNAL, "cannot locate points in an empty mesh");
  r2i2_locator *L = calloc(1, sizeof *L);
  R2I2_CHECK(L, R2I2_MEMORY, "cannot allocate a point locator");
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (int i = 0; i < m->nnodes; ++i) {
    lo[0] = fmin(lo[0], m->xy[2 * i]);
    lo[1] = fmin(lo[1], m->xy[2 * i + 1]);
    hi[0] = fmax(hi[0], m->xy[2 * i]);
    hi[1] = fmax(hi[1], m->xy[2 * i + 1]);
  }
  /* about two triangles per bucket */
  double area = (hi[0] - lo[0]) * (hi[1] - lo[1]);
  L->m = m;
  L->cell = sqrt(2.0 * area / m->ntri);
  L->x0 = lo[0];
  L->y0 = lo[1];
  L->nx = (int)((hi[0] - lo[0]) / L->cell) + 1;
  L->ny = (int)((hi[1] - lo[1]) / L->cell) + 1;
  size_t nb = (size_t)L->nx * (size_t)L->ny;
  L->start = calloc(nb + 1, sizeof *L->start);
  int rc = 0;
  R2I2_CHECK_GOTO(rc, fail, L->start, R2I2_MEMORY, "cannot allocate %zu locator buckets", nb);
  /* count, then fill (two passes over the triangles) */
  for (int pass = 0; pass < 2; ++pass) {
    for (int t = 0; t < m->ntri; ++t) {
      double a[2], b[2];
      tri_box(m, t, a, b);
      int i0 = clampi((int)((a[0] - L->x0) / L->cell), 0, L->nx - 1);
      int i1 = clampi((int)((b[0] - L->x0) / L->cell), 0, L->nx - 1);
      int j0 = clampi((int)((a[1] - L->y0) / L->cell), 0, L->ny - 1);
      int j1 = clampi((int)((b[1] - L->y0) / L->cell), 0, L->ny - 1);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          size_t k = (size_t)j * (size_t)L->nx + (size_t)i;
          if (pass == 0)
            L->start[k + 1]++;
          else
            L->tris[L->start[k]++] = t;
        }
    }
    if (pass == 0) {
      for (size_t k = 0; k < nb; ++k)
        L->start[k + 1] += L->start[k];
      L->tris = malloc((size_t)(L->start[nb] > 0 ? L->start[nb] : 1) * sizeof *L->tris);
      R2I2_CHECK_GOTO(rc, fail, L->tris, R2I2_MEMORY, "cannot allocate the locator lists");
    }
  }
  /* the fill pass advanced start[k] to the end of bucket k: shift back */
  for (size_t k = nb; k > 0; --k)
    L->start[k] = L->start[k - 1];
  L->start[0] = 0;
  *out = L;
  return 0;
fail:
  r2i2_locator_destroy(&L);
  return rc;
}

void r2i2_locator_destroy(r2i2_locator **loc)
{
  if (!loc || !*loc)
    return;
  free((*loc)->start);
  free((*loc)->tris);
  free(*loc);
  *loc = NULL;
}

int r2i2_locator_find(const r2i2_locator *L, double x, double y, double bary[3])
{
  int i = (int)floor((x - L->x0) / L->cell), j = (int)floor((y - L->y0) / L->cell);
  if (i < 0 || j < 0 || i >= L->nx || j >= L->ny)
    return -1;
  size_t k = (size_t)j * (size_t)L->nx + (size_t)i;
  const r2i2_mesh *m = L->m;
  for (int q = L->start[k]; q < L->start[k + 1]; ++q) {
    int t = L->tris[q];
    const double *a = &m->xy[2 * m->tri[3 * t]], *b = &m->xy[2 * m->tri[3 * t + 1]],
                 *c = &m->xy[2 * m->tri[3 * t + 2]];
    double det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
    double l1 = ((x - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (y - a[1])) / det;
    double l2 = ((b[0] - a[0]) * (y - a[1]) - (x - a[0]) * (b[1] - a[1])) / det;
    double l0 = 1 - l1 - l2, tol = -1e-12;
    if (l0 >= tol && l1 >= tol && l2 >= tol) {
      bary[0] = l0;
      bary[1] = l1;
      bary[2] = l2;
      return t;
    }
  }
  return -1;
}

/* the point of segment a-b nearest to p, as the parameter along it */
static double segment_param(const double *a, const double *b, double x, double y)
{
  double ex = b[0] - a[0], ey = b[1] - a[1], l2 = ex * ex + ey * ey;
  double s = l2 > 0 ? ((x - a[0]) * ex + (y - a[1]) * ey) / l2 : 0.0;
  return s < 0 ? 0 : s > 1 ? 1 : s;
}

int r2i2_locator_nearest(const r2i2_locator *L, double x, double y, double bary[3])
{
  int t = r2i2_locator_find(L, x, y, bary);
  if (t >= 0)
    return t;
  const r2i2_mesh *m = L->m;
  double best = INFINITY;
  for (int q = 0; q < m->ntri; ++q)
    for (int e = 0; e < 3; ++e) {
      int ia = m->tri[3 * q + e], ib = m->tri[3 * q + (e + 1) % 3];
      const double *a = &m->xy[2 * ia], *b = &m->xy[2 * ib];
      double s = segment_param(a, b, x, y);
      double dx = a[0] + s * (b[0] - a[0]) - x, dy = a[1] + s * (b[1] - a[1]) - y, d2 = dx * dx + dy * dy;
      if (d2 < best) {
        best = d2;
        t = q;
        bary[e] = 1.0 - s;
        bary[(e + 1) % 3] = s;
        bary[(e + 2) % 3] = 0.0;
      }
    }
  return t;
}

int r2i2_locator_sample(const r2i2_locator *L, const double *f, double x, double y, double *value)
{
  double w[3];
  int t = r2i2_locator_find(L, x, y, w);
  if (t < 0)
    return -1;
  const int *v = &L->m->tri[3 * t];
  *value = w[0] * f[v[0]] + w[1] * f[v[1]] + w[2] * f[v[2]];
  return 0;
}
