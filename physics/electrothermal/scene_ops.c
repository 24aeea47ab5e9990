/* r2i2 electrothermal — the physics ops table: the model inside a scene, its published
 * "temperature" field, field outputs, electrothermal.csv, summary.json entries and the
 * T_max(t) plot. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "io/csv.h"
#include "mesh/locate.h"
#include "plot/plot.h"
#include "physics/electrothermal/et_private.h"
#include "scene/fields.h"
#include "scene/scene.h"

enum { PROFILE_SAMPLES = 4001 };

typedef struct {
  r2i2_et *et;
  r2i2_scene *scene;
  double *store_t;            /* the published node field "temperature" */
  r2i2_csv *csv;
  double *row;
  int ncols;
  int field_every;            /* samples per field output (0: stage ends only) */
  long nsample_stage;         /* samples emitted in the present stage */
  int cur_stage;
  /* T_max history */
  int nhist, caphist;
  double *ht, *htmax;
  int *hstage;
  /* per stage */
  double *peak, *heat_up, *cool_down, *start_tmax;
  double *stage_steps, *stage_solves; /* integrator steps and current solves per stage */
  double *event_time;         /* stage start to its until: hot / cooled / set event, s (NAN: none) */
  int *ran;
  double last_t, last_tmax;
  double last_field_t;        /* time of the last field output */
  int *cand;
  /* integrator counts of the last stage that ran, from a checkpoint, until it runs again */
  long cv_saved[3];
  int cv_saved_valid;
  /* named probes (case key `probes`): the triangle under each and its barycentric
   * coordinates, found once; per stage (stage-major) the value at its end and its maximum */
  int np;
  int *ptri;
  double *pbary, *pend, *pmax, *prow;
  r2i2_csv *pcsv;             /* probes.csv: time, stage, one column per probe */
} et_scene;

static int sample_cb(void *ctx, int stage, double t, const double *T);

static int open_csv(et_scene *s, const r2i2_case *c)
{
  int nh = c->layout.nheaters;
  s->ncols = 1 + 4 * nh + 1 + 6;
  const char **names = calloc((size_t)s->ncols, sizeof *names), **units = calloc((size_t)s->ncols, sizeof *units);
  char(*buf)[96] = calloc((size_t)s->ncols, sizeof *buf);
  s->row = calloc((size_t)s->ncols, sizeof *s->row);
  int rc = 0, k = 0;
  R2I2_CHECK_GOTO(rc, done, names && units && buf && s->row, R2I2_MEMORY, "cannot allocate the CSV header");
  names[k] = "time";
  units[k++] = "s";
  static const char *const q[4] = {"power", "voltage", "current", "resistance"}, *const qu[4] = {"W", "V", "A", "ohm"};
  for (int h = 0; h < nh; ++h)
    for (int j = 0; j < 4; ++j) {
      snprintf(buf[k], sizeof buf[k], "%s.%s", c->layout.heaters[h].name, q[j]);
      names[k] = buf[k];
      units[k++] = qu[j];
    }
  static const char *const e[7] = {"temperature_max", "energy_input", "energy_stored", "energy_convection",
                                   "energy_radiation", "energy_edge", "energy_balance_error"};
  static const char *const eu[7] = {"K", "J", "J", "J", "J", "J", "J"};
  for (int j = 0; j < 7; ++j) {
    names[k] = e[j];
    units[k++] = eu[j];
  }
  char path[1200];
  rc = r2i2_csv_open(r2i2_scene_path(s->scene, "electrothermal.csv", path, sizeof path), s->ncols, names, units,
                     &s->csv);
done:
  free(names);
  free(units);
  free(buf);
  return rc;
}

/* Each probe's triangle (the locator's; a point of the outline just off a curved outline's
 * chords takes the nearest point of the mesh, and the log says how far that is) and
 * probes.csv. */
static int probes_setup(et_scene *s, const r2i2_case *c, const r2i2_mesh *m)
{
  s->np = c->nprobes;
  if (s->np == 0)
    return 0;
  int np = s->np, ns = c->nstages, rc = 0;
  s->ptri = calloc((size_t)np, sizeof *s->ptri);
  s->pbary = calloc(3 * (size_t)np, sizeof *s->pbary);
  s->pend = calloc((size_t)ns * (size_t)np, sizeof *s->pend);
  s->pmax = calloc((size_t)ns * (size_t)np, sizeof *s->pmax);
  s->prow = calloc((size_t)np + 2, sizeof *s->prow);
  const char **names = calloc((size_t)np + 2, sizeof *names), **units = calloc((size_t)np + 2, sizeof *units);
  r2i2_locator *loc = NULL;
  R2I2_CHECK_GOTO(rc, done, s->ptri && s->pbary && s->pend && s->pmax && s->prow && names && units, R2I2_MEMORY,
                  "cannot allocate %d probes", np);
  R2I2_CALL_GOTO(rc, done, r2i2_locator_create(m, &loc));
  for (int j = 0; j < np; ++j) {
    const r2i2_probe *p = &c->probes[j];
    double *b = &s->pbary[3 * j];
    int t = r2i2_locator_find(loc, p->x, p->y, b);
    if (t < 0) {
      t = r2i2_locator_nearest(loc, p->x, p->y, b);
      R2I2_CHECK_GOTO(rc, done, t >= 0, R2I2_INTERNAL, "probe '%s': the mesh is empty", p->name);
      const int *v = &m->tri[3 * t];
      double qx = 0, qy = 0;
      for (int k = 0; k < 3; ++k) {
        qx += b[k] * m->xy[2 * v[k]];
        qy += b[k] * m->xy[2 * v[k] + 1];
      }
      r2i2_log_warn(r2i2_scene_log(s->scene), "%s:%d: key 'probes.%s': (%.6g, %.6g) mm is on the outline but off the "
                    "mesh's chords of it; it reads the nearest point of the mesh, %.3g mm away", c->file, p->line,
                    p->name, 1e3 * p->x, 1e3 * p->y, 1e3 * hypot(qx - p->x, qy - p->y));
    }
    s->ptri[j] = t;
    r2i2_log_info(r2i2_scene_log(s->scene), "electrothermal: probe '%s' at (%.6g, %.6g) mm, triangle %d", p->name,
                  1e3 * p->x, 1e3 * p->y, t);
  }
  names[0] = "time";
  units[0] = "s";
  names[1] = "stage";
  units[1] = "";
  for (int j = 0; j < np; ++j) {
    names[j + 2] = c->probes[j].name;
    units[j + 2] = "K";
  }
  char path[1200];
  rc = r2i2_csv_open(r2i2_scene_path(s->scene, "probes.csv", path, sizeof path), np + 2, names, units, &s->pcsv);
done:
  r2i2_locator_destroy(&loc);
  free(names);
  free(units);
  return rc;
}

/* The probes in the present state: y the model's state and T its node temperatures at the
 * same time; into s->prow[2 + j]. */
static void probes_eval(et_scene *s, const double *y, const double *T)
{
  for (int j = 0; j < s->np; ++j)
    s->prow[2 + j] = et_field_value(s->et, y, T, s->ptri[j], &s->pbary[3 * j]);
}

/* A stage begins: its end value and maximum start from the state it starts in. */
static void probes_start(et_scene *s, int stage, const double *y, const double *T)
{
  probes_eval(s, y, T);
  for (int j = 0; j < s->np; ++j)
    s->pend[(size_t)stage * s->np + j] = s->pmax[(size_t)stage * s->np + j] = s->prow[2 + j];
}

static void destroy(void **content);

static int setup(r2i2_scene *scene, void **content)
{
  const r2i2_case *c = r2i2_scene_case(scene);
  const r2i2_mesh *m = r2i2_scene_mesh(scene);
  et_scene *s = calloc(1, sizeof *s);
  R2I2_CHECK(s, R2I2_MEMORY, "cannot allocate the electrothermal physics");
  s->scene = scene;
  s->cur_stage = -1;
  s->last_field_t = -INFINITY;
  int ns = c->nstages, rc = 0;
  s->peak = calloc((size_t)ns, sizeof(double));
  s->heat_up = calloc((size_t)ns, sizeof(double));
  s->cool_down = calloc((size_t)ns, sizeof(double));
  s->start_tmax = calloc((size_t)ns, sizeof(double));
  s->stage_steps = calloc((size_t)ns, sizeof(double));
  s->stage_solves = calloc((size_t)ns, sizeof(double));
  s->event_time = calloc((size_t)ns, sizeof(double));
  s->ran = calloc((size_t)ns, sizeof(int));
  s->cand = malloc((size_t)m->ntri * sizeof(int));
  R2I2_CHECK_GOTO(rc, fail, s->peak && s->heat_up && s->cool_down && s->start_tmax && s->stage_steps && s->stage_solves && s->event_time && s->ran && s->cand,
                  R2I2_MEMORY, "cannot allocate the electrothermal outputs");
  for (int i = 0; i < ns; ++i)
    s->heat_up[i] = s->cool_down[i] = s->event_time[i] = NAN;
  R2I2_CALL_GOTO(rc, fail, r2i2_et_create(c, m, r2i2_scene_log(scene), &s->et));
  R2I2_CALL_GOTO(rc, fail, r2i2_store_publish(r2i2_scene_store(scene), R2I2_FIELD_TEMPERATURE, R2I2_ON_NODES, 1, &s->store_t));
  memcpy(s->store_t, r2i2_et_temperature(s->et), (size_t)m->nnodes * sizeof(double));
  R2I2_CALL_GOTO(rc, fail, open_csv(s, c));
  R2I2_CALL_GOTO(rc, fail, probes_setup(s, c, m));
  /* samples: fine enough for crossing times (1/200 of the shortest stage, but at most
   * 20000 over the whole schedule, so a very short stage cannot make the sampling cost
   * explode), and the field output interval an exact multiple of them */
  double dmin = INFINITY, total = 0;
  for (int i = 0; i < ns; ++i) {
    dmin = fmin(dmin, c->stages[i].duration);
    total += c->stages[i].duration;
  }
  double fine = fmax(dmin / 200.0, total / 20000.0), interval = fine;
  if (c->solver.output_interval > 0) {
    s->field_every = (int)ceil(c->solver.output_interval / fine - 1e-9);
    interval = c->solver.output_interval / s->field_every;
  }
  r2i2_et_set_sampler(s->et, sample_cb, s, interval);
  *content = s;
  return 0;
fail:
  {
    void *p = s;
    destroy(&p);
  }
  return rc;
}

static int write_fields(et_scene *s, double t)
{
  if (!r2i2_scene_fields(s->scene) || t == s->last_field_t)
    return 0;
  s->last_field_t = t;
  R2I2_CALL(r2i2_scene_output_time(s->scene, t));
  R2I2_CALL(r2i2_fields_node(r2i2_scene_fields(s->scene), "temperature", 1, r2i2_et_temperature(s->et)));
  R2I2_CALL(r2i2_fields_cell(r2i2_scene_fields(s->scene), "joule_heat", 1, r2i2_et_joule(s->et)));
  return 0;
}

static int sample_cb(void *ctx, int stage, double t, const double *T)
{
  et_scene *s = ctx;
  const r2i2_case *c = r2i2_scene_case(s->scene);
  int n = r2i2_et_nnodes(s->et), nh = c->layout.nheaters, k = 0;
  double tmax = -INFINITY;
  for (int i = 0; i < n; ++i)
    tmax = fmax(tmax, T[i]);
  memcpy(s->store_t, T, (size_t)n * sizeof *T);
  double tflow = s->et->t_flow;
  if (stage != s->cur_stage) {
    s->cur_stage = stage;
    s->nsample_stage = 0;
    if (!s->ran[stage]) {
      s->ran[stage] = 1;
      s->start_tmax[stage] = s->peak[stage] = tmax;
      probes_start(s, stage, s->et->ys, T);
    }
    s->last_t = t;
    s->last_tmax = tmax;
  }
  (void)tflow;
  r2i2_scene_progress_quantity(s->scene, t, "T_max", tmax, " K");
  s->peak[stage] = fmax(s->peak[stage], tmax);
  s->last_t = t;
  s->last_tmax = tmax;
  s->row[k++] = t;
  for (int h = 0; h < nh; ++h) {
    r2i2_et_heater hs;
    R2I2_CALL(r2i2_et_heater_state(s->et, h, &hs));
    s->row[k++] = hs.power;
    s->row[k++] = hs.voltage;
    s->row[k++] = hs.current;
    s->row[k++] = hs.resistance;
  }
  r2i2_et_energy e;
  r2i2_et_energy_get(s->et, &e);
  double err = e.input - e.stored - e.convection - e.radiation - e.edge;
  double vals[7] = {tmax, e.input, e.stored, e.convection, e.radiation, e.edge, err};
  for (int j = 0; j < 7; ++j)
    s->row[k++] = vals[j];
  R2I2_CALL(r2i2_csv_row(s->csv, s->row));
  if (s->np > 0) {
    /* the model calls back with T made from its state at t in et->ys (emit) */
    probes_eval(s, s->et->ys, T);
    for (int j = 0; j < s->np; ++j) {
      size_t at = (size_t)stage * s->np + j;
      s->pend[at] = s->prow[2 + j];
      s->pmax[at] = fmax(s->pmax[at], s->prow[2 + j]);
    }
    s->prow[0] = t;
    R2I2_CALL(r2i2_csv_row_label(s->pcsv, 1, c->stages[stage].name, s->prow));
  }
  if (s->nhist == s->caphist) {
    int cap = s->caphist ? 2 * s->caphist : 1024;
    double *a = realloc(s->ht, (size_t)cap * sizeof *a);
    if (a)
      s->ht = a;
    double *b = realloc(s->htmax, (size_t)cap * sizeof *b);
    if (b)
      s->htmax = b;
    int *d = realloc(s->hstage, (size_t)cap * sizeof *d);
    if (d)
      s->hstage = d;
    R2I2_CHECK(a && b && d, R2I2_MEMORY, "cannot grow the temperature history to %d samples", cap);
    s->caphist = cap;
  }
  s->ht[s->nhist] = t;
  s->htmax[s->nhist] = tmax;
  s->hstage[s->nhist++] = stage;
  if (s->field_every > 0 && s->nsample_stage > 0 && s->nsample_stage % s->field_every == 0)
    R2I2_CALL(write_fields(s, t));
  s->nsample_stage++;
  return 0;
}

/* P1 value of a node field at p, searching the candidate triangles; 0 if outside. */
static int locate(const r2i2_mesh *m, const int *cand, int ncand, double px, double py, const double *f,
                  double *value)
{
  for (int k = 0; k < ncand; ++k) {
    const int *v = &m->tri[3 * cand[k]];
    double x0 = m->xy[2 * v[0]], y0 = m->xy[2 * v[0] + 1];
    double x1 = m->xy[2 * v[1]] - x0, y1 = m->xy[2 * v[1] + 1] - y0;
    double x2 = m->xy[2 * v[2]] - x0, y2 = m->xy[2 * v[2] + 1] - y0;
    double d = x1 * y2 - x2 * y1, qx = px - x0, qy = py - y0;
    double l1 = (qx * y2 - x2 * qy) / d, l2 = (x1 * qy - qx * y1) / d, tol = -1e-9;
    if (l1 >= tol && l2 >= tol && l1 + l2 <= 1 - tol) {
      *value = (1 - l1 - l2) * f[v[0]] + l1 * f[v[1]] + l2 * f[v[2]];
      return cand[k];
    }
  }
  return -1;
}

/* The temperature field at p as the model holds it: linear on the vertices for P1, the
 * quadratic field for P2 heat elements; the triangle, or -1 when p is outside. */
static int field_at(const et_scene *s, const int *cand, int ncand, double px, double py, double *value)
{
  const r2i2_mesh *m = r2i2_scene_mesh(s->scene);
  int t = locate(m, cand, ncand, px, py, r2i2_et_temperature(s->et), value);
  if (t >= 0 && s->et->npe == 6)
    *value = et_point_value(s->et, NULL, t, px, py);
  return t;
}

/* Across a trace at mid-length: the temperature at its centre and edges and the width
 * above the flow onset, on the line through the heater's centroid along its minor
 * principal axis. Skipped (returns 1) when the centroid lies off the heater. */
static int trace_profile(et_scene *s, int h, const char *stage_name)
{
  const r2i2_case *c = r2i2_scene_case(s->scene);
  const r2i2_mesh *m = r2i2_scene_mesh(s->scene);
  const double *T = r2i2_et_temperature(s->et);
  double A = 0, cx = 0, cy = 0, sxx = 0, syy = 0, sxy = 0;
  for (int t = 0; t < m->ntri; ++t) {
    if (m->heater_top[t] != h && m->heater_bottom[t] != h)
      continue;
    const int *v = &m->tri[3 * t];
    double a = s->et->g.area[t];
    double x = (m->xy[2 * v[0]] + m->xy[2 * v[1]] + m->xy[2 * v[2]]) / 3;
    double y = (m->xy[2 * v[0] + 1] + m->xy[2 * v[1] + 1] + m->xy[2 * v[2] + 1]) / 3;
    A += a;
    cx += a * x;
    cy += a * y;
    sxx += a * x * x;
    syy += a * y * y;
    sxy += a * x * y;
  }
  cx /= A;
  cy /= A;
  sxx = sxx / A - cx * cx;
  syy = syy / A - cy * cy;
  sxy = sxy / A - cx * cy;
  double ang = 0.5 * atan2(2 * sxy, sxx - syy) + 0.5 * M_PI; /* minor axis */
  double dx = cos(ang), dy = sin(ang), L = 0;
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (int i = 0; i < m->nnodes; ++i) {
    xmin = fmin(xmin, m->xy[2 * i]);
    xmax = fmax(xmax, m->xy[2 * i]);
    ymin = fmin(ymin, m->xy[2 * i + 1]);
    ymax = fmax(ymax, m->xy[2 * i + 1]);
  }
  L = hypot(xmax - xmin, ymax - ymin);
  /* candidate triangles: those the line passes near */
  int ncand = 0;
  for (int t = 0; t < m->ntri; ++t) {
    const int *v = &m->tri[3 * t];
    double side[3];
    for (int k = 0; k < 3; ++k)
      side[k] = (m->xy[2 * v[k]] - cx) * dy - (m->xy[2 * v[k] + 1] - cy) * dx;
    if (fmin(side[0], fmin(side[1], side[2])) <= 1e-12 && fmax(side[0], fmax(side[1], side[2])) >= -1e-12)
      s->cand[ncand++] = t;
  }
  double tc;
  int tri = field_at(s, s->cand, ncand, cx, cy, &tc);
  if (tri < 0 || (m->heater_top[tri] != h && m->heater_bottom[tri] != h))
    return 1;
  /* walk out from the centre both ways in steps of L / 4000; the heater's edge is located
   * to a step, and where the field falls through the flow onset the crossing is found by
   * bisection on the P1 field (linear on each element, so the crossing is the discrete
   * solution's own, not a multiple of the step) */
  double ds = L / (PROFILE_SAMPLES - 1), width = 0, edge[2] = {NAN, NAN}, trace[2] = {0, 0};
  double tflow = s->et->t_flow;
  int hot0 = tc >= tflow;
  for (int dir = 0; dir < 2; ++dir) {
    int inside = 1, hot = hot0;
    double sgn = dir ? -1.0 : 1.0, prev = 0;
    for (int k = 1; k < PROFILE_SAMPLES / 2; ++k) {
      double sk = k * ds, v;
      int t = field_at(s, s->cand, ncand, cx + sgn * sk * dx, cy + sgn * sk * dy, &v);
      if (t < 0) {
        if (hot)
          width += prev; /* hot up to the outline */
        break;
      }
      if (inside && m->heater_top[t] != h && m->heater_bottom[t] != h) {
        inside = 0;
        double lo = prev, hi = sk, vm; /* the heater's edge is an element edge: bisect onto it */
        for (int it = 0; it < 50; ++it) {
          double mid = 0.5 * (lo + hi);
          int tm = locate(m, s->cand, ncand, cx + sgn * mid * dx, cy + sgn * mid * dy, T, &vm);
          if (tm < 0 || (m->heater_top[tm] != h && m->heater_bottom[tm] != h))
            hi = mid;
          else
            lo = mid;
        }
        trace[dir] = 0.5 * (lo + hi);
        double pe = cx + sgn * trace[dir] * dx, qe = cy + sgn * trace[dir] * dy;
        int te = locate(m, s->cand, ncand, pe, qe, T, &edge[dir]);
        if (te >= 0)
          edge[dir] = et_point_value(s->et, T, te, pe, qe);
      }
      if (hot && v < tflow) {
        double lo = prev, hi = sk;
        for (int it = 0; it < 50; ++it) {
          double mid = 0.5 * (lo + hi), vm;
          if (field_at(s, s->cand, ncand, cx + sgn * mid * dx, cy + sgn * mid * dy, &vm) < 0 || vm < tflow)
            hi = mid;
          else
            lo = mid;
        }
        width += 0.5 * (lo + hi);
        hot = 0;
      }
      prev = sk;
      if (!inside && !hot)
        break;
    }
  }
  tc = et_point_value(s->et, T, tri, cx, cy);
  char key[512];
  const char *hn = c->layout.heaters[h].name;
  r2i2_summary *sm = r2i2_scene_summary(s->scene);
  snprintf(key, sizeof key, "stages.%s.electrothermal.%s.trace_centre_temperature", stage_name, hn);
  R2I2_CALL(r2i2_summary_number(sm, key, tc, "K"));
  snprintf(key, sizeof key, "stages.%s.electrothermal.%s.trace_edge_temperature", stage_name, hn);
  R2I2_CALL(r2i2_summary_number(sm, key, 0.5 * (edge[0] + edge[1]), "K"));
  snprintf(key, sizeof key, "stages.%s.electrothermal.%s.trace_width_measured", stage_name, hn);
  R2I2_CALL(r2i2_summary_number(sm, key, trace[0] + trace[1], "m"));
  snprintf(key, sizeof key, "stages.%s.electrothermal.%s.width_above_flow_onset", stage_name, hn);
  R2I2_CALL(r2i2_summary_number(sm, key, width, "m"));
  return 0;
}

static int advance(r2i2_scene *scene, void *content, int stage, double t0, double t1, double *t_end)
{
  et_scene *s = content;
  const r2i2_case *c = r2i2_scene_case(scene);
  s->cv_saved_valid = 0;
  /* the thermal stand-in for `until: set` applies when the electrothermal runs alone; a
   * coupled stage's seal decides it (docs/scene.md) */
  r2i2_et_defer_set_event(s->et, r2i2_scene_coupled(scene, stage, R2I2_PHYS_ELECTROTHERMAL));
  if (!s->ran[stage]) {
    /* the stage's start state is the previous stage's end (its sample there is not
     * repeated): a stage that ends at once still reports */
    const double *T = r2i2_et_temperature(s->et);
    double tmax = -INFINITY;
    for (int i = 0; i < r2i2_et_nnodes(s->et); ++i)
      tmax = fmax(tmax, T[i]);
    s->ran[stage] = 1;
    s->start_tmax[stage] = s->peak[stage] = tmax;
    probes_start(s, stage, s->et->y, T);
  }
  R2I2_CALL(r2i2_et_advance(s->et, stage, t0, t1, t_end));
  memcpy(s->store_t, r2i2_et_temperature(s->et), (size_t)r2i2_et_nnodes(s->et) * sizeof(double));
  const r2i2_stage *st = &c->stages[stage];
  double start = r2i2_scene_stage_start(scene), stage_end = start + st->duration;
  /* the crossings of the flow onset by the hottest point, from the integrator's root
   * finding (exact to its tolerance, not between samples) */
  int powered = 0;
  for (int h = 0; h < c->layout.nheaters; ++h)
    powered |= st->drive[h].kind != R2I2_DRIVE_OFF;
  double up, down, tflow = s->et->t_flow;
  r2i2_et_crossings(s->et, &up, &down);
  if (powered && isnan(s->heat_up[stage]))
    s->heat_up[stage] = s->start_tmax[stage] >= tflow ? 0.0 : up - start;
  if (!powered && isnan(s->cool_down[stage]) && s->start_tmax[stage] >= tflow)
    s->cool_down[stage] = down - start;
  long steps, solves;
  r2i2_et_stage_stats(s->et, &steps, &solves);
  s->stage_steps[stage] = (double)steps;
  s->stage_solves[stage] = (double)solves;
  if (*t_end < t1 || t1 >= stage_end - 1e-9 * st->duration) {
    R2I2_CALL(write_fields(s, *t_end));
    for (int h = 0; h < c->layout.nheaters; ++h)
      if (st->drive[h].kind != R2I2_DRIVE_OFF) {
        R2I2_CALL(trace_profile(s, h, st->name));
        /* the heater at the stage end (at the steady state for until: steady) */
        r2i2_et_heater hs;
        char key[512];
        R2I2_CALL(r2i2_et_heater_state(s->et, h, &hs));
        snprintf(key, sizeof key, "stages.%s.electrothermal.%s.power", st->name, c->layout.heaters[h].name);
        R2I2_CALL(r2i2_summary_number(r2i2_scene_summary(scene), key, hs.power, "W"));
        snprintf(key, sizeof key, "stages.%s.electrothermal.%s.resistance", st->name, c->layout.heaters[h].name);
        R2I2_CALL(r2i2_summary_number(r2i2_scene_summary(scene), key, hs.resistance, "ohm"));
      }
    if (s->et->event_fired)
      s->event_time[stage] = *t_end - start;
    if (s->et->event_fired)
      r2i2_log_info(r2i2_scene_log(scene), "electrothermal: stage '%s' event at t = %.4f s (max T %.2f K)", st->name,
                    *t_end, s->last_tmax);
  }
  return 0;
}

static int write_plot(et_scene *s)
{
  const r2i2_case *c = r2i2_scene_case(s->scene);
  /* a curve per stage, and a level line per stage that ends on a temperature: its
   * until_temperature (until: cooled | hot), or, for until: set, the hottest temperature
   * when the seal physics declared the seal set (the set temperature, reached first at
   * the hottest point) */
  r2i2_series *ser = calloc(2 * (size_t)c->nstages, sizeof *ser);
  double *lev = calloc(4 * (size_t)c->nstages, sizeof *lev);
  char(*lab)[128] = calloc((size_t)c->nstages, sizeof *lab);
  if (!ser || !lev || !lab) {
    free(ser);
    free(lev);
    free(lab);
    R2I2_FAIL(R2I2_MEMORY, "cannot allocate the plot series");
  }
  int ns = 0, nl = 0;
  for (int st = 0; st < c->nstages; ++st) {
    int first = -1, cnt = 0;
    for (int i = 0; i < s->nhist; ++i)
      if (s->hstage[i] == st) {
        if (first < 0)
          first = i;
        ++cnt;
      }
    if (cnt < 1)
      continue;
    ser[ns++] = (r2i2_series){cnt, &s->ht[first], &s->htmax[first], c->stages[st].name, 0};
    const r2i2_stage *sg = &c->stages[st];
    double level = NAN;
    if (sg->until == R2I2_UNTIL_COOLED || sg->until == R2I2_UNTIL_HOT) {
      level = sg->until_temperature;
      snprintf(lab[nl], sizeof lab[nl], "'%s' ends at %.1f K (until: %s)", sg->name, level,
               sg->until == R2I2_UNTIL_HOT ? "hot" : "cooled");
    } else if (sg->until == R2I2_UNTIL_SET && cnt > 1 && s->ht[first + cnt - 1] - s->ht[first] < 0.999 * sg->duration) {
      /* ended before its duration: by the seal physics' set event */
      level = s->htmax[first + cnt - 1];
      snprintf(lab[nl], sizeof lab[nl], "'%s' ended early (until: set): T_max %.1f K", sg->name, level);
    }
    if (isfinite(level) && cnt > 1) {
      double *q = &lev[4 * nl];
      q[0] = s->ht[first];
      q[1] = s->ht[first + cnt - 1];
      q[2] = q[3] = level;
      ++nl;
    }
  }
  for (int k = 0; k < nl; ++k)
    ser[ns++] = (r2i2_series){2, &lev[4 * k], &lev[4 * k + 2], lab[k], 0};
  char path[1200];
  r2i2_plot_opts o = {"electrothermal: hottest temperature per stage", "time [s]", "T_max [K]", 0, 0, 0, 0, 0};
  int rc = ns ? r2i2_plot_lines(r2i2_scene_path(s->scene, "temperature_max.png", path, sizeof path), &o, ns, ser) : 0;
  free(ser);
  free(lev);
  free(lab);
  return rc;
}

static int write(r2i2_scene *scene, void *content)
{
  et_scene *s = content;
  const r2i2_case *c = r2i2_scene_case(scene);
  r2i2_summary *sm = r2i2_scene_summary(scene);
  char key[512];
  for (int h = 0; h < c->layout.nheaters; ++h) {
    const et_heater *H = &s->et->heaters[h];
    snprintf(key, sizeof key, "electrothermal.heaters.%s.resistance", c->layout.heaters[h].name);
    R2I2_CALL(r2i2_summary_number(sm, key, H->r_squares * H->rs0, "ohm"));
    snprintf(key, sizeof key, "electrothermal.heaters.%s.squares", c->layout.heaters[h].name);
    R2I2_CALL(r2i2_summary_number(sm, key, H->r_squares, "1"));
    snprintf(key, sizeof key, "electrothermal.heaters.%s.resistance_final", c->layout.heaters[h].name);
    R2I2_CALL(r2i2_summary_number(sm, key, H->r_unit, "ohm"));
  }
  for (int st = 0; st < c->nstages; ++st) {
    if (!s->ran[st])
      continue;
    const char *n = c->stages[st].name;
    snprintf(key, sizeof key, "stages.%s.electrothermal.peak_temperature", n);
    R2I2_CALL(r2i2_summary_number(sm, key, s->peak[st], "K"));
    snprintf(key, sizeof key, "stages.%s.electrothermal.heat_up_time", n);
    R2I2_CALL(r2i2_summary_number(sm, key, s->heat_up[st], "s"));
    snprintf(key, sizeof key, "stages.%s.electrothermal.cool_down_time", n);
    R2I2_CALL(r2i2_summary_number(sm, key, s->cool_down[st], "s"));
    snprintf(key, sizeof key, "stages.%s.electrothermal.event_time", n);
    R2I2_CALL(r2i2_summary_number(sm, key, s->event_time[st], "s"));
    snprintf(key, sizeof key, "stages.%s.electrothermal.steps", n);
    R2I2_CALL(r2i2_summary_int(sm, key, (long)s->stage_steps[st]));
    snprintf(key, sizeof key, "stages.%s.electrothermal.current_solves", n);
    R2I2_CALL(r2i2_summary_int(sm, key, (long)s->stage_solves[st]));
    for (int j = 0; j < s->np; ++j) {
      const char *pn = c->probes[j].name;
      snprintf(key, sizeof key, "stages.%s.electrothermal.probes.%s.temperature", n, pn);
      R2I2_CALL(r2i2_summary_number(sm, key, s->pend[(size_t)st * s->np + j], "K"));
      snprintf(key, sizeof key, "stages.%s.electrothermal.probes.%s.temperature_max", n, pn);
      R2I2_CALL(r2i2_summary_number(sm, key, s->pmax[(size_t)st * s->np + j], "K"));
    }
  }
  r2i2_et_energy e;
  r2i2_et_energy_get(s->et, &e);
  double losses = e.convection + e.radiation + e.edge, err = e.input - e.stored - losses;
  R2I2_CALL(r2i2_summary_number(sm, "electrothermal.energy.input", e.input, "J"));
  R2I2_CALL(r2i2_summary_number(sm, "electrothermal.energy.stored", e.stored, "J"));
  R2I2_CALL(r2i2_summary_number(sm, "electrothermal.energy.convection", e.convection, "J"));
  R2I2_CALL(r2i2_summary_number(sm, "electrothermal.energy.radiation", e.radiation, "J"));
  R2I2_CALL(r2i2_summary_number(sm, "electrothermal.energy.edge", e.edge, "J"));
  R2I2_CALL(r2i2_summary_number(sm, "electrothermal.energy.balance_error", e.input > 0 ? err / e.input : err,
                                e.input > 0 ? "1" : "J"));
  long steps, nf, nj;
  et_integrator_stats(s->et, &steps, &nf, &nj);
  if (s->cv_saved_valid) {
    steps = s->cv_saved[0];
    nf = s->cv_saved[1];
    nj = s->cv_saved[2];
  }
  R2I2_CALL(r2i2_summary_int(sm, "electrothermal.solver.steps", steps));
  R2I2_CALL(r2i2_summary_int(sm, "electrothermal.solver.rhs_evaluations", nf));
  R2I2_CALL(r2i2_summary_int(sm, "electrothermal.solver.jacobian_evaluations", nj));
  R2I2_CALL(r2i2_summary_int(sm, "electrothermal.solver.current_solves", s->et->resolves));
  r2i2_log_info(r2i2_scene_log(scene),
                "electrothermal: energy in %.4g J = stored %.4g + convection %.4g + radiation %.4g + edge %.4g J "
                "(balance error %.2e); %ld steps, %ld current solves",
                e.input, e.stored, e.convection, e.radiation, e.edge, e.input > 0 ? err / e.input : err, steps,
                s->et->resolves);
  R2I2_CALL(r2i2_csv_close(&s->csv));
  R2I2_CALL(r2i2_csv_close(&s->pcsv));
  R2I2_CALL(write_plot(s));
  return 0;
}

static void destroy(void **content)
{
  if (!content || !*content)
    return;
  et_scene *s = *content;
  r2i2_et_destroy(&s->et);
  r2i2_csv_close(&s->csv);
  r2i2_csv_close(&s->pcsv);
  free(s->row);
  free(s->ptri);
  free(s->pbary);
  free(s->pend);
  free(s->pmax);
  free(s->prow);
  free(s->ht);
  free(s->htmax);
  free(s->hstage);
  free(s->peak);
  free(s->heat_up);
  free(s->cool_down);
  free(s->start_tmax);
  free(s->stage_steps);
  free(s->stage_solves);
  free(s->event_time);
  free(s->ran);
  free(s->cand);
  free(s);
  *content = NULL;
}

/* Checkpoint at a stage boundary: the model's state (temperatures and energy integrals,
 * stored-heat bookkeeping, sampling clock, heater conductances and drives) and the
 * outputs gathered so far (T_max history, per-stage peaks and crossing times, how far
 * electrothermal.csv got). The next stage begins with a fresh CVODE start from the state
 * as it does in a run never stopped. */
static int put_ints(r2i2_ckpt_out *o, const int *v, size_t n)
{
  R2I2_CALL(r2i2_ckpt_put_i64(o, (int64_t)n));
  return r2i2_ckpt_put(o, v, n * sizeof *v);
}

static int get_ints(r2i2_ckpt_in *in, int *v, size_t n, const char *what)
{
  int64_t c;
  R2I2_CALL(r2i2_ckpt_get_i64(in, &c, what));
  R2I2_CHECK(c == (int64_t)n, R2I2_CASE, "checkpoint '%s': %s has %lld values, this run %zu", in->file, what,
             (long long)c, n);
  return r2i2_ckpt_get(in, v, n * sizeof *v, what);
}

static int et_ckpt_write(r2i2_scene *scene, void *content, r2i2_ckpt_out *o)
{
  et_scene *s = content;
  r2i2_et *et = s->et;
  int ns = r2i2_scene_case(scene)->nstages;
  long off = 0;
  R2I2_CALL(r2i2_csv_offset(s->csv, &off));
  R2I2_CALL(r2i2_ckpt_put_doubles(o, et->y, (size_t)et->neq));
  R2I2_CALL(r2i2_ckpt_put_doubles(o, et->ys, (size_t)et->neq)); /* the last sample's state: the energies read it */
  R2I2_CALL(r2i2_ckpt_put_doubles(o, et->temperature, (size_t)et->nnodes));
  R2I2_CALL(r2i2_ckpt_put_doubles(o, et->joule, (size_t)et->ntri));
  double v[18] = {et->stored_stage0, et->stored_prev, et->stage, et->t, et->event_fired, et->t_sample,
                  et->t_last_sample, (double)et->resolves, et->energy_prev[0], et->energy_prev[1],
                  et->energy_prev[2], et->energy_prev[3], (double)et->stat_prev[0], (double)et->stat_prev[1],
                  (double)et->stat_prev[2], (double)et->resolves_stage0, et->cross_up, et->cross_down};
  R2I2_CALL(r2i2_ckpt_put(o, v, sizeof v));
  for (int h = 0; h < et->nh; ++h) {
    const et_heater *H = &et->heaters[h];
    R2I2_CALL(r2i2_ckpt_put_doubles(o, H->sigma, (size_t)H->nq * (size_t)H->ne));
    R2I2_CALL(r2i2_ckpt_put_doubles(o, H->q_unit, (size_t)H->ne));
    if (H->pw)
      R2I2_CALL(r2i2_ckpt_put_doubles(o, H->pw, 6 * (size_t)H->ne));
    double hv[6] = {H->r_unit, H->joule_unit, H->voltage, H->current, H->power, H->r_squares};
    R2I2_CALL(r2i2_ckpt_put(o, hv, sizeof hv));
  }
  double sv[6] = {(double)s->nsample_stage, s->cur_stage, s->nhist, s->last_t, s->last_tmax, s->last_field_t};
  R2I2_CALL(r2i2_ckpt_put(o, sv, sizeof sv));
  R2I2_CALL(r2i2_ckpt_put_doubles(o, s->ht, (size_t)s->nhist));
  R2I2_CALL(r2i2_ckpt_put_doubles(o, s->htmax, (size_t)s->nhist));
  R2I2_CALL(put_ints(o, s->hstage, (size_t)s->nhist));
  const double *per[7] = {s->peak, s->heat_up, s->cool_down, s->start_tmax, s->stage_steps, s->stage_solves, s->event_time};
  for (int k = 0; k < 7; ++k)
    R2I2_CALL(r2i2_ckpt_put_doubles(o, per[k], (size_t)ns));
  R2I2_CALL(put_ints(o, s->ran, (size_t)ns));
  long cs[3];
  et_integrator_stats(et, &cs[0], &cs[1], &cs[2]);
  if (s->cv_saved_valid)
    memcpy(cs, s->cv_saved, sizeof cs);
  for (int k = 0; k < 3; ++k)
    R2I2_CALL(r2i2_ckpt_put_i64(o, cs[k]));
  R2I2_CALL(r2i2_ckpt_put_i64(o, off));
  if (s->np == 0) /* a case without probes writes what it always did */
    return 0;
  long poff = 0;
  R2I2_CALL(r2i2_csv_offset(s->pcsv, &poff));
  R2I2_CALL(r2i2_ckpt_put_doubles(o, s->pend, (size_t)ns * (size_t)s->np));
  R2I2_CALL(r2i2_ckpt_put_doubles(o, s->pmax, (size_t)ns * (size_t)s->np));
  return r2i2_ckpt_put_i64(o, poff);
}

static int et_ckpt_read(r2i2_scene *scene, void *content, r2i2_ckpt_in *in)
{
  et_scene *s = content;
  r2i2_et *et = s->et;
  int ns = r2i2_scene_case(scene)->nstages;
  R2I2_CALL(r2i2_ckpt_get_doubles(in, et->y, (size_t)et->neq, "the electrothermal state"));
  R2I2_CALL(r2i2_ckpt_get_doubles(in, et->ys, (size_t)et->neq, "the electrothermal state at the last sample"));
  R2I2_CALL(r2i2_ckpt_get_doubles(in, et->temperature, (size_t)et->nnodes, "the temperatures"));
  R2I2_CALL(r2i2_ckpt_get_doubles(in, et->joule, (size_t)et->ntri, "the Joule heat"));
  double v[18];
  R2I2_CALL(r2i2_ckpt_get(in, v, sizeof v, "the electrothermal clock"));
  for (int k = 0; k < ET_NENERGY; ++k)
    et->energy_prev[k] = v[8 + k];
  for (int k = 0; k < 3; ++k)
    et->stat_prev[k] = (long)v[12 + k];
  et->resolves_stage0 = (long)v[15];
  et->cross_up = v[16];
  et->cross_down = v[17];
  et->stored_stage0 = v[0];
  et->stored_prev = v[1];
  et->stage = (int)v[2];
  if (et->stage >= 0) { /* the laminate's coefficients of that stage (its pressure, its prescribed seals), which
                         * the stored heat and the next steps read */
    R2I2_CHECK(et->stage < ns, R2I2_CASE, "checkpoint '%s': electrothermal stage %d of %d", in->file, et->stage, ns);
    et_sheet_coefficients(et, et->stage);
    et_lumped_constants(et);
  }
  et->t = v[3];
  et->event_fired = (int)v[4];
  et->t_sample = v[5];
  et->t_last_sample = v[6];
  et->resolves = (long)v[7];
  for (int h = 0; h < et->nh; ++h) {
    et_heater *H = &et->heaters[h];
    R2I2_CALL(r2i2_ckpt_get_doubles(in, H->sigma, (size_t)H->nq * (size_t)H->ne, "a heater's conductances"));
    R2I2_CALL(r2i2_ckpt_get_doubles(in, H->q_unit, (size_t)H->ne, "a heater's Joule heat"));
    if (H->pw)
      R2I2_CALL(r2i2_ckpt_get_doubles(in, H->pw, 6 * (size_t)H->ne, "a heater's P2 Joule weights"));
    double hv[6];
    R2I2_CALL(r2i2_ckpt_get(in, hv, sizeof hv, "a heater's drive"));
    H->r_unit = hv[0];
    H->joule_unit = hv[1];
    H->voltage = hv[2];
    H->current = hv[3];
    H->power = hv[4];
    H->r_squares = hv[5];
  }
  double sv[6];
  R2I2_CALL(r2i2_ckpt_get(in, sv, sizeof sv, "the electrothermal outputs"));
  R2I2_CHECK(sv[2] >= 0 && sv[2] < 1e9, R2I2_CASE, "checkpoint '%s': a history of %g samples", in->file, sv[2]);
  s->nsample_stage = (long)sv[0];
  s->cur_stage = (int)sv[1];
  int nh = (int)sv[2];
  s->last_t = sv[3];
  s->last_tmax = sv[4];
  s->last_field_t = sv[5];
  if (nh > s->caphist) {
    double *a = realloc(s->ht, (size_t)nh * sizeof *a);
    if (a)
      s->ht = a;
    double *b = realloc(s->htmax, (size_t)nh * sizeof *b);
    if (b)
      s->htmax = b;
    int *d = realloc(s->hstage, (size_t)nh * sizeof *d);
    if (d)
      s->hstage = d;
    R2I2_CHECK(a && b && d, R2I2_MEMORY, "cannot allocate a temperature history of %d samples", nh);
    s->caphist = nh;
  }
  s->nhist = nh;
  R2I2_CALL(r2i2_ckpt_get_doubles(in, s->ht, (size_t)nh, "the T_max history"));
  R2I2_CALL(r2i2_ckpt_get_doubles(in, s->htmax, (size_t)nh, "the T_max history"));
  R2I2_CALL(get_ints(in, s->hstage, (size_t)nh, "the T_max history"));
  double *per[7] = {s->peak, s->heat_up, s->cool_down, s->start_tmax, s->stage_steps, s->stage_solves, s->event_time};
  for (int k = 0; k < 7; ++k)
    R2I2_CALL(r2i2_ckpt_get_doubles(in, per[k], (size_t)ns, "the per-stage results"));
  R2I2_CALL(get_ints(in, s->ran, (size_t)ns, "the per-stage results"));
  for (int k = 0; k < 3; ++k) {
    int64_t c;
    R2I2_CALL(r2i2_ckpt_get_i64(in, &c, "the integrator counts"));
    s->cv_saved[k] = (long)c;
    et->stat_prev[k] = (long)c; /* the integrator starts afresh: the totals so far are all in the past */
  }
  s->cv_saved_valid = 1;
  int64_t off;
  R2I2_CALL(r2i2_ckpt_get_i64(in, &off, "the electrothermal CSV"));
  char from[1200];
  R2I2_CALL(r2i2_csv_resume(s->csv, r2i2_scene_restart_path(scene, "electrothermal.csv", from, sizeof from), (long)off));
  if (s->np == 0)
    return 0;
  R2I2_CALL(r2i2_ckpt_get_doubles(in, s->pend, (size_t)ns * (size_t)s->np, "the probes' stage ends"));
  R2I2_CALL(r2i2_ckpt_get_doubles(in, s->pmax, (size_t)ns * (size_t)s->np, "the probes' maxima"));
  int64_t poff;
  R2I2_CALL(r2i2_ckpt_get_i64(in, &poff, "the probes CSV"));
  return r2i2_csv_resume(s->pcsv, r2i2_scene_restart_path(scene, "probes.csv", from, sizeof from), (long)poff);
}

const r2i2_physics_ops r2i2_electrothermal_ops = {
    .name = "electrothermal",
    .summary = "Joule heating in the heater fabric and heat flow in the laminate",
    .plan = r2i2_et_plan,
    .setup = setup,
    .advance = advance,
    .write = write,
    .destroy = destroy,
    .checkpoint_write = et_ckpt_write,
    .checkpoint_read = et_ckpt_read,
};
