/* r2i2 — planar geometry: polygons, the parametric shapes of a case, and the
 * validity checks an actuator layout must pass. Everything is in metres.
 *
 * Rings are closed implicitly (the last point is not repeated). Outer rings are
 * counter-clockwise and holes clockwise after r2i2_polygon_normalize. */
#ifndef R2I2_GEOM_GEOM_H
#define R2I2_GEOM_GEOM_H

#include <stddef.h>

typedef struct {
  double x, y;
} r2i2_point;

typedef struct {
  int n;
  r2i2_point *pts;
} r2i2_ring;

typedef struct {
  r2i2_ring outer;
  int nholes;
  r2i2_ring *holes;
} r2i2_polygon;

/* A region: one or more disjoint polygons (a diamond band is one polygon with a hole). */
typedef struct {
  int n;
  r2i2_polygon *polys;
} r2i2_region;

/* An open polyline (centreline of a strip, trace, serpentine, spiral). */
typedef struct {
  int n;
  r2i2_point *pts;
} r2i2_polyline;

/* ---- memory ---- */
void r2i2_ring_free(r2i2_ring *r);
void r2i2_polygon_free(r2i2_polygon *p);
void r2i2_region_free(r2i2_region *r);
void r2i2_polyline_free(r2i2_polyline *l);
int r2i2_ring_copy(const r2i2_ring *src, r2i2_ring *dst);
int r2i2_region_copy(const r2i2_region *src, r2i2_region *dst);

/* ---- measures ---- */
double r2i2_ring_signed_area(const r2i2_ring *r);   /* > 0 counter-clockwise */
double r2i2_polygon_area(const r2i2_polygon *p);    /* outer minus holes */
double r2i2_region_area(const r2i2_region *r);
void r2i2_region_bbox(const r2i2_region *r, double lo[2], double hi[2]);
/* Orient outer rings CCW and holes CW; drop repeated consecutive points. */
void r2i2_region_normalize(r2i2_region *r);

/* ---- parametric shapes (all lengths in m, angles in rad) ----
 * Each returns R2I2_GEOMETRY with a message naming the parameter when it is
 * impossible (non-positive size, width too large for a hole, ...). */
int r2i2_shape_rectangle(r2i2_point center, double width, double height, double angle,
                         r2i2_region *out);
int r2i2_shape_polygon(int n, const r2i2_point *pts, r2i2_region *out);
/* Circle approximated by a regular polygon whose chord error is at most tol. */
int r2i2_shape_disc(r2i2_point center, double radius, double tol, r2i2_region *out);
int r2i2_shape_annulus(r2i2_point center, double r_inner, double r_outer, double tol,
                       r2i2_region *out);
/* Closed band of given width whose OUTER boundary is the polygon through the n
 * vertices (the paper's diamond heaters are given by their outer vertices). */
int r2i2_shape_band(int n, const r2i2_point *outer_vertices, double width, r2i2_region *out);
/* Straight strip from a to b of the given width (square ends). */
int r2i2_shape_strip(r2i2_point a, r2i2_point b, double width, r2i2_region *out);
/* Band of constant width around an open polyline (square ends, mitred joins). */
int r2i2_shape_polyline_band(const r2i2_polyline *centre, double width, r2i2_region *out);
/* Band whose width varies linearly between polyline vertices (widths[i] at pts[i]). */
int r2i2_shape_variable_trace(const r2i2_polyline *centre, const double *widths,
                              r2i2_region *out);
/* Centreline of a serpentine: nturns legs of given length, pitch apart, starting at
 * origin along direction angle. */
int r2i2_path_serpentine(r2i2_point origin, double leg_length, double pitch, int nlegs,
                         double angle, r2i2_polyline *out);
/* Centreline of an Archimedean spiral r = r0 + pitch*phi/(2 pi), for nturns turns,
 * sampled so the chord error is at most tol. */
int r2i2_path_spiral(r2i2_point center, double r0, double pitch, double nturns, double tol,
                     r2i2_polyline *out);

/* ---- set operations and checks (GEOS) ----
 * Outputs are normalized and must not alias an input (they are overwritten, not
 * freed). The predicates return 1 / 0 and a negative code (error recorded) when GEOS
 * fails; r2i2_region_overlap_area returns NAN then. An empty a is within anything. */
/* Union of every polygon of a and b (b may be empty): polygons overlapping inside one
 * region are dissolved too. */
int r2i2_region_union(const r2i2_region *a, const r2i2_region *b, r2i2_region *out);
int r2i2_region_difference(const r2i2_region *a, const r2i2_region *b, r2i2_region *out);
int r2i2_region_intersection(const r2i2_region *a, const r2i2_region *b, r2i2_region *out);
/* Inward (d < 0) or outward (d > 0) offset with mitred corners. */
int r2i2_region_offset(const r2i2_region *a, double d, r2i2_region *out);
/* 1 if valid; otherwise 0 and a reason ("self-intersection at (x, y) mm") in buf. */
int r2i2_region_is_valid(const r2i2_region *a, char *reason, size_t n);
/* 1 if a lies within b (boundaries may touch: b is grown by 1e-9 m for the test). */
int r2i2_region_within(const r2i2_region *a, const r2i2_region *b);
/* Area of overlap of a and b (0 when they only touch). */
double r2i2_region_overlap_area(const r2i2_region *a, const r2i2_region *b);
/* 1 if segment p-q lies within region (boundary included, tolerance tol). */
int r2i2_segment_within(r2i2_point p, r2i2_point q, const r2i2_region *a, double tol);
/* 1 if the point is inside or on the boundary. */
int r2i2_point_in_region(r2i2_point p, const r2i2_region *a);

/* Added by the geom module (not in the first contract):
 * symmetric difference (even-odd combination of rings, used for SVG nesting); */
int r2i2_region_symdifference(const r2i2_region *a, const r2i2_region *b, r2i2_region *out);
/* how far the part of a outside b reaches: the largest distance from b of a vertex of
 * a \ b, in m (0 when a lies within b) — the number quoted in layout messages; */
int r2i2_region_outside_distance(const r2i2_region *a, const r2i2_region *b, double *d);
/* the same for the segment p-q. */
int r2i2_segment_outside_distance(r2i2_point p, r2i2_point q, const r2i2_region *a,
                                  double *d);

/* The planar arrangement of linework, for meshing: the boundary rings of every region
 * and the extra segments (2 points each), noded together so that every crossing and
 * overlap becomes a shared vertex with bit-identical coordinates. faces gets every
 * bounded face (holes assigned, normalized); inner gets, as point pairs, every noded
 * piece of linework that bounds no face (segments lying inside a face, to embed). */
typedef struct {
  r2i2_region faces;
  int ninner;
  r2i2_point *inner;   /* 2*ninner */
} r2i2_arrangement;

int r2i2_arrangement_build(int nregions, const r2i2_region *const *regions, int nsegs,
                           const r2i2_point *segs, r2i2_arrangement *out);
void r2i2_arrangement_free(r2i2_arrangement *a);

/* The GEOS version string, for --version. */
const char *r2i2_geom_geos_version(void);

#endif
