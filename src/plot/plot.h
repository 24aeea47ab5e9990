/* r2i2 — PNG figures with cairo: line plots with labelled axes and units, stacked panels
 * on one time axis, and mesh previews coloured by region. */
#ifndef R2I2_PLOT_PLOT_H
#define R2I2_PLOT_PLOT_H

typedef struct {
  int n;
  const double *x;
  const double *y;
  const char *label;   /* legend text, NULL for none */
  int markers;         /* draw point markers */
} r2i2_series;

typedef struct {
  const char *title;
  const char *xlabel;  /* with unit: "time [s]" */
  const char *ylabel;
  int width, height;   /* pixels; 0 for 900 x 600 */
  int logx, logy;
  int y_from_zero;     /* 1: the y axis starts at 0 (a quantity whose size is the point, e.g. a width) */
} r2i2_plot_opts;

/* The ranges are padded so that no line or marker sits on the frame, markers at the
 * ends are drawn whole, a series' line breaks where x jumps by more than 4 times its
 * median step (a stretch without data, e.g. stations missing along a heater), and the
 * legend goes in the corner where it hides no data, or beside the plot when every
 * corner would. */

int r2i2_plot_lines(const char *png_path, const r2i2_plot_opts *o, int nseries,
                    const r2i2_series *series);

/* Stacked panels sharing one x axis (a run's timeline): each panel its own y axis and
 * series; bands shade stretches of x across every panel and are labelled above them;
 * spans are intervals marked above the bands (an arrow from x0 to x1, a diamond at xm)
 * with a dashed line down through the panels at xm and x1. */
typedef struct {
  double x0, x1;
  const char *label;   /* written inside the band when it fits, else above it with a leader */
} r2i2_plot_band;

typedef struct {
  double x0, xm, x1;   /* start, a mark inside and the end (arrowhead); without an end the
                        * span stops at its mark, without either it runs dashed to the
                        * right edge (NAN: none) */
  const char *label;
} r2i2_plot_span;

typedef struct {
  const char *ylabel;  /* with unit */
  int nseries;
  const r2i2_series *series;
  double ymin, ymax;   /* a fixed range, padded like the data's (NAN: the data's) */
  int y_from_zero;
  int markers_only;    /* the series' points as discs, no line (values at separate times) */
  double level;        /* a dashed reference line (NAN: none), labelled level_label */
  const char *level_label;
  const char *value_unit; /* each point's y written beside it to value_digits significant
                           * digits, this unit after it ("" for none; NULL: no values) */
  int value_digits;
} r2i2_plot_panel;

typedef struct {
  const char *title;
  const char *subtitle; /* a line under the title (NULL: none), e.g. what the span marks mean */
  const char *xlabel;  /* under the bottom panel, with unit */
  int width, height;   /* pixels; 0 for 1000 x (150 + 190 per panel) */
  int nbands;
  const r2i2_plot_band *bands;
  int nspans;
  const r2i2_plot_span *spans;
} r2i2_plot_stack_opts;

/* Series colours run on from panel to panel (the first panel's first series is palette
 * colour 0, the next series colour 1, ...). A band narrower than 3 px is drawn 3 px wide
 * in a darker shade so that it stays visible. */
int r2i2_plot_stack(const char *png_path, const r2i2_plot_stack_opts *o, int npanels,
                    const r2i2_plot_panel *panels);

/* Triangles filled by a class per triangle (colour from a fixed palette, legend from
 * class_names), edges drawn when draw_edges; marked segments drawn thick (2*nseg node
 * pairs, may be 0); a point marked (mark = [x, y], NULL: none) with its legend label.
 * Coordinates in m, labelled in mm. */
int r2i2_plot_mesh(const char *png_path, const char *title, int nnodes, const double *xy,
                   int ntri, const int *tri, const int *tri_class, int nclasses,
                   const char *const *class_names, int nseg, const int *seg, int draw_edges,
                   const double *mark, const char *mark_label);

/* Colour k of the fixed palette (series k, mesh class k), as 8-bit sRGB; k wraps. */
void r2i2_plot_palette_colour(int k, unsigned char rgb[3]);

const char *r2i2_plot_cairo_version(void);

#endif
