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

/* Distance from c along direction (nx, ny) to where the field drops below 0.5. */
static double half_extent(const r2i2_locator *loc, const double *f, double cx, double cy, double nx, double ny,
                          double step, double reach)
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

int r2i2_seal_width_profile(const r2i2_locator *loc, const double *field, const r2i2_polyline *centre,
                            int closed, double spacing, double margin, double step, double reach, int max_st,
                            double *s, double *w, int *nst)
{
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

typedef struct {
  int nst;
  double *s, *w;
  double mean;
  double nominal;
  char stage[64];
} heater_profile;

struct r2i2_seal_width {
  const r2i2_case *c;
  r2i2_locator *loc;
  double step;
  double *s, *w;          /* workspace of one measure */
  heater_profile *hp;
};

int r2i2_seal_width_create(const r2i2_case *c, const r2i2_mesh *m, r2i2_seal_width **out)
{
  r2i2_seal_width *W = calloc(1, sizeof *W);
  R2I2_CHECK(W, R2I2_MEMORY, "cannot allocate the seal width measure");
  *out = W;
  W->c = c;
  W->hp = calloc((size_t)(c->layout.nheaters ? c->layout.nheaters : 1), sizeof *W->hp);
  R2I2_CHECK(W->hp, R2I2_MEMORY, "cannot allocate seal width profiles");
  for (int h = 0; h < c->layout.nheaters; ++h) {
    W->hp[h].s = malloc(MAX_STATIONS * sizeof(double));
    W->hp[h].w = malloc(MAX_STATIONS * sizeof(double));
    R2I2_CHECK(W->hp[h].s && W->hp[h].w, R2I2_MEMORY, "cannot allocate seal width profiles");
    W->hp[h].nominal = c->layout.heaters[h].trace_width;
  }
  W->s = malloc(MAX_STATIONS * sizeof(double));
  W->w = malloc(MAX_STATIONS * sizeof(double));
  R2I2_CHECK(W->s && W->w, R2I2_MEMORY, "cannot allocate seal width profiles");
  /* march in steps of a quarter of the smallest edge: the field is linear per triangle */
  W->step = 0.25 * m->h_min;
  R2I2_CALL(r2i2_locator_create(m, &W->loc));
  return 0;
}

void r2i2_seal_width_destroy(r2i2_seal_width **w)
{
  if (!w || !*w)
    return;
  for (int h = 0; (*w)->hp && h < (*w)->c->layout.nheaters; ++h) {
    free((*w)->hp[h].s);
    free((*w)->hp[h].w);
  }
  free((*w)->hp);
  free((*w)->s);
  free((*w)->w);
  r2i2_locator_destroy(&(*w)->loc);
  free(*w);
  *w = NULL;
}

int r2i2_seal_width_measure(r2i2_seal_width *W, r2i2_scene *scene, const char *stage, const char *what,
                            const double *field)
{
  const r2i2_layout *L = &W->c->layout;
  r2i2_summary *sm = r2i2_scene_summary(scene);
  for (int h = 0; h < L->nheaters; ++h) {
    const r2i2_heater *H = &L->heaters[h];
    heater_profile *P = &W->hp[h];
    if (H->centreline.n < 2)
      continue;
    double wn = H->trace_width > 0 ? H->trace_width : 3e-3;
    int n = 0;
    R2I2_CALL(r2i2_seal_width_profile(W->loc, field, &H->centreline, H->centreline_closed, 0.5 * wn, 1.5 * wn,
                                      W->step, 3 * wn, MAX_STATIONS, W->s, W->w, &n));
    double sum = 0, lo = INFINITY, hi = -INFINITY;
    for (int k = 0; k < n; ++k) {
      sum += W->w[k];
      lo = fmin(lo, W->w[k]);
      hi = fmax(hi, W->w[k]);
    }
    double mean = n ? sum / n : NAN;
    /* the plotted profile is the widest set seal of the run */
    if (strcmp(what, "set") == 0 && n > 0 && (P->nst == 0 || mean > P->mean)) {
      memcpy(P->s, W->s, (size_t)n * sizeof *W->s);
      memcpy(P->w, W->w, (size_t)n * sizeof *W->w);
      P->nst = n;
      P->mean = mean;
      snprintf(P->stage, sizeof P->stage, "%s", stage);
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
  }
  return 0;
}

int r2i2_seal_width_write(r2i2_seal_width *W, r2i2_scene *scene)
{
  const r2i2_layout *L = &W->c->layout;
  for (int h = 0; h < L->nheaters; ++h) {
    const heater_profile *P = &W->hp[h];
    if (P->nst == 0)
      continue;
    char name[128], path[1200], title[256];
    snprintf(name, sizeof name, "seal_width_%s.csv", L->heaters[h].name);
    r2i2_csv *csv = NULL;
    static const char *const cols[] = {"arc_length", "width"};
    static const char *const units[] = {"m", "m"};
    R2I2_CALL(r2i2_csv_open(r2i2_scene_path(scene, name, path, sizeof path), 2, cols, units, &csv));
    for (int k = 0; k < P->nst; ++k) {
      double row[2] = {P->s[k], P->w[k]};
      int rc = r2i2_csv_row(csv, row);
      if (rc < 0) {
        r2i2_csv_close(&csv);
        R2I2_CALL(rc);
      }
    }
    R2I2_CALL(r2i2_csv_close(&csv));
    double *smm = malloc((size_t)P->nst * 2 * sizeof *smm), *wmm = smm ? smm + P->nst : NULL;
    R2I2_CHECK(smm, R2I2_MEMORY, "cannot allocate a plot");
    double nom_s[2] = {0, 0}, nom_w[2];
    for (int k = 0; k < P->nst; ++k) {
      smm[k] = 1e3 * P->s[k];
      wmm[k] = 1e3 * P->w[k];
    }
    nom_s[0] = smm[0];
    nom_s[1] = smm[P->nst - 1];
    nom_w[0] = nom_w[1] = 1e3 * P->nominal;
    r2i2_series ser[2] = {{P->nst, smm, wmm, "set seal width", 1}, {2, nom_s, nom_w, "heater trace width", 0}};
    snprintf(title, sizeof title, "widest set seal across heater '%s' (end of stage '%s')", L->heaters[h].name,
             P->stage);
    r2i2_plot_opts o = {title, "arc length along the centreline [mm]", "width [mm]", 0, 0, 0, 0, 1};
    snprintf(name, sizeof name, "seal_width_%s.png", L->heaters[h].name);
    int rc = r2i2_plot_lines(r2i2_scene_path(scene, name, path, sizeof path), &o, P->nominal > 0 ? 2 : 1, ser);
    free(smm);
    R2I2_CALL(rc);
  }
  return 0;
}

int r2i2_seal_width_save(const r2i2_seal_width *W, r2i2_ckpt_out *o)
{
  for (int h = 0; h < W->c->layout.nheaters; ++h) {
    const heater_profile *P = &W->hp[h];
    R2I2_CALL(r2i2_ckpt_put_i64(o, P->nst));
    R2I2_CALL(r2i2_ckpt_put_f64(o, P->mean));
    R2I2_CALL(r2i2_ckpt_put(o, P->stage, sizeof P->stage));
    R2I2_CALL(r2i2_ckpt_put_doubles(o, P->s, (size_t)P->nst));
    R2I2_CALL(r2i2_ckpt_put_doubles(o, P->w, (size_t)P->nst));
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
    R2I2_CALL(r2i2_ckpt_get_f64(in, &P->mean, "a seal width profile"));
    R2I2_CALL(r2i2_ckpt_get(in, P->stage, sizeof P->stage, "a seal width profile"));
    P->stage[sizeof P->stage - 1] = '\0';
    R2I2_CALL(r2i2_ckpt_get_doubles(in, P->s, (size_t)n, "a seal width profile"));
    R2I2_CALL(r2i2_ckpt_get_doubles(in, P->w, (size_t)n, "a seal width profile"));
  }
  return 0;
}
