/* r2i2 study seal-width: the seal width that really forms against heater power and
 * heating time, and the bend angle that seal gives beside the nominal trace width's. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case/case.h"
#include "core/error.h"
#include "io/summary.h"
#include "io/tree.h"
#include "plot/plot.h"
#include "study/study.h"

static const char *until_text(r2i2_until u)
{
  static const char *const t[] = {"duration", "set", "released", "converged", "cooled", "hot"};
  return (unsigned)u < sizeof t / sizeof *t ? t[u] : "duration";
}

static double get(const r2i2_scalar_list *l, const char *key)
{
  const r2i2_scalar *x = l ? r2i2_scalar_find(l, key) : NULL;
  return x ? x->value : NAN;
}

typedef struct {
  int heat, width_stage, inflate, heater;
  char heater_name[64], width_kind[8];
  int bend;                      /* the case inflates after the seal and wants the bend angle */
  double power, time;            /* the case's own */
} sw_case;

static int inspect(const char *case_dir, const r2i2_sweep_opts *o, r2i2_log *log, sw_case *w, char *nominal_stage,
                   size_t nn)
{
  r2i2_case *c = NULL;
  R2I2_CALL(r2i2_case_load(case_dir, o->nsets, o->sets, log, &c));
  int rc = 0;
  memset(w, 0, sizeof *w);
  w->heat = w->inflate = w->heater = -1;
  for (int s = 0; s < c->nstages && w->heat < 0; ++s)
    for (int h = 0; h < c->layout.nheaters && w->heat < 0; ++h)
      if (c->stages[s].drive[h].kind != R2I2_DRIVE_OFF && c->stages[s].pressure < 0) {
        w->heat = s;
        w->heater = h;
      }
  {
    r2i2_node *list = r2i2_node_get(r2i2_tree_root(c->tree), "stages");
    R2I2_CHECK_GOTO(rc, done, list && list->n == c->nstages, R2I2_CASE,
                    "%s: study seal-width addresses stages by their place in the file; a case with 'repeat:' "
                    "is not supported (run it with sweep)", c->file);
  }
  R2I2_CHECK_GOTO(rc, done, w->heat >= 0, R2I2_CASE,
                  "%s: no stage drives a heater under vacuum: no seal forms, nothing to study", c->file);
  R2I2_CHECK_GOTO(rc, done, c->outputs[R2I2_OUT_SEAL_WIDTH], R2I2_CASE,
                  "%s: the outputs do not ask for seal_width; add it to outputs: [...]", c->file);
  snprintf(w->heater_name, sizeof w->heater_name, "%s", c->layout.heaters[w->heater].name);
  const r2i2_stage *hs = &c->stages[w->heat];
  w->power = hs->drive[w->heater].kind == R2I2_DRIVE_POWER ? hs->drive[w->heater].value : NAN;
  w->time = hs->duration;
  /* the set width after the cool-down under vacuum, else the bonded width at the heating's end */
  int cool = w->heat + 1 < c->nstages && c->stages[w->heat + 1].pressure < 0;
  w->width_stage = cool ? w->heat + 1 : w->heat;
  snprintf(w->width_kind, sizeof w->width_kind, "%s", cool ? "set" : "bonded");
  for (int s = w->heat + 1; s < c->nstages; ++s)
    if (c->stages[s].pressure > 0 && w->inflate < 0)
      w->inflate = s;
  w->bend = w->inflate >= 0 && c->outputs[R2I2_OUT_BEND_ANGLE];
  if (w->bend) {
    const r2i2_stage *is = &c->stages[w->inflate];
    snprintf(nominal_stage, nn,
             "stages=[{name: %s, pressure: %.10g Pa, sealed: [%s], until: %s, duration: %.10g s}]", is->name,
             is->pressure, w->heater_name, until_text(is->until), is->duration);
  }
done:
  r2i2_case_destroy(&c);
  return rc;
}

int r2i2_study_seal_width(const char *case_dir, const r2i2_study_args *a, const r2i2_sweep_opts *o, r2i2_log *log)
{
  sw_case w;
  char nominal[1024] = "";
  R2I2_CALL(inspect(case_dir, o, log, &w, nominal, sizeof nominal));
  r2i2_case *c = NULL;
  R2I2_CALL(r2i2_case_load(case_dir, o->nsets, o->sets, NULL, &c));
  char wstage[64], istage[64];
  snprintf(wstage, sizeof wstage, "%s", c->stages[w.width_stage].name);
  snprintf(istage, sizeof istage, "%s", w.inflate >= 0 ? c->stages[w.inflate].name : "");
  r2i2_case_destroy(&c);

  double P[R2I2_STUDY_MAX_VALUES], T[R2I2_STUDY_MAX_VALUES];
  int np = 1, nt = 1;
  if (a->power)
    R2I2_CALL(r2i2_study_values("--power", a->power, R2I2_Q_POWER, P, &np));
  else {
    R2I2_CHECK(isfinite(w.power), R2I2_USAGE,
               "study seal-width: the heating stage drives heater '%s' by voltage or current; give --power", w.heater_name);
    P[0] = w.power;
  }
  if (a->time)
    R2I2_CALL(r2i2_study_values("--time", a->time, R2I2_Q_TIME, T, &nt));
  else
    T[0] = w.time;
  int ngrid = np * nt, npoints = ngrid + (w.bend ? 1 : 0), rc = 0;
  r2i2_sweep_point *pts = calloc((size_t)npoints, sizeof *pts);
  char (*text)[1024] = calloc((size_t)npoints * 3, sizeof *text);
  int *status = calloc((size_t)npoints, sizeof *status);
  double *y = calloc((size_t)ngrid * 6, sizeof *y);
  R2I2_CHECK_GOTO(rc, done, pts && text && status && y, R2I2_MEMORY, "cannot allocate the study");
  for (int i = 0; i < np; ++i)
    for (int j = 0; j < nt; ++j) {
      int k = i * nt + j;
      snprintf(text[3 * k], 1024, "stages[%d].heaters.%s=%.10g W", w.heat, w.heater_name, P[i]);
      snprintf(text[3 * k + 1], 1024, "stages[%d].duration=%.10g s", w.heat, T[j]);
      /* nothing after the stage the study reads (the inflation, else the width) is run */
      snprintf(text[3 * k + 2], 1024, "stop_after=%s", w.bend ? istage : wstage);
      pts[k] = (r2i2_sweep_point){3, {text[3 * k], text[3 * k + 1], text[3 * k + 2]}};
    }
  if (w.bend) {
    snprintf(text[3 * ngrid], 1024, "%s", nominal);
    pts[ngrid] = (r2i2_sweep_point){1, {text[3 * ngrid]}};
  }
  r2i2_sweep_opts so = *o;
  so.folder = "study-seal-width";
  r2i2_sweep_report rep;
  R2I2_CALL_GOTO(rc, done, r2i2_sweep_points(case_dir, npoints, pts, &so, log, status, &rep));
  if (!rep.root)
    goto done;

  /* collect: width mean/min/max, nominal, bend with this seal, formation total */
  double *mean = y, *wmin = y + ngrid, *wmax = y + 2 * ngrid, *bend = y + 3 * ngrid, *total = y + 4 * ngrid;
  double nominal_width = NAN, nominal_bend = NAN;
  char key[6][300];
  snprintf(key[0], 300, "seal_width.%s.%s.%s.mean", w.heater_name, wstage, w.width_kind);
  snprintf(key[1], 300, "seal_width.%s.%s.%s.min", w.heater_name, wstage, w.width_kind);
  snprintf(key[2], 300, "seal_width.%s.%s.%s.max", w.heater_name, wstage, w.width_kind);
  snprintf(key[3], 300, "seal_width.%s.%s.%s.nominal", w.heater_name, wstage, w.width_kind);
  snprintf(key[4], 300, "membrane.bend_angle.deflection");
  snprintf(key[5], 300, "seal.formation.total");
  for (int k = 0; k < npoints; ++k) {
    char path[1300];
    r2i2_scalar_list l;
    int ok = status[k] == 0 && r2i2_summary_read_scalars(r2i2_sweep_point_summary(case_dir, &so, k, path, sizeof path), &l) == 0;
    r2i2_error_clear();
    if (k < ngrid) {
      mean[k] = ok ? get(&l, key[0]) : NAN;
      wmin[k] = ok ? get(&l, key[1]) : NAN;
      wmax[k] = ok ? get(&l, key[2]) : NAN;
      bend[k] = ok && w.bend ? get(&l, key[4]) : NAN;
      total[k] = ok ? get(&l, key[5]) : NAN;
      if (ok && !isfinite(nominal_width))
        nominal_width = get(&l, key[3]);
    } else if (ok) {
      nominal_bend = get(&l, key[4]);
    }
    if (ok)
      r2i2_scalar_list_free(&l);
  }
  char path[1300];
  snprintf(path, sizeof path, "%s/study-seal-width/seal_width.csv", case_dir);
  FILE *f = fopen(path, "w");
  R2I2_CHECK_GOTO(rc, done, f, R2I2_IO, "cannot write '%s': %s", path, strerror(errno));
  fprintf(f, "power [W],heating_time [s],seal_width_%s_mean [m],seal_width_min [m],seal_width_max [m],"
             "nominal_width [m],formation_total [s],bend_angle_predicted_seal [deg],bend_angle_nominal_seal [deg],status\n",
          w.width_kind);
  printf("\nseal-width study of heater '%s': %s seal width at the end of stage '%s' (nominal trace width %.4g mm)\n",
         w.heater_name, w.width_kind, wstage, nominal_width * 1e3);
  printf("%10s %10s %12s %12s %12s %12s%s\n", "power [W]", "time [s]", "width [mm]", "min [mm]", "max [mm]",
         "formed [s]", w.bend ? "   bend [deg] (nominal seal)" : "");
  for (int i = 0; i < np; ++i)
    for (int j = 0; j < nt; ++j) {
      int k = i * nt + j;
      fprintf(f, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%d\n", P[i], T[j], mean[k], wmin[k], wmax[k],
              nominal_width, total[k], bend[k], nominal_bend, status[k]);
      printf("%10.4g %10.4g %12.4g %12.4g %12.4g %12.4g", P[i], T[j], mean[k] * 1e3, wmin[k] * 1e3, wmax[k] * 1e3,
             total[k]);
      if (w.bend)
        printf("   %10.4g (%.4g)", bend[k], nominal_bend);
      printf("%s\n", status[k] ? "  failed" : "");
    }
  R2I2_CHECK_GOTO(rc, done, fclose(f) == 0, R2I2_IO, "cannot write '%s'", path);
  /* the width against power, a line per heating time, and the nominal width */
  {
    r2i2_series ser[R2I2_STUDY_MAX_VALUES + 1];
    double *xs = malloc((size_t)(np * (nt + 1) + 2) * 2 * sizeof *xs);
    R2I2_CHECK_GOTO(rc, done, xs, R2I2_MEMORY, "cannot allocate the plot");
    char labels[R2I2_STUDY_MAX_VALUES + 1][64];
    double *yy = xs + np * (nt + 1) + 2;
    int ns = 0;
    for (int j = 0; j < nt; ++j) {
      for (int i = 0; i < np; ++i) {
        xs[j * np + i] = P[i];
        yy[j * np + i] = mean[i * nt + j] * 1e3;
      }
      snprintf(labels[ns], 64, "heated %.4g s", T[j]);
      ser[ns] = (r2i2_series){np, xs + j * np, yy + j * np, labels[ns], 1};
      ++ns;
    }
    double nx[2] = {P[0], P[np - 1]}, ny[2] = {nominal_width * 1e3, nominal_width * 1e3};
    if (isfinite(nominal_width))
      ser[ns++] = (r2i2_series){2, nx, ny, "nominal trace width", 0};
    snprintf(path, sizeof path, "%s/study-seal-width/seal_width.png", case_dir);
    char title[200];
    snprintf(title, sizeof title, "%s seal width formed under heater '%s'", w.width_kind, w.heater_name);
    r2i2_plot_opts po = {title, "heater power [W]", "seal width [mm]", 0, 0, 0, 0, 1};
    rc = r2i2_plot_lines(path, &po, ns, ser);
    if (rc == 0 && w.bend) {
      ns = 0;
      for (int j = 0; j < nt; ++j) {
        for (int i = 0; i < np; ++i)
          yy[j * np + i] = bend[i * nt + j];
        ser[ns] = (r2i2_series){np, xs + j * np, yy + j * np, labels[ns], 1};
        ++ns;
      }
      double by[2] = {nominal_bend, nominal_bend};
      if (isfinite(nominal_bend))
        ser[ns++] = (r2i2_series){2, nx, by, "prescribed nominal seal", 0};
      snprintf(path, sizeof path, "%s/study-seal-width/bend_angle.png", case_dir);
      r2i2_plot_opts pb = {"bend angle with the seal that formed", "heater power [W]", "bend angle (deflection) [deg]",
                           0, 0, 0, 0, 0};
      rc = r2i2_plot_lines(path, &pb, ns, ser);
    }
    free(xs);
    R2I2_CALL_GOTO(rc, done, rc);
  }
  if (w.bend)
    printf("bend angle with the prescribed nominal seal ('%s' sealed at its trace width, stage '%s'): %.4g deg\n",
           w.heater_name, istage, nominal_bend);
  printf("%d point(s): %d run, %d done earlier, %d failed; table in %s/study-seal-width/seal_width.csv, plot "
         "seal_width.png%s\n",
         rep.npoints, rep.nrun, rep.nreused, rep.nfailed, case_dir, w.bend ? ", bend_angle.png" : "");
  if (rep.nfailed)
    rc = r2i2_error_set(R2I2_NUMERIC, __FILE__, __LINE__, __func__, "%d of %d study point(s) failed (see their run.log)",
                        rep.nfailed, rep.npoints);
done:
  free(pts);
  free(text);
  free(status);
  free(y);
  return rc;
}
