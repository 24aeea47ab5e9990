/* Polygon memory and measures (no GEOS needed here). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "geom/geom.h"

void r2i2_ring_free(r2i2_ring *r)
{
  if (!r)
    return;
  free(r->pts);
  r->pts = NULL;
  r->n = 0;
}

void r2i2_polygon_free(r2i2_polygon *p)
{
  if (!p)
    return;
  r2i2_ring_free(&p->outer);
  for (int i = 0; i < p->nholes; ++i)
    r2i2_ring_free(&p->holes[i]);
  free(p->holes);
  p->holes = NULL;
  p->nholes = 0;
}

void r2i2_region_free(r2i2_region *r)
{
  if (!r)
    return;
  for (int i = 0; i < r->n; ++i)
    r2i2_polygon_free(&r->polys[i]);
  free(r->polys);
  r->polys = NULL;
  r->n = 0;
}

void r2i2_polyline_free(r2i2_polyline *l)
{
  if (!l)
    return;
  free(l->pts);
  l->pts = NULL;
  l->n = 0;
}

int r2i2_ring_copy(const r2i2_ring *src, r2i2_ring *dst)
{
  dst->n = 0;
  dst->pts = NULL;
  if (src->n == 0)
    return 0;
  dst->pts = malloc((size_t)src->n * sizeof *dst->pts);
  R2I2_CHECK(dst->pts, R2I2_MEMORY, "cannot allocate a ring of %d points", src->n);
  memcpy(dst->pts, src->pts, (size_t)src->n * sizeof *dst->pts);
  dst->n = src->n;
  return 0;
}

static int polygon_copy(const r2i2_polygon *src, r2i2_polygon *dst)
{
  memset(dst, 0, sizeof *dst);
  R2I2_CALL(r2i2_ring_copy(&src->outer, &dst->outer));
  if (src->nholes) {
    dst->holes = calloc((size_t)src->nholes, sizeof *dst->holes);
    R2I2_CHECK(dst->holes, R2I2_MEMORY, "cannot allocate %d holes", src->nholes);
    dst->nholes = src->nholes;
    for (int i = 0; i < src->nholes; ++i)
      R2I2_CALL(r2i2_ring_copy(&src->holes[i], &dst->holes[i]));
  }
  return 0;
}

int r2i2_region_copy(const r2i2_region *src, r2i2_region *dst)
{
  dst->n = 0;
  dst->polys = NULL;
  if (src->n == 0)
    return 0;
  dst->polys = calloc((size_t)src->n, sizeof *dst->polys);
  R2I2_CHECK(dst->polys, R2I2_MEMORY, "cannot allocate a region of %d polygons", src->n);
  dst->n = src->n;
  for (int i = 0; i < src->n; ++i) {
    int rc = polygon_copy(&src->polys[i], &dst->polys[i]);
    if (rc < 0) {
      r2i2_region_free(dst);
      R2I2_CALL(rc);
    }
  }
  return 0;
}

double r2i2_ring_signed_area(const r2i2_ring *r)
{
  double a = 0;
  for (int i = 0; i < r->n; ++i) {
    const r2i2_point *p = &r->pts[i], *q = &r->pts[(i + 1) % r->n];
    a += p->x * q->y - q->x * p->y;
  }
  return 0.5 * a;
}

double r2i2_polygon_area(const r2i2_polygon *p)
{
  double a = fabs(r2i2_ring_signed_area(&p->outer));
  for (int i = 0; i < p->nholes; ++i)
    a -= fabs(r2i2_ring_signed_area(&p->holes[i]));
  return a;
}

double r2i2_region_area(const r2i2_region *r)
{
  double a = 0;
  for (int i = 0; i < r->n; ++i)
    a += r2i2_polygon_area(&r->polys[i]);
  return a;
}

void r2i2_region_bbox(const r2i2_region *r, double lo[2], double hi[2])
{
  lo[0] = lo[1] = INFINITY;
  hi[0] = hi[1] = -INFINITY;
  for (int i = 0; i < r->n; ++i) {
    const r2i2_ring *o = &r->polys[i].outer;
    for (int k = 0; k < o->n; ++k) {
      lo[0] = fmin(lo[0], o->pts[k].x);
      lo[1] = fmin(lo[1], o->pts[k].y);
      hi[0] = fmax(hi[0], o->pts[k].x);
      hi[1] = fmax(hi[1], o->pts[k].y);
    }
  }
}

static void ring_orient(r2i2_ring *r, int ccw)
{
  /* drop repeated consecutive points, including a repeated closing point */
  int m = 0;
  for (int i = 0; i < r->n; ++i)
    if (m == 0 || r->pts[i].x != r->pts[m - 1].x || r->pts[i].y != r->pts[m - 1].y)
      r->pts[m++] = r->pts[i];
  while (m > 1 && r->pts[m - 1].x == r->pts[0].x && r->pts[m - 1].y == r->pts[0].y)
    --m;
  r->n = m;
  if ((r2i2_ring_signed_area(r) > 0) != (ccw != 0)) {
    for (int i = 0, j = r->n - 1; i < j; ++i, --j) {
      r2i2_point t = r->pts[i];
      r->pts[i] = r->pts[j];
      r->pts[j] = t;
    }
  }
}

void r2i2_region_normalize(r2i2_region *r)
{
  for (int i = 0; i < r->n; ++i) {
    ring_orient(&r->polys[i].outer, 1);
    for (int k = 0; k < r->polys[i].nholes; ++k)
      ring_orient(&r->polys[i].holes[k], 0);
  }
}
