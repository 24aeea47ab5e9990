/* r2i2 — PNG figures of a triangulated surface in 3-D (the inflated membrane's
 * mid-surface): an oblique orthographic view, faces shaded by their normal and coloured
 * by a value per node, with a colour bar, a scale bar in mm and an x/y/z axis triad. */
#ifndef R2I2_PLOT_SURFACE_H
#define R2I2_PLOT_SURFACE_H

/* Colour maps: viridis (sequential, matplotlib's) and Moreland's cool to warm (diverging,
 * ParaView's default), both designed for uniform perceived lightness steps. */
typedef enum { R2I2_COLOURMAP_SEQUENTIAL, R2I2_COLOURMAP_DIVERGING } r2i2_colourmap;

typedef struct {
  const char *title;           /* first line, bold; NULL for none */
  const char *subtitle;        /* second line; NULL for none */
  const char *value_name;      /* the colour bar's quantity, "Gaussian curvature K" */
  const char *value_unit;      /* its unit as printed, "1/m²" (the values are in it) */
  int width, height;           /* pixels; 0 for 1200 x 900 */
  double azimuth;              /* deg: the viewer's turn about z from in front (-y) toward +x */
  double elevation;            /* deg: the viewer's height above the x-y plane */
                               /* azimuth and elevation both 0 (edge-on): 35 / 30 */
  double value_min, value_max; /* the colour range; equal (e.g. both 0): from the values */
  double clip;                 /* automatic range: the share of the finite node values left
                             * outside it, so that a few extreme ones (a fold's spike) do
                             * not wash the rest out; 0 for 0.02, at most 0.5 */
} r2i2_surface_opts;

/* The colour range: a range with both signs takes the diverging map, made symmetric
 * about 0 (0 at its neutral centre); otherwise the sequential one. The automatic range
 * spans the node values from the clip/2 to the 1 - clip/2 quantile (both signs: up to
 * the 1 - clip quantile of |value|); a constant value gets +-10 % about it (+-1 for 0).
 * The colour bar shows a pointed end on each side that some value lies beyond.
 *
 * Colours are the nodes' values interpolated across each face (Gouraud); a node without
 * a finite value takes the mean of its face's others, and a face with none is grey (the
 * colour bar then has a "no value" swatch). value NULL: one neutral colour, no colour
 * bar. Faces are drawn far to near (painter's algorithm: right for sheets that do not
 * pierce one another), each shaded by r2i2_plot_surface_shade of its normal, so folds
 * read. A face with a non-finite corner or without area (repeated or collinear corners)
 * is skipped; every finite node lies inside the picture. The scale bar (1, 2 or 5 x 10^k
 * mm, about a fifth of the drawing's width) holds for lengths parallel to the screen, as
 * in any orthographic view.
 *
 * xyz: 3 per node, m; tri: 3 node indices per face. Errors: R2I2_INTERNAL for missing or
 * inconsistent arrays (ntri < 0, NULL xyz, a node index out of range), R2I2_USAGE for a
 * size outside 100 to 20000 pixels or an unusable view or range, R2I2_IO when the file
 * cannot be written, R2I2_MEMORY. */
int r2i2_plot_surface(const char *png_path, const r2i2_surface_opts *o, int nnodes, const double *xyz, int ntri,
                      const int *tri, const double *value);

/* Where r2i2_plot_surface(png, o, nnodes, xyz, ..., value) draws the point p (m): pixel
 * (x right, y down) into px. Of value only whether it is NULL matters (the colour bar's
 * room). Same errors for the same arguments. */
int r2i2_plot_surface_pixel(const r2i2_surface_opts *o, int nnodes, const double *xyz, const double *value,
                            const double p[3], double px[2]);

/* The factor a face of normal n (either side) multiplies its colours by:
 * 0.35 + 0.65 |n . l| / |n| |l|, l the light from the viewer's upper left (in the view's
 * frame of right r, up u and toward the viewer e, l = -0.8 r + 0.8 u + e): a Lambert term
 * on an ambient floor, so that faces turned away stay readable. */
double r2i2_plot_surface_shade(const r2i2_surface_opts *o, const double n[3]);

/* Colour of map at t in [0, 1] (clamped), 8-bit sRGB; t NaN: the grey of "no value". */
void r2i2_plot_colourmap(r2i2_colourmap map, double t, unsigned char rgb[3]);

#endif
