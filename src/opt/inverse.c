#include "opt/inverse.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "core/error.h"
#include "core/pool.h"
#include "opt/inverse_private.h"

/* ---- one target, in its own process ---- */

/* The targets' searches in the process pool. */
typedef struct {
  const inv_ctx *ic;
  int failed;               /* searches that exited non-zero */
} inv_targets;

/* In the child (a pool job): target t's basin-hopping search, its result written to
 * targets/NAME.csv. */
static int run_target(void *ctx, int t)
{
  const inv_ctx *ic = ((const inv_targets *)ctx)->ic;
  const inv_spec *sp = ic->spec;
  r2i2_opt_space s;
  r2i2_inverse_space(sp, &s);
  for (int k = 0; k < sp->nfree; ++k)
    s.start[k] = sp->targets[t].start[k];
  r2i2_opt_settings set = sp->opt;
  set.progress = stderr;
  set.name = sp->targets[t].name;
  set.seed = sp->opt.seed + (unsigned long)t;
  /* angle: f = (theta - theta*)^2; surface: the response is the misfit itself */
  r2i2_opt_objective obj = {sp->objective == INV_OBJ_SURFACE ? 0 : sp->targets[t].angle,
                            sp->objective == INV_OBJ_SURFACE ? 0 : 1};
  inv_eval_ctx e = {ic, sp->targets[t].name, 0, NULL};
  char file[1500];
  snprintf(file, sizeof file, "%s/cache/%s.csv", ic->out, sp->targets[t].name);
  r2i2_opt_cache *cache = NULL;
  r2i2_opt_result res;
  memset(&res, 0, sizeof res);
  int rc = r2i2_opt_cache_create(s.n, file, &cache);
  snprintf(file, sizeof file, "%s/cache/evaluations.csv", ic->out);
  if (rc == 0)
    rc = r2i2_opt_cache_attach(cache, file);
  for (int k = 0; rc == 0 && k < sp->ntargets; ++k)
    if (k != t) {
      snprintf(file, sizeof file, "%s/cache/%s.csv", ic->out, sp->targets[k].name);
      rc = r2i2_opt_cache_attach(cache, file);
    }
  e.cache = cache;
  if (rc == 0)
    rc = r2i2_opt_basinhop(&s, &set, &obj, r2i2_inverse_eval_case, &e, cache, &res);
  if (rc == 0)
    rc = r2i2_inverse_write_target(ic, t, &res);
  if (rc < 0) {
    fprintf(stderr, "r2i2: inverse target '%s': ", sp->targets[t].name);
    r2i2_error_print(stderr, 0);
  }
  r2i2_opt_result_free(&res);
  r2i2_opt_cache_destroy(&cache);
  return rc;
}

static int commit(const inv_ctx *ic)
{
  char previous[1300];
  snprintf(previous, sizeof previous, "%s.previous", ic->final_dir);
  struct stat st;
  r2i2_inverse_rm_tree(previous);
  if (stat(ic->final_dir, &st) == 0)
    R2I2_CHECK(rename(ic->final_dir, previous) == 0, R2I2_IO, "cannot move '%s' aside: %s", ic->final_dir,
               strerror(errno));
  R2I2_CHECK(rename(ic->out, ic->final_dir) == 0, R2I2_IO, "cannot rename '%s' to '%s': %s", ic->out, ic->final_dir,
             strerror(errno));
  r2i2_inverse_rm_tree(previous);
  return 0;
}


/* ---- the joint search: variables shared by every target's design ----
 * One basin-hopping search over x = [shared free variables, then for each target its own
 * free variables], minimising sum_s (theta_s - theta*_s)^2: an evaluation runs every
 * target's design (jobs at once), each design cached on its own (cache/evaluations.csv),
 * the joint objective in joint.csv. */
typedef struct {
  const inv_ctx *ic;
  r2i2_opt_cache *designs;
  int count;
} inv_joint;

static void joint_design(const inv_spec *sp, const double *xj, int t, double *xf)
{
  int js = 0, jp = sp->nshared + t * (sp->nfree - sp->nshared);
  for (int k = 0; k < sp->nfree; ++k)
    xf[k] = sp->vars[sp->free_var[k]].shared ? xj[js++] : xj[jp++];
}

static void joint_space(const inv_spec *sp, r2i2_opt_space *s)
{
  memset(s, 0, sizeof *s);
  int nper = sp->nfree - sp->nshared;
  s->n = sp->nshared + sp->ntargets * nper;
  int js = 0;
  for (int k = 0; k < sp->nfree; ++k) {
    const inv_var *v = &sp->vars[sp->free_var[k]];
    int idx[INV_MAX_TARGETS], m = 0;
    if (v->shared)
      idx[m++] = js++;
    else
      for (int t = 0; t < sp->ntargets; ++t) {
        int before = 0; /* own variables before k */
        for (int q = 0; q < k; ++q)
          before += !sp->vars[sp->free_var[q]].shared;
        idx[m++] = sp->nshared + t * nper + before;
      }
    for (int i = 0; i < m; ++i) {
      s->lower[idx[i]] = v->lower;
      s->upper[idx[i]] = v->upper;
      s->resolution[idx[i]] = v->resolution;
      /* shared: the first target's start (all agree unless given per target) */
      s->start[idx[i]] = v->shared ? sp->targets[0].start[k] : sp->targets[i].start[k];
    }
  }
}

static int eval_joint(void *p, int n, const double *xj, double *response)
{
  (void)n;
  inv_joint *J = p;
  const inv_ctx *ic = J->ic;
  const inv_spec *sp = ic->spec;
  int T = sp->ntargets, rc = 0;
  double xf[INV_MAX_TARGETS][R2I2_OPT_MAX_VARS], ang[INV_MAX_TARGETS];
  long key[INV_MAX_TARGETS][R2I2_OPT_MAX_VARS];
  int need[INV_MAX_TARGETS] = {0}, run[INV_MAX_TARGETS] = {0};
  char (*dirs)[1400] = calloc(INV_MAX_TARGETS, sizeof *dirs);
  R2I2_CHECK(dirs, R2I2_MEMORY, "cannot allocate the joint evaluation");
  for (int t = 0; t < T; ++t) {
    joint_design(sp, xj, t, xf[t]);
    r2i2_inverse_design_key(sp, xf[t], key[t]);
    int hit = r2i2_opt_cache_lookup(J->designs, key[t], &ang[t]);
    R2I2_CALL_GOTO(rc, done, hit);
    need[t] = !hit;
    for (int q = 0; q < t && need[t]; ++q)
      if (!memcmp(key[q], key[t], sizeof key[t]))
        need[t] = 2 + q; /* the same design as target q: its run */
    run[t] = need[t] == 1;
    if (run[t])
      snprintf(dirs[t], sizeof dirs[t], "%s/runs/joint-%03d-%s-%d", ic->out, ++J->count, sp->targets[t].name,
               (int)getpid());
  }
  inv_batch b = {T, (const double(*)[R2I2_OPT_MAX_VARS])xf, (const long(*)[R2I2_OPT_MAX_VARS])key, run, dirs, ang,
                 J->designs, NULL, NULL};
  R2I2_CALL_GOTO(rc, done, r2i2_inverse_run_designs(ic, &b));
  double sum = 0;
  for (int t = 0; t < T; ++t) {
    if (need[t] >= 2)
      ang[t] = ang[need[t] - 2];
    double e = ang[t] - sp->targets[t].angle;
    sum += e * e;
  }
  *response = sum; /* NAN when a run failed: the objective is then R2I2_OPT_FAILED */
done:
  free(dirs);
  return rc;
}

static int run_joint(const inv_ctx *ic, inv_outcome *oc, FILE *hist)
{
  const inv_spec *sp = ic->spec;
  r2i2_opt_space s;
  joint_space(sp, &s);
  r2i2_opt_settings set = sp->opt;
  set.progress = stderr;
  set.name = "joint";
  r2i2_opt_objective obj = {0, 0};
  char file[1500];
  snprintf(file, sizeof file, "%s/cache/evaluations.csv", ic->out);
  inv_joint J = {ic, NULL, 0};
  r2i2_opt_cache *jc = NULL;
  r2i2_opt_result res;
  memset(&res, 0, sizeof res);
  int rc = r2i2_opt_cache_create(sp->nfree, file, &J.designs);
  snprintf(file, sizeof file, "%s/joint.csv", ic->out);
  if (rc == 0)
    rc = r2i2_opt_cache_create(s.n, file, &jc);
  if (rc == 0)
    rc = r2i2_opt_basinhop(&s, &set, &obj, eval_joint, &J, jc, &res);
  for (int t = 0; rc == 0 && t < sp->ntargets; ++t) {
    inv_outcome *o = &oc[t];
    memset(o, 0, sizeof *o);
    o->evaluations = res.evaluations;
    o->hits = res.cache_hits;
    o->accepted = res.accepted;
    snprintf(o->stop, sizeof o->stop, "%s", r2i2_opt_stop_name(res.stop));
    o->f = res.best_f;
    joint_design(sp, res.best_x, t, o->x);
    long key[R2I2_OPT_MAX_VARS];
    r2i2_inverse_design_key(sp, o->x, key);
    o->angle = NAN;
    if (r2i2_opt_cache_lookup(J.designs, key, &o->angle) != 1)
      o->angle = NAN;
    o->call = malloc((size_t)(res.nrecords + 1) * sizeof *o->call);
    o->resp = malloc((size_t)(res.nrecords + 1) * sizeof *o->resp);
    if (!o->call || !o->resp) {
      rc = r2i2_error_set(R2I2_MEMORY, __FILE__, __LINE__, __func__, "cannot keep the joint history");
      break;
    }
    for (int r = 0; r < res.nrecords; ++r) {
      const r2i2_opt_record *rec = &res.records[r];
      double xf[R2I2_OPT_MAX_VARS], a = NAN;
      joint_design(sp, rec->x, t, xf);
      r2i2_inverse_design_key(sp, xf, key);
      if (r2i2_opt_cache_lookup(J.designs, key, &a) != 1)
        a = NAN;
      o->call[o->nrec] = r + 1;
      o->resp[o->nrec++] = a;
      fprintf(hist, "%s,%d,%d,%d,%d", sp->targets[t].name, r + 1, rec->hop, rec->evaluation, rec->cached);
      for (int k = 0; k < sp->nfree; ++k) {
        const inv_var *v = &sp->vars[sp->free_var[k]];
        fprintf(hist, ",%.10g", (xf[k] - v->unit_offset) / v->unit_scale);
      }
      if (isfinite(a))
        fprintf(hist, ",%.6f,%.6g\n", a, rec->f);
      else
        fprintf(hist, ",,%.6g\n", rec->f);
    }
  }
  if (rc < 0) {
    fprintf(stderr, "r2i2: inverse joint search: ");
    r2i2_error_print(stderr, 0);
  }
  r2i2_opt_result_free(&res);
  r2i2_opt_cache_destroy(&jc);
  r2i2_opt_cache_destroy(&J.designs);
  return rc;
}

/* Every corner of the design space, the start and the targets' own starts must be valid
 * cases (the surface objective's sample points come from the start's outline). */
static int check_designs(const inv_ctx *ic, inv_spec *sp)
{
  int rc = 0;
  r2i2_opt_space s;
  r2i2_inverse_space(sp, &s);
  int ncorners = (1 << (sp->nfree < 4 ? sp->nfree : 4)) + 1;
  for (int corner = 0; corner < ncorners + sp->ntargets; ++corner) {
    double xf[R2I2_OPT_MAX_VARS];
    if (corner >= ncorners && !sp->targets[corner - ncorners].own_start)
      continue;
    for (int k = 0; k < sp->nfree; ++k)
      xf[k] = corner >= ncorners ? sp->targets[corner - ncorners].start[k]
              : corner == 0      ? s.start[k]
              : (((corner - 1) >> k) & 1) ? s.upper[k]
                                          : s.lower[k];
    inv_sets ds;
    r2i2_inverse_design_sets(ic, xf, &ds);
    r2i2_case *c = NULL;
    rc = r2i2_case_load(ic->case_dir, ds.n, ds.sets, NULL, &c);
    if (rc == 0 && corner == 0 && sp->objective == INV_OBJ_SURFACE)
      rc = r2i2_inverse_sample_points(c, sp);
    if (rc == 0 && sp->objective == INV_OBJ_ANGLE && !c->outputs[R2I2_OUT_BEND_ANGLE])
      rc = r2i2_error_set(R2I2_CASE, __FILE__, __LINE__, __func__,
                          "%s: key 'outputs': the design is measured by its bend angle; add bend_angle", c->file);
    r2i2_case_destroy(&c);
    if (rc < 0) {
      char at[400] = "";
      size_t len = 0;
      for (int k = 0; k < sp->nfree && len < sizeof at; ++k) {
        const inv_var *v = &sp->vars[sp->free_var[k]];
        len += (size_t)snprintf(at + len, sizeof at - len, "%s%s = %.6g %s", k ? ", " : "", v->name,
                                (xf[k] - v->unit_offset) / v->unit_scale, v->unit);
      }
      r2i2_error_prefix(rc, "inverse: the design at the %s%s (%s) is not a valid case: ",
                        corner >= ncorners ? "start of target " : corner ? "corner of the bounds" : "start",
                        corner >= ncorners ? sp->targets[corner - ncorners].name : "", at);
      return rc;
    }
  }
  return 0;
}

static int target_ended(void *ctx, int t, int status)
{
  (void)t;
  ((inv_targets *)ctx)->failed += status != 0;
  return 0;
}

/* Every target's search at once, each in a process of its own (their runs share the
 * `jobs` slots); failed: how many exited non-zero. */
static int run_targets(const inv_ctx *ic, int *failed)
{
  const inv_spec *sp = ic->spec;
  inv_targets it = {ic, 0};
  r2i2_pool pool = {sp->ntargets, ic->o->stop, NULL, run_target, target_ended, &it};
  int rc = r2i2_pool_run(&pool, sp->ntargets);
  *failed = it.failed;
  return rc;
}

/* history.csv at path: the joint search, run here, writes its calls; the targets'
 * searches, run before, are read back from their result files. */
static int write_history(const inv_ctx *ic, inv_outcome *oc, const char *path)
{
  const inv_spec *sp = ic->spec;
  FILE *hist = fopen(path, "w");
  R2I2_CHECK(hist, R2I2_IO, "cannot write '%s': %s", path, strerror(errno));
  r2i2_inverse_history_header(sp, hist);
  int rc = 0;
  if (sp->nshared > 0)
    rc = run_joint(ic, oc, hist);
  else
    for (int t = 0; t < sp->ntargets && rc == 0; ++t)
      rc = r2i2_inverse_read_target(ic, t, &oc[t], hist);
  if (fclose(hist) != 0 && rc == 0)
    rc = r2i2_error_set(R2I2_IO, __FILE__, __LINE__, __func__, "cannot write '%s'", path);
  return rc;
}

int r2i2_inverse_run(const char *case_dir, const r2i2_inverse_opts *o, r2i2_log *log)
{
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  inv_spec *sp = calloc(1, sizeof *sp);
  inv_outcome *oc = calloc(INV_MAX_TARGETS, sizeof *oc);
  r2i2_tree *tree = NULL;
  int rc = 0;
  R2I2_CHECK_GOTO(rc, done, sp && oc, R2I2_MEMORY, "cannot allocate the inverse design");
  inv_ctx ic;
  memset(&ic, 0, sizeof ic);
  snprintf(ic.case_dir, sizeof ic.case_dir, "%s", case_dir);
  snprintf(ic.out, sizeof ic.out, "%s/inverse.partial", case_dir);
  snprintf(ic.final_dir, sizeof ic.final_dir, "%s/inverse", case_dir);
  ic.o = o;
  ic.spec = sp;
  char path[1400];
  snprintf(path, sizeof path, "%s/case.yaml", case_dir);
  R2I2_CALL_GOTO(rc, done, r2i2_tree_load(path, &tree));
  for (int i = 0; i < o->nsets; ++i)
    R2I2_CALL_GOTO(rc, done, r2i2_tree_set(tree, o->sets[i]));
  R2I2_CALL_GOTO(rc, done, r2i2_inverse_read_spec(tree, sp));
  R2I2_CALL_GOTO(rc, done, check_designs(&ic, sp));
  if (sp->objective == INV_OBJ_SURFACE)
    R2I2_CALL_GOTO(rc, done, r2i2_inverse_target_normals(&ic, sp));
  /* the output folder; an interrupted run's partial folder is kept and resumed */
  R2I2_CALL_GOTO(rc, done, r2i2_inverse_mkdir(ic.out));
  snprintf(path, sizeof path, "%s/runs", ic.out);
  R2I2_CALL_GOTO(rc, done, r2i2_inverse_mkdir(path));
  snprintf(path, sizeof path, "%s/targets", ic.out);
  R2I2_CALL_GOTO(rc, done, r2i2_inverse_mkdir(path));
  R2I2_CALL_GOTO(rc, done, r2i2_inverse_merge_cache(&ic, sp->nfree));
  r2i2_inverse_remove_claims(&ic);
  r2i2_log_info(log, "inverse: %d target(s), %d free variable(s), budget %d design(s) per target", sp->ntargets,
                sp->nfree, sp->opt.budget);
  /* the shared start simplex, run side by side first; targets with their own start
   * begin at once (their runs share the slots) */
  int own = 0;
  for (int t = 0; t < sp->ntargets; ++t)
    own += sp->targets[t].own_start;
  if (own == 0 && sp->nshared == 0)
    R2I2_CALL_GOTO(rc, done, r2i2_inverse_evaluate_start(&ic, log));

  int failed = 0;
  if (sp->nshared == 0)
    R2I2_CALL_GOTO(rc, done, run_targets(&ic, &failed));
  snprintf(path, sizeof path, "%s/history.csv", ic.out);
  if (sp->nshared > 0)
    R2I2_CALL_GOTO(rc, done, write_history(&ic, oc, path));
  R2I2_CALL_GOTO(rc, done, r2i2_inverse_merge_cache(&ic, sp->nfree));
  r2i2_inverse_remove_claims(&ic);
  R2I2_CHECK_GOTO(rc, done, !(o->stop && *o->stop), R2I2_INTERRUPT,
                  "inverse design interrupted: evaluations done are kept in %s/cache; a rerun reuses them", ic.out);
  R2I2_CHECK_GOTO(rc, done, failed == 0, R2I2_NUMERIC, "%d of %d target(s) failed (messages above); evaluations done "
                  "are kept in %s/cache and a rerun reuses them", failed, sp->ntargets, ic.out);
  if (sp->nshared == 0)
    R2I2_CALL_GOTO(rc, done, write_history(&ic, oc, path));
  clock_gettime(CLOCK_MONOTONIC, &t1);
  R2I2_CALL_GOTO(rc, done, r2i2_inverse_write_outputs(&ic, oc, (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec)));
  snprintf(path, sizeof path, "%s/targets", ic.out);
  r2i2_inverse_rm_tree(path);
  R2I2_CALL_GOTO(rc, done, commit(&ic));
  printf("results in %s/ (designs.csv, history.csv, history.png, pattern.svg, designs/)\n", ic.final_dir);
done:
  for (int t = 0; oc && t < INV_MAX_TARGETS; ++t) {
    free(oc[t].call);
    free(oc[t].resp);
  }
  free(oc);
  if (sp) {
    free(sp->pts);
    free(sp->target_normals);
  }
  free(sp);
  r2i2_tree_destroy(&tree);
  return rc;
}

