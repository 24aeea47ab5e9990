/* r2i2 membrane — discrete Gaussian curvature (see curvature.h). */
#include "physics/membrane/curvature.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"

typedef struct {
  int lo, hi;
} edge;

static int edge_cmp(const void *pa, const void *pb)
{
  const edge *a = pa, *b = pb;
  if (a->lo != b->lo)
    return a->lo < b->lo ? -1 : 1;
  return a->hi < b->hi ? -1 : (a->hi > b->hi);
}

static void sub(const double *a, const double *b, double *c)
{
  for (int d = 0; d < 3; ++d)
    c[d] = a[d] - b[d];
}

static double dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static double cross_norm(const double *a, const double *b)
{
  double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  return sqrt(dot(c, c));
}

int r2i2_mem_boundary_nodes(int nnodes, int ntri, const int *tri, unsigned char *bnd)
{
  size_t ne = 3 * (size_t)ntri;
  edge *ed = malloc((ne + 1) * sizeof *ed);
  R2I2_CHECK(ed, R2I2_MEMORY, "cannot allocate the %zu edges of %d triangles", ne, ntri);
  memset(bnd, 0, (size_t)nnodes);
  for (int t = 0; t < ntri; ++t)
    for (int i = 0; i < 3; ++i) {
      int a = tri[3 * t + i], b = tri[3 * t + (i + 1) % 3];
      ed[3 * t + i] = (edge){a < b ? a : b, a < b ? b : a};
    }
  qsort(ed, ne, sizeof *ed, edge_cmp);
  for (size_t i = 0; i < ne;) {
    size_t j = i + 1;
    while (j < ne && ed[j].lo == ed[i].lo && ed[j].hi == ed[i].hi)
      ++j;
    if (j - i == 1)
      bnd[ed[i].lo] = bnd[ed[i].hi] = 1;
    i = j;
  }
  free(ed);
  return 0;
}

int r2i2_mem_gaussian_curvature(int nnodes, int ntri, const int *tri, const double *x, double *K,
                                r2i2_curvature_stats *st)
{
  double *angle = calloc((size_t)nnodes + 1, sizeof *angle), *area = calloc((size_t)nnodes + 1, sizeof *area);
  unsigned char *bnd = calloc((size_t)nnodes + 1, 1), *used = calloc((size_t)nnodes + 1, 1);
  if (!angle || !area || !bnd || !used || r2i2_mem_boundary_nodes(nnodes, ntri, tri, bnd) < 0) {
    free(angle);
    free(area);
    free(bnd);
    free(used);
    R2I2_FAIL(R2I2_MEMORY, "cannot allocate the curvature of %d nodes", nnodes);
  }
  /* angles and mixed areas (Meyer et al. 2003, Fig. 4) */
  for (int t = 0; t < ntri; ++t) {
    const int *v = &tri[3 * t];
    double e[3][3]; /* e[i]: edge opposite vertex i, from v[i+1] to v[i+2] */
    double th[3], len2[3];
    for (int i = 0; i < 3; ++i) {
      sub(&x[3 * v[(i + 2) % 3]], &x[3 * v[(i + 1) % 3]], e[i]);
      len2[i] = dot(e[i], e[i]);
    }
    double a2 = 0;
    for (int i = 0; i < 3; ++i) {
      double u[3], w[3];
      sub(&x[3 * v[(i + 1) % 3]], &x[3 * v[i]], u);
      sub(&x[3 * v[(i + 2) % 3]], &x[3 * v[i]], w);
      double cn = cross_norm(u, w);
      th[i] = atan2(cn, dot(u, w));
      a2 = cn;
    }
    double at = 0.5 * a2;
    int obtuse = -1;
    for (int i = 0; i < 3; ++i)
      if (th[i] > 0.5 * M_PI)
        obtuse = i;
    for (int i = 0; i < 3; ++i) {
      angle[v[i]] += th[i];
      used[v[i]] = 1;
      double ai;
      if (obtuse < 0) {
        /* Voronoi: 1/8 (|PR|^2 cot Q + |PQ|^2 cot R) */
        int q = (i + 1) % 3, r = (i + 2) % 3;
        ai = 0.125 * (len2[q] / tan(th[q]) + len2[r] / tan(th[r]));
      } else {
        ai = obtuse == i ? 0.5 * at : 0.25 * at;
      }
      area[v[i]] += ai;
    }
  }
  r2i2_curvature_stats s = {INFINITY, -INFINITY, 0, 0, 0, 0, 0};
  for (int i = 0; i < nnodes; ++i) {
    K[i] = 0;
    if (!used[i])
      continue;
    if (bnd[i]) {
      s.boundary_turn += M_PI - angle[i];
      continue;
    }
    double def = 2.0 * M_PI - angle[i];
    K[i] = area[i] > 0 ? def / area[i] : 0.0;
    s.integral += def;
    s.area += area[i];
    s.mean_abs += fabs(def);
    s.min = fmin(s.min, K[i]);
    s.max = fmax(s.max, K[i]);
    s.ninterior++;
  }
  s.mean_abs = s.area > 0 ? s.mean_abs / s.area : 0.0;
  if (s.ninterior == 0)
    s.min = s.max = 0;
  free(angle);
  free(area);
  free(bnd);
  free(used);
  if (st)
    *st = s;
  return 0;
}
