/* r2i2 study accuracy: a refinement ladder (mesh size, fidelity, tolerance levels), each
 * quantity of interest with its estimated error and the wall time: what accuracy costs.
 * With --compare KEY=A,B,... the ladder is run once per compared value, each value gets
 * its own estimate, and every value is also measured against one common reference: the
 * value listed last, its extrapolated value where its own ladder gives one, else its
 * finest level (docs/accuracy.md, "Comparing methods"). */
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

enum { MAX_LEVELS = 16, MAX_COMPARE = 8, MAX_Q = 16, SET_LEN = 1300 };

/* Default quantities: the scalars of the finest run whose key ends with one of these. */
static const char *const default_suffixes[] = {"resistance_final", "energy.stored", "peak_temperature",
                                               "seal.formation.total", "set.mean", "bend_angle.deflection",
                                               "twist_angle.value", "membrane.volume", NULL};

static int ends_with(const char *s, const char *suffix)
{
  size_t n = strlen(s), m = strlen(suffix);
  return n >= m && strcmp(s + n - m, suffix) == 0 && (n == m || s[n - m - 1] == '.');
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
  double eref[MAX_LEVELS]; /* --compare: |v - the common reference|, NAN for the reference itself */
} qoi;

/* The study's axes: the ladder (np parameters of L levels, coarse to fine) and, with
 * --compare, the nc values of one more key; without it nc = 1 and ckey is empty. Run
 * run_index(c, i) = i * nc + c is compared value c at level i: level by level, so that a
 * ladder made longer or shorter keeps its runs' numbers, and with them their reuse (a
 * sweep point's point.yaml records its number). */
typedef struct {
  int np, L, nc, default_ladder;
  char keys[R2I2_SWEEP_MAX_PARAMS][160], bufs[R2I2_SWEEP_MAX_PARAMS][1024], def[1024];
  char *vals[R2I2_SWEEP_MAX_PARAMS][MAX_LEVELS];
  double ratio[MAX_LEVELS]; /* refinement ratio between level i and i+1, from the first parameter */
  char ckey[160], ctext[1024], cbuf[1024];
  char *cvals[MAX_COMPARE];
} study_axes;

static int run_index(const study_axes *g, int c, int i) { return i * g->nc + c; }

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


/* The ladder from --param, or the default mesh ladder. */
static int parse_ladder(const char *case_dir, const r2i2_study_args *a, const r2i2_sweep_opts *o, r2i2_log *log,
                        study_axes *g)
{
  g->np = a->nparams;
  if (g->np == 0) {
    r2i2_case *c = NULL;
    R2I2_CALL(r2i2_case_load(case_dir, o->nsets, o->sets, log, &c));
    double s = c->mesh.size_min, smax = c->mesh.size_max;
    r2i2_case_destroy(&c);
    R2I2_CHECK(2 * s <= smax, R2I2_USAGE,
               "study accuracy: the default ladder is mesh.size_min = 2, 1, 0.5 x %.4g mm, but 2 x size_min exceeds "
               "size_max %.4g mm; give --param mesh.size_min=L1,L2,L3",
               s * 1e3, smax * 1e3);
    snprintf(g->def, sizeof g->def, "mesh.size_min=%.6g mm,%.6g mm,%.6g mm", 2e3 * s, 1e3 * s, 0.5e3 * s);
    g->np = 1;
    g->default_ladder = 1;
  }
  for (int j = 0; j < g->np; ++j) {
    const char *text = a->nparams ? a->params[j] : g->def;
    const char *eq = strchr(text, '=');
    R2I2_CHECK(eq && eq > text && (size_t)(eq - text) < sizeof g->keys[j], R2I2_USAGE,
               "--param '%s': expected KEY=L1,L2,... (coarse to fine)", text);
    memcpy(g->keys[j], text, (size_t)(eq - text));
    g->keys[j][eq - text] = '\0';
    R2I2_CHECK(strlen(eq + 1) < sizeof g->bufs[j], R2I2_USAGE, "--param '%s': too long", text);
    snprintf(g->bufs[j], sizeof g->bufs[j], "%s", eq + 1);
    int n = 0;
    R2I2_CALL(r2i2_split_values("--param", text, g->bufs[j], g->vals[j], MAX_LEVELS, &n));
    if (j == 0)
      g->L = n;
    R2I2_CHECK(n == g->L, R2I2_USAGE,
               "study accuracy: every --param needs the same number of levels (%s has %d, %s has %d)", g->keys[0], g->L,
               g->keys[j], n);
  }
  R2I2_CHECK(g->L >= 2, R2I2_USAGE, "study accuracy: a ladder needs at least 2 levels");
  for (int i = 0; i + 1 < g->L; ++i) {
    double x0 = number_si(g->vals[0][i]), x1 = number_si(g->vals[0][i + 1]);
    g->ratio[i] = isfinite(x0) && isfinite(x1) && x1 > 0 ? x0 / x1 : NAN;
  }
  return 0;
}

/* --compare KEY=A,B,...: at least two distinct values of a key the ladder does not
 * refine, each a valid case with the options' --set values (the check --param's values
 * get from the sweep, here before anything runs and naming --compare). */
static int parse_compare(const char *case_dir, const char *text, const r2i2_sweep_opts *o, study_axes *g)
{
  g->nc = 1;
  if (!text)
    return 0;
  const char *eq = strchr(text, '=');
  R2I2_CHECK(eq && eq > text && (size_t)(eq - text) < sizeof g->ckey, R2I2_USAGE,
             "--compare '%s': expected KEY=A,B[,...], two or more values of one case key (e.g. "
             "solver.electrothermal.fidelity=sheet,layered)",
             text);
  memcpy(g->ckey, text, (size_t)(eq - text));
  g->ckey[eq - text] = '\0';
  R2I2_CHECK(strlen(text) < sizeof g->ctext, R2I2_USAGE, "--compare '%s': too long", text);
  snprintf(g->ctext, sizeof g->ctext, "%s", text);
  snprintf(g->cbuf, sizeof g->cbuf, "%s", eq + 1);
  R2I2_CALL(r2i2_split_values("--compare", text, g->cbuf, g->cvals, MAX_COMPARE, &g->nc));
  R2I2_CHECK(g->nc >= 2, R2I2_USAGE,
             "--compare '%s': 1 value; a comparison needs at least 2 (KEY=A,B[,...], the reference last)", text);
  for (int c = 0; c < g->nc; ++c)
    for (int d = 0; d < c; ++d)
      R2I2_CHECK(strcmp(g->cvals[c], g->cvals[d]) != 0, R2I2_USAGE, "--compare '%s': the value '%s' is listed twice",
                 text, g->cvals[c]);
  for (int j = 0; j < g->np; ++j)
    R2I2_CHECK(strcmp(g->keys[j], g->ckey) != 0, R2I2_USAGE,
               g->default_ladder ? "--compare '%s': %s is the default ladder's key; give the ladder of another key with "
                                   "--param KEY=L1,L2,L3"
                                 : "--compare '%s': %s is also the ladder's --param; a key is either refined (--param) "
                                   "or compared (--compare)",
               text, g->ckey);
  const char **sets = malloc(((size_t)o->nsets + 1) * sizeof *sets);
  R2I2_CHECK(sets, R2I2_MEMORY, "cannot allocate the --compare check");
  int rc = 0;
  char set[SET_LEN];
  for (int c = 0; c < g->nc && rc == 0; ++c) {
    for (int i = 0; i < o->nsets; ++i)
      sets[i] = o->sets[i];
    snprintf(set, sizeof set, "%s=%s", g->ckey, g->cvals[c]);
    sets[o->nsets] = set;
    r2i2_case *cs = NULL;
    rc = r2i2_case_load(case_dir, o->nsets + 1, sets, NULL, &cs);
    r2i2_case_destroy(&cs);
    if (rc < 0)
      rc = r2i2_error_prefix(rc, "--compare '%s', value '%s' (applied like --set): ", text, g->cvals[c]);
  }
  free(sets);
  return rc;
}

/* The common reference of quantity k: the last compared value's extrapolated value
 * where its own ladder gives one, else its finest level; eref of every compared value. */
static double common_reference(qoi *qk, int nc, int L)
{
  const qoi *r = &qk[nc - 1];
  double ref = r->richardson ? r->extrapolated : r->v[L - 1];
  for (int c = 0; c < nc; ++c)
    for (int i = 0; i < L; ++i)
      qk[c].eref[i] = c == nc - 1 && !r->richardson && i == L - 1 ? NAN : fabs(qk[c].v[i] - ref);
  return ref;
}

static const char *method_name(const qoi *q) { return q->richardson ? "richardson" : "vs finest"; }

/* "fidelity=sheet" from KEY=sheet: the key's last component, for legends. */
static void short_compared(const study_axes *g, int c, char *buf, size_t n)
{
  const char *dot = strrchr(g->ckey, '.');
  snprintf(buf, n, "%s=%s", dot ? dot + 1 : g->ckey, g->cvals[c]);
}

static int write_csv(const char *path, const study_axes *g, const qoi *q, int nq, const double *wall)
{
  int L = g->L, nc = g->nc, cmp = g->ckey[0] != '\0';
  FILE *f = fopen(path, "w");
  R2I2_CHECK(f, R2I2_IO, "cannot write '%s': %s", path, strerror(errno));
  fprintf(f, "%slevel", cmp ? "compared," : "");
  for (int j = 0; j < g->np; ++j)
    fprintf(f, ",%s", g->keys[j]);
  fprintf(f, ",wall_time [s],quantity,unit,value,error,relative_error,method,observed_order,extrapolated%s\n",
          cmp ? ",reference,reference_method,reference_value,error_vs_reference,relative_error_vs_reference" : "");
  for (int c = 0; c < nc; ++c)
    for (int k = 0; k < nq; ++k) {
      const qoi *x = &q[k * nc + c], *r = &q[k * nc + nc - 1];
      double ref = r->richardson ? r->extrapolated : r->v[L - 1];
      for (int i = 0; i < L; ++i) {
        if (cmp)
          fprintf(f, "\"%s=%s\",", g->ckey, g->cvals[c]);
        fprintf(f, "%d", i);
        for (int j = 0; j < g->np; ++j)
          fprintf(f, ",\"%s\"", g->vals[j][i]);
        fprintf(f, ",%.6g,%s,%s,%.10g,%.6g,%.6g,%s,%.4g,%.10g", wall[run_index(g, c, i)], x->key, x->unit, x->v[i], x->err[i],
                rel_error(x, i, L), method_name(x), x->order, x->extrapolated);
        if (cmp)
          fprintf(f, ",\"%s=%s\",%s,%.10g,%.6g,%.6g", g->ckey, g->cvals[nc - 1],
                  r->richardson ? "extrapolated" : "finest level", ref, x->eref[i],
                  fabs(ref) > 0 ? x->eref[i] / fabs(ref) : NAN);
        fprintf(f, "\n");
      }
    }
  R2I2_CHECK(fclose(f) == 0, R2I2_IO, "cannot write '%s'", path);
  return 0;
}

static void print_table(const study_axes *g, const qoi *q, int nq, const double *wall, const int *status)
{
  int L = g->L, nc = g->nc, cmp = g->ckey[0] != '\0';
  printf("\naccuracy study: %d levels of", L);
  for (int j = 0; j < g->np; ++j)
    printf("%s %s", j ? "," : "", g->keys[j]);
  printf(" (coarse to fine)");
  if (cmp) {
    printf(", for each of %d values of %s\n", nc, g->ckey);
    printf("common reference: %s=%s (listed last in --compare): its extrapolated value where its own ladder gives one, "
           "else its finest level\n",
           g->ckey, g->cvals[nc - 1]);
    for (int k = 0; k < nq; ++k) {
      const qoi *r = &q[k * nc + nc - 1];
      printf("  %s [%s]: %.10g (%s)\n", r->key, r->unit, r->richardson ? r->extrapolated : r->v[L - 1],
             r->richardson ? "extrapolated" : "finest level");
    }
  }
  printf("\n");
  for (int c = 0; c < nc; ++c) {
    const char *in = cmp ? "  " : "";
    if (cmp)
      printf("%s%s=%s\n", c ? "\n" : "", g->ckey, g->cvals[c]);
    printf("%s%-6s", in, "level");
    for (int j = 0; j < g->np; ++j)
      printf(" %-16.16s", g->keys[j]);
    printf(" %10s\n", "wall [s]");
    for (int i = 0; i < L; ++i) {
      printf("%s%-6d", in, i);
      for (int j = 0; j < g->np; ++j)
        printf(" %-16.16s", g->vals[j][i]);
      printf(" %10.3f%s\n", wall[run_index(g, c, i)], status[run_index(g, c, i)] ? "  failed" : "");
    }
    for (int k = 0; k < nq; ++k) {
      const qoi *x = &q[k * nc + c], *r = &q[k * nc + nc - 1];
      double ref = fabs(r->richardson ? r->extrapolated : r->v[L - 1]);
      printf("%s%s [%s]: ", in, x->key, x->unit);
      if (x->richardson)
        printf("Richardson, observed order %.3g, extrapolated %.8g\n", x->order, x->extrapolated);
      else
        printf("error against the finest level (not monotone or no refinement ratio: no extrapolation)\n");
      for (int i = 0; i < L; ++i) {
        char pc[32];
        snprintf(pc, sizeof pc, "(%.3g %%)", 100 * rel_error(x, i, L));
        printf("%s  level %d: %-16.10g error %-12.4g %s", in, i, x->v[i], x->err[i], cmp ? "" : pc);
        if (cmp)
          printf("%-12s vs reference %-12.4g (%.3g %%)", pc, x->eref[i], ref > 0 ? 100 * x->eref[i] / ref : NAN);
        printf("\n");
      }
    }
  }
}

/* What accuracy costs: relative error against wall time, one line per quantity (and
 * compared value: then the error against the common reference). */
static int write_plot(const char *path, const study_axes *g, const qoi *q, int nq, const double *wall)
{
  int L = g->L, nc = g->nc, cmp = g->ckey[0] != '\0';
  r2i2_series ser[MAX_Q * MAX_COMPARE];
  double xs[MAX_Q * MAX_COMPARE][MAX_LEVELS], ys[MAX_Q * MAX_COMPARE][MAX_LEVELS];
  char labels[MAX_Q * MAX_COMPARE][240];
  int ns = 0;
  for (int k = 0; k < nq; ++k)
    for (int c = 0; c < nc; ++c) {
      const qoi *x = &q[k * nc + c], *r = &q[k * nc + nc - 1];
      double ref = fabs(r->richardson ? r->extrapolated : r->v[L - 1]);
      int m = 0;
      for (int i = 0; i < L; ++i) {
        double rel = cmp ? (ref > 0 ? x->eref[i] / ref : NAN) : rel_error(x, i, L), w = wall[run_index(g, c, i)];
        if (isfinite(rel) && rel > 0 && isfinite(w) && w > 0) {
          xs[ns][m] = w;
          ys[ns][m++] = rel;
        }
      }
      if (m == 0)
        continue;
      if (cmp) {
        char sc[200];
        short_compared(g, c, sc, sizeof sc);
        snprintf(labels[ns], sizeof labels[ns], "%.120s, %.110s", x->key, sc); /* both within the label */
      } else {
        snprintf(labels[ns], sizeof labels[ns], "%s", x->key);
      }
      ser[ns] = (r2i2_series){m, xs[ns], ys[ns], labels[ns], 1};
      ++ns;
    }
  if (ns == 0)
    return 0;
  char title[300], ylabel[300];
  if (cmp) {
    char sc[200];
    int nrich = 0;
    for (int k = 0; k < nq; ++k)
      nrich += q[k * nc + nc - 1].richardson;
    short_compared(g, nc - 1, sc, sizeof sc);
    const char *dot = strrchr(g->ckey, '.');
    snprintf(title, sizeof title, "what accuracy costs in time, per %s", dot ? dot + 1 : g->ckey);
    snprintf(ylabel, sizeof ylabel, "relative error against %s, %s [-]", sc,
             nrich == nq ? "extrapolated" : nrich == 0 ? "finest level" : "see accuracy.csv");
  }
  r2i2_plot_opts po = {cmp ? title : "what accuracy costs in time", "wall time of the run [s]",
                       cmp ? ylabel : "estimated relative error [1]", 0, 0, 1, 1, 0};
  return r2i2_plot_lines(path, &po, ns, ser);
}

int r2i2_study_accuracy(const char *case_dir, const r2i2_study_args *a, const r2i2_sweep_opts *o, r2i2_log *log)
{
  int rc = 0;
  study_axes *g = calloc(1, sizeof *g);
  R2I2_CHECK(g, R2I2_MEMORY, "cannot allocate the study");
  R2I2_CALL_GOTO(rc, out, parse_ladder(case_dir, a, o, log, g));
  R2I2_CALL_GOTO(rc, out, parse_compare(case_dir, a->compare, o, g));
  int L = g->L, nc = g->nc, np = g->np, cmp = g->ckey[0] != '\0', N = nc * L;

  /* the points: compared value c at level i */
  r2i2_sweep_point pts[MAX_COMPARE * MAX_LEVELS];
  int nsets = np + cmp;
  char *text = malloc((size_t)N * (size_t)nsets * SET_LEN);
  R2I2_CHECK_GOTO(rc, out, text, R2I2_MEMORY, "cannot allocate the study's %d runs", N);
  for (int c = 0; c < nc; ++c)
    for (int i = 0; i < L; ++i) {
      r2i2_sweep_point *pt = &pts[run_index(g, c, i)];
      pt->nsets = nsets;
      for (int j = 0; j < nsets; ++j) {
        char *t = &text[((size_t)run_index(g, c, i) * (size_t)nsets + (size_t)j) * SET_LEN];
        if (j < np)
          snprintf(t, SET_LEN, "%s=%s", g->keys[j], g->vals[j][i]);
        else
          snprintf(t, SET_LEN, "%s=%s", g->ckey, g->cvals[c]);
        pt->sets[j] = t;
      }
    }
  r2i2_sweep_opts so = *o;
  so.folder = "study-accuracy";
  if (so.jobs == 0)
    so.jobs = 1; /* one at a time: the wall times are what each run costs alone */
  int status[MAX_COMPARE * MAX_LEVELS];
  r2i2_sweep_report rep;
  int rs = r2i2_sweep_points(case_dir, N, pts, &so, log, status, &rep);
  free(text); /* the runs' settings are read by the sweep only */
  R2I2_CALL_GOTO(rc, out, rs);
  if (!rep.root)
    goto out;

  /* read every run */
  r2i2_scalar_list lists[MAX_COMPARE * MAX_LEVELS];
  memset(lists, 0, sizeof lists);
  int ok[MAX_COMPARE * MAX_LEVELS];
  double wall[MAX_COMPARE * MAX_LEVELS];
  for (int k = 0; k < N; ++k) {
    char path[1300];
    ok[k] = status[k] == 0 && r2i2_summary_read_scalars(r2i2_sweep_point_summary(case_dir, &so, k, path, sizeof path),
                                                        &lists[k]) == 0;
    r2i2_error_clear();
    const r2i2_scalar *w = ok[k] ? r2i2_scalar_find(&lists[k], "wall_time") : NULL;
    wall[k] = w ? w->value : NAN;
  }
  qoi *q = calloc(MAX_Q * MAX_COMPARE, sizeof *q);
  R2I2_CHECK_GOTO(rc, done, q, R2I2_MEMORY, "cannot allocate the study");
  int nq = 0;
  /* the quantities: those of the reference's finest run (the only finest without --compare) */
  int fk = run_index(g, nc - 1, L - 1);
  const r2i2_scalar_list *fine = ok[fk] ? &lists[fk] : NULL;
  char refname[SET_LEN];
  snprintf(refname, sizeof refname, "%s=%s", g->ckey, cmp ? g->cvals[nc - 1] : "");
  R2I2_CHECK_GOTO(rc, done, fine, R2I2_NUMERIC,
                  "study accuracy: the finest level%s%s failed (exit %d); see %s/study-accuracy/%03d", cmp ? " of " : "",
                  cmp ? refname : "", status[fk], case_dir, fk);
  if (a->nreport) {
    for (int r = 0; r < a->nreport && nq < MAX_Q; ++r) {
      const r2i2_scalar *x = r2i2_scalar_find(fine, a->report[r]);
      R2I2_CHECK_GOTO(rc, done, x, R2I2_USAGE, "study accuracy: --report '%s' is not in the finest run's summary.json",
                      a->report[r]);
      snprintf(q[nq * nc].key, sizeof q[nq * nc].key, "%s", x->key);
      snprintf(q[nq * nc].unit, sizeof q[nq * nc].unit, "%s", x->unit);
      ++nq;
    }
  } else {
    for (int i = 0; i < fine->n && nq < MAX_Q; ++i)
      for (int d = 0; default_suffixes[d]; ++d)
        if (ends_with(fine->items[i].key, default_suffixes[d]) && isfinite(fine->items[i].value) &&
            fine->items[i].value != 0 && strncmp(fine->items[i].key, "stages.", 7) != 0) {
          snprintf(q[nq * nc].key, sizeof q[nq * nc].key, "%s", fine->items[i].key);
          snprintf(q[nq * nc].unit, sizeof q[nq * nc].unit, "%s", fine->items[i].unit);
          ++nq;
          break;
        }
  }
  R2I2_CHECK_GOTO(rc, done, nq > 0, R2I2_USAGE, "study accuracy: no quantity of interest found; name them with --report KEY");
  for (int k = 0; k < nq; ++k) {
    for (int c = 0; c < nc; ++c) {
      qoi *x = &q[k * nc + c];
      if (c > 0) {
        memcpy(x->key, q[k * nc].key, sizeof x->key); /* the first compared value's, another element */
        memcpy(x->unit, q[k * nc].unit, sizeof x->unit);
      }
      for (int i = 0; i < L; ++i) {
        const r2i2_scalar *s = ok[run_index(g, c, i)] ? r2i2_scalar_find(&lists[run_index(g, c, i)], x->key) : NULL;
        x->v[i] = s ? s->value : NAN;
      }
      estimate(x, L, g->ratio);
    }
    common_reference(&q[k * nc], nc, L);
  }

  char path[1300];
  snprintf(path, sizeof path, "%s/study-accuracy/accuracy.csv", case_dir);
  R2I2_CALL_GOTO(rc, done, write_csv(path, g, q, nq, wall));
  print_table(g, q, nq, wall, status);
  snprintf(path, sizeof path, "%s/study-accuracy/accuracy.png", case_dir);
  R2I2_CALL_GOTO(rc, done, write_plot(path, g, q, nq, wall));
  if (cmp)
    printf("%d runs (%d levels x %d values): ", rep.npoints, L, nc);
  else
    printf("%d level(s): ", rep.npoints);
  printf("%d run, %d done earlier, %d failed; table in %s/study-accuracy/accuracy.csv, plot accuracy.png\n", rep.nrun,
         rep.nreused, rep.nfailed, case_dir);
done:
  for (int k = 0; k < N; ++k)
    if (ok[k])
      r2i2_scalar_list_free(&lists[k]);
  free(q);
out:
  free(g);
  return rc;
}
