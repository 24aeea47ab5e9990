#include "opt/basinhop.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>
#include <gsl/gsl_rng.h>

#include "core/error.h"

void r2i2_opt_settings_default(r2i2_opt_settings *s)
{
  memset(s, 0, sizeof *s);
  s->seed = 1;
  s->hops = 10;
  s->step = 0.25;
  s->temperature = 1;
  s->budget = 0;
  s->ftol = -1;
  s->target_accept = 0.5;
  s->step_factor = 0.9;
  s->local_iterations = 40;
  s->local_size = 1e-3;
}

const char *r2i2_opt_stop_name(r2i2_opt_stop s)
{
  return s == R2I2_OPT_STOP_BUDGET ? "budget" : s == R2I2_OPT_STOP_TOLERANCE ? "tolerance" : "hops";
}

int r2i2_opt_metropolis(double f_new, double f_cur, double temperature, double u)
{
  if (f_new <= f_cur)
    return 1;
  return u < exp(-(f_new - f_cur) / temperature);
}

/* ---- the cache: rows "k_0,...,k_{n-1},x_0,...,x_{n-1},response" ---- */
typedef struct {
  char path[1200];
  long offset; /* bytes read so far (attached files grow while others run) */
} cache_file;

struct r2i2_opt_cache {
  int n;
  int size, cap;
  long *keys;       /* n per entry */
  double *values;
  int hcap;         /* open-addressing table of entry indices + 1 (0: empty), hcap a power of 2 */
  int *table;
  char own[1200];   /* appended to; "" for memory only */
  int nfiles;
  cache_file files[16];
};

static unsigned long key_hash(const long *key, int n)
{
  unsigned long h = 1469598103934665603UL;
  for (int i = 0; i < n; ++i) {
    h ^= (unsigned long)key[i];
    h *= 1099511628211UL;
  }
  return h ^ (h >> 29);
}

static int cache_find(const r2i2_opt_cache *c, const long *key)
{
  if (!c->hcap)
    return -1;
  for (unsigned long i = key_hash(key, c->n) & (unsigned long)(c->hcap - 1);; i = (i + 1) & (unsigned long)(c->hcap - 1)) {
    int e = c->table[i] - 1;
    if (e < 0)
      return -1;
    if (memcmp(c->keys + (size_t)e * (size_t)c->n, key, (size_t)c->n * sizeof *key) == 0)
      return e;
  }
}

static void table_put(r2i2_opt_cache *c, int e)
{
  unsigned long i = key_hash(c->keys + (size_t)e * (size_t)c->n, c->n) & (unsigned long)(c->hcap - 1);
  while (c->table[i])
    i = (i + 1) & (unsigned long)(c->hcap - 1);
  c->table[i] = e + 1;
}

static int cache_insert(r2i2_opt_cache *c, const long *key, double v)
{
  if (2 * (c->size + 1) > c->hcap) { /* load factor at most 1/2 */
    int hcap = c->hcap ? 2 * c->hcap : 128;
    int *t = calloc((size_t)hcap, sizeof *t);
    R2I2_CHECK(t, R2I2_MEMORY, "cannot grow the evaluation cache");
    free(c->table);
    c->table = t;
    c->hcap = hcap;
    for (int e = 0; e < c->size; ++e)
      table_put(c, e);
  }
  if (c->size == c->cap) {
    int cap = c->cap ? 2 * c->cap : 64;
    long *k = realloc(c->keys, (size_t)cap * (size_t)c->n * sizeof *k);
    R2I2_CHECK(k, R2I2_MEMORY, "cannot grow the evaluation cache");
    c->keys = k;
    double *w = realloc(c->values, (size_t)cap * sizeof *w);
    R2I2_CHECK(w, R2I2_MEMORY, "cannot grow the evaluation cache");
    c->values = w;
    c->cap = cap;
  }
  memcpy(c->keys + (size_t)c->size * (size_t)c->n, key, (size_t)c->n * sizeof *key);
  c->values[c->size] = v;
  table_put(c, c->size++);
  return 0;
}

/* Read the complete rows of f from its offset on (a row still being written has no
 * newline yet and is left for the next read). */
static int cache_read(r2i2_opt_cache *c, cache_file *f)
{
  FILE *in = fopen(f->path, "r");
  if (!in)
    return 0;
  if (fseek(in, f->offset, SEEK_SET) != 0) {
    fclose(in);
    R2I2_FAIL(R2I2_IO, "cannot read the evaluation cache '%s': %s", f->path, strerror(errno));
  }
  char line[4096];
  int rc = 0;
  while (fgets(line, sizeof line, in)) {
    size_t len = strlen(line);
    if (len == 0 || line[len - 1] != '\n')
      break;
    f->offset += (long)len;
    if (line[0] == '#' || line[0] == '\n')
      continue;
    long key[R2I2_OPT_MAX_VARS];
    double v = NAN;
    line[len - 1] = '\0';
    char *field[2 * R2I2_OPT_MAX_VARS + 2];
    int nf = 0, ok = 1;
    for (char *p = line; nf < 2 * R2I2_OPT_MAX_VARS + 2;) {
      field[nf++] = p;
      char *comma = strchr(p, ',');
      if (!comma)
        break;
      *comma = '\0';
      p = comma + 1;
    }
    ok = nf == 2 * c->n + 1;
    for (int i = 0; ok && i < nf; ++i) {
      char *end = NULL;
      if (i < c->n)
        key[i] = strtol(field[i], &end, 10);
      else if (i < 2 * c->n)
        (void)strtod(field[i], &end);
      else if (strcmp(field[i], "nan") == 0)
        end = field[i] + 3;
      else
        v = strtod(field[i], &end);
      ok = end != field[i] && *end == '\0';
    }
    R2I2_CHECK_GOTO(rc, done, ok, R2I2_CASE,
                    "%s: a row with %d field(s) that is not %d keys, %d coordinates and a response (numbers "
                    "separated by commas)", f->path, nf, c->n, c->n);
    if (cache_find(c, key) < 0)
      R2I2_CALL_GOTO(rc, done, cache_insert(c, key, v));
  }
done:
  fclose(in);
  return rc;
}

int r2i2_opt_cache_create(int n, const char *file, r2i2_opt_cache **out)
{
  *out = NULL;
  R2I2_CHECK(n >= 1 && n <= R2I2_OPT_MAX_VARS, R2I2_USAGE, "a cache needs 1 to %d variables, got %d",
             R2I2_OPT_MAX_VARS, n);
  r2i2_opt_cache *c = calloc(1, sizeof *c);
  R2I2_CHECK(c, R2I2_MEMORY, "cannot allocate the evaluation cache");
  c->n = n;
  int rc = 0;
  if (file) {
    snprintf(c->own, sizeof c->own, "%s", file);
    cache_file f = {{0}, 0};
    snprintf(f.path, sizeof f.path, "%s", file);
    R2I2_CALL_GOTO(rc, fail, cache_read(c, &f));
  }
  *out = c;
  return 0;
fail:
  r2i2_opt_cache_destroy(&c);
  return rc;
}

int r2i2_opt_cache_attach(r2i2_opt_cache *c, const char *file)
{
  R2I2_CHECK(c->nfiles < (int)(sizeof c->files / sizeof c->files[0]), R2I2_USAGE,
             "at most %d cache files can be attached", (int)(sizeof c->files / sizeof c->files[0]));
  cache_file *f = &c->files[c->nfiles++];
  snprintf(f->path, sizeof f->path, "%s", file);
  f->offset = 0;
  return cache_read(c, f);
}

int r2i2_opt_cache_lookup(r2i2_opt_cache *c, const long *key, double *response)
{
  int i = cache_find(c, key);
  for (int k = 0; i < 0 && k < c->nfiles; ++k) {
    R2I2_CALL(cache_read(c, &c->files[k]));
    i = cache_find(c, key);
  }
  if (i < 0)
    return 0;
  *response = c->values[i];
  return 1;
}

int r2i2_opt_cache_store(r2i2_opt_cache *c, const long *key, const double *x, double response)
{
  if (cache_find(c, key) < 0)
    R2I2_CALL(cache_insert(c, key, response));
  if (!c->own[0])
    return 0;
  char row[4096];
  size_t len = 0;
  for (int i = 0; i < c->n; ++i)
    len += (size_t)snprintf(row + len, sizeof row - len, "%ld,", key[i]);
  for (int i = 0; i < c->n; ++i)
    len += (size_t)snprintf(row + len, sizeof row - len, "%.17g,", x[i]);
  len += (size_t)snprintf(row + len, sizeof row - len, isfinite(response) ? "%.17g\n" : "nan\n", response);
  FILE *f = fopen(c->own, "a");
  R2I2_CHECK(f, R2I2_IO, "cannot append to the evaluation cache '%s': %s", c->own, strerror(errno));
  int ok = fwrite(row, 1, len, f) == len;
  ok = fclose(f) == 0 && ok;
  R2I2_CHECK(ok, R2I2_IO, "cannot append to the evaluation cache '%s'", c->own);
  return 0;
}

int r2i2_opt_cache_size(const r2i2_opt_cache *c) { return c ? c->size : 0; }

void r2i2_opt_cache_destroy(r2i2_opt_cache **c)
{
  if (!c || !*c)
    return;
  free((*c)->keys);
  free((*c)->values);
  free((*c)->table);
  free(*c);
  *c = NULL;
}

/* ---- the search ---- */
typedef struct {
  const r2i2_opt_space *sp;
  const r2i2_opt_settings *s;
  const r2i2_opt_objective *obj;
  r2i2_opt_eval_fn fn;
  void *ctx;
  r2i2_opt_cache *cache;
  r2i2_opt_cache *seen;   /* designs asked for in this run */
  r2i2_opt_result *res;
  int hop;
  int rc;           /* first error of an evaluation */
  int exhausted;    /* a miss was needed with the budget spent */
  int reached;      /* an objective <= ftol was found */
  int local_best;   /* record index of this local search's best, -1 */
} bh_state;

static double quantum(const r2i2_opt_space *sp, int i)
{
  return sp->resolution[i] > 0 ? sp->resolution[i] : (sp->upper[i] - sp->lower[i]) * 1e-9;
}

/* The cache key of x and x snapped to it (within the bounds). */
static void snap(const r2i2_opt_space *sp, const double *x, long *key, double *xs)
{
  for (int i = 0; i < sp->n; ++i) {
    double q = quantum(sp, i);
    long kmax = (long)floor((sp->upper[i] - sp->lower[i]) / q * (1 + 1e-12));
    long k = lround((x[i] - sp->lower[i]) / q);
    key[i] = k < 0 ? 0 : k > kmax ? kmax : k;
    xs[i] = sp->lower[i] + (double)key[i] * q;
    if (xs[i] > sp->upper[i])
      xs[i] = sp->upper[i];
  }
}

static double objective(const r2i2_opt_objective *obj, double r)
{
  if (!isfinite(r))
    return R2I2_OPT_FAILED;
  return obj->squared ? (r - obj->target) * (r - obj->target) : r;
}

static int add_record(r2i2_opt_result *res, const r2i2_opt_record *r)
{
  if (res->nrecords == res->cap_records) {
    int cap = res->cap_records ? 2 * res->cap_records : 64;
    r2i2_opt_record *p = realloc(res->records, (size_t)cap * sizeof *p);
    R2I2_CHECK(p, R2I2_MEMORY, "cannot grow the optimisation history");
    res->records = p;
    res->cap_records = cap;
  }
  res->records[res->nrecords++] = *r;
  return 0;
}

/* f at x (SI); the record index, or -1 when nothing was evaluated (budget, stop, error). */
static int evaluate(bh_state *st, const double *x, double *f)
{
  *f = R2I2_OPT_FAILED;
  if (st->rc < 0 || st->reached)
    return -1;
  const r2i2_opt_space *sp = st->sp;
  r2i2_opt_record rec;
  memset(&rec, 0, sizeof rec);
  long key[R2I2_OPT_MAX_VARS];
  snap(sp, x, key, rec.x);
  rec.hop = st->hop;
  /* the budget counts the distinct designs this search asks for, computed now or found
   * in the cache, so that the history does not depend on what the cache held */
  double seen_r = 0.0;
  int seen = r2i2_opt_cache_lookup(st->seen, key, &seen_r);
  if (seen < 0) { /* the lookup failed: an error, not a design seen before */
    st->rc = seen;
    return -1;
  }
  if (!seen && st->s->budget > 0 && st->res->evaluations >= st->s->budget) {
    st->exhausted = 1;
    return -1;
  }
  int hit = seen ? 1 : r2i2_opt_cache_lookup(st->cache, key, &rec.response);
  if (hit < 0) {
    st->rc = hit;
    return -1;
  }
  if (seen)
    rec.response = seen_r;
  int rc = 0;
  if (hit) {
    rec.cached = 1;
    st->res->cache_hits++;
  } else {
    rc = st->fn(st->ctx, sp->n, rec.x, &rec.response);
    if (rc == 0) {
      st->res->computed++;
      rc = r2i2_opt_cache_store(st->cache, key, rec.x, rec.response);
    }
  }
  if (rc == 0 && !seen) {
    rec.evaluation = ++st->res->evaluations;
    rc = r2i2_opt_cache_store(st->seen, key, rec.x, rec.response);
  }
  if (rc < 0) {
    st->rc = rc;
    return -1;
  }
  rec.f = objective(st->obj, rec.response);
  rc = add_record(st->res, &rec);
  if (rc < 0) {
    st->rc = rc;
    return -1;
  }
  int idx = st->res->nrecords - 1;
  if (rec.f < st->res->best_f) {
    st->res->best_f = rec.f;
    st->res->best_response = rec.response;
    memcpy(st->res->best_x, rec.x, sizeof rec.x);
  }
  if (st->local_best < 0 || rec.f < st->res->records[st->local_best].f)
    st->local_best = idx;
  if (rec.f <= st->s->ftol)
    st->reached = 1;
  *f = rec.f;
  return idx;
}

/* x = lo + (hi - lo) (1 + sin u) / 2 */
static void x_of_u(const r2i2_opt_space *sp, const gsl_vector *u, double *x)
{
  for (int i = 0; i < sp->n; ++i)
    x[i] = sp->lower[i] + (sp->upper[i] - sp->lower[i]) * 0.5 * (1 + sin(gsl_vector_get(u, (size_t)i)));
}

static double u_of_x(const r2i2_opt_space *sp, int i, double x)
{
  double s = 2 * (x - sp->lower[i]) / (sp->upper[i] - sp->lower[i]) - 1;
  return asin(s < -1 ? -1 : s > 1 ? 1 : s);
}

static double simplex_f(const gsl_vector *u, void *p)
{
  bh_state *st = p;
  double x[R2I2_OPT_MAX_VARS], f;
  x_of_u(st->sp, u, x);
  evaluate(st, x, &f);
  return f;
}

/* A local search from x0; *best gets the record index of its minimum (-1: none). */
static int local_search(bh_state *st, const double *x0, double step, int *best)
{
  const r2i2_opt_space *sp = st->sp;
  st->local_best = -1;
  *best = -1;
  size_t n = (size_t)sp->n;
  gsl_vector *u = gsl_vector_alloc(n), *du = gsl_vector_alloc(n);
  gsl_multimin_fminimizer *m = gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, n);
  int rc = 0;
  R2I2_CHECK_GOTO(rc, done, u && du && m, R2I2_MEMORY, "cannot allocate the simplex");
  for (int i = 0; i < sp->n; ++i) {
    gsl_vector_set(u, (size_t)i, u_of_x(sp, i, x0[i]));
    gsl_vector_set(du, (size_t)i, step < 1 ? step : 1);
  }
  gsl_multimin_function fn = {simplex_f, n, st};
  int status = gsl_multimin_fminimizer_set(m, &fn, u, du);
  for (int it = 0; status == GSL_SUCCESS && it < st->s->local_iterations; ++it) {
    if (st->rc < 0 || st->exhausted || st->reached)
      break;
    status = gsl_multimin_fminimizer_iterate(m);
    if (status != GSL_SUCCESS)
      break;
    if (gsl_multimin_test_size(gsl_multimin_fminimizer_size(m), st->s->local_size) == GSL_SUCCESS)
      break;
  }
  R2I2_CHECK_GOTO(rc, done, st->rc == 0, st->rc, "basin-hopping: an evaluation failed");
  /* a non-finite objective cannot occur (failures are R2I2_OPT_FAILED); another GSL
   * status (no progress possible) only ends this local search */
  *best = st->local_best;
done:
  gsl_multimin_fminimizer_free(m);
  gsl_vector_free(u);
  gsl_vector_free(du);
  if (rc < 0 && st->rc < 0)
    return st->rc;
  return rc;
}

static int add_hop(r2i2_opt_result *res, const r2i2_opt_hop_record *h, int cap)
{
  R2I2_CHECK(res->nhops < cap, R2I2_INTERNAL, "more hops than planned");
  res->hops[res->nhops++] = *h;
  return 0;
}

static void progress(const bh_state *st, const r2i2_opt_hop_record *h)
{
  FILE *out = st->s->progress;
  if (!out)
    return;
  const r2i2_opt_result *res = st->res;
  fprintf(out, "%s%shop %d/%d: local min %.6g, %s, current %.6g, best %.6g (response %.6g), step %.3g; "
          "designs %d (budget %d), computed %d, cache hits %d\n",
          st->s->name ? st->s->name : "", st->s->name ? ": " : "", h->hop, st->s->hops, h->f_trial,
          h->hop == 0 ? "start" : h->accepted ? "accepted" : "rejected", h->f_current, h->f_best,
          res->best_response, h->step, res->evaluations, st->s->budget, res->computed, res->cache_hits);
  fflush(out);
}

int r2i2_opt_basinhop(const r2i2_opt_space *sp, const r2i2_opt_settings *s, const r2i2_opt_objective *obj,
                      r2i2_opt_eval_fn fn, void *ctx, r2i2_opt_cache *cache, r2i2_opt_result *res)
{
  memset(res, 0, sizeof *res);
  res->best_f = INFINITY;
  res->best_response = NAN;
  R2I2_CHECK(sp->n >= 1 && sp->n <= R2I2_OPT_MAX_VARS, R2I2_USAGE, "basin-hopping needs 1 to %d free variables, got %d",
             R2I2_OPT_MAX_VARS, sp->n);
  for (int i = 0; i < sp->n; ++i) {
    R2I2_CHECK(isfinite(sp->lower[i]) && isfinite(sp->upper[i]) && sp->lower[i] < sp->upper[i], R2I2_USAGE,
               "variable %d: bounds [%g, %g] must be finite with lower < upper", i, sp->lower[i], sp->upper[i]);
    R2I2_CHECK(sp->start[i] >= sp->lower[i] && sp->start[i] <= sp->upper[i], R2I2_USAGE,
               "variable %d: start %g outside its bounds [%g, %g]", i, sp->start[i], sp->lower[i], sp->upper[i]);
  }
  R2I2_CHECK(s->hops >= 0 && s->step > 0 && s->temperature > 0 && s->target_accept > 0 && s->target_accept < 1 &&
                 s->step_factor > 0 && s->step_factor < 1 && s->local_iterations >= 1 && s->budget >= 0,
             R2I2_USAGE, "basin-hopping settings out of range (hops >= 0, step > 0, temperature > 0, 0 < target_accept < 1, "
             "0 < step_factor < 1, local_iterations >= 1, budget >= 0)");
  r2i2_opt_cache *own = NULL, *seen = NULL;
  gsl_rng *rng = NULL;
  int rc = 0;
  gsl_error_handler_t *old = gsl_set_error_handler_off();
  if (!cache) {
    R2I2_CALL_GOTO(rc, done, r2i2_opt_cache_create(sp->n, NULL, &own));
    cache = own;
  }
  res->hops = calloc((size_t)s->hops + 1, sizeof *res->hops);
  rng = gsl_rng_alloc(gsl_rng_mt19937);
  R2I2_CHECK_GOTO(rc, done, res->hops && rng, R2I2_MEMORY, "cannot allocate basin-hopping");
  gsl_rng_set(rng, s->seed);
  R2I2_CALL_GOTO(rc, done, r2i2_opt_cache_create(sp->n, NULL, &seen));
  bh_state st = {sp, s, obj, fn, ctx, cache, seen, res, 0, 0, 0, 0, -1};

  double step = s->step;
  int best = -1;
  R2I2_CALL_GOTO(rc, done, local_search(&st, sp->start, step, &best));
  double x_cur[R2I2_OPT_MAX_VARS], f_cur = R2I2_OPT_FAILED;
  memcpy(x_cur, sp->start, (size_t)sp->n * sizeof *x_cur);
  if (best >= 0) {
    memcpy(x_cur, res->records[best].x, (size_t)sp->n * sizeof *x_cur);
    f_cur = res->records[best].f;
  }
  r2i2_opt_hop_record h0 = {0, f_cur, f_cur, res->best_f, 1, step};
  R2I2_CALL_GOTO(rc, done, add_hop(res, &h0, s->hops + 1));
  progress(&st, &h0);
  for (int hop = 1; hop <= s->hops && !st.exhausted && !st.reached; ++hop) {
    st.hop = hop;
    double x_try[R2I2_OPT_MAX_VARS];
    for (int i = 0; i < sp->n; ++i) {
      double range = sp->upper[i] - sp->lower[i];
      double v = x_cur[i] + step * range * (2 * gsl_rng_uniform(rng) - 1);
      if (v > sp->upper[i])
        v = 2 * sp->upper[i] - v;
      if (v < sp->lower[i])
        v = 2 * sp->lower[i] - v;
      x_try[i] = v < sp->lower[i] ? sp->lower[i] : v > sp->upper[i] ? sp->upper[i] : v;
    }
    double u = gsl_rng_uniform(rng);
    R2I2_CALL_GOTO(rc, done, local_search(&st, x_try, step, &best));
    r2i2_opt_hop_record h = {hop, R2I2_OPT_FAILED, f_cur, 0, 0, step};
    if (best >= 0) {
      h.f_trial = res->records[best].f;
      if (r2i2_opt_metropolis(h.f_trial, f_cur, s->temperature, u)) {
        h.accepted = 1;
        res->accepted++;
        f_cur = h.f_trial;
        memcpy(x_cur, res->records[best].x, (size_t)sp->n * sizeof *x_cur);
      }
    }
    h.f_current = f_cur;
    h.f_best = res->best_f;
    R2I2_CALL_GOTO(rc, done, add_hop(res, &h, s->hops + 1));
    progress(&st, &h);
    /* adapt the step towards the target acceptance rate (hops after the first) */
    double rate = (double)res->accepted / hop;
    step = rate > s->target_accept ? step / s->step_factor : step * s->step_factor;
    if (step > 1)
      step = 1;
  }
  res->stop = st.reached ? R2I2_OPT_STOP_TOLERANCE : st.exhausted ? R2I2_OPT_STOP_BUDGET : R2I2_OPT_STOP_HOPS;
done:
  gsl_set_error_handler(old);
  gsl_rng_free(rng);
  r2i2_opt_cache_destroy(&own);
  r2i2_opt_cache_destroy(&seen);
  return rc;
}

void r2i2_opt_result_free(r2i2_opt_result *res)
{
  if (!res)
    return;
  free(res->records);
  free(res->hops);
  res->records = NULL;
  res->hops = NULL;
  res->nrecords = res->cap_records = res->nhops = 0;
}
