/* placeholder until the accuracy study is built */
#include "core/error.h"
#include "study/study.h"

int r2i2_study_accuracy(const char *case_dir, const r2i2_study_args *a, const r2i2_sweep_opts *o, r2i2_log *log)
{
  (void)case_dir;
  (void)a;
  (void)o;
  (void)log;
  R2I2_FAIL(R2I2_USAGE, "study accuracy: not built yet");
}
