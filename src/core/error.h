/* r2i2 — error codes and the one path every error passes through.
 *
 * Fallible functions return int: 0 on success, a negative r2i2_code otherwise.
 * R2I2_CHECK records where and why (a message a user can act on) and returns;
 * R2I2_CALL propagates a failure from a callee, adding its own frame.
 *
 * The error record is thread-local: it is the one piece of process state in r2i2,
 * kept for the same reason PETSc keeps its error stack (every layer must be able to
 * add context without threading a handle through every signature). */
#ifndef R2I2_CORE_ERROR_H
#define R2I2_CORE_ERROR_H

#include <stdarg.h>
#include <stdio.h>

/* One list generates the enum, the names and the process exit codes.
 * columns: enum suffix, value, exit code (sysexits.h conventions), short text */
#define R2I2_CODE_LIST(X)                                               \
  X(OK,          0,   0,  "success")                                    \
  X(USAGE,      -1,  64,  "usage error")                                \
  X(CASE,       -2,  65,  "bad case")                                   \
  X(UNIT,       -3,  65,  "bad unit")                                   \
  X(GEOMETRY,   -4,  65,  "impossible geometry")                        \
  X(MISSING,    -5,  66,  "missing input")                              \
  X(IO,         -6,  74,  "input/output error")                         \
  X(MEMORY,     -7,  71,  "out of memory")                              \
  X(LIBRARY,    -8,  70,  "external library error")                     \
  X(INTERNAL,   -9,  70,  "internal error")                             \
  X(NUMERIC,   -10,   1,  "numerical failure")                          \
  X(NOTBUILT,  -11,  65,  "feature not built")                          \
  X(INTERRUPT, -12, 130,  "interrupted")                              \
  X(LIMIT,     -13,  75,  "budget exceeded")

typedef enum {
#define R2I2_CODE_ENUM(name, value, exitc, text) R2I2_##name = value,
  R2I2_CODE_LIST(R2I2_CODE_ENUM)
#undef R2I2_CODE_ENUM
} r2i2_code;

/* Short text for a code ("bad case"). Never NULL. */
const char *r2i2_code_text(int code);
/* Process exit status for a code (64 usage, 65 bad case, 66 missing input, ...). */
int r2i2_code_exit_status(int code);

/* Record an error; returns code so it can be used in a return statement. */
int r2i2_error_set(int code, const char *file, int line, const char *func,
                   const char *fmt, ...) __attribute__((format(printf, 5, 6)));
/* Put context in front of the current error's message ("case.yaml:12: key 'x': " +
 * message) and make code its code; returns code. */
int r2i2_error_prefix(int code, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Add a propagation frame (file, line, function) to the current error. */
int r2i2_error_trace(int code, const char *file, int line, const char *func);
/* The message of the first (innermost) error, "" when none. */
const char *r2i2_error_message(void);
/* The code of the current error, R2I2_OK when none. */
int r2i2_error_code(void);
/* Print "r2i2: error: <message>" and, when verbose, the trace. */
void r2i2_error_print(FILE *out, int verbose);
/* Forget the current error (after it has been handled). */
void r2i2_error_clear(void);

#define R2I2_CHECK(cond, code, ...)                                           \
  do {                                                                        \
    if (!(cond))                                                              \
      return r2i2_error_set((code), __FILE__, __LINE__, __func__, __VA_ARGS__); \
  } while (0)

#define R2I2_FAIL(code, ...) \
  return r2i2_error_set((code), __FILE__, __LINE__, __func__, __VA_ARGS__)

#define R2I2_CALL(expr)                                                   \
  do {                                                                    \
    int r2i2_call_rc_ = (expr);                                           \
    if (r2i2_call_rc_ < 0)                                                \
      return r2i2_error_trace(r2i2_call_rc_, __FILE__, __LINE__, __func__); \
  } while (0)

/* For functions with a single-exit cleanup: set rc and jump to the label. */
#define R2I2_CALL_GOTO(rc, label, expr)                                   \
  do {                                                                    \
    (rc) = (expr);                                                        \
    if ((rc) < 0) {                                                       \
      r2i2_error_trace((rc), __FILE__, __LINE__, __func__);               \
      goto label;                                                         \
    }                                                                     \
  } while (0)

#define R2I2_CHECK_GOTO(rc, label, cond, code, ...)                             \
  do {                                                                          \
    if (!(cond)) {                                                              \
      (rc) = r2i2_error_set((code), __FILE__, __LINE__, __func__, __VA_ARGS__); \
      goto label;                                                               \
    }                                                                           \
  } while (0)

#endif
