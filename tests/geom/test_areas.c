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

/* Area of a variable-width trace from closed forms: the trapezoids L_i (w_i + w_i+1)/2,
 * and at each turning vertex p (turn theta, width w there) minus the inner overlap of
 * the two trapezoids, the quadrilateral p, a, X, b (a, b the trapezoid corners at p on
 * the inner side, X where the two inner edges meet), plus the bevel triangle
 * (w/2)^2 sin(theta) / 2 that closes the outer side. Exact while every X lies within
 * both of its segments and no other pieces touch (long legs, corners far apart). */
static double trace_area_closed_form(int n, const r2i2_point *p, const double *w)
{
  double A = 0;
  for (int i = 0; i + 1 < n; ++i)
    A += hypot(p[i + 1].x - p[i].x, p[i + 1].y - p[i].y) * 0.5 * (w[i] + w[i + 1]);
  for (int i = 1; i + 1 < n; ++i) {
    double d0x = p[i].x - p[i - 1].x, d0y = p[i].y - p[i - 1].y;
    double d1x = p[i + 1].x - p[i].x, d1y = p[i + 1].y - p[i].y;
    double l0 = hypot(d0x, d0y), l1 = hypot(d1x, d1y), sn = (d0x * d1y - d0y * d1x) / (l0 * l1);
    if (fabs(sn) < 1e-12)
      continue;
    double s = sn > 0 ? 1 : -1; /* the inner side: left of a left turn */
    double n0x = -d0y / l0 * s, n0y = d0x / l0 * s, n1x = -d1y / l1 * s, n1y = d1x / l1 * s;
    /* inner edges a0 -> a1 (segment i-1) and b0 -> b1 (segment i) */
    double a0x = p[i - 1].x + 0.5 * w[i - 1] * n0x, a0y = p[i - 1].y + 0.5 * w[i - 1] * n0y;
    double a1x = p[i].x + 0.5 * w[i] * n0x, a1y = p[i].y + 0.5 * w[i] * n0y;
    double b0x = p[i].x + 0.5 * w[i] * n1x, b0y = p[i].y + 0.5 * w[i] * n1y;
    double b1x = p[i + 1].x + 0.5 * w[i + 1] * n1x, b1y = p[i + 1].y + 0.5 * w[i + 1] * n1y;
    double ux = a1x - a0x, uy = a1y - a0y, vx = b1x - b0x, vy = b1y - b0y;
    double t = ((b0x - a0x) * vy - (b0y - a0y) * vx) / (ux * vy - uy * vx);
    double X = a0x + t * ux, Y = a0y + t * uy;
    const double q[4][2] = {{p[i].x, p[i].y}, {a1x, a1y}, {X, Y}, {b0x, b0y}};
    double kite = 0;
    for (int k = 0; k < 4; ++k)
      kite += q[k][0] * q[(k + 1) % 4][1] - q[(k + 1) % 4][0] * q[k][1];
    A += 0.125 * w[i] * w[i] * fabs(sn) - 0.5 * fabs(kite);
  }
  return A;
}

static void zigzag_traces(void)
{
  /* the +-20 mm-leg variant of cases/twist-actuator: 2 mm legs at 45 deg, tapers to 8 mm
   * returns, turns of 45 and 90 deg; the closed form is 1188.568106 mm^2 (an independent
   * scan-line union of the pieces in Python gives the same to 3e-10 relative) */
  const r2i2_point z[12] = {{-100, -20}, {-92, -20}, {-52, 20}, {-42, 20}, {-42, -20}, {-32, -20},
                            {8, 20},     {18, 20},   {18, -20}, {28, -20}, {68, 20},   {76, 20}};
  const double zw[12] = {2, 2, 2, 8, 8, 2, 2, 8, 8, 2, 2, 2};
  r2i2_point pz[12];
  double wz[12];
  for (int i = 0; i < 12; ++i) {
    pz[i] = (r2i2_point){1e-3 * z[i].x, 1e-3 * z[i].y};
    wz[i] = 1e-3 * zw[i];
  }
  r2i2_polyline zl = {12, pz};
  r2i2_region r;
  CHECK_OK(r2i2_shape_variable_trace(&zl, wz, &r));
  /* one simple polygon without holes: the zig-zag neither fills in nor closes a loop */
  CHECK(r.n == 1 && r.polys[0].nholes == 0);
  double A = trace_area_closed_form(12, pz, wz);
  CHECK_REL(A, 1188.568106e-6, 1e-9);
  CHECK_REL(r2i2_region_area(&r), A, 1e-12);
  printf("zig-zag variable trace: area %.9g mm^2 (closed form %.9g)\n", 1e6 * r2i2_region_area(&r), 1e6 * A);
  r2i2_region_free(&r);

  /* sharp turns of 150 and 120 deg, a different width at every vertex */
  const double c30 = cos(pi / 6);
  const r2i2_point v[4] = {{0, 0}, {0.03, 0}, {0.03 - 0.03 * c30, 0.015}, {0.03, 0.03}};
  const double wv[4] = {1e-3, 3e-3, 2e-3, 1.5e-3};
  r2i2_polyline vl = {4, (r2i2_point *)v};
  CHECK_OK(r2i2_shape_variable_trace(&vl, wv, &r));
  CHECK(r.n == 1 && r.polys[0].nholes == 0);
  CHECK_REL(r2i2_region_area(&r), trace_area_closed_form(4, v, wv), 1e-12);
  printf("sharp V trace: area %.9g mm^2 (closed form %.9g)\n", 1e6 * r2i2_region_area(&r),
         1e6 * trace_area_closed_form(4, v, wv));
  r2i2_region_free(&r);
}

int main(void)
{
  rectangle_area();
  polygon_area();
  disc_area();
  band_area();
  strip_and_traces();
  zigzag_traces();
  return check_result("test_geom_areas");
}
