/* r2i2 study accuracy: a refinement ladder (mesh size, fidelity, tolerance levels), each
 * quantity of interest with its estimated error and the wall time: what accuracy costs. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case/case.h"
#include "core/error.h"
#include "io/summary.h"
#include "plot/plot.h"
#include "study/study.h"

enum { MAX_LEVELS = 16, MAX_Q = 16 };

/* Default quantities: the scalars of the finest run whose key ends with one of these. */
static const char *const default_suffixes[] = {"resistance_final", "energy.stored", "peak_temperature",
                                               "seal.formation.total", "set.mean", "bend_angle.deflection",
                                               "twist_angle.value", "membrane.volume", NULL};

static int ends_with(const char *s, const char *suffix)
{
  size_t n = strlen(s), m = strlen(suffix);
  return n >= m && strcmp(s + n - m, suffix) == 0 && (n == m || s[n - m - 1] == '.');
}

/* "L1,L2,L3" split at commas outside brackets, into out (storage in buf). */
static int split(const char *text, char *buf, size_t n, char **out, int *count)
{
  R2I2_CHECK(strlen(text) < n, R2I2_USAGE, "--param '%s': too long", text);
  snprintf(buf, n, "%s", text);
  return r2i2_split_values(text, buf, out, MAX_LEVELS, count);
}

static double number_si(const char *v)
{
  char *end = NULL;
  double x = strtod(v, &end), scale = 1, offset = 0;
  r2i2_dim d;
  if (end == v)
    return NAN;
  while (*end == ' ')
    ++end;
  if (*end && r2i2_unit_parse(end, &scale, &offset, &d) < 0) {
    r2i2_error_clear();
    return NAN;
  }
  return x * scale + offset;
}

typedef struct {
  char key[160], unit[24];
  double v[MAX_LEVELS], err[MAX_LEVELS];
  double order, extrapolated;
  int richardson;
} qoi;

/* Richardson from the three finest levels when they converge monotonically with a
 * known refinement ratio, else the difference to the finest level. */
static void estimate(qoi *q, int L, const double *ratio)
{
  q->richardson = 0;
  q->order = NAN;
  q->extrapolated = NAN;
  for (int i = 0; i < L; ++i)
    q->err[i] = i < L - 1 ? fabs(q->v[i] - q->v[L - 1]) : NAN;
  if (L < 3)
    return;
  double q1 = q->v[L - 3], q2 = q->v[L - 2], q3 = q->v[L - 1];
  double d1 = q2 - q1, d2 = q3 - q2, r12 = ratio[L - 3], r23 = ratio[L - 2];
  if (!(isfinite(q1) && isfinite(q2) && isfinite(q3) && isfinite(r12) && isfinite(r23)) || r12 <= 1 || r23 <= 1)
    return;
  if (!(d1 * d2 > 0 && fabs(d2) < fabs(d1)) || fabs(r12 / r23 - 1) > 0.05)
    return; /* not monotone, or the ratios differ: no extrapolation */
  double r = sqrt(r12 * r23);
  double p = log(d1 / d2) / log(r);
  q->order = p;
  q->extrapolated = q3 + d2 / (pow(r, p) - 1);
  q->richardson = 1;
  for (int i = 0; i < L; ++i)
    q->err[i] = fabs(q->v[i] - q->extrapolated);
}

static double rel_error(const qoi *q, int i, int L)
{
  double ref = fabs(q->richardson ? q->extrapolated : q->v[L - 1]);
  return ref > 0 ? q->err[i] / ref : NAN;
}

int r2i2_study_accuracy(const char *case_dir, const r2i2_study_args *a, const r2i2_sweep_opts *o, r2i2_log *log)
{
  /* the ladder */
  int np = a->nparams, L = 0, rc = 0;
  char keys[R2I2_SWEEP_MAX_PARAMS][160], bufs[R2I2_SWEEP_MAX_PARAMS][1024], def[1024];
  char *vals[R2I2_SWEEP_MAX_PARAMS][MAX_LEVELS];
  if (np == 0) {
    r2i2_case *c = NULL;
    R2I2_CALL(r2i2_case_load(case_dir, o->nsets, o->sets, log, &c));
    double s = c->mesh.size_min, smax = c->mesh.size_max;
    r2i2_case_destroy(&c);
    R2I2_CHECK(2 * s <= smax, R2I2_USAGE,
               "study accuracy: the default ladder is mesh.size_min = 2, 1, 0.5 x %.4g mm, but 2 x size_min exceeds "
               "size_max %.4g mm; give --param mesh.size_min=L1,L2,L3",
               s * 1e3, smax * 1e3);
    snprintf(def, sizeof def, "mesh.size_min=%.6g mm,%.6g mm,%.6g mm", 2e3 * s, 1e3 * s, 0.5e3 * s);
    np = 1;
  }
  for (int j = 0; j < np; ++j) {
    const char *text = a->nparams ? a->params[j] : def;
    const char *eq = strchr(text, '=');
    R2I2_CHECK(eq && eq > text && (size_t)(eq - text) < sizeof keys[j], R2I2_USAGE,
               "--param '%s': expected KEY=L1,L2,... (coarse to fine)", text);
    memcpy(keys[j], text, (size_t)(eq - text));
    keys[j][eq - text] = '\0';
    int n = 0;
    R2I2_CALL(split(eq + 1, bufs[j], sizeof bufs[j], vals[j], &n));
    if (j == 0)
      L = n;
    R2I2_CHECK(n == L, R2I2_USAGE, "study accuracy: every --param needs the same number of levels (%s has %d, %s has %d)",
               keys[0], L, keys[j], n);
  }
  R2I2_CHECK(L >= 2, R2I2_USAGE, "study accuracy: a ladder needs at least 2 levels");
  double ratio[MAX_LEVELS]; /* refinement ratio between level i and i+1, from the first parameter */
  for (int i = 0; i + 1 < L; ++i) {
    double x0 = number_si(vals[0][i]), x1 = number_si(vals[0][i + 1]);
    ratio[i] = isfinite(x0) && isfinite(x1) && x1 > 0 ? x0 / x1 : NAN;
  }

  r2i2_sweep_point pts[MAX_LEVELS];
  enum { SET_LEN = 1300 }; /* "key=value" of one level's parameter */
  char *text = malloc((size_t)L * (size_t)np * SET_LEN);
  R2I2_CHECK(text, R2I2_MEMORY, "cannot allocate the ladder's %d levels", L);
  for (int i = 0; i < L; ++i) {
    pts[i].nsets = np;
    for (int j = 0; j < np; ++j) {
      char *t = &text[((size_t)i * (size_t)np + (size_t)j) * SET_LEN];
      snprintf(t, SET_LEN, "%s=%s", keys[j], vals[j][i]);
      pts[i].sets[j] = t;
    }
  }
  r2i2_sweep_opts so = *o;
  so.folder = "study-accuracy";
  if (so.jobs == 0)
    so.jobs = 1; /* one at a time: the wall times are what each level costs alone */
  int status[MAX_LEVELS];
  r2i2_sweep_report rep;
  int rs = r2i2_sweep_points(case_dir, L, pts, &so, log, status, &rep);
  free(text); /* the levels' settings are read by the sweep only */
  R2I2_CALL(rs);
  if (!rep.root)
    return 0;

  /* read every level */
  r2i2_scalar_list lists[MAX_LEVELS];
  memset(lists, 0, sizeof lists);
  int ok[MAX_LEVELS];
  double wall[MAX_LEVELS];
  for (int i = 0; i < L; ++i) {
    char path[1300];
    ok[i] = status[i] == 0 && r2i2_summary_read_scalars(r2i2_sweep_point_summary(case_dir, &so, i, path, sizeof path),
                                                        &lists[i]) == 0;
    r2i2_error_clear();
    const r2i2_scalar *w = ok[i] ? r2i2_scalar_find(&lists[i], "wall_time") : NULL;
    wall[i] = w ? w->value : NAN;
  }
  qoi *q = calloc(MAX_Q, sizeof *q);
  R2I2_CHECK_GOTO(rc, done, q, R2I2_MEMORY, "cannot allocate the study");
  int nq = 0;
  const r2i2_scalar_list *fine = ok[L - 1] ? &lists[L - 1] : NULL;
  R2I2_CHECK_GOTO(rc, done, fine, R2I2_NUMERIC, "study accuracy: the finest level failed (exit %d); see %s/study-accuracy/%03d",
                  status[L - 1], case_dir, L - 1);
  if (a->nreport) {
    for (int r = 0; r < a->nreport && nq < MAX_Q; ++r) {
      const r2i2_scalar *x = r2i2_scalar_find(fine, a->report[r]);
      R2I2_CHECK_GOTO(rc, done, x, R2I2_USAGE, "study accuracy: --report '%s' is not in the finest run's summary.json",
                      a->report[r]);
      snprintf(q[nq].key, sizeof q[nq].key, "%s", x->key);
      snprintf(q[nq++].unit, sizeof q[nq].unit, "%s", x->unit);
    }
  } else {
    for (int i = 0; i < fine->n && nq < MAX_Q; ++i)
      for (int d = 0; default_suffixes[d]; ++d)
        if (ends_with(fine->items[i].key, default_suffixes[d]) && isfinite(fine->items[i].value) &&
            fine->items[i].value != 0 &&
            strncmp(fine->items[i].key, "stages.", 7) != 0) {
          snprintf(q[nq].key, sizeof q[nq].key, "%s", fine->items[i].key);
          snprintf(q[nq++].unit, sizeof q[nq].unit, "%s", fine->items[i].unit);
          break;
        }
  }
  R2I2_CHECK_GOTO(rc, done, nq > 0, R2I2_USAGE, "study accuracy: no quantity of interest found; name them with --report KEY");
  for (int k = 0; k < nq; ++k) {
    for (int i = 0; i < L; ++i) {
      const r2i2_scalar *x = ok[i] ? r2i2_scalar_find(&lists[i], q[k].key) : NULL;
      q[k].v[i] = x ? x->value : NAN;
    }
    estimate(&q[k], L, ratio);
  }

  char path[1300];
  snprintf(path, sizeof path, "%s/study-accuracy/accuracy.csv", case_dir);
  FILE *f = fopen(path, "w");
  R2I2_CHECK_GOTO(rc, done, f, R2I2_IO, "cannot write '%s': %s", path, strerror(errno));
  fprintf(f, "level");
  for (int j = 0; j < np; ++j)
    fprintf(f, ",%s", keys[j]);
  fprintf(f, ",wall_time [s],quantity,unit,value,error,relative_error,method,observed_order,extrapolated\n");
  for (int k = 0; k < nq; ++k)
    for (int i = 0; i < L; ++i) {
      fprintf(f, "%d", i);
      for (int j = 0; j < np; ++j)
        fprintf(f, ",\"%s\"", vals[j][i]);
      double rel = rel_error(&q[k], i, L);
      fprintf(f, ",%.6g,%s,%s,%.10g,%.6g,%.6g,%s,%.4g,%.10g\n", wall[i], q[k].key, q[k].unit, q[k].v[i], q[k].err[i], rel,
              q[k].richardson ? "richardson" : "vs finest", q[k].order, q[k].extrapolated);
    }
  R2I2_CHECK_GOTO(rc, done, fclose(f) == 0, R2I2_IO, "cannot write '%s'", path);

  printf("\naccuracy study: %d levels of", L);
  for (int j = 0; j < np; ++j)
    printf("%s %s", j ? "," : "", keys[j]);
  printf(" (coarse to fine)\n%-6s", "level");
  for (int j = 0; j < np; ++j)
    printf(" %-16.16s", keys[j]);
  printf(" %10s\n", "wall [s]");
  for (int i = 0; i < L; ++i) {
    printf("%-6d", i);
    for (int j = 0; j < np; ++j)
      printf(" %-16.16s", vals[j][i]);
    printf(" %10.3f%s\n", wall[i], status[i] ? "  failed" : "");
  }
  for (int k = 0; k < nq; ++k) {
    printf("%s [%s]: ", q[k].key, q[k].unit);
    if (q[k].richardson)
      printf("Richardson, observed order %.3g, extrapolated %.8g\n", q[k].order, q[k].extrapolated);
    else
      printf("error against the finest level (not monotone or no refinement ratio: no extrapolation)\n");
    for (int i = 0; i < L; ++i) {
      double rel = rel_error(&q[k], i, L);
      printf("  level %d: %-16.10g error %-12.4g (%.3g %%)\n", i, q[k].v[i], q[k].err[i], 100 * rel);
    }
  }

  /* what accuracy costs: relative error against wall time, one line per quantity */
  {
    r2i2_series ser[MAX_Q];
    double xs[MAX_Q][MAX_LEVELS], ys[MAX_Q][MAX_LEVELS];
    int ns = 0;
    for (int k = 0; k < nq; ++k) {
      int m = 0;
      for (int i = 0; i < L; ++i) {
        double rel = rel_error(&q[k], i, L);
        if (isfinite(rel) && rel > 0 && isfinite(wall[i]) && wall[i] > 0) {
          xs[ns][m] = wall[i];
          ys[ns][m++] = rel;
        }
      }
      if (m > 0)
        ser[ns] = (r2i2_series){m, xs[ns], ys[ns], q[k].key, 1}, ++ns;
    }
    if (ns > 0) {
      snprintf(path, sizeof path, "%s/study-accuracy/accuracy.png", case_dir);
      r2i2_plot_opts po = {"what accuracy costs in time", "wall time of the run [s]", "estimated relative error [1]",
                           0, 0, 1, 1, 0};
      R2I2_CALL_GOTO(rc, done, r2i2_plot_lines(path, &po, ns, ser));
    }
  }
  printf("%d level(s): %d run, %d done earlier, %d failed; table in %s/study-accuracy/accuracy.csv, plot accuracy.png\n",
         rep.npoints, rep.nrun, rep.nreused, rep.nfailed, case_dir);
done:
  for (int i = 0; i < L; ++i)
    if (ok[i])
      r2i2_scalar_list_free(&lists[i]);
  free(q);
  return rc;
}
