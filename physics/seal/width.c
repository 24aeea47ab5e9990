#include "physics/seal/width.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "io/csv.h"
#include "io/summary.h"
#include "plot/plot.h"

enum { MAX_STATIONS = 4096 };

/* The three measures (width.h), in the order they are measured, written and plotted. */
enum { BONDED, SET, FUSED, NMEASURES };
static const struct {
  const char *name;       /* summary key and CSV column */
  r2i2_location where;    /* the field it reads */
  const char *label;      /* the plot's legend */
  int markers;
} measures[NMEASURES] = {
    [BONDED] = {"bonded", R2I2_ON_NODES, "bonded (bond degree >= 0.5, P1)", 0},
    [SET] = {"set", R2I2_ON_NODES, "set (set flag >= 0.5, P1)", 1},
    [FUSED] = {"fused", R2I2_ON_CELLS, "fused (triangles the membrane seals)", 1},
};

static const char *const meaning =
    "seal width across each heater trace, three measures: bonded = the band where the P1-interpolated bond degree "
    "is >= 0.5; set = the band where the P1-interpolated set flag is >= 0.5 (both reach about half an element past "
    "the triangles whose three nodes qualify, on each side); fused = the triangles the membrane seals from the seal "
    "physics (cell field seal_set: all three nodes set). mean: for bonded and set the mean over the stations, for "
    "fused its area along the centreline (fused.area) over the centreline's length; min, max: over the stations, "
    "every half trace width along each straight segment and 1.5 trace widths clear of its vertices, each the width "
    "across the trace of the seal containing the centreline point";

/* The nominal width the stations are spaced and reach by (3 mm for a variable trace). */
static double station_width(const r2i2_heater *H) { return H->trace_width > 0 ? H->trace_width : 3e-3; }

/* Distance from c along direction (nx, ny) to where the node field drops below 0.5. */
static double half_extent_nodes(const r2i2_locator *loc, const double *f, double cx, double cy, double nx,
                                double ny, double step, double reach)
{
  double prev = 0, vprev;
  if (r2i2_locator_sample(loc, f, cx, cy, &vprev) < 0 || vprev < 0.5)
    return 0;
  for (double d = step; d <= reach + 0.5 * step; d += step) {
    double v;
    if (r2i2_locator_sample(loc, f, cx + d * nx, cy + d * ny, &v) < 0)
      return prev; /* left the mesh */
    if (v < 0.5)
      return prev + (vprev - 0.5) / (vprev - v) * (d - prev);
    prev = d;
    vprev = v;
  }
  return reach;
}

/* Is (x, y) on a triangle whose cell value is > 0.5? Outside the mesh: no. */
static int on_cells(const r2i2_locator *loc, const double *cell, double x, double y)
{
  double bary[3];
  int t = r2i2_locator_find(loc, x, y, bary);
  return t >= 0 && cell[t] > 0.5;
}

/* Distance from c along direction (nx, ny) to the edge of the triangles whose cell value
 * is > 0.5: marched like the node field's, then bisected between the last step on them
 * and the first off to 1e-6 of a step (20 halvings). */
static double half_extent_cells(const r2i2_locator *loc, const double *cell, double cx, double cy, double nx,
                                double ny, double step, double reach)
{
  if (!on_cells(loc, cell, cx, cy))
    return 0;
  double prev = 0;
  for (double d = step; d <= reach + 0.5 * step; d += step) {
    if (!on_cells(loc, cell, cx + d * nx, cy + d * ny)) {
      double in = prev, out = d;
      for (int i = 0; i < 20; ++i) {
        double mid = 0.5 * (in + out);
        if (on_cells(loc, cell, cx + mid * nx, cy + mid * ny))
          in = mid;
        else
          out = mid;
      }
      return 0.5 * (in + out);
    }
    prev = d;
  }
  return reach;
}

int r2i2_seal_width_profile(const r2i2_locator *loc, const double *field, r2i2_location where,
                            const r2i2_polyline *centre, int closed, double spacing, double margin, double step,
                            double reach, int max_st, double *s, double *w, int *nst)
{
  double (*half_extent)(const r2i2_locator *, const double *, double, double, double, double, double, double) =
      where == R2I2_ON_CELLS ? half_extent_cells : half_extent_nodes;
  *nst = 0;
  int nseg = closed ? centre->n : centre->n - 1;
  double arc = 0;
  for (int i = 0; i < nseg; ++i) {
    r2i2_point a = centre->pts[i], b = centre->pts[(i + 1) % centre->n];
    double L = hypot(b.x - a.x, b.y - a.y);
    if (L <= 0)
      continue;
    double tx = (b.x - a.x) / L, ty = (b.y - a.y) / L, nx = -ty, ny = tx;
    double usable = L - 2 * margin;
    if (usable >= 0) {
      int k = (int)floor(usable / spacing) + 1;
      double first = margin + 0.5 * (usable - (k - 1) * spacing);
      for (int j = 0; j < k && *nst < max_st; ++j) {
        double u = first + j * spacing, cx = a.x + u * tx, cy = a.y + u * ty;
        s[*nst] = arc + u;
        w[*nst] = half_extent(loc, field, cx, cy, nx, ny, step, reach) +
                  half_extent(loc, field, cx, cy, -nx, -ny, step, reach);
        ++*nst;
      }
    }
    arc += L;
  }
  return 0;
}

double r2i2_seal_width_length(const r2i2_heater *H)
{
  const r2i2_polyline *c = &H->centreline;
  int nseg = c->n < 2 ? 0 : H->centreline_closed ? c->n : c->n - 1;
  double L = 0;
  for (int i = 0; i < nseg; ++i) {
    r2i2_point a = c->pts[i], b = c->pts[(i + 1) % c->n];
    L += hypot(b.x - a.x, b.y - a.y);
  }
  return L;
}

/* Distance from (x, y) to heater H's centreline; *beyond is 1 when the centreline is open
 * and its nearest point is an end with (x, y) past that end. */
static double centre_distance(const r2i2_heater *H, double x, double y, int *beyond)
{
  const r2i2_polyline *c = &H->centreline;
  int closed = H->centreline_closed, nseg = closed ? c->n : c->n - 1;
  double best = INFINITY;
  *beyond = 0;
  for (int i = 0; i < nseg; ++i) {
    r2i2_point a = c->pts[i], b = c->pts[(i + 1) % c->n];
    double ex = b.x - a.x, ey = b.y - a.y, l2 = ex * ex + ey * ey;
    double u = l2 > 0 ? ((x - a.x) * ex + (y - a.y) * ey) / l2 : 0.0;
    int past = !closed && ((i == 0 && u < 0) || (i == nseg - 1 && u > 1));
    u = fmin(fmax(u, 0.0), 1.0);
    double d = hypot(a.x + u * ex - x, a.y + u * ey - y);
    if (d < best) {
      best = d;
      *beyond = past;
    }
  }
  return best;
}

void r2i2_seal_width_fused_area(const r2i2_mesh *m, const double *cell, const r2i2_layout *L, double *area)
{
  for (int h = 0; h < L->nheaters; ++h)
    area[h] = 0;
  for (int t = 0; t < m->ntri; ++t) {
    if (!(cell[t] > 0.5))
      continue;
    const int *v = &m->tri[3 * t];
    const double *p = &m->xy[2 * v[0]], *q = &m->xy[2 * v[1]], *r = &m->xy[2 * v[2]];
    double x = (p[0] + q[0] + r[0]) / 3.0, y = (p[1] + q[1] + r[1]) / 3.0, dmin = INFINITY;
    int owner = -1, past = 0;
    for (int h = 0; h < L->nheaters; ++h) {
      if (L->heaters[h].centreline.n < 2)
        continue;
      int beyond;
      double d = centre_distance(&L->heaters[h], x, y, &beyond);
      if (d < dmin) {
        dmin = d;
        owner = h;
        past = beyond;
      }
    }
    if (owner >= 0 && !past && dmin <= 3 * station_width(&L->heaters[owner]))
      area[owner] += 0.5 * fabs((q[0] - p[0]) * (r[1] - p[1]) - (r[0] - p[0]) * (q[1] - p[1]));
  }
}

typedef struct {
  int nst;
  double *s, *w[NMEASURES]; /* one block: s, then each measure's widths */
  double set_mean;          /* the set seal's mean width, which picks the stage kept */
  double nominal;
  char stage[64];
} heater_profile;

struct r2i2_seal_width {
  const r2i2_case *c;
  const r2i2_mesh *m;
  r2i2_locator *loc;
  double step;
  double *s, *w[NMEASURES]; /* workspace of one stage's profiles (one block from s) */
  double *area;             /* fused area of each heater */
  heater_profile *hp;
};

/* One block of MAX_STATIONS arc lengths and as many widths per measure. */
static double *profile_block(double *w[NMEASURES])
{
  double *s = malloc((size_t)(1 + NMEASURES) * MAX_STATIONS * sizeof *s);
  for (int k = 0; k < NMEASURES; ++k)
    w[k] = s ? s + (size_t)(1 + k) * MAX_STATIONS : NULL;
  return s;
}

int r2i2_seal_width_create(const r2i2_case *c, const r2i2_mesh *m, r2i2_seal_width **out)
{
  r2i2_seal_width *W = calloc(1, sizeof *W);
  R2I2_CHECK(W, R2I2_MEMORY, "cannot allocate the seal width measure");
  *out = W;
  W->c = c;
  W->m = m;
  int nh = c->layout.nheaters ? c->layout.nheaters : 1;
  W->hp = calloc((size_t)nh, sizeof *W->hp);
  W->area = calloc((size_t)nh, sizeof *W->area);
  R2I2_CHECK(W->hp && W->area, R2I2_MEMORY, "cannot allocate seal width profiles");
  for (int h = 0; h < c->layout.nheaters; ++h) {
    W->hp[h].s = profile_block(W->hp[h].w);
    R2I2_CHECK(W->hp[h].s, R2I2_MEMORY, "cannot allocate seal width profiles");
    W->hp[h].nominal = c->layout.heaters[h].trace_width;
  }
  W->s = profile_block(W->w);
  R2I2_CHECK(W->s, R2I2_MEMORY, "cannot allocate seal width profiles");
  /* march in steps of a quarter of the smallest edge: the field is linear per triangle */
  W->step = 0.25 * m->h_min;
  R2I2_CALL(r2i2_locator_create(m, &W->loc));
  return 0;
}

void r2i2_seal_width_destroy(r2i2_seal_width **w)
{
  if (!w || !*w)
    return;
  for (int h = 0; (*w)->hp && h < (*w)->c->layout.nheaters; ++h)
    free((*w)->hp[h].s);
  free((*w)->hp);
  free((*w)->s);
  free((*w)->area);
  r2i2_locator_destroy(&(*w)->loc);
  free(*w);
  *w = NULL;
}

/* seal_width.HEATER.STAGE.WHAT.{mean, min, max, nominal, stations} of n widths w. */
static int record(r2i2_summary *sm, const r2i2_heater *H, const char *stage, const char *what, double mean,
                  int n, const double *w)
{
  double lo = INFINITY, hi = -INFINITY;
  for (int k = 0; k < n; ++k) {
    lo = fmin(lo, w[k]);
    hi = fmax(hi, w[k]);
  }
  char key[256], sub[300];
  snprintf(key, sizeof key, "seal_width.%s.%s.%s", H->name, stage, what);
  snprintf(sub, sizeof sub, "%s.mean", key);
  R2I2_CALL(r2i2_summary_number(sm, sub, mean, "m"));
  snprintf(sub, sizeof sub, "%s.min", key);
  R2I2_CALL(r2i2_summary_number(sm, sub, n ? lo : NAN, "m"));
  snprintf(sub, sizeof sub, "%s.max", key);
  R2I2_CALL(r2i2_summary_number(sm, sub, n ? hi : NAN, "m"));
  snprintf(sub, sizeof sub, "%s.nominal", key);
  R2I2_CALL(r2i2_summary_number(sm, sub, H->trace_width > 0 ? H->trace_width : NAN, "m"));
  snprintf(sub, sizeof sub, "%s.stations", key);
  R2I2_CALL(r2i2_summary_int(sm, sub, n));
  return 0;
}

int r2i2_seal_width_measure(r2i2_seal_width *W, r2i2_scene *scene, const char *stage, const double *degree,
                            const double *set_node, const double *seal_set)
{
  const r2i2_layout *L = &W->c->layout;
  r2i2_summary *sm = r2i2_scene_summary(scene);
  const double *field[NMEASURES] = {[BONDED] = degree, [SET] = set_node, [FUSED] = seal_set};
  r2i2_seal_width_fused_area(W->m, seal_set, L, W->area);
  int measured = 0;
  for (int h = 0; h < L->nheaters; ++h) {
    const r2i2_heater *H = &L->heaters[h];
    heater_profile *P = &W->hp[h];
    if (H->centreline.n < 2)
      continue;
    double wn = station_width(H), length = r2i2_seal_width_length(H), mean[NMEASURES];
    int n = 0;
    for (int k = 0; k < NMEASURES; ++k) {
      R2I2_CALL(r2i2_seal_width_profile(W->loc, field[k], measures[k].where, &H->centreline, H->centreline_closed,
                                        0.5 * wn, 1.5 * wn, W->step, 3 * wn, MAX_STATIONS, W->s, W->w[k], &n));
      double sum = 0;
      for (int j = 0; j < n; ++j)
        sum += W->w[k][j];
      mean[k] = k == FUSED ? (length > 0 ? W->area[h] / length : NAN) : n ? sum / n : NAN;
      R2I2_CALL(record(sm, H, stage, measures[k].name, mean[k], n, W->w[k]));
    }
    char key[300];
    snprintf(key, sizeof key, "seal_width.%s.%s.fused.area", H->name, stage);
    R2I2_CALL(r2i2_summary_number(sm, key, W->area[h], "m^2"));
    /* the profiles kept are those of the widest set seal of the run */
    if (n > 0 && (P->nst == 0 || mean[SET] > P->set_mean)) {
      memcpy(P->s, W->s, (size_t)n * sizeof *W->s);
      for (int k = 0; k < NMEASURES; ++k)
        memcpy(P->w[k], W->w[k], (size_t)n * sizeof *W->w[k]);
      P->nst = n;
      P->set_mean = mean[SET];
      snprintf(P->stage, sizeof P->stage, "%s", stage);
    }
    measured = 1;
  }
  if (measured)
    R2I2_CALL(r2i2_summary_string(sm, "seal_width.meaning", meaning));
  return 0;
}

static int write_csv(const char *path, const heater_profile *P)
{
  const char *cols[1 + NMEASURES] = {"arc_length"}, *units[1 + NMEASURES] = {"m"};
  for (int k = 0; k < NMEASURES; ++k) {
    cols[1 + k] = measures[k].name;
    units[1 + k] = "m";
  }
  r2i2_csv *csv = NULL;
  R2I2_CALL(r2i2_csv_open(path, 1 + NMEASURES, cols, units, &csv));
  int rc = 0;
  for (int j = 0; j < P->nst && rc == 0; ++j) {
    double row[1 + NMEASURES] = {P->s[j]};
    for (int k = 0; k < NMEASURES; ++k)
      row[1 + k] = P->w[k][j];
    rc = r2i2_csv_row(csv, row);
  }
  int rc_close = r2i2_csv_close(&csv);
  R2I2_CALL(rc);
  return rc_close;
}

static int write_plot(const char *path, const char *heater, const heater_profile *P)
{
  /* arc lengths, then each measure's widths, in mm */
  double *mm = malloc((size_t)P->nst * (1 + NMEASURES) * sizeof *mm);
  R2I2_CHECK(mm, R2I2_MEMORY, "cannot allocate a plot");
  r2i2_series ser[NMEASURES + 1];
  for (int j = 0; j < P->nst; ++j)
    mm[j] = 1e3 * P->s[j];
  for (int k = 0; k < NMEASURES; ++k) {
    double *wk = mm + (size_t)(1 + k) * P->nst;
    for (int j = 0; j < P->nst; ++j)
      wk[j] = 1e3 * P->w[k][j];
    ser[k] = (r2i2_series){P->nst, mm, wk, measures[k].label, measures[k].markers};
  }
  double nom_s[2] = {mm[0], mm[P->nst - 1]}, nom_w[2] = {1e3 * P->nominal, 1e3 * P->nominal};
  ser[NMEASURES] = (r2i2_series){2, nom_s, nom_w, "heater trace width", 0};
  char title[256];
  snprintf(title, sizeof title, "seal width across heater '%s' (end of stage '%s', the widest set seal)", heater,
           P->stage);
  r2i2_plot_opts o = {title, "arc length along the centreline [mm]", "width [mm]", 0, 0, 0, 0, 1};
  int rc = r2i2_plot_lines(path, &o, P->nominal > 0 ? NMEASURES + 1 : NMEASURES, ser);
  free(mm);
  return rc;
}

int r2i2_seal_width_write(r2i2_seal_width *W, r2i2_scene *scene)
{
  const r2i2_layout *L = &W->c->layout;
  for (int h = 0; h < L->nheaters; ++h) {
    const heater_profile *P = &W->hp[h];
    if (P->nst == 0)
      continue;
    char name[128], path[1200];
    snprintf(name, sizeof name, "seal_width_%s.csv", L->heaters[h].name);
    R2I2_CALL(write_csv(r2i2_scene_path(scene, name, path, sizeof path), P));
    snprintf(name, sizeof name, "seal_width_%s.png", L->heaters[h].name);
    R2I2_CALL(write_plot(r2i2_scene_path(scene, name, path, sizeof path), L->heaters[h].name, P));
  }
  return 0;
}

int r2i2_seal_width_save(const r2i2_seal_width *W, r2i2_ckpt_out *o)
{
  for (int h = 0; h < W->c->layout.nheaters; ++h) {
    const heater_profile *P = &W->hp[h];
    R2I2_CALL(r2i2_ckpt_put_i64(o, P->nst));
    R2I2_CALL(r2i2_ckpt_put_f64(o, P->set_mean));
    R2I2_CALL(r2i2_ckpt_put(o, P->stage, sizeof P->stage));
    R2I2_CALL(r2i2_ckpt_put_doubles(o, P->s, (size_t)P->nst));
    for (int k = 0; k < NMEASURES; ++k)
      R2I2_CALL(r2i2_ckpt_put_doubles(o, P->w[k], (size_t)P->nst));
  }
  return 0;
}

int r2i2_seal_width_load(r2i2_seal_width *W, r2i2_ckpt_in *in)
{
  for (int h = 0; h < W->c->layout.nheaters; ++h) {
    heater_profile *P = &W->hp[h];
    int64_t n;
    R2I2_CALL(r2i2_ckpt_get_i64(in, &n, "a seal width profile"));
    R2I2_CHECK(n >= 0 && n <= MAX_STATIONS, R2I2_CASE, "checkpoint '%s': a seal width profile of %lld stations",
               in->file, (long long)n);
    P->nst = (int)n;
    R2I2_CALL(r2i2_ckpt_get_f64(in, &P->set_mean, "a seal width profile"));
    R2I2_CALL(r2i2_ckpt_get(in, P->stage, sizeof P->stage, "a seal width profile"));
    P->stage[sizeof P->stage - 1] = '\0';
    R2I2_CALL(r2i2_ckpt_get_doubles(in, P->s, (size_t)n, "a seal width profile"));
    for (int k = 0; k < NMEASURES; ++k)
      R2I2_CALL(r2i2_ckpt_get_doubles(in, P->w[k], (size_t)n, "a seal width profile"));
  }
  return 0;
}
