/* r2i2 — PNG figures of a surface in 3-D with cairo (see surface.h).
 *
 * The view is orthographic: a point p goes to screen (p . r, p . u) with r the screen's
 * right, u its up and e the direction toward the viewer, all unit vectors from the
 * azimuth phi and elevation theta:
 *   e = (sin phi cos theta, -cos phi cos theta, sin theta), r = (cos phi, sin phi, 0),
 *   u = e x r = (-sin theta sin phi, sin theta cos phi, cos theta).
 * The picture's layout is arithmetic on the image size alone (bands for the titles, the
 * colour bar, the scale bar and the triad; text scaled with the image), so that
 * r2i2_plot_surface_pixel places a point exactly where the figure draws it.
 *
 * With plot.c (line and mesh figures, the same fonts and white ground) this is where r2i2
 * calls cairo; the text and PNG helpers below follow plot.c's. */
#include "plot/surface.h"

#include <cairo.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "plot/plot.h"
#include "plot/plot_text.h"

enum { SURF_MAX_SIZE = 20000, SURF_VIRIDIS_STOPS = 17, SURF_COOLWARM_STOPS = 33, SURF_MAX_TICKS = 32 };

static const double surf_pi = 3.14159265358979323846;

/* matplotlib's viridis (256 entries, CC0) at entries 0, 16, ..., 240 and 255: linear
 * between them it is within 1/255 of the full table. */
static const double viridis[SURF_VIRIDIS_STOPS][3] = {
    {0.267004, 0.004874, 0.329415}, {0.282327, 0.094955, 0.417331}, {0.278826, 0.175490, 0.483397},
    {0.258965, 0.251537, 0.524736}, {0.229739, 0.322361, 0.545706}, {0.199430, 0.387607, 0.554642},
    {0.172719, 0.448791, 0.557885}, {0.149039, 0.508051, 0.557250}, {0.127568, 0.566949, 0.550556},
    {0.120638, 0.625828, 0.533488}, {0.157851, 0.683765, 0.501686}, {0.246070, 0.738910, 0.452024},
    {0.369214, 0.788888, 0.382914}, {0.515992, 0.831158, 0.294279}, {0.678489, 0.863742, 0.189503},
    {0.845561, 0.887322, 0.099702}, {0.993248, 0.906157, 0.143936}};

/* Moreland's "cool to warm" (Diverging Color Maps for Scientific Visualization, 2009),
 * his 33-entry table at t = k / 32. */
static const double coolwarm[SURF_COOLWARM_STOPS][3] = {
    {0.2298057, 0.298717966, 0.753683153},   {0.26623388, 0.353094838, 0.801466763},
    {0.30386891, 0.406535296, 0.84495867},   {0.342804478, 0.458757618, 0.883725899},
    {0.38301334, 0.50941904, 0.917387822},   {0.424369608, 0.558148092, 0.945619588},
    {0.46666708, 0.604562568, 0.968154911},  {0.509635204, 0.648280772, 0.98478814},
    {0.552953156, 0.688929332, 0.995375608}, {0.596262162, 0.726149107, 0.999836203},
    {0.639176211, 0.759599947, 0.998151185}, {0.681291281, 0.788964712, 0.990363227},
    {0.722193294, 0.813952739, 0.976574709}, {0.761464949, 0.834302879, 0.956945269},
    {0.798691636, 0.849786142, 0.931688648}, {0.833466556, 0.860207984, 0.901068838},
    {0.865395197, 0.86541021, 0.865395561},  {0.897787179, 0.848937047, 0.820880546},
    {0.924127593, 0.827384882, 0.774508472}, {0.944468518, 0.800927443, 0.726736146},
    {0.958852946, 0.769767752, 0.678007945}, {0.96732803, 0.734132809, 0.628751763},
    {0.969954137, 0.694266682, 0.579375448}, {0.966811177, 0.650421156, 0.530263762},
    {0.958003065, 0.602842431, 0.481775914}, {0.943660866, 0.551750968, 0.434243684},
    {0.923944917, 0.49730856, 0.387970225},  {0.89904617, 0.439559467, 0.343229596},
    {0.869186849, 0.378313092, 0.300267182}, {0.834620542, 0.312874446, 0.259301199},
    {0.795631745, 0.24128379, 0.220525627},  {0.752534934, 0.157246067, 0.184115123},
    {0.705673158, 0.01555616, 0.150232812}};

/* No value: a mid grey, darker than the diverging map's neutral centre (0.87). */
static const unsigned char nan_grey[3] = {150, 150, 150};
/* value NULL: a light blue-grey that shading turns into the shape's relief. */
static const unsigned char plain_colour[3] = {176, 196, 222};

/* The map's stop k and where it sits in [0, 1]. */
static const double *map_stop(r2i2_colourmap map, int k, double *t)
{
  if (map == R2I2_COLOURMAP_DIVERGING) {
    *t = k / (double)(SURF_COOLWARM_STOPS - 1);
    return coolwarm[k];
  }
  *t = (k < SURF_VIRIDIS_STOPS - 1 ? 16 * k : 255) / 255.0;
  return viridis[k];
}

static int map_stops(r2i2_colourmap map)
{
  return map == R2I2_COLOURMAP_DIVERGING ? SURF_COOLWARM_STOPS : SURF_VIRIDIS_STOPS;
}

void r2i2_plot_colourmap(r2i2_colourmap map, double t, unsigned char rgb[3])
{
  if (isnan(t)) {
    memcpy(rgb, nan_grey, 3);
    return;
  }
  t = fmin(fmax(t, 0.0), 1.0);
  int n = map_stops(map), k = 1;
  double t0, t1;
  const double *c0 = map_stop(map, 0, &t0), *c1 = map_stop(map, 1, &t1);
  while (k < n - 1 && t > t1) {
    ++k;
    c0 = c1;
    t0 = t1;
    c1 = map_stop(map, k, &t1);
  }
  double f = (t - t0) / (t1 - t0);
  for (int c = 0; c < 3; ++c)
    rgb[c] = (unsigned char)lround(255.0 * (c0[c] + f * (c1[c] - c0[c])));
}

/* ---------------------------------------------------------------- view and layout */

typedef struct {
  int width, height;
  double s;                /* text and mark scale: 1 at 1200 x 900 */
  double e[3], r[3], u[3]; /* toward the viewer, screen right, screen up */
  double box[4];           /* the drawing's area: x0, y0, x1, y1 pixels */
  double scale;            /* pixels per m */
  double ox, oy;           /* pixel of the origin */
  double extent;           /* projected width of the drawing, m (0: nothing finite) */
} surf_frame;

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void to_pixel(const surf_frame *f, const double *p, double px[2])
{
  px[0] = f->ox + f->scale * dot3(p, f->r);
  px[1] = f->oy - f->scale * dot3(p, f->u);
}

static int finite3(const double *p) { return isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]); }

static int check_input(const char *png, const r2i2_surface_opts *o, int nnodes, const double *xyz, int ntri,
                       const int *tri)
{
  R2I2_CHECK(nnodes > 0 && xyz, R2I2_INTERNAL, "surface figure '%s': %d nodes%s, expected some with positions", png,
             nnodes, xyz ? "" : " and no positions");
  R2I2_CHECK(ntri >= 0 && (ntri == 0 || tri), R2I2_INTERNAL, "surface figure '%s': %d triangles without connectivity",
             png, ntri);
  for (long i = 0; i < 3L * ntri; ++i)
    R2I2_CHECK(tri[i] >= 0 && tri[i] < nnodes, R2I2_INTERNAL,
               "surface figure '%s': triangle %ld uses node %d, expected 0 to %d", png, i / 3, tri[i], nnodes - 1);
  int w = o->width > 0 ? o->width : 1200, h = o->height > 0 ? o->height : 900;
  R2I2_CHECK(w >= 100 && h >= 100 && w <= SURF_MAX_SIZE && h <= SURF_MAX_SIZE, R2I2_USAGE,
             "surface figure '%s': size %d x %d pixels, expected 100 to %d on each side", png, w, h, SURF_MAX_SIZE);
  R2I2_CHECK(isfinite(o->azimuth) && isfinite(o->elevation) && fabs(o->elevation) <= 90, R2I2_USAGE,
             "surface figure '%s': view azimuth %g deg, elevation %g deg; expected finite angles, the "
             "elevation from -90 to 90",
             png, o->azimuth, o->elevation);
  R2I2_CHECK(isfinite(o->value_min) && isfinite(o->value_max) && o->value_min <= o->value_max, R2I2_USAGE,
             "surface figure '%s': colour range [%g, %g], expected finite limits, the first not above the second", png,
             o->value_min, o->value_max);
  R2I2_CHECK(o->clip >= 0 && o->clip <= 0.5, R2I2_USAGE, "surface figure '%s': clip %g, expected a share from 0 to 0.5",
             png, o->clip);
  return 0;
}

static void view_axes(const r2i2_surface_opts *o, surf_frame *f)
{
  double az = o->azimuth, el = o->elevation;
  if (az == 0 && el == 0) {
    az = 35;
    el = 30;
  }
  double p = az * surf_pi / 180, t = el * surf_pi / 180;
  const double e[3] = {sin(p) * cos(t), -cos(p) * cos(t), sin(t)}, r[3] = {cos(p), sin(p), 0};
  const double u[3] = {-sin(t) * sin(p), sin(t) * cos(p), cos(t)};
  memcpy(f->e, e, sizeof e);
  memcpy(f->r, r, sizeof r);
  memcpy(f->u, u, sizeof u);
}

/* The bands around the drawing: titles on top, the colour bar on the right (when there
 * is a value), the triad and the scale bar below. */
static void layout_box(const r2i2_surface_opts *o, int has_value, surf_frame *f)
{
  double s = f->s;
  double top = 24 * s + (o->title && o->title[0] ? 34 * s : 0) + (o->subtitle && o->subtitle[0] ? 26 * s : 0);
  f->box[0] = 30 * s;
  f->box[1] = top;
  f->box[2] = f->width - (has_value ? 230 : 30) * s;
  f->box[3] = f->height - 110 * s;
}

/* Scale and offset that put the projection of every finite node inside the box,
 * centred. */
static void fit(int nnodes, const double *xyz, surf_frame *f)
{
  double xmin = DBL_MAX, xmax = -DBL_MAX, ymin = DBL_MAX, ymax = -DBL_MAX;
  for (int i = 0; i < nnodes; ++i) {
    const double *p = &xyz[3 * i];
    if (!finite3(p))
      continue;
    double x = dot3(p, f->r), y = dot3(p, f->u);
    xmin = fmin(xmin, x);
    xmax = fmax(xmax, x);
    ymin = fmin(ymin, y);
    ymax = fmax(ymax, y);
  }
  if (xmin > xmax) { /* nothing finite: an empty 0.1 m square */
    xmin = ymin = -0.05;
    xmax = ymax = 0.05;
  }
  f->extent = xmax - xmin;
  double bw = f->box[2] - f->box[0], bh = f->box[3] - f->box[1];
  double dx = xmax - xmin, dy = ymax - ymin;
  double big = fmax(dx, dy) > 0 ? fmax(dx, dy) : 0.1;
  double sx = dx > 1e-9 * big ? bw / dx : INFINITY, sy = dy > 1e-9 * big ? bh / dy : INFINITY;
  f->scale = fmin(sx, sy);
  if (!isfinite(f->scale))
    f->scale = fmin(bw, bh) / big;
  f->ox = 0.5 * (f->box[0] + f->box[2]) - f->scale * 0.5 * (xmin + xmax);
  f->oy = 0.5 * (f->box[1] + f->box[3]) + f->scale * 0.5 * (ymin + ymax);
}

static int make_frame(const char *png, const r2i2_surface_opts *o, int nnodes, const double *xyz, int ntri,
                      const int *tri, int has_value, surf_frame *f)
{
  R2I2_CALL(check_input(png, o, nnodes, xyz, ntri, tri));
  memset(f, 0, sizeof *f);
  f->width = o->width > 0 ? o->width : 1200;
  f->height = o->height > 0 ? o->height : 900;
  f->s = fmin(f->width / 1200.0, f->height / 900.0);
  view_axes(o, f);
  layout_box(o, has_value, f);
  fit(nnodes, xyz, f);
  return 0;
}

int r2i2_plot_surface_pixel(const r2i2_surface_opts *o, int nnodes, const double *xyz, const double *value,
                            const double p[3], double px[2])
{
  r2i2_surface_opts def = {0};
  surf_frame f;
  R2I2_CHECK(p && px, R2I2_INTERNAL, "r2i2_plot_surface_pixel: no point or no result");
  R2I2_CALL(make_frame("(pixel)", o ? o : &def, nnodes, xyz, 0, NULL, value != NULL, &f));
  to_pixel(&f, p, px);
  return 0;
}

static double shade_in(const surf_frame *f, const double n[3])
{
  double l[3];
  for (int c = 0; c < 3; ++c)
    l[c] = -0.8 * f->r[c] + 0.8 * f->u[c] + f->e[c];
  double nl = dot3(n, l) / sqrt(dot3(l, l) * dot3(n, n));
  return 0.35 + 0.65 * fabs(nl);
}

double r2i2_plot_surface_shade(const r2i2_surface_opts *o, const double n[3])
{
  r2i2_surface_opts def = {0};
  surf_frame f;
  view_axes(o ? o : &def, &f);
  return shade_in(&f, n);
}

/* ---------------------------------------------------------------- colour range */

typedef struct {
  int has_value;
  r2i2_colourmap map;
  double lo, hi;
  int below, above; /* some finite value lies below lo / above hi */
} surf_range;

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* Quantile q of n sorted values (linear between neighbours). */
static double quantile(const double *v, int n, double q)
{
  double k = q * (n - 1);
  int i = (int)floor(k);
  if (i >= n - 1)
    return v[n - 1];
  return v[i] + (k - i) * (v[i + 1] - v[i]);
}

/* lo and hi from the finite values (see surface.h); 0 and 1 when there are none. */
static int auto_range(const char *png, double clip, int nnodes, const double *value, double *lo, double *hi)
{
  double *v = malloc((size_t)nnodes * sizeof *v);
  R2I2_CHECK(v, R2I2_MEMORY, "surface figure '%s': cannot sort %d values", png, nnodes);
  int n = 0;
  for (int i = 0; i < nnodes; ++i)
    if (isfinite(value[i]))
      v[n++] = value[i];
  *lo = 0;
  *hi = 1;
  if (n > 0) {
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    *lo = quantile(v, n, 0.5 * clip);
    *hi = quantile(v, n, 1 - 0.5 * clip);
    if (*lo < 0 && *hi > 0) {
      for (int i = 0; i < n; ++i)
        v[i] = fabs(v[i]);
      qsort(v, (size_t)n, sizeof *v, cmp_double);
      *hi = quantile(v, n, 1 - clip);
      *lo = -*hi;
    }
  }
  free(v);
  return 0;
}

static int value_range(const char *png, const r2i2_surface_opts *o, int nnodes, const double *value, surf_range *rg)
{
  memset(rg, 0, sizeof *rg);
  if (!value)
    return 0;
  rg->has_value = 1;
  double lo = o->value_min, hi = o->value_max;
  if (!(hi > lo))
    R2I2_CALL(auto_range(png, o->clip > 0 ? o->clip : 0.02, nnodes, value, &lo, &hi));
  if (hi - lo <= 1e-12 * fmax(fabs(lo), fabs(hi))) { /* constant */
    double pad = lo != 0 ? 0.1 * fabs(lo) : 1.0;
    lo -= pad;
    hi += pad;
  }
  rg->map = R2I2_COLOURMAP_SEQUENTIAL;
  if (lo < 0 && hi > 0) {
    rg->map = R2I2_COLOURMAP_DIVERGING;
    hi = fmax(-lo, hi);
    lo = -hi;
  }
  rg->lo = lo;
  rg->hi = hi;
  for (int i = 0; i < nnodes; ++i) {
    rg->below |= value[i] < lo;
    rg->above |= value[i] > hi;
  }
  return 0;
}

/* ---------------------------------------------------------------- faces */

typedef struct {
  double depth; /* toward the viewer */
  int t;
} surf_face;

static int cmp_face(const void *a, const void *b)
{
  double x = ((const surf_face *)a)->depth, y = ((const surf_face *)b)->depth;
  return x < y ? -1 : x > y;
}

/* The unit normal of triangle v; 0 when it has a non-finite corner or no area. */
static int face_normal(const double *xyz, const int *v, double n[3])
{
  const double *a = &xyz[3 * v[0]], *b = &xyz[3 * v[1]], *c = &xyz[3 * v[2]];
  if (!finite3(a) || !finite3(b) || !finite3(c))
    return 0;
  double p[3], q[3];
  for (int k = 0; k < 3; ++k) {
    p[k] = b[k] - a[k];
    q[k] = c[k] - a[k];
  }
  n[0] = p[1] * q[2] - p[2] * q[1];
  n[1] = p[2] * q[0] - p[0] * q[2];
  n[2] = p[0] * q[1] - p[1] * q[0];
  double len = sqrt(dot3(n, n));
  if (!(len > 1e-12 * (dot3(p, p) + dot3(q, q))))
    return 0;
  for (int k = 0; k < 3; ++k)
    n[k] /= len;
  return 1;
}

/* The drawable faces, far to near. */
static int sort_faces(const char *png, const surf_frame *f, const double *xyz, int ntri, const int *tri,
                      surf_face **out, int *nout)
{
  *out = NULL;
  *nout = 0;
  surf_face *fc = malloc((size_t)(ntri > 0 ? ntri : 1) * sizeof *fc);
  R2I2_CHECK(fc, R2I2_MEMORY, "surface figure '%s': cannot sort %d triangles", png, ntri);
  int n = 0;
  for (int t = 0; t < ntri; ++t) {
    const int *v = &tri[3 * t];
    double nrm[3];
    if (!face_normal(xyz, v, nrm))
      continue;
    double d = 0;
    for (int k = 0; k < 3; ++k)
      d += dot3(&xyz[3 * v[k]], f->e);
    fc[n++] = (surf_face){d / 3, t};
  }
  qsort(fc, (size_t)n, sizeof *fc, cmp_face);
  *out = fc;
  *nout = n;
  return 0;
}

/* The face's colour before shading, the mean of its nodes' finite values; returns 1
 * when it has none (grey). */
static int face_colour(const surf_range *rg, const double *value, const int *v, unsigned char rgb[3])
{
  if (!rg->has_value) {
    memcpy(rgb, plain_colour, 3);
    return 0;
  }
  double sum = 0;
  int m = 0;
  for (int k = 0; k < 3; ++k)
    if (isfinite(value[v[k]])) {
      sum += value[v[k]];
      ++m;
    }
  r2i2_plot_colourmap(rg->map, m ? (sum / m - rg->lo) / (rg->hi - rg->lo) : NAN, rgb);
  return m == 0;
}

/* Corner k's colour: its node's value, or the face's where the node has none. */
static void corner_colour(const surf_range *rg, const double *value, const int *v, int k, const unsigned char face[3],
                          unsigned char rgb[3])
{
  if (rg->has_value && isfinite(value[v[k]]))
    r2i2_plot_colourmap(rg->map, (value[v[k]] - rg->lo) / (rg->hi - rg->lo), rgb);
  else
    memcpy(rgb, face, 3);
}

/* The faces far to near as one mesh pattern of triangles (later patches paint over
 * earlier ones), each corner's colour times the face's shade, interpolated across the
 * face (Gouraud). Pixel coordinates times zoom. Returns the count without a value. */
static int face_mesh(const surf_frame *f, int zoom, const double *xyz, const int *tri, const double *value,
                     const surf_range *rg, const surf_face *fc, int nf, cairo_pattern_t *mesh)
{
  int grey = 0;
  for (int i = 0; i < nf; ++i) {
    const int *v = &tri[3 * fc[i].t];
    double nrm[3], px[2];
    face_normal(xyz, v, nrm);
    unsigned char face[3], rgb[3];
    grey += face_colour(rg, value, v, face);
    double sh = shade_in(f, nrm) / 255.0;
    cairo_mesh_pattern_begin_patch(mesh);
    for (int k = 0; k < 3; ++k) {
      to_pixel(f, &xyz[3 * v[k]], px);
      if (k == 0)
        cairo_mesh_pattern_move_to(mesh, zoom * px[0], zoom * px[1]);
      else
        cairo_mesh_pattern_line_to(mesh, zoom * px[0], zoom * px[1]);
    }
    for (int k = 0; k < 3; ++k) {
      corner_colour(rg, value, v, k, face, rgb);
      cairo_mesh_pattern_set_corner_color_rgb(mesh, k, sh * rgb[0], sh * rgb[1], sh * rgb[2]);
    }
    cairo_mesh_pattern_end_patch(mesh);
  }
  return grey;
}

/* The faces drawn at twice the picture's size and painted down onto it: a mesh
 * pattern's edges are not antialiased, the average of 2 x 2 samples is (faces filled one
 * by one would be, but the background would show through their shared edges). Pictures
 * over 16 megapixels are drawn at their size. *grey: the count of faces without a value. */
static int draw_faces(const char *png, cairo_t *cr, const surf_frame *f, const double *xyz, const int *tri,
                      const double *value, const surf_range *rg, const surf_face *fc, int nf, int *grey)
{
  int zoom = (double)f->width * f->height <= 16e6 ? 2 : 1;
  cairo_surface_t *big = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, zoom * f->width, zoom * f->height);
  cairo_pattern_t *mesh = cairo_pattern_create_mesh();
  *grey = face_mesh(f, zoom, xyz, tri, value, rg, fc, nf, mesh);
  cairo_t *bc = cairo_create(big);
  cairo_set_source(bc, mesh);
  cairo_paint(bc);
  cairo_status_t st = cairo_status(bc);
  if (st == CAIRO_STATUS_SUCCESS) {
    cairo_save(cr);
    cairo_scale(cr, 1.0 / zoom, 1.0 / zoom);
    cairo_set_source_surface(cr, big, 0, 0);
    cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_GOOD);
    cairo_paint(cr);
    cairo_restore(cr);
  }
  cairo_destroy(bc);
  cairo_pattern_destroy(mesh);
  cairo_surface_destroy(big);
  R2I2_CHECK(st == CAIRO_STATUS_SUCCESS, R2I2_LIBRARY, "surface figure '%s': cannot draw %d triangles: %s (cairo)", png,
             nf, cairo_status_to_string(st));
  return 0;
}

/* ---------------------------------------------------------------- text */

/* A line of text centred at y, its size reduced until it fits the width. */
static void draw_line_fitted(cairo_t *cr, const surf_frame *f, double y, double size, int bold, const char *s)
{
  if (!s || !s[0])
    return;
  r2i2_plot_font(cr, size, bold);
  double w = r2i2_plot_text_width(cr, s), room = f->width - 40 * f->s;
  if (w > room)
    r2i2_plot_font(cr, fmax(6.0, size * room / w), bold);
  r2i2_plot_text(cr, 0.5 * f->width, y, 0.5, 0.0, s);
}

static void draw_titles(cairo_t *cr, const surf_frame *f, const r2i2_surface_opts *o)
{
  double s = f->s, y = 18 * s;
  cairo_set_source_rgb(cr, 0, 0, 0);
  if (o->title && o->title[0]) {
    draw_line_fitted(cr, f, y, 22 * s, 1, o->title);
    y += 34 * s;
  }
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  draw_line_fitted(cr, f, y, 16 * s, 0, o->subtitle);
}

/* ---------------------------------------------------------------- colour bar */

/* 1, 2 or 5 x 10^k: the smallest at least raw (up) or the largest at most raw. */
static double round_step(double raw, int up)
{
  if (!(raw > 0) || !isfinite(raw))
    return 1.0;
  double mag = pow(10.0, floor(log10(raw))), m = raw / mag;
  if (up)
    return (m <= 1.0 ? 1.0 : m <= 2.0 ? 2.0 : m <= 5.0 ? 5.0 : 10.0) * mag;
  return (m >= 5.0 ? 5.0 : m >= 2.0 ? 2.0 : 1.0) * mag;
}

/* A tick label with the step's decimals (exponent form for very large or small ranges)
 * and a typographic minus. */
static void format_tick(double v, double step, double big, char *buf, size_t n)
{
  char tmp[64];
  if (fabs(v) < 1e-9 * step)
    v = 0;
  if (big >= 1e5 || big < 1e-3) {
    int digits = (int)(floor(log10(big)) - floor(log10(step) + 1e-9));
    snprintf(tmp, sizeof tmp, "%.*e", digits < 0 ? 0 : digits > 6 ? 6 : digits, v);
  } else {
    int dec = step >= 1 ? 0 : (int)ceil(-log10(step) - 1e-9);
    snprintf(tmp, sizeof tmp, "%.*f", dec > 10 ? 10 : dec, v);
  }
  snprintf(buf, n, "%s%s", tmp[0] == '-' ? "\xe2\x88\x92" : "", tmp[0] == '-' ? tmp + 1 : tmp);
}

typedef struct {
  double x0, y0, w, h; /* the bar, pixels; t = 0 at the bottom */
} bar_rect;

static void bar_gradient(cairo_t *cr, const bar_rect *b, r2i2_colourmap map)
{
  cairo_pattern_t *g = cairo_pattern_create_linear(0, b->y0 + b->h, 0, b->y0);
  for (int k = 0; k < map_stops(map); ++k) {
    double t;
    const double *c = map_stop(map, k, &t);
    cairo_pattern_add_color_stop_rgb(g, t, c[0], c[1], c[2]);
  }
  cairo_rectangle(cr, b->x0, b->y0, b->w, b->h);
  cairo_set_source(cr, g);
  cairo_fill(cr);
  cairo_pattern_destroy(g);
}

/* A pointed end of height hh beyond the bar's bottom (below) or top, in that end's colour. */
static void bar_end(cairo_t *cr, const bar_rect *b, int below, r2i2_colourmap map, double hh)
{
  unsigned char c[3];
  r2i2_plot_colourmap(map, below ? 0.0 : 1.0, c);
  double y = below ? b->y0 + b->h : b->y0, tip = below ? y + hh : y - hh;
  cairo_move_to(cr, b->x0, y);
  cairo_line_to(cr, b->x0 + 0.5 * b->w, tip);
  cairo_line_to(cr, b->x0 + b->w, y);
  cairo_close_path(cr);
  cairo_set_source_rgb(cr, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
  cairo_stroke(cr);
}

/* Ticks and labels on the bar's right; returns the widest label. */
static double bar_ticks(cairo_t *cr, const surf_frame *f, const bar_rect *b, const surf_range *rg)
{
  char buf[80];
  double step = round_step((rg->hi - rg->lo) / 4.0, 0) /* 4 to 11 ticks */, big = fmax(fabs(rg->lo), fabs(rg->hi)),
         wmax = 0;
  r2i2_plot_font(cr, 15 * f->s, 0);
  double first = ceil(rg->lo / step - 1e-9);
  for (int i = 0; i < SURF_MAX_TICKS; ++i) {
    double v = (first + i) * step;
    if (v > rg->hi + 1e-9 * step)
      break;
    double y = round(b->y0 + b->h * (1 - (v - rg->lo) / (rg->hi - rg->lo))) + 0.5;
    cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
    cairo_move_to(cr, b->x0 + b->w, y);
    cairo_line_to(cr, b->x0 + b->w + 6 * f->s, y);
    cairo_stroke(cr);
    format_tick(v, step, big, buf, sizeof buf);
    cairo_set_source_rgb(cr, 0, 0, 0);
    r2i2_plot_text(cr, b->x0 + b->w + 10 * f->s, y, 0.0, 0.5, buf);
    wmax = fmax(wmax, r2i2_plot_text_width(cr, buf));
  }
  return wmax;
}

/* The "no value" swatch under the bar. */
static void bar_nan(cairo_t *cr, const surf_frame *f, double x, double y)
{
  cairo_rectangle(cr, x, y, 24 * f->s, 16 * f->s);
  cairo_set_source_rgb(cr, nan_grey[0] / 255.0, nan_grey[1] / 255.0, nan_grey[2] / 255.0);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  r2i2_plot_font(cr, 15 * f->s, 0);
  r2i2_plot_text(cr, x + 32 * f->s, y + 8 * f->s, 0.0, 0.5, "no value");
}

static void draw_colour_bar(cairo_t *cr, const surf_frame *f, const r2i2_surface_opts *o, const surf_range *rg,
                            int grey)
{
  if (!rg->has_value)
    return;
  double s = f->s, bh = fmin(0.62 * (f->box[3] - f->box[1]), 460 * s);
  bar_rect b = {f->width - 200 * s, 0.5 * (f->box[1] + f->box[3]) - 0.5 * bh, 24 * s, bh};
  bar_gradient(cr, &b, rg->map);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, b.x0, b.y0, b.w, b.h);
  cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
  cairo_stroke(cr);
  double hh = 18 * s;
  if (rg->above)
    bar_end(cr, &b, 0, rg->map, hh);
  if (rg->below)
    bar_end(cr, &b, 1, rg->map, hh);
  double wlab = bar_ticks(cr, f, &b, rg);
  if (grey)
    bar_nan(cr, f, b.x0, b.y0 + b.h + (rg->below ? hh : 0) + 18 * s);
  char label[256];
  const char *name = o->value_name && o->value_name[0] ? o->value_name : "value";
  if (o->value_unit && o->value_unit[0])
    snprintf(label, sizeof label, "%s [%s]", name, o->value_unit);
  else
    snprintf(label, sizeof label, "%s", name);
  r2i2_plot_font(cr, 16 * s, 0);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_save(cr);
  cairo_translate(cr, b.x0 + b.w + 22 * s + wlab, b.y0 + 0.5 * b.h);
  cairo_rotate(cr, -0.5 * surf_pi);
  r2i2_plot_text(cr, 0, 0, 0.5, 0.0, label); /* reads upward, to the right of the tick labels */
  cairo_restore(cr);
}

/* ---------------------------------------------------------------- scale bar and triad */

static void draw_scale_bar(cairo_t *cr, const surf_frame *f)
{
  if (!(f->extent > 0))
    return;
  double mm = round_step(0.2 * f->extent * 1e3, 0), len = mm * 1e-3 * f->scale, s = f->s;
  double x = f->box[0] + 150 * s, y = f->height - 52 * s;
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 3 * s);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_move_to(cr, x, y);
  cairo_line_to(cr, x + len, y);
  cairo_stroke(cr);
  cairo_set_line_width(cr, 1.5 * s);
  for (int k = 0; k < 2; ++k) {
    cairo_move_to(cr, x + k * len, y - 7 * s);
    cairo_line_to(cr, x + k * len, y + 7 * s);
  }
  cairo_stroke(cr);
  char buf[64];
  snprintf(buf, sizeof buf, "%g mm", mm);
  r2i2_plot_font(cr, 15 * s, 0);
  r2i2_plot_text(cr, x + 0.5 * len, y + 14 * s, 0.5, 0.0, buf);
}

/* x, y and z as arrows from one point, nearest drawn last, each in its palette colour. */
static void draw_triad(cairo_t *cr, const surf_frame *f)
{
  static const char *const names[3] = {"x", "y", "z"};
  static const int colour[3] = {3, 2, 0}; /* palette: red, green, blue */
  double s = f->s, cx = f->box[0] + 55 * s, cy = f->height - 58 * s, len = 40 * s;
  int order[3] = {0, 1, 2};
  for (int i = 0; i < 3; ++i) /* by depth, far first */
    for (int j = i + 1; j < 3; ++j)
      if (f->e[order[j]] < f->e[order[i]]) {
        int t = order[i];
        order[i] = order[j];
        order[j] = t;
      }
  r2i2_plot_font(cr, 15 * s, 1);
  cairo_set_line_width(cr, 2.2 * s);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (int i = 0; i < 3; ++i) {
    int a = order[i];
    double dx = len * f->r[a], dy = -len * f->u[a], l = hypot(dx, dy);
    unsigned char c[3];
    r2i2_plot_palette_colour(colour[a], c);
    cairo_set_source_rgb(cr, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
    cairo_move_to(cr, cx, cy);
    cairo_line_to(cr, cx + dx, cy + dy);
    cairo_stroke(cr);
    if (l > 4 * s) { /* an arrow head along the axis's projection */
      double ux = dx / l, uy = dy / l, h = 7 * s;
      cairo_move_to(cr, cx + dx + ux * h, cy + dy + uy * h);
      cairo_line_to(cr, cx + dx - uy * 0.5 * h, cy + dy + ux * 0.5 * h);
      cairo_line_to(cr, cx + dx + uy * 0.5 * h, cy + dy - ux * 0.5 * h);
      cairo_close_path(cr);
      cairo_fill(cr);
    }
    double lx = l > 1e-9 ? dx / l : 0, ly = l > 1e-9 ? dy / l : -1;
    r2i2_plot_text(cr, cx + dx + lx * 16 * s, cy + dy + ly * 16 * s, 0.5, 0.5, names[a]);
  }
}

/* ---------------------------------------------------------------- output */

static int start_png(const char *png, const surf_frame *f, cairo_surface_t **surf, cairo_t **cr)
{
  *surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, f->width, f->height);
  *cr = cairo_create(*surf);
  cairo_status_t st = cairo_status(*cr);
  R2I2_CHECK(st == CAIRO_STATUS_SUCCESS, R2I2_LIBRARY, "cannot create a %d x %d image for '%s': %s (cairo)", f->width,
             f->height, png, cairo_status_to_string(st));
  cairo_set_source_rgb(*cr, 1, 1, 1);
  cairo_paint(*cr);
  return 0;
}

static int write_png(cairo_t *cr, cairo_surface_t *surf, const char *png)
{
  cairo_status_t st = cairo_status(cr);
  if (st == CAIRO_STATUS_SUCCESS) {
    cairo_surface_flush(surf);
    st = cairo_surface_status(surf);
  }
  if (st == CAIRO_STATUS_SUCCESS)
    st = cairo_surface_write_to_png(surf, png);
  R2I2_CHECK(st == CAIRO_STATUS_SUCCESS, R2I2_IO, "cannot write the figure '%s': %s (cairo)", png,
             cairo_status_to_string(st));
  return 0;
}

int r2i2_plot_surface(const char *png_path, const r2i2_surface_opts *o, int nnodes, const double *xyz, int ntri,
                      const int *tri, const double *value)
{
  R2I2_CHECK(png_path && png_path[0], R2I2_INTERNAL, "r2i2_plot_surface: no file name");
  r2i2_surface_opts def = {0};
  if (!o)
    o = &def;
  surf_frame f;
  R2I2_CALL(make_frame(png_path, o, nnodes, xyz, ntri, tri, value != NULL, &f));
  surf_range rg;
  R2I2_CALL(value_range(png_path, o, nnodes, value, &rg));
  surf_face *fc;
  int nf;
  R2I2_CALL(sort_faces(png_path, &f, xyz, ntri, tri, &fc, &nf));
  cairo_surface_t *surf = NULL;
  cairo_t *cr = NULL;
  int rc = 0, grey = 0;
  R2I2_CALL_GOTO(rc, done, start_png(png_path, &f, &surf, &cr));
  R2I2_CALL_GOTO(rc, done, draw_faces(png_path, cr, &f, xyz, tri, value, &rg, fc, nf, &grey));
  draw_titles(cr, &f, o);
  draw_colour_bar(cr, &f, o, &rg, grey);
  draw_scale_bar(cr, &f);
  draw_triad(cr, &f);
  R2I2_CALL_GOTO(rc, done, write_png(cr, surf, png_path));
done:
  cairo_destroy(cr);
  cairo_surface_destroy(surf);
  free(fc);
  return rc;
}
