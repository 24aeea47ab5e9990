/* The layout of an actuator: memory, the perimeter band, and the checks that tell a
 * user which part of a drawing cannot exist and by how much. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "geom/layout.h"

/* Overlaps below this (1e-6 mm^2) are rounding of shared edges, not overlaps. */
static const double overlap_floor = 1e-12;
/* Slack for electrode segments lying on a heater edge, m. */
static const double electrode_slack = 1e-9;

void r2i2_layout_init(r2i2_layout *L)
{
  memset(L, 0, sizeof *L);
}

void r2i2_layout_free(r2i2_layout *L)
{
  if (!L)
    return;
  r2i2_region_free(&L->outline);
  r2i2_region_free(&L->perimeter);
  for (int i = 0; i < L->nheaters; ++i) {
    r2i2_heater *h = &L->heaters[i];
    r2i2_region_free(&h->shape);
    for (int k = 0; k < h->nelectrodes; ++k)
      r2i2_region_free(&h->electrodes[k].pad);
    free(h->electrodes);
    r2i2_polyline_free(&h->centreline);
  }
  free(L->heaters);
  for (int i = 0; i < L->nseals; ++i)
    r2i2_region_free(&L->seals[i].shape);
  free(L->seals);
  r2i2_layout_init(L);
}

/* The uncut band: outline minus its inward offset by the perimeter width. */
static int perimeter_band(const r2i2_layout *L, r2i2_region *band)
{
  band->n = 0;
  band->polys = NULL;
  R2I2_CHECK(L->outline.n > 0, R2I2_GEOMETRY, "the layout has no outline");
  R2I2_CHECK(L->perimeter_width > 0 && isfinite(L->perimeter_width), R2I2_GEOMETRY,
             "perimeter width %g mm must be positive", 1e3 * L->perimeter_width);
  r2i2_region inner;
  R2I2_CALL(r2i2_region_offset(&L->outline, -L->perimeter_width, &inner));
  if (r2i2_region_area(&inner) <= 0) {
    r2i2_region_free(&inner);
    R2I2_FAIL(R2I2_GEOMETRY,
              "perimeter width %.2f mm leaves no inner area: the outline is narrower than "
              "twice the perimeter band",
              1e3 * L->perimeter_width);
  }
  int rc = r2i2_region_difference(&L->outline, &inner, band);
  r2i2_region_free(&inner);
  R2I2_CALL(rc);
  return 0;
}

/* Nearest point of the outline boundary to p and the unit normal of that edge pointing
 * into the outline (outer rings are CCW after normalization, holes CW: left is in). */
static void nearest_boundary(const r2i2_region *r, r2i2_point p, r2i2_point *c,
                             r2i2_point *inward)
{
  double best = INFINITY;
  for (int i = 0; i < r->n; ++i) {
    const r2i2_polygon *poly = &r->polys[i];
    for (int k = -1; k < poly->nholes; ++k) {
      const r2i2_ring *g = k < 0 ? &poly->outer : &poly->holes[k];
      for (int j = 0; j < g->n; ++j) {
        r2i2_point a = g->pts[j], b = g->pts[(j + 1) % g->n];
        double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
        if (l2 == 0)
          continue;
        double t = ((p.x - a.x) * dx + (p.y - a.y) * dy) / l2;
        t = t < 0 ? 0 : (t > 1 ? 1 : t);
        r2i2_point q = {a.x + t * dx, a.y + t * dy};
        double d = hypot(p.x - q.x, p.y - q.y);
        if (d < best) {
          best = d;
          *c = q;
          double l = sqrt(l2);
          *inward = (r2i2_point){-dy / l, dx / l};
        }
      }
    }
  }
}

int r2i2_layout_build_perimeter(r2i2_layout *L)
{
  r2i2_region band;
  R2I2_CALL(perimeter_band(L, &band));
  if (!L->has_inlet || L->inlet_width <= 0) {
    r2i2_region_free(&L->perimeter);
    L->perimeter = band;
    return 0;
  }
  /* cut the inlet: a strip across the band, square to the nearest outline edge */
  int rc = 0;
  r2i2_region gap = {0, NULL}, cut = {0, NULL};
  int on = r2i2_point_in_region(L->inlet, &band);
  R2I2_CALL_GOTO(rc, done, on);
  R2I2_CHECK_GOTO(rc, done, on == 1, R2I2_GEOMETRY,
                  "inlet at (%.2f, %.2f) mm is not on the perimeter band", 1e3 * L->inlet.x,
                  1e3 * L->inlet.y);
  r2i2_point c = L->inlet, in = {0, 0};
  nearest_boundary(&L->outline, L->inlet, &c, &in);
  double w = L->perimeter_width;
  r2i2_point a = {c.x - 0.5 * w * in.x, c.y - 0.5 * w * in.y};
  r2i2_point b = {c.x + 1.5 * w * in.x, c.y + 1.5 * w * in.y};
  R2I2_CALL_GOTO(rc, done, r2i2_shape_strip(a, b, L->inlet_width, &gap));
  R2I2_CALL_GOTO(rc, done, r2i2_region_difference(&band, &gap, &cut));
  r2i2_region_free(&L->perimeter);
  L->perimeter = cut;
  cut.n = 0;
  cut.polys = NULL;
done:
  r2i2_region_free(&cut);
  r2i2_region_free(&gap);
  r2i2_region_free(&band);
  return rc;
}

static const char *side_name(r2i2_side s)
{
  return s == R2I2_SIDE_TOP ? "top" : "bottom";
}

/* R2I2_GEOMETRY "<what> is not a valid polygon: <reason>" unless r is valid. */
static int check_valid(const r2i2_region *r, const char *what)
{
  char why[256];
  R2I2_CHECK(r->n > 0, R2I2_GEOMETRY, "%s is empty", what);
  int v = r2i2_region_is_valid(r, why, sizeof why);
  R2I2_CALL(v);
  R2I2_CHECK(v == 1, R2I2_GEOMETRY, "%s is not a valid polygon: %s", what, why);
  return 0;
}

/* R2I2_GEOMETRY "<what> extends D mm outside <where>" unless a lies within b. */
static int check_within(const r2i2_region *a, const r2i2_region *b, const char *what,
                        const char *where)
{
  int in = r2i2_region_within(a, b);
  R2I2_CALL(in);
  if (in == 1)
    return 0;
  double d = 0;
  R2I2_CALL(r2i2_region_outside_distance(a, b, &d));
  R2I2_FAIL(R2I2_GEOMETRY, "%s extends %.2f mm outside %s", what, 1e3 * d, where);
}

static int check_electrode(const r2i2_heater *h, const r2i2_electrode *e)
{
  char what[192];
  snprintf(what, sizeof what, "electrode '%s' of heater '%s'", e->name, h->name);
  if (e->kind == R2I2_ELECTRODE_PAD) {
    R2I2_CALL(check_valid(&e->pad, what));
    int in = r2i2_region_within(&e->pad, &h->shape);
    R2I2_CALL(in);
    if (in != 1) {
      double d = 0;
      R2I2_CALL(r2i2_region_outside_distance(&e->pad, &h->shape, &d));
      R2I2_FAIL(R2I2_GEOMETRY, "%s is not on the heater (distance %.2f mm)", what, 1e3 * d);
    }
    return 0;
  }
  int in = r2i2_segment_within(e->a, e->b, &h->shape, electrode_slack);
  R2I2_CALL(in);
  if (in != 1) {
    double d = 0;
    R2I2_CALL(r2i2_segment_outside_distance(e->a, e->b, &h->shape, &d));
    R2I2_FAIL(R2I2_GEOMETRY, "%s is not on the heater (distance %.2f mm)", what, 1e3 * d);
  }
  return 0;
}

int r2i2_layout_check(const r2i2_layout *L)
{
  r2i2_layout_fault f;
  return r2i2_layout_check_part(L, &f);
}

int r2i2_layout_check_part(const r2i2_layout *L, r2i2_layout_fault *f)
{
  char what[160];
  *f = (r2i2_layout_fault){R2I2_FAULT_OUTLINE, -1, -1};
  R2I2_CALL(check_valid(&L->outline, "outline"));
  for (int i = 0; i < L->nheaters; ++i) {
    const r2i2_heater *h = &L->heaters[i];
    *f = (r2i2_layout_fault){R2I2_FAULT_HEATER, i, -1};
    snprintf(what, sizeof what, "heater '%s'", h->name);
    R2I2_CHECK(h->side == R2I2_SIDE_TOP || h->side == R2I2_SIDE_BOTTOM, R2I2_GEOMETRY,
               "%s has no side (expected top or bottom)", what);
    R2I2_CALL(check_valid(&h->shape, what));
    R2I2_CALL(check_within(&h->shape, &L->outline, what, "the outline"));
    for (int k = 0; k < h->nelectrodes; ++k) {
      f->sub = k;
      R2I2_CALL(check_electrode(h, &h->electrodes[k]));
    }
  }
  for (int i = 0; i < L->nheaters; ++i)
    for (int j = i + 1; j < L->nheaters; ++j) {
      const r2i2_heater *a = &L->heaters[i], *b = &L->heaters[j];
      if (a->side != b->side)
        continue;
      *f = (r2i2_layout_fault){R2I2_FAULT_HEATER, j, -1};
      double ov = r2i2_region_overlap_area(&a->shape, &b->shape);
      R2I2_CHECK(!isnan(ov), r2i2_error_code() ? r2i2_error_code() : R2I2_LIBRARY,
                 "cannot intersect heaters '%s' and '%s'", a->name, b->name);
      R2I2_CHECK(ov <= overlap_floor, R2I2_GEOMETRY,
                 "heaters '%s' and '%s' on the %s side overlap by %.1f mm^2", a->name,
                 b->name, side_name(a->side), 1e6 * ov);
    }
  for (int i = 0; i < L->nseals; ++i) {
    *f = (r2i2_layout_fault){R2I2_FAULT_SEAL, i, -1};
    snprintf(what, sizeof what, "seal '%s'", L->seals[i].name);
    R2I2_CALL(check_valid(&L->seals[i].shape, what));
    R2I2_CALL(check_within(&L->seals[i].shape, &L->outline, what, "the outline"));
  }
  if (L->has_inlet) {
    *f = (r2i2_layout_fault){R2I2_FAULT_INLET, -1, -1};
    r2i2_region band;
    R2I2_CALL(perimeter_band(L, &band));
    int on = r2i2_point_in_region(L->inlet, &band);
    r2i2_region_free(&band);
    R2I2_CALL(on);
    R2I2_CHECK(on == 1, R2I2_GEOMETRY, "inlet at (%.2f, %.2f) mm is not on the perimeter band",
               1e3 * L->inlet.x, 1e3 * L->inlet.y);
    R2I2_CHECK(L->inlet_width >= 0 && isfinite(L->inlet_width), R2I2_GEOMETRY,
               "inlet width %g mm must not be negative", 1e3 * L->inlet_width);
  }
  *f = (r2i2_layout_fault){R2I2_FAULT_NONE, -1, -1};
  return 0;
}
