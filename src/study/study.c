#include "study/study.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "study/cooldown.h"

int r2i2_study_check_args(const char *study, const char *power, const char *time, int nparams, int nreport,
                          const char *compare)
{
  R2I2_CHECK(study && (!strcmp(study, "cooldown") || !strcmp(study, "seal-width") || !strcmp(study, "accuracy")),
             R2I2_USAGE, "study '%s': the studies built are: cooldown, seal-width, accuracy", study ? study : "");
  if (!strcmp(study, "cooldown"))
    R2I2_CHECK(power, R2I2_USAGE, "study cooldown needs --power P1,P2,... (e.g. --power 1,3,5 W)");
  R2I2_CHECK(!time || !strcmp(study, "seal-width"), R2I2_USAGE, "--time belongs to 'study seal-width'");
  R2I2_CHECK(!power || strcmp(study, "accuracy"), R2I2_USAGE, "--power belongs to 'study cooldown' and 'seal-width'");
  R2I2_CHECK(!(nparams || nreport) || !strcmp(study, "accuracy"), R2I2_USAGE,
             "--param and --report belong to 'sweep' and 'study accuracy'");
  R2I2_CHECK(!compare || !strcmp(study, "accuracy"), R2I2_USAGE, "--compare '%s' belongs to 'study accuracy'",
             compare);
  return 0;
}

int r2i2_study_values(const char *option, const char *text, r2i2_quantity q, double *si, int *count)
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
  R2I2_CHECK(*unit, R2I2_UNIT, "%s '%s': \"%s\" has no unit; write values such as \"1,3,5 %s\"", option, text,
             items[k - 1], q == R2I2_Q_TIME ? "s" : "W");
  for (int i = 0; i < k; ++i) {
    char v[160];
    char *e = NULL;
    (void)strtod(items[i], &e);
    while (e && *e == ' ')
      ++e;
    snprintf(v, sizeof v, "%s%s%s", items[i], e && *e ? "" : " ", e && *e ? "" : unit);
    if (r2i2_quantity_parse(v, q, &si[i]) < 0)
      return r2i2_error_prefix(R2I2_UNIT, "%s '%s': ", option, text);
    R2I2_CHECK(si[i] > 0, R2I2_USAGE, "%s '%s': \"%s\" must be positive", option, text, v);
  }
  *count = k;
  return 0;
}

int r2i2_study_run(const char *case_dir, const r2i2_study_args *a, const r2i2_sweep_opts *o, r2i2_log *log)
{
  if (!strcmp(a->study, "seal-width"))
    return r2i2_study_seal_width(case_dir, a, o, log);
  if (!strcmp(a->study, "accuracy"))
    return r2i2_study_accuracy(case_dir, a, o, log);
  r2i2_sweep_report sr;
  R2I2_CALL(r2i2_study_cooldown(case_dir, a->power, o, log, &sr));
  if (sr.root)
    printf("%d power(s): %d run, %d done earlier, %d failed; table in %s/study-cooldown/cooldown.csv, plot cooldown.png\n",
           sr.npoints, sr.nrun, sr.nreused, sr.nfailed, case_dir);
  return 0;
}
