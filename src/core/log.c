#include "core/log.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/error.h"

struct r2i2_log {
  r2i2_log_level verbosity;
  FILE *file;
  char command[2048]; /* the command line, written at the top of every log file */
  int live_line;      /* a progress line is on stderr, unterminated: clear it first */
};

void r2i2_log_live_line(r2i2_log *log, int shown)
{
  if (log)
    log->live_line = shown;
}

void r2i2_log_set_command(r2i2_log *log, int argc, char **argv)
{
  size_t len = 0;
  log->command[0] = '\0';
  for (int i = 0; i < argc && len + 1 < sizeof log->command; ++i) {
    const char *a = argv[i];
    int quote = !a[0] || strpbrk(a, " \t\"'$*?[]{}();&|<>") != NULL;
    int w = snprintf(log->command + len, sizeof log->command - len, quote ? "%s'%s'" : "%s%s", i ? " " : "", a);
    if (w < 0 || (size_t)w >= sizeof log->command - len) {
      memcpy(log->command + sizeof log->command - 4, "...", 4);
      break;
    }
    len += (size_t)w;
  }
}

static const char *level_tag(r2i2_log_level level)
{
  switch (level) {
  case R2I2_LOG_ERROR:
    return "error: ";
  case R2I2_LOG_WARN:
    return "warning: ";
  default:
    return "";
  }
}

int r2i2_log_create(r2i2_log_level verbosity, r2i2_log **log)
{
  *log = calloc(1, sizeof **log);
  R2I2_CHECK(*log, R2I2_MEMORY, "cannot allocate the logger");
  (*log)->verbosity = verbosity;
  return 0;
}

int r2i2_log_set_file(r2i2_log *log, const char *path)
{
  if (log->file)
    fclose(log->file);
  log->file = NULL;
  if (!path)
    return 0;
  log->file = fopen(path, "w");
  R2I2_CHECK(log->file, R2I2_IO, "cannot open log file '%s' for writing", path);
  char when[64] = "unknown";
  time_t now = time(NULL);
  struct tm tm;
  if (localtime_r(&now, &tm))
    strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S %z", &tm);
  fprintf(log->file, "started: %s\n", when);
  if (log->command[0])
    fprintf(log->file, "command: %s\n", log->command);
  return 0;
}

void r2i2_log_destroy(r2i2_log **log)
{
  if (!log || !*log)
    return;
  if ((*log)->file)
    fclose((*log)->file);
  free(*log);
  *log = NULL;
}

r2i2_log_level r2i2_log_verbosity(const r2i2_log *log)
{
  return log ? log->verbosity : R2I2_LOG_WARN;
}

void r2i2_log_msg(r2i2_log *log, r2i2_log_level level, const char *fmt, ...)
{
  r2i2_log_level verbosity = log ? log->verbosity : R2I2_LOG_WARN;
  va_list ap;
  if (level <= verbosity) {
    if (log && log->live_line) { /* the progress line goes; the next update redraws it */
      fputs("\r\033[K", stderr);
      if (log->live_line == 1)
        log->live_line = 0;
    }
    va_start(ap, fmt);
    fprintf(stderr, "r2i2: %s", level_tag(level));
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
  }
  if (log && log->file) {
    va_start(ap, fmt);
    fputs(level_tag(level), log->file);
    vfprintf(log->file, fmt, ap);
    fputc('\n', log->file);
    va_end(ap);
    fflush(log->file);
  }
}

void r2i2_log_file_only(r2i2_log *log, const char *fmt, ...)
{
  if (!log || !log->file)
    return;
  va_list ap;
  va_start(ap, fmt);
  vfprintf(log->file, fmt, ap);
  va_end(ap);
}
