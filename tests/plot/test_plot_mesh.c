/* Mesh plots: a 40 mm x 20 mm rectangle cut into four triangles around the inner node
 * (10, 5) mm, one class each, with areas 1 : 3 : 3 : 1 (bottom, right, top, left):
 *   - each class covers its share of the filled pixels,
 *   - bottom is below top and right is right of left (y points up),
 *   - the filled region is twice as wide as high (equal scales),
 *   - the pixel at each triangle's centroid has that class's palette colour.
 * Thick segments are drawn in black; a figure with legend, edges, segments and a
 * non-finite unused node still writes. */
#include <math.h>

#include "check.h"
#include "plot/plot.h"
#include "png_check.h"

enum { NCLASS = 4 };

typedef struct {
  long count[NCLASS];
  double cx[NCLASS], cy[NCLASS]; /* pixel centroids */
  int x0, x1, y0, y1;            /* bounding box of all class pixels */
  long black;
} scan_result;

/* Exact palette colours, within 1 level for cairo's 8-bit rounding. */
static int scan(const char *png, cairo_surface_t **out, scan_result *r)
{
  memset(r, 0, sizeof *r);
  r->x0 = r->y0 = 1 << 30;
  r->x1 = r->y1 = -1;
  cairo_surface_t *s = cairo_image_surface_create_from_png(png);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    return 0;
  }
  unsigned char pal[NCLASS][3];
  for (int k = 0; k < NCLASS; ++k)
    r2i2_plot_palette_colour(k, pal[k]);
  int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int rgb[3];
      png_pixel(s, x, y, rgb);
      r->black += rgb[0] + rgb[1] + rgb[2] == 0;
      for (int k = 0; k < NCLASS; ++k)
        if (colour_distance(rgb, pal[k]) <= 1) {
          r->count[k]++;
          r->cx[k] += x;
          r->cy[k] += y;
          r->x0 = x < r->x0 ? x : r->x0;
          r->x1 = x > r->x1 ? x : r->x1;
          r->y0 = y < r->y0 ? y : r->y0;
          r->y1 = y > r->y1 ? y : r->y1;
        }
    }
  for (int k = 0; k < NCLASS; ++k)
    if (r->count[k]) {
      r->cx[k] /= r->count[k];
      r->cy[k] /= r->count[k];
    }
  *out = s;
  return 1;
}

int main(void)
{
  const double xy[12] = {0, 0, 0.04, 0, 0.04, 0.02, 0, 0.02, 0.01, 0.005, NAN, NAN};
  const int tri[12] = {0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4};
  const int cls[4] = {0, 1, 2, 3};
  const double area[4] = {1e-4, 3e-4, 3e-4, 1e-4}; /* m^2, sum 0.04 * 0.02 */

  CHECK_OK(r2i2_plot_mesh("mesh_plain.png", "four regions", 5, xy, 4, tri, cls, NCLASS, NULL,
                          0, NULL, 0, NULL, NULL));
  long w, h;
  CHECK(png_size("mesh_plain.png", &w, &h) && w == 900 && h == 600);
  cairo_surface_t *s = NULL;
  scan_result r;
  CHECK(scan("mesh_plain.png", &s, &r));
  if (s) {
    long total = 0;
    for (int k = 0; k < NCLASS; ++k)
      total += r.count[k];
    /* Shares of the filled pixels: only the antialiased border pixels (perimeter about
     * 1/100 of the area in pixels here) are not counted, so 1 % absolute. */
    for (int k = 0; k < NCLASS; ++k) {
      printf("class %d: %ld pixels, share %.4f (area share %.4f)\n", k, r.count[k],
             (double)r.count[k] / (double)total, area[k] / 8e-4);
      CHECK_ABS((double)r.count[k] / (double)total, area[k] / 8e-4, 0.01);
    }
    CHECK(r.cy[0] > r.cy[2]); /* bottom triangle lower in the image */
    CHECK(r.cx[1] > r.cx[3]); /* right triangle further right */
    double bw = r.x1 - r.x0 + 1, bh = r.y1 - r.y0 + 1;
    printf("filled box %.0f x %.0f px, aspect %.4f\n", bw, bh, bw / bh);
    CHECK_REL(bw / bh, 2.0, 0.02); /* 2 px out of ~300 */
    for (int k = 0; k < NCLASS; ++k) {
      const int *v = &tri[3 * k];
      double mx = (xy[2 * v[0]] + xy[2 * v[1]] + xy[2 * v[2]]) / 3;
      double my = (xy[2 * v[0] + 1] + xy[2 * v[1] + 1] + xy[2 * v[2] + 1]) / 3;
      int px = (int)lround(r.x0 + mx / 0.04 * bw), py = (int)lround(r.y1 - my / 0.02 * bh);
      int rgb[3];
      unsigned char want[3];
      png_pixel(s, px, py, rgb);
      r2i2_plot_palette_colour(k, want);
      CHECK(colour_distance(rgb, want) <= 1);
    }
    cairo_surface_destroy(s);
  }

  /* The same figure with thick segments along the bottom and right sides: 60 mm of
   * 3 px black line at more than 5 px/mm gives over 900 more black pixels (the rest of
   * the black, text and frame, is the same in both). */
  const int seg[4] = {0, 1, 1, 2};
  CHECK_OK(r2i2_plot_mesh("mesh_seg.png", "four regions", 5, xy, 4, tri, cls, NCLASS, NULL, 2,
                          seg, 0, NULL, NULL));
  scan_result f;
  s = NULL;
  CHECK(scan("mesh_seg.png", &s, &f));
  cairo_surface_destroy(s);
  printf("black pixels: %ld plain, %ld with segments\n", r.black, f.black);
  CHECK(f.black - r.black > 900);

  /* Legend, edges, segments and an unused NaN node: still written at full size. */
  const char *names[NCLASS] = {"film", "seal", "electrode", "air"};
  CHECK_OK(r2i2_plot_mesh("mesh_full.png", "heat seal: regions", 6, xy, 4, tri, cls, NCLASS,
                          names, 2, seg, 1, NULL, NULL));
  CHECK(png_size("mesh_full.png", &w, &h) && w == 900 && h == 600);

  /* A marked point (the inlet): a black-ringed disc there and its copy in a legend row.
   * Exactly black are the cores of the 2 px ring and the centre dot, about 35 pixels each
   * copy (the antialiased rim and the legend text are grey): more than 50 in all. */
  const double at[2] = {0.03, 0.015};
  CHECK_OK(r2i2_plot_mesh("mesh_mark.png", "heat seal: regions", 6, xy, 4, tri, cls, NCLASS, names, 2, seg, 1, at,
                          "inlet"));
  scan_result fm, mk;
  CHECK(scan("mesh_full.png", &s, &fm));
  cairo_surface_destroy(s);
  CHECK(scan("mesh_mark.png", &s, &mk));
  cairo_surface_destroy(s);
  printf("black pixels: %ld without the marked point, %ld with it\n", fm.black, mk.black);
  CHECK(mk.black - fm.black > 50);

  /* Errors name the triangle, the value and the range. */
  const int badcls[4] = {0, 1, 7, 3};
  CHECK_FAILS(r2i2_plot_mesh("bad.png", NULL, 5, xy, 4, tri, badcls, NCLASS, names, 0, NULL, 0, NULL, NULL),
              R2I2_INTERNAL, "triangle 2 has class 7, expected 0 to 3");
  const int badseg[2] = {0, 9};
  CHECK_FAILS(r2i2_plot_mesh("bad.png", NULL, 5, xy, 4, tri, cls, NCLASS, names, 1, badseg, 0, NULL, NULL),
              R2I2_INTERNAL, "segment 0 uses node 9");
  CHECK_FAILS(r2i2_plot_mesh("no_such_dir/m.png", NULL, 5, xy, 4, tri, NULL, 0, NULL, 0, NULL,
                             0, NULL, NULL),
              R2I2_IO, "no_such_dir/m.png");
  return check_result("test_plot_mesh");
}
