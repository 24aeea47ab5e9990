/* The geometry section of a case: parametric shapes and SVG regions, by role. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case/case_private.h"
#include "core/error.h"
#include "geom/svg.h"

typedef struct {
  const char *case_dir;
  r2i2_log *log;
  double tol;
  r2i2_svg svg;
  char svg_file[1100];
  int svg_loaded;
} geo_ctx;

static int read_svg_region(r2i2_reader *rd, geo_ctx *g, r2i2_node *spec, const char *path,
                           r2i2_region *out)
{
  char file[512], id[64], sub[600];
  snprintf(sub, sizeof sub, "%s.file", path);
  R2I2_CALL(r2i2_read_string(spec, "file", sub, R2I2_REQUIRED, file, sizeof file, NULL));
  snprintf(sub, sizeof sub, "%s.id", path);
  R2I2_CALL(r2i2_read_string(spec, "id", sub, R2I2_REQUIRED, id, sizeof id, NULL));
  char full[1100];
  if (file[0] == '/')
    snprintf(full, sizeof full, "%s", file);
  else
    snprintf(full, sizeof full, "%s/%s", g->case_dir, file);
  if (!g->svg_loaded || strcmp(full, g->svg_file) != 0) {
    r2i2_svg_free(&g->svg);
    g->svg_loaded = 0;
    int rc = r2i2_svg_load(full, g->tol, &g->svg);
    if (rc < 0) {
      snprintf(sub, sizeof sub, "%s.file", path);
      return r2i2_reader_context(r2i2_node_get(spec, "file"), sub, rc);
    }
    g->svg_loaded = 1;
    snprintf(g->svg_file, sizeof g->svg_file, "%s", full);
    r2i2_log_info(g->log, "%s: %d shapes, bounding box x %.2f to %.2f mm, y %.2f to %.2f mm (y up: y = -y_svg)",
                  full, g->svg.n, 1e3 * g->svg.bbox_lo[0], 1e3 * g->svg.bbox_hi[0], 1e3 * g->svg.bbox_lo[1],
                  1e3 * g->svg.bbox_hi[1]);
  }
  int rc = r2i2_svg_region(&g->svg, id, out);
  if (rc < 0)
    return r2i2_reader_context(r2i2_node_get(spec, "id"), sub, R2I2_CASE);
  return 0;
}

/* Exactly two positive lengths [a, b] (size, span), into a fixed array. */
static int read_lengths2(r2i2_reader *rd, r2i2_node *spec, const char *key, const char *path, const char *what,
                         double out[2])
{
  r2i2_node *node = r2i2_node_get(spec, key);
  if (!node) {
    char where[1024];
    r2i2_reader_where(spec, where, sizeof where);
    R2I2_FAIL(R2I2_CASE, "%smissing required key '%s'", where, path);
  }
  node->used = 1;
  if (node->kind != R2I2_NODE_SEQ || node->n != 2)
    R2I2_CALL(r2i2_reader_fail(node, path, "expected %s", what));
  for (int i = 0; i < 2; ++i) {
    char sub[700];
    snprintf(sub, sizeof sub, "%s[%d]", path, i);
    R2I2_CALL(r2i2_read_quantity_node(rd, node->items[i], sub, R2I2_Q_LENGTH, R2I2_POSITIVE, &out[i]));
  }
  return 0;
}

/* The centreline of a trace-like shape, for heaters (seal width is measured across it). */
typedef struct {
  r2i2_polyline line;
  int closed;
  double width;
} shape_centre;

static int keep_centre(shape_centre *cl, int n, const r2i2_point *pts, int closed, double width)
{
  if (!cl)
    return 0;
  r2i2_polyline_free(&cl->line);
  cl->line.pts = malloc((size_t)n * sizeof *cl->line.pts);
  R2I2_CHECK(cl->line.pts, R2I2_MEMORY, "cannot allocate a centreline of %d points", n);
  memcpy(cl->line.pts, pts, (size_t)n * sizeof *pts);
  cl->line.n = n;
  cl->closed = closed;
  cl->width = width;
  return 0;
}

/* The midline of a closed band of width w through the outer vertices: the hole of the
 * band of half the width. */
static int keep_band_centre(shape_centre *cl, int n, const r2i2_point *v, double width)
{
  if (!cl)
    return 0;
  r2i2_region half = {0, NULL};
  R2I2_CALL(r2i2_shape_band(n, v, 0.5 * width, &half));
  int rc = 0;
  if (half.n == 1 && half.polys[0].nholes == 1)
    rc = keep_centre(cl, half.polys[0].holes[0].n, half.polys[0].holes[0].pts, 1, width);
  r2i2_region_free(&half);
  return rc;
}

/* What a shape's reader reads from: the case reader, the geometry context, the shape's
 * node and its key path; sub holds the path of one of its keys (key()). */
typedef struct {
  r2i2_reader *rd;
  geo_ctx *g;
  r2i2_node *spec;
  const char *path;
  char sub[600];
} shape_in;

/* "PATH.KEY", for messages about one key of the shape. */
static const char *key(shape_in *in, const char *k)
{
  snprintf(in->sub, sizeof in->sub, "%s.%s", in->path, k);
  return in->sub;
}

static int read_length(shape_in *in, const char *k, r2i2_range range, double *v)
{
  return r2i2_read_quantity(in->rd, in->spec, k, key(in, k), R2I2_Q_LENGTH, range, R2I2_REQUIRED, v, NULL);
}

/* A failure building the polygons is reported at the shape's key; errors of reading a
 * key (returned by R2I2_CALL in the readers) already name their own. */
static int built(const shape_in *in, int rc) { return rc < 0 ? r2i2_reader_context(in->spec, in->path, rc) : 0; }

/* One reader per shape: reads the shape's keys, builds its region into out and, when cl
 * is not NULL (a heater, and the shape's table line has centreline = 1), records the
 * centreline with keep_centre or keep_band_centre. */
typedef int shape_reader(shape_in *in, r2i2_region *out, shape_centre *cl);

static int read_rectangle(shape_in *in, r2i2_region *out, shape_centre *cl)
{
  (void)cl;
  r2i2_point c = {0, 0};
  double size[2], angle = 0;
  R2I2_CALL(r2i2_read_point(in->rd, in->spec, "center", key(in, "center"), R2I2_OPTIONAL, &c, NULL));
  R2I2_CALL(r2i2_read_quantity(in->rd, in->spec, "angle", key(in, "angle"), R2I2_Q_ANGLE, R2I2_ANY, R2I2_OPTIONAL,
                               &angle, NULL));
  R2I2_CALL(read_lengths2(in->rd, in->spec, "size", key(in, "size"), "[width, height]", size));
  return built(in, r2i2_shape_rectangle(c, size[0], size[1], angle, out));
}

static int read_polygon(shape_in *in, r2i2_region *out, shape_centre *cl)
{
  (void)cl;
  int n = 0;
  r2i2_point *pts = NULL;
  R2I2_CALL(r2i2_read_points(in->rd, in->spec, "points", key(in, "points"), 3, &n, &pts));
  int rc = r2i2_shape_polygon(n, pts, out);
  free(pts);
  return built(in, rc);
}

static int read_disc(shape_in *in, r2i2_region *out, shape_centre *cl)
{
  (void)cl;
  r2i2_point c = {0, 0};
  double r = 0;
  R2I2_CALL(r2i2_read_point(in->rd, in->spec, "center", key(in, "center"), R2I2_OPTIONAL, &c, NULL));
  R2I2_CALL(read_length(in, "radius", R2I2_POSITIVE, &r));
  return built(in, r2i2_shape_disc(c, r, in->g->tol, out));
}

static int read_annulus(shape_in *in, r2i2_region *out, shape_centre *cl)
{
  (void)cl;
  r2i2_point c = {0, 0};
  double r1 = 0, r2 = 0;
  R2I2_CALL(r2i2_read_point(in->rd, in->spec, "center", key(in, "center"), R2I2_OPTIONAL, &c, NULL));
  R2I2_CALL(read_length(in, "inner_radius", R2I2_POSITIVE, &r1));
  R2I2_CALL(read_length(in, "outer_radius", R2I2_POSITIVE, &r2));
  if (!(r2 > r1))
    R2I2_CALL(r2i2_reader_fail(r2i2_node_get(in->spec, "outer_radius"), key(in, "outer_radius"),
                               "must exceed inner_radius (%.6g m)", r1));
  return built(in, r2i2_shape_annulus(c, r1, r2, in->g->tol, out));
}

static int read_diamond(shape_in *in, r2i2_region *out, shape_centre *cl)
{
  r2i2_point c = {0, 0};
  double span[2], width = 0;
  R2I2_CALL(r2i2_read_point(in->rd, in->spec, "center", key(in, "center"), R2I2_OPTIONAL, &c, NULL));
  R2I2_CALL(read_length(in, "width", R2I2_POSITIVE, &width));
  R2I2_CALL(read_lengths2(in->rd, in->spec, "span", key(in, "span"), "[a, b]: the spans along x and y", span));
  r2i2_point v[4] = {
      {c.x + span[0] / 2, c.y}, {c.x, c.y + span[1] / 2}, {c.x - span[0] / 2, c.y}, {c.x, c.y - span[1] / 2}};
  int rc = r2i2_shape_band(4, v, width, out);
  if (rc == 0)
    rc = keep_band_centre(cl, 4, v, width);
  return built(in, rc);
}

static int read_band(shape_in *in, r2i2_region *out, shape_centre *cl)
{
  int n = 0;
  r2i2_point *pts = NULL;
  double width = 0;
  R2I2_CALL(r2i2_read_points(in->rd, in->spec, "vertices", key(in, "vertices"), 3, &n, &pts));
  int rc = read_length(in, "width", R2I2_POSITIVE, &width);
  if (rc == 0)
    rc = r2i2_shape_band(n, pts, width, out);
  if (rc == 0)
    rc = keep_band_centre(cl, n, pts, width);
  if (rc < 0)
    r2i2_error_trace(rc, __FILE__, __LINE__, __func__);
  free(pts);
  return built(in, rc);
}

static int read_strip(shape_in *in, r2i2_region *out, shape_centre *cl)
{
  r2i2_point a, b;
  double width = 0;
  R2I2_CALL(r2i2_read_point(in->rd, in->spec, "from", key(in, "from"), R2I2_REQUIRED, &a, NULL));
  R2I2_CALL(r2i2_read_point(in->rd, in->spec, "to", key(in, "to"), R2I2_REQUIRED, &b, NULL));
  R2I2_CALL(read_length(in, "width", R2I2_POSITIVE, &width));
  int rc = r2i2_shape_strip(a, b, width, out);
  if (rc == 0)
    rc = keep_centre(cl, 2, (r2i2_point[]){a, b}, 0, width);
  return built(in, rc);
}

/* A trace of constant 'width' or of 'widths', one per point. */
static int read_trace(shape_in *in, r2i2_region *out, shape_centre *cl)
{
  int n = 0, rc = 0;
  r2i2_point *pts = NULL;
  double *widths = NULL, width = 0;
  R2I2_CALL(r2i2_read_points(in->rd, in->spec, "points", key(in, "points"), 2, &n, &pts));
  r2i2_polyline line = {n, pts};
  int has_w = r2i2_node_get(in->spec, "width") != NULL, has_ws = r2i2_node_get(in->spec, "widths") != NULL;
  if (has_w == has_ws) {
    free(pts);
    R2I2_CALL(r2i2_reader_fail(in->spec, in->path,
                               "a trace needs exactly one of 'width' (constant) or "
                               "'widths' (one per point)"));
  }
  if (has_w) {
    rc = read_length(in, "width", R2I2_POSITIVE, &width);
    if (rc == 0)
      rc = r2i2_shape_polyline_band(&line, width, out);
    if (rc == 0)
      rc = keep_centre(cl, n, pts, 0, width);
  } else {
    int nw = 0;
    rc = r2i2_read_quantities(in->rd, in->spec, "widths", key(in, "widths"), R2I2_Q_LENGTH, R2I2_POSITIVE, 2, &nw,
                              &widths);
    if (rc == 0 && nw != n)
      rc = r2i2_reader_fail(r2i2_node_get(in->spec, "widths"), key(in, "widths"),
                            "has %d widths for %d points; give one width per point", nw, n);
    if (rc == 0)
      rc = r2i2_shape_variable_trace(&line, widths, out);
    if (rc == 0)
      rc = keep_centre(cl, n, pts, 0, 0.0);
  }
  if (rc < 0)
    r2i2_error_trace(rc, __FILE__, __LINE__, __func__);
  free(pts);
  free(widths);
  return built(in, rc);
}

/* A trace of constant width along a centreline path; the width must stay below the
 * pitch of the path (what = "legs", "turns") or its neighbouring parts merge. */
static int read_width_below_pitch(shape_in *in, double pitch, const char *what, double *width)
{
  R2I2_CALL(read_length(in, "width", R2I2_POSITIVE, width));
  if (!(*width < pitch))
    R2I2_CALL(r2i2_reader_fail(r2i2_node_get(in->spec, "width"), key(in, "width"),
                               "trace width %.6g m must be below the pitch %.6g m or the %s merge", *width, pitch,
                               what));
  return 0;
}

static int path_trace(shape_in *in, r2i2_polyline *line, double width, r2i2_region *out, shape_centre *cl, int rc)
{
  if (rc == 0)
    rc = r2i2_shape_polyline_band(line, width, out);
  if (rc == 0)
    rc = keep_centre(cl, line->n, line->pts, 0, width);
  r2i2_polyline_free(line);
  return built(in, rc);
}

static int read_serpentine(shape_in *in, r2i2_region *out, shape_centre *cl)
{
  r2i2_point c = {0, 0};
  double leg = 0, pitch = 0, angle = 0, width = 0;
  long legs = 0;
  r2i2_polyline line = {0, NULL};
  R2I2_CALL(r2i2_read_point(in->rd, in->spec, "origin", key(in, "origin"), R2I2_OPTIONAL, &c, NULL));
  R2I2_CALL(read_length(in, "leg", R2I2_POSITIVE, &leg));
  R2I2_CALL(read_length(in, "pitch", R2I2_POSITIVE, &pitch));
  R2I2_CALL(r2i2_read_int(in->spec, "legs", key(in, "legs"), R2I2_REQUIRED, 1, 1000, &legs, NULL));
  R2I2_CALL(r2i2_read_quantity(in->rd, in->spec, "angle", key(in, "angle"), R2I2_Q_ANGLE, R2I2_ANY, R2I2_OPTIONAL,
                               &angle, NULL));
  R2I2_CALL(read_width_below_pitch(in, pitch, "legs", &width));
  return path_trace(in, &line, width, out, cl, r2i2_path_serpentine(c, leg, pitch, (int)legs, angle, &line));
}

static int read_spiral(shape_in *in, r2i2_region *out, shape_centre *cl)
{
  r2i2_point c = {0, 0};
  double r0 = 0, pitch = 0, turns = 0, width = 0;
  r2i2_polyline line = {0, NULL};
  R2I2_CALL(r2i2_read_point(in->rd, in->spec, "center", key(in, "center"), R2I2_OPTIONAL, &c, NULL));
  R2I2_CALL(read_length(in, "inner_radius", R2I2_NONNEG, &r0));
  R2I2_CALL(read_length(in, "pitch", R2I2_POSITIVE, &pitch));
  R2I2_CALL(r2i2_read_quantity(in->rd, in->spec, "turns", key(in, "turns"), R2I2_Q_DIMENSIONLESS,
                               (r2i2_range){0, 200, 1, 0}, R2I2_REQUIRED, &turns, NULL));
  R2I2_CALL(read_width_below_pitch(in, pitch, "turns", &width));
  return path_trace(in, &line, width, out, cl, r2i2_path_spiral(c, r0, pitch, turns, in->g->tol, &line));
}

static int read_svg(shape_in *in, r2i2_region *out, shape_centre *cl)
{
  (void)cl;
  return read_svg_region(in->rd, in->g, in->spec, in->path, out); /* its errors already say where */
}

/* The shapes a case may name. keys: those the shape may use (besides its role's).
 * centreline: 1 if the reader records the centreline a heater of this shape needs (the
 * seal width is measured across it); a heater of a shape with 0 has no seal width. */
static const struct {
  const char *name;
  const char *const *keys;
  shape_reader *read;
  int centreline;
} shapes[] = {
    {"rectangle", (const char *const[]){"shape", "center", "size", "angle", NULL}, read_rectangle, 0},
    {"polygon", (const char *const[]){"shape", "points", NULL}, read_polygon, 0},
    {"disc", (const char *const[]){"shape", "center", "radius", NULL}, read_disc, 0},
    {"annulus", (const char *const[]){"shape", "center", "inner_radius", "outer_radius", NULL}, read_annulus, 0},
    {"diamond", (const char *const[]){"shape", "center", "span", "width", NULL}, read_diamond, 1},
    {"band", (const char *const[]){"shape", "vertices", "width", NULL}, read_band, 1},
    {"strip", (const char *const[]){"shape", "from", "to", "width", NULL}, read_strip, 1},
    {"trace", (const char *const[]){"shape", "points", "width", "widths", NULL}, read_trace, 1},
    {"serpentine", (const char *const[]){"shape", "origin", "leg", "pitch", "legs", "angle", "width", NULL},
     read_serpentine, 1},
    {"spiral", (const char *const[]){"shape", "center", "inner_radius", "pitch", "turns", "width", NULL}, read_spiral,
     1},
    {"svg", (const char *const[]){"shape", "file", "id", NULL}, read_svg, 0},
};
enum { NSHAPES = sizeof shapes / sizeof shapes[0] };

/* Read the shape at spec into out; with cl, also the centreline of a heater's shape.
 * role_keys are the keys the role reads after the shape (name, side, ...). */
static int read_shape_centre(r2i2_reader *rd, geo_ctx *g, r2i2_node *spec, const char *path,
                             const char *const *role_keys, r2i2_region *out, shape_centre *cl)
{
  R2I2_CALL(r2i2_reader_expect_map(spec, path));
  const char *names[NSHAPES + 1];
  for (int i = 0; i < NSHAPES; ++i)
    names[i] = shapes[i].name;
  names[NSHAPES] = NULL;
  shape_in in = {rd, g, spec, path, ""};
  int type = 0;
  R2I2_CALL(r2i2_read_enum(spec, "shape", key(&in, "shape"), R2I2_REQUIRED, names, &type, NULL));
  R2I2_CALL(shapes[type].read(&in, out, shapes[type].centreline ? cl : NULL));
  r2i2_region_normalize(out);
  /* unread keys: those of the shape plus those of the role */
  const char *const *sk = shapes[type].keys;
  const char *allowed[32];
  int na = 0;
  for (int i = 0; sk[i] && na < 30; ++i)
    allowed[na++] = sk[i];
  for (int i = 0; role_keys && role_keys[i] && na < 31; ++i)
    allowed[na++] = role_keys[i];
  allowed[na] = NULL;
  for (int i = 0; role_keys && role_keys[i]; ++i) {
    r2i2_node *k = r2i2_node_get(spec, role_keys[i]);
    if (k && !k->used)
      k->used = 1; /* read by the role, after the shape */
  }
  R2I2_CALL(r2i2_reader_close_map(spec, path, allowed));
  return 0;
}

static int read_shape(r2i2_reader *rd, geo_ctx *g, r2i2_node *spec, const char *path, const char *const *role_keys,
                      r2i2_region *out)
{
  return read_shape_centre(rd, g, spec, path, role_keys, out, NULL);
}

static int read_name(r2i2_node *spec, const char *path, const char *fallback, char *name, size_t n)
{
  char sub[600];
  int len = snprintf(sub, sizeof sub, "%s.name", path);
  R2I2_CHECK(len > 0 && (size_t)len < sizeof sub, R2I2_CASE, "key '%.80s...': the key path is too long",
             path); /* a cut path would name another key */
  int found = 0;
  R2I2_CALL(r2i2_read_string(spec, "name", sub, R2I2_OPTIONAL, name, n, &found));
  if (!found)
    snprintf(name, n, "%s", fallback);
  return 0;
}

static int read_electrodes(r2i2_reader *rd, geo_ctx *g, r2i2_node *list, const char *path,
                           r2i2_heater *h)
{
  R2I2_CALL(r2i2_reader_expect_seq(list, path));
  h->electrodes = calloc((size_t)(list->n ? list->n : 1), sizeof *h->electrodes);
  R2I2_CHECK(h->electrodes, R2I2_MEMORY, "cannot allocate electrodes");
  for (int i = 0; i < list->n; ++i) {
    r2i2_node *e = list->items[i];
    char sub[600], sub2[700];
    snprintf(sub, sizeof sub, "%s[%d]", path, i);
    R2I2_CALL(r2i2_reader_expect_map(e, sub));
    r2i2_electrode *el = &h->electrodes[h->nelectrodes];
    char fallback[32];
    snprintf(fallback, sizeof fallback, "e%d", i + 1);
    R2I2_CALL(read_name(e, sub, fallback, el->name, sizeof el->name));
    /* terminals alternate positive, negative in the order listed unless given */
    int term = i % 2 == 0 ? 0 : 1, found_term = 0;
    snprintf(sub2, sizeof sub2, "%s.terminal", sub);
    R2I2_CALL(r2i2_read_enum(e, "terminal", sub2, R2I2_OPTIONAL,
                             (const char *const[]){"positive", "negative", "floating", NULL}, &term, &found_term));
    el->terminal = term == 0 ? 1 : term == 1 ? -1 : 0;
    h->nelectrodes++; /* owned by the heater from here, so a failure below frees its pad */
    r2i2_node *seg = r2i2_node_get(e, "segment"), *pad = r2i2_node_get(e, "pad");
    if ((seg != NULL) == (pad != NULL))
      R2I2_CALL(r2i2_reader_fail(e, sub, "an electrode is either a 'segment' [[x, y], [x, y]] or a 'pad' shape"));
    if (seg) {
      snprintf(sub2, sizeof sub2, "%s.segment", sub);
      R2I2_CALL(r2i2_reader_expect_seq(seg, sub2));
      if (seg->n != 2)
        R2I2_CALL(r2i2_reader_fail(seg, sub2, "expected two end points [[x, y], [x, y]], got %d", seg->n));
      R2I2_CALL(r2i2_read_point_node(rd, seg->items[0], sub2, &el->a));
      R2I2_CALL(r2i2_read_point_node(rd, seg->items[1], sub2, &el->b));
      if (hypot(el->b.x - el->a.x, el->b.y - el->a.y) <= 0)
        R2I2_CALL(r2i2_reader_fail(seg, sub2, "the two end points coincide"));
      el->kind = R2I2_ELECTRODE_SEGMENT;
    } else {
      snprintf(sub2, sizeof sub2, "%s.pad", sub);
      R2I2_CALL(read_shape(rd, g, pad, sub2, NULL, &el->pad));
      el->kind = R2I2_ELECTRODE_PAD;
    }
    R2I2_CALL(r2i2_reader_close_map(e, sub, (const char *const[]){"name", "segment", "pad", "terminal", NULL}));
  }
  if (h->nelectrodes < 2)
    R2I2_CALL(r2i2_reader_fail(list, path, "heater '%s' has %d electrode(s); current needs at least two",
                               h->name, h->nelectrodes));
  int npos = 0, nneg = 0;
  for (int i = 0; i < h->nelectrodes; ++i) {
    npos += h->electrodes[i].terminal > 0;
    nneg += h->electrodes[i].terminal < 0;
  }
  if (!npos || !nneg)
    R2I2_CALL(r2i2_reader_fail(list, path, "heater '%s' needs at least one positive and one negative terminal "
                               "(has %d positive, %d negative)", h->name, npos, nneg));
  return 0;
}

static int check_unique(r2i2_node *node, const char *path, const char *what, const char *name,
                        const char *const *names, int n)
{
  for (int i = 0; i < n; ++i)
    if (strcmp(names[i], name) == 0)
      R2I2_CALL(r2i2_reader_fail(node, path, "%s name '%s' is used twice", what, name));
  return 0;
}

/* A failed layout check, prefixed with the file, line and key of the part it is about:
 * "case.yaml:14: key 'geometry.heaters[0]': impossible geometry: heater 'strip' ...". */
static int geometry_fault_context(int rc, r2i2_node *geo, const r2i2_layout_fault *f)
{
  char path[128] = "geometry";
  r2i2_node *at = geo;
  r2i2_node *list = NULL;
  switch (f->kind) {
  case R2I2_FAULT_OUTLINE:
    at = r2i2_node_get(geo, "outline");
    snprintf(path, sizeof path, "geometry.outline");
    break;
  case R2I2_FAULT_INLET:
    at = r2i2_node_get(geo, "inlet");
    snprintf(path, sizeof path, "geometry.inlet");
    break;
  case R2I2_FAULT_HEATER:
  case R2I2_FAULT_SEAL:
    list = r2i2_node_get(geo, f->kind == R2I2_FAULT_HEATER ? "heaters" : "seals");
    if (list && f->index >= 0 && f->index < list->n) {
      at = list->items[f->index];
      snprintf(path, sizeof path, "geometry.%s[%d]", f->kind == R2I2_FAULT_HEATER ? "heaters" : "seals",
               f->index);
      r2i2_node *el = f->sub >= 0 ? r2i2_node_get(at, "electrodes") : NULL;
      if (el && el->kind == R2I2_NODE_SEQ && f->sub < el->n) {
        at = el->items[f->sub];
        snprintf(path, sizeof path, "geometry.heaters[%d].electrodes[%d]", f->index, f->sub);
      }
    }
    break;
  default:
    break;
  }
  char where[1024];
  r2i2_reader_where(at ? at : geo, where, sizeof where);
  return r2i2_error_prefix(rc, "%skey '%s': impossible geometry: ", where, path);
}

int r2i2_case_read_geometry(r2i2_reader *rd, r2i2_node *geo, const char *case_dir, r2i2_log *log,
                            r2i2_layout *L)
{
  geo_ctx g = {case_dir, log, 2e-5, {0}, "", 0};
  int rc = 0;
  R2I2_CALL(r2i2_reader_expect_map(geo, "geometry"));
  char unit[16];
  int found = 0;
  R2I2_CALL(r2i2_read_string(geo, "units", "geometry.units", R2I2_OPTIONAL, unit, sizeof unit, &found));
  if (found) {
    double s, o;
    r2i2_dim d;
    if (r2i2_unit_parse(unit, &s, &o, &d) < 0 || memcmp(&d, &(r2i2_dim){{1, 0, 0, 0, 0, 0}}, sizeof d) != 0) {
      r2i2_error_clear();
      R2I2_CALL(r2i2_reader_fail(r2i2_node_get(geo, "units"), "geometry.units",
                                 "\"%s\" is not a length unit; expected mm, cm, m or in", unit));
    }
  }
  rd->length_unit = found ? r2i2_node_get(geo, "units")->text : NULL;
  R2I2_CALL(r2i2_read_quantity(rd, geo, "tolerance", "geometry.tolerance", R2I2_Q_LENGTH,
                               (r2i2_range){1e-7, 1e-3, 0, 0}, R2I2_OPTIONAL, &g.tol, NULL));

  /* outline */
  r2i2_node *outline = r2i2_node_get(geo, "outline");
  R2I2_CHECK_GOTO(rc, done, outline, R2I2_CASE, "%s: missing required key 'geometry.outline'", geo->file);
  R2I2_CALL_GOTO(rc, done, read_shape(rd, &g, outline, "geometry.outline", (const char *const[]){"seal_width", NULL}, &L->outline));
  R2I2_CALL_GOTO(rc, done, r2i2_read_quantity(rd, outline, "seal_width", "geometry.outline.seal_width", R2I2_Q_LENGTH,
                                              R2I2_POSITIVE, R2I2_REQUIRED, &L->perimeter_width, NULL));
  /* inlet */
  r2i2_node *inlet = r2i2_node_get(geo, "inlet");
  if (inlet) {
    R2I2_CALL_GOTO(rc, done, r2i2_reader_expect_map(inlet, "geometry.inlet"));
    R2I2_CALL_GOTO(rc, done, r2i2_read_point(rd, inlet, "at", "geometry.inlet.at", R2I2_REQUIRED, &L->inlet, NULL));
    R2I2_CALL_GOTO(rc, done, r2i2_reader_close_map(inlet, "geometry.inlet", (const char *const[]){"at", NULL}));
    L->has_inlet = 1;
  }
  /* heaters */
  r2i2_node *heaters = r2i2_node_get(geo, "heaters");
  if (heaters) {
    R2I2_CALL_GOTO(rc, done, r2i2_reader_expect_seq(heaters, "geometry.heaters"));
    L->heaters = calloc((size_t)(heaters->n ? heaters->n : 1), sizeof *L->heaters);
    R2I2_CHECK_GOTO(rc, done, L->heaters, R2I2_MEMORY, "cannot allocate heaters");
    const char *names[256];
    for (int i = 0; i < heaters->n; ++i) {
      r2i2_node *h = heaters->items[i];
      char path[64], sub[128], fallback[32];
      snprintf(path, sizeof path, "geometry.heaters[%d]", i);
      R2I2_CALL_GOTO(rc, done, r2i2_reader_expect_map(h, path));
      r2i2_heater *H = &L->heaters[L->nheaters];
      snprintf(fallback, sizeof fallback, "heater%d", i + 1);
      R2I2_CALL_GOTO(rc, done, read_name(h, path, fallback, H->name, sizeof H->name));
      R2I2_CHECK_GOTO(rc, done, i < 256, R2I2_CASE, "%s: more than 256 heaters", geo->file);
      R2I2_CALL_GOTO(rc, done, check_unique(h, path, "heater", H->name, names, i));
      names[i] = H->name;
      int side = 0;
      snprintf(sub, sizeof sub, "%s.side", path);
      R2I2_CALL_GOTO(rc, done, r2i2_read_enum(h, "side", sub, R2I2_REQUIRED, (const char *const[]){"top", "bottom", NULL}, &side, NULL));
      H->side = side ? R2I2_SIDE_BOTTOM : R2I2_SIDE_TOP;
      L->nheaters++;
      shape_centre cl = {{0, NULL}, 0, 0};
      rc = read_shape_centre(rd, &g, h, path, (const char *const[]){"name", "side", "electrodes", NULL}, &H->shape, &cl);
      H->centreline = cl.line;
      H->centreline_closed = cl.closed;
      H->trace_width = cl.width;
      if (rc < 0)
        goto done;
      r2i2_node *el = r2i2_node_get(h, "electrodes");
      snprintf(sub, sizeof sub, "%s.electrodes", path);
      R2I2_CHECK_GOTO(rc, done, el, R2I2_CASE, "%s:%d: key '%s': missing; a heater needs its electrodes",
                      h->file, h->line, sub);
      R2I2_CALL_GOTO(rc, done, read_electrodes(rd, &g, el, sub, H));
    }
  }
  /* pre-patterned seals */
  r2i2_node *seals = r2i2_node_get(geo, "seals");
  if (seals) {
    R2I2_CALL_GOTO(rc, done, r2i2_reader_expect_seq(seals, "geometry.seals"));
    L->seals = calloc((size_t)(seals->n ? seals->n : 1), sizeof *L->seals);
    R2I2_CHECK_GOTO(rc, done, L->seals, R2I2_MEMORY, "cannot allocate seals");
    const char *names[256];
    for (int i = 0; i < seals->n; ++i) {
      char path[64], fallback[32];
      snprintf(path, sizeof path, "geometry.seals[%d]", i);
      r2i2_seal *S = &L->seals[L->nseals];
      snprintf(fallback, sizeof fallback, "seal%d", i + 1);
      R2I2_CALL_GOTO(rc, done, r2i2_reader_expect_map(seals->items[i], path));
      R2I2_CALL_GOTO(rc, done, read_name(seals->items[i], path, fallback, S->name, sizeof S->name));
      R2I2_CHECK_GOTO(rc, done, i < 256, R2I2_CASE, "%s: more than 256 seals", geo->file);
      R2I2_CALL_GOTO(rc, done, check_unique(seals->items[i], path, "seal", S->name, names, i));
      names[i] = S->name;
      L->nseals++;
      R2I2_CALL_GOTO(rc, done, read_shape(rd, &g, seals->items[i], path, (const char *const[]){"name", NULL}, &S->shape));
    }
  }
  R2I2_CALL_GOTO(rc, done, r2i2_reader_close_map(geo, "geometry",
                 (const char *const[]){"units", "tolerance", "outline", "inlet", "heaters", "seals", NULL}));
  rc = r2i2_layout_build_perimeter(L);
  if (rc < 0) {
    r2i2_node *sw = r2i2_node_get(r2i2_node_get(geo, "outline"), "seal_width");
    char where[1024];
    r2i2_reader_where(sw ? sw : geo, where, sizeof where);
    rc = r2i2_error_prefix(rc, "%skey 'geometry.outline.seal_width': impossible geometry: ", where);
    goto done;
  }
  r2i2_layout_fault fault = {R2I2_FAULT_OUTLINE, -1, -1};
  rc = r2i2_layout_check_part(L, &fault);
  if (rc < 0)
    rc = geometry_fault_context(rc, geo, &fault);
  /* a heater wholly in the perimeter band heats what is sealed already: legal, but
   * almost always a drawing slip (a shape on the wrong layer, an offset outline) */
  for (int i = 0; rc == 0 && i < L->nheaters && L->perimeter.n; ++i) {
    int in = r2i2_region_within(&L->heaters[i].shape, &L->perimeter);
    if (in < 0) {
      rc = in;
      break;
    }
    if (in == 1) {
      char where[1024];
      r2i2_reader_where(heaters->items[i], where, sizeof where);
      r2i2_log_warn(log, "%skey 'geometry.heaters[%d]': heater '%s' lies wholly inside the perimeter band "
                    "(seal_width %.3g mm): it heats a seal that is there already", where, i,
                    L->heaters[i].name, 1e3 * L->perimeter_width);
    }
  }
done:
  rd->length_unit = NULL;
  r2i2_svg_free(&g.svg);
  return rc;
}
