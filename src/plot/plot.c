/* r2i2 — PNG figures with cairo (the one file that calls cairo).
 *
 * Line plots: frame, grid and ticks at "nice" values (1, 2 or 5 x 10^k; decades on log
 * axes), tick labels, axis labels with units, title and legend. Points that are not
 * finite (or not positive on a log axis) are skipped and break the line; an empty data
 * set gets the range [0, 1] and a constant one a padded range, so every input draws.
 *
 * Mesh plots: triangles filled by class, optional edges, thick marked segments, legend
 * to the right, axes in mm with equal scales on x and y. */
#include "plot/plot.h"
#include "plot/plot_text.h"

#include <cairo.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <stdlib.h>

#include "core/error.h"

enum { PLOT_MAX_TICKS = 64, PLOT_PALETTE = 10, PLOT_MAX_SIZE = 20000 };

static const double plot_pi = 3.14159265358979323846;

/* Tableau 10: distinct hues that stay apart for common colour-vision deficiencies. */
static const unsigned char palette[PLOT_PALETTE][3] = {
    {31, 119, 180}, {255, 127, 14}, {44, 160, 44},   {214, 39, 40},  {148, 103, 189},
    {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34}, {23, 190, 207}};

void r2i2_plot_palette_colour(int k, unsigned char rgb[3])
{
  int i = ((k % PLOT_PALETTE) + PLOT_PALETTE) % PLOT_PALETTE;
  memcpy(rgb, palette[i], 3);
}

static void set_palette(cairo_t *cr, int k)
{
  unsigned char c[3];
  r2i2_plot_palette_colour(k, c);
  cairo_set_source_rgb(cr, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
}

/* ---------------------------------------------------------------- axes and ticks */

typedef struct {
  double lo, hi;  /* axis limits, in data units */
  int log;        /* log10 scale */
  double step;    /* tick spacing (linear), decades (log) */
  int nticks;
  double ticks[PLOT_MAX_TICKS];
} plot_axis;

/* 1, 2 or 5 x 10^k, the smallest at least raw. */
static double nice_step(double raw)
{
  if (!(raw > 0) || !isfinite(raw))
    return 1.0;
  double mag = pow(10.0, floor(log10(raw)));
  double m = raw / mag;
  return (m <= 1.0 ? 1.0 : m <= 2.0 ? 2.0 : m <= 5.0 ? 5.0 : 10.0) * mag;
}

/* Range of the data, made drawable: [0, 1] when empty, padded when constant. */
static void usable_range(double *lo, double *hi, int found, int log)
{
  if (!found) {
    *lo = log ? 1.0 : 0.0;
    *hi = log ? 10.0 : 1.0;
    return;
  }
  if (*hi - *lo <= 1e-12 * fmax(fabs(*lo), fabs(*hi))) {
    double v = *lo;
    if (log) {
      *lo = v / 3.0;
      *hi = v * 3.0;
    } else {
      double pad = v != 0 ? 0.1 * fabs(v) : 1.0;
      *lo = v - pad;
      *hi = v + pad;
    }
  }
}

/* 4 % of the span on each side, so that a line at the data's extreme (a reference
 * width equal to the smallest value) does not sit on the frame; data that are all >= 0
 * keep a lower limit of 0 when the padding would cross it. */
static void pad_range(double *lo, double *hi)
{
  double pad = 0.04 * (*hi - *lo);
  double nlo = *lo - pad;
  *lo = *lo >= 0 && nlo < 0 ? 0 : nlo;
  *hi += pad;
}

/* Linear ticks about `target` of them; loose moves the limits out to whole steps. */
static void linear_axis(plot_axis *a, double lo, double hi, int target, int loose)
{
  a->log = 0;
  a->step = nice_step((hi - lo) / target);
  if (!isfinite(a->step) || a->step <= 0 || !isfinite(lo) || !isfinite(hi)) {
    lo = 0;
    hi = 1;
    a->step = 0.2;
  }
  if (loose) {
    lo = floor(lo / a->step + 1e-9) * a->step;
    hi = ceil(hi / a->step - 1e-9) * a->step;
  }
  a->lo = lo;
  a->hi = hi;
  a->nticks = 0;
  double first = ceil(lo / a->step - 1e-9);
  for (int i = 0; a->nticks < PLOT_MAX_TICKS; ++i) {
    double t = (first + i) * a->step;
    if (t > hi + 1e-9 * a->step)
      break;
    if (fabs(t) < 1e-9 * a->step)
      t = 0.0; /* no "-0" */
    a->ticks[a->nticks++] = t;
  }
}

static void log_axis(plot_axis *a, double lo, double hi)
{
  a->log = 1;
  double llo = floor(log10(lo) + 1e-9), lhi = ceil(log10(hi) - 1e-9);
  /* a point on (or within 3 % of a decade from) the frame would lose half its marker */
  if (log10(hi) > lhi - 0.03)
    lhi += 1;
  if (log10(lo) < llo + 0.03)
    llo -= 1;
  if (lhi <= llo) {
    llo -= 1;
    lhi += 1;
  }
  llo = fmax(llo, -300.0);
  lhi = fmin(lhi, 300.0);
  int stride = (int)ceil((lhi - llo) / 8.0);
  if (stride < 1)
    stride = 1;
  a->lo = pow(10.0, llo);
  a->hi = pow(10.0, lhi);
  a->step = stride;
  a->nticks = 0;
  for (double e = llo; e <= lhi + 1e-9 && a->nticks < PLOT_MAX_TICKS; e += stride)
    a->ticks[a->nticks++] = pow(10.0, e);
}

static double axis_fraction(const plot_axis *a, double v)
{
  if (a->log)
    return (log10(v) - log10(a->lo)) / (log10(a->hi) - log10(a->lo));
  return (v - a->lo) / (a->hi - a->lo);
}

static void format_tick(const plot_axis *a, double v, char *buf, size_t n)
{
  if (a->log) {
    snprintf(buf, n, "%g", v);
    return;
  }
  if (v == 0.0) {
    snprintf(buf, n, "0");
    return;
  }
  double big = fmax(fabs(a->lo), fabs(a->hi));
  if (big >= 1e5 || big < 1e-3) {
    int digits = (int)(floor(log10(big)) - floor(log10(a->step) + 1e-9));
    digits = digits < 0 ? 0 : digits > 6 ? 6 : digits;
    snprintf(buf, n, "%.*e", digits, v);
  } else {
    int decimals = a->step >= 1 ? 0 : (int)ceil(-log10(a->step) - 1e-9);
    decimals = decimals > 10 ? 10 : decimals;
    snprintf(buf, n, "%.*f", decimals, v);
  }
}

/* ---------------------------------------------------------------- text */

typedef struct {
  double x0, y0, w, h; /* plot rectangle in pixels */
} plot_rect;

void r2i2_plot_font(cairo_t *cr, double size, int bold)
{
  cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double r2i2_plot_text_width(cairo_t *cr, const char *s)
{
  cairo_text_extents_t te;
  cairo_text_extents(cr, s, &te);
  return te.x_advance;
}

/* Text anchored at (x, y): ax 0 left, 0.5 centre, 1 right; ay 0 top, 0.5 middle,
 * 1 bottom, measured on the font's ascent so labels of one row line up. */
void r2i2_plot_text(cairo_t *cr, double x, double y, double ax, double ay, const char *s)
{
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  double w = r2i2_plot_text_width(cr, s);
  double asc = fe.ascent * 0.75; /* cap height, about */
  cairo_move_to(cr, x - ax * w, y + asc * (1.0 - ay));
  cairo_show_text(cr, s);
}

static void draw_title(cairo_t *cr, double width, const char *title)
{
  if (!title || !title[0])
    return;
  cairo_set_source_rgb(cr, 0, 0, 0);
  r2i2_plot_font(cr, 18, 1);
  r2i2_plot_text(cr, width / 2, 16, 0.5, 0.0, title);
}

/* Unlabelled ticks at 2..9 x 10^k on a log axis with a tick every decade. */
static void draw_minor_ticks(cairo_t *cr, const plot_rect *r, const plot_axis *a, int is_x)
{
  if (!a->log || a->step != 1)
    return;
  for (int i = 0; i + 1 < a->nticks; ++i)
    for (int m = 2; m <= 9; ++m) {
      double f = axis_fraction(a, m * a->ticks[i]);
      if (is_x) {
        double px = round(r->x0 + f * r->w) + 0.5;
        cairo_move_to(cr, px, r->y0 + r->h);
        cairo_line_to(cr, px, r->y0 + r->h + 3);
      } else {
        double py = round(r->y0 + r->h - f * r->h) + 0.5;
        cairo_move_to(cr, r->x0 - 3, py);
        cairo_line_to(cr, r->x0, py);
      }
    }
  cairo_stroke(cr);
}

/* Frame, grid lines, tick marks, tick labels and axis labels; the x tick labels only
 * with xtick_labels (a stacked panel above another has none). */
static void draw_axes(cairo_t *cr, const plot_rect *r, const plot_axis *ax, const plot_axis *ay,
                      const char *xlabel, const char *ylabel, int grid, int xtick_labels)
{
  char buf[64];
  cairo_set_line_width(cr, 1.0);
  if (grid) {
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    for (int i = 0; i < ax->nticks; ++i) {
      double px = round(r->x0 + axis_fraction(ax, ax->ticks[i]) * r->w) + 0.5;
      cairo_move_to(cr, px, r->y0);
      cairo_line_to(cr, px, r->y0 + r->h);
    }
    for (int i = 0; i < ay->nticks; ++i) {
      double py = round(r->y0 + r->h - axis_fraction(ay, ay->ticks[i]) * r->h) + 0.5;
      cairo_move_to(cr, r->x0, py);
      cairo_line_to(cr, r->x0 + r->w, py);
    }
    cairo_stroke(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, round(r->x0) + 0.5, round(r->y0) + 0.5, round(r->w), round(r->h));
  cairo_stroke(cr);

  draw_minor_ticks(cr, r, ax, 1);
  draw_minor_ticks(cr, r, ay, 0);
  r2i2_plot_font(cr, 12, 0);
  double ylab_w = 0;
  for (int i = 0; i < ax->nticks; ++i) {
    double px = round(r->x0 + axis_fraction(ax, ax->ticks[i]) * r->w) + 0.5;
    cairo_move_to(cr, px, r->y0 + r->h);
    cairo_line_to(cr, px, r->y0 + r->h + 5);
    cairo_stroke(cr);
    if (!xtick_labels)
      continue;
    format_tick(ax, ax->ticks[i], buf, sizeof buf);
    r2i2_plot_text(cr, px, r->y0 + r->h + 9, 0.5, 0.0, buf);
  }
  for (int i = 0; i < ay->nticks; ++i) {
    double py = round(r->y0 + r->h - axis_fraction(ay, ay->ticks[i]) * r->h) + 0.5;
    cairo_move_to(cr, r->x0 - 5, py);
    cairo_line_to(cr, r->x0, py);
    cairo_stroke(cr);
    format_tick(ay, ay->ticks[i], buf, sizeof buf);
    ylab_w = fmax(ylab_w, r2i2_plot_text_width(cr, buf));
    r2i2_plot_text(cr, r->x0 - 8, py, 1.0, 0.5, buf);
  }
  r2i2_plot_font(cr, 14, 0);
  if (xlabel && xlabel[0])
    r2i2_plot_text(cr, r->x0 + r->w / 2, r->y0 + r->h + 34, 0.5, 0.0, xlabel);
  if (ylabel && ylabel[0]) {
    cairo_save(cr);
    cairo_translate(cr, r->x0 - 14 - ylab_w, r->y0 + r->h / 2);
    cairo_rotate(cr, -plot_pi / 2);
    r2i2_plot_text(cr, 0, 0, 0.5, 1.0, ylabel);
    cairo_restore(cr);
  }
}

/* Widest y tick label, to size the left margin. */
static double widest_tick(cairo_t *cr, const plot_axis *a)
{
  char buf[64];
  double w = 0;
  r2i2_plot_font(cr, 12, 0);
  for (int i = 0; i < a->nticks; ++i) {
    format_tick(a, a->ticks[i], buf, sizeof buf);
    w = fmax(w, r2i2_plot_text_width(cr, buf));
  }
  return w;
}

/* Half the width of the last x tick label, centred on the right edge of the plot. */
static double last_tick_half_width(cairo_t *cr, const plot_axis *a)
{
  char buf[64];
  if (a->nticks == 0)
    return 0;
  r2i2_plot_font(cr, 12, 0);
  format_tick(a, a->ticks[a->nticks - 1], buf, sizeof buf);
  return r2i2_plot_text_width(cr, buf) / 2;
}

/* ---------------------------------------------------------------- output */

static int finish_png(cairo_t *cr, cairo_surface_t *surf, const char *png_path)
{
  cairo_status_t st = cairo_status(cr);
  cairo_destroy(cr);
  if (st == CAIRO_STATUS_SUCCESS) {
    cairo_surface_flush(surf);
    st = cairo_surface_status(surf);
  }
  if (st == CAIRO_STATUS_SUCCESS)
    st = cairo_surface_write_to_png(surf, png_path);
  cairo_surface_destroy(surf);
  R2I2_CHECK(st == CAIRO_STATUS_SUCCESS, R2I2_IO, "cannot write the figure '%s': %s (cairo)",
             png_path, cairo_status_to_string(st));
  return 0;
}

static int start_png(const char *png_path, int width, int height, cairo_surface_t **surf,
                     cairo_t **cr)
{
  *surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  cairo_status_t st = cairo_surface_status(*surf);
  if (st != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(*surf);
    *surf = NULL;
    R2I2_FAIL(R2I2_LIBRARY, "cannot create a %d x %d image for '%s': %s (cairo)", width, height,
              png_path, cairo_status_to_string(st));
  }
  *cr = cairo_create(*surf);
  cairo_set_source_rgb(*cr, 1, 1, 1);
  cairo_paint(*cr);
  return 0;
}

/* ---------------------------------------------------------------- line plots */

static int point_usable(double x, double y, int logx, int logy)
{
  return isfinite(x) && isfinite(y) && (!logx || x > 0) && (!logy || y > 0);
}

/* Samples of all series inside a pixel box, the points and one every 3 px along each
 * segment: the legend goes where it hides none. */
static int points_in_box(const plot_rect *r, const plot_axis *ax, const plot_axis *ay,
                         int nseries, const r2i2_series *s, double bx, double by, double bw,
                         double bh)
{
  int n = 0;
  for (int k = 0; k < nseries; ++k)
    for (int i = 0; i < s[k].n; ++i) {
      if (!point_usable(s[k].x[i], s[k].y[i], ax->log, ay->log))
        continue;
      double px = r->x0 + axis_fraction(ax, s[k].x[i]) * r->w;
      double py = r->y0 + r->h - axis_fraction(ay, s[k].y[i]) * r->h;
      n += px >= bx && px <= bx + bw && py >= by && py <= by + bh;
      if (i + 1 < s[k].n && point_usable(s[k].x[i + 1], s[k].y[i + 1], ax->log, ay->log)) {
        double qx = r->x0 + axis_fraction(ax, s[k].x[i + 1]) * r->w;
        double qy = r->y0 + r->h - axis_fraction(ay, s[k].y[i + 1]) * r->h;
        int m = (int)fmin(4000, ceil(hypot(qx - px, qy - py) / 3)); /* a sample every 3 px */
        for (int j = 1; j < m; ++j) {
          double sx = px + (qx - px) * j / m, sy = py + (qy - py) * j / m;
          n += sx >= bx && sx <= bx + bw && sy >= by && sy <= by + bh;
        }
      }
    }
  return n;
}

typedef struct {
  int show;      /* 0: no labels, no legend */
  double x, y, w, h;
} legend_box;

static void legend_size(cairo_t *cr, int nseries, const r2i2_series *s, legend_box *b)
{
  int nlab = 0;
  double wmax = 0;
  r2i2_plot_font(cr, 12, 0);
  for (int k = 0; k < nseries; ++k)
    if (s[k].label && s[k].label[0]) {
      ++nlab;
      wmax = fmax(wmax, r2i2_plot_text_width(cr, s[k].label));
    }
  b->show = nlab > 0;
  b->w = 8 + 28 + 6 + wmax + 8;
  b->h = 8 + nlab * 18 + 8 - 4;
}

/* A corner of the plot where the legend hides no data (top right, top left, bottom
 * right, bottom left, in that order); when every corner would hide some, the plot is
 * narrowed and the legend goes beside it, at the top right. */
static void legend_place(cairo_t *cr, plot_rect *r, const plot_axis *ax, const plot_axis *ay, int nseries,
                         const r2i2_series *s, legend_box *b)
{
  legend_size(cr, nseries, s, b);
  if (!b->show)
    return;
  const double cx[4] = {r->x0 + r->w - b->w - 10, r->x0 + 10, r->x0 + r->w - b->w - 10, r->x0 + 10};
  const double cy[4] = {r->y0 + 10, r->y0 + 10, r->y0 + r->h - b->h - 10, r->y0 + r->h - b->h - 10};
  for (int c = 0; c < 4; ++c)
    if (points_in_box(r, ax, ay, nseries, s, cx[c] - 4, cy[c] - 4, b->w + 8, b->h + 8) == 0) {
      b->x = cx[c];
      b->y = cy[c];
      return;
    }
  r->w -= b->w + 16;
  b->x = r->x0 + r->w + 16;
  b->y = r->y0;
}

/* Series k's entry in palette colour colour0 + k. */
static void draw_legend(cairo_t *cr, const legend_box *b, int nseries, const r2i2_series *s, int colour0)
{
  if (!b->show)
    return;
  const double row = 18, pad = 8, sample = 28;
  double x = b->x, y = b->y;
  r2i2_plot_font(cr, 12, 0);
  cairo_rectangle(cr, x, y, b->w, b->h);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
  cairo_set_line_width(cr, 1);
  cairo_stroke(cr);
  int row_i = 0;
  for (int k = 0; k < nseries; ++k) {
    if (!s[k].label || !s[k].label[0])
      continue;
    double ly = y + pad + row_i * row + row / 2 - 2;
    set_palette(cr, colour0 + k);
    cairo_set_line_width(cr, 2);
    cairo_move_to(cr, x + pad, ly);
    cairo_line_to(cr, x + pad + sample, ly);
    cairo_stroke(cr);
    if (s[k].markers) {
      cairo_arc(cr, x + pad + sample / 2, ly, 3, 0, 2 * plot_pi);
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    r2i2_plot_text(cr, x + pad + sample + 6, ly, 0.0, 0.5, s[k].label);
    ++row_i;
  }
}

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* The x step beyond which a line breaks: 4 times the median step of a series of at
 * least 8 points with increasing x; infinite otherwise (sweeps of a few values, or
 * x not ordered). */
static double gap_limit(const r2i2_series *s)
{
  if (s->n < 8)
    return INFINITY;
  double *d = malloc((size_t)(s->n - 1) * sizeof *d);
  if (!d)
    return INFINITY;
  int m = 0;
  for (int i = 1; i < s->n; ++i) {
    double dx = s->x[i] - s->x[i - 1];
    if (!isfinite(dx) || dx < 0) {
      free(d);
      return INFINITY;
    }
    d[m++] = dx;
  }
  qsort(d, (size_t)m, sizeof *d, cmp_double);
  double med = d[m / 2];
  free(d);
  return med > 0 ? 4 * med : INFINITY;
}

/* Series s in palette colour k: its line (unless markers_only) and its markers (discs of
 * radius marker_r when s->markers or markers_only). */
static void draw_series(cairo_t *cr, const plot_rect *r, const plot_axis *ax, const plot_axis *ay, int k,
                        const r2i2_series *s, int markers_only, double marker_r)
{
  set_palette(cr, k);
  cairo_set_line_width(cr, 2);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  static const double dash[] = {6, 3};
  cairo_set_dash(cr, dash, k >= PLOT_PALETTE ? 2 : 0, 0); /* second round of colours dashed */
  int pen_down = 0;
  double gap = gap_limit(s);
  for (int i = 0; i < s->n && !markers_only; ++i) {
    if (!point_usable(s->x[i], s->y[i], ax->log, ay->log)) {
      pen_down = 0;
      continue;
    }
    double px = r->x0 + axis_fraction(ax, s->x[i]) * r->w;
    double py = r->y0 + r->h - axis_fraction(ay, s->y[i]) * r->h;
    if (pen_down && i > 0 && fabs(s->x[i] - s->x[i - 1]) > gap)
      pen_down = 0; /* a stretch without data: no line across it */
    if (pen_down)
      cairo_line_to(cr, px, py);
    else
      cairo_move_to(cr, px, py);
    pen_down = 1;
  }
  cairo_stroke(cr);
  cairo_set_dash(cr, NULL, 0, 0);
  if (!s->markers && !markers_only)
    return;
  for (int i = 0; i < s->n; ++i) {
    if (!point_usable(s->x[i], s->y[i], ax->log, ay->log))
      continue;
    double px = r->x0 + axis_fraction(ax, s->x[i]) * r->w;
    double py = r->y0 + r->h - axis_fraction(ay, s->y[i]) * r->h;
    cairo_new_sub_path(cr);
    cairo_arc(cr, px, py, marker_r, 0, 2 * plot_pi);
  }
  cairo_fill(cr);
}

static int check_size(const char *png_path, int w, int h)
{
  R2I2_CHECK(w >= 100 && h >= 100 && w <= PLOT_MAX_SIZE && h <= PLOT_MAX_SIZE, R2I2_USAGE,
             "figure '%s': size %d x %d pixels, expected 100 to %d on each side", png_path, w, h,
             PLOT_MAX_SIZE);
  return 0;
}

int r2i2_plot_lines(const char *png_path, const r2i2_plot_opts *o, int nseries,
                    const r2i2_series *series)
{
  R2I2_CHECK(png_path && png_path[0], R2I2_INTERNAL, "r2i2_plot_lines: no file name");
  R2I2_CHECK(nseries >= 0 && (nseries == 0 || series), R2I2_INTERNAL,
             "figure '%s': %d series given without data", png_path, nseries);
  for (int k = 0; k < nseries; ++k)
    R2I2_CHECK(series[k].n >= 0 && (series[k].n == 0 || (series[k].x && series[k].y)),
               R2I2_INTERNAL, "figure '%s': series %d has %d points but no x or y array",
               png_path, k, series[k].n);
  r2i2_plot_opts def = {0};
  if (!o)
    o = &def;
  int width = o->width > 0 ? o->width : 900, height = o->height > 0 ? o->height : 600;
  R2I2_CALL(check_size(png_path, width, height));

  double xmin = DBL_MAX, xmax = -DBL_MAX, ymin = DBL_MAX, ymax = -DBL_MAX;
  int found = 0;
  for (int k = 0; k < nseries; ++k)
    for (int i = 0; i < series[k].n; ++i) {
      double x = series[k].x[i], y = series[k].y[i];
      if (!point_usable(x, y, o->logx, o->logy))
        continue;
      found = 1;
      xmin = fmin(xmin, x);
      xmax = fmax(xmax, x);
      ymin = fmin(ymin, y);
      ymax = fmax(ymax, y);
    }
  if (found && o->y_from_zero && !o->logy && ymin > 0)
    ymin = 0;
  usable_range(&xmin, &xmax, found, o->logx);
  usable_range(&ymin, &ymax, found, o->logy);
  if (found && !o->logx)
    pad_range(&xmin, &xmax);
  if (found && !o->logy)
    pad_range(&ymin, &ymax);
  plot_axis ax, ay;
  if (o->logx)
    log_axis(&ax, xmin, xmax);
  else
    linear_axis(&ax, xmin, xmax, 7, 1);
  if (o->logy)
    log_axis(&ay, ymin, ymax);
  else
    linear_axis(&ay, ymin, ymax, 6, 1);

  cairo_surface_t *surf;
  cairo_t *cr;
  R2I2_CALL(start_png(png_path, width, height, &surf, &cr));
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  double left = 30 + widest_tick(cr, &ay) + (o->ylabel && o->ylabel[0] ? 16 : 0);
  double top = o->title && o->title[0] ? 48 : 20;
  double right = fmax(25, last_tick_half_width(cr, &ax) + 10);
  plot_rect r = {left, top, width - left - right, height - top - 62};
  legend_box legend = {0, 0, 0, 0, 0};
  legend_place(cr, &r, &ax, &ay, nseries, series, &legend);
  draw_title(cr, width, o->title);
  draw_axes(cr, &r, &ax, &ay, o->xlabel, o->ylabel, 1, 1);
  cairo_save(cr);
  cairo_rectangle(cr, r.x0 - 5, r.y0 - 5, r.w + 10, r.h + 10); /* whole markers at the frame */
  cairo_clip(cr);
  for (int k = 0; k < nseries; ++k)
    draw_series(cr, &r, &ax, &ay, k, &series[k], 0, 3.0);
  cairo_restore(cr);
  draw_legend(cr, &legend, nseries, series, 0);
  R2I2_CALL(finish_png(cr, surf, png_path));
  return 0;
}

/* ---------------------------------------------------------------- stacked panels */

enum { STACK_MAX_PANELS = 8, STACK_LABEL_ROWS = 6 };

static const double stack_span_row = 34, stack_band_row = 18, stack_gap = 14;

/* Put each of n labels, extent [a[i], b[i]] in pixels, in the first row from `first` on
 * where it keeps 8 px from every label already in that row: row[i], or -1 when none of
 * the STACK_LABEL_ROWS rows has room (the label is left out). Returns the rows used. */
static int pack_rows(int n, const double *a, const double *b, int first, int *row)
{
  int used = 0;
  for (int i = 0; i < n; ++i) {
    row[i] = -1;
    if (isnan(a[i]))
      continue;
    for (int r = first; r < STACK_LABEL_ROWS && row[i] < 0; ++r) {
      int clear = 1;
      for (int j = 0; j < i && clear; ++j)
        clear = row[j] != r || a[i] >= b[j] + 8 || a[j] >= b[i] + 8;
      if (clear)
        row[i] = r;
    }
    if (row[i] + 1 > used)
      used = row[i] + 1;
  }
  return used;
}

/* A centred label of width w over [c - w/2, c + w/2], kept inside [lo, hi]. */
static void clamp_label(double c, double w, double lo, double hi, double *a, double *b)
{
  *a = fmax(lo, fmin(c - w / 2, hi - w));
  *b = *a + w;
}

/* The y axis of a panel: its data's range (or the fixed one), padded, 4 to 5 ticks. */
static void panel_axis(const r2i2_plot_panel *p, plot_axis *ay)
{
  double lo = DBL_MAX, hi = -DBL_MAX;
  int found = 0;
  for (int k = 0; k < p->nseries; ++k)
    for (int i = 0; i < p->series[k].n; ++i) {
      double x = p->series[k].x[i], y = p->series[k].y[i];
      if (!point_usable(x, y, 0, 0))
        continue;
      found = 1;
      lo = fmin(lo, y);
      hi = fmax(hi, y);
    }
  if (isfinite(p->level)) {
    found = 1;
    lo = fmin(lo, p->level);
    hi = fmax(hi, p->level);
  }
  if (isfinite(p->ymin) && isfinite(p->ymax)) {
    lo = p->ymin;
    hi = p->ymax;
    found = 1;
  }
  if (found && p->y_from_zero && lo > 0)
    lo = 0;
  usable_range(&lo, &hi, found, 0);
  if (found)
    pad_range(&lo, &hi);
  int fixed = isfinite(p->ymin) && isfinite(p->ymax);
  linear_axis(ay, lo, hi, 4, !fixed);
}

/* Samples of a panel's series inside a pixel box (points_in_box on every series). */
static int panel_points_in_box(const plot_rect *r, const plot_axis *ax, const plot_axis *ay,
                               const r2i2_plot_panel *p, double bx, double by, double bw, double bh)
{
  return points_in_box(r, ax, ay, p->nseries, p->series, bx, by, bw, bh);
}

/* The dashed level line and its label, in the first of six places (above or below the
 * line, right, left or middle) where the label hides no data and crosses none of the
 * nmarks vertical lines at columns mark[]. */
static void draw_level(cairo_t *cr, const plot_rect *r, const plot_axis *ax, const plot_axis *ay,
                       const r2i2_plot_panel *p, int nmarks, const double *mark)
{
  if (!isfinite(p->level))
    return;
  double py = round(r->y0 + r->h - axis_fraction(ay, p->level) * r->h) + 0.5;
  static const double dash[] = {6, 4};
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  cairo_set_line_width(cr, 1.2);
  cairo_set_dash(cr, dash, 2, 0);
  cairo_move_to(cr, r->x0, py);
  cairo_line_to(cr, r->x0 + r->w, py);
  cairo_stroke(cr);
  cairo_set_dash(cr, NULL, 0, 0);
  if (!p->level_label || !p->level_label[0])
    return;
  r2i2_plot_font(cr, 11, 0);
  double w = r2i2_plot_text_width(cr, p->level_label), h = 12;
  const double bx[3] = {r->x0 + r->w - w - 8, r->x0 + 8, r->x0 + (r->w - w) / 2};
  const double by[2] = {py - h - 4, py + 4};
  double x = bx[0], y = by[0];
  for (int k = 0; k < 6; ++k) {
    double cx = bx[k % 3], cy = by[k / 3];
    if (cy < r->y0 + 2 || cy + h > r->y0 + r->h - 2)
      continue;
    int crossed = 0;
    for (int m = 0; m < nmarks && !crossed; ++m)
      crossed = mark[m] >= cx - 3 && mark[m] <= cx + w + 3;
    if (!crossed && panel_points_in_box(r, ax, ay, p, cx - 3, cy - 3, w + 6, h + 6) == 0) {
      x = cx;
      y = cy;
      break;
    }
  }
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  r2i2_plot_text(cr, x, y, 0.0, 0.0, p->level_label);
}

/* Each point's value beside its marker: to the right when it fits inside the panel,
 * else to the left, above the marker's centre. */
static void draw_values(cairo_t *cr, const plot_rect *r, const plot_axis *ax, const plot_axis *ay,
                        const r2i2_plot_panel *p)
{
  if (!p->value_unit)
    return;
  r2i2_plot_font(cr, 11, 0);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  for (int k = 0; k < p->nseries; ++k)
    for (int i = 0; i < p->series[k].n; ++i) {
      double x = p->series[k].x[i], y = p->series[k].y[i];
      if (!point_usable(x, y, 0, 0))
        continue;
      char buf[64];
      snprintf(buf, sizeof buf, "%.*g%s", p->value_digits < 1 ? 1 : p->value_digits > 9 ? 9 : p->value_digits, y,
               p->value_unit);
      double px = r->x0 + axis_fraction(ax, x) * r->w, py = r->y0 + r->h - axis_fraction(ay, y) * r->h;
      double w = r2i2_plot_text_width(cr, buf);
      int right = px + 8 + w <= r->x0 + r->w - 2;
      double ty = py - 8 < r->y0 + 12 ? py + 8 : py - 8; /* below the marker near the top */
      r2i2_plot_text(cr, right ? px + 8 : px - 8, ty, right ? 0.0 : 1.0, 0.5, buf);
    }
}

/* The legend of a panel with labelled series: the first corner where it hides no data
 * (top right, top left, bottom right, bottom left), else top right; never beside the
 * panel, which would break the shared x axis. */
static void panel_legend(cairo_t *cr, const plot_rect *r, const plot_axis *ax, const plot_axis *ay,
                         const r2i2_plot_panel *p, int colour0)
{
  legend_box b;
  legend_size(cr, p->nseries, p->series, &b);
  if (!b.show)
    return;
  const double cx[4] = {r->x0 + r->w - b.w - 10, r->x0 + 10, r->x0 + r->w - b.w - 10, r->x0 + 10};
  const double cy[4] = {r->y0 + 10, r->y0 + 10, r->y0 + r->h - b.h - 10, r->y0 + r->h - b.h - 10};
  b.x = cx[0];
  b.y = cy[0];
  for (int c = 0; c < 4; ++c)
    if (panel_points_in_box(r, ax, ay, p, cx[c] - 4, cy[c] - 4, b.w + 8, b.h + 8) == 0) {
      b.x = cx[c];
      b.y = cy[c];
      break;
    }
  draw_legend(cr, &b, p->nseries, p->series, colour0);
}

static int check_stack(const char *png_path, const r2i2_plot_stack_opts *o, int npanels,
                       const r2i2_plot_panel *panels)
{
  R2I2_CHECK(png_path && png_path[0], R2I2_INTERNAL, "r2i2_plot_stack: no file name");
  R2I2_CHECK(o && npanels >= 1 && npanels <= STACK_MAX_PANELS && panels, R2I2_INTERNAL,
             "figure '%s': %d panels, expected 1 to %d", png_path, npanels, STACK_MAX_PANELS);
  R2I2_CHECK((o->nbands == 0 || o->bands) && o->nbands >= 0 && (o->nspans == 0 || o->spans) && o->nspans >= 0,
             R2I2_INTERNAL, "figure '%s': %d bands, %d spans without data", png_path, o->nbands, o->nspans);
  for (int p = 0; p < npanels; ++p) {
    R2I2_CHECK(panels[p].nseries >= 0 && (panels[p].nseries == 0 || panels[p].series), R2I2_INTERNAL,
               "figure '%s': panel %d has %d series but no data", png_path, p, panels[p].nseries);
    for (int k = 0; k < panels[p].nseries; ++k)
      R2I2_CHECK(panels[p].series[k].n >= 0 &&
                     (panels[p].series[k].n == 0 || (panels[p].series[k].x && panels[p].series[k].y)),
                 R2I2_INTERNAL, "figure '%s': panel %d, series %d has %d points but no x or y array", png_path, p,
                 k, panels[p].series[k].n);
  }
  for (int i = 0; i < o->nbands; ++i)
    R2I2_CHECK(isfinite(o->bands[i].x0) && isfinite(o->bands[i].x1) && o->bands[i].x1 >= o->bands[i].x0,
               R2I2_INTERNAL, "figure '%s': band %d runs from %g to %g", png_path, i, o->bands[i].x0,
               o->bands[i].x1);
  for (int i = 0; i < o->nspans; ++i)
    R2I2_CHECK(isfinite(o->spans[i].x0), R2I2_INTERNAL, "figure '%s': span %d has no start", png_path, i);
  int width = o->width > 0 ? o->width : 1000, height = o->height > 0 ? o->height : 150 + 190 * npanels;
  return check_size(png_path, width, height);
}

/* Pixel column of x in a panel column c (its x0 and w). */
static double x_px(const plot_rect *c, const plot_axis *ax, double x)
{
  return c->x0 + axis_fraction(ax, x) * c->w;
}

/* The pixel column where a span's line ends: its end, else its mark, else the right edge. */
static double span_end(const plot_rect *c, const plot_axis *ax, const r2i2_plot_span *sp)
{
  return isfinite(sp->x1) ? x_px(c, ax, sp->x1) : isfinite(sp->xm) ? x_px(c, ax, sp->xm) : c->x0 + c->w;
}

/* The x range: the bands' (the run) and every point's. */
static void stack_x_axis(const r2i2_plot_stack_opts *o, int npanels, const r2i2_plot_panel *panels, plot_axis *ax)
{
  double lo = DBL_MAX, hi = -DBL_MAX;
  int found = 0;
  for (int i = 0; i < o->nbands; ++i) {
    lo = fmin(lo, o->bands[i].x0);
    hi = fmax(hi, o->bands[i].x1);
    found = 1;
  }
  int banded = found;
  for (int p = 0; p < npanels; ++p)
    for (int k = 0; k < panels[p].nseries; ++k)
      for (int i = 0; i < panels[p].series[k].n; ++i)
        if (point_usable(panels[p].series[k].x[i], panels[p].series[k].y[i], 0, 0)) {
          lo = fmin(lo, panels[p].series[k].x[i]);
          hi = fmax(hi, panels[p].series[k].x[i]);
          found = 1;
        }
  usable_range(&lo, &hi, found, 0);
  if (found && !banded)
    pad_range(&lo, &hi);
  linear_axis(ax, lo, hi, 9, !banded); /* banded: the frame is the run, no empty margin */
}

/* Shade the bands over a panel, alternating two greys from one band at least 3 px wide
 * to the next; a narrower band is drawn over them 3 px wide and darker. */
static void draw_bands(cairo_t *cr, const plot_rect *r, const plot_axis *ax, const r2i2_plot_stack_opts *o)
{
  cairo_save(cr);
  cairo_rectangle(cr, r->x0, r->y0, r->w, r->h);
  cairo_clip(cr);
  for (int pass = 0, wide = 0; pass < 2; ++pass)
    for (int i = 0; i < o->nbands; ++i) {
      double a = r->x0 + axis_fraction(ax, o->bands[i].x0) * r->w;
      double b = r->x0 + axis_fraction(ax, o->bands[i].x1) * r->w, g;
      if ((b - a < 3) != pass)
        continue;
      if (pass) {
        a = round(0.5 * (a + b) - 1.5); /* whole pixels: a crisp 3 px strip */
        b = a + 3;
        g = 0.74;
      } else {
        g = wide++ % 2 ? 0.905 : 0.955;
      }
      cairo_set_source_rgb(cr, g, g, g + 0.02);
      cairo_rectangle(cr, a, r->y0, b - a, r->h);
      cairo_fill(cr);
    }
  cairo_restore(cr);
}

int r2i2_plot_stack(const char *png_path, const r2i2_plot_stack_opts *o, int npanels, const r2i2_plot_panel *panels)
{
  R2I2_CALL(check_stack(png_path, o, npanels, panels));
  int width = o->width > 0 ? o->width : 1000, height = o->height > 0 ? o->height : 150 + 190 * npanels;
  plot_axis ax, ay[STACK_MAX_PANELS];
  stack_x_axis(o, npanels, panels, &ax);
  for (int p = 0; p < npanels; ++p)
    panel_axis(&panels[p], &ay[p]);
  int nlab = o->nbands + o->nspans, rc = 0;
  double *la = malloc(((size_t)nlab + 1) * sizeof *la), *lb = malloc(((size_t)nlab + 1) * sizeof *lb);
  int *row = malloc(((size_t)nlab + 1) * sizeof *row);
  double *marks = malloc((2 * (size_t)o->nspans + 1) * sizeof *marks);
  cairo_surface_t *surf = NULL;
  cairo_t *cr = NULL;
  R2I2_CHECK_GOTO(rc, done, la && lb && row && marks, R2I2_MEMORY, "figure '%s': cannot allocate %d labels", png_path,
                  nlab);
  R2I2_CALL_GOTO(rc, done, start_png(png_path, width, height, &surf, &cr));
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);

  /* the columns: the widest y tick label of any panel sets the left margin of all */
  double wide = 0;
  int ylabels = 0;
  for (int p = 0; p < npanels; ++p) {
    wide = fmax(wide, widest_tick(cr, &ay[p]));
    ylabels |= panels[p].ylabel && panels[p].ylabel[0];
  }
  double left = 30 + wide + (ylabels ? 16 : 0), right = fmax(25, last_tick_half_width(cr, &ax) + 10);
  const plot_rect cols = {left, 0, width - left - right, 0};
  double x0 = cols.x0, w = cols.w;

  /* the rows above the panels: spans (transitions) from the top, then the band labels,
   * row 0 of which holds those that fit inside their band */
  r2i2_plot_font(cr, 12, 0);
  double *sa = la, *sb = lb, *ba = la + o->nspans, *bb = lb + o->nspans;
  int *srow = row, *brow = row + o->nspans;
  for (int i = 0; i < o->nspans; ++i) {
    const r2i2_plot_span *sp = &o->spans[i];
    double a = x_px(&cols, &ax, sp->x0), b = span_end(&cols, &ax, sp);
    double tw = sp->label ? r2i2_plot_text_width(cr, sp->label) : 0, la2, lb2;
    clamp_label(0.5 * (a + b), tw, x0, x0 + w, &la2, &lb2);
    sa[i] = fmin(a, la2);
    sb[i] = fmax(b, lb2);
  }
  int span_rows = pack_rows(o->nspans, sa, sb, 0, srow);
  int inside_any = 0;
  for (int i = 0; i < o->nbands; ++i) {
    const r2i2_plot_band *bd = &o->bands[i];
    ba[i] = bb[i] = NAN;
    if (!bd->label || !bd->label[0])
      continue;
    double a = x_px(&cols, &ax, bd->x0), b = x_px(&cols, &ax, bd->x1), tw = r2i2_plot_text_width(cr, bd->label);
    if (tw + 8 <= b - a) { /* inside: row 0, nothing else goes there */
      inside_any = 1;
      continue;
    }
    clamp_label(0.5 * (a + b), tw, x0, x0 + w, &ba[i], &bb[i]);
  }
  int band_rows = pack_rows(o->nbands, ba, bb, 1, brow);
  if (band_rows == 0 && inside_any)
    band_rows = 1;
  double top = (o->title && o->title[0] ? 48 : 16) + (o->subtitle && o->subtitle[0] ? 22 : 0);
  double spans_y = top, bands_y = spans_y + span_rows * stack_span_row + (span_rows ? 4 : 0);
  double panels_y = bands_y + band_rows * stack_band_row + 6, bottom = 62;
  double ph = (height - panels_y - bottom - stack_gap * (npanels - 1)) / npanels;
  R2I2_CHECK_GOTO(rc, done, ph >= 40, R2I2_USAGE, "figure '%s': %d x %d pixels leave %.0f px per panel, expected "
                  "at least 40: make it taller", png_path, width, height, ph);

  draw_title(cr, width, o->title);
  if (o->subtitle && o->subtitle[0]) {
    r2i2_plot_font(cr, 12, 0);
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    r2i2_plot_text(cr, width / 2.0, top - 22, 0.5, 0.0, o->subtitle);
  }
  /* spans: a tick at the start, a line to the end with an arrowhead (to the mark when
   * there is no end, dashed to the frame when there is neither), a diamond at the mark,
   * the label above */
  for (int i = 0; i < o->nspans; ++i) {
    if (srow[i] < 0)
      continue;
    const r2i2_plot_span *sp = &o->spans[i];
    double y = spans_y + srow[i] * stack_span_row, ly = y + 24;
    double a = x_px(&cols, &ax, sp->x0), b = span_end(&cols, &ax, sp);
    int open = !isfinite(sp->x1) && !isfinite(sp->xm);
    cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    cairo_set_line_width(cr, 1.5);
    cairo_move_to(cr, a, ly - 5);
    cairo_line_to(cr, a, ly + 5);
    cairo_stroke(cr);
    static const double open_dash[] = {4, 3};
    cairo_set_dash(cr, open_dash, open ? 2 : 0, 0);
    cairo_move_to(cr, a, ly);
    cairo_line_to(cr, isfinite(sp->x1) ? fmax(a, b - 6) : b, ly);
    cairo_stroke(cr);
    cairo_set_dash(cr, NULL, 0, 0);
    if (isfinite(sp->xm)) { /* under the arrowhead, which stays visible when they meet */
      double m = x_px(&cols, &ax, sp->xm);
      cairo_move_to(cr, m, ly - 5);
      cairo_line_to(cr, m + 5, ly);
      cairo_line_to(cr, m, ly + 5);
      cairo_line_to(cr, m - 5, ly);
      cairo_close_path(cr);
      cairo_set_source_rgb(cr, 0.84, 0.15, 0.16);
      cairo_fill(cr);
    }
    if (isfinite(sp->x1)) {
      cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
      cairo_move_to(cr, b, ly);
      cairo_line_to(cr, b - 8, ly - 4);
      cairo_line_to(cr, b - 8, ly + 4);
      cairo_close_path(cr);
      cairo_fill(cr);
    }
    if (sp->label && sp->label[0]) {
      double la2, lb2;
      r2i2_plot_font(cr, 12, 0);
      clamp_label(0.5 * (a + b), r2i2_plot_text_width(cr, sp->label), x0, x0 + w, &la2, &lb2);
      cairo_set_source_rgb(cr, 0, 0, 0);
      r2i2_plot_text(cr, la2, y + 8, 0.0, 0.5, sp->label);
    }
  }
  /* band labels: inside their band on row 0, else above with a leader to the band */
  r2i2_plot_font(cr, 12, 0);
  for (int i = 0; i < o->nbands; ++i) {
    const r2i2_plot_band *bd = &o->bands[i];
    if (!bd->label || !bd->label[0])
      continue;
    double a = x_px(&cols, &ax, bd->x0), b = x_px(&cols, &ax, bd->x1), c = 0.5 * (a + b);
    double base = panels_y - 6;
    cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
    if (isnan(ba[i])) {
      r2i2_plot_text(cr, c, base - stack_band_row / 2, 0.5, 0.5, bd->label);
      continue;
    }
    if (brow[i] < 0)
      continue;
    double ty = base - (brow[i] + 0.5) * stack_band_row;
    r2i2_plot_text(cr, ba[i], ty, 0.0, 0.5, bd->label);
    cairo_set_line_width(cr, 1);
    cairo_move_to(cr, round(c) + 0.5, ty + 8); /* from under the text */
    cairo_line_to(cr, round(c) + 0.5, panels_y);
    cairo_stroke(cr);
  }
  /* the panels, with a dashed line down through each at every span's mark and end */
  int nmarks = 0;
  for (int i = 0; i < o->nspans; ++i) {
    const double at[2] = {o->spans[i].xm, o->spans[i].x1};
    for (int j = 0; j < 2; ++j)
      if (isfinite(at[j]))
        marks[nmarks++] = round(x_px(&cols, &ax, at[j])) + 0.5;
  }
  int colour0 = 0;
  for (int p = 0; p < npanels; ++p) {
    const r2i2_plot_panel *pn = &panels[p];
    plot_rect r = {x0, panels_y + p * (ph + stack_gap), w, ph};
    int last = p == npanels - 1;
    draw_bands(cr, &r, &ax, o);
    draw_axes(cr, &r, &ax, &ay[p], last ? o->xlabel : NULL, pn->ylabel, 1, last);
    cairo_save(cr);
    cairo_rectangle(cr, r.x0, r.y0, r.w, r.h);
    cairo_clip(cr);
    draw_level(cr, &r, &ax, &ay[p], pn, nmarks, marks);
    static const double mark_dash[] = {3, 3};
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
    cairo_set_line_width(cr, 1);
    cairo_set_dash(cr, mark_dash, 2, 0);
    for (int i = 0; i < nmarks; ++i) {
      cairo_move_to(cr, marks[i], r.y0);
      cairo_line_to(cr, marks[i], r.y0 + r.h);
    }
    cairo_stroke(cr);
    cairo_set_dash(cr, NULL, 0, 0);
    cairo_restore(cr);
    cairo_save(cr);
    cairo_rectangle(cr, r.x0 - 6, r.y0 - 6, r.w + 12, r.h + 12); /* whole markers at the frame */
    cairo_clip(cr);
    for (int k = 0; k < pn->nseries; ++k)
      draw_series(cr, &r, &ax, &ay[p], colour0 + k, &pn->series[k], pn->markers_only, pn->markers_only ? 4.5 : 3.0);
    cairo_restore(cr);
    draw_values(cr, &r, &ax, &ay[p], pn);
    panel_legend(cr, &r, &ax, &ay[p], pn, colour0);
    colour0 += pn->nseries;
  }
  rc = finish_png(cr, surf, png_path); /* releases both, written or not */
  cr = NULL;
  surf = NULL;
done:
  if (cr)
    cairo_destroy(cr);
  if (surf)
    cairo_surface_destroy(surf);
  free(la);
  free(lb);
  free(row);
  free(marks);
  return rc;
}

/* ---------------------------------------------------------------- mesh plots */

/* 1 if some triangle is of class k: the legend names only the classes drawn. */
static int class_present(int k, int ntri, const int *tri_class)
{
  if (!tri_class)
    return k == 0;
  for (int t = 0; t < ntri; ++t)
    if (tri_class[t] == k)
      return 1;
  return 0;
}

/* The classes present, a row each; returns the rows drawn. */
static int mesh_legend(cairo_t *cr, double x, double y, int nclasses,
                       const char *const *class_names, int ntri, const int *tri_class)
{
  r2i2_plot_font(cr, 12, 0);
  int row = 0;
  for (int k = 0; k < nclasses; ++k) {
    if (!class_names[k] || !class_present(k, ntri, tri_class))
      continue;
    double cy = y + row * 22;
    cairo_rectangle(cr, x, cy, 14, 14);
    set_palette(cr, k);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
    cairo_set_line_width(cr, 1);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    r2i2_plot_text(cr, x + 22, cy + 7, 0.0, 0.5, class_names[k]);
    ++row;
  }
  return row;
}

static int nodes_finite(const double *xy, int n, const int *v)
{
  for (int i = 0; i < n; ++i)
    if (!isfinite(xy[2 * v[i]]) || !isfinite(xy[2 * v[i] + 1]))
      return 0;
  return 1;
}

static int check_mesh(const char *png_path, int nnodes, const double *xy, int ntri,
                      const int *tri, const int *tri_class, int nclasses, int nseg,
                      const int *seg)
{
  R2I2_CHECK(nnodes > 0 && xy, R2I2_INTERNAL, "mesh figure '%s': %d nodes, expected some",
             png_path, nnodes);
  R2I2_CHECK(ntri >= 0 && (ntri == 0 || tri), R2I2_INTERNAL,
             "mesh figure '%s': %d triangles without connectivity", png_path, ntri);
  R2I2_CHECK(nseg >= 0 && (nseg == 0 || seg), R2I2_INTERNAL,
             "mesh figure '%s': %d segments without node pairs", png_path, nseg);
  for (int i = 0; i < 3 * ntri; ++i)
    R2I2_CHECK(tri[i] >= 0 && tri[i] < nnodes, R2I2_INTERNAL,
               "mesh figure '%s': triangle %d uses node %d, expected 0 to %d", png_path, i / 3,
               tri[i], nnodes - 1);
  for (int i = 0; i < 2 * nseg; ++i)
    R2I2_CHECK(seg[i] >= 0 && seg[i] < nnodes, R2I2_INTERNAL,
               "mesh figure '%s': segment %d uses node %d, expected 0 to %d", png_path, i / 2,
               seg[i], nnodes - 1);
  if (tri_class)
    for (int i = 0; i < ntri; ++i)
      R2I2_CHECK(tri_class[i] >= 0 && tri_class[i] < nclasses, R2I2_INTERNAL,
                 "mesh figure '%s': triangle %d has class %d, expected 0 to %d", png_path, i,
                 tri_class[i], nclasses - 1);
  return 0;
}

/* The point marker: a white disc ringed in black with a black centre, r pixels. */
static void draw_point_marker(cairo_t *cr, double x, double y, double r)
{
  cairo_new_sub_path(cr);
  cairo_arc(cr, x, y, r, 0, 2 * plot_pi);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 2.0);
  cairo_stroke(cr);
  cairo_new_sub_path(cr);
  cairo_arc(cr, x, y, 0.35 * r, 0, 2 * plot_pi);
  cairo_fill(cr);
}

int r2i2_plot_mesh(const char *png_path, const char *title, int nnodes, const double *xy,
                   int ntri, const int *tri, const int *tri_class, int nclasses,
                   const char *const *class_names, int nseg, const int *seg, int draw_edges,
                   const double *mark, const char *mark_label)
{
  R2I2_CHECK(png_path && png_path[0], R2I2_INTERNAL, "r2i2_plot_mesh: no file name");
  R2I2_CALL(check_mesh(png_path, nnodes, xy, ntri, tri, tri_class, nclasses, nseg, seg));
  const int width = 900, height = 600;

  double xmin = DBL_MAX, xmax = -DBL_MAX, ymin = DBL_MAX, ymax = -DBL_MAX;
  int found = 0;
  for (int i = 0; i < nnodes; ++i) {
    double x = 1e3 * xy[2 * i], y = 1e3 * xy[2 * i + 1];
    if (!isfinite(x) || !isfinite(y))
      continue;
    found = 1;
    xmin = fmin(xmin, x);
    xmax = fmax(xmax, x);
    ymin = fmin(ymin, y);
    ymax = fmax(ymax, y);
  }
  usable_range(&xmin, &xmax, found, 0);
  usable_range(&ymin, &ymax, found, 0);
  /* Equal scales: pad both ranges by 3 % of the larger one. */
  double pad = 0.03 * fmax(xmax - xmin, ymax - ymin);
  xmin -= pad;
  xmax += pad;
  ymin -= pad;
  ymax += pad;

  cairo_surface_t *surf;
  cairo_t *cr;
  R2I2_CALL(start_png(png_path, width, height, &surf, &cr));
  double legend_w = 0;
  if (class_names && nclasses > 0) {
    r2i2_plot_font(cr, 12, 0);
    for (int k = 0; k < nclasses; ++k)
      if (class_names[k] && class_present(k, ntri, tri_class))
        legend_w = fmax(legend_w, 22 + r2i2_plot_text_width(cr, class_names[k]) + 20);
  }
  const int marked = mark && mark_label && isfinite(mark[0]) && isfinite(mark[1]);
  if (marked) {
    r2i2_plot_font(cr, 12, 0);
    legend_w = fmax(legend_w, 22 + r2i2_plot_text_width(cr, mark_label) + 20);
  }
  plot_axis ax, ay;
  linear_axis(&ax, xmin, xmax, 6, 0);
  linear_axis(&ay, ymin, ymax, 6, 0);
  double left = 30 + widest_tick(cr, &ay) + 16, top = title && title[0] ? 48 : 20;
  double right = fmax(25, last_tick_half_width(cr, &ax) + 10);
  double aw = width - left - right - legend_w, ah = height - top - 62;
  double scale = fmin(aw / (xmax - xmin), ah / (ymax - ymin)); /* pixels per mm */
  plot_rect r = {left, top, (xmax - xmin) * scale, (ymax - ymin) * scale};
  r.x0 += (aw - r.w) / 2;
  r.y0 += (ah - r.h) / 2;

  draw_title(cr, width, title);
  draw_axes(cr, &r, &ax, &ay, "x [mm]", "y [mm]", 0, 1);
  cairo_save(cr);
  cairo_rectangle(cr, r.x0, r.y0, r.w, r.h);
  cairo_clip(cr);
  /* Data (mm) to pixels: y up. */
  cairo_translate(cr, r.x0 - xmin * scale, r.y0 + r.h + ymin * scale);
  cairo_scale(cr, 1e3 * scale, -1e3 * scale); /* user units: m */
  for (int t = 0; t < ntri; ++t) {
    const int *v = &tri[3 * t];
    if (!nodes_finite(xy, 3, v))
      continue; /* a triangle with a non-finite corner cannot be drawn */
    cairo_move_to(cr, xy[2 * v[0]], xy[2 * v[0] + 1]);
    cairo_line_to(cr, xy[2 * v[1]], xy[2 * v[1] + 1]);
    cairo_line_to(cr, xy[2 * v[2]], xy[2 * v[2] + 1]);
    cairo_close_path(cr);
    set_palette(cr, tri_class ? tri_class[t] : 0);
    cairo_fill(cr);
  }
  cairo_identity_matrix(cr); /* line widths in pixels from here */
  cairo_translate(cr, r.x0 - xmin * scale, r.y0 + r.h + ymin * scale);
  double s = 1e3 * scale;
  if (draw_edges) {
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_set_line_width(cr, 0.6);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    for (int t = 0; t < ntri; ++t) {
      const int *v = &tri[3 * t];
      if (!nodes_finite(xy, 3, v))
        continue;
      cairo_move_to(cr, s * xy[2 * v[0]], -s * xy[2 * v[0] + 1]);
      cairo_line_to(cr, s * xy[2 * v[1]], -s * xy[2 * v[1] + 1]);
      cairo_line_to(cr, s * xy[2 * v[2]], -s * xy[2 * v[2] + 1]);
      cairo_close_path(cr);
    }
    cairo_stroke(cr);
  }
  if (nseg > 0) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 3.0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    for (int i = 0; i < nseg; ++i) {
      int a = seg[2 * i], b = seg[2 * i + 1];
      if (!nodes_finite(xy, 2, &seg[2 * i]))
        continue;
      cairo_move_to(cr, s * xy[2 * a], -s * xy[2 * a + 1]);
      cairo_line_to(cr, s * xy[2 * b], -s * xy[2 * b + 1]);
    }
    cairo_stroke(cr);
  }
  if (marked)
    draw_point_marker(cr, s * mark[0], -s * mark[1], 6.0);
  cairo_restore(cr);
  if (legend_w > 0) {
    int rows = mesh_legend(cr, width - right - legend_w + 16, r.y0, nclasses, class_names, ntri, tri_class);
    if (marked) {
      double lx = width - right - legend_w + 16, ly = r.y0 + rows * 22;
      draw_point_marker(cr, lx + 7, ly + 7, 6.0);
      cairo_set_source_rgb(cr, 0, 0, 0);
      r2i2_plot_text(cr, lx + 22, ly + 7, 0.0, 0.5, mark_label);
    }
  }
  R2I2_CALL(finish_png(cr, surf, png_path));
  return 0;
}

const char *r2i2_plot_cairo_version(void)
{
  return cairo_version_string();
}
