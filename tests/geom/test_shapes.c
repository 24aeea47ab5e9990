/* Parametric shapes: impossible parameters give R2I2_GEOMETRY naming the parameter;
 * serpentine and spiral centrelines match their closed forms. */
#include <math.h>

#include "check.h"
#include "geom/geom.h"

static const double pi = 3.14159265358979323846;

static void bad_parameters(void)
{
  r2i2_region r;
  r2i2_point c = {0, 0};
  CHECK_FAILS(r2i2_shape_rectangle(c, -0.01, 0.01, 0, &r), R2I2_GEOMETRY,
              "rectangle width -0.01 m must be positive");
  CHECK_FAILS(r2i2_shape_rectangle(c, 0.01, 0, 0, &r), R2I2_GEOMETRY, "rectangle height");
  const r2i2_point two[2] = {{0, 0}, {1, 1}};
  CHECK_FAILS(r2i2_shape_polygon(2, two, &r), R2I2_GEOMETRY, "at least 3 vertices, got 2");
  /* bow-tie: edges (0,0)-(24,6) and (24,0)-(0,6) mm cross at (12, 3) mm */
  const r2i2_point bow[4] = {{0, 0}, {0.024, 0.006}, {0.024, 0}, {0, 0.006}};
  CHECK_FAILS(r2i2_shape_polygon(4, bow, &r), R2I2_GEOMETRY,
              "not valid: self-intersection at (12.00, 3.00) mm");
  CHECK_FAILS(r2i2_shape_disc(c, 0.01, 0, &r), R2I2_GEOMETRY, "chord tolerance 0 m");
  CHECK_FAILS(r2i2_shape_disc(c, -1, 1e-4, &r), R2I2_GEOMETRY, "disc radius -1 m");
  CHECK_FAILS(r2i2_shape_annulus(c, 0.01, 0.005, 1e-5, &r), R2I2_GEOMETRY,
              "outer radius 0.005 m must exceed the inner radius 0.01 m");
  CHECK_FAILS(r2i2_shape_strip(c, c, 0.001, &r), R2I2_GEOMETRY, "strip ends coincide");
  /* rhombus A = B = 20 mm has inradius 14.14 mm: a 15 mm band leaves no hole */
  const r2i2_point d[4] = {{0.02, 0}, {0, 0.02}, {-0.02, 0}, {0, -0.02}};
  CHECK_FAILS(r2i2_shape_band(4, d, 0.015, &r), R2I2_GEOMETRY,
              "band width 15.000 mm is too large");
  CHECK_FAILS(r2i2_shape_band(4, d, 0, &r), R2I2_GEOMETRY, "band width 0 m");
  r2i2_point dup[3] = {{0, 0}, {0, 0}, {1, 0}};
  r2i2_polyline l = {3, dup};
  CHECK_FAILS(r2i2_shape_polyline_band(&l, 0.001, &r), R2I2_GEOMETRY, "points 1 and 2 coincide");
  r2i2_point ok[2] = {{0, 0}, {0.01, 0}};
  r2i2_polyline lo = {2, ok};
  const double w[2] = {0.001, -0.001};
  CHECK_FAILS(r2i2_shape_variable_trace(&lo, w, &r), R2I2_GEOMETRY,
              "width -0.001 m at point 2 must be positive");
  r2i2_polyline p;
  CHECK_FAILS(r2i2_path_serpentine(c, 0.01, 0, 4, 0, &p), R2I2_GEOMETRY, "pitch 0 m");
  CHECK_FAILS(r2i2_path_spiral(c, 0, 0.001, -1, 1e-5, &p), R2I2_GEOMETRY, "turns, got -1");
}

/* A band whose short top edge collapses under the offset: the exact mitred ring is
 * rejected and GEOS's offset used; the band must still be outer minus that offset. */
static void band_with_collapsing_edge(void)
{
  const r2i2_point t[4] = {{0, 0}, {0.04, 0}, {0.0205, 0.01}, {0.0195, 0.01}};
  r2i2_region band, outer, inner;
  CHECK_OK(r2i2_shape_band(4, t, 0.003, &band));
  CHECK_OK(r2i2_shape_polygon(4, t, &outer));
  CHECK_OK(r2i2_region_offset(&outer, -0.003, &inner));
  CHECK(band.n == 1 && band.polys[0].nholes == 1);
  CHECK(inner.n == 1 && inner.polys[0].outer.n == 3); /* the top edge vanished */
  CHECK_REL(r2i2_region_area(&band), r2i2_region_area(&outer) - r2i2_region_area(&inner), 1e-12);
  CHECK(r2i2_region_is_valid(&band, NULL, 0) == 1);
  r2i2_region_free(&band);
  r2i2_region_free(&outer);
  r2i2_region_free(&inner);
}

static void serpentine(void)
{
  const r2i2_point o = {0.001, 0.002};
  const double L = 0.01, pitch = 0.002, a = pi / 6;
  r2i2_polyline p;
  CHECK_OK(r2i2_path_serpentine(o, L, pitch, 5, a, &p));
  CHECK(p.n == 10);
  double len = 0;
  for (int i = 0; i + 1 < p.n; ++i)
    len += hypot(p.pts[i + 1].x - p.pts[i].x, p.pts[i + 1].y - p.pts[i].y);
  CHECK_REL(len, 5 * L + 4 * pitch, 1e-13);
  /* leg 4 (even) runs forward from origin + 4 pitch v, v = left normal of u */
  CHECK_REL(p.pts[9].x, o.x + 4 * pitch * -sin(a) + L * cos(a), 1e-13);
  CHECK_REL(p.pts[9].y, o.y + 4 * pitch * cos(a) + L * sin(a), 1e-13);
  r2i2_polyline_free(&p);
}

static void spiral(void)
{
  const r2i2_point c = {0.01, -0.02};
  const double r0 = 0.002, pitch = 0.001, turns = 3, tol = 1e-6, b = pitch / (2 * pi);
  r2i2_polyline p;
  CHECK_OK(r2i2_path_spiral(c, r0, pitch, turns, tol, &p));
  CHECK_ABS(p.pts[0].x, c.x + r0, 1e-15);
  CHECK_ABS(p.pts[0].y, c.y, 1e-15);
  CHECK_ABS(p.pts[p.n - 1].x, c.x + r0 + turns * pitch, 1e-15);
  CHECK_ABS(p.pts[p.n - 1].y, c.y, 1e-15);
  /* chord error: sample the true spiral inside every step, distance to the chord */
  double worst = 0, phi0 = 0;
  for (int i = 0; i + 1 < p.n; ++i) {
    r2i2_point a = p.pts[i], q = p.pts[i + 1];
    double phi1 = atan2(q.y - c.y, q.x - c.x);
    while (phi1 <= phi0 - 1e-12)
      phi1 += 2 * pi;
    if (i + 2 == p.n)
      phi1 = 2 * pi * turns;
    double dx = q.x - a.x, dy = q.y - a.y, l = hypot(dx, dy);
    for (int k = 1; k < 16; ++k) {
      double phi = phi0 + (phi1 - phi0) * k / 16, r = r0 + b * phi;
      double x = c.x + r * cos(phi) - a.x, y = c.y + r * sin(phi) - a.y;
      worst = fmax(worst, fabs(x * dy - y * dx) / l);
    }
    phi0 = phi1;
  }
  CHECK(worst <= tol);
  CHECK(worst >= 0.2 * tol); /* and not absurdly over-sampled */
  printf("spiral: %d points, worst chord error %.3g m (tol %.3g m)\n", p.n, worst, tol);
  r2i2_polyline_free(&p);
}

int main(void)
{
  bad_parameters();
  band_with_collapsing_edge();
  serpentine();
  spiral();
  return check_result("test_geom_shapes");
}
