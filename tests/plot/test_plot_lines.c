/* Line plots: the PNG has the requested size; each series is drawn in its palette
 * colour; empty, constant and non-finite data and log axes with non-positive values
 * still write a figure; bad sizes and unwritable paths give errors naming the file. */
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "plot/plot.h"
#include "png_check.h"

/* Pixels within 24 levels (of 255) of palette colour k: the antialiased core of a 2 px
 * line is within a few levels of its colour, the white background and grey grid are
 * more than 100 levels away from every palette entry used here. Their count (-1 when
 * the file does not read) and, in *mean_row (may be NULL), their mean row (0 at the top). */
static long colour_pixels(const char *png, int k, double *mean_row)
{
  cairo_surface_t *s = cairo_image_surface_create_from_png(png);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    return -1;
  }
  unsigned char want[3];
  r2i2_plot_palette_colour(k, want);
  long n = 0;
  double rows = 0;
  int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int rgb[3];
      png_pixel(s, x, y, rgb);
      if (colour_distance(rgb, want) <= 24) {
        ++n;
        rows += y;
      }
    }
  cairo_surface_destroy(s);
  if (mean_row)
    *mean_row = n ? rows / n : -1;
  return n;
}

static long count_colour(const char *png, int k) { return colour_pixels(png, k, NULL); }

/* Columns holding palette colour k in rows from row0 down: lo..hi of the first and last,
 * and the widest run of empty ones between them. */
typedef struct {
  int lo, hi, widest_gap;
} colour_span;

static colour_span colour_rows_columns(const char *png, int k, int row0)
{
  colour_span c = {-1, -1, 0};
  cairo_surface_t *s = cairo_image_surface_create_from_png(png);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    return c;
  }
  unsigned char want[3];
  r2i2_plot_palette_colour(k, want);
  int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s), last = -1;
  for (int x = 0; x < w; ++x) {
    int hit = 0;
    for (int y = row0; y < h && !hit; ++y) {
      int rgb[3];
      png_pixel(s, x, y, rgb);
      hit = colour_distance(rgb, want) <= 24;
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
  return c;
}

static colour_span colour_columns(const char *png, int k) { return colour_rows_columns(png, k, 0); }

/* Leftmost column of the legend's grey border (0.6 of white), -1 if none. */
static int legend_left(const char *png)
{
  cairo_surface_t *s = cairo_image_surface_create_from_png(png);
  int left = -1;
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
    for (int x = 0; x < w && left < 0; ++x)
      for (int y = 0; y + 20 < h && left < 0; ++y) {
        int ok = 1; /* a vertical run of 20 border pixels: the box's left side */
        for (int d = 0; d < 20 && ok; ++d) {
          int rgb[3];
          png_pixel(s, x, y + d, rgb);
          /* grey 153, or half of it over white where the border is antialiased; the
           * grid (224) and black text are outside this band */
          ok = rgb[0] >= 140 && rgb[0] <= 212 && abs(rgb[0] - rgb[1]) <= 3 && abs(rgb[0] - rgb[2]) <= 3;
        }
        if (ok)
          left = x;
      }
  }
  cairo_surface_destroy(s);
  return left;
}

/* What a figure for a paper needs: a series breaks where its x jumps (no stations there),
 * the legend hides no data (beside the plot when every corner holds some), markers at
 * the ends are whole (the ranges are padded). */
static void figure_quality(void)
{
  enum { M = 20 };
  double x[M], y[M];
  for (int i = 0; i < M; ++i) {
    x[i] = i < 10 ? i : i + 10; /* stations 0..9 and 20..29: none from 10 to 19 */
    y[i] = 1 + 0.1 * i;
  }
  r2i2_series gap = {M, x, y, NULL, 0};
  r2i2_plot_opts o = {"gap", "s [mm]", "w [mm]", 640, 480, 0, 0, 0};
  CHECK_OK(r2i2_plot_lines("gap.png", &o, 1, &gap));
  colour_span c = colour_columns("gap.png", 0);
  printf("gap: series in columns %d..%d, widest empty run %d px\n", c.lo, c.hi, c.widest_gap);
  CHECK(c.widest_gap > (c.hi - c.lo) / 4); /* 10 of 29 units: about a third of the width */

  /* a zigzag filling the plot to its top: no corner is free, the legend goes beside it */
  enum { Z = 51 };
  double zx[Z], zy[Z], zy2[Z];
  for (int i = 0; i < Z; ++i) {
    zx[i] = 0.02 * i;
    zy[i] = i % 2 ? 1.15 : 0.0;
    zy2[i] = i % 2 ? 0.0 : 1.15;
  }
  r2i2_series zig[2] = {{Z, zx, zy, "rising", 0}, {Z, zx, zy2, "falling", 0}};
  CHECK_OK(r2i2_plot_lines("zigzag.png", &o, 2, zig));
  colour_span c0 = colour_rows_columns("zigzag.png", 0, 150); /* below the legend's rows */
  int left = legend_left("zigzag.png");
  printf("zigzag: data in columns %d..%d, legend from column %d\n", c0.lo, c0.hi, left);
  CHECK(left > c0.hi); /* beside the data */

  /* one rising line leaves corners free: the legend goes inside, over no data */
  double ax[2] = {0, 1}, up[2] = {0, 1};
  r2i2_series one = {2, ax, up, "rising", 1};
  CHECK_OK(r2i2_plot_lines("one.png", &o, 1, &one));
  colour_span c1 = colour_columns("one.png", 0);
  int left1 = legend_left("one.png");
  printf("one series: data in columns %d..%d, legend from column %d\n", c1.lo, c1.hi, left1);
  CHECK(left1 > c1.lo && left1 < c1.hi);

  /* markers at the ends are whole discs: the two end markers of a flat line are as many
   * pixels as a marker in the middle (3 px radius, about 28 px each) */
  double fx[3] = {0, 1, 2}, fy[3] = {5, 5, 5};
  r2i2_series flat = {3, fx, fy, NULL, 1};
  CHECK_OK(r2i2_plot_lines("flat.png", &o, 1, &flat));
  colour_span cf = colour_columns("flat.png", 0);
  r2i2_series flat_nomark = {3, fx, fy, NULL, 0};
  CHECK_OK(r2i2_plot_lines("flat_nomark.png", &o, 1, &flat_nomark));
  colour_span cn = colour_columns("flat_nomark.png", 0);
  printf("flat: markers widen the series from %d..%d to %d..%d\n", cn.lo, cn.hi, cf.lo, cf.hi);
  CHECK(cn.lo - cf.lo >= 2 && cf.hi - cn.hi >= 2); /* the end discs stick out of the line */
}

int main(void)
{
  figure_quality();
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
  r2i2_plot_opts o = {"Peak temperature", "time [s]", "temperature [K]", 640, 480, 0, 0, 0};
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
  r2i2_plot_opts lo = {"constant", "x [m]", "y [1]", 320, 240, 1, 1, 0};
  CHECK_OK(r2i2_plot_lines("constant_log.png", &lo, 1, &c));
  CHECK(png_size("constant_log.png", &w, &h) && w == 320 && h == 240);
  CHECK(count_colour("constant_log.png", 0) > 20);
  r2i2_plot_opts li = {"constant", "x [m]", "y [1]", 0, 0, 0, 0, 0};
  CHECK_OK(r2i2_plot_lines("constant.png", &li, 1, &c));
  CHECK(count_colour("constant.png", 0) > 400);
  /* y_from_zero: the axis starts at 0, so the constant 5 is drawn near the top of the plot
   * (the padded range [0, 5.2]) instead of in its middle (the range 5 +- 0.5) */
  r2i2_plot_opts z = li;
  z.y_from_zero = 1;
  CHECK_OK(r2i2_plot_lines("constant_zero.png", &z, 1, &c));
  double mid = -1, top = -1;
  colour_pixels("constant.png", 0, &mid);
  colour_pixels("constant_zero.png", 0, &top);
  printf("constant 5: line at row %.1f of 600 with the padded range, %.1f with y from 0\n", mid, top);
  CHECK(mid > 200 && mid < 400);
  CHECK(top > 0 && top < 150);

  /* Errors. */
  r2i2_plot_opts tiny = {NULL, NULL, NULL, 10, 10, 0, 0, 0};
  CHECK_FAILS(r2i2_plot_lines("tiny.png", &tiny, 1, &c), R2I2_USAGE, "size 10 x 10 pixels");
  CHECK_FAILS(r2i2_plot_lines("no_such_dir/x.png", NULL, 1, &c), R2I2_IO, "no_such_dir/x.png");
  r2i2_series broken = {3, NULL, cy, NULL, 0};
  CHECK_FAILS(r2i2_plot_lines("broken.png", NULL, 1, &broken), R2I2_INTERNAL,
              "series 0 has 3 points");
  CHECK(r2i2_plot_cairo_version()[0] == '1');
  return check_result("test_plot_lines");
}
