/* r2i2 — a run's transitions and its timeline figure (scene/transitions.h). */
#include "scene/transitions.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "io/csv.h"
#include "plot/plot.h"

typedef enum { TR_FORMATION, TR_RELEASE } tr_kind;

static const char *const tr_kind_name[2] = {"formation", "release"};
static const char *const tr_event_name[2] = {"set", "released"};

typedef struct {
  tr_kind kind;
  int ordinal;                 /* 1, 2, ... within its kind, in time order */
  double command, event, settled; /* case time, s; NAN: none */
  int command_stage, settle_stage; /* -1: none */
  char note[320];              /* why settled (or the event) is null */
} transition;

typedef struct {
  double start, end;           /* s; NAN when the stage did not run */
} stage_span;

/* ---------------------------------------------------------------- what the run recorded */

/* stages.STAGE.LEAF of the summary, NAN when it has none. */
static double stage_number(const r2i2_summary *sm, const char *stage, const char *leaf)
{
  char key[400];
  double v = NAN;
  snprintf(key, sizeof key, "stages.%s.%s", stage, leaf);
  if (!r2i2_summary_get_number(sm, key, &v))
    v = NAN;
  return v;
}

static void read_spans(r2i2_scene *s, stage_span *sp)
{
  const r2i2_case *c = r2i2_scene_case(s);
  const r2i2_summary *sm = r2i2_scene_summary(s);
  for (int k = 0; k < c->nstages; ++k) {
    sp[k].start = stage_number(sm, c->stages[k].name, "start");
    sp[k].end = stage_number(sm, c->stages[k].name, "end");
  }
}

/* The seal's formations and releases (seal.formations.*, seal.releases.*), merged in time
 * order into a malloc'd list; *n 0 (and *out NULL) when the seal recorded none. */
static int read_transitions(r2i2_scene *s, transition **out, int *n)
{
  const r2i2_summary *sm = r2i2_scene_summary(s);
  static const char *const on_key[2] = {"seal.formations.power_on", "seal.releases.power_on"};
  static const char *const ev_key[2] = {"seal.formations.set", "seal.releases.released"};
  int cnt[2] = {0, 0};
  *out = NULL;
  *n = 0;
  double none;
  for (int k = 0; k < 2; ++k)
    if (!r2i2_summary_get_array(sm, on_key[k], 0, &none, &cnt[k]))
      cnt[k] = 0;
  int total = cnt[0] + cnt[1];
  if (total == 0)
    return 0;
  transition *tr = calloc((size_t)total, sizeof *tr);
  double *on = malloc((size_t)total * sizeof *on), *ev = malloc((size_t)total * sizeof *ev);
  int rc = 0, m = 0;
  R2I2_CHECK_GOTO(rc, done, tr && on && ev, R2I2_MEMORY, "cannot allocate %d transitions", total);
  for (int k = 0; k < 2; ++k) {
    int a = 0, b = 0;
    r2i2_summary_get_array(sm, on_key[k], cnt[k], on, &a);
    if (!r2i2_summary_get_array(sm, ev_key[k], cnt[k], ev, &b) || b != a)
      for (int i = 0; i < cnt[k]; ++i)
        ev[i] = NAN;
    for (int i = 0; i < cnt[k]; ++i)
      tr[m++] = (transition){(tr_kind)k, i + 1, on[i], ev[i], NAN, -1, -1, ""};
  }
  for (int i = 1; i < m; ++i) /* insertion sort by command time: a handful of entries */
    for (int j = i; j > 0 && tr[j].command < tr[j - 1].command; --j) {
      transition t = tr[j];
      tr[j] = tr[j - 1];
      tr[j - 1] = t;
    }
  *out = tr;
  *n = m;
  tr = NULL;
done:
  free(tr);
  free(on);
  free(ev);
  return rc;
}

/* The stage whose start is t (the seal times a power-on at its stage's start), -1 if none. */
static int stage_starting_at(const stage_span *sp, int nstages, double t)
{
  int best = -1;
  double gap = INFINITY;
  for (int k = 0; k < nstages; ++k)
    if (isfinite(sp[k].start) && fabs(sp[k].start - t) < gap) {
      gap = fabs(sp[k].start - t);
      best = k;
    }
  return gap <= 1e-9 * fmax(1.0, fabs(t)) ? best : -1;
}

/* The membrane stage in which the new shape settled: the first stage that runs the
 * membrane at a positive pressure, ends at or after the seal event and starts before
 * the next transition's command (a later one would show that transition's shape);
 * settled is its end when the membrane converged there. Otherwise the note says why not. */
static void find_settling(r2i2_scene *s, const stage_span *sp, transition *t, double next_command)
{
  const r2i2_case *c = r2i2_scene_case(s);
  const r2i2_summary *sm = r2i2_scene_summary(s);
  if (isnan(t->event)) {
    snprintf(t->note, sizeof t->note, "the seal was not %s %s", tr_event_name[t->kind],
             isfinite(next_command) ? "before the next transition's command" : "when the run ended");
    return;
  }
  for (int k = 0; k < c->nstages; ++k) {
    if (!isfinite(sp[k].end) || sp[k].end < t->event || !(c->stages[k].pressure > 0) ||
        !r2i2_scene_runs(s, k, R2I2_PHYS_MEMBRANE))
      continue;
    if (!(sp[k].start < next_command))
      break;
    const char *name = c->stages[k].name;
    double converged = stage_number(sm, name, "membrane.converged");
    t->settle_stage = k;
    if (converged == 1.0)
      t->settled = sp[k].end;
    else
      snprintf(t->note, sizeof t->note, "stage '%s' ended before the membrane came to rest (residual %.3g, "
               "kinetic/internal energy %.3g; tolerances %.3g, %.3g)", name,
               stage_number(sm, name, "membrane.residual"),
               stage_number(sm, name, "membrane.energy_ratio"), c->solver.membrane.residual_tol,
               c->solver.membrane.energy_tol);
    return;
  }
  snprintf(t->note, sizeof t->note, "no stage after the seal was %s runs the membrane at a positive pressure %s, "
           "so the new shape is not simulated", tr_event_name[t->kind],
           isfinite(next_command) ? "before the next transition's command" : "before the run ended");
}

/* ---------------------------------------------------------------- the commands */

static const char *drive_unit(r2i2_drive_kind k)
{
  return k == R2I2_DRIVE_POWER ? "W" : k == R2I2_DRIVE_VOLTAGE ? "V" : "A";
}

/* What the schedule switched at the start of stage k (against the stage before it, or
 * against rest, heaters off at 0 Pa, for the first): heaters on, off or to another
 * drive, and with_pressure the pressure changed; "" when nothing. */
static void stage_commands(const r2i2_case *c, int k, int with_pressure, char *buf, size_t n)
{
  buf[0] = '\0';
  size_t len = 0;
  for (int h = 0; h < c->layout.nheaters && len < n; ++h) {
    const r2i2_drive *d = &c->stages[k].drive[h];
    r2i2_drive prev = k > 0 ? c->stages[k - 1].drive[h] : (r2i2_drive){R2I2_DRIVE_OFF, 0};
    const char *name = c->layout.heaters[h].name;
    int w = 0;
    if (d->kind == prev.kind && (d->kind == R2I2_DRIVE_OFF || d->value == prev.value))
      continue;
    if (prev.kind == R2I2_DRIVE_OFF)
      w = snprintf(buf + len, n - len, "%s%s on (%.4g %s)", len ? ", " : "", name, d->value, drive_unit(d->kind));
    else if (d->kind == R2I2_DRIVE_OFF)
      w = snprintf(buf + len, n - len, "%s%s off", len ? ", " : "", name);
    else
      w = snprintf(buf + len, n - len, "%s%s %.4g %s -> %.4g %s", len ? ", " : "", name, prev.value,
                   drive_unit(prev.kind), d->value, drive_unit(d->kind));
    len += w > 0 ? (size_t)w : 0;
  }
  double p0 = k > 0 ? c->stages[k - 1].pressure : 0.0, p1 = c->stages[k].pressure;
  if (with_pressure && p1 != p0 && len < n)
    snprintf(buf + len, n - len, "%spressure %.4g kPa -> %.4g kPa", len ? ", " : "", 1e-3 * p0, 1e-3 * p1);
}

/* Every command from the transition's stage through the last stage it spans: "T s:
 * WHAT ('STAGE'); ...". */
static void command_list(r2i2_scene *s, const stage_span *sp, const transition *t, int last, char *buf, size_t n)
{
  const r2i2_case *c = r2i2_scene_case(s);
  size_t len = 0;
  buf[0] = '\0';
  for (int k = t->command_stage; k >= 0 && k <= last && len < n; ++k) {
    char what[400];
    stage_commands(c, k, 1, what, sizeof what);
    if (!what[0])
      continue;
    int w = snprintf(buf + len, n - len, "%s%.6g s: %s ('%s')", len ? "; " : "", sp[k].start, what,
                     c->stages[k].name);
    len += w > 0 ? (size_t)w : 0;
  }
}

/* How the settling stage's membrane came to rest, and what settled_time is not. */
static void settling_criterion(r2i2_scene *s, const stage_span *sp, const transition *t, char *buf, size_t n)
{
  const r2i2_case *c = r2i2_scene_case(s);
  const r2i2_summary *sm = r2i2_scene_summary(s);
  const r2i2_membrane_settings *ms = &c->solver.membrane;
  static const char pseudo[] =
      "The sheets' dynamics is not simulated in real time: the membrane solves each stage for its equilibrium, by "
      "dynamic relaxation in a mass-scaled pseudo-time or by Newton on the energy, so mechanical settling in real "
      "time is not simulated and settled_time is the case time at which that stage ended";
  if (t->settle_stage < 0) {
    snprintf(buf, n, "none: %s. %s.", t->note, pseudo);
    return;
  }
  const char *name = c->stages[t->settle_stage].name, *method = "explicit";
  char key[400];
  snprintf(key, sizeof key, "stages.%s.membrane.method", name);
  if (!r2i2_summary_get_string(sm, key, &method))
    method = "explicit";
  double res = stage_number(sm, name, "membrane.residual");
  double er = stage_number(sm, name, "membrane.energy_ratio");
  double stable = stage_number(sm, name, "membrane.stable");
  char rest[600], cert[200] = "", span[300];
  if (!strcmp(method, "quasistatic"))
    snprintf(rest, sizeof rest, "Newton on the energy converged in stage '%s': |grad Pi| <= %.3g |p| A (the smaller "
             "of 1e-8 and solver.membrane.residual_tol; reached %.3g)", name, fmin(1e-8, ms->residual_tol), res);
  else if (!strcmp(method, "explicit_then_quasistatic"))
    snprintf(rest, sizeof rest, "in stage '%s' the explicit relaxation came near rest (residual and kinetic/internal "
             "energy below solver.membrane.handoff_tol = %.3g) and Newton on the energy converged from there "
             "(|grad Pi| <= %.3g |p| A; reached %.3g)", name, ms->handoff_tol, fmin(1e-8, ms->residual_tol), res);
  else
    snprintf(rest, sizeof rest, "the explicit dynamic relaxation came to rest in stage '%s': residual |f| / (|p| A) "
             "below solver.membrane.residual_tol = %.3g and kinetic/internal energy below "
             "solver.membrane.energy_tol = %.3g (reached %.3g and %.3g)", name, ms->residual_tol, ms->energy_tol, res,
             er);
  if (isfinite(stable))
    snprintf(cert, sizeof cert, "; stability certificate: %s", stable == 1.0 ? "a stable minimum (the Hessian "
             "factors as LL^T)" : "NOT a stable minimum (the Hessian does not factor as LL^T)");
  double dt = sp[t->settle_stage].end - sp[t->settle_stage].start;
  double fill = stage_number(sm, name, "membrane.fill.time");
  if (isfinite(fill)) /* a stage fed through its supply's tube lasts the fill: real time */
    snprintf(span, sizeof span, "the stage's %.4g s on the clock are the chamber's fill through the supply's tube "
             "to 0.99 of its pressure (stages.%s.membrane.fill), real time; only the sheets' own motion is not on it",
             dt, name);
  else if (r2i2_scene_coupled(s, t->settle_stage, R2I2_PHYS_MEMBRANE))
    snprintf(span, sizeof span, "the stage's %.4g s are the macro-steps of the physics it couples; each "
             "relaxation's own pseudo-time is not on the clock", dt);
  else
    snprintf(span, sizeof span, "the stage's %.4g ms on the clock are %s, not seconds of real motion", 1e3 * dt,
             !strcmp(method, "quasistatic") ? "Newton's load ramp (solver.membrane.ramp_time)"
             : !strcmp(method, "explicit") ? "the relaxation's pseudo-time"
                                           : "the explicit relaxation's pseudo-time up to the hand-off");
  const char *bound = c->stages[t->settle_stage].until == R2I2_UNTIL_CONVERGED
                          ? ""
                          : " (it ran for its duration, not until: converged, so the shape had come to rest by then "
                            "at the latest)";
  snprintf(buf, n, "%s%s. %s%s; %s.", rest, cert, pseudo, bound, span);
}

/* ---------------------------------------------------------------- summary.json */

static const char *tr_key(char *key, size_t n, const char *base, const char *leaf)
{
  snprintf(key, n, "%s.%s", base, leaf);
  return key;
}

/* transitions.NAME.*: what commanded it and when, the seal event, the settled shape and
 * the durations from the command; commands lists every switch up to last_stage. */
static int write_one(r2i2_scene *s, const stage_span *sp, const transition *t, int last_stage)
{
  const r2i2_case *c = r2i2_scene_case(s);
  r2i2_summary *sm = r2i2_scene_summary(s);
  char base[96], key[160], text[2400], what[400];
  snprintf(base, sizeof base, "transitions.%s_%d", tr_kind_name[t->kind], t->ordinal);
  R2I2_CALL(r2i2_summary_string(sm, tr_key(key, sizeof key, base, "kind"), tr_kind_name[t->kind]));
  what[0] = '\0';
  if (t->command_stage >= 0)
    stage_commands(c, t->command_stage, 0, what, sizeof what);
  snprintf(text, sizeof text, "%s %s (%.4g kPa)", what[0] ? what : "heaters on",
           t->kind == TR_FORMATION ? "under vacuum" : "while inflated",
           t->command_stage >= 0 ? 1e-3 * c->stages[t->command_stage].pressure : NAN);
  R2I2_CALL(r2i2_summary_string(sm, tr_key(key, sizeof key, base, "command"), text));
  R2I2_CALL(r2i2_summary_string(sm, tr_key(key, sizeof key, base, "command_stage"),
                                t->command_stage >= 0 ? c->stages[t->command_stage].name : NULL));
  R2I2_CALL(r2i2_summary_number(sm, tr_key(key, sizeof key, base, "command_time"), t->command, "s"));
  R2I2_CALL(r2i2_summary_string(sm, tr_key(key, sizeof key, base, "seal_event"), tr_event_name[t->kind]));
  R2I2_CALL(r2i2_summary_number(sm, tr_key(key, sizeof key, base, "seal_event_time"), t->event, "s"));
  R2I2_CALL(r2i2_summary_number(sm, tr_key(key, sizeof key, base, "settled_time"), t->settled, "s"));
  R2I2_CALL(r2i2_summary_string(sm, tr_key(key, sizeof key, base, "settled_stage"),
                                t->settle_stage >= 0 ? c->stages[t->settle_stage].name : NULL));
  if (isnan(t->settled))
    R2I2_CALL(r2i2_summary_string(sm, tr_key(key, sizeof key, base, "settled_note"), t->note));
  R2I2_CALL(r2i2_summary_number(sm, tr_key(key, sizeof key, base, "command_to_seal_event"), t->event - t->command, "s"));
  R2I2_CALL(r2i2_summary_number(sm, tr_key(key, sizeof key, base, "command_to_settled"), t->settled - t->command, "s"));
  command_list(s, sp, t, t->settle_stage >= 0 ? t->settle_stage : last_stage, text, sizeof text);
  R2I2_CALL(r2i2_summary_string(sm, tr_key(key, sizeof key, base, "commands"), text));
  settling_criterion(s, sp, t, text, sizeof text);
  R2I2_CALL(r2i2_summary_string(sm, tr_key(key, sizeof key, base, "settling_criterion"), text));
  return 0;
}

/* ---------------------------------------------------------------- timeline.png */

enum { TL_PANELS = 5 };

/* The figure's data, freed in one place. */
typedef struct {
  r2i2_plot_band *bands;
  r2i2_plot_span *spans;
  char (*span_label)[160];
  r2i2_series *series;         /* per heater power, temperature, degree; then angle, volume */
  double *et_t, *et_v;         /* electrothermal.csv: time, power per heater (column-major) */
  double *sl_t, *sl_v;         /* seal.csv: time, then temperature and degree per heater */
  int et_n, sl_n;
  double *m_t, *m_angle, *m_volume; /* membrane stage ends */
  int m_n, m_angles;
} timeline;

static void timeline_free(timeline *tl)
{
  free(tl->bands);
  free(tl->spans);
  free(tl->span_label);
  free(tl->series);
  free(tl->et_t);
  free(tl->et_v);
  free(tl->sl_t);
  free(tl->sl_v);
  free(tl->m_t);
  free(tl->m_angle);
  free(tl->m_volume);
}

/* Columns "time" and HEATER.SUFFIX of each heater (for each suffix) of results/FILE into
 * *t (rows) and *v (column after column, value * scale + offset); *n = 0 when the run has
 * no such file or column (that physics did not run). */
static int read_series(r2i2_scene *s, const char *file, int nsuffix, const char *const *suffix,
                       const double *scale, const double *offset, double **t, double **v, int *n)
{
  const r2i2_case *c = r2i2_scene_case(s);
  int nh = c->layout.nheaters, ncols = 1 + nsuffix * nh, rc = 0;
  char path[1200], (*buf)[160] = calloc((size_t)ncols, sizeof *buf);
  const char **names = calloc((size_t)ncols, sizeof *names);
  r2i2_csv_columns cols = {0};
  *n = 0;
  R2I2_CHECK_GOTO(rc, done, buf && names, R2I2_MEMORY, "cannot read %s", file);
  names[0] = "time";
  for (int j = 0; j < nsuffix; ++j)
    for (int h = 0; h < nh; ++h) {
      snprintf(buf[1 + j * nh + h], sizeof buf[0], "%s.%s", c->layout.heaters[h].name, suffix[j]);
      names[1 + j * nh + h] = buf[1 + j * nh + h];
    }
  rc = r2i2_csv_read_columns(r2i2_scene_path(s, file, path, sizeof path), ncols, names, &cols);
  if (rc == R2I2_MISSING) { /* not written by this run: no panel from it */
    r2i2_error_clear();
    rc = 0;
    goto done;
  }
  R2I2_CALL_GOTO(rc, done, rc);
  int m = cols.nrows;
  *t = malloc(((size_t)m + 1) * sizeof **t);
  *v = malloc(((size_t)m * (ncols - 1) + 1) * sizeof **v);
  R2I2_CHECK_GOTO(rc, done, *t && *v, R2I2_MEMORY, "cannot hold %d rows of %s", m, file);
  for (int i = 0; i < m; ++i) {
    (*t)[i] = cols.v[(size_t)i * ncols];
    for (int j = 1; j < ncols; ++j)
      (*v)[(size_t)(j - 1) * m + i] = cols.v[(size_t)i * ncols + j] * scale[(j - 1) / nh] + offset[(j - 1) / nh];
  }
  *n = m;
done:
  r2i2_csv_columns_free(&cols);
  free(buf);
  free(names);
  return rc;
}

static int write_timeline(r2i2_scene *s, const stage_span *sp, const transition *tr, int ntr)
{
  const r2i2_case *c = r2i2_scene_case(s);
  const r2i2_summary *sm = r2i2_scene_summary(s);
  int nh = c->layout.nheaters, ns = c->nstages, rc = 0;
  timeline tl = {0};
  tl.bands = calloc((size_t)ns + 1, sizeof *tl.bands);
  tl.spans = calloc((size_t)ntr + 1, sizeof *tl.spans);
  tl.span_label = calloc((size_t)ntr + 1, sizeof *tl.span_label);
  tl.series = calloc(3 * (size_t)nh + 2, sizeof *tl.series);
  tl.m_t = calloc((size_t)ns + 1, sizeof *tl.m_t);
  tl.m_angle = calloc((size_t)ns + 1, sizeof *tl.m_angle);
  tl.m_volume = calloc((size_t)ns + 1, sizeof *tl.m_volume);
  R2I2_CHECK_GOTO(rc, done, tl.bands && tl.spans && tl.span_label && tl.series && tl.m_t && tl.m_angle && tl.m_volume,
                  R2I2_MEMORY, "cannot allocate the timeline of %d stages", ns);
  int nb = 0;
  for (int k = 0; k < ns; ++k)
    if (isfinite(sp[k].start) && isfinite(sp[k].end))
      tl.bands[nb++] = (r2i2_plot_band){sp[k].start, sp[k].end, c->stages[k].name};
  for (int i = 0; i < ntr; ++i) {
    const transition *t = &tr[i];
    char *lab = tl.span_label[i];
    size_t n = sizeof tl.span_label[i];
    if (isnan(t->event))
      snprintf(lab, n, "%s %d: not %s", tr_kind_name[t->kind], t->ordinal, tr_event_name[t->kind]);
    else if (isnan(t->settled))
      snprintf(lab, n, "%s %d: %s after %.2f s, shape not settled", tr_kind_name[t->kind], t->ordinal,
               tr_event_name[t->kind], t->event - t->command);
    else
      snprintf(lab, n, "%s %d: %s after %.2f s, shape settled after %.2f s", tr_kind_name[t->kind], t->ordinal,
               tr_event_name[t->kind], t->event - t->command, t->settled - t->command);
    tl.spans[i] = (r2i2_plot_span){t->command, t->event, t->settled, lab};
  }
  /* the membrane's shape at the end of each stage it ran in */
  for (int k = 0; k < ns; ++k) {
    if (!r2i2_scene_runs(s, k, R2I2_PHYS_MEMBRANE) || !isfinite(sp[k].end))
      continue;
    tl.m_t[tl.m_n] = sp[k].end;
    tl.m_angle[tl.m_n] = stage_number(sm, c->stages[k].name, "membrane.bend_angle.included");
    tl.m_volume[tl.m_n] = 1e6 * stage_number(sm, c->stages[k].name, "membrane.volume");
    tl.m_angles += isfinite(tl.m_angle[tl.m_n]);
    tl.m_n++;
  }
  static const char *const et_cols[1] = {"power"};
  static const char *const seal_cols[2] = {"temperature_max", "degree_mean"};
  R2I2_CALL_GOTO(rc, done, read_series(s, "electrothermal.csv", 1, et_cols, (const double[]){1.0},
                                       (const double[]){0.0}, &tl.et_t, &tl.et_v, &tl.et_n));
  R2I2_CALL_GOTO(rc, done, read_series(s, "seal.csv", 2, seal_cols, (const double[]){1.0, 1.0},
                                       (const double[]){-273.15, 0.0}, &tl.sl_t, &tl.sl_v, &tl.sl_n));
  r2i2_plot_panel panel[TL_PANELS];
  int np = 0, k = 0;
  const int named = nh > 1; /* heater names label the series only when there are several */
  if (tl.et_n > 0) {
    for (int h = 0; h < nh; ++h)
      tl.series[k + h] = (r2i2_series){tl.et_n, tl.et_t, tl.et_v + (size_t)h * tl.et_n,
                                       named ? c->layout.heaters[h].name : NULL, 0};
    panel[np++] = (r2i2_plot_panel){"heater power [W]", nh, tl.series + k, NAN, NAN, 1, 0, NAN, NULL, NULL, 0};
    k += nh;
  }
  double t_set = NAN;
  r2i2_summary_get_number(sm, "seal.set_temperature_full_bond", &t_set);
  char set_label[96];
  snprintf(set_label, sizeof set_label, "a full bond holds the peel load below %.1f \u00b0C", t_set - 273.15);
  if (tl.sl_n > 0) {
    for (int h = 0; h < nh; ++h)
      tl.series[k + h] = (r2i2_series){tl.sl_n, tl.sl_t, tl.sl_v + (size_t)h * tl.sl_n,
                                       named ? c->layout.heaters[h].name : NULL, 0};
    panel[np++] = (r2i2_plot_panel){"seal T_max [\u00b0C]", nh, tl.series + k, NAN, NAN, 0, 0,
                                    isfinite(t_set) ? t_set - 273.15 : NAN, set_label, NULL, 0};
    k += nh;
    for (int h = 0; h < nh; ++h)
      tl.series[k + h] = (r2i2_series){tl.sl_n, tl.sl_t, tl.sl_v + (size_t)(nh + h) * tl.sl_n,
                                       named ? c->layout.heaters[h].name : NULL, 0};
    panel[np++] = (r2i2_plot_panel){"bond degree [1]", nh, tl.series + k, 0.0, 1.0, 0, 0, NAN, NULL, NULL, 0};
    k += nh;
  }
  if (tl.m_angles > 0 && c->outputs[R2I2_OUT_BEND_ANGLE]) { /* a pillow's "bend angle" is no measure */
    tl.series[k] = (r2i2_series){tl.m_n, tl.m_t, tl.m_angle, NULL, 1};
    panel[np++] = (r2i2_plot_panel){"bend angle [\u00b0]", 1, tl.series + k++, NAN, NAN, 0, 1, NAN, NULL, "\u00b0", 4};
  }
  if (tl.m_n > 0) {
    tl.series[k] = (r2i2_series){tl.m_n, tl.m_t, tl.m_volume, NULL, 1};
    panel[np++] = (r2i2_plot_panel){"volume [cm\u00b3]", 1, tl.series + k++, NAN, NAN, 1, 1, NAN, NULL, " cm\u00b3", 3};
  }
  if (np == 0) {
    r2i2_log_warn(r2i2_scene_log(s), "transition_times: no physics recorded a series for timeline.png; not written");
    goto done;
  }
  char title[300], path[1200];
  snprintf(title, sizeof title, "%s: stages and transitions", c->name);
  r2i2_plot_stack_opts o = {title,
                            ntr ? "transitions from the command (tick) to the seal event (diamond) and the settled "
                                  "shape (arrowhead: its membrane stage at rest, in pseudo-time)"
                                : NULL,
                            "time [s]", 0, 0, nb, tl.bands, ntr, tl.spans};
  R2I2_CALL_GOTO(rc, done, r2i2_plot_stack(r2i2_scene_path(s, "timeline.png", path, sizeof path), &o, np, panel));
done:
  timeline_free(&tl);
  return rc;
}

/* ---------------------------------------------------------------- the entry point */

int r2i2_transitions_write(r2i2_scene *s)
{
  const r2i2_case *c = r2i2_scene_case(s);
  stage_span *sp = calloc((size_t)c->nstages + 1, sizeof *sp);
  transition *tr = NULL;
  int ntr = 0, rc = 0;
  R2I2_CHECK_GOTO(rc, done, sp, R2I2_MEMORY, "cannot allocate %d stage spans", c->nstages);
  read_spans(s, sp);
  R2I2_CALL_GOTO(rc, done, read_transitions(s, &tr, &ntr));
  for (int i = 0; i < ntr; ++i)
    tr[i].command_stage = stage_starting_at(sp, c->nstages, tr[i].command);
  for (int i = 0; i < ntr; ++i) {
    double next = i + 1 < ntr ? tr[i + 1].command : INFINITY;
    find_settling(s, sp, &tr[i], next);
    int last = c->nstages - 1; /* the commands listed: up to the settling stage or the next command */
    if (tr[i].settle_stage >= 0)
      last = tr[i].settle_stage;
    else if (i + 1 < ntr && tr[i + 1].command_stage > 0)
      last = tr[i + 1].command_stage - 1;
    R2I2_CALL_GOTO(rc, done, write_one(s, sp, &tr[i], last));
  }
  if (c->outputs[R2I2_OUT_TRANSITION_TIMES])
    R2I2_CALL_GOTO(rc, done, write_timeline(s, sp, tr, ntr));
done:
  free(sp);
  free(tr);
  return rc;
}
