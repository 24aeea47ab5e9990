/* r2i2 — logging: human messages to stderr by verbosity, everything to run.log. */
#ifndef R2I2_CORE_LOG_H
#define R2I2_CORE_LOG_H

#include <stdio.h>

typedef enum {
  R2I2_LOG_ERROR = 0,
  R2I2_LOG_WARN = 1,
  R2I2_LOG_INFO = 2,
  R2I2_LOG_DEBUG = 3
} r2i2_log_level;

typedef struct r2i2_log r2i2_log;

/* verbosity: messages at or below this level go to stderr (-q: WARN, default INFO, -v: DEBUG). */
int r2i2_log_create(r2i2_log_level verbosity, r2i2_log **log);
/* Also copy every message (all levels) to this file; NULL path closes the file. */
int r2i2_log_set_file(r2i2_log *log, const char *path);
void r2i2_log_destroy(r2i2_log **log);
/* The command line (quoted where a shell would need it), written with the date at the
 * top of every log file opened after this call. */
void r2i2_log_set_command(r2i2_log *log, int argc, char **argv);
/* A live progress line is (1) or is no longer (0) on stderr: messages to stderr clear it
 * first, so they do not run into it; 2: every message clears the line first (a process
 * whose parent draws the line, as the meshing child). log may be NULL. */
void r2i2_log_live_line(r2i2_log *log, int shown);
r2i2_log_level r2i2_log_verbosity(const r2i2_log *log);

/* log may be NULL: then WARN and ERROR go to stderr, nothing else. */
void r2i2_log_msg(r2i2_log *log, r2i2_log_level level, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* Write to run.log only (resolved parameters, library versions). */
void r2i2_log_file_only(r2i2_log *log, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

#define r2i2_log_info(log, ...) r2i2_log_msg((log), R2I2_LOG_INFO, __VA_ARGS__)
#define r2i2_log_warn(log, ...) r2i2_log_msg((log), R2I2_LOG_WARN, __VA_ARGS__)
#define r2i2_log_debug(log, ...) r2i2_log_msg((log), R2I2_LOG_DEBUG, __VA_ARGS__)

#endif
