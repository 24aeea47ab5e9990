#include "core/error.h"

#include <stdio.h>
#include <string.h>

enum { R2I2_ERROR_MSG = 2048, R2I2_ERROR_FRAMES = 16 };

typedef struct {
  const char *file;
  int line;
  const char *func;
} r2i2_error_frame;

typedef struct {
  int code;
  char message[R2I2_ERROR_MSG];
  int nframes;
  r2i2_error_frame frames[R2I2_ERROR_FRAMES];
} r2i2_error_record;

static _Thread_local r2i2_error_record error_record;

const char *r2i2_code_text(int code)
{
  switch (code) {
#define R2I2_CODE_TEXT(name, value, exitc, text) \
  case value:                                    \
    return text;
    R2I2_CODE_LIST(R2I2_CODE_TEXT)
#undef R2I2_CODE_TEXT
  default:
    return "unknown error";
  }
}

int r2i2_code_exit_status(int code)
{
  switch (code) {
#define R2I2_CODE_EXIT(name, value, exitc, text) \
  case value:                                    \
    return exitc;
    R2I2_CODE_LIST(R2I2_CODE_EXIT)
#undef R2I2_CODE_EXIT
  default:
    return 70;
  }
}

static void push_frame(const char *file, int line, const char *func)
{
  if (error_record.nframes < R2I2_ERROR_FRAMES) {
    r2i2_error_frame *f = &error_record.frames[error_record.nframes++];
    f->file = file;
    f->line = line;
    f->func = func;
  }
}

int r2i2_error_set(int code, const char *file, int line, const char *func, const char *fmt, ...)
{
  error_record.code = code;
  error_record.nframes = 0;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(error_record.message, sizeof error_record.message, fmt, ap);
  va_end(ap);
  push_frame(file, line, func);
  return code;
}

int r2i2_error_prefix(int code, const char *fmt, ...)
{
  char prefix[R2I2_ERROR_MSG], joined[R2I2_ERROR_MSG];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(prefix, sizeof prefix, fmt, ap);
  va_end(ap);
  if (snprintf(joined, sizeof joined, "%s%s", prefix, error_record.message) >= (int)sizeof joined)
    joined[sizeof joined - 1] = '\0';
  memcpy(error_record.message, joined, sizeof joined);
  error_record.code = code;
  return code;
}

int r2i2_error_trace(int code, const char *file, int line, const char *func)
{
  if (error_record.code == R2I2_OK) {
    /* A callee returned a code without recording why: say so rather than stay silent. */
    error_record.code = code;
    snprintf(error_record.message, sizeof error_record.message, "%s (no further detail)",
             r2i2_code_text(code));
  }
  push_frame(file, line, func);
  return code;
}

const char *r2i2_error_message(void) { return error_record.message; }

int r2i2_error_code(void) { return error_record.code; }

void r2i2_error_print(FILE *out, int verbose)
{
  if (error_record.code == R2I2_OK)
    return;
  fprintf(out, "r2i2: error (%s): %s\n", r2i2_code_text(error_record.code), error_record.message);
  if (verbose)
    for (int i = 0; i < error_record.nframes; ++i)
      fprintf(out, "  at %s:%d (%s)\n", error_record.frames[i].file, error_record.frames[i].line,
              error_record.frames[i].func);
}

void r2i2_error_clear(void)
{
  error_record.code = R2I2_OK;
  error_record.message[0] = '\0';
  error_record.nframes = 0;
}
