#include "study/sweep.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include "case/case.h"
#include "case/reader.h"
#include "core/error.h"
#include "core/pool.h"
#include "core/units.h"
#include "io/summary.h"
#include "plot/plot.h"
#include "scene/scene.h"
#include "study/par.h"

typedef struct {
  char key[256];
  int nvalues;
  char *values[R2I2_SWEEP_MAX_VALUES];
} sweep_param;

typedef struct {
  int nparams;
  sweep_param p[R2I2_SWEEP_MAX_PARAMS];
  char *buf; /* storage of the split values */
} sweep_grid;

static void grid_free(sweep_grid *g) { free(g->buf); }

int r2i2_split_values(const char *option, const char *text, char *s, char **out, int max, int *count)
{
  int k = 0, depth = 0;
  char *start = s;
  for (char *c = s;; ++c) {
    if (*c == '[' || *c == '{')
      ++depth;
    else if (*c == ']' || *c == '}')
      --depth;
    if ((*c == ',' && depth == 0) || *c == '\0') {
      int end = *c == '\0';
      *c = '\0';
      while (*start == ' ')
        ++start;
      R2I2_CHECK(*start, R2I2_USAGE, "%s '%s': an empty value", option, text);
      R2I2_CHECK(k < max, R2I2_USAGE, "%s '%s': more than %d values", option, text, max);
      out[k++] = start;
      start = c + 1;
      if (end)
        break;
    }
  }
  R2I2_CHECK(depth == 0, R2I2_USAGE, "%s '%s': unbalanced brackets", option, text);
  *count = k;
  return 0;
}

/* "key=v1,v2" -> key and values; commas inside brackets belong to the value. */
static int parse_param(const char *text, sweep_param *p, char **storage)
{
  const char *eq = strchr(text, '=');
  R2I2_CHECK(eq && eq > text, R2I2_USAGE, "--param '%s': expected KEY=V1,V2,...", text);
  R2I2_CHECK((size_t)(eq - text) < sizeof p->key, R2I2_USAGE, "--param '%s': key too long", text);
  memcpy(p->key, text, (size_t)(eq - text));
  p->key[eq - text] = '\0';
  char *v = *storage;
  strcpy(v, eq + 1);
  *storage += strlen(eq + 1) + 1;
  return r2i2_split_values("--param", text, v, p->values, R2I2_SWEEP_MAX_VALUES, &p->nvalues);
}

static int make_grid(int nparams, const char *const *params, sweep_grid *g, int *npoints)
{
  memset(g, 0, sizeof *g);
  R2I2_CHECK(nparams >= 1 && nparams <= R2I2_SWEEP_MAX_PARAMS, R2I2_USAGE,
             "a sweep needs 1 to %d --param options, got %d", R2I2_SWEEP_MAX_PARAMS, nparams);
  size_t total = 0;
  for (int i = 0; i < nparams; ++i)
    total += strlen(params[i]) + 1;
  g->buf = malloc(total);
  R2I2_CHECK(g->buf, R2I2_MEMORY, "cannot allocate the sweep grid");
  char *storage = g->buf;
  long n = 1;
  for (int i = 0; i < nparams; ++i) {
    R2I2_CALL(parse_param(params[i], &g->p[i], &storage));
    n *= g->p[i].nvalues;
    R2I2_CHECK(n <= 100000, R2I2_USAGE, "the sweep grid has more than 100000 points");
  }
  g->nparams = nparams;
  *npoints = (int)n;
  return 0;
}

/* The value index of parameter j at point k (mixed radix, the last parameter fastest). */
static int value_index(const sweep_grid *g, int k, int j)
{
  for (int i = g->nparams - 1; i > j; --i)
    k /= g->p[i].nvalues;
  return k % g->p[j].nvalues;
}

static int mkdir_p(const char *path)
{
  if (mkdir(path, 0777) == 0 || errno == EEXIST)
    return 0;
  R2I2_FAIL(R2I2_IO, "cannot create folder '%s': %s", path, strerror(errno));
}

/* FNV-1a, 64 bits: a fingerprint, not a cryptographic hash. */
static unsigned long long fnv(unsigned long long h, const void *data, size_t n)
{
  const unsigned char *p = data;
  for (size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

static unsigned long long fnv_stream(unsigned long long h, FILE *f)
{
  unsigned char buf[8192];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, f)) > 0)
    h = fnv(h, buf, n);
  return h;
}

static int by_name(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

/* The case as this point resolves it (case.yaml with every override, material cards)
 * and the bytes of the case folder's files (an SVG pattern), README files aside. */
static int case_fingerprint(const r2i2_case *c, const char *case_dir, unsigned long long *out)
{
  unsigned long long h = 1469598103934665603ull;
  FILE *tmp = tmpfile();
  R2I2_CHECK(tmp, R2I2_IO, "cannot open a temporary file: %s", strerror(errno));
  int rc = r2i2_case_write_resolved(c, tmp);
  if (rc == 0) {
    rewind(tmp);
    h = fnv_stream(h, tmp);
  }
  fclose(tmp);
  R2I2_CALL(rc);
  DIR *d = opendir(case_dir);
  R2I2_CHECK(d, R2I2_IO, "cannot read the case folder '%s': %s", case_dir, strerror(errno));
  char *names[256];
  int n = 0;
  for (struct dirent *e; (e = readdir(d)) && n < 256;) {
    if (e->d_name[0] == '.' || !strncmp(e->d_name, "README", 6))
      continue;
    char path[1300];
    struct stat st;
    snprintf(path, sizeof path, "%s/%s", case_dir, e->d_name);
    if (stat(path, &st) == 0 && S_ISREG(st.st_mode) && (names[n] = strdup(e->d_name)))
      ++n;
  }
  closedir(d);
  qsort(names, (size_t)n, sizeof *names, by_name);
  for (int i = 0; i < n; ++i) {
    char path[1300];
    snprintf(path, sizeof path, "%s/%s", case_dir, names[i]);
    h = fnv(h, names[i], strlen(names[i]) + 1);
    FILE *f = fopen(path, "rb");
    if (f) {
      h = fnv_stream(h, f);
      fclose(f);
    }
    free(names[i]);
  }
  *out = h;
  return 0;
}

static void yaml_quoted(char *buf, size_t n, size_t *len, const char *text)
{
  for (const char *c = text; *c; ++c) {
    const char *esc = *c == '"' ? "\\\"" : *c == '\\' ? "\\\\" : NULL;
    int w = esc ? snprintf(buf + *len, *len < n ? n - *len : 0, "%s", esc)
                : snprintf(buf + *len, *len < n ? n - *len : 0, "%c", *c);
    *len += (size_t)(w > 0 ? w : 0);
  }
}

/* point.yaml: what the point runs with. A point is done when its point.yaml is this
 * text and its results are complete. */
static int point_text(const r2i2_sweep_point *pt, const r2i2_sweep_opts *o, unsigned long long fp, int k,
                      char *buf, size_t n)
{
  size_t len = 0;
  len += (size_t)snprintf(buf, n, "# r2i2 sweep point %d: rerun when any of this changes\n"
                                  "case_fingerprint: \"%016llx\"\nsets:\n",
                          k, fp);
  for (int i = 0; i < o->nsets + pt->nsets; ++i) {
    const char *set = i < o->nsets ? o->sets[i] : pt->sets[i - o->nsets];
    len += (size_t)snprintf(buf + len, len < n ? n - len : 0, "  - \"");
    yaml_quoted(buf, n, &len, set);
    len += (size_t)snprintf(buf + len, len < n ? n - len : 0, "\"\n");
  }
  R2I2_CHECK(len < n, R2I2_USAGE, "sweep point %d: overrides too long", k);
  return 0;
}

static int point_done(const char *dir, const char *text)
{
  char path[1300], have[8192];
  snprintf(path, sizeof path, "%s/point.yaml", dir);
  FILE *f = fopen(path, "r");
  if (!f)
    return 0;
  size_t n = fread(have, 1, sizeof have - 1, f);
  have[n] = '\0';
  fclose(f);
  if (strcmp(have, text) != 0)
    return 0;
  snprintf(path, sizeof path, "%s/results/summary.json", dir);
  r2i2_scalar_list l;
  if (r2i2_summary_read_scalars(path, &l) < 0) {
    r2i2_error_clear();
    return 0;
  }
  const r2i2_scalar *c = r2i2_scalar_find(&l, "complete");
  int done = c && c->value == 1;
  r2i2_scalar_list_free(&l);
  return done;
}

static int point_sets(const r2i2_sweep_point *pt, const r2i2_sweep_opts *o, const char **sets)
{
  int n = 0;
  for (int i = 0; i < o->nsets && n < 128; ++i)
    sets[n++] = o->sets[i];
  for (int j = 0; j < pt->nsets; ++j)
    sets[n++] = pt->sets[j];
  return n;
}

static const char *folder_of(const r2i2_sweep_opts *o) { return o->folder ? o->folder : "sweep"; }

/* In the child (a pool job): run one point; the pool exits with the CLI's status. */
static int run_point(const char *case_dir, const char *dir, const r2i2_sweep_point *pt, int k,
                     const r2i2_sweep_opts *o)
{
  const char *sets[128 + R2I2_SWEEP_MAX_PARAMS * 2];
  int n = point_sets(pt, o, sets);
  r2i2_log *log = NULL;
  r2i2_case *c = NULL;
  int rc = r2i2_log_create(R2I2_LOG_WARN, &log);
  if (rc == 0)
    rc = r2i2_case_load(case_dir, n, sets, log, &c);
  if (rc == 0) {
    /* the points share one mesh cache: those with the same layout and mesh mesh it once */
    char cache[4200];
    if (o->mesh_cache)
      snprintf(cache, sizeof cache, "%s", o->mesh_cache);
    else
      snprintf(cache, sizeof cache, "%s/%s/mesh-cache", case_dir, folder_of(o));
    r2i2_run_opts ro = {.stop = o->stop, .results_parent = dir, .mesh_cache = cache};
    r2i2_run_report rr;
    rc = r2i2_scene_run(c, log, &ro, &rr);
  }
  if (rc < 0) {
    fprintf(stderr, "r2i2: sweep point %d (%s): ", k, dir);
    r2i2_error_print(stderr, 0);
  }
  r2i2_case_destroy(&c);
  r2i2_log_destroy(&log);
  return rc;
}


/* The folder a point's results live in, named by its own values, so that another sweep
 * of the same case never runs into it: "points/mesh.size_min=2mm,mesh.size_max=4mm"
 * (characters other than letters, digits and . , = + - become _ ; spaces go). A name
 * longer than 200 characters becomes "points/p-" and the FNV-1a hash of the values. */
static void point_name(const r2i2_sweep_point *pt, char *buf, size_t n)
{
  size_t len = (size_t)snprintf(buf, n, "points/");
  unsigned long long h = 1469598103934665603ull;
  for (int j = 0; j < pt->nsets; ++j) {
    h = fnv(h, pt->sets[j], strlen(pt->sets[j]) + 1);
    if (j && len + 1 < n)
      buf[len++] = ',';
    for (const char *c = pt->sets[j]; *c && len + 1 < n; ++c) {
      if (*c == ' ')
        continue;
      int keep = (*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') ||
                 strchr(".,=+-", *c);
      buf[len++] = keep ? *c : '_';
    }
  }
  buf[len < n ? len : n - 1] = '\0';
  if (len > 7 + 200 || len + 1 >= n)
    snprintf(buf, n, "points/p-%016llx", h);
}

/* CASE/<folder>/NNN is a link to the point's folder ("points/NAME", relative, so the case
 * folder can move): the address studies read point k's results by. An NNN that is a real
 * folder (an earlier r2i2's numbered sweep) is kept, renamed to points/earlier-NNN. */
static int link_point(const char *case_dir, const r2i2_sweep_opts *o, int k, const char *name)
{
  char link[1300], target[1300];
  snprintf(link, sizeof link, "%s/%s/%03d", case_dir, folder_of(o), k);
  struct stat st;
  if (lstat(link, &st) == 0 && S_ISDIR(st.st_mode)) {
    char kept[1300];
    snprintf(kept, sizeof kept, "%s/%s/points/earlier-%03d", case_dir, folder_of(o), k);
    R2I2_CHECK(rename(link, kept) == 0, R2I2_IO, "cannot keep the earlier sweep's '%s' as '%s': %s", link, kept,
               strerror(errno));
  }
  ssize_t len = readlink(link, target, sizeof target - 1);
  if (len >= 0) {
    target[len] = '\0';
    if (!strcmp(target, name))
      return 0;
    R2I2_CHECK(unlink(link) == 0, R2I2_IO, "cannot replace the link '%s': %s", link, strerror(errno));
  } else if (lstat(link, &st) == 0) {
    R2I2_FAIL(R2I2_IO, "'%s' is neither a folder nor a link of a sweep: move it away", link);
  }
  R2I2_CHECK(symlink(name, link) == 0, R2I2_IO, "cannot link '%s' to '%s': %s", link, name, strerror(errno));
  return 0;
}

/* Links NNN from an earlier, longer sweep: gone (the points they named stay). */
static void unlink_stale_points(const char *case_dir, const r2i2_sweep_opts *o, int npoints)
{
  for (int k = npoints; k < 1000; ++k) {
    char link[1300];
    struct stat st;
    snprintf(link, sizeof link, "%s/%s/%03d", case_dir, folder_of(o), k);
    if (lstat(link, &st) != 0)
      break;
    if (S_ISLNK(st.st_mode))
      unlink(link);
  }
}

const char *r2i2_sweep_point_summary(const char *case_dir, const r2i2_sweep_opts *o, int k, char *buf, size_t n)
{
  snprintf(buf, n, "%s/%s/%03d/results/summary.json", case_dir, folder_of(o), k);
  return buf;
}

/* This rank's points through the process pool: job j is point rank + j * nranks
 * (round-robin over the ranks). */
typedef struct {
  const char *case_dir;
  const r2i2_sweep_point *pts;
  const r2i2_sweep_opts *o;
  r2i2_log *log;
  const unsigned long long *fp;
  const char (*names)[256];
  const int *dup;
  int rank, nranks, npoints;
  int *status;
  r2i2_sweep_report *rep;
  char dir[1200];           /* the folder of the point being started (read by its child) */
} sweep_jobs;

static int job_point(const sweep_jobs *sj, int j) { return sj->rank + j * sj->nranks; }

/* A point not done yet: its folder and point.yaml, then 1 (run it); 0 for a point that
 * repeats another's values or was done earlier with the same case and values. */
static int prepare_point(void *ctx, int j)
{
  sweep_jobs *sj = ctx;
  const r2i2_sweep_opts *o = sj->o;
  int k = job_point(sj, j);
  char text[8192], path[1300];
  if (sj->dup[k] >= 0) {
    r2i2_log_info(sj->log, "sweep point %d: the same values as point %d, not run twice", k, sj->dup[k]);
    return 0;
  }
  snprintf(sj->dir, sizeof sj->dir, "%s/%s/%s", sj->case_dir, folder_of(o), sj->names[k]);
  R2I2_CALL(mkdir_p(sj->dir));
  R2I2_CALL(point_text(&sj->pts[k], o, sj->fp[k], k, text, sizeof text));
  if (!o->force && point_done(sj->dir, text)) {
    sj->rep->nreused++;
    r2i2_log_info(sj->log, "sweep point %d: done earlier with the same case and values (%s/results), not run again",
                  k, sj->dir);
    return 0;
  }
  snprintf(path, sizeof path, "%s/point.yaml", sj->dir);
  FILE *f = fopen(path, "w");
  R2I2_CHECK(f, R2I2_IO, "cannot write '%s': %s", path, strerror(errno));
  fputs(text, f);
  R2I2_CHECK(fclose(f) == 0, R2I2_IO, "cannot write '%s'", path);
  sj->rep->nrun++;
  if (sj->nranks > 1)
    r2i2_log_info(sj->log, "sweep point %d/%d started (%s) on rank %d of %d", k + 1, sj->npoints, sj->dir, sj->rank,
                  sj->nranks);
  else
    r2i2_log_info(sj->log, "sweep point %d/%d started (%s)", k + 1, sj->npoints, sj->dir);
  return 1;
}

static int run_point_job(void *ctx, int j)
{
  const sweep_jobs *sj = ctx;
  int k = job_point(sj, j);
  return run_point(sj->case_dir, sj->dir, &sj->pts[k], k, sj->o);
}

static int point_ended(void *ctx, int j, int status)
{
  sweep_jobs *sj = ctx;
  int k = job_point(sj, j);
  sj->status[k] = status;
  if (status)
    sj->rep->nfailed++;
  r2i2_log_info(sj->log, "sweep point %d %s", k, status ? "failed" : "finished");
  return 0;
}

int r2i2_sweep_points(const char *case_dir, int npoints, const r2i2_sweep_point *pts, const r2i2_sweep_opts *o,
                      r2i2_log *log, int *status, r2i2_sweep_report *rep)
{
  memset(rep, 0, sizeof *rep);
  int rank = r2i2_par_rank(), nranks = r2i2_par_size(), rc = 0;
  rep->root = rank == 0;
  rep->nranks = nranks;
  unsigned long long *fp = calloc((size_t)npoints, sizeof *fp);
  char (*names)[256] = NULL;
  int *dup = NULL;
  R2I2_CHECK_GOTO(rc, done, fp, R2I2_MEMORY, "cannot allocate %d sweep points", npoints);
  memset(status, 0, (size_t)npoints * sizeof *status);
  /* every point must be a valid case before anything runs */
  for (int k = 0; k < npoints; ++k) {
    const char *sets[128 + R2I2_SWEEP_MAX_PARAMS * 2];
    int n = point_sets(&pts[k], o, sets);
    r2i2_case *c = NULL;
    rc = r2i2_case_load(case_dir, n, sets, NULL, &c);
    if (rc == 0)
      rc = case_fingerprint(c, case_dir, &fp[k]);
    r2i2_case_destroy(&c);
    if (rc < 0) {
      r2i2_error_prefix(rc, "sweep point %d: ", k);
      goto done;
    }
  }
  rep->npoints = npoints;
  char dir[1200];
  snprintf(dir, sizeof dir, "%s/%s", case_dir, folder_of(o));
  R2I2_CALL_GOTO(rc, done, mkdir_p(dir));
  snprintf(dir, sizeof dir, "%s/%s/points", case_dir, folder_of(o));
  R2I2_CALL_GOTO(rc, done, mkdir_p(dir));
  /* each point's folder by its values; a value given twice runs once */
  names = calloc((size_t)npoints, sizeof *names);
  dup = calloc((size_t)npoints, sizeof *dup);
  R2I2_CHECK_GOTO(rc, done, names && dup, R2I2_MEMORY, "cannot allocate %d sweep points", npoints);
  for (int k = 0; k < npoints; ++k) {
    point_name(&pts[k], names[k], sizeof names[k]);
    dup[k] = -1;
    for (int j = 0; j < k && dup[k] < 0; ++j)
      if (!strcmp(names[j], names[k]))
        dup[k] = j;
    if (k % nranks == rank) /* each rank links its own points */
      R2I2_CALL_GOTO(rc, done, link_point(case_dir, o, k, names[k]));
  }
  if (rank == 0)
    unlink_stale_points(case_dir, o, npoints);
  int jobs = o->jobs > 0 ? o->jobs : nranks > 1 ? 1 : (int)sysconf(_SC_NPROCESSORS_ONLN);
  sweep_jobs sj = {case_dir, pts, o, log, fp, (const char(*)[256])names, dup, rank, nranks, npoints, status, rep, ""};
  r2i2_pool pool = {jobs, o->stop, prepare_point, run_point_job, point_ended, &sj};
  int nmine = npoints > rank ? (npoints - rank + nranks - 1) / nranks : 0;
  R2I2_CALL_GOTO(rc, done, r2i2_pool_run(&pool, nmine));
  /* every rank learns every point's status and the counts */
  r2i2_par_max_ints(status, npoints);
  for (int k = 0; k < npoints; ++k)
    if (dup[k] >= 0)
      status[k] = status[dup[k]];
  int c3[3] = {rep->nrun, rep->nreused, rep->nfailed};
  r2i2_par_sum_ints(c3, 3);
  rep->nrun = c3[0];
  rep->nreused = c3[1];
  rep->nfailed = c3[2];
  R2I2_CHECK_GOTO(rc, done, !(o->stop && *o->stop), R2I2_INTERRUPT,
                  "sweep interrupted: finished points are kept and a rerun continues with the rest");
done:
  free(fp);
  free(names);
  free(dup);
  return rc;
}

/* The SI value of a sweep value "3 mm" (0.003), and its unit text; 0 if it has none. */
static int value_si(const char *v, double *si, char *unit, size_t n)
{
  char *end = NULL;
  double num = strtod(v, &end), scale = 1, offset = 0;
  r2i2_dim d;
  if (end == v)
    return 0;
  while (*end == ' ')
    ++end;
  if (*end && r2i2_unit_parse(end, &scale, &offset, &d) < 0) {
    r2i2_error_clear();
    return 0;
  }
  *si = num * scale + offset;
  snprintf(unit, n, "%s", end);
  return 1;
}

/* sweep_KEY.png, '.' and '/' of the key as '_' */
static void report_png_name(const char *key, char *buf, size_t n)
{
  snprintf(buf, n, "sweep_%s", key);
  for (char *c = buf; *c; ++c)
    if (*c == '.' || *c == '/')
      *c = '_';
  size_t len = strlen(buf);
  snprintf(buf + len, len < n ? n - len : 0, ".png");
}

static int plot_reports(const char *case_dir, const sweep_grid *g, int npoints, const int *status,
                        const r2i2_scalar_list *lists, const r2i2_sweep_opts *o)
{
  double *xs = malloc((size_t)npoints * 3 * sizeof *xs), *xm = xs ? xs + npoints : NULL, *ym = xm ? xm + npoints : NULL;
  R2I2_CHECK(xs, R2I2_MEMORY, "cannot allocate a plot");
  char xunit[32] = "", first_unit[32] = "";
  int ok = 1, rc = 0, same_unit = 1;
  for (int k = 0; k < npoints && ok; ++k) {
    ok = value_si(g->p[0].values[k], &xs[k], xunit, sizeof xunit);
    if (k == 0)
      snprintf(first_unit, sizeof first_unit, "%s", xunit);
    same_unit &= !strcmp(xunit, first_unit);
  }
  /* the values as given when they share one unit ("1.5 W, 2 W" on a W axis), else SI */
  for (int k = 0; ok && same_unit && k < npoints; ++k)
    xs[k] = strtod(g->p[0].values[k], NULL);
  for (int r = 0; ok && rc == 0 && r < o->nreport; ++r) {
    int m = 0;
    const char *unit = "";
    for (int k = 0; k < npoints; ++k) {
      const r2i2_scalar *s = status[k] ? NULL : r2i2_scalar_find(&lists[k], o->report[r]);
      if (s && isfinite(s->value)) {
        xm[m] = xs[k];
        ym[m++] = s->value;
        unit = s->unit;
      }
    }
    if (m < 1)
      continue;
    char xl[400], yl[400], path[1400], name[220];
    if (same_unit)
      snprintf(xl, sizeof xl, first_unit[0] ? "%s [%s]" : "%s", g->p[0].key, first_unit);
    else
      snprintf(xl, sizeof xl, "%s [SI units]", g->p[0].key);
    snprintf(yl, sizeof yl, unit[0] ? "%s [%s]" : "%s", o->report[r], unit);
    report_png_name(o->report[r], name, sizeof name);
    snprintf(path, sizeof path, "%s/%s/%s", case_dir, folder_of(o), name);
    r2i2_series ser = {m, xm, ym, NULL, 1};
    r2i2_plot_opts po = {"r2i2 sweep", xl, yl, 0, 0, 0, 0, 0};
    rc = r2i2_plot_lines(path, &po, 1, &ser);
  }
  free(xs);
  return rc;
}

/* --report keys that no point's summary has (r2i2 sweep only): an error naming the
 * closest key there is. */
static int check_report_keys(int npoints, const r2i2_scalar_list *lists, int first, const r2i2_sweep_opts *o,
                             const r2i2_sweep_report *rep)
{
  int rc = 0;
  for (int r = 0; o->strict_report && r < o->nreport && rc == 0; ++r) {
    int seen = 0;
    for (int k = 0; k < npoints && !seen; ++k)
      seen = r2i2_scalar_find(&lists[k], o->report[r]) != NULL;
    if (seen || first < 0)
      continue; /* no point succeeded: the failures say why */
    const char **keys = malloc((size_t)(lists[first].n + 1) * sizeof *keys);
    R2I2_CHECK(keys, R2I2_MEMORY, "cannot allocate the report keys");
    for (int i = 0; i < lists[first].n; ++i)
      keys[i] = lists[first].items[i].key;
    keys[lists[first].n] = NULL;
    const char *guess = r2i2_closest_key(o->report[r], keys);
    char mean[300] = "";
    if (guess)
      snprintf(mean, sizeof mean, " (did you mean '%s'?)", guess);
    rc = r2i2_error_set(R2I2_USAGE, __FILE__, __LINE__, __func__,
                        "--report '%s': no point's summary.json has this key%s; the keys there are the columns "
                        "of %s",
                        o->report[r], mean, rep->table);
    free(keys);
  }
  return rc;
}

/* The plots of an earlier sweep's report keys are stale beside this table: removed. */
static void remove_stale_plots(const char *case_dir, const r2i2_sweep_opts *o)
{
  char sdir[1300];
  snprintf(sdir, sizeof sdir, "%s/%s", case_dir, folder_of(o));
  DIR *d = opendir(sdir);
  for (struct dirent *e; d && (e = readdir(d));) {
    size_t len = strlen(e->d_name);
    if (strncmp(e->d_name, "sweep_", 6) || len < 10 || strcmp(e->d_name + len - 4, ".png"))
      continue;
    int current = 0;
    for (int r = 0; r < o->nreport && !current; ++r) {
      char name[220];
      report_png_name(o->report[r], name, sizeof name);
      current = !strcmp(name, e->d_name);
    }
    if (!current) {
      char path[1600];
      snprintf(path, sizeof path, "%s/%s", sdir, e->d_name);
      unlink(path);
    }
  }
  if (d)
    closedir(d);
}

/* stdout: the reported keys per point. */
static void print_table(const sweep_grid *g, int npoints, const int *status, const r2i2_scalar_list *lists,
                        const r2i2_sweep_opts *o)
{
  printf("%-6s", "point");
  for (int j = 0; j < g->nparams; ++j)
    printf("  %-18s", g->p[j].key);
  for (int r = 0; r < o->nreport; ++r)
    printf("  %-22s", o->report[r]);
  printf("\n");
  for (int k = 0; k < npoints; ++k) {
    printf("%-6d", k);
    for (int j = 0; j < g->nparams; ++j)
      printf("  %-18s", g->p[j].values[value_index(g, k, j)]);
    for (int r = 0; r < o->nreport; ++r) {
      const r2i2_scalar *x = r2i2_scalar_find(&lists[k], o->report[r]);
      char cell[64];
      if (status[k])
        snprintf(cell, sizeof cell, "failed (exit %d)", status[k]);
      else if (x)
        snprintf(cell, sizeof cell, "%.6g %s", x->value, x->unit);
      else
        snprintf(cell, sizeof cell, "-");
      printf("  %-22s", cell);
    }
    printf("\n");
  }
}

static int write_table(const char *case_dir, const sweep_grid *g, int npoints, const int *status,
                       const r2i2_sweep_opts *o, r2i2_sweep_report *rep)
{
  r2i2_scalar_list *lists = calloc((size_t)npoints, sizeof *lists);
  R2I2_CHECK(lists, R2I2_MEMORY, "cannot allocate the sweep table");
  int rc = 0, first = -1;
  for (int k = 0; k < npoints; ++k) {
    char path[1300];
    r2i2_sweep_point_summary(case_dir, o, k, path, sizeof path);
    if (status[k] == 0 && r2i2_summary_read_scalars(path, &lists[k]) == 0 && first < 0)
      first = k;
    r2i2_error_clear();
  }
  snprintf(rep->table, sizeof rep->table, "%s/%s/sweep.csv", case_dir, folder_of(o));
  FILE *f = fopen(rep->table, "w");
  R2I2_CHECK_GOTO(rc, done, f, R2I2_IO, "cannot write '%s': %s", rep->table, strerror(errno));
  fprintf(f, "point");
  for (int j = 0; j < g->nparams; ++j)
    fprintf(f, ",%s", g->p[j].key);
  fprintf(f, ",status");
  const r2i2_scalar_list *cols = first >= 0 ? &lists[first] : NULL;
  for (int i = 0; cols && i < cols->n; ++i)
    fprintf(f, *cols->items[i].unit ? ",%s [%s]" : ",%s", cols->items[i].key, cols->items[i].unit);
  fputc('\n', f);
  for (int k = 0; k < npoints; ++k) {
    fprintf(f, "%d", k);
    for (int j = 0; j < g->nparams; ++j)
      fprintf(f, ",\"%s\"", g->p[j].values[value_index(g, k, j)]);
    fprintf(f, ",%d", status[k]);
    for (int i = 0; cols && i < cols->n; ++i) {
      const r2i2_scalar *x = r2i2_scalar_find(&lists[k], cols->items[i].key);
      if (x && isfinite(x->value))
        fprintf(f, ",%.10g", x->value);
      else
        fprintf(f, ",");
    }
    fputc('\n', f);
  }
  R2I2_CHECK_GOTO(rc, done, fclose(f) == 0, R2I2_IO, "cannot write '%s'", rep->table);

  R2I2_CALL_GOTO(rc, done, check_report_keys(npoints, lists, first, o, rep));
  remove_stale_plots(case_dir, o);
  print_table(g, npoints, status, lists, o);

  /* one parameter with values that have units: plot each reported key against it */
  if (g->nparams == 1 && o->nreport > 0)
    R2I2_CALL_GOTO(rc, done, plot_reports(case_dir, g, npoints, status, lists, o));
done:
  for (int k = 0; k < npoints; ++k)
    r2i2_scalar_list_free(&lists[k]);
  free(lists);
  return rc;
}

int r2i2_sweep_run(const char *case_dir, int nparams, const char *const *params, const r2i2_sweep_opts *o,
                   r2i2_log *log, r2i2_sweep_report *rep)
{
  memset(rep, 0, sizeof *rep);
  sweep_grid g;
  int npoints = 0, rc = 0;
  int *status = NULL;
  r2i2_sweep_point *pts = NULL;
  char (*text)[1024] = NULL;
  R2I2_CALL_GOTO(rc, done, make_grid(nparams, params, &g, &npoints));
  status = calloc((size_t)npoints, sizeof *status);
  pts = calloc((size_t)npoints, sizeof *pts);
  text = calloc((size_t)npoints * (size_t)g.nparams, sizeof *text);
  R2I2_CHECK_GOTO(rc, done, status && pts && text, R2I2_MEMORY, "cannot allocate %d sweep points", npoints);
  for (int k = 0; k < npoints; ++k) {
    for (int j = 0; j < g.nparams; ++j) {
      char *t = text[k * g.nparams + j];
      snprintf(t, 1024, "%s=%s", g.p[j].key, g.p[j].values[value_index(&g, k, j)]);
      pts[k].sets[j] = t;
    }
    pts[k].nsets = g.nparams;
  }
  R2I2_CALL_GOTO(rc, done, r2i2_sweep_points(case_dir, npoints, pts, o, log, status, rep));
  if (rep->root)
    R2I2_CALL_GOTO(rc, done, write_table(case_dir, &g, npoints, status, o, rep));
done:
  free(status);
  free(pts);
  free(text);
  grid_free(&g);
  return rc;
}
