/* Stacked panels on one x axis (r2i2_plot_stack, the run timeline): the PNG has the
 * requested (or default) size; the panels stack top to bottom in palette order and share
 * their x axis, a legend included; markers-only series have no line between points; a
 * band narrower than a pixel is drawn 3 px wide; bad input gives errors naming the file. */
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "plot/plot.h"
#include "png_check.h"

/* Pixels of palette colour k (within 24 levels): count, mean row, first and last
 * column, and the widest run of empty columns between them. */
typedef struct {
  long n;
  double mean_row;
  int lo, hi, widest_gap;
} colour_stats;

static colour_stats colour_of(const char *png, int k)
{
  colour_stats c = {0, -1, -1, -1, 0};
  cairo_surface_t *s = cairo_image_surface_create_from_png(png);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    c.n = -1;
    return c;
  }
  unsigned char want[3];
  r2i2_plot_palette_colour(k, want);
  int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s), last = -1;
  double rows = 0;
  for (int x = 0; x < w; ++x) {
    int hit = 0;
    for (int y = 0; y < h; ++y) {
      int rgb[3];
      png_pixel(s, x, y, rgb);
      if (colour_distance(rgb, want) <= 24) {
        ++c.n;
        rows += y;
        hit = 1;
      }
    }
    if (!hit)
      continue;
    if (c.lo < 0)
      c.lo = x;
    if (last >= 0 && x - last - 1 > c.widest_gap)
      c.widest_gap = x - last - 1;
    last = c.hi = x;
  }
  cairo_surface_destroy(s);
  c.mean_row = c.n ? rows / c.n : -1;
  return c;
}

/* Columns of row y whose grey level is g (within 6 levels, all three channels). */
static int grey_columns(const char *png, int y, int g)
{
  cairo_surface_t *s = cairo_image_surface_create_from_png(png);
  int n = 0;
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS)
    for (int x = 0; x < cairo_image_surface_get_width(s); ++x) {
      int rgb[3];
      png_pixel(s, x, y, rgb);
      n += abs(rgb[0] - g) <= 6 && abs(rgb[1] - g) <= 6 && abs(rgb[2] - g - 5) <= 6;
    }
  cairo_surface_destroy(s);
  return n;
}

int main(void)
{
  enum { N = 61 };
  double x[N], a[N], b[N], c[N], d[N];
  for (int i = 0; i < N; ++i) { /* every series from x = 2.385 to 8.385 */
    x[i] = 2.385 + 0.1 * i;
    a[i] = 3.0 * (x[i] < 5);
    b[i] = 25 + 250 * (1 - exp(-x[i]));
    c[i] = fmin(1.0, 0.1 * x[i]);
    d[i] = 0.5 * c[i];
  }
  const double mx[3] = {2.385, 5.0, 8.385}, my[3] = {141.2, 178.6, 160.0};
  r2i2_series s0 = {N, x, a, NULL, 0}, s1 = {N, x, b, NULL, 0}, s2[2] = {{N, x, c, "top", 0}, {N, x, d, "bottom", 0}};
  r2i2_series sm = {3, mx, my, NULL, 1};
  const r2i2_plot_panel panels[4] = {
      {"power [W]", 1, &s0, NAN, NAN, 1, 0, NAN, NULL, NULL, 0},
      {"T [\u00b0C]", 1, &s1, NAN, NAN, 0, 0, 127.7, "set temperature", NULL, 0},
      {"degree [1]", 2, s2, 0.0, 1.0, 0, 0, NAN, NULL, NULL, 0},
      {"angle [\u00b0]", 1, &sm, NAN, NAN, 0, 1, NAN, NULL, "\u00b0", 4},
  };
  const r2i2_plot_band bands[3] = {{0, 5.5, "heat"}, {5.5, 5.502, "inflate"}, {5.502, 10.0, "release"}};
  const r2i2_plot_span spans[1] = {{0.0, 7.0, 9.0, "a transition"}};
  r2i2_plot_stack_opts o = {"timeline", "what the marks mean", "time [s]", 800, 1000, 3, bands, 1, spans};
  long w, h;
  CHECK_OK(r2i2_plot_stack("stack.png", &o, 4, panels));
  CHECK(png_size("stack.png", &w, &h) && w == 800 && h == 1000);

  /* top to bottom in palette order: power (0), T (1), degree (2, 3), angle (4) */
  colour_stats k[5];
  for (int i = 0; i < 5; ++i) {
    k[i] = colour_of("stack.png", i);
    printf("colour %d: %ld px, mean row %.0f, columns %d..%d, widest gap %d\n", i, k[i].n, k[i].mean_row, k[i].lo,
           k[i].hi, k[i].widest_gap);
  }
  for (int i = 0; i < 4; ++i)
    CHECK(k[i].n > 200);
  CHECK(k[0].mean_row < k[1].mean_row && k[1].mean_row < k[2].mean_row && k[2].mean_row < k[4].mean_row);
  /* one x axis: every line starts at the same column (2 px: antialiasing, the legend of
   * the degree panel does not narrow it) */
  CHECK(abs(k[0].lo - k[1].lo) <= 2 && abs(k[1].lo - k[2].lo) <= 2 && abs(k[2].lo - k[3].lo) <= 2);
  CHECK(abs(k[0].hi - k[1].hi) <= 2);
  /* markers only: three discs of radius 4.5 (about 64 px each, the legend none), no line
   * between them: the empty run between the first two is most of their distance */
  CHECK(k[4].n > 120 && k[4].n < 300);
  CHECK(k[4].widest_gap > (k[4].hi - k[4].lo) / 3);
  /* the 0.002-wide band of a 10-wide axis (a fraction of a pixel) is drawn 3 px wide in
   * its darker grey (0.74 of 255, blue +5) in every panel: in the middle of the power panel */
  int narrow = grey_columns("stack.png", (int)(k[0].mean_row), 189);
  printf("narrow band: %d columns of its grey\n", narrow);
  CHECK(narrow == 3);

  /* default size */
  r2i2_plot_stack_opts dflt = {NULL, NULL, "time [s]", 0, 0, 0, NULL, 0, NULL};
  CHECK_OK(r2i2_plot_stack("stack_default.png", &dflt, 2, panels));
  CHECK(png_size("stack_default.png", &w, &h) && w == 1000 && h == 150 + 2 * 190);

  /* errors */
  CHECK_FAILS(r2i2_plot_stack("none.png", &o, 0, panels), R2I2_INTERNAL, "0 panels");
  const r2i2_plot_band back[1] = {{5.0, 4.0, "backwards"}};
  r2i2_plot_stack_opts ob = o;
  ob.nbands = 1;
  ob.bands = back;
  CHECK_FAILS(r2i2_plot_stack("back.png", &ob, 4, panels), R2I2_INTERNAL, "band 0 runs from 5 to 4");
  r2i2_plot_stack_opts flat = o;
  flat.height = 300;
  CHECK_FAILS(r2i2_plot_stack("flat.png", &flat, 4, panels), R2I2_USAGE, "make it taller");
  CHECK_FAILS(r2i2_plot_stack("no_such_dir/x.png", &o, 4, panels), R2I2_IO, "no_such_dir/x.png");
  return check_result("test_plot_stack");
}
