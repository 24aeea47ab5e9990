/* The seal width tests' layout: a 60 mm square inflatable (4 mm perimeter seal) with one
 * 30 x 4 mm strip heater along x, electrodes across its ends. */
#ifndef R2I2_TESTS_SEAL_STRIP_LAYOUT_H
#define R2I2_TESTS_SEAL_STRIP_LAYOUT_H

#include <stdlib.h>

#include "check.h"
#include "geom/geom.h"
#include "geom/layout.h"

static void rect(r2i2_region *g, double x0, double y0, double x1, double y1)
{
  r2i2_point p[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  r2i2_shape_polygon(4, p, g);
}

static r2i2_heater *strip_layout(r2i2_layout *L)
{
  r2i2_layout_init(L);
  rect(&L->outline, -0.03, -0.03, 0.03, 0.03);
  L->perimeter_width = 0.004;
  CHECK_OK(r2i2_layout_build_perimeter(L));
  L->heaters = calloc(1, sizeof *L->heaters);
  L->nheaters = 1;
  r2i2_heater *H = &L->heaters[0];
  CHECK_OK(r2i2_shape_strip((r2i2_point){-0.015, 0}, (r2i2_point){0.015, 0}, 0.004, &H->shape));
  H->electrodes = calloc(2, sizeof *H->electrodes);
  H->nelectrodes = 2;
  H->electrodes[0] = (r2i2_electrode){"a", R2I2_ELECTRODE_SEGMENT, 1, {-0.015, -0.002}, {-0.015, 0.002}, {0, NULL}};
  H->electrodes[1] = (r2i2_electrode){"b", R2I2_ELECTRODE_SEGMENT, -1, {0.015, -0.002}, {0.015, 0.002}, {0, NULL}};
  return H;
}

#endif
