/* Parametric shapes of a case: rectangles, polygons, discs, annuli, bands, strips,
 * traces and the centrelines of serpentines and spirals. All lengths in metres.
 * Every shape comes back normalized (outer rings CCW, holes CW). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "geom/geom.h"
#include "geom/geom_private.h"

static const double pi = 3.14159265358979323846;

/* ---- small vector helpers ---- */

static r2i2_point pt(double x, double y)
{
  return (r2i2_point){x, y};
}

static r2i2_point add(r2i2_point a, r2i2_point b)
{
  return pt(a.x + b.x, a.y + b.y);
}

static r2i2_point sub(r2i2_point a, r2i2_point b)
{
  return pt(a.x - b.x, a.y - b.y);
}

static r2i2_point scale(r2i2_point a, double s)
{
  return pt(s * a.x, s * a.y);
}

static double cross(r2i2_point a, r2i2_point b)
{
  return a.x * b.y - a.y * b.x;
}

static double dot(r2i2_point a, r2i2_point b)
{
  return a.x * b.x + a.y * b.y;
}

static double norm(r2i2_point a)
{
  return hypot(a.x, a.y);
}

/* Left unit normal of direction d (|d| > 0). */
static r2i2_point left_normal(r2i2_point d)
{
  double l = norm(d);
  return pt(-d.y / l, d.x / l);
}

static int finite_point(r2i2_point p)
{
  return isfinite(p.x) && isfinite(p.y);
}

/* ---- region construction ---- */

static int ring_alloc(r2i2_ring *r, int n)
{
  r->pts = malloc((size_t)n * sizeof *r->pts);
  R2I2_CHECK(r->pts, R2I2_MEMORY, "cannot allocate a ring of %d points", n);
  r->n = n;
  return 0;
}

/* A region of one polygon without holes, taking over ring. */
static int region_of_ring(r2i2_ring ring, r2i2_region *out)
{
  out->polys = calloc(1, sizeof *out->polys);
  if (!out->polys) {
    r2i2_ring_free(&ring);
    R2I2_FAIL(R2I2_MEMORY, "cannot allocate a region");
  }
  out->n = 1;
  out->polys[0].outer = ring;
  r2i2_region_normalize(out);
  return 0;
}

static int region_of_points(int n, const r2i2_point *pts, r2i2_region *out)
{
  r2i2_ring r;
  R2I2_CALL(ring_alloc(&r, n));
  memcpy(r.pts, pts, (size_t)n * sizeof *pts);
  return region_of_ring(r, out);
}

/* ---- shapes ---- */

int r2i2_shape_rectangle(r2i2_point center, double width, double height, double angle,
                         r2i2_region *out)
{
  out->n = 0;
  out->polys = NULL;
  R2I2_CHECK(finite_point(center) && isfinite(angle), R2I2_GEOMETRY,
             "rectangle centre (%g, %g) m or angle %g rad is not finite", center.x, center.y,
             angle);
  R2I2_CHECK(width > 0 && isfinite(width), R2I2_GEOMETRY,
             "rectangle width %g m must be positive", width);
  R2I2_CHECK(height > 0 && isfinite(height), R2I2_GEOMETRY,
             "rectangle height %g m must be positive", height);
  r2i2_point u = pt(cos(angle), sin(angle)), v = pt(-u.y, u.x);
  const double sx[4] = {-0.5, 0.5, 0.5, -0.5}, sy[4] = {-0.5, -0.5, 0.5, 0.5};
  r2i2_point c[4];
  for (int i = 0; i < 4; ++i)
    c[i] = add(center, add(scale(u, sx[i] * width), scale(v, sy[i] * height)));
  return region_of_points(4, c, out);
}

int r2i2_shape_polygon(int n, const r2i2_point *pts, r2i2_region *out)
{
  out->n = 0;
  out->polys = NULL;
  R2I2_CHECK(n >= 3 && pts, R2I2_GEOMETRY, "a polygon needs at least 3 vertices, got %d", n);
  for (int i = 0; i < n; ++i)
    R2I2_CHECK(finite_point(pts[i]), R2I2_GEOMETRY, "polygon vertex %d is not finite", i + 1);
  R2I2_CALL(region_of_points(n, pts, out));
  char why[256];
  int valid = r2i2_region_is_valid(out, why, sizeof why);
  if (valid != 1) {
    r2i2_region_free(out);
    R2I2_CALL(valid);
    R2I2_FAIL(R2I2_GEOMETRY, "polygon of %d vertices is not valid: %s", n, why);
  }
  R2I2_CHECK(r2i2_region_area(out) > 0, R2I2_GEOMETRY, "polygon of %d vertices has no area", n);
  return 0;
}

/* Sides of the regular polygon inscribed in a circle of radius r whose sagitta
 * r (1 - cos(pi/n)) is at most tol (at least 8 sides). */
static int disc_sides(double r, double tol)
{
  if (tol >= r)
    return 8;
  double n = ceil(pi / acos(1 - tol / r));
  return n < 8 ? 8 : (int)n;
}

static int circle_ring(r2i2_point center, double r, int n, r2i2_ring *ring)
{
  R2I2_CALL(ring_alloc(ring, n));
  for (int i = 0; i < n; ++i) {
    double t = 2 * pi * i / n;
    ring->pts[i] = pt(center.x + r * cos(t), center.y + r * sin(t));
  }
  return 0;
}

static int check_tolerance(double tol, double r, const char *what)
{
  R2I2_CHECK(tol > 0 && isfinite(tol), R2I2_GEOMETRY,
             "%s: chord tolerance %g m must be positive", what, tol);
  R2I2_CHECK(r / tol < 1e7, R2I2_GEOMETRY,
             "%s: chord tolerance %g m is too fine for radius %g m (more than 1e7 relative)",
             what, tol, r);
  return 0;
}

int r2i2_shape_disc(r2i2_point center, double radius, double tol, r2i2_region *out)
{
  out->n = 0;
  out->polys = NULL;
  R2I2_CHECK(finite_point(center), R2I2_GEOMETRY, "disc centre is not finite");
  R2I2_CHECK(radius > 0 && isfinite(radius), R2I2_GEOMETRY,
             "disc radius %g m must be positive", radius);
  R2I2_CALL(check_tolerance(tol, radius, "disc"));
  r2i2_ring r;
  R2I2_CALL(circle_ring(center, radius, disc_sides(radius, tol), &r));
  return region_of_ring(r, out);
}

int r2i2_shape_annulus(r2i2_point center, double r_inner, double r_outer, double tol,
                       r2i2_region *out)
{
  out->n = 0;
  out->polys = NULL;
  R2I2_CHECK(finite_point(center), R2I2_GEOMETRY, "annulus centre is not finite");
  R2I2_CHECK(r_inner > 0 && isfinite(r_inner), R2I2_GEOMETRY,
             "annulus inner radius %g m must be positive", r_inner);
  R2I2_CHECK(r_outer > r_inner && isfinite(r_outer), R2I2_GEOMETRY,
             "annulus outer radius %g m must exceed the inner radius %g m", r_outer, r_inner);
  R2I2_CALL(check_tolerance(tol, r_outer, "annulus"));
  r2i2_ring outer, inner;
  R2I2_CALL(circle_ring(center, r_outer, disc_sides(r_outer, tol), &outer));
  int rc = circle_ring(center, r_inner, disc_sides(r_inner, tol), &inner);
  if (rc < 0) {
    r2i2_ring_free(&outer);
    R2I2_CALL(rc);
  }
  rc = region_of_ring(outer, out);
  if (rc < 0) {
    r2i2_ring_free(&inner);
    R2I2_CALL(rc);
  }
  out->polys[0].holes = malloc(sizeof *out->polys[0].holes);
  if (!out->polys[0].holes) {
    r2i2_ring_free(&inner);
    r2i2_region_free(out);
    R2I2_FAIL(R2I2_MEMORY, "cannot allocate the annulus hole");
  }
  out->polys[0].holes[0] = inner;
  out->polys[0].nholes = 1;
  r2i2_region_normalize(out);
  return 0;
}

/* Inward mitred offset of a CCW ring by w: vertex i is where the edges before and
 * after it, each moved left by w, meet. Returns 1 when every offset edge keeps its
 * direction (no edge collapsed), 0 otherwise; inner must hold r->n points. */
static int mitred_inner_ring(const r2i2_ring *r, double w, r2i2_ring *inner)
{
  int n = r->n;
  for (int i = 0; i < n; ++i) {
    r2i2_point p = r->pts[i];
    r2i2_point d0 = sub(p, r->pts[(i + n - 1) % n]), d1 = sub(r->pts[(i + 1) % n], p);
    r2i2_point n0 = left_normal(d0), n1 = left_normal(d1);
    double den = cross(d0, d1);
    if (fabs(den) <= 1e-12 * norm(d0) * norm(d1)) {
      inner->pts[i] = add(p, scale(n1, w)); /* straight through: no corner */
      continue;
    }
    /* p + w n0 + s d0 = p + w n1 + t d1  ->  s = w cross(n1 - n0, d1) / cross(d0, d1) */
    double s = w * cross(sub(n1, n0), d1) / den;
    inner->pts[i] = add(add(p, scale(n0, w)), scale(d0, s));
  }
  for (int i = 0; i < n; ++i) {
    r2i2_point e = sub(inner->pts[(i + 1) % n], inner->pts[i]);
    r2i2_point d = sub(r->pts[(i + 1) % n], r->pts[i]);
    if (dot(e, d) <= 0)
      return 0;
  }
  return 1;
}

/* The exact mitred hole of a simple polygon when no edge collapses and the offset
 * ring is simple (*exact = 1); otherwise *exact = 0 and hole is empty. */
static int mitred_hole(const r2i2_region *outer, double w, r2i2_region *hole, int *exact)
{
  const r2i2_ring *o = &outer->polys[0].outer;
  r2i2_ring inner;
  *exact = 0;
  hole->n = 0;
  hole->polys = NULL;
  R2I2_CALL(ring_alloc(&inner, o->n));
  if (!mitred_inner_ring(o, w, &inner)) {
    r2i2_ring_free(&inner);
    return 0;
  }
  R2I2_CALL(region_of_ring(inner, hole));
  int valid = r2i2_region_is_valid(hole, NULL, 0);
  int within = valid == 1 ? r2i2_region_within(hole, outer) : 0;
  if (valid < 0 || within < 0) {
    r2i2_region_free(hole);
    R2I2_CALL(valid < 0 ? valid : within);
  }
  *exact = valid == 1 && within == 1 && r2i2_region_area(hole) > 0;
  if (!*exact)
    r2i2_region_free(hole);
  return 0;
}

int r2i2_shape_band(int n, const r2i2_point *outer_vertices, double width, r2i2_region *out)
{
  out->n = 0;
  out->polys = NULL;
  R2I2_CHECK(width > 0 && isfinite(width), R2I2_GEOMETRY,
             "band width %g m must be positive", width);
  r2i2_region outer, hole = {0, NULL};
  R2I2_CALL(r2i2_shape_polygon(n, outer_vertices, &outer));
  int rc = 0, exact = 0;
  R2I2_CALL_GOTO(rc, done, mitred_hole(&outer, width, &hole, &exact));
  if (!exact) /* an edge collapses or the offset self-intersects: GEOS finds it */
    R2I2_CALL_GOTO(rc, done, r2i2_region_offset(&outer, -width, &hole));
  if (hole.n == 0 || r2i2_region_area(&hole) <= 0) {
    double lo[2], hi[2];
    r2i2_region_bbox(&outer, lo, hi);
    R2I2_CHECK_GOTO(rc, done, 0, R2I2_GEOMETRY,
                    "band width %.3f mm is too large for the polygon of %d vertices "
                    "(%.3f x %.3f mm): the inner hole vanishes",
                    1e3 * width, n, 1e3 * (hi[0] - lo[0]), 1e3 * (hi[1] - lo[1]));
  }
  /* the hole lies strictly inside, so the overlay keeps every coordinate exact */
  R2I2_CALL_GOTO(rc, done, r2i2_region_difference(&outer, &hole, out));
done:
  r2i2_region_free(&hole);
  r2i2_region_free(&outer);
  return rc;
}

int r2i2_shape_strip(r2i2_point a, r2i2_point b, double width, r2i2_region *out)
{
  out->n = 0;
  out->polys = NULL;
  R2I2_CHECK(finite_point(a) && finite_point(b), R2I2_GEOMETRY, "strip end is not finite");
  R2I2_CHECK(width > 0 && isfinite(width), R2I2_GEOMETRY,
             "strip width %g m must be positive", width);
  R2I2_CHECK(a.x != b.x || a.y != b.y, R2I2_GEOMETRY,
             "strip ends coincide at (%.3f, %.3f) mm", 1e3 * a.x, 1e3 * a.y);
  r2i2_point h = scale(left_normal(sub(b, a)), 0.5 * width);
  r2i2_point c[4] = {sub(a, h), sub(b, h), add(b, h), add(a, h)};
  return region_of_points(4, c, out);
}

static int check_centreline(const r2i2_polyline *l, const char *what)
{
  R2I2_CHECK(l && l->n >= 2 && l->pts, R2I2_GEOMETRY,
             "%s needs a centreline of at least 2 points, got %d", what, l ? l->n : 0);
  for (int i = 0; i < l->n; ++i)
    R2I2_CHECK(finite_point(l->pts[i]), R2I2_GEOMETRY, "%s: point %d is not finite", what,
               i + 1);
  for (int i = 0; i + 1 < l->n; ++i)
    R2I2_CHECK(l->pts[i].x != l->pts[i + 1].x || l->pts[i].y != l->pts[i + 1].y,
               R2I2_GEOMETRY, "%s: points %d and %d coincide at (%.3f, %.3f) mm", what, i + 1,
               i + 2, 1e3 * l->pts[i].x, 1e3 * l->pts[i].y);
  return 0;
}

int r2i2_shape_polyline_band(const r2i2_polyline *centre, double width, r2i2_region *out)
{
  out->n = 0;
  out->polys = NULL;
  R2I2_CALL(check_centreline(centre, "polyline band"));
  R2I2_CHECK(width > 0 && isfinite(width), R2I2_GEOMETRY,
             "polyline band width %g m must be positive", width);
  R2I2_CALL(r2i2_geos_polyline_buffer(centre, 0.5 * width, out));
  return 0;
}

/* Union of one trapezoid per segment (half widths w_i/2 at each end, square to the
 * segment) and, at each interior vertex, the bevel triangle that closes the gap on
 * the outer side of the turn. */
int r2i2_shape_variable_trace(const r2i2_polyline *centre, const double *widths,
                              r2i2_region *out)
{
  out->n = 0;
  out->polys = NULL;
  R2I2_CALL(check_centreline(centre, "variable trace"));
  int n = centre->n;
  for (int i = 0; i < n; ++i)
    R2I2_CHECK(widths && widths[i] > 0 && isfinite(widths[i]), R2I2_GEOMETRY,
               "variable trace width %g m at point %d must be positive",
               widths ? widths[i] : 0.0, i + 1);
  const r2i2_point *p = centre->pts;
  r2i2_region parts = {0, calloc((size_t)(2 * n), sizeof(r2i2_polygon))};
  R2I2_CHECK(parts.polys, R2I2_MEMORY, "cannot allocate %d trace pieces", 2 * n);
  int rc = 0;
  for (int i = 0; i + 1 < n; ++i) {
    r2i2_point nl = left_normal(sub(p[i + 1], p[i]));
    r2i2_point h0 = scale(nl, 0.5 * widths[i]), h1 = scale(nl, 0.5 * widths[i + 1]);
    r2i2_ring *r = &parts.polys[parts.n++].outer;
    R2I2_CALL_GOTO(rc, done, ring_alloc(r, 4));
    r->pts[0] = sub(p[i], h0);
    r->pts[1] = sub(p[i + 1], h1);
    r->pts[2] = add(p[i + 1], h1);
    r->pts[3] = add(p[i], h0);
  }
  for (int i = 1; i + 1 < n; ++i) {
    r2i2_point d0 = sub(p[i], p[i - 1]), d1 = sub(p[i + 1], p[i]);
    double turn = cross(d0, d1) / (norm(d0) * norm(d1));
    if (fabs(turn) < 1e-12)
      continue; /* straight through: the trapezoids already meet */
    double side = turn > 0 ? -1 : 1; /* the outer side is right of a left turn */
    double h = 0.5 * widths[i] * side;
    r2i2_ring *r = &parts.polys[parts.n++].outer;
    R2I2_CALL_GOTO(rc, done, ring_alloc(r, 3));
    r->pts[0] = p[i];
    r->pts[1] = add(p[i], scale(left_normal(d0), h));
    r->pts[2] = add(p[i], scale(left_normal(d1), h));
  }
  r2i2_region_normalize(&parts);
  R2I2_CALL_GOTO(rc, done, r2i2_region_union(&parts, &(r2i2_region){0, NULL}, out));
done:
  r2i2_region_free(&parts);
  return rc;
}

/* ---- centrelines ---- */

static int polyline_alloc(r2i2_polyline *l, int n)
{
  l->pts = malloc((size_t)n * sizeof *l->pts);
  R2I2_CHECK(l->pts, R2I2_MEMORY, "cannot allocate a polyline of %d points", n);
  l->n = n;
  return 0;
}

/* Legs k = 0..nlegs-1 run along u (odd legs back), leg k sits k*pitch to the left. */
int r2i2_path_serpentine(r2i2_point origin, double leg_length, double pitch, int nlegs,
                         double angle, r2i2_polyline *out)
{
  out->n = 0;
  out->pts = NULL;
  R2I2_CHECK(finite_point(origin) && isfinite(angle), R2I2_GEOMETRY,
             "serpentine origin or angle is not finite");
  R2I2_CHECK(leg_length > 0 && isfinite(leg_length), R2I2_GEOMETRY,
             "serpentine leg length %g m must be positive", leg_length);
  R2I2_CHECK(pitch > 0 && isfinite(pitch), R2I2_GEOMETRY,
             "serpentine pitch %g m must be positive", pitch);
  R2I2_CHECK(nlegs >= 1 && nlegs <= 1000000, R2I2_GEOMETRY,
             "serpentine needs between 1 and 1e6 legs, got %d", nlegs);
  r2i2_point u = pt(cos(angle), sin(angle)), v = pt(-u.y, u.x);
  R2I2_CALL(polyline_alloc(out, 2 * nlegs));
  for (int k = 0; k < nlegs; ++k) {
    r2i2_point base = add(origin, scale(v, k * pitch));
    r2i2_point s = k % 2 ? add(base, scale(u, leg_length)) : base;
    r2i2_point e = k % 2 ? base : add(base, scale(u, leg_length));
    out->pts[2 * k] = s;
    out->pts[2 * k + 1] = e;
  }
  return 0;
}

/* Curvature of r = r0 + b phi at radius r: (r^2 + 2 b^2) / (r^2 + b^2)^{3/2}. */
static double spiral_curvature(double r, double b)
{
  return (r * r + 2 * b * b) / pow(r * r + b * b, 1.5);
}

/* Steps in phi chosen so that the sagitta kappa ds^2 / 8 stays at most tol/2, with the
 * curvature taken at the inner end of the step (curvature falls with r). */
int r2i2_path_spiral(r2i2_point center, double r0, double pitch, double nturns, double tol,
                     r2i2_polyline *out)
{
  out->n = 0;
  out->pts = NULL;
  R2I2_CHECK(finite_point(center), R2I2_GEOMETRY, "spiral centre is not finite");
  R2I2_CHECK(r0 >= 0 && isfinite(r0), R2I2_GEOMETRY,
             "spiral start radius %g m must not be negative", r0);
  R2I2_CHECK(pitch > 0 && isfinite(pitch), R2I2_GEOMETRY,
             "spiral pitch %g m must be positive", pitch);
  R2I2_CHECK(nturns > 0 && nturns <= 1e4, R2I2_GEOMETRY,
             "spiral needs between 0 and 1e4 turns, got %g", nturns);
  double rmax = r0 + pitch * nturns;
  R2I2_CALL(check_tolerance(tol, rmax, "spiral"));
  double b = pitch / (2 * pi), phi_end = 2 * pi * nturns;
  int cap = 1024, n = 0;
  R2I2_CALL(polyline_alloc(out, cap));
  double phi = 0;
  for (;;) {
    double r = r0 + b * phi;
    if (n == cap) {
      r2i2_point *grown = realloc(out->pts, 2 * (size_t)cap * sizeof *grown);
      if (!grown) {
        r2i2_polyline_free(out);
        R2I2_FAIL(R2I2_MEMORY, "cannot grow the spiral to %d points", 2 * cap);
      }
      out->pts = grown;
      cap *= 2;
    }
    out->pts[n++] = pt(center.x + r * cos(phi), center.y + r * sin(phi));
    if (phi >= phi_end)
      break;
    double ds = sqrt(4 * tol / spiral_curvature(r, b));
    double dphi = fmin(ds / hypot(r, b), pi / 8);
    phi = phi + dphi >= phi_end - 1e-9 * dphi ? phi_end : phi + dphi;
  }
  out->n = n;
  return 0;
}
