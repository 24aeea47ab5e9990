/* r2i2 — the cool-down study: per drive value of the case's heater, the heat-up time,
 * the steady peak temperature and seal width, and the time to cool to a temperature.
 *
 * Two sweeps over the drive of the first heating stage:
 *   transient (CASE/study-cooldown/NNN): the schedule as written up to the cooling stage after
 *     the heating, that stage made `until: cooled` at the cool-down temperature, the
 *     points stopped before the first inflation after the heating;
 *   steady (CASE/study-cooldown-steady/NNN): the heating stage made `until: steady`, stopped
 *     after it (one Newton solve per point).
 * The cool-down temperature is the cooling stage's until_temperature when it has one
 * (the case or --set 'stages[K].until_temperature=60 degC' gives it), else the seal's set
 * temperature for a full bond under the case's peel load, else the flow onset. A point
 * that fails is marked in the table, the CSV and the plot with its reason, and the study
 * returns R2I2_NUMERIC after writing them when any point failed. */
#include "study/cooldown.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case/case.h"
#include "core/error.h"
#include "core/units.h"
#include "io/summary.h"
#include "law/bond.h"
#include "plot/plot.h"
#include "study/study.h"

enum { MAX_DRIVES = 64, NQ = 8 };

/* "1,3,5,7 W" (or V, or A): the values in SI and their kind, from the unit of each (a
 * value without a unit takes the last one's); all values must be of one kind. */
static int expand_drives(const char *text, double *si, r2i2_drive_kind *kind, char unit_out[8], int *count)
{
  char v[R2I2_STUDY_MAX_VALUES][R2I2_STUDY_VALUE_LEN];
  int k = 0;
  R2I2_CALL(r2i2_study_split_values("--power", text, "drives such as \"1,3,5 W\", \"0.5,1 V\" or \"2,3 A\"", v, &k));
  static const r2i2_quantity qs[3] = {R2I2_Q_POWER, R2I2_Q_VOLTAGE, R2I2_Q_CURRENT};
  static const r2i2_drive_kind ks[3] = {R2I2_DRIVE_POWER, R2I2_DRIVE_VOLTAGE, R2I2_DRIVE_CURRENT};
  static const char *const us[3] = {"W", "V", "A"};
  int which = -1;
  for (int i = 0; i < k; ++i) {
    int got = -1;
    for (int q = 0; q < 3 && got < 0; ++q)
      if (r2i2_quantity_parse(v[i], qs[q], &si[i]) == 0)
        got = q;
    r2i2_error_clear();
    R2I2_CHECK(got >= 0, R2I2_UNIT, "--power '%s': \"%s\" is not a power, voltage or current", text, v[i]);
    R2I2_CHECK(which < 0 || got == which, R2I2_USAGE, "--power '%s': \"%s\" is a %s, the others %ss: one kind of "
               "drive per study", text, v[i], got == 0 ? "power" : got == 1 ? "voltage" : "current",
               which == 0 ? "power" : which == 1 ? "voltage" : "current");
    R2I2_CHECK(si[i] > 0, R2I2_USAGE, "--power '%s': \"%s\" must be positive", text, v[i]);
    which = got;
  }
  *kind = ks[which];
  snprintf(unit_out, 8, "%s", us[which]);
  *count = k;
  return 0;
}

/* The reason a point failed: the `reason:` line its INCOMPLETE note holds. */
static void failure_reason(const char *case_dir, const char *folder, int k, int status, char *out, size_t n)
{
  char path[1400], line[2048];
  snprintf(path, sizeof path, "%s/%s/%03d/results.failed/INCOMPLETE", case_dir, folder, k);
  snprintf(out, n, "exit status %d (no INCOMPLETE note in %s/%03d/results.failed)", status, folder, k);
  FILE *f = fopen(path, "r");
  if (!f)
    return;
  while (fgets(line, sizeof line, f))
    if (!strncmp(line, "reason: ", 8)) {
      line[strcspn(line, "\n")] = 0;
      snprintf(out, n, "%.*s", (int)n - 1, line + 8);
      break;
    }
  fclose(f);
}

typedef struct {
  int heat, cool, heater;
  char heat_name[64], cool_name[64], heater_name[64], stop[96];
  double t_cool;             /* K */
  double cool_duration;      /* s: the cooling stage's longest */
  int keep_until;            /* the cooling stage ends on until: set (the seal decides): left as it is */
  char t_cool_from[320];     /* where it came from */
} cooldown_plan;

static int plan_study(const char *case_dir, const r2i2_sweep_opts *o, r2i2_log *log, cooldown_plan *p)
{
  memset(p, 0, sizeof *p);
  r2i2_case *c = NULL;
  R2I2_CALL(r2i2_case_load(case_dir, o->nsets, o->sets, log, &c));
  int rc = 0;
  p->heat = p->heater = -1;
  for (int s = 0; s < c->nstages && rc == 0; ++s)
    for (int h = 0; h < c->layout.nheaters; ++h)
      if (c->stages[s].drive[h].kind != R2I2_DRIVE_OFF) {
        if (p->heat < 0) {
          p->heat = s;
          p->heater = h;
        } else if (s == p->heat) {
          rc = r2i2_error_set(R2I2_CASE, __FILE__, __LINE__, __func__,
                              "%s: stage '%s' drives more than one heater; study cooldown varies one (use sweep)",
                              c->file, c->stages[s].name);
        }
      }
  if (rc == 0 && p->heat < 0)
    rc = r2i2_error_set(R2I2_CASE, __FILE__, __LINE__, __func__, "%s: no stage drives a heater: nothing to study",
                        c->file);
  if (rc == 0 && p->heat + 1 >= c->nstages)
    rc = r2i2_error_set(R2I2_CASE, __FILE__, __LINE__, __func__,
                        "%s: the heating stage '%s' is the last one; a cool-down study needs a stage after it",
                        c->file, c->stages[p->heat].name);
  if (rc == 0) {
    p->cool = p->heat + 1;
    const r2i2_stage *cs = &c->stages[p->cool];
    for (int h = 0; h < c->layout.nheaters && rc == 0; ++h)
      if (cs->drive[h].kind != R2I2_DRIVE_OFF)
        rc = r2i2_error_set(R2I2_CASE, __FILE__, __LINE__, __func__,
                            "%s: stage '%s' after the heating drives heater '%s'; the cool-down stage must be "
                            "unpowered", c->file, cs->name, c->layout.heaters[h].name);
  }
  if (rc == 0) {
    const r2i2_stage *cs = &c->stages[p->cool];
    snprintf(p->heat_name, sizeof p->heat_name, "%s", c->stages[p->heat].name);
    snprintf(p->cool_name, sizeof p->cool_name, "%s", cs->name);
    snprintf(p->heater_name, sizeof p->heater_name, "%s", c->layout.heaters[p->heater].name);
    p->cool_duration = cs->duration;
    r2i2_bond_params sp;
    double ts = NAN;
    if (r2i2_bond_params_from_case(c, &sp) == 0)
      ts = r2i2_bond_set_temperature(&sp, 1.0);
    r2i2_error_clear();
    p->keep_until = cs->until == R2I2_UNTIL_SET;
    if (cs->until == R2I2_UNTIL_COOLED) {
      p->t_cool = cs->until_temperature;
      snprintf(p->t_cool_from, sizeof p->t_cool_from, "stage '%s' until_temperature", cs->name);
    } else if (isfinite(ts)) {
      p->t_cool = ts;
      if (p->keep_until)
        snprintf(p->t_cool_from, sizeof p->t_cool_from, "stage '%s' ends on until: set, which the seal physics decides; "
                 "a full bond sets below this under the peel load %.4g J/m^2", cs->name, sp.load);
      else
        snprintf(p->t_cool_from, sizeof p->t_cool_from, "the seal's set temperature (full bond, peel load %.4g J/m^2)",
                 sp.load);
    } else {
      p->t_cool = r2i2_material_value(&c->materials[R2I2_CARD_BOND], R2I2_BOND_FLOW_ONSET);
      snprintf(p->t_cool_from, sizeof p->t_cool_from, "the bond's flow onset (the seal sets at no temperature of its "
               "peel table)");
    }
    /* the transition times are over once the laminate has cooled under vacuum: the
     * points stop before the first inflation after the heating */
    snprintf(p->stop, sizeof p->stop, "stop_after=%s", p->cool_name);
  }
  r2i2_case_destroy(&c);
  return rc;
}

/* One sweep over the drives: point k runs with sets[k] (after the options' sets). */
static int run_points(const char *case_dir, const r2i2_sweep_opts *o, const char *folder, int np,
                      char (*sets)[4][200], int nsets, r2i2_log *log, int *status, r2i2_sweep_report *rep)
{
  r2i2_sweep_point pts[MAX_DRIVES];
  for (int k = 0; k < np; ++k) {
    pts[k].nsets = nsets;
    for (int j = 0; j < nsets; ++j)
      pts[k].sets[j] = sets[k][j];
  }
  r2i2_sweep_opts so = *o;
  so.folder = folder;
  so.nreport = 0;
  char cache[4200]; /* one for the transient and the steady points: they mesh one layout */
  snprintf(cache, sizeof cache, "%s/study-cooldown/mesh-cache", case_dir);
  so.mesh_cache = cache;
  return r2i2_sweep_points(case_dir, np, pts, &so, log, status, rep);
}

/* The study's per-drive texts and values (about 94 kB for MAX_DRIVES): one allocation a
 * study, not function-static storage. */
typedef struct {
  char sets[MAX_DRIVES][4][200]; /* each point's overrides */
  double y[NQ][MAX_DRIVES];      /* the table's quantities per drive */
  char why[MAX_DRIVES][600];     /* a failed or incomplete point's reason */
} cooldown_work;

static int cooldown_study(const char *case_dir, const char *drives, const r2i2_sweep_opts *o, r2i2_log *log,
                          r2i2_sweep_report *rep, cooldown_work *w)
{
  cooldown_plan p;
  R2I2_CALL(plan_study(case_dir, o, log, &p));
  double x[MAX_DRIVES];
  r2i2_drive_kind kind;
  char unit[8];
  int np = 0;
  R2I2_CALL(expand_drives(drives, x, &kind, unit, &np));
  char(*sets)[4][200] = w->sets;
  for (int k = 0; k < np; ++k) {
    snprintf(sets[k][0], sizeof sets[k][0], "stages[%d].heaters.%s=%.17g %s", p.heat, p.heater_name, x[k], unit);
    snprintf(sets[k][1], sizeof sets[k][1], "%s", p.stop);
    snprintf(sets[k][2], sizeof sets[k][2], "stages[%d].until=cooled", p.cool);
    snprintf(sets[k][3], sizeof sets[k][3], "stages[%d].until_temperature=%.17g K", p.cool, p.t_cool);
  }
  r2i2_log_info(log, "study cooldown: cool-down to %.2f K (%.2f degC), from %s; every point runs with %s (the later "
                "stages do not change the transition times)", p.t_cool, p.t_cool - 273.15, p.t_cool_from, p.stop);
  int st_tr[MAX_DRIVES], st_ss[MAX_DRIVES];
  R2I2_CALL(run_points(case_dir, o, "study-cooldown", np, sets, p.keep_until ? 2 : 4, log, st_tr, rep));
  for (int k = 0; k < np; ++k) {
    snprintf(sets[k][1], sizeof sets[k][1], "stages[%d].until=steady", p.heat);
    snprintf(sets[k][2], sizeof sets[k][2], "stop_after=%s", p.heat_name);
  }
  r2i2_sweep_report rs;
  R2I2_CALL(run_points(case_dir, o, "study-cooldown-steady", np, sets, 3, log, st_ss, &rs));
  rep->nrun += rs.nrun;
  rep->nreused += rs.nreused;
  rep->nfailed += rs.nfailed;
  rep->npoints += rs.npoints;
  if (!rep->root)
    return 0; /* rank 0 writes the study's table */

  /* per point: heat-up, cool-down (transient); steady peak, width, power, resistance */
  char keys[NQ][200];
  snprintf(keys[0], sizeof keys[0], "stages.%s.electrothermal.heat_up_time", p.heat_name);
  snprintf(keys[1], sizeof keys[1], "stages.%s.end", p.cool_name); /* minus its start, below */
  snprintf(keys[2], sizeof keys[2], "stages.%s.electrothermal.peak_temperature", p.heat_name);
  snprintf(keys[3], sizeof keys[3], "stages.%s.electrothermal.%s.width_above_flow_onset", p.heat_name, p.heater_name);
  snprintf(keys[4], sizeof keys[4], "stages.%s.electrothermal.%s.power", p.heat_name, p.heater_name);
  snprintf(keys[5], sizeof keys[5], "stages.%s.electrothermal.%s.resistance", p.heat_name, p.heater_name);
  /* the seal's own times when the case runs the seal (transient points) */
  snprintf(keys[6], sizeof keys[6], "seal.formation.set_after_power_off");
  snprintf(keys[7], sizeof keys[7], "seal.formation.total");
  double(*y)[MAX_DRIVES] = w->y;
  char(*why)[600] = w->why;
  int nbad = 0;
  for (int k = 0; k < np; ++k) {
    why[k][0] = 0;
    for (int q = 0; q < NQ; ++q) {
      int steady = q >= 2 && q < 6, status = steady ? st_ss[k] : st_tr[k];
      y[q][k] = NAN;
      if (status)
        continue;
      char path[1400];
      snprintf(path, sizeof path, "%s/%s/%03d/results/summary.json", case_dir, steady ? "study-cooldown-steady" : "study-cooldown", k);
      r2i2_scalar_list l;
      if (r2i2_summary_read_scalars(path, &l) == 0) {
        const r2i2_scalar *s = r2i2_scalar_find(&l, keys[q]);
        y[q][k] = s ? s->value : NAN;
        if (q == 1) {
          /* the cooling stage ran from its start to its event: end - start, when it
           * ended before its duration */
          char sk[200];
          snprintf(sk, sizeof sk, "stages.%s.start", p.cool_name);
          const r2i2_scalar *t0 = r2i2_scalar_find(&l, sk);
          y[q][k] = t0 && y[q][k] - t0->value < p.cool_duration * (1 - 1e-12) ? y[q][k] - t0->value : NAN;
        }
        r2i2_scalar_list_free(&l);
      }
      r2i2_error_clear();
    }
    if (st_tr[k] || st_ss[k]) {
      char r[560];
      failure_reason(case_dir, st_tr[k] ? "study-cooldown" : "study-cooldown-steady", k, st_tr[k] ? st_tr[k] : st_ss[k], r, sizeof r);
      snprintf(why[k], sizeof why[k], "%s run failed: %s", st_tr[k] ? "transient" : "steady", r);
      ++nbad;
    } else if (isnan(y[1][k])) {
      snprintf(why[k], sizeof why[k], "stage '%s' ran its whole duration: the laminate did not cool %s",
               p.cool_name, p.keep_until ? "until the seal set" : "to the threshold");
    } else if (isnan(y[0][k])) {
      snprintf(why[k], sizeof why[k], "the hottest point never reached the flow onset in stage '%s'", p.heat_name);
    }
  }

  char path[1300];
  snprintf(path, sizeof path, "%s/study-cooldown/cooldown.csv", case_dir);
  FILE *f = fopen(path, "w");
  R2I2_CHECK(f, R2I2_IO, "cannot write '%s': %s", path, strerror(errno));
  fprintf(f, "drive [%s],heat_up [s],cool_down [s],steady_peak [K],steady_width_above_flow_onset [m],"
          "steady_power [W],steady_resistance [ohm],set_after_power_off [s],total [s],cool_down_threshold [K],status,"
          "note\n", unit);
  printf("\ncool-down study of heater '%s' (stage '%s' heats, '%s' cools to %.2f K = %.2f degC, from %s)\n",
         p.heater_name, p.heat_name, p.cool_name, p.t_cool, p.t_cool - 273.15, p.t_cool_from);
  printf("%10s %12s %14s %14s %16s %8s\n", unit[0] == 'W' ? "power [W]" : unit[0] == 'V' ? "voltage [V]" : "current [A]",
         "heat-up [s]", "cool-down [s]", "steady T [K]", "steady width [mm]", "status");
  for (int k = 0; k < np; ++k) {
    int bad = st_tr[k] || st_ss[k];
    fprintf(f, "%.10g", x[k]);
    printf("%10.4g", x[k]);
    static const int widths[4] = {12, 14, 14, 16};
    for (int q = 0; q < NQ; ++q) {
      if (isfinite(y[q][k]))
        fprintf(f, ",%.10g", y[q][k]);
      else
        fprintf(f, ",");
      int failed_q = q < 2 || q >= 6 ? st_tr[k] : st_ss[k]; /* the sweep this column comes from failed */
      if (q < 4) {
        if (isfinite(y[q][k]))
          printf(" %*.*f", widths[q], q == 2 ? 2 : 3, q == 3 ? 1e3 * y[q][k] : y[q][k]);
        else
          printf(" %*s", widths[q], failed_q ? "FAILED" : "-");
      }
    }
    char note[640];
    snprintf(note, sizeof note, "%.600s", why[k]);
    for (char *c = note; *c; ++c)
      if (*c == '"')
        *c = '\'';
    fprintf(f, ",%.10g,%s,\"%s\"\n", p.t_cool, bad ? "failed" : "ok", note);
    printf(" %8s\n", bad ? "FAILED" : "ok");
  }
  for (int k = 0; k < np; ++k)
    if (why[k][0])
      printf("  %.4g %s: %s\n", x[k], unit, why[k]);
  R2I2_CHECK(fclose(f) == 0, R2I2_IO, "cannot write '%s'", path);

  /* the figure: failed points marked (the threshold and the failed drives in the title) */
  static const char *const labels[2] = {"heat-up (to the flow onset)", "cool-down (to the threshold)"};
  r2i2_series ser[2];
  int ns = 0;
  for (int q = 0; q < 2; ++q) {
    int any = 0;
    for (int k = 0; k < np; ++k)
      any |= isfinite(y[q][k]);
    if (any)
      ser[ns++] = (r2i2_series){np, x, y[q], labels[q], 1};
  }
  char title[512], failed[256] = "";
  size_t len = 0;
  for (int k = 0; k < np && len < sizeof failed; ++k)
    if (st_tr[k] || st_ss[k])
      len += (size_t)snprintf(failed + len, sizeof failed - len, "%s%.4g", len ? ", " : "", x[k]);
  snprintf(title, sizeof title, "heater '%s': cool-down to %.1f degC%s%s%s", p.heater_name, p.t_cool - 273.15,
           nbad ? "; FAILED at " : "", failed, nbad ? (unit[0] == 'W' ? " W" : unit[0] == 'V' ? " V" : " A") : "");
  char xl[64];
  snprintf(xl, sizeof xl, "heater %s [%s]", unit[0] == 'W' ? "power" : unit[0] == 'V' ? "voltage" : "current", unit);
  snprintf(path, sizeof path, "%s/study-cooldown/cooldown.png", case_dir);
  r2i2_plot_opts po = {title, xl, "time [s]", 0, 0, 0, 0, 0};
  if (ns > 0)
    R2I2_CALL(r2i2_plot_lines(path, &po, ns, ser));
  (void)kind;
  R2I2_CHECK(nbad == 0, R2I2_NUMERIC, "study cooldown: %d of %d drive values failed (marked in the table, %s/study-cooldown/"
             "cooldown.csv and the plot)", nbad, np, case_dir);
  return 0;
}

int r2i2_study_cooldown(const char *case_dir, const char *drives, const r2i2_sweep_opts *o, r2i2_log *log,
                        r2i2_sweep_report *rep)
{
  cooldown_work *w = calloc(1, sizeof *w);
  R2I2_CHECK(w, R2I2_MEMORY, "cannot allocate the cool-down study");
  int rc = cooldown_study(case_dir, drives, o, log, rep, w);
  free(w);
  return rc;
}
