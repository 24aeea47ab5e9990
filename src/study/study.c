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
