/* The laser-cutter SVG of `r2i2 inverse` read back by the SVG importer (src/geom/svg.c)
 * gives the same geometry: three diamond bands of b = 28 mm, t = 3 mm and spans 20, 35
 * and 52 mm united (the tri-diamond), written, loaded and compared. Coordinates are
 * written to 1e-4 mm, so every vertex moves by at most 5e-8 m: the symmetric difference
 * is at most perimeter * 5e-8 m ~ 1.4e-8 m^2, 2.4e-5 of the area (5.7e-4 m^2). The
 * importer measures from the page's top-left corner (the viewBox origin, here the
 * pattern's bounding box grown by the 5 mm margin), so the shapes come back translated
 * by that corner: x_out = x - x0, y_out = y + y0 with (x0, y0) the viewBox origin. */
#include <stdlib.h>
#include <unistd.h>

#include "geom/geom.h"
#include "geom/svg.h"
#include "opt/inverse.h"
#include "tests/check.h"

static double ring_length(const r2i2_ring *r)
{
  double l = 0;
  for (int i = 0; i < r->n; ++i)
    l += hypot(r->pts[(i + 1) % r->n].x - r->pts[i].x, r->pts[(i + 1) % r->n].y - r->pts[i].y);
  return l;
}

int main(void)
{
  const double spans[3] = {0.020, 0.035, 0.052}, b = 0.028, t = 0.003;
  r2i2_region all = {0, NULL};
  for (int k = 0; k < 3; ++k) {
    double a = spans[k];
    r2i2_point v[4] = {{a / 2, 0}, {0, b / 2}, {-a / 2, 0}, {0, -b / 2}};
    r2i2_region band = {0, NULL}, u = {0, NULL};
    CHECK_OK(r2i2_shape_band(4, v, t, &band));
    CHECK_OK(r2i2_region_union(&all, &band, &u));
    r2i2_region_free(&band);
    r2i2_region_free(&all);
    all = u;
  }
  double area = r2i2_region_area(&all), perimeter = 0;
  int rings = 0;
  for (int p = 0; p < all.n; ++p) {
    perimeter += ring_length(&all.polys[p].outer);
    rings += 1 + all.polys[p].nholes;
    for (int h = 0; h < all.polys[p].nholes; ++h)
      perimeter += ring_length(&all.polys[p].holes[h]);
  }
  char path[] = "/tmp/r2i2-test-patternXXXXXX";
  int fd = mkstemp(path);
  CHECK(fd >= 0);
  close(fd);
  CHECK_OK(r2i2_inverse_write_svg(path, &all, "heater", 5e-3));

  /* the file is what a laser cutter wants: mm page, hairline red strokes, no fill */
  FILE *f = fopen(path, "r");
  char text[65536];
  size_t n = f ? fread(text, 1, sizeof text - 1, f) : 0;
  text[n] = '\0';
  if (f)
    fclose(f);
  CHECK(strstr(text, "width=\"62.0000mm\"") != NULL); /* 52 mm + 2 x 5 mm margin */
  CHECK(strstr(text, "viewBox=\"-31.0000 -19.0000 62.0000 38.0000\"") != NULL);
  CHECK(strstr(text, "stroke=\"#ff0000\"") && strstr(text, "stroke-width=\"0.01\"") && strstr(text, "fill=\"none\""));

  r2i2_svg svg;
  CHECK_OK(r2i2_svg_load(path, 1e-6, &svg));
  r2i2_region back = {0, NULL}, diff = {0, NULL};
  CHECK_OK(r2i2_svg_region(&svg, "heater", &back));
  CHECK_ABS(svg.bbox_lo[0], 0.005, 1e-7); /* the margin */
  CHECK_ABS(svg.bbox_hi[1], -0.005, 1e-7);
  const double x0 = -0.031, y0 = -0.019; /* viewBox origin, m: -a_max/2 - margin, -b/2 - margin */
  for (int p = 0; p < back.n; ++p)
    for (int h = -1; h < back.polys[p].nholes; ++h) {
      r2i2_ring *r = h < 0 ? &back.polys[p].outer : &back.polys[p].holes[h];
      for (int i = 0; i < r->n; ++i) {
        r->pts[i].x += x0;
        r->pts[i].y -= y0;
      }
    }
  CHECK_OK(r2i2_region_symdifference(&all, &back, &diff));
  double d = r2i2_region_area(&diff);
  printf("tri-diamond: %d polygon(s), %d ring(s), area %.6e m^2, perimeter %.4f m; read back %d shape(s), area "
         "%.6e m^2, symmetric difference %.3e m^2 (bound %.3e)\n",
         all.n, rings, area, perimeter, svg.n, r2i2_region_area(&back), d, perimeter * 5e-8);
  CHECK(svg.n == rings);
  CHECK_REL(r2i2_region_area(&back), area, 1e-4);
  CHECK(back.n == all.n);
  CHECK(d <= perimeter * 5e-8);
  r2i2_region_free(&diff);
  r2i2_region_free(&back);
  r2i2_svg_free(&svg);
  r2i2_region_free(&all);
  remove(path);
  return check_result("test_opt_inverse_svg");
}
