#include "core/log.h"

#include <stdarg.h>
#include <stdlib.h>

#include "core/error.h"

struct r2i2_log {
  r2i2_log_level verbosity;
  FILE *file;
};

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
