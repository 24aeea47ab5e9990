/* Areas of parametric shapes against closed forms (verification).
 * Polygons, rectangles, bands, strips and traces have exact areas: their vertices
 * carry only rounding error, so 1e-12 relative is a rounding bound with a margin of
 * ~1e3 over double precision. Discs and annuli are compared with the area of the
 * regular polygon they are, n/2 r^2 sin(2 pi/n), and with pi r^2 within the chord bound. */
#include <math.h>

#include "check.h"
#include "geom/geom.h"

static const double pi = 3.14159265358979323846;

static void rectangle_area(void)
{
  r2i2_region r;
  CHECK_OK(r2i2_shape_rectangle((r2i2_point){0.0123, -0.0071}, 0.0237, 0.0113, 0.3, &r));
  CHECK_REL(r2i2_region_area(&r), 0.0237 * 0.0113, 1e-12);
  CHECK(r.n == 1 && r.polys[0].outer.n == 4 && r.polys[0].nholes == 0);
  CHECK(r2i2_ring_signed_area(&r.polys[0].outer) > 0); /* CCW */
  /* bbox of a rectangle rotated by 0.3 rad: half extents (w cos + h sin)/2, (w sin + h cos)/2 */
  double lo[2], hi[2];
  r2i2_region_bbox(&r, lo, hi);
  CHECK_REL(hi[0] - lo[0], 0.0237 * cos(0.3) + 0.0113 * sin(0.3), 1e-12);
  CHECK_REL(hi[1] - lo[1], 0.0237 * sin(0.3) + 0.0113 * cos(0.3), 1e-12);
  r2i2_region_free(&r);
}

static void polygon_area(void)
{
  /* L-shape given clockwise: 30x10 plus 10x10 mm = 400 mm^2 */
  const r2i2_point l[6] = {{0, 0},       {0, 0.02},     {0.01, 0.02},
                           {0.01, 0.01}, {0.03, 0.01},  {0.03, 0}};
  r2i2_region r;
  CHECK_OK(r2i2_shape_polygon(6, l, &r));
  CHECK_REL(r2i2_region_area(&r), 4e-4, 1e-12);
  CHECK_REL(r2i2_ring_signed_area(&r.polys[0].outer), 4e-4, 1e-12); /* made CCW */
  r2i2_region_free(&r);
}

static double regular_polygon_area(int n, double r)
{
  return 0.5 * n * r * r * sin(2 * pi / n);
}

static void disc_area(void)
{
  const double radius = 0.0125, tol = 1e-5;
  r2i2_region r;
  CHECK_OK(r2i2_shape_disc((r2i2_point){0.002, 0.003}, radius, tol, &r));
  int n = r.polys[0].outer.n;
  CHECK_REL(r2i2_region_area(&r), regular_polygon_area(n, radius), 1e-12);
  /* chord error (sagitta) at most tol, and n is the smallest that achieves it */
  CHECK(radius * (1 - cos(pi / n)) <= tol);
  CHECK(radius * (1 - cos(pi / (n - 1))) > tol);
  /* pi r^2 - A is below the perimeter times the chord error */
  double deficit = pi * radius * radius - r2i2_region_area(&r);
  CHECK(deficit > 0 && deficit <= 2 * pi * radius * tol);
  printf("disc: n = %d, sagitta %.3g m, pi r^2 - A = %.3g m^2\n", n,
         radius * (1 - cos(pi / n)), deficit);
  r2i2_region_free(&r);

  r2i2_region a;
  CHECK_OK(r2i2_shape_annulus((r2i2_point){0, 0}, 0.004, 0.009, 2e-6, &a));
  CHECK(a.n == 1 && a.polys[0].nholes == 1);
  int no = a.polys[0].outer.n, ni = a.polys[0].holes[0].n;
  CHECK_REL(r2i2_region_area(&a), regular_polygon_area(no, 0.009) - regular_polygon_area(ni, 0.004),
            1e-12);
  CHECK(r2i2_ring_signed_area(&a.polys[0].holes[0]) < 0); /* hole CW */
  r2i2_region_free(&a);
}

static void band_area(void)
{
  /* rhombus with half-diagonals A, B: inward offset by w is the rhombus scaled by
   * 1 - w/r_in about its centre, r_in = AB / sqrt(A^2 + B^2) */
  const double A = 0.020, B = 0.012, w = 0.003, cx = 0.031, cy = 0.027;
  const r2i2_point v[4] = {{cx + A, cy}, {cx, cy + B}, {cx - A, cy}, {cx, cy - B}};
  double rin = A * B / sqrt(A * A + B * B), s = 1 - w / rin;
  r2i2_region r;
  CHECK_OK(r2i2_shape_band(4, v, w, &r));
  CHECK(r.n == 1 && r.polys[0].nholes == 1 && r.polys[0].holes[0].n == 4);
  CHECK_REL(r2i2_region_area(&r), 2 * A * B * (1 - s * s), 1e-12);
  /* the inner vertex on the +x axis sits at cx + s A */
  double xmax = -1;
  for (int i = 0; i < r.polys[0].holes[0].n; ++i)
    xmax = fmax(xmax, r.polys[0].holes[0].pts[i].x);
  CHECK_REL(xmax, cx + s * A, 1e-13);
  printf("diamond band: area %.9g mm^2\n", 1e6 * r2i2_region_area(&r));
  r2i2_region_free(&r);

  /* rectangle W x H: WH - (W - 2w)(H - 2w) */
  const r2i2_point q[4] = {{0, 0}, {0.05, 0}, {0.05, 0.02}, {0, 0.02}};
  CHECK_OK(r2i2_shape_band(4, q, 0.0025, &r));
  CHECK_REL(r2i2_region_area(&r), 0.05 * 0.02 - 0.045 * 0.015, 1e-12);
  r2i2_region_free(&r);

  /* non-convex L (400 mm^2) with w = 2 mm: mitred inner L is 26x6 + 6x10 = 216 mm^2 */
  const r2i2_point l[6] = {{0, 0},       {0.03, 0},     {0.03, 0.01},
                           {0.01, 0.01}, {0.01, 0.02},  {0, 0.02}};
  CHECK_OK(r2i2_shape_band(6, l, 0.002, &r));
  CHECK_REL(r2i2_region_area(&r), 184e-6, 1e-12);
  r2i2_region_free(&r);
}

static void strip_and_traces(void)
{
  r2i2_region r;
  /* strip of length 50 mm (3-4-5 direction) and width 2 mm */
  CHECK_OK(r2i2_shape_strip((r2i2_point){0.001, 0.002}, (r2i2_point){0.031, 0.042}, 0.002, &r));
  CHECK_REL(r2i2_region_area(&r), 0.05 * 0.002, 1e-12);
  r2i2_region_free(&r);

  /* constant-width band around a zig-zag of three 20 mm legs turning 60 degrees: with
   * mitred joins the corner gains and losses cancel, area = L w exactly */
  const double h = 0.01 * sqrt(3.0);
  r2i2_point z[4] = {{0, 0}, {0.02, 0}, {0.03, h}, {0.05, h}};
  r2i2_polyline zl = {4, z};
  CHECK_OK(r2i2_shape_polyline_band(&zl, 0.0015, &r));
  CHECK(r.n == 1);
  CHECK_REL(r2i2_region_area(&r), 0.06 * 0.0015, 1e-12);
  r2i2_region_free(&r);

  /* straight variable trace: sum of trapezoids L_i (w_i + w_i+1)/2 */
  r2i2_point s[3] = {{0, 0}, {0.02, 0}, {0.05, 0}};
  r2i2_polyline sl = {3, s};
  const double ws[3] = {1e-3, 2e-3, 0.5e-3};
  CHECK_OK(r2i2_shape_variable_trace(&sl, ws, &r));
  CHECK_REL(r2i2_region_area(&r), 0.02 * 1.5e-3 + 0.03 * 1.25e-3, 1e-12);
  r2i2_region_free(&r);

  /* right-angle turn, constant width w: two rectangles w (L1 + L2), minus their
   * overlap (w/2)^2, plus the bevel triangle (w/2)^2/2: w (L1 + L2) - w^2/8 */
  r2i2_point t[3] = {{0.001, 0.001}, {0.021, 0.001}, {0.021, 0.031}};
  r2i2_polyline tl = {3, t};
  const double wt[3] = {0.002, 0.002, 0.002};
  CHECK_OK(r2i2_shape_variable_trace(&tl, wt, &r));
  CHECK(r.n == 1 && r.polys[0].nholes == 0);
  CHECK_REL(r2i2_region_area(&r), 0.002 * 0.05 - 0.002 * 0.002 / 8, 1e-12);
  r2i2_region_free(&r);
}

int main(void)
{
  rectangle_area();
  polygon_area();
  disc_area();
  band_area();
  strip_and_traces();
  return check_result("test_geom_areas");
}
