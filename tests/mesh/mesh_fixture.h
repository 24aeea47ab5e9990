/* r2i2 tests — the layout the mesh tests share, built from explicit points (mm in the
 * source, metres in the layout) so the tests depend on nothing but src/mesh and the
 * polygon memory functions.
 *
 *   outline    120 x 60 mm rectangle centred at the origin
 *   perimeter  5 mm band inside it (outer rectangle minus the 110 x 50 mm rectangle)
 *   heater 0   "diamond", top: band between the rhombus with vertices (+-14, 0), (0, +-14)
 *              about (-25, 0) and the inner rhombus 3 mm inside it (half diagonal
 *              14 - 3 sqrt 2); electrodes "north" and "south" across the band at
 *              the top and bottom vertices (lines inside the heater)
 *   heater 1   "bottom", bottom: rectangle (-35, -5)..(-10, 5), overlapping the diamond;
 *              electrode "pad": square pad (-12.2, -4.5)..(-10.7, -3)
 *   heater 2   "strip", top: rectangle (10, -2)..(40, 2); electrodes "west" and "east"
 *              across its two ends (on its boundary)
 *   seal 0     "tab": rectangle (15, 10)..(35, 18) */
#ifndef R2I2_TESTS_MESH_FIXTURE_H
#define R2I2_TESTS_MESH_FIXTURE_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "geom/layout.h"

#define FIX_MM 1e-3
#define FIX_DIAMOND_X (-25.0)
#define FIX_DIAMOND_R 14.0
#define FIX_DIAMOND_W 3.0

static inline double fix_diamond_inner(void)
{
  return FIX_DIAMOND_R - FIX_DIAMOND_W * sqrt(2.0);
}

static inline void fix_ring(r2i2_ring *r, int n, const double *xy_mm)
{
  r->n = n;
  r->pts = malloc((size_t)n * sizeof *r->pts);
  for (int i = 0; i < n; ++i) {
    r->pts[i].x = xy_mm[2 * i] * FIX_MM;
    r->pts[i].y = xy_mm[2 * i + 1] * FIX_MM;
  }
}

/* A one-polygon region from an outer ring and an optional hole (n_hole 0: none). */
static inline void fix_region(r2i2_region *g, int n, const double *outer_mm, int n_hole,
                       const double *hole_mm)
{
  g->n = 1;
  g->polys = calloc(1, sizeof *g->polys);
  fix_ring(&g->polys[0].outer, n, outer_mm);
  if (n_hole > 0) {
    g->polys[0].nholes = 1;
    g->polys[0].holes = calloc(1, sizeof *g->polys[0].holes);
    fix_ring(&g->polys[0].holes[0], n_hole, hole_mm);
  }
  r2i2_region_normalize(g);
}

static inline void fix_rect(r2i2_region *g, double x0, double y0, double x1, double y1)
{
  double p[8] = {x0, y0, x1, y0, x1, y1, x0, y1};
  fix_region(g, 4, p, 0, NULL);
}

static inline r2i2_point fix_pt(double x_mm, double y_mm)
{
  r2i2_point p = {x_mm * FIX_MM, y_mm * FIX_MM};
  return p;
}

static inline void fix_segment(r2i2_electrode *e, const char *name, r2i2_point a, r2i2_point b)
{
  memset(e, 0, sizeof *e);
  snprintf(e->name, sizeof e->name, "%s", name);
  e->kind = R2I2_ELECTRODE_SEGMENT;
  e->a = a;
  e->b = b;
}

static inline void fix_layout(r2i2_layout *L)
{
  memset(L, 0, sizeof *L);
  double outer[8] = {-60, -30, 60, -30, 60, 30, -60, 30};
  double inset[8] = {-55, -25, 55, -25, 55, 25, -55, 25};
  fix_region(&L->outline, 4, outer, 0, NULL);
  fix_region(&L->perimeter, 4, outer, 4, inset);
  L->perimeter_width = 5 * FIX_MM;

  L->nheaters = 3;
  L->heaters = calloc(3, sizeof *L->heaters);
  r2i2_heater *D = &L->heaters[0], *B = &L->heaters[1], *S = &L->heaters[2];

  const double c = FIX_DIAMOND_X, R = FIX_DIAMOND_R, r = fix_diamond_inner();
  double dout[8] = {c + R, 0, c, R, c - R, 0, c, -R};
  double din[8] = {c + r, 0, c, r, c - r, 0, c, -r};
  snprintf(D->name, sizeof D->name, "diamond");
  D->side = R2I2_SIDE_TOP;
  fix_region(&D->shape, 4, dout, 4, din);
  D->nelectrodes = 2;
  D->electrodes = calloc(2, sizeof *D->electrodes);
  fix_segment(&D->electrodes[0], "north", fix_pt(c, r), fix_pt(c, R));
  fix_segment(&D->electrodes[1], "south", fix_pt(c, -R), fix_pt(c, -r));

  snprintf(B->name, sizeof B->name, "bottom");
  B->side = R2I2_SIDE_BOTTOM;
  fix_rect(&B->shape, -35, -5, -10, 5);
  B->nelectrodes = 1;
  B->electrodes = calloc(1, sizeof *B->electrodes);
  snprintf(B->electrodes[0].name, sizeof B->electrodes[0].name, "pad");
  B->electrodes[0].kind = R2I2_ELECTRODE_PAD;
  fix_rect(&B->electrodes[0].pad, -12.2, -4.5, -10.7, -3);

  snprintf(S->name, sizeof S->name, "strip");
  S->side = R2I2_SIDE_TOP;
  fix_rect(&S->shape, 10, -2, 40, 2);
  S->nelectrodes = 2;
  S->electrodes = calloc(2, sizeof *S->electrodes);
  fix_segment(&S->electrodes[0], "west", fix_pt(10, -2), fix_pt(10, 2));
  fix_segment(&S->electrodes[1], "east", fix_pt(40, -2), fix_pt(40, 2));

  L->nseals = 1;
  L->seals = calloc(1, sizeof *L->seals);
  snprintf(L->seals[0].name, sizeof L->seals[0].name, "tab");
  fix_rect(&L->seals[0].shape, 15, 10, 35, 18);
}

static inline void fix_layout_free(r2i2_layout *L)
{
  r2i2_region_free(&L->outline);
  r2i2_region_free(&L->perimeter);
  for (int h = 0; h < L->nheaters; ++h) {
    r2i2_region_free(&L->heaters[h].shape);
    for (int e = 0; e < L->heaters[h].nelectrodes; ++e)
      r2i2_region_free(&L->heaters[h].electrodes[e].pad);
    free(L->heaters[h].electrodes);
  }
  free(L->heaters);
  for (int s = 0; s < L->nseals; ++s)
    r2i2_region_free(&L->seals[s].shape);
  free(L->seals);
  memset(L, 0, sizeof *L);
}

/* Distance from p to segment a-b (any unit). */
static inline double fix_seg_dist(const double p[2], r2i2_point a, r2i2_point b)
{
  double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((p[0] - a.x) * dx + (p[1] - a.y) * dy) / l2 : 0;
  t = t < 0 ? 0 : t > 1 ? 1 : t;
  return hypot(p[0] - a.x - t * dx, p[1] - a.y - t * dy);
}

#endif
