/* Surface figures, on surfaces whose Gaussian curvature is known exactly:
 *   - a saddle z = (x^2 - y^2) / (2 R), K = -1/R^2 at its centre (the value given
 *     everywhere), on the colour range [-2/R^2, 2/R^2]: diverging, K at t = 0.25;
 *   - a spherical cap of radius R, K = +1/R^2, on the automatic range: one sign, constant,
 *     so the sequential map at t = 0.5;
 * the PNG has the requested size, the pixel where the centre is drawn has the map's
 * colour at K times the shade of the centre's normal (z), the corners are white and
 * every node is drawn inside the picture. A spike at one node leaves the automatic
 * range (and the centre's colour) as it was; values that are all NaN draw grey; a
 * triangle with a repeated corner or a non-finite corner is skipped; no triangles give
 * the frame alone; bad arguments fail with their codes. */
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "plot/surface.h"
#include "png_check.h"

enum { N = 40 }; /* grid cells per side */
enum { NN = (N + 1) * (N + 1), NT = 2 * N * N };

static const double R = 0.0487; /* m: curvature radius */
static const double A = 0.0262; /* m: half side of the grid */

typedef struct {
  double xyz[3 * (NN + 1)]; /* one spare node, for the non-finite corner */
  int tri[3 * (NT + 2)];    /* two spare triangles, for the degenerate ones */
  double value[NN + 1];
} surface;

/* z(x, y) on the (N+1)^2 grid over [-A, A]^2, value K everywhere; the centre is node
 * NN/2. */
static void grid(surface *s, double (*z)(double, double), double K)
{
  for (int j = 0; j <= N; ++j)
    for (int i = 0; i <= N; ++i) {
      int k = j * (N + 1) + i;
      double x = -A + 2 * A * i / N, y = -A + 2 * A * j / N;
      s->xyz[3 * k] = x;
      s->xyz[3 * k + 1] = y;
      s->xyz[3 * k + 2] = z(x, y);
      s->value[k] = K;
    }
  int t = 0;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) {
      int a = j * (N + 1) + i, b = a + 1, c = a + N + 1, d = c + 1;
      const int v[6] = {a, b, d, a, d, c};
      memcpy(&s->tri[3 * t], v, sizeof v);
      t += 2;
    }
}

static double saddle(double x, double y) { return (x * x - y * y) / (2 * R); }
static double cap(double x, double y) { return sqrt(R * R - x * x - y * y) - R; }

/* The pixel where the figure draws point p (the value's presence sets the layout). */
static void pixel_of(const r2i2_surface_opts *o, const surface *s, const double p[3], int *x, int *y)
{
  double px[2] = {-1, -1};
  CHECK_OK(r2i2_plot_surface_pixel(o, NN, s->xyz, s->value, p, px));
  *x = (int)floor(px[0]);
  *y = (int)floor(px[1]);
}

/* The colour map's entry at t shaded for the normal z, as the figure draws it. */
static void expected(const r2i2_surface_opts *o, r2i2_colourmap map, double t, unsigned char want[3])
{
  const double up[3] = {0, 0, 1};
  double sh = r2i2_plot_surface_shade(o, up);
  unsigned char c[3];
  r2i2_plot_colourmap(map, t, c);
  for (int k = 0; k < 3; ++k)
    want[k] = (unsigned char)lround(sh * c[k]);
}

/* The figure's size, its centre pixel against want (within 3 levels: the neighbouring
 * faces' normals tilt by h/R = 0.03 rad, a level or two of shade), white corners and
 * every node drawn inside the picture. */
static void check_figure(const char *png, const r2i2_surface_opts *o, const surface *s, int w, int h,
                         const unsigned char want[3])
{
  long pw, ph;
  CHECK(png_size(png, &pw, &ph) && pw == w && ph == h);
  cairo_surface_t *img = cairo_image_surface_create_from_png(png);
  CHECK(cairo_surface_status(img) == CAIRO_STATUS_SUCCESS);
  if (cairo_surface_status(img) == CAIRO_STATUS_SUCCESS) {
    int x, y, rgb[3];
    const double centre[3] = {0, 0, 0};
    pixel_of(o, s, centre, &x, &y);
    png_pixel(img, x, y, rgb);
    printf("%s: centre drawn at (%d, %d): %d %d %d, want %d %d %d\n", png, x, y, rgb[0], rgb[1], rgb[2], want[0],
           want[1], want[2]);
    CHECK(colour_distance(rgb, want) <= 3);
    static const unsigned char white[3] = {255, 255, 255};
    const int corner[4][2] = {{2, 2}, {w - 3, 2}, {2, h - 3}, {w - 3, h - 3}};
    for (int k = 0; k < 4; ++k) {
      png_pixel(img, corner[k][0], corner[k][1], rgb);
      CHECK(colour_distance(rgb, white) == 0);
    }
    int inside = 1;
    for (int k = 0; k < NN; ++k) {
      pixel_of(o, s, &s->xyz[3 * k], &x, &y);
      inside &= x >= 10 && y >= 10 && x < w - 10 && y < h - 10;
    }
    CHECK(inside);
  }
  cairo_surface_destroy(img);
}

static void check_bad_input(surface *s)
{
  r2i2_surface_opts o = {0};
  CHECK_FAILS(r2i2_plot_surface("bad.png", &o, NN, s->xyz, -1, s->tri, s->value), R2I2_INTERNAL, "-1 triangles");
  CHECK_FAILS(r2i2_plot_surface("bad.png", &o, NN, NULL, NT, s->tri, s->value), R2I2_INTERNAL, "no positions");
  CHECK_FAILS(r2i2_plot_surface("bad.png", &o, 0, s->xyz, NT, s->tri, s->value), R2I2_INTERNAL, "0 nodes");
  CHECK_FAILS(r2i2_plot_surface("bad.png", &o, NN, s->xyz, NT, NULL, s->value), R2I2_INTERNAL, "connectivity");
  CHECK_FAILS(r2i2_plot_surface(NULL, &o, NN, s->xyz, NT, s->tri, s->value), R2I2_INTERNAL, "no file name");
  int keep = s->tri[5];
  s->tri[5] = NN;
  CHECK_FAILS(r2i2_plot_surface("bad.png", &o, NN, s->xyz, NT, s->tri, s->value), R2I2_INTERNAL, "uses node");
  s->tri[5] = keep;
  o.width = 50;
  CHECK_FAILS(r2i2_plot_surface("bad.png", &o, NN, s->xyz, NT, s->tri, s->value), R2I2_USAGE, "50 x 900");
  o.width = 0;
  o.elevation = 120;
  CHECK_FAILS(r2i2_plot_surface("bad.png", &o, NN, s->xyz, NT, s->tri, s->value), R2I2_USAGE, "elevation");
  o.elevation = 0;
  o.value_min = 2;
  o.value_max = 1;
  CHECK_FAILS(r2i2_plot_surface("bad.png", &o, NN, s->xyz, NT, s->tri, s->value), R2I2_USAGE, "colour range");
  o.value_min = o.value_max = 0;
  CHECK_FAILS(r2i2_plot_surface("no/such/folder/bad.png", &o, NN, s->xyz, NT, s->tri, s->value), R2I2_IO,
              "no/such/folder/bad.png");
}

int main(void)
{
  surface *s = calloc(1, sizeof *s);
  if (!s)
    return 1;
  unsigned char want[3];

  const double K_saddle = -1 / (R * R);
  grid(s, saddle, K_saddle);
  r2i2_surface_opts o = {.title = "saddle z = (x\xc2\xb2 - y\xc2\xb2) / 2R",
                         .subtitle = "K = -1/R\xc2\xb2",
                         .value_name = "Gaussian curvature K",
                         .value_unit = "1/m\xc2\xb2",
                         .value_min = 2 * K_saddle,
                         .value_max = -2 * K_saddle};
  CHECK_OK(r2i2_plot_surface("surface_saddle.png", &o, NN, s->xyz, NT, s->tri, s->value));
  expected(&o, R2I2_COLOURMAP_DIVERGING, 0.25, want);
  check_figure("surface_saddle.png", &o, s, 1200, 900, want);

  /* one node's spike does not move the automatic range: constant -1/R^2 on 1680 of 1681
   * nodes is both of its 1 % and 99 % quantiles, so the sequential map's middle */
  r2i2_surface_opts oa = o;
  oa.value_min = oa.value_max = 0;
  s->value[0] = 1e6;
  CHECK_OK(r2i2_plot_surface("surface_spike.png", &oa, NN, s->xyz, NT, s->tri, s->value));
  expected(&oa, R2I2_COLOURMAP_SEQUENTIAL, 0.5, want);
  check_figure("surface_spike.png", &oa, s, 1200, 900, want);

  /* no values: grey; a triangle with a repeated corner and one with a non-finite
   * corner are skipped */
  for (int k = 0; k < NN; ++k)
    s->value[k] = NAN;
  s->xyz[3 * NN] = s->xyz[3 * NN + 1] = s->xyz[3 * NN + 2] = NAN;
  s->value[NN] = K_saddle;
  const int bad[6] = {0, 0, 1, NN, 1, 2};
  memcpy(&s->tri[3 * NT], bad, sizeof bad);
  CHECK_OK(r2i2_plot_surface("surface_nan.png", &o, NN + 1, s->xyz, NT + 2, s->tri, s->value));
  expected(&o, R2I2_COLOURMAP_SEQUENTIAL, NAN, want);
  check_figure("surface_nan.png", &o, s, 1200, 900, want);

  grid(s, cap, 1 / (R * R));
  r2i2_surface_opts oc = {.title = "spherical cap",
                          .value_name = "Gaussian curvature K",
                          .value_unit = "1/m\xc2\xb2",
                          .width = 800,
                          .height = 600,
                          .azimuth = 20,
                          .elevation = 40};
  CHECK_OK(r2i2_plot_surface("surface_cap.png", &oc, NN, s->xyz, NT, s->tri, s->value));
  expected(&oc, R2I2_COLOURMAP_SEQUENTIAL, 0.5, want);
  check_figure("surface_cap.png", &oc, s, 800, 600, want);

  /* no triangles: the frame alone (white where the surface would be) */
  CHECK_OK(r2i2_plot_surface("surface_empty.png", &oc, NN, s->xyz, 0, NULL, s->value));
  memset(want, 255, 3);
  check_figure("surface_empty.png", &oc, s, 800, 600, want);

  check_bad_input(s);
  free(s);
  return check_result("test_plot_surface");
}
