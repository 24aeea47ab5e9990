/* r2i2 — PNG figures with cairo: line plots with labelled axes and units, and mesh
 * previews coloured by region. */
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
