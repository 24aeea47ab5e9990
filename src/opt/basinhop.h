/* r2i2 — basin-hopping (Wales & Doye 1997): a global minimiser for objectives with many
 * local minima and flat stretches, such as a bend angle against a seal geometry.
 *
 * Each hop perturbs the current minimum by a uniform random step in every free variable
 * (reflected at the bounds), runs a derivative-free local search from there (GSL's
 * Nelder–Mead simplex nmsimplex2) and accepts the new minimum by the Metropolis rule
 * exp(-(f_new - f_cur) / T). The step is adapted after every hop towards an acceptance
 * rate of target_accept. Bounds are kept by a transformation: the simplex moves in
 * u in R and x = lo + (hi - lo) (1 + sin u) / 2, so no evaluation ever leaves [lo, hi].
 *
 * Evaluations go through an evaluator (an analytic function in the tests, a membrane run
 * for `r2i2 inverse`) that returns a response r(x); the objective is r itself or
 * (r - target)^2. Every evaluated x is snapped to its variable's resolution first and
 * the response stored in a cache keyed by the snapped integer vector (kept in a CSV file
 * when one is given, so a rerun reuses it). The budget counts the distinct designs the
 * search asks for, whether computed or found in the cache, so that with a given seed the
 * sequence of designs is the same on every run whatever the cache held (a rerun of a
 * finished search replays it without a single evaluation). */
#ifndef R2I2_OPT_BASINHOP_H
#define R2I2_OPT_BASINHOP_H

#include <stdio.h>

enum { R2I2_OPT_MAX_VARS = 16 };

/* Compute the response at x (n free variables, SI). A failed evaluation that is not an
 * error of the program (a run that did not converge) returns 0 with *response = NAN;
 * the objective is then R2I2_OPT_FAILED. A negative return stops the optimisation. */
typedef int (*r2i2_opt_eval_fn)(void *ctx, int n, const double *x, double *response);

#define R2I2_OPT_FAILED 1e20

typedef struct {
  int n;                           /* free variables, 1..R2I2_OPT_MAX_VARS */
  double lower[R2I2_OPT_MAX_VARS]; /* bounds, lower < upper */
  double upper[R2I2_OPT_MAX_VARS];
  double start[R2I2_OPT_MAX_VARS];
  double resolution[R2I2_OPT_MAX_VARS]; /* > 0: x is snapped to lower + k resolution */
} r2i2_opt_space;

typedef struct {
  unsigned long seed;
  int hops;               /* basin hops after the first local search */
  double step;            /* initial hop step, as a fraction of each variable's range */
  double temperature;     /* Metropolis temperature, in the objective's unit (> 0) */
  int budget;             /* distinct designs at most; 0: no limit */
  double ftol;            /* stop as soon as an objective <= ftol is found (< 0: never) */
  double target_accept;   /* acceptance rate the step adapts towards (0.5) */
  double step_factor;     /* step *= factor or /= factor after each hop (0.9) */
  int local_iterations;   /* simplex iterations per local search at most */
  double local_size;      /* simplex size (in u, ~ fraction of the range) to stop at */
  FILE *progress;         /* one line per hop, may be NULL */
  const char *name;       /* prefix of the progress lines */
} r2i2_opt_settings;

/* Fills the defaults above (seed 1, 10 hops, step 0.25, T 1, no budget, ftol -1, 0.5,
 * 0.9, 40 iterations, size 1e-3, no progress). */
void r2i2_opt_settings_default(r2i2_opt_settings *s);

typedef struct {
  double target;
  int squared;            /* 1: f = (r - target)^2, 0: f = r */
} r2i2_opt_objective;

/* ---- the cache ---- */
typedef struct r2i2_opt_cache r2i2_opt_cache;

/* file: CSV the cache is loaded from and appended to (NULL: memory only). Rows whose
 * length differs from n are an error naming the file and line. */
int r2i2_opt_cache_create(int n, const char *file, r2i2_opt_cache **c);
/* Also look up (read only) the rows of another file; reread when a key is missing, so
 * processes running side by side see each other's evaluations. A missing file is empty. */
int r2i2_opt_cache_attach(r2i2_opt_cache *c, const char *file);
/* 1 and *response if key is known, 0 if not, negative on an I/O error. */
int r2i2_opt_cache_lookup(r2i2_opt_cache *c, const long *key, double *response);
int r2i2_opt_cache_store(r2i2_opt_cache *c, const long *key, const double *x, double response);
int r2i2_opt_cache_size(const r2i2_opt_cache *c);
void r2i2_opt_cache_destroy(r2i2_opt_cache **c);

/* ---- a run ---- */
typedef struct {
  int hop;                /* 0: the first local search, k: hop k */
  int evaluation;         /* distinct designs so far, this one included (0: asked before) */
  int cached;
  double x[R2I2_OPT_MAX_VARS];
  double response, f;
} r2i2_opt_record;

typedef struct {
  int hop;
  double f_trial;         /* minimum the hop's local search found */
  double f_current;       /* after the Metropolis decision */
  double f_best;
  int accepted;
  double step;            /* the step used by this hop */
} r2i2_opt_hop_record;

typedef enum { R2I2_OPT_STOP_HOPS, R2I2_OPT_STOP_BUDGET, R2I2_OPT_STOP_TOLERANCE } r2i2_opt_stop;

typedef struct {
  int nrecords, cap_records;
  r2i2_opt_record *records;   /* every objective call, in order */
  int nhops;
  r2i2_opt_hop_record *hops;  /* nhops, the first local search is hop 0 */
  double best_x[R2I2_OPT_MAX_VARS];
  double best_f, best_response;
  int evaluations;             /* distinct designs asked for (what the budget counts) */
  int computed;                /* of which computed now (not in the cache) */
  int cache_hits;              /* calls answered by the cache */
  int accepted;
  r2i2_opt_stop stop;
} r2i2_opt_result;

const char *r2i2_opt_stop_name(r2i2_opt_stop s);

/* Minimise. cache may be NULL (a private in-memory one is used). */
int r2i2_opt_basinhop(const r2i2_opt_space *sp, const r2i2_opt_settings *s, const r2i2_opt_objective *obj,
                      r2i2_opt_eval_fn fn, void *ctx, r2i2_opt_cache *cache, r2i2_opt_result *res);
void r2i2_opt_result_free(r2i2_opt_result *res);

/* The Metropolis rule: 1 if a move from f_cur to f_new is accepted given a uniform
 * draw u in [0, 1). */
int r2i2_opt_metropolis(double f_new, double f_cur, double temperature, double u);

#endif
