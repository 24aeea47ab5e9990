/* Line plots: the PNG has the requested size; each series is drawn in its palette
 * colour; empty, constant and non-finite data and log axes with non-positive values
 * still write a figure; bad sizes and unwritable paths give errors naming the file. */
#include <math.h>

#include "check.h"
#include "plot/plot.h"
#include "png_check.h"

/* Pixels within 24 levels (of 255) of palette colour k: the antialiased core of a 2 px
 * line is within a few levels of its colour, the white background and grey grid are
 * more than 100 levels away from every palette entry used here. */
static long count_colour(const char *png, int k)
{
  cairo_surface_t *s = cairo_image_surface_create_from_png(png);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    return -1;
  }
  unsigned char want[3];
  r2i2_plot_palette_colour(k, want);
  long n = 0;
  int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int rgb[3];
      png_pixel(s, x, y, rgb);
      n += colour_distance(rgb, want) <= 24;
    }
  cairo_surface_destroy(s);
  return n;
}

int main(void)
{
  enum { N = 51 };
  double x[N], y0[N], y1[N];
  for (int i = 0; i < N; ++i) {
    x[i] = 0.2 * i;
    y0[i] = 2.385 * x[i];
    y1[i] = x[i] * x[i] / 10;
  }
  y1[5] = NAN;
  y1[10] = INFINITY;
  r2i2_series s[2] = {{N, x, y0, "linear [K]", 0}, {N, x, y1, "quadratic [K]", 1}};
  r2i2_plot_opts o = {"Peak temperature", "time [s]", "temperature [K]", 640, 480, 0, 0};
  long w, h;
  CHECK_OK(r2i2_plot_lines("lines.png", &o, 2, s));
  CHECK(png_size("lines.png", &w, &h));
  CHECK(w == 640 && h == 480);
  /* Series 0 runs corner to corner of a plot about 580 x 370 px: at least 500 px long,
   * 2 px wide; series 1 is as long. */
  long n0 = count_colour("lines.png", 0), n1 = count_colour("lines.png", 1);
  printf("series pixels: %ld (blue), %ld (orange)\n", n0, n1);
  CHECK(n0 > 500);
  CHECK(n1 > 500);
  CHECK(count_colour("lines.png", 2) < 10); /* no third series, no green */

  /* Only non-finite data, an empty series and no options: default size, still written. */
  double bad_x[3] = {NAN, INFINITY, 1.0}, bad_y[3] = {1.0, 2.0, -INFINITY};
  r2i2_series e[2] = {{3, bad_x, bad_y, "nothing", 1}, {0, NULL, NULL, NULL, 0}};
  remove("empty.png");
  CHECK_OK(r2i2_plot_lines("empty.png", NULL, 2, e));
  CHECK(png_size("empty.png", &w, &h));
  CHECK(w == 900 && h == 600);
  CHECK_OK(r2i2_plot_lines("none.png", NULL, 0, NULL));
  CHECK(png_size("none.png", &w, &h) && w == 900);

  /* Constant data on log axes, with zero and negative values that log axes skip. */
  double cx[4] = {0.0, 1e-3, 2e-3, -1.0}, cy[4] = {5.0, 5.0, 5.0, 5.0};
  r2i2_series c = {4, cx, cy, "constant", 1};
  r2i2_plot_opts lo = {"constant", "x [m]", "y [1]", 320, 240, 1, 1};
  CHECK_OK(r2i2_plot_lines("constant_log.png", &lo, 1, &c));
  CHECK(png_size("constant_log.png", &w, &h) && w == 320 && h == 240);
  CHECK(count_colour("constant_log.png", 0) > 20);
  r2i2_plot_opts li = {"constant", "x [m]", "y [1]", 0, 0, 0, 0};
  CHECK_OK(r2i2_plot_lines("constant.png", &li, 1, &c));
  CHECK(count_colour("constant.png", 0) > 400);

  /* Errors. */
  r2i2_plot_opts tiny = {NULL, NULL, NULL, 10, 10, 0, 0};
  CHECK_FAILS(r2i2_plot_lines("tiny.png", &tiny, 1, &c), R2I2_USAGE, "size 10 x 10 pixels");
  CHECK_FAILS(r2i2_plot_lines("no_such_dir/x.png", NULL, 1, &c), R2I2_IO, "no_such_dir/x.png");
  r2i2_series broken = {3, NULL, cy, NULL, 0};
  CHECK_FAILS(r2i2_plot_lines("broken.png", NULL, 1, &broken), R2I2_INTERNAL,
              "series 0 has 3 points");
  CHECK(r2i2_plot_cairo_version()[0] == '1');
  return check_result("test_plot_lines");
}
