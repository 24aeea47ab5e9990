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
#include "plot/plot.h"
#include "study/study.h"

enum { MAX_POWERS = 64, NQ = 4 };

/* "1,3,5,7 W" -> "1 W,3 W,5 W,7 W" with every value checked as a power. */
static int expand_powers(const char *text, char *out, size_t n, double *si, int *count)
{
  char buf[1024];
  R2I2_CHECK(strlen(text) < sizeof buf, R2I2_USAGE, "--power '%s': too long", text);
  snprintf(buf, sizeof buf, "%s", text);
  char *items[MAX_POWERS];
  int k = 0;
  char *save = NULL;
  for (char *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
    R2I2_CHECK(k < MAX_POWERS, R2I2_USAGE, "--power '%s': more than %d values", text, MAX_POWERS);
    while (*t == ' ')
      ++t;
    items[k++] = t;
  }
  R2I2_CHECK(k >= 1, R2I2_USAGE, "--power '%s': no values", text);
  /* the unit of the last value */
  char *end = NULL;
  (void)strtod(items[k - 1], &end);
  const char *unit = end;
  while (*unit == ' ')
    ++unit;
  R2I2_CHECK(*unit, R2I2_UNIT, "--power '%s': \"%s\" has no unit; write powers such as \"1,3,5 W\"", text, items[k - 1]);
  size_t len = 0;
  for (int i = 0; i < k; ++i) {
    char v[128];
    char *e = NULL;
    (void)strtod(items[i], &e);
    while (e && *e == ' ')
      ++e;
    snprintf(v, sizeof v, "%s%s%s", items[i], e && *e ? "" : " ", e && *e ? "" : unit);
    if (r2i2_quantity_parse(v, R2I2_Q_POWER, &si[i]) < 0)
      return r2i2_error_prefix(R2I2_UNIT, "--power '%s': ", text);
    int w = snprintf(out + len, len < n ? n - len : 0, "%s%s", i ? "," : "", v);
    R2I2_CHECK(w >= 0 && len + (size_t)w < n, R2I2_USAGE, "--power '%s': too long", text);
    len += (size_t)w;
  }
  *count = k;
  return 0;
}

int r2i2_study_cooldown(const char *case_dir, const char *powers, const r2i2_sweep_opts *o, r2i2_log *log,
                        r2i2_sweep_report *rep)
{
  /* which stage heats, which heater, which stage cools */
  r2i2_case *c = NULL;
  R2I2_CALL(r2i2_case_load(case_dir, o->nsets, o->sets, log, &c));
  int heat = -1, heater = -1, rc = 0;
  for (int s = 0; s < c->nstages && heat < 0; ++s)
    for (int h = 0; h < c->layout.nheaters; ++h)
      if (c->stages[s].drive[h].kind != R2I2_DRIVE_OFF) {
        if (heat < 0) {
          heat = s;
          heater = h;
        } else {
          rc = r2i2_error_set(R2I2_CASE, __FILE__, __LINE__, __func__,
                              "%s: stage '%s' drives more than one heater; study cooldown varies one (use sweep)",
                              c->file, c->stages[s].name);
        }
      }
  if (rc == 0 && heat < 0)
    rc = r2i2_error_set(R2I2_CASE, __FILE__, __LINE__, __func__, "%s: no stage drives a heater: nothing to study",
                        c->file);
  if (rc == 0 && heat + 1 >= c->nstages)
    rc = r2i2_error_set(R2I2_CASE, __FILE__, __LINE__, __func__,
                        "%s: the heating stage '%s' is the last one; a cool-down study needs a stage after it",
                        c->file, c->stages[heat].name);
  if (rc < 0) {
    r2i2_case_destroy(&c);
    return rc;
  }
  char hs[64], cs[64], hn[64], stop[96] = "";
  snprintf(hs, sizeof hs, "%s", c->stages[heat].name);
  snprintf(cs, sizeof cs, "%s", c->stages[heat + 1].name);
  snprintf(hn, sizeof hn, "%s", c->layout.heaters[heater].name);
  /* the transition times are over once the laminate has cooled under vacuum: the points
   * stop before the first inflation after the heating (no membrane is built for them) */
  for (int s = heat + 2; s < c->nstages && !stop[0]; ++s)
    if (c->stages[s].pressure > 0)
      snprintf(stop, sizeof stop, "stop_after=%s", c->stages[s - 1].name);
  r2i2_case_destroy(&c);

  char values[2048], param[2200];
  double P[MAX_POWERS];
  int np = 0;
  R2I2_CALL(expand_powers(powers, values, sizeof values, P, &np));
  snprintf(param, sizeof param, "stages[%d].heaters.%s=%s", heat, hn, values);
  char keys[NQ][200];
  snprintf(keys[0], sizeof keys[0], "stages.%s.electrothermal.heat_up_time", hs);
  snprintf(keys[1], sizeof keys[1], "stages.%s.electrothermal.cool_down_time", cs);
  snprintf(keys[2], sizeof keys[2], "seal.formation.set_after_power_off");
  snprintf(keys[3], sizeof keys[3], "seal.formation.total");
  static const char *const labels[NQ] = {"heat-up (to the flow onset)", "cool-down (below the flow onset)",
                                         "set after power off", "total: power on to set"};
  r2i2_sweep_opts so = *o;
  const char *sets[R2I2_STUDY_MAX_SETS];
  if (stop[0]) {
    R2I2_CHECK(o->nsets < R2I2_STUDY_MAX_SETS, R2I2_USAGE, "study cooldown: too many --set options (at most %d)",
               R2I2_STUDY_MAX_SETS - 1);
    for (int i = 0; i < o->nsets; ++i)
      sets[i] = o->sets[i];
    sets[o->nsets] = stop;
    so.nsets = o->nsets + 1;
    so.sets = sets;
    r2i2_log_info(log, "study cooldown: every point runs with %s (the later stages do not change the transition "
                  "times)", stop);
  }
  so.nreport = NQ;
  for (int q = 0; q < NQ; ++q)
    so.report[q] = keys[q];
  const char *params[1] = {param};
  R2I2_CALL(r2i2_sweep_run(case_dir, 1, params, &so, log, rep));
  if (!rep->root)
    return 0; /* rank 0 writes the study's table */

  /* the study's own table and figure */
  double y[NQ][MAX_POWERS];
  int have[NQ] = {0};
  for (int k = 0; k < np; ++k) {
    char path[1300];
    snprintf(path, sizeof path, "%s/sweep/%03d/results/summary.json", case_dir, k);
    r2i2_scalar_list l;
    int ok = r2i2_summary_read_scalars(path, &l) == 0;
    r2i2_error_clear();
    for (int q = 0; q < NQ; ++q) {
      const r2i2_scalar *x = ok ? r2i2_scalar_find(&l, keys[q]) : NULL;
      y[q][k] = x ? x->value : NAN;
      have[q] |= x && isfinite(x->value);
    }
    if (ok)
      r2i2_scalar_list_free(&l);
  }
  char path[1300];
  snprintf(path, sizeof path, "%s/sweep/cooldown.csv", case_dir);
  FILE *f = fopen(path, "w");
  R2I2_CHECK(f, R2I2_IO, "cannot write '%s': %s", path, strerror(errno));
  fprintf(f, "power [W],heat_up [s],cool_down [s],set_after_power_off [s],total [s]\n");
  printf("\ncool-down study of heater '%s' (stage '%s' heats, '%s' cools)\n", hn, hs, cs);
  printf("%10s %14s %14s %14s %14s\n", "power [W]", "heat-up [s]", "cool-down [s]", "set after [s]", "total [s]");
  int missing[NQ] = {0};
  for (int k = 0; k < np; ++k) {
    fprintf(f, "%.10g", P[k]);
    printf("%10.4g", P[k]);
    for (int q = 0; q < NQ; ++q) {
      if (isfinite(y[q][k])) {
        fprintf(f, ",%.10g", y[q][k]);
        printf(" %14.4g", y[q][k]);
      } else {
        fprintf(f, ",");
        printf(" %14s", "-");
        missing[q] = 1;
      }
    }
    fputc('\n', f);
    printf("\n");
  }
  /* why a time is missing: say it once under the table */
  if (missing[0])
    printf("heat-up -: the heater never reached the flow onset in stage '%s'\n", hs);
  if (missing[1])
    printf("cool-down -: stage '%s' ended (e.g. on until: set) before the laminate cooled below the flow onset\n", cs);
  if (missing[2] || missing[3])
    printf("set -: the seal did not set (or the case does not ask for seal outputs)\n");
  R2I2_CHECK(fclose(f) == 0, R2I2_IO, "cannot write '%s'", path);
  r2i2_series ser[NQ];
  int ns = 0;
  for (int q = 0; q < NQ; ++q)
    if (have[q])
      ser[ns++] = (r2i2_series){np, P, y[q], labels[q], 1};
  if (ns > 0) {
    snprintf(path, sizeof path, "%s/sweep/cooldown.png", case_dir);
    char title[256];
    snprintf(title, sizeof title, "transition times against the power of heater '%s'", hn);
    r2i2_plot_opts po = {title, "heater power [W]", "time [s]", 0, 0, 0, 0};
    R2I2_CALL(r2i2_plot_lines(path, &po, ns, ser));
  }
  return 0;
}
