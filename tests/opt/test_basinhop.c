/* Basin-hopping on analytic functions (the evaluator abstraction without a membrane):
 * the global minimum of a multi-minimum function, determinism for a seed, the cache
 * (in a run and across runs through its file), bounds, the budget and tolerance stops,
 * the Metropolis rule and the adaptive step. */
#include <gsl/gsl_rng.h>
#include <stdlib.h>
#include <unistd.h>

#include "opt/basinhop.h"
#include "tests/check.h"

typedef struct {
  int calls;
  int outside;          /* calls with x outside the bounds */
  const r2i2_opt_space *sp;
  int kind;             /* 0 Rastrigin, 1 tilted double well, 2 plane, 3 constant */
} counter;

static int fn(void *p, int n, const double *x, double *r)
{
  counter *c = p;
  c->calls++;
  for (int i = 0; i < n; ++i)
    if (x[i] < c->sp->lower[i] || x[i] > c->sp->upper[i])
      c->outside++;
  double f = 0;
  if (c->kind == 0) {
    f = 10.0 * n;
    for (int i = 0; i < n; ++i)
      f += x[i] * x[i] - 10 * cos(2 * M_PI * x[i]);
  } else if (c->kind == 1) {
    f = (x[0] * x[0] - 1) * (x[0] * x[0] - 1) + 0.3 * x[0];
  } else if (c->kind == 2) {
    f = x[0] + 2.5 * x[1];
  } else {
    f = 1.25;
  }
  *r = f;
  return 0;
}

static r2i2_opt_space rastrigin_space(void)
{
  r2i2_opt_space sp = {2, {-5.12, -5.12}, {5.12, 5.12}, {3.71, -2.93}, {1e-6, 1e-6}};
  return sp;
}

static r2i2_opt_settings rastrigin_settings(unsigned long seed)
{
  r2i2_opt_settings s;
  r2i2_opt_settings_default(&s);
  s.seed = seed;
  s.hops = 80;
  s.step = 0.15; /* ~1.5 in x: about one basin spacing of the Rastrigin function */
  s.temperature = 1.0;
  s.local_iterations = 200;
  s.local_size = 1e-6;
  return s;
}

static int same_history(const r2i2_opt_result *a, const r2i2_opt_result *b)
{
  if (a->nrecords != b->nrecords || a->nhops != b->nhops)
    return 0;
  for (int i = 0; i < a->nrecords; ++i)
    if (memcmp(a->records[i].x, b->records[i].x, sizeof a->records[i].x) || a->records[i].f != b->records[i].f ||
        a->records[i].hop != b->records[i].hop)
      return 0;
  return 1;
}

int main(void)
{
  r2i2_opt_objective raw = {0, 0};

  /* 1. 2-D Rastrigin: 121 local minima in the box, the global one f = 0 at the origin.
   * Start in the basin at (4, -3) (f ~ 25); the snapped grid (1e-6) and the simplex size
   * 1e-6 bound how close the best point gets: |x| <= ~1e-5, f = 2 pi^2 * 10 |x|^2 ~ 2e-8. */
  {
    r2i2_opt_space sp = rastrigin_space();
    r2i2_opt_settings s = rastrigin_settings(11);
    counter c = {0, 0, &sp, 0};
    r2i2_opt_result res;
    CHECK_OK(r2i2_opt_basinhop(&sp, &s, &raw, fn, &c, NULL, &res));
    printf("rastrigin: best f %.3g at (%.2e, %.2e) after %d designs, %d accepted of %d hops\n", res.best_f,
           res.best_x[0], res.best_x[1], res.evaluations, res.accepted, res.nhops - 1);
    CHECK(res.best_f < 1e-6);
    CHECK_ABS(res.best_x[0], 0, 1e-4);
    CHECK_ABS(res.best_x[1], 0, 1e-4);
    CHECK(res.stop == R2I2_OPT_STOP_HOPS);
    CHECK(c.outside == 0);
    /* a local search alone (no hops) stays in a local minimum near the start: the
     * global search is what found the origin */
    r2i2_opt_settings s0 = s;
    s0.hops = 0;
    r2i2_opt_result loc;
    CHECK_OK(r2i2_opt_basinhop(&sp, &s0, &raw, fn, &c, NULL, &loc));
    printf("rastrigin, local search only: f %.4g at (%.3f, %.3f)\n", loc.best_f, loc.best_x[0], loc.best_x[1]);
    CHECK(loc.best_f > 1);

    /* 2. determinism: the same seed gives the identical history, another seed another */
    r2i2_opt_result again, other;
    CHECK_OK(r2i2_opt_basinhop(&sp, &s, &raw, fn, &c, NULL, &again));
    CHECK(same_history(&res, &again));
    r2i2_opt_settings s2 = rastrigin_settings(12);
    CHECK_OK(r2i2_opt_basinhop(&sp, &s2, &raw, fn, &c, NULL, &other));
    CHECK(!same_history(&res, &other));
    r2i2_opt_result_free(&res);
    r2i2_opt_result_free(&loc);
    r2i2_opt_result_free(&again);
    r2i2_opt_result_free(&other);
  }

  /* 3. tilted double well (x^2 - 1)^2 + 0.3 x on [-2, 2]: local minimum near +0.96,
   * global near -1.04. Start at 1.3 (in the right well). Reference: the minimum of the
   * snapped grid (resolution 1e-5) found by scanning it. */
  {
    r2i2_opt_space sp = {1, {-2}, {2}, {1.3}, {1e-5}};
    double xref = 0, fref = INFINITY;
    for (long k = 0; k <= 400000; ++k) {
      double x = -2 + 1e-5 * (double)k, f = (x * x - 1) * (x * x - 1) + 0.3 * x;
      if (f < fref) {
        fref = f;
        xref = x;
      }
    }
    r2i2_opt_settings s;
    r2i2_opt_settings_default(&s);
    s.seed = 5;
    s.hops = 20;
    s.step = 0.4;
    s.temperature = 0.5;
    s.local_iterations = 100;
    s.local_size = 1e-6;
    counter c = {0, 0, &sp, 1};
    r2i2_opt_result res;
    CHECK_OK(r2i2_opt_basinhop(&sp, &s, &raw, fn, &c, NULL, &res));
    printf("double well: best x %.6f f %.8f, grid reference x %.6f f %.8f\n", res.best_x[0], res.best_f, xref, fref);
    CHECK_ABS(res.best_x[0], xref, 1e-3); /* the simplex stops at size 1e-6 in u */
    CHECK_ABS(res.best_f, fref, 1e-6);
    CHECK(res.best_x[0] < 0);
    CHECK(c.outside == 0);
    r2i2_opt_result_free(&res);

    /* 4. (r - target)^2: the design whose response is 0.1 */
    r2i2_opt_objective sq = {0.1, 1};
    r2i2_opt_result r2;
    CHECK_OK(r2i2_opt_basinhop(&sp, &s, &sq, fn, &c, NULL, &r2));
    printf("double well = 0.1: x %.6f, response %.8f\n", r2.best_x[0], r2.best_response);
    CHECK_ABS(r2.best_response, 0.1, 1e-4);
    r2i2_opt_result_free(&r2);
  }

  /* 5. the cache: within a run every design is computed once (calls == distinct
   * designs); a rerun on the same cache file computes nothing and replays the history */
  {
    char file[] = "/tmp/r2i2-test-cacheXXXXXX";
    int fd = mkstemp(file);
    CHECK(fd >= 0);
    close(fd);
    r2i2_opt_space sp = rastrigin_space();
    sp.resolution[0] = sp.resolution[1] = 1e-3; /* coarse: the simplex revisits designs */
    r2i2_opt_settings s = rastrigin_settings(3);
    s.hops = 10;
    counter c = {0, 0, &sp, 0};
    r2i2_opt_cache *cache = NULL;
    CHECK_OK(r2i2_opt_cache_create(2, file, &cache));
    r2i2_opt_result first, second;
    CHECK_OK(r2i2_opt_basinhop(&sp, &s, &raw, fn, &c, cache, &first));
    int calls_first = c.calls;
    printf("cache: %d calls, %d designs, %d computed, %d hits, %d records\n", calls_first, first.evaluations,
           first.computed, first.cache_hits, first.nrecords);
    CHECK(calls_first == first.computed);
    CHECK(first.computed == first.evaluations);
    CHECK(first.cache_hits > 0);
    CHECK(first.nrecords == first.computed + first.cache_hits);
    CHECK(r2i2_opt_cache_size(cache) == first.computed);
    r2i2_opt_cache_destroy(&cache);
    c.calls = 0;
    CHECK_OK(r2i2_opt_cache_create(2, file, &cache));
    CHECK(r2i2_opt_cache_size(cache) == first.computed);
    CHECK_OK(r2i2_opt_basinhop(&sp, &s, &raw, fn, &c, cache, &second));
    CHECK(c.calls == 0);
    CHECK(second.computed == 0);
    CHECK(second.evaluations == first.evaluations);
    CHECK(same_history(&first, &second));
    r2i2_opt_cache_destroy(&cache);

    /* a malformed row is an error naming the file */
    FILE *f = fopen(file, "a");
    fputs("1,2,oops\n", f);
    fclose(f);
    CHECK_FAILS(r2i2_opt_cache_create(2, file, &cache), R2I2_CASE, "r2i2-test-cache");
    remove(file);
    r2i2_opt_result_free(&first);
    r2i2_opt_result_free(&second);
  }

  /* 6. bounds: a plane x + 2.5 y has its minimum at the lower corner; no call leaves the
   * box and the best design is the corner (to the resolution 1e-6) */
  {
    r2i2_opt_space sp = {2, {-1.5, 0.25}, {2.5, 3.75}, {0.7, 2.1}, {1e-6, 1e-6}};
    r2i2_opt_settings s;
    r2i2_opt_settings_default(&s);
    s.seed = 9;
    s.hops = 5;
    s.step = 0.5;
    s.local_iterations = 300;
    s.local_size = 1e-7;
    counter c = {0, 0, &sp, 2};
    r2i2_opt_result res;
    CHECK_OK(r2i2_opt_basinhop(&sp, &s, &raw, fn, &c, NULL, &res));
    printf("plane: best (%.7f, %.7f), %d calls, %d outside\n", res.best_x[0], res.best_x[1], c.calls, c.outside);
    CHECK(c.outside == 0);
    CHECK_ABS(res.best_x[0], -1.5, 1e-5);
    CHECK_ABS(res.best_x[1], 0.25, 1e-5);
    r2i2_opt_result_free(&res);

    /* 7. budget: exactly that many distinct designs, then stop */
    s.budget = 7;
    c.calls = 0;
    CHECK_OK(r2i2_opt_basinhop(&sp, &s, &raw, fn, &c, NULL, &res));
    CHECK(res.evaluations == 7);
    CHECK(c.calls == 7);
    CHECK(res.stop == R2I2_OPT_STOP_BUDGET);
    r2i2_opt_result_free(&res);

    /* 8. tolerance: stop at the first design with f <= ftol */
    s.budget = 0;
    s.ftol = -0.85; /* the minimum is -1.5 + 2.5 * 0.25 = -0.875 */
    CHECK_OK(r2i2_opt_basinhop(&sp, &s, &raw, fn, &c, NULL, &res));
    CHECK(res.stop == R2I2_OPT_STOP_TOLERANCE);
    CHECK(res.best_f <= -0.85);
    CHECK(res.records[res.nrecords - 1].f <= -0.85);
    CHECK(res.records[res.nrecords - 1].f == res.best_f);
    r2i2_opt_result_free(&res);
  }

  /* 9. Metropolis: uphill by T ln 2 is accepted with probability 1/2, by T ln 5 with
   * 1/5; downhill always. N = 40000 draws: 4 sigma = 4 sqrt(p(1-p)/N) = 0.010 and 0.008. */
  {
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 2024);
    int n = 40000, a2 = 0, a5 = 0, down = 0;
    double T = 3.7;
    for (int i = 0; i < n; ++i) {
      a2 += r2i2_opt_metropolis(1.0 + T * log(2.0), 1.0, T, gsl_rng_uniform(rng));
      a5 += r2i2_opt_metropolis(1.0 + T * log(5.0), 1.0, T, gsl_rng_uniform(rng));
      down += r2i2_opt_metropolis(0.5, 1.0, T, gsl_rng_uniform(rng));
    }
    printf("metropolis: accepted %.4f (want 0.5), %.4f (want 0.2), downhill %d of %d\n", (double)a2 / n,
           (double)a5 / n, down, n);
    CHECK_ABS((double)a2 / n, 0.5, 0.010);
    CHECK_ABS((double)a5 / n, 0.2, 0.008);
    CHECK(down == n);
    gsl_rng_free(rng);
  }

  /* 10. adaptive step: on a constant function every hop is accepted (rate 1 > 0.5), so
   * the step grows by 1/0.9 per hop up to the cap 1: step_k = min(1, 0.3 / 0.9^(k-1)) */
  {
    r2i2_opt_space sp = {1, {0}, {1}, {0.4}, {1e-4}};
    r2i2_opt_settings s;
    r2i2_opt_settings_default(&s);
    s.hops = 15;
    s.step = 0.3;
    s.local_iterations = 2;
    counter c = {0, 0, &sp, 3};
    r2i2_opt_result res;
    CHECK_OK(r2i2_opt_basinhop(&sp, &s, &raw, fn, &c, NULL, &res));
    CHECK(res.accepted == 15);
    for (int k = 1; k < res.nhops; ++k)
      CHECK_REL(res.hops[k].step, fmin(1.0, 0.3 / pow(0.9, k - 1)), 1e-12);
    r2i2_opt_result_free(&res);
  }
  return check_result("test_opt_basinhop");
}
