/* r2i2 — the value lists the studies take ("1,3,5 W" for --power, "5,10 s" for --time),
 * apart from the dispatcher (study.c) so that a study calls it without calling back into
 * the file that calls the study. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "study/study.h"

int r2i2_study_split_values(const char *option, const char *text, const char *hint,
                            char (*out)[R2I2_STUDY_VALUE_LEN], int *count)
{
  char buf[1024];
  R2I2_CHECK(strlen(text) < sizeof buf, R2I2_USAGE, "%s '%s': too long", option, text);
  snprintf(buf, sizeof buf, "%s", text);
  char *items[R2I2_STUDY_MAX_VALUES];
  int k = 0;
  char *save = NULL;
  for (char *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
    R2I2_CHECK(k < R2I2_STUDY_MAX_VALUES, R2I2_USAGE, "%s '%s': more than %d values", option, text,
               R2I2_STUDY_MAX_VALUES);
    while (*t == ' ')
      ++t;
    items[k++] = t;
  }
  R2I2_CHECK(k >= 1, R2I2_USAGE, "%s '%s': no values", option, text);
  char *end = NULL;
  (void)strtod(items[k - 1], &end);
  const char *unit = end;
  while (*unit == ' ')
    ++unit;
  R2I2_CHECK(*unit, R2I2_UNIT, "%s '%s': \"%s\" has no unit; write %s", option, text, items[k - 1], hint);
  for (int i = 0; i < k; ++i) {
    char *e = NULL;
    (void)strtod(items[i], &e);
    while (e && *e == ' ')
      ++e;
    snprintf(out[i], R2I2_STUDY_VALUE_LEN, "%s%s%s", items[i], e && *e ? "" : " ", e && *e ? "" : unit);
  }
  *count = k;
  return 0;
}

int r2i2_study_values(const char *option, const char *text, r2i2_quantity q, double *si, int *count)
{
  char v[R2I2_STUDY_MAX_VALUES][R2I2_STUDY_VALUE_LEN];
  int k = 0;
  R2I2_CALL(r2i2_study_split_values(option, text, q == R2I2_Q_TIME ? "values such as \"1,3,5 s\""
                                                                     : "values such as \"1,3,5 W\"",
                                    v, &k));
  for (int i = 0; i < k; ++i) {
    if (r2i2_quantity_parse(v[i], q, &si[i]) < 0)
      return r2i2_error_prefix(R2I2_UNIT, "%s '%s': ", option, text);
    R2I2_CHECK(si[i] > 0, R2I2_USAGE, "%s '%s': \"%s\" must be positive", option, text, v[i]);
  }
  *count = k;
  return 0;
}
