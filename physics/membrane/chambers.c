/* r2i2 membrane — chambers (see chambers.h and docs/membrane.md). */
#include "physics/membrane/chambers.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"

typedef struct {
  int lo, hi, tri;
} edge_key;

static int edge_cmp(const void *pa, const void *pb)
{
  const edge_key *a = pa, *b = pb;
  if (a->lo != b->lo)
    return a->lo < b->lo ? -1 : 1;
  if (a->hi != b->hi)
    return a->hi < b->hi ? -1 : 1;
  return a->tri < b->tri ? -1 : (a->tri > b->tri);
}

static int root(int *parent, int i)
{
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

void r2i2_chambers_free(r2i2_chambers *ch)
{
  if (!ch)
    return;
  free(ch->of_tri);
  free(ch->area);
  memset(ch, 0, sizeof *ch);
}

int r2i2_chambers_find(int ntri, const int *tri, const double *xy, const unsigned char *sealed, r2i2_chambers *ch)
{
  memset(ch, 0, sizeof *ch);
  size_t ne = 3 * (size_t)ntri;
  edge_key *ek = malloc(ne * sizeof *ek);
  int *parent = malloc((size_t)ntri * sizeof *parent);
  ch->of_tri = malloc((size_t)ntri * sizeof *ch->of_tri);
  if (!ek || !parent || !ch->of_tri) {
    free(ek);
    free(parent);
    r2i2_chambers_free(ch);
    R2I2_FAIL(R2I2_MEMORY, "cannot allocate the chambers of %d triangles", ntri);
  }
  for (int t = 0; t < ntri; ++t) {
    parent[t] = t;
    for (int i = 0; i < 3; ++i) {
      int a = tri[3 * t + i], b = tri[3 * t + (i + 1) % 3];
      ek[3 * t + i] = (edge_key){a < b ? a : b, a < b ? b : a, t};
    }
  }
  qsort(ek, ne, sizeof *ek, edge_cmp);
  for (size_t i = 0; i + 1 < ne; ++i) {
    if (ek[i].lo != ek[i + 1].lo || ek[i].hi != ek[i + 1].hi)
      continue;
    int t1 = ek[i].tri, t2 = ek[i + 1].tri;
    if (sealed && (sealed[t1] || sealed[t2]))
      continue;
    int r1 = root(parent, t1), r2 = root(parent, t2);
    if (r1 != r2)
      parent[r1 > r2 ? r1 : r2] = r1 < r2 ? r1 : r2; /* the lower index stays the root */
  }
  free(ek);
  /* number the chambers by their lowest triangle (the root of each set) */
  int n = 0;
  for (int t = 0; t < ntri; ++t)
    ch->of_tri[t] = -1;
  for (int t = 0; t < ntri; ++t) {
    if (sealed && sealed[t])
      continue;
    int r = root(parent, t);
    if (r == t)
      ch->of_tri[t] = n++;
    else
      ch->of_tri[t] = ch->of_tri[r];
  }
  free(parent);
  ch->n = n;
  ch->area = calloc((size_t)n + 1, sizeof *ch->area);
  if (!ch->area) {
    r2i2_chambers_free(ch);
    R2I2_FAIL(R2I2_MEMORY, "cannot allocate %d chamber areas", n);
  }
  for (int t = 0; t < ntri; ++t) {
    if (ch->of_tri[t] < 0)
      continue;
    const int *v = &tri[3 * t];
    double a2 = (xy[2 * v[1]] - xy[2 * v[0]]) * (xy[2 * v[2] + 1] - xy[2 * v[0] + 1]) -
                (xy[2 * v[2]] - xy[2 * v[0]]) * (xy[2 * v[1] + 1] - xy[2 * v[0] + 1]);
    ch->area[ch->of_tri[t]] += 0.5 * fabs(a2);
  }
  return 0;
}

int r2i2_chambers_at(const r2i2_chambers *ch, int ntri, const int *tri, const double *xy, double x, double y)
{
  int best = -1;
  double d2 = INFINITY;
  for (int t = 0; t < ntri; ++t) {
    if (ch->of_tri[t] < 0)
      continue;
    const int *v = &tri[3 * t];
    double cx = (xy[2 * v[0]] + xy[2 * v[1]] + xy[2 * v[2]]) / 3.0 - x;
    double cy = (xy[2 * v[0] + 1] + xy[2 * v[1] + 1] + xy[2 * v[2] + 1]) / 3.0 - y;
    double d = cx * cx + cy * cy;
    if (d < d2) {
      d2 = d;
      best = ch->of_tri[t];
    }
  }
  return best;
}

static double tet_volume(const double *p0, const double *p1, const double *p2)
{
  return (p0[0] * (p1[1] * p2[2] - p1[2] * p2[1]) + p0[1] * (p1[2] * p2[0] - p1[0] * p2[2]) +
          p0[2] * (p1[0] * p2[1] - p1[1] * p2[0])) /
         6.0;
}

void r2i2_chambers_volumes(const r2i2_chambers *ch, int ntri, const int *tri, const double *top, const double *bot,
                           double *V)
{
  for (int c = 0; c < ch->n; ++c)
    V[c] = 0;
  for (int t = 0; t < ntri; ++t) {
    int c = ch->of_tri[t];
    if (c < 0)
      continue;
    const int *v = &tri[3 * t];
    V[c] += tet_volume(&top[3 * v[0]], &top[3 * v[1]], &top[3 * v[2]]);
    V[c] += tet_volume(&bot[3 * v[0]], &bot[3 * v[2]], &bot[3 * v[1]]);
  }
}
