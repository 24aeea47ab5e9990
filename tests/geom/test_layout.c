/* Layout: the perimeter band has the closed-form area, a sound layout passes, and each
 * class of impossible geometry is caught with a message naming the part and amount. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "geom/layout.h"

static r2i2_region box(double x0, double y0, double x1, double y1)
{
  r2i2_region r = {0, NULL};
  r2i2_point c = {0.5 * (x0 + x1), 0.5 * (y0 + y1)};
  CHECK_OK(r2i2_shape_rectangle(c, x1 - x0, y1 - y0, 0, &r));
  return r;
}

/* Diamond band with half-diagonals 20 and 12 mm, trace 3 mm, centred at (cx, cy). */
static r2i2_region diamond(double cx, double cy)
{
  const double A = 0.02, B = 0.012;
  const r2i2_point v[4] = {{cx + A, cy}, {cx, cy + B}, {cx - A, cy}, {cx, cy - B}};
  r2i2_region r = {0, NULL};
  CHECK_OK(r2i2_shape_band(4, v, 0.003, &r));
  return r;
}

/* Outline 100 x 60 mm, perimeter 5 mm, a diamond on top with electrodes at its left
 * and right tips, a strip on the bottom crossing it, a seal, the inlet on the left. */
static void sound_layout(r2i2_layout *L)
{
  r2i2_layout_init(L);
  L->outline = box(0, 0, 0.1, 0.06);
  L->perimeter_width = 0.005;
  L->nheaters = 2;
  L->heaters = calloc(2, sizeof *L->heaters);
  r2i2_heater *h = &L->heaters[0];
  snprintf(h->name, sizeof h->name, "diamond");
  h->side = R2I2_SIDE_TOP;
  h->shape = diamond(0.05, 0.03);
  h->nelectrodes = 2;
  h->electrodes = calloc(2, sizeof *h->electrodes);
  snprintf(h->electrodes[0].name, 64, "e1");
  h->electrodes[0].kind = R2I2_ELECTRODE_SEGMENT;
  h->electrodes[0].a = (r2i2_point){0.068, 0.03}; /* on the right tip, inside the trace */
  h->electrodes[0].b = (r2i2_point){0.07, 0.03};
  snprintf(h->electrodes[1].name, 64, "e2");
  h->electrodes[1].kind = R2I2_ELECTRODE_PAD;
  h->electrodes[1].pad = box(0.0315, 0.0298, 0.0325, 0.0302); /* near the left tip */
  r2i2_heater *s = &L->heaters[1];
  snprintf(s->name, sizeof s->name, "strip");
  s->side = R2I2_SIDE_BOTTOM;
  CHECK_OK(r2i2_shape_strip((r2i2_point){0.02, 0.03}, (r2i2_point){0.08, 0.03}, 0.004,
                            &s->shape));
  L->nseals = 1;
  L->seals = calloc(1, sizeof *L->seals);
  snprintf(L->seals[0].name, 64, "spot");
  L->seals[0].shape = box(0.085, 0.01, 0.09, 0.05);
  L->has_inlet = 1;
  L->inlet = (r2i2_point){0.0025, 0.03};
  L->inlet_width = 0.002;
}

static void perimeter(void)
{
  r2i2_layout L;
  sound_layout(&L);
  L.has_inlet = 0;
  CHECK_OK(r2i2_layout_build_perimeter(&L));
  /* 100 x 60 - 90 x 50 = 1500 mm^2, a ring */
  CHECK_REL(r2i2_region_area(&L.perimeter), 1500e-6, 1e-12);
  CHECK(L.perimeter.n == 1 && L.perimeter.polys[0].nholes == 1);
  /* with the 2 mm inlet gap through the 5 mm left band: 1500 - 10 mm^2, no longer a ring */
  L.has_inlet = 1;
  CHECK_OK(r2i2_layout_build_perimeter(&L));
  CHECK_REL(r2i2_region_area(&L.perimeter), 1490e-6, 1e-12);
  CHECK(L.perimeter.n == 1 && L.perimeter.polys[0].nholes == 0);
  CHECK(r2i2_point_in_region(L.inlet, &L.perimeter) == 0);
  CHECK_OK(r2i2_layout_check(&L));
  /* a band wider than half the outline leaves nothing inside */
  L.perimeter_width = 0.031;
  CHECK_FAILS(r2i2_layout_build_perimeter(&L), R2I2_GEOMETRY,
              "perimeter width 31.00 mm leaves no inner area");
  r2i2_layout_free(&L);
  CHECK(L.nheaters == 0 && L.heaters == NULL && L.outline.n == 0);
  r2i2_layout_free(NULL);
}

static void impossible(void)
{
  r2i2_layout L;
  sound_layout(&L);
  CHECK_OK(r2i2_layout_check(&L));

  /* outline self-intersects at (12, 3) mm */
  r2i2_region good = L.outline;
  r2i2_point bow[4] = {{0, 0}, {0.024, 0.006}, {0.024, 0}, {0, 0.006}};
  r2i2_polygon bp = {{4, bow}, 0, NULL};
  L.outline = (r2i2_region){1, &bp};
  CHECK_FAILS(r2i2_layout_check(&L), R2I2_GEOMETRY,
              "outline is not a valid polygon: self-intersection at (12.00, 3.00) mm");
  L.outline = good;

  /* diamond moved right: its tip at x = 102.1 mm, 2.1 mm past the outline edge */
  r2i2_region d = L.heaters[0].shape;
  L.heaters[0].shape = diamond(0.0821, 0.03);
  CHECK_FAILS(r2i2_layout_check(&L), R2I2_GEOMETRY,
              "heater 'diamond' extends 2.10 mm outside the outline");
  r2i2_region_free(&L.heaters[0].shape);
  L.heaters[0].shape = d;

  /* electrode e1 reaching 1.5 mm beyond the right tip (70 mm) */
  L.heaters[0].electrodes[0].b = (r2i2_point){0.0715, 0.03};
  CHECK_FAILS(r2i2_layout_check(&L), R2I2_GEOMETRY,
              "electrode 'e1' of heater 'diamond' is not on the heater (distance 1.50 mm)");
  L.heaters[0].electrodes[0].b = (r2i2_point){0.07, 0.03};

  /* pad e2 in the hole of the diamond (the hole reaches x = 50 - 20 s ~ 34.8 mm) */
  r2i2_region pad = L.heaters[0].electrodes[1].pad;
  L.heaters[0].electrodes[1].pad = box(0.0495, 0.0295, 0.0505, 0.0305);
  CHECK_FAILS(r2i2_layout_check(&L), R2I2_GEOMETRY,
              "electrode 'e2' of heater 'diamond' is not on the heater");
  r2i2_region_free(&L.heaters[0].electrodes[1].pad);
  L.heaters[0].electrodes[1].pad = pad;

  /* two top heaters: [10,30]x[10,20] and [27,40]x[15.9,25] overlap 3 x 4.1 = 12.3 mm^2 */
  r2i2_region strip = L.heaters[1].shape;
  r2i2_region dia = L.heaters[0].shape;
  snprintf(L.heaters[0].name, 64, "a");
  snprintf(L.heaters[1].name, 64, "b");
  L.heaters[0].shape = box(0.01, 0.01, 0.03, 0.02);
  L.heaters[1].shape = box(0.027, 0.0159, 0.04, 0.025);
  L.heaters[0].nelectrodes = 0;
  L.heaters[1].side = R2I2_SIDE_TOP;
  CHECK_FAILS(r2i2_layout_check(&L), R2I2_GEOMETRY,
              "heaters 'a' and 'b' on the top side overlap by 12.3 mm^2");
  L.heaters[1].side = R2I2_SIDE_BOTTOM; /* opposite sides may overlap */
  CHECK_OK(r2i2_layout_check(&L));
  r2i2_region_free(&L.heaters[0].shape);
  r2i2_region_free(&L.heaters[1].shape);
  L.heaters[0].shape = dia;
  L.heaters[1].shape = strip;
  L.heaters[0].nelectrodes = 2;
  snprintf(L.heaters[0].name, 64, "diamond");
  snprintf(L.heaters[1].name, 64, "strip");

  /* a self-intersecting heater */
  r2i2_polygon hb = {{4, bow}, 0, NULL};
  L.heaters[1].shape = (r2i2_region){1, &hb};
  CHECK_FAILS(r2i2_layout_check(&L), R2I2_GEOMETRY,
              "heater 'strip' is not a valid polygon: self-intersection at (12.00, 3.00) mm");
  L.heaters[1].shape = strip;

  /* seal reaching 0.5 mm beyond the top edge */
  r2i2_region seal = L.seals[0].shape;
  L.seals[0].shape = box(0.085, 0.01, 0.09, 0.0605);
  CHECK_FAILS(r2i2_layout_check(&L), R2I2_GEOMETRY,
              "seal 'spot' extends 0.50 mm outside the outline");
  r2i2_region_free(&L.seals[0].shape);
  L.seals[0].shape = seal;

  /* inlet in the middle of the device, not on the 5 mm band */
  L.inlet = (r2i2_point){0.05, 0.03};
  CHECK_FAILS(r2i2_layout_check(&L), R2I2_GEOMETRY,
              "inlet at (50.00, 30.00) mm is not on the perimeter band");
  CHECK_FAILS(r2i2_layout_build_perimeter(&L), R2I2_GEOMETRY,
              "inlet at (50.00, 30.00) mm is not on the perimeter band");
  L.inlet = (r2i2_point){0.0025, 0.03};
  CHECK_OK(r2i2_layout_check(&L));
  r2i2_layout_free(&L);
}

int main(void)
{
  perimeter();
  impossible();
  return check_result("test_geom_layout");
}
