/* `r2i2 inverse`: the evaluations. A design is evaluated by a run of the case with the
 * design's overrides, in a process of its own (core/pool.h); the runs of all targets
 * share `jobs` slots, a design two targets ask for at once is run by one of them (a
 * claim), and the measured responses are kept in cache files that a rerun reuses. */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"
#include "core/pool.h"
#include "io/summary.h"
#include "opt/inverse_private.h"
#include "opt/surface.h"
#include "scene/scene.h"

/* ---- files and folders ---- */
int r2i2_inverse_mkdir(const char *path)
{
  if (mkdir(path, 0777) == 0 || errno == EEXIST)
    return 0;
  R2I2_FAIL(R2I2_IO, "cannot create folder '%s': %s", path, strerror(errno));
}

static int rm_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
  (void)st;
  (void)flag;
  (void)ftw;
  return remove(path);
}

void r2i2_inverse_rm_tree(const char *path) { nftw(path, rm_entry, 16, FTW_DEPTH | FTW_PHYS); }

/* ---- one evaluation: the case run with the design, in its own process ---- */

/* A batch in the pool: the batch and the inverse it belongs to. */
typedef struct {
  const inv_ctx *ic;
  const inv_batch *b;
} inv_batch_run;

/* In the child (a pool job): the case run with design xf, results in run_dir. */
static int run_design(const inv_ctx *ic, const double *xf, const char *run_dir)
{
  inv_sets s;
  r2i2_inverse_design_sets(ic, xf, &s);
  r2i2_log *log = NULL;
  r2i2_case *c = NULL;
  int rc = r2i2_log_create(R2I2_LOG_WARN, &log);
  if (rc == 0)
    rc = r2i2_inverse_mkdir(run_dir);
  if (rc == 0)
    rc = r2i2_case_load(ic->case_dir, s.n, s.sets, log, &c);
  if (rc == 0 && ic->spec->objective == INV_OBJ_SURFACE)
    c->outputs[R2I2_OUT_SHAPE] = 1; /* the mid-surface, in fields.h5 */
  if (rc == 0) {
    r2i2_run_opts ro = {.stop = ic->o->stop, .results_parent = run_dir};
    r2i2_run_report rr;
    rc = r2i2_scene_run(c, log, &ro, &rr);
  }
  if (rc < 0) {
    fprintf(stderr, "r2i2: inverse evaluation (%s): ", run_dir);
    r2i2_error_print(stderr, 0);
  }
  r2i2_case_destroy(&c);
  r2i2_log_destroy(&log);
  return rc;
}

/* The measured angle (deg) of a finished run, NAN if the run failed; the run's
 * summary is kept as runs/NAME.json and the rest of its results removed. */
static int finish_run(const inv_ctx *ic, const char *run_dir, int status, double *angle)
{
  *angle = NAN;
  R2I2_CHECK(!(ic->o->stop && *ic->o->stop), R2I2_INTERRUPT,
             "inverse design interrupted: the evaluations done are kept in %s/cache and a rerun reuses them", ic->out);
  char path[1400], keep[1400];
  snprintf(path, sizeof path, "%s/results/summary.json", run_dir);
  snprintf(keep, sizeof keep, "%s.json", run_dir);
  r2i2_scalar_list l = {0, NULL};
  if (status == 0 && r2i2_summary_read_scalars(path, &l) == 0) {
    const r2i2_scalar *s = r2i2_scalar_find(&l, ic->spec->measure);
    if (ic->spec->objective == INV_OBJ_SURFACE) {
      char h5[1400];
      snprintf(h5, sizeof h5, "%s/results/fields.h5", run_dir);
      r2i2_opt_midsurface m;
      int rc = r2i2_opt_midsurface_read(h5, &m);
      double *n = rc == 0 ? malloc((size_t)ic->spec->npts * 3 * sizeof *n) : NULL;
      if (rc == 0 && n)
        rc = r2i2_opt_midsurface_normals(&m, ic->spec->npts, ic->spec->pts, n, h5);
      if (rc == 0 && n)
        *angle = r2i2_opt_normal_misfit(ic->spec->npts, n, ic->spec->target_normals, ic->spec->align, NULL);
      if (rc < 0) {
        fprintf(stderr, "r2i2: inverse evaluation (%s): ", run_dir);
        r2i2_error_print(stderr, 0);
      }
      free(n);
      r2i2_opt_midsurface_free(&m);
    } else if (s && isfinite(s->value) && !strcmp(s->unit, "deg"))
      *angle = s->value;
    rename(path, keep);
  }
  r2i2_error_clear();
  r2i2_scalar_list_free(&l);
  if (!isfinite(*angle))
    fprintf(stderr, "r2i2: inverse: evaluation %s gave no %s (exit %d); counted as failed, see its run.log\n",
            run_dir, ic->spec->measure, status);
  else
    r2i2_inverse_rm_tree(run_dir);
  return 0;
}

int r2i2_inverse_jobs(const inv_ctx *ic) { return ic->o->jobs > 0 ? ic->o->jobs : ic->spec->jobs; }

static int batch_prepare(void *ctx, int j)
{
  const inv_batch *b = ((const inv_batch_run *)ctx)->b;
  if (b->run && !b->run[j])
    return 0;
  if (b->what)
    r2i2_log_info(b->log, "inverse: %s %d of %d running", b->what, j + 1, b->n);
  return 1;
}

static int batch_run(void *ctx, int j)
{
  const inv_batch_run *br = ctx;
  return run_design(br->ic, br->b->x[j], br->b->dirs[j]);
}

static int batch_done(void *ctx, int j, int status)
{
  const inv_batch_run *br = ctx;
  const inv_batch *b = br->b;
  const inv_spec *sp = br->ic->spec;
  R2I2_CALL(finish_run(br->ic, b->dirs[j], status, &b->response[j]));
  if (b->cache)
    R2I2_CALL(r2i2_opt_cache_store(b->cache, b->key[j], b->x[j], b->response[j]));
  if (b->what)
    r2i2_log_info(b->log, "inverse: %s %d: %s = %.4g %s", b->what, j + 1, sp->measure, b->response[j],
                  sp->objective == INV_OBJ_SURFACE ? "deg^2" : "deg");
  return 0;
}

int r2i2_inverse_run_designs(const inv_ctx *ic, const inv_batch *b)
{
  inv_batch_run br = {ic, b};
  r2i2_pool pool = {r2i2_inverse_jobs(ic), NULL, batch_prepare, batch_run, batch_done, &br};
  return r2i2_pool_run(&pool, b->n);
}

/* At most `jobs` membrane runs at once over all targets: a run holds an flock on one of
 * the files runs/slot-0 .. slot-(jobs-1) (released when it closes, or when it dies).
 * Targets that wait (for a slot or for another target's run) use no CPU, so every target
 * runs at once and the cores go to whichever has a design to run. */
static int take_slot(const inv_ctx *ic, int *fd)
{
  int jobs = r2i2_inverse_jobs(ic);
  for (;;) {
    for (int i = 0; i < jobs; ++i) {
      char path[1400];
      snprintf(path, sizeof path, "%s/runs/slot-%d", ic->out, i);
      int f = open(path, O_CREAT | O_RDWR, 0666);
      R2I2_CHECK(f >= 0, R2I2_IO, "cannot open '%s': %s", path, strerror(errno));
      if (flock(f, LOCK_EX | LOCK_NB) == 0) {
        *fd = f;
        return 0;
      }
      close(f);
    }
    R2I2_CHECK(!(ic->o->stop && *ic->o->stop), R2I2_INTERRUPT, "inverse design interrupted");
    sleep(1);
  }
}

/* A design two targets ask for at once is run by one of them: the first creates
 * runs/claim-KEY with its process id, the other waits for the result to appear in its
 * cache (it rereads the claimant's file). A claim whose process has ended without a result
 * is taken over; claims left by an interrupted run are removed when the next one starts. */
static int wait_for_claim(inv_eval_ctx *e, int n, const double *xf, double *response, int *claimed, char *claim,
                          size_t nclaim)
{
  const inv_spec *sp = e->ic->spec;
  long key[R2I2_OPT_MAX_VARS];
  size_t len = (size_t)snprintf(claim, nclaim, "%s/runs/claim", e->ic->out);
  for (int k = 0; k < n; ++k) {
    const inv_var *v = &sp->vars[sp->free_var[k]];
    key[k] = lround((xf[k] - v->lower) / v->resolution);
    len += (size_t)snprintf(claim + len, len < nclaim ? nclaim - len : 0, "-%ld", key[k]);
  }
  *claimed = 0;
  for (int waited = 0;; ++waited) {
    FILE *f = fopen(claim, "wx");
    if (f) {
      fprintf(f, "%d\n", (int)getpid());
      fclose(f);
      *claimed = 1;
      return 0;
    }
    if (waited == 0)
      fprintf(stderr, "r2i2: inverse: %s waits for another target's run of the same design\n", e->label);
    int hit = r2i2_opt_cache_lookup(e->cache, key, response);
    R2I2_CALL(hit);
    if (hit)
      return 1;
    R2I2_CHECK(!(e->ic->o->stop && *e->ic->o->stop), R2I2_INTERRUPT, "inverse design interrupted");
    /* the claimant ended without a result: take the claim over */
    FILE *c = fopen(claim, "r");
    int owner = 0;
    if (c) {
      if (fscanf(c, "%d", &owner) != 1)
        owner = 0;
      fclose(c);
    }
    if (owner > 0 && kill((pid_t)owner, 0) != 0 && errno == ESRCH)
      remove(claim);
    sleep(1);
  }
}

int r2i2_inverse_eval_case(void *p, int n, const double *xf, double *response)
{
  inv_eval_ctx *e = p;
  char claim[1500];
  int claimed = 0;
  if (e->cache) {
    int got = wait_for_claim(e, n, xf, response, &claimed, claim, sizeof claim);
    R2I2_CALL(got);
    if (got == 1)
      return 0;
  }
  int slot = -1;
  R2I2_CALL(take_slot(e->ic, &slot));
  char run_dir[1][1400];
  snprintf(run_dir[0], sizeof run_dir[0], "%s/runs/%s-%03d-%d", e->ic->out, e->label, ++e->count, (int)getpid());
  const double(*x)[R2I2_OPT_MAX_VARS] = (const double(*)[R2I2_OPT_MAX_VARS])xf;
  inv_batch b = {1, x, NULL, NULL, run_dir, response, NULL, NULL, NULL};
  int rc = r2i2_inverse_run_designs(e->ic, &b);
  close(slot);
  /* the claim stays: the result reaches the cache file right after this returns */
  (void)claimed;
  return rc;
}

/* ---- the cache files ---- */

/* Merge every row of CASE/inverse/cache/ and CASE/inverse.partial/cache/ into
 * inverse.partial/cache/evaluations.csv (one row per key), removing the per-target files. */
int r2i2_inverse_merge_cache(const inv_ctx *ic, int nfree)
{
  char dirs[2][1250], merged[1300], tmp[1300];
  snprintf(dirs[0], sizeof dirs[0], "%s/cache", ic->final_dir);
  snprintf(dirs[1], sizeof dirs[1], "%s/cache", ic->out);
  snprintf(merged, sizeof merged, "%s/evaluations.csv", dirs[1]);
  snprintf(tmp, sizeof tmp, "%s/evaluations.csv.tmp", dirs[1]);
  R2I2_CALL(r2i2_inverse_mkdir(dirs[1]));
  int cap = 256, nrows = 0, rc = 0;
  char **rows = calloc((size_t)cap, sizeof *rows);
  char (*files)[1600] = calloc(64, sizeof *files); /* names up to 255 bytes */
  int nfiles = 0;
  R2I2_CHECK_GOTO(rc, done, rows && files, R2I2_MEMORY, "cannot merge the evaluation cache");
  for (int d = 0; d < 2; ++d) {
    DIR *dir = opendir(dirs[d]);
    if (!dir)
      continue;
    struct dirent *de;
    while ((de = readdir(dir)) && nfiles < 64) {
      size_t len = strlen(de->d_name);
      if (len > 4 && !strcmp(de->d_name + len - 4, ".csv"))
        snprintf(files[nfiles++], sizeof files[0], "%.1250s/%.255s", dirs[d], de->d_name);
    }
    closedir(dir);
  }
  for (int f = 0; f < nfiles; ++f) {
    FILE *in = fopen(files[f], "r");
    if (!in)
      continue;
    char line[4096];
    while (fgets(line, sizeof line, in)) {
      size_t len = strlen(line);
      if (line[0] == '#' || len < 2 || line[len - 1] != '\n')
        continue;
      /* the key: up to the nfree-th comma */
      size_t klen = 0;
      for (int commas = 0; klen < len && commas < nfree; ++klen)
        commas += line[klen] == ',';
      int dup = 0;
      for (int r = 0; r < nrows && !dup; ++r)
        dup = !strncmp(rows[r], line, klen);
      if (dup)
        continue;
      if (nrows == cap) {
        char **p = realloc(rows, (size_t)(2 * cap) * sizeof *rows);
        if (!p) {
          fclose(in);
          R2I2_CHECK_GOTO(rc, done, 0, R2I2_MEMORY, "cannot merge the evaluation cache");
        }
        rows = p;
        cap *= 2;
      }
      rows[nrows] = strdup(line);
      if (!rows[nrows]) {
        fclose(in);
        R2I2_CHECK_GOTO(rc, done, 0, R2I2_MEMORY, "cannot merge the evaluation cache");
      }
      nrows++;
    }
    fclose(in);
  }
  FILE *out = fopen(tmp, "w");
  R2I2_CHECK_GOTO(rc, done, out, R2I2_IO, "cannot write '%s': %s", tmp, strerror(errno));
  fprintf(out, "# r2i2 inverse evaluation cache: %d design key(s) (integer steps of the resolution), %d value(s) (SI), "
          "the measured angle [deg]\n", nfree, nfree);
  for (int r = 0; r < nrows; ++r)
    fputs(rows[r], out);
  R2I2_CHECK_GOTO(rc, done, fclose(out) == 0 && rename(tmp, merged) == 0, R2I2_IO, "cannot write '%s'", merged);
  for (int f = 0; f < nfiles; ++f)
    if (strncmp(files[f], dirs[1], strlen(dirs[1])) == 0 && strcmp(files[f], merged) != 0)
      remove(files[f]);
done:
  for (int r = 0; rows && r < nrows; ++r)
    free(rows[r]);
  free(rows);
  free(files);
  return rc;
}

/* The first local search of every target starts from the same simplex (start, and start
 * moved by the step in each variable, as gsl_multimin_fminimizer_set builds it): its
 * n + 1 vertices are evaluated here, side by side, before the targets are. */
int r2i2_inverse_evaluate_start(const inv_ctx *ic, r2i2_log *log)
{
  const inv_spec *sp = ic->spec;
  r2i2_opt_space s;
  r2i2_inverse_space(sp, &s);
  char file[1500];
  snprintf(file, sizeof file, "%s/cache/evaluations.csv", ic->out);
  r2i2_opt_cache *cache = NULL;
  R2I2_CALL(r2i2_opt_cache_create(s.n, file, &cache));
  int nv = s.n + 1, rc = 0;
  double xs[R2I2_OPT_MAX_VARS + 1][R2I2_OPT_MAX_VARS], angle[R2I2_OPT_MAX_VARS + 1];
  long keys[R2I2_OPT_MAX_VARS + 1][R2I2_OPT_MAX_VARS];
  int run[R2I2_OPT_MAX_VARS + 1];
  char dirs[R2I2_OPT_MAX_VARS + 1][1400];
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < s.n; ++i) {
      double range = s.upper[i] - s.lower[i], a = 2 * (s.start[i] - s.lower[i]) / range - 1;
      double u = asin(a < -1 ? -1 : a > 1 ? 1 : a) + (j == i + 1 ? (sp->opt.step < 1 ? sp->opt.step : 1) : 0);
      double x = s.lower[i] + range * 0.5 * (1 + sin(u));
      double q = s.resolution[i];
      long kmax = (long)floor(range / q * (1 + 1e-12)), k = lround((x - s.lower[i]) / q);
      keys[j][i] = k < 0 ? 0 : k > kmax ? kmax : k;
      xs[j][i] = fmin(s.lower[i] + (double)keys[j][i] * q, s.upper[i]);
    }
  /* a vertex in the cache, or the same design as an earlier vertex, is not run */
  for (int j = 0; j < nv; ++j) {
    double r;
    int hit = r2i2_opt_cache_lookup(cache, keys[j], &r);
    R2I2_CALL_GOTO(rc, done, hit);
    int dup = 0;
    for (int k = 0; k < j; ++k)
      dup |= !memcmp(keys[k], keys[j], sizeof keys[j]);
    run[j] = !hit && !dup;
    snprintf(dirs[j], sizeof dirs[j], "%s/runs/start-%d-%d", ic->out, j, (int)getpid());
  }
  inv_batch b = {nv, (const double(*)[R2I2_OPT_MAX_VARS])xs, (const long(*)[R2I2_OPT_MAX_VARS])keys, run, dirs,
                 angle, cache, log, "start simplex vertex"};
  rc = r2i2_inverse_run_designs(ic, &b);
done:
  r2i2_opt_cache_destroy(&cache);
  return rc;
}

/* No target runs (before they start, after they end): every claim and slot file is
 * stale. */
void r2i2_inverse_remove_claims(const inv_ctx *ic)
{
  char dir[1300], path[1600];
  snprintf(dir, sizeof dir, "%s/runs", ic->out);
  DIR *d = opendir(dir);
  if (!d)
    return;
  struct dirent *de;
  while ((de = readdir(d)))
    if (!strncmp(de->d_name, "claim-", 6) || !strncmp(de->d_name, "slot-", 5)) {
      snprintf(path, sizeof path, "%s/%.255s", dir, de->d_name);
      remove(path);
    }
  closedir(d);
}
