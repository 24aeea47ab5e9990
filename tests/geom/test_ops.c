/* GEOS-backed set operations, offsets and predicates against hand-computed values. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "geom/geom.h"

static r2i2_region box(double x0, double y0, double x1, double y1)
{
  r2i2_region r;
  r2i2_point c = {0.5 * (x0 + x1), 0.5 * (y0 + y1)};
  if (r2i2_shape_rectangle(c, x1 - x0, y1 - y0, 0, &r) < 0) {
    r2i2_error_print(stderr, 1);
    r.n = 0;
    r.polys = NULL;
  }
  return r;
}

static void set_operations(void)
{
  /* S1 = [0,20]^2 mm, S2 = [10,30]x[5,25] mm: overlap 10 x 15 = 150 mm^2 */
  r2i2_region a = box(0, 0, 0.02, 0.02), b = box(0.01, 0.005, 0.03, 0.025), r;
  CHECK_OK(r2i2_region_union(&a, &b, &r));
  CHECK(r.n == 1);
  CHECK_REL(r2i2_region_area(&r), 650e-6, 1e-12);
  CHECK(r2i2_ring_signed_area(&r.polys[0].outer) > 0);
  r2i2_region_free(&r);
  CHECK_OK(r2i2_region_intersection(&a, &b, &r));
  CHECK_REL(r2i2_region_area(&r), 150e-6, 1e-12);
  r2i2_region_free(&r);
  CHECK_OK(r2i2_region_difference(&a, &b, &r));
  CHECK_REL(r2i2_region_area(&r), 250e-6, 1e-12);
  r2i2_region_free(&r);
  CHECK_OK(r2i2_region_symdifference(&a, &b, &r));
  CHECK_REL(r2i2_region_area(&r), 500e-6, 1e-12);
  r2i2_region_free(&r);
  CHECK_REL(r2i2_region_overlap_area(&a, &b), 150e-6, 1e-12);

  /* a hole: [0,20]^2 minus [5,15]^2 is one polygon with one CW hole */
  r2i2_region c = box(0.005, 0.005, 0.015, 0.015);
  CHECK_OK(r2i2_region_difference(&a, &c, &r));
  CHECK(r.n == 1 && r.polys[0].nholes == 1);
  CHECK(r2i2_ring_signed_area(&r.polys[0].holes[0]) < 0);
  CHECK_REL(r2i2_region_area(&r), 300e-6, 1e-12);
  CHECK(r2i2_point_in_region((r2i2_point){0.01, 0.01}, &r) == 0);  /* in the hole */
  CHECK(r2i2_point_in_region((r2i2_point){0.002, 0.01}, &r) == 1); /* in the band */
  CHECK(r2i2_point_in_region((r2i2_point){0.005, 0.01}, &r) == 1); /* on the hole edge */
  CHECK(r2i2_point_in_region((r2i2_point){0.021, 0.01}, &r) == 0); /* outside */
  r2i2_region_free(&r);

  /* disjoint union stays two polygons; touching squares overlap by nothing */
  r2i2_region d = box(0.05, 0, 0.06, 0.01), e = box(0.06, 0, 0.07, 0.01);
  CHECK_OK(r2i2_region_union(&a, &d, &r));
  CHECK(r.n == 2);
  CHECK_REL(r2i2_region_area(&r), 500e-6, 1e-12);
  r2i2_region_free(&r);
  CHECK_ABS(r2i2_region_overlap_area(&d, &e), 0, 1e-20);
  r2i2_region_free(&a);
  r2i2_region_free(&b);
  r2i2_region_free(&c);
  r2i2_region_free(&d);
  r2i2_region_free(&e);
}

static void offsets(void)
{
  r2i2_region s = box(0, 0, 0.02, 0.02), r;
  CHECK_OK(r2i2_region_offset(&s, 0.001, &r)); /* mitred: still a square */
  CHECK(r.n == 1 && r.polys[0].outer.n == 4);
  CHECK_REL(r2i2_region_area(&r), 0.022 * 0.022, 1e-12);
  r2i2_region_free(&r);
  CHECK_OK(r2i2_region_offset(&s, -0.001, &r));
  CHECK_REL(r2i2_region_area(&r), 0.018 * 0.018, 1e-12);
  r2i2_region_free(&r);
  CHECK_OK(r2i2_region_offset(&s, -0.011, &r)); /* past the inradius: nothing left */
  CHECK(r.n == 0);
  r2i2_region_free(&r);
  r2i2_region_free(&s);
}

static void validity(void)
{
  char why[256];
  r2i2_region s = box(0, 0, 0.01, 0.01);
  CHECK(r2i2_region_is_valid(&s, why, sizeof why) == 1);
  CHECK(why[0] == '\0');
  r2i2_region_free(&s);
  /* bow-tie crossing at (12, 3) mm */
  r2i2_point bow[4] = {{0, 0}, {0.024, 0.006}, {0.024, 0}, {0, 0.006}};
  r2i2_polygon bp = {{4, bow}, 0, NULL};
  r2i2_region br = {1, &bp};
  CHECK(r2i2_region_is_valid(&br, why, sizeof why) == 0);
  CHECK(strcmp(why, "self-intersection at (12.00, 3.00) mm") == 0);
  printf("bow-tie: %s\n", why);
  r2i2_point two[2] = {{0, 0}, {1, 1}};
  r2i2_polygon tp = {{2, two}, 0, NULL};
  r2i2_region tr = {1, &tp};
  CHECK(r2i2_region_is_valid(&tr, why, sizeof why) == 0);
  CHECK(strstr(why, "has 2 points") != NULL);
}

static void containment(void)
{
  r2i2_region outer = box(0, 0, 0.02, 0.02), inner = box(0, 0, 0.01, 0.01);
  r2i2_region out = box(0.012, 0.005, 0.0221, 0.01);
  CHECK(r2i2_region_within(&inner, &outer) == 1); /* touching boundaries are fine */
  CHECK(r2i2_region_within(&outer, &inner) == 0);
  CHECK(r2i2_region_within(&out, &outer) == 0);
  double d = -1;
  CHECK_OK(r2i2_region_outside_distance(&out, &outer, &d));
  CHECK_REL(d, 0.0021, 1e-9); /* the right edge pokes 2.1 mm out */
  CHECK_OK(r2i2_region_outside_distance(&inner, &outer, &d));
  CHECK_ABS(d, 0, 1e-15);
  /* segments: along an edge, crossing out by 1.5 mm, and within a larger tolerance */
  r2i2_point p = {0, 0.005}, q = {0, 0.015}, f = {0.0215, 0.01};
  CHECK(r2i2_segment_within(p, q, &outer, 0) == 1);
  CHECK(r2i2_segment_within((r2i2_point){0.01, 0.01}, f, &outer, 1e-9) == 0);
  CHECK(r2i2_segment_within((r2i2_point){0.01, 0.01}, f, &outer, 0.002) == 1);
  CHECK_OK(r2i2_segment_outside_distance((r2i2_point){0.01, 0.01}, f, &outer, &d));
  CHECK_REL(d, 0.0015, 1e-9);
  r2i2_region_free(&outer);
  r2i2_region_free(&inner);
  r2i2_region_free(&out);
  const char *v = r2i2_geom_geos_version();
  CHECK(v && v[0] == '3' && v[1] == '.');
}

int main(void)
{
  set_operations();
  offsets();
  validity();
  containment();
  return check_result("test_geom_ops");
}
