/* r2i2 tests — tiny assertion helpers. Each failure prints file, line, the values and
 * the tolerance; main returns check_result() so ctest sees the failure. */
#ifndef R2I2_TESTS_CHECK_H
#define R2I2_TESTS_CHECK_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/error.h"

static int check_failures;

#define CHECK(cond)                                                        \
  do {                                                                     \
    if (!(cond)) {                                                         \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      ++check_failures;                                                    \
    }                                                                      \
  } while (0)

/* |got - want| <= rtol * |want| (absolute when want == 0). */
#define CHECK_REL(got, want, rtol)                                                   \
  do {                                                                               \
    double g_ = (got), w_ = (want), t_ = (rtol);                                     \
    double e_ = w_ != 0 ? fabs(g_ - w_) / fabs(w_) : fabs(g_);                       \
    if (!(e_ <= t_)) {                                                               \
      fprintf(stderr, "%s:%d: %s = %.12g, want %.12g (rel err %.3g > %.3g)\n",       \
              __FILE__, __LINE__, #got, g_, w_, e_, t_);                             \
      ++check_failures;                                                              \
    }                                                                                \
  } while (0)

#define CHECK_ABS(got, want, atol)                                                   \
  do {                                                                               \
    double g_ = (got), w_ = (want), t_ = (atol);                                     \
    if (!(fabs(g_ - w_) <= t_)) {                                                    \
      fprintf(stderr, "%s:%d: %s = %.12g, want %.12g (abs err %.3g > %.3g)\n",       \
              __FILE__, __LINE__, #got, g_, w_, fabs(g_ - w_), t_);                  \
      ++check_failures;                                                              \
    }                                                                                \
  } while (0)

/* A call that must succeed; prints the r2i2 error when it does not. */
#define CHECK_OK(expr)                                                            \
  do {                                                                            \
    int rc_ = (expr);                                                             \
    if (rc_ < 0) {                                                                \
      fprintf(stderr, "%s:%d: %s failed: ", __FILE__, __LINE__, #expr);           \
      r2i2_error_print(stderr, 1);                                                \
      r2i2_error_clear();                                                         \
      ++check_failures;                                                           \
    }                                                                             \
  } while (0)

/* A call that must fail with this code and a message containing needle. */
#define CHECK_FAILS(expr, code, needle)                                                \
  do {                                                                                 \
    r2i2_error_clear();                                                                \
    int rc_ = (expr);                                                                  \
    if (rc_ != (code)) {                                                               \
      fprintf(stderr, "%s:%d: %s returned %d, want %d\n", __FILE__, __LINE__, #expr,   \
              rc_, (int)(code));                                                       \
      ++check_failures;                                                                \
    } else if ((needle) && !strstr(r2i2_error_message(), (needle))) {                  \
      fprintf(stderr, "%s:%d: message \"%s\" lacks \"%s\"\n", __FILE__, __LINE__,      \
              r2i2_error_message(), (const char *)(needle));                           \
      ++check_failures;                                                                \
    }                                                                                  \
    r2i2_error_clear();                                                                \
  } while (0)

static inline int check_result(const char *name)
{
  if (check_failures)
    fprintf(stderr, "%s: %d check(s) failed\n", name, check_failures);
  else
    printf("%s: all checks passed\n", name);
  return check_failures ? 1 : 0;
}

#endif
