/* The one file that talks to GEOS (reentrant C API).
 *
 * Every public function opens its own GEOSContextHandle_t, so there is no global state
 * and calls from different threads never share a context. GEOS errors and notices are
 * captured by per-call handlers into a buffer on the caller's stack and turned into
 * R2I2_LIBRARY errors that quote them. Regions go to GEOS as (multi)polygons and come
 * back as normalized r2i2_region (outer rings CCW, holes CW); lines and points that an
 * operation may produce are dropped. An output region must not alias an input. */
#include <geos_c.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "geom/geom.h"
#include "geom/geom_private.h"

enum { GEOS_MSG = 512 };

/* Mitre ratio limit for offsets: corners sharper than about 11 degrees get bevelled. */
static const double mitre_limit = 10.0;
/* Slack for "lies within": boundaries that touch up to rounding still count. */
static const double within_slack = 1e-9;

typedef struct {
  GEOSContextHandle_t h;
  char error[GEOS_MSG];
  char notice[GEOS_MSG];
} geos_ctx;

static void on_error(const char *message, void *data)
{
  geos_ctx *c = data;
  snprintf(c->error, sizeof c->error, "%s", message);
}

static void on_notice(const char *message, void *data)
{
  geos_ctx *c = data;
  snprintf(c->notice, sizeof c->notice, "%s", message);
}

static int ctx_open(geos_ctx *c)
{
  c->error[0] = c->notice[0] = '\0';
  c->h = GEOS_init_r();
  R2I2_CHECK(c->h, R2I2_LIBRARY, "cannot create a GEOS context");
  GEOSContext_setErrorMessageHandler_r(c->h, on_error, c);
  GEOSContext_setNoticeMessageHandler_r(c->h, on_notice, c);
  return 0;
}

static void ctx_close(geos_ctx *c)
{
  if (c->h)
    GEOS_finish_r(c->h);
  c->h = NULL;
}

/* Record a GEOS failure of operation what, quoting GEOS's own words. */
static int ctx_fail(const geos_ctx *c, const char *what)
{
  const char *msg = c->error[0] ? c->error : (c->notice[0] ? c->notice : "no message");
  R2I2_FAIL(R2I2_LIBRARY, "GEOS %s failed: %s", what, msg);
}

/* ---- r2i2 -> GEOS ---- */

static GEOSGeometry *ring_to_geos(geos_ctx *c, const r2i2_ring *r)
{
  if (r->n < 3) {
    snprintf(c->error, sizeof c->error, "a ring has %d points (need at least 3)", r->n);
    return NULL;
  }
  GEOSCoordSequence *s = GEOSCoordSeq_create_r(c->h, (unsigned)r->n + 1, 2);
  if (!s)
    return NULL;
  for (int i = 0; i <= r->n; ++i) {
    const r2i2_point *p = &r->pts[i % r->n];
    GEOSCoordSeq_setXY_r(c->h, s, (unsigned)i, p->x, p->y);
  }
  return GEOSGeom_createLinearRing_r(c->h, s);
}

static GEOSGeometry *polygon_to_geos(geos_ctx *c, const r2i2_polygon *p)
{
  GEOSGeometry *shell = ring_to_geos(c, &p->outer);
  if (!shell)
    return NULL;
  GEOSGeometry **holes = NULL;
  if (p->nholes > 0) {
    holes = calloc((size_t)p->nholes, sizeof *holes);
    if (!holes) {
      GEOSGeom_destroy_r(c->h, shell);
      return NULL;
    }
  }
  for (int k = 0; k < p->nholes; ++k) {
    holes[k] = ring_to_geos(c, &p->holes[k]);
    if (!holes[k]) {
      for (int j = 0; j < k; ++j)
        GEOSGeom_destroy_r(c->h, holes[j]);
      free(holes);
      GEOSGeom_destroy_r(c->h, shell);
      return NULL;
    }
  }
  GEOSGeometry *g = GEOSGeom_createPolygon_r(c->h, shell, holes, (unsigned)p->nholes);
  free(holes);
  return g;
}

/* A collection of the polygons of up to two regions (b may be NULL), as type. */
static GEOSGeometry *polys_to_geos(geos_ctx *c, const r2i2_region *a, const r2i2_region *b,
                                   int type)
{
  int n = a->n + (b ? b->n : 0);
  if (n == 0)
    return GEOSGeom_createEmptyPolygon_r(c->h);
  GEOSGeometry **parts = calloc((size_t)n, sizeof *parts);
  if (!parts)
    return NULL;
  for (int i = 0; i < n; ++i) {
    const r2i2_polygon *p = i < a->n ? &a->polys[i] : &b->polys[i - a->n];
    parts[i] = polygon_to_geos(c, p);
    if (!parts[i]) {
      for (int j = 0; j < i; ++j)
        GEOSGeom_destroy_r(c->h, parts[j]);
      free(parts);
      return NULL;
    }
  }
  GEOSGeometry *g;
  if (n == 1 && type == GEOS_MULTIPOLYGON)
    g = parts[0];
  else
    g = GEOSGeom_createCollection_r(c->h, type, parts, (unsigned)n);
  free(parts);
  return g;
}

static GEOSGeometry *region_to_geos(geos_ctx *c, const r2i2_region *a)
{
  return polys_to_geos(c, a, NULL, GEOS_MULTIPOLYGON);
}

/* ---- GEOS -> r2i2 ---- */

static int ring_from_geos(geos_ctx *c, const GEOSGeometry *g, r2i2_ring *r)
{
  r->n = 0;
  r->pts = NULL;
  const GEOSCoordSequence *s = GEOSGeom_getCoordSeq_r(c->h, g);
  unsigned size = 0;
  if (!s || !GEOSCoordSeq_getSize_r(c->h, s, &size))
    return ctx_fail(c, "reading a ring");
  if (size < 2)
    return 0;
  int n = (int)size - 1; /* GEOS repeats the first point */
  r->pts = malloc((size_t)n * sizeof *r->pts);
  R2I2_CHECK(r->pts, R2I2_MEMORY, "cannot allocate a ring of %d points", n);
  for (int i = 0; i < n; ++i)
    GEOSCoordSeq_getXY_r(c->h, s, (unsigned)i, &r->pts[i].x, &r->pts[i].y);
  r->n = n;
  return 0;
}

static int polygon_from_geos(geos_ctx *c, const GEOSGeometry *g, r2i2_polygon *p)
{
  memset(p, 0, sizeof *p);
  R2I2_CALL(ring_from_geos(c, GEOSGetExteriorRing_r(c->h, g), &p->outer));
  int nh = GEOSGetNumInteriorRings_r(c->h, g);
  if (nh > 0) {
    p->holes = calloc((size_t)nh, sizeof *p->holes);
    R2I2_CHECK(p->holes, R2I2_MEMORY, "cannot allocate %d holes", nh);
    p->nholes = nh;
    for (int k = 0; k < nh; ++k)
      R2I2_CALL(ring_from_geos(c, GEOSGetInteriorRingN_r(c->h, g, k), &p->holes[k]));
  }
  return 0;
}

static int count_polygons(geos_ctx *c, const GEOSGeometry *g)
{
  int t = GEOSGeomTypeId_r(c->h, g);
  if (t == GEOS_POLYGON)
    return GEOSisEmpty_r(c->h, g) == 1 ? 0 : 1;
  if (t == GEOS_MULTIPOLYGON || t == GEOS_GEOMETRYCOLLECTION) {
    int n = 0, m = GEOSGetNumGeometries_r(c->h, g);
    for (int i = 0; i < m; ++i)
      n += count_polygons(c, GEOSGetGeometryN_r(c->h, g, i));
    return n;
  }
  return 0;
}

static int fill_polygons(geos_ctx *c, const GEOSGeometry *g, r2i2_region *out)
{
  int t = GEOSGeomTypeId_r(c->h, g);
  if (t == GEOS_POLYGON) {
    if (GEOSisEmpty_r(c->h, g) == 1)
      return 0;
    R2I2_CALL(polygon_from_geos(c, g, &out->polys[out->n++]));
  } else if (t == GEOS_MULTIPOLYGON || t == GEOS_GEOMETRYCOLLECTION) {
    int m = GEOSGetNumGeometries_r(c->h, g);
    for (int i = 0; i < m; ++i)
      R2I2_CALL(fill_polygons(c, GEOSGetGeometryN_r(c->h, g, i), out));
  }
  return 0;
}

static int region_from_geos(geos_ctx *c, const GEOSGeometry *g, r2i2_region *out)
{
  out->n = 0;
  out->polys = NULL;
  int n = count_polygons(c, g);
  if (n == 0)
    return 0;
  out->polys = calloc((size_t)n, sizeof *out->polys);
  R2I2_CHECK(out->polys, R2I2_MEMORY, "cannot allocate a region of %d polygons", n);
  int rc = fill_polygons(c, g, out);
  if (rc < 0) {
    out->n = n; /* free every slot, filled or not (calloc'd) */
    r2i2_region_free(out);
    R2I2_CALL(rc);
  }
  r2i2_region_normalize(out);
  return 0;
}

/* ---- set operations ---- */

typedef GEOSGeometry *(*geos_binary_op)(GEOSContextHandle_t, const GEOSGeometry *,
                                        const GEOSGeometry *);

static int region_binary(const r2i2_region *a, const r2i2_region *b, geos_binary_op op,
                         const char *name, r2i2_region *out)
{
  geos_ctx c;
  GEOSGeometry *ga = NULL, *gb = NULL, *gr = NULL;
  int rc = 0;
  out->n = 0;
  out->polys = NULL;
  R2I2_CALL(ctx_open(&c));
  ga = region_to_geos(&c, a);
  gb = ga ? region_to_geos(&c, b) : NULL;
  if (!gb) {
    rc = ctx_fail(&c, "conversion of a region");
    goto done;
  }
  gr = op(c.h, ga, gb);
  if (!gr) {
    rc = ctx_fail(&c, name);
    goto done;
  }
  R2I2_CALL_GOTO(rc, done, region_from_geos(&c, gr, out));
done:
  if (gr)
    GEOSGeom_destroy_r(c.h, gr);
  if (gb)
    GEOSGeom_destroy_r(c.h, gb);
  if (ga)
    GEOSGeom_destroy_r(c.h, ga);
  ctx_close(&c);
  return rc;
}

/* The union dissolves every polygon of a and b together (they may overlap each other
 * inside one region, as the pieces of a variable-width trace do); b may be empty. */
int r2i2_region_union(const r2i2_region *a, const r2i2_region *b, r2i2_region *out)
{
  geos_ctx c;
  GEOSGeometry *g = NULL, *gr = NULL;
  int rc = 0;
  out->n = 0;
  out->polys = NULL;
  R2I2_CALL(ctx_open(&c));
  g = polys_to_geos(&c, a, b, GEOS_GEOMETRYCOLLECTION);
  if (!g) {
    rc = ctx_fail(&c, "conversion of a region");
    goto done;
  }
  gr = GEOSUnaryUnion_r(c.h, g);
  if (!gr) {
    rc = ctx_fail(&c, "union");
    goto done;
  }
  R2I2_CALL_GOTO(rc, done, region_from_geos(&c, gr, out));
done:
  if (gr)
    GEOSGeom_destroy_r(c.h, gr);
  if (g)
    GEOSGeom_destroy_r(c.h, g);
  ctx_close(&c);
  return rc;
}

int r2i2_region_difference(const r2i2_region *a, const r2i2_region *b, r2i2_region *out)
{
  return region_binary(a, b, GEOSDifference_r, "difference", out);
}

int r2i2_region_intersection(const r2i2_region *a, const r2i2_region *b, r2i2_region *out)
{
  return region_binary(a, b, GEOSIntersection_r, "intersection", out);
}

int r2i2_region_symdifference(const r2i2_region *a, const r2i2_region *b, r2i2_region *out)
{
  return region_binary(a, b, GEOSSymDifference_r, "symmetric difference", out);
}

/* Buffer of g by d with mitred joins and flat caps; NULL on failure. */
static GEOSGeometry *mitre_buffer(geos_ctx *c, const GEOSGeometry *g, double d)
{
  return GEOSBufferWithStyle_r(c->h, g, d, 8, GEOSBUF_CAP_FLAT, GEOSBUF_JOIN_MITRE,
                               mitre_limit);
}

/* Mitred buffer of g by d, converted to a region (what names the operation in errors). */
static int buffer_to_region(geos_ctx *c, const GEOSGeometry *g, double d, const char *what, r2i2_region *out)
{
  GEOSGeometry *gr = mitre_buffer(c, g, d);
  if (!gr)
    return ctx_fail(c, what);
  int rc = region_from_geos(c, gr, out);
  GEOSGeom_destroy_r(c->h, gr);
  return rc;
}

int r2i2_region_offset(const r2i2_region *a, double d, r2i2_region *out)
{
  geos_ctx c;
  GEOSGeometry *g = NULL;
  int rc = 0;
  out->n = 0;
  out->polys = NULL;
  R2I2_CHECK(isfinite(d), R2I2_GEOMETRY, "offset distance %g m is not a finite number", d);
  R2I2_CALL(ctx_open(&c));
  g = region_to_geos(&c, a);
  if (!g) {
    rc = ctx_fail(&c, "conversion of a region");
    goto done;
  }
  rc = buffer_to_region(&c, g, d, "offset", out);
done:
  if (g)
    GEOSGeom_destroy_r(c.h, g);
  ctx_close(&c);
  return rc;
}

int r2i2_geos_polyline_buffer(const r2i2_polyline *l, double half_width, r2i2_region *out)
{
  geos_ctx c;
  GEOSGeometry *g = NULL;
  int rc = 0;
  out->n = 0;
  out->polys = NULL;
  R2I2_CALL(ctx_open(&c));
  GEOSCoordSequence *s = GEOSCoordSeq_create_r(c.h, (unsigned)l->n, 2);
  if (s) {
    for (int i = 0; i < l->n; ++i)
      GEOSCoordSeq_setXY_r(c.h, s, (unsigned)i, l->pts[i].x, l->pts[i].y);
    g = GEOSGeom_createLineString_r(c.h, s);
  }
  if (!g) {
    rc = ctx_fail(&c, "conversion of a polyline");
    goto done;
  }
  rc = buffer_to_region(&c, g, half_width, "buffer of a polyline", out);
done:
  if (g)
    GEOSGeom_destroy_r(c.h, g);
  ctx_close(&c);
  return rc;
}

/* ---- predicates and measures ---- */

/* Lower-case the first letter of a GEOS reason ("Self-intersection" -> "self-..."). */
static void lower_first(char *s)
{
  if (s[0] >= 'A' && s[0] <= 'Z')
    s[0] = (char)(s[0] - 'A' + 'a');
}

/* Returns 1 valid, 0 invalid (reason written), negative on a GEOS failure. */
int r2i2_region_is_valid(const r2i2_region *a, char *reason, size_t n)
{
  char dummy[1];
  if (!reason || n == 0) {
    reason = dummy;
    n = sizeof dummy;
  }
  reason[0] = '\0';
  for (int i = 0; i < a->n; ++i) {
    const r2i2_polygon *p = &a->polys[i];
    for (int k = -1; k < p->nholes; ++k) {
      const r2i2_ring *r = k < 0 ? &p->outer : &p->holes[k];
      if (r->n < 3) {
        snprintf(reason, n, "%s of polygon %d has %d points (need at least 3)",
                 k < 0 ? "outer ring" : "a hole", i + 1, r->n);
        return 0;
      }
      for (int j = 0; j < r->n; ++j)
        if (!isfinite(r->pts[j].x) || !isfinite(r->pts[j].y)) {
          snprintf(reason, n, "point %d of polygon %d is not finite", j + 1, i + 1);
          return 0;
        }
    }
  }
  geos_ctx c;
  R2I2_CALL(ctx_open(&c));
  int rc;
  GEOSGeometry *g = region_to_geos(&c, a);
  if (!g) {
    rc = ctx_fail(&c, "conversion of a region");
    ctx_close(&c);
    return rc;
  }
  char *why = NULL;
  GEOSGeometry *where = NULL;
  char v = GEOSisValidDetail_r(c.h, g, 0, &why, &where);
  if (v == 1) {
    rc = 1;
  } else if (v == 0) {
    rc = 0;
    char text[GEOS_MSG];
    snprintf(text, sizeof text, "%s", why ? why : "invalid geometry");
    lower_first(text);
    double x = 0, y = 0;
    if (where && GEOSGeomGetX_r(c.h, where, &x) == 1 && GEOSGeomGetY_r(c.h, where, &y) == 1)
      snprintf(reason, n, "%s at (%.2f, %.2f) mm", text, 1e3 * x, 1e3 * y);
    else
      snprintf(reason, n, "%s", text);
  } else {
    rc = ctx_fail(&c, "validity check");
  }
  if (why)
    GEOSFree_r(c.h, why);
  if (where)
    GEOSGeom_destroy_r(c.h, where);
  GEOSGeom_destroy_r(c.h, g);
  ctx_close(&c);
  return rc;
}

/* 1 if b, grown by slack, covers a; 0 if not; negative on failure. a is NULL-free. */
static int covers_with_slack(geos_ctx *c, const GEOSGeometry *b, const GEOSGeometry *a,
                             double slack)
{
  GEOSGeometry *bb = slack > 0 ? mitre_buffer(c, b, slack) : GEOSGeom_clone_r(c->h, b);
  if (!bb)
    return ctx_fail(c, "buffer");
  char v = GEOSCovers_r(c->h, bb, a);
  GEOSGeom_destroy_r(c->h, bb);
  if (v == 2)
    return ctx_fail(c, "covers test");
  return v ? 1 : 0;
}

/* 1 if a lies within b up to within_slack; 0 if not; negative on failure. An empty a
 * lies within anything. */
int r2i2_region_within(const r2i2_region *a, const r2i2_region *b)
{
  if (a->n == 0)
    return 1;
  geos_ctx c;
  R2I2_CALL(ctx_open(&c));
  int rc;
  GEOSGeometry *ga = region_to_geos(&c, a);
  GEOSGeometry *gb = ga ? region_to_geos(&c, b) : NULL;
  if (!gb)
    rc = ctx_fail(&c, "conversion of a region");
  else
    rc = covers_with_slack(&c, gb, ga, within_slack);
  if (gb)
    GEOSGeom_destroy_r(c.h, gb);
  if (ga)
    GEOSGeom_destroy_r(c.h, ga);
  ctx_close(&c);
  return rc;
}

/* NAN (with the error recorded) when GEOS fails. */
double r2i2_region_overlap_area(const r2i2_region *a, const r2i2_region *b)
{
  r2i2_region x;
  if (r2i2_region_intersection(a, b, &x) < 0)
    return NAN;
  double area = r2i2_region_area(&x);
  r2i2_region_free(&x);
  return area;
}

static GEOSGeometry *segment_to_geos(geos_ctx *c, r2i2_point p, r2i2_point q)
{
  GEOSCoordSequence *s = GEOSCoordSeq_create_r(c->h, 2, 2);
  if (!s)
    return NULL;
  GEOSCoordSeq_setXY_r(c->h, s, 0, p.x, p.y);
  GEOSCoordSeq_setXY_r(c->h, s, 1, q.x, q.y);
  if (p.x == q.x && p.y == q.y) {
    GEOSCoordSeq_destroy_r(c->h, s);
    return GEOSGeom_createPointFromXY_r(c->h, p.x, p.y);
  }
  return GEOSGeom_createLineString_r(c->h, s);
}

/* 1 within, 0 not, negative on failure. */
int r2i2_segment_within(r2i2_point p, r2i2_point q, const r2i2_region *a, double tol)
{
  geos_ctx c;
  R2I2_CALL(ctx_open(&c));
  int rc;
  GEOSGeometry *gl = segment_to_geos(&c, p, q);
  GEOSGeometry *ga = gl ? region_to_geos(&c, a) : NULL;
  if (!ga)
    rc = ctx_fail(&c, "conversion of a segment or region");
  else
    rc = covers_with_slack(&c, ga, gl, tol > 0 ? tol : 0);
  if (ga)
    GEOSGeom_destroy_r(c.h, ga);
  if (gl)
    GEOSGeom_destroy_r(c.h, gl);
  ctx_close(&c);
  return rc;
}

/* 1 inside or on the boundary, 0 outside, negative on failure. */
int r2i2_point_in_region(r2i2_point p, const r2i2_region *a)
{
  return r2i2_segment_within(p, p, a, 0);
}

/* Largest distance from b of a coordinate of g (recursing through collections). */
static int max_vertex_distance(geos_ctx *c, const GEOSGeometry *g,
                               const GEOSPreparedGeometry *b, double *d)
{
  int t = GEOSGeomTypeId_r(c->h, g);
  if (t == GEOS_POLYGON) {
    if (GEOSisEmpty_r(c->h, g) == 1)
      return 0;
    R2I2_CALL(max_vertex_distance(c, GEOSGetExteriorRing_r(c->h, g), b, d));
    int nh = GEOSGetNumInteriorRings_r(c->h, g);
    for (int k = 0; k < nh; ++k)
      R2I2_CALL(max_vertex_distance(c, GEOSGetInteriorRingN_r(c->h, g, k), b, d));
    return 0;
  }
  if (t == GEOS_LINESTRING || t == GEOS_LINEARRING || t == GEOS_POINT) {
    if (GEOSisEmpty_r(c->h, g) == 1)
      return 0;
    const GEOSCoordSequence *s = GEOSGeom_getCoordSeq_r(c->h, g);
    unsigned size = 0;
    if (!s || !GEOSCoordSeq_getSize_r(c->h, s, &size))
      return ctx_fail(c, "reading coordinates");
    for (unsigned i = 0; i < size; ++i) {
      double x, y, dist;
      GEOSCoordSeq_getXY_r(c->h, s, i, &x, &y);
      GEOSGeometry *pt = GEOSGeom_createPointFromXY_r(c->h, x, y);
      if (!pt)
        return ctx_fail(c, "creating a point");
      int ok = GEOSPreparedDistance_r(c->h, b, pt, &dist);
      GEOSGeom_destroy_r(c->h, pt);
      if (!ok)
        return ctx_fail(c, "distance");
      *d = fmax(*d, dist);
    }
    return 0;
  }
  int m = GEOSGetNumGeometries_r(c->h, g);
  for (int i = 0; i < m; ++i)
    R2I2_CALL(max_vertex_distance(c, GEOSGetGeometryN_r(c->h, g, i), b, d));
  return 0;
}

/* ga is consumed. */
static int outside_distance(geos_ctx *c, GEOSGeometry *ga, const r2i2_region *b, double *d)
{
  int rc = 0;
  GEOSGeometry *gb = NULL, *diff = NULL;
  const GEOSPreparedGeometry *pb = NULL;
  *d = 0;
  gb = ga ? region_to_geos(c, b) : NULL;
  if (!gb) {
    rc = ctx_fail(c, "conversion of a region");
    goto done;
  }
  diff = GEOSDifference_r(c->h, ga, gb);
  pb = diff ? GEOSPrepare_r(c->h, gb) : NULL;
  if (!pb) {
    rc = ctx_fail(c, "difference");
    goto done;
  }
  R2I2_CALL_GOTO(rc, done, max_vertex_distance(c, diff, pb, d));
done:
  if (pb)
    GEOSPreparedGeom_destroy_r(c->h, pb);
  if (diff)
    GEOSGeom_destroy_r(c->h, diff);
  if (gb)
    GEOSGeom_destroy_r(c->h, gb);
  if (ga)
    GEOSGeom_destroy_r(c->h, ga);
  return rc;
}

int r2i2_region_outside_distance(const r2i2_region *a, const r2i2_region *b, double *d)
{
  geos_ctx c;
  R2I2_CALL(ctx_open(&c));
  int rc = outside_distance(&c, region_to_geos(&c, a), b, d);
  ctx_close(&c);
  return rc;
}

int r2i2_segment_outside_distance(r2i2_point p, r2i2_point q, const r2i2_region *a,
                                  double *d)
{
  geos_ctx c;
  R2I2_CALL(ctx_open(&c));
  int rc = outside_distance(&c, segment_to_geos(&c, p, q), a, d);
  ctx_close(&c);
  return rc;
}

const char *r2i2_geom_geos_version(void)
{
  return GEOSversion();
}

/* ---- planar arrangement ---- */

/* Input vertices closer than this (m) are one vertex: gmsh's geometric tolerance (1e-7 of
 * the millimetre model units, src/mesh/mesh.c), far below any feature (0.1 mm and up),
 * far above the round-off between two spellings of one point (an SVG vertex 26 * 0.001
 * and a case's "26 mm" = 26 / 1000 differ by 3.5e-18 m). Left apart, such a pair is a
 * sliver edge gmsh meshes with a 0-degree triangle or cannot recover at all. */
#define WELD_TOL 1e-10

typedef struct {
  r2i2_point p;   /* as given */
  r2i2_point to;  /* the vertex it is welded to (itself when none is near) */
} weld_pt;

typedef struct {
  weld_pt *v;
  size_t n;
} weld_table;

static int cmp_weld(const void *a, const void *b)
{
  const r2i2_point *p = &((const weld_pt *)a)->p, *q = &((const weld_pt *)b)->p;
  if (p->x != q->x)
    return p->x < q->x ? -1 : 1;
  return p->y < q->y ? -1 : p->y > q->y;
}

/* Sort the points, then weld each to the first earlier one within WELD_TOL (which is
 * itself welded to none), so that the result does not depend on the input order. */
static void weld_build(weld_table *w)
{
  qsort(w->v, w->n, sizeof *w->v, cmp_weld);
  for (size_t i = 0; i < w->n; ++i) {
    w->v[i].to = w->v[i].p;
    for (size_t j = i; j-- > 0 && w->v[i].p.x - w->v[j].p.x <= WELD_TOL;) {
      const weld_pt *o = &w->v[j];
      if (o->to.x == o->p.x && o->to.y == o->p.y && hypot(w->v[i].p.x - o->p.x, w->v[i].p.y - o->p.y) <= WELD_TOL) {
        w->v[i].to = o->p;
        break;
      }
    }
  }
}

static r2i2_point weld(const weld_table *w, r2i2_point p)
{
  weld_pt key = {p, p};
  const weld_pt *hit = w->n ? bsearch(&key, w->v, w->n, sizeof *w->v, cmp_weld) : NULL;
  return hit ? hit->to : p;
}

static GEOSGeometry *ring_as_line(geos_ctx *c, const r2i2_ring *r, const weld_table *w)
{
  GEOSCoordSequence *s = GEOSCoordSeq_create_r(c->h, (unsigned)r->n + 1, 2);
  if (!s)
    return NULL;
  unsigned k = 0;
  for (int i = 0; i <= r->n; ++i) {
    r2i2_point p = weld(w, r->pts[i % r->n]), last;
    if (k > 0 && GEOSCoordSeq_getXY_r(c->h, s, k - 1, &last.x, &last.y) && last.x == p.x && last.y == p.y)
      continue; /* two vertices welded into one */
    GEOSCoordSeq_setXY_r(c->h, s, k++, p.x, p.y);
  }
  if (k < 4) { /* fewer than 3 distinct vertices left */
    GEOSCoordSeq_destroy_r(c->h, s);
    return NULL;
  }
  if (k < (unsigned)r->n + 1) { /* shorter after welding: copy into a sequence of its size */
    GEOSCoordSequence *t = GEOSCoordSeq_create_r(c->h, k, 2);
    if (!t) {
      GEOSCoordSeq_destroy_r(c->h, s);
      return NULL;
    }
    for (unsigned i = 0; i < k; ++i) {
      double x, y;
      GEOSCoordSeq_getXY_r(c->h, s, i, &x, &y);
      GEOSCoordSeq_setXY_r(c->h, t, i, x, y);
    }
    GEOSCoordSeq_destroy_r(c->h, s);
    s = t;
  }
  return GEOSGeom_createLineString_r(c->h, s);
}

/* Append the 2-point pieces of every line string in g to out (growing it). */
static int take_pieces(geos_ctx *c, const GEOSGeometry *g, r2i2_arrangement *out, int *cap)
{
  int t = GEOSGeomTypeId_r(c->h, g);
  if (t == GEOS_MULTILINESTRING || t == GEOS_GEOMETRYCOLLECTION) {
    int m = GEOSGetNumGeometries_r(c->h, g);
    for (int i = 0; i < m; ++i)
      R2I2_CALL(take_pieces(c, GEOSGetGeometryN_r(c->h, g, i), out, cap));
    return 0;
  }
  if (t != GEOS_LINESTRING)
    return 0;
  const GEOSCoordSequence *s = GEOSGeom_getCoordSeq_r(c->h, g);
  unsigned size = 0;
  if (!s || !GEOSCoordSeq_getSize_r(c->h, s, &size))
    return ctx_fail(c, "reading linework");
  for (unsigned i = 0; i + 1 < size; ++i) {
    if (out->ninner == *cap) {
      int ncap = *cap ? 2 * *cap : 64;
      r2i2_point *p = realloc(out->inner, 2 * (size_t)ncap * sizeof *p);
      R2I2_CHECK(p, R2I2_MEMORY, "cannot allocate %d inner segments", ncap);
      out->inner = p;
      *cap = ncap;
    }
    r2i2_point *q = &out->inner[2 * out->ninner++];
    GEOSCoordSeq_getXY_r(c->h, s, i, &q[0].x, &q[0].y);
    GEOSCoordSeq_getXY_r(c->h, s, i + 1, &q[1].x, &q[1].y);
  }
  return 0;
}

int r2i2_arrangement_build(int nregions, const r2i2_region *const *regions, int nsegs,
                           const r2i2_point *segs, r2i2_arrangement *out)
{
  memset(out, 0, sizeof *out);
  int nlines = nsegs;
  for (int r = 0; r < nregions; ++r)
    for (int i = 0; i < regions[r]->n; ++i)
      nlines += 1 + regions[r]->polys[i].nholes;
  R2I2_CHECK(nlines > 0, R2I2_GEOMETRY, "nothing to arrange: no region and no segment");
  geos_ctx c;
  R2I2_CALL(ctx_open(&c));
  int rc = 0, cap = 0, k = 0;
  GEOSGeometry *all = NULL, *noded = NULL, *faces = NULL, *cuts = NULL, *dangles = NULL,
               *invalid = NULL;
  GEOSGeometry **lines = calloc((size_t)nlines, sizeof *lines);
  weld_table w = {NULL, 2 * (size_t)nsegs};
  for (int r = 0; r < nregions; ++r)
    for (int i = 0; i < regions[r]->n; ++i) {
      const r2i2_polygon *p = &regions[r]->polys[i];
      for (int h = -1; h < p->nholes; ++h)
        w.n += (size_t)(h < 0 ? p->outer.n : p->holes[h].n);
    }
  w.v = malloc((w.n ? w.n : 1) * sizeof *w.v);
  R2I2_CHECK_GOTO(rc, done, lines && w.v, R2I2_MEMORY, "cannot allocate %d line strings", nlines);
  w.n = 0;
  for (int r = 0; r < nregions; ++r)
    for (int i = 0; i < regions[r]->n; ++i) {
      const r2i2_polygon *p = &regions[r]->polys[i];
      for (int h = -1; h < p->nholes; ++h) {
        const r2i2_ring *ring = h < 0 ? &p->outer : &p->holes[h];
        for (int j = 0; j < ring->n; ++j)
          w.v[w.n++].p = ring->pts[j];
      }
    }
  for (int s = 0; s < 2 * nsegs; ++s)
    w.v[w.n++].p = segs[s];
  weld_build(&w);
  for (int r = 0; r < nregions; ++r)
    for (int i = 0; i < regions[r]->n; ++i) {
      const r2i2_polygon *p = &regions[r]->polys[i];
      for (int h = -1; h < p->nholes; ++h) {
        const r2i2_ring *ring = h < 0 ? &p->outer : &p->holes[h];
        R2I2_CHECK_GOTO(rc, done, ring->n >= 3, R2I2_GEOMETRY,
                        "a ring of %d points cannot bound a region", ring->n);
        lines[k] = ring_as_line(&c, ring, &w);
        if (!lines[k++]) {
          rc = ctx_fail(&c, "building linework (a ring of vertices closer than 1e-10 m?)");
          goto done;
        }
      }
    }
  for (int s = 0; s < nsegs; ++s) {
    lines[k] = segment_to_geos(&c, weld(&w, segs[2 * s]), weld(&w, segs[2 * s + 1]));
    if (!lines[k++]) {
      rc = ctx_fail(&c, "building linework");
      goto done;
    }
  }
  all = GEOSGeom_createCollection_r(c.h, GEOS_MULTILINESTRING, lines, (unsigned)nlines);
  if (!all) {
    rc = ctx_fail(&c, "collecting linework");
    goto done;
  }
  free(lines); /* now owned by all */
  lines = NULL;
  /* the union nodes the linework: every crossing and overlap becomes a vertex */
  noded = GEOSUnaryUnion_r(c.h, all);
  if (!noded) {
    rc = ctx_fail(&c, "noding linework");
    goto done;
  }
  faces = GEOSPolygonize_full_r(c.h, noded, &cuts, &dangles, &invalid);
  if (!faces) {
    rc = ctx_fail(&c, "polygonize");
    goto done;
  }
  R2I2_CALL_GOTO(rc, done, region_from_geos(&c, faces, &out->faces));
  if (cuts)
    R2I2_CALL_GOTO(rc, done, take_pieces(&c, cuts, out, &cap));
  if (dangles)
    R2I2_CALL_GOTO(rc, done, take_pieces(&c, dangles, out, &cap));
done:
  free(w.v);
  if (lines) {
    for (int i = 0; i < k; ++i)
      if (lines[i])
        GEOSGeom_destroy_r(c.h, lines[i]);
    free(lines);
  }
  GEOSGeometry *owned[] = {all, noded, faces, cuts, dangles, invalid};
  for (size_t i = 0; i < sizeof owned / sizeof owned[0]; ++i)
    if (owned[i])
      GEOSGeom_destroy_r(c.h, owned[i]);
  ctx_close(&c);
  if (rc < 0)
    r2i2_arrangement_free(out);
  return rc;
}

void r2i2_arrangement_free(r2i2_arrangement *a)
{
  if (!a)
    return;
  r2i2_region_free(&a->faces);
  free(a->inner);
  a->inner = NULL;
  a->ninner = 0;
}
