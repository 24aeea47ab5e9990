/* r2i2 plot — text on a cairo figure, shared by the line plots (plot.c) and the surface
 * figure (surface.c); defined in plot.c. */
#ifndef R2I2_PLOT_TEXT_H
#define R2I2_PLOT_TEXT_H

#include <cairo.h>

void r2i2_plot_font(cairo_t *cr, double size, int bold);
double r2i2_plot_text_width(cairo_t *cr, const char *s);
/* Text anchored at (x, y): ax 0 left, 0.5 centre, 1 right; ay 0 top, 0.5 middle, 1
 * bottom, measured on the font's ascent so labels of one row line up. */
void r2i2_plot_text(cairo_t *cr, double x, double y, double ax, double ay, const char *s);

#endif
