/* r2i2 — parameter sweeps: a case run at every point of a grid of overrides, each
 * point in its own folder CASE/sweep/NNN/ (results/ and point.yaml), several points at
 * once in separate processes, then one table of every point's scalar results.
 * Finished points (same overrides, results/summary.json present) are not run again. */
#ifndef R2I2_STUDY_SWEEP_H
#define R2I2_STUDY_SWEEP_H

#include <signal.h>

#include "core/log.h"

enum { R2I2_SWEEP_MAX_PARAMS = 8, R2I2_SWEEP_MAX_VALUES = 256, R2I2_SWEEP_MAX_REPORT = 16 };

typedef struct {
  int jobs;                     /* processes at once (0: the number of cores) */
  int nsets;                    /* overrides applied to every point */
  const char *const *sets;
  int nreport;                  /* summary keys shown on stdout and plotted */
  const char *report[R2I2_SWEEP_MAX_REPORT];
  volatile sig_atomic_t *stop;  /* caller's stop flag, may be NULL */
} r2i2_sweep_opts;

typedef struct {
  int npoints;
  int nrun;                     /* run now */
  int nreused;                  /* finished earlier, not run again */
  int nfailed;
  char table[1200];             /* CASE/sweep/sweep.csv */
} r2i2_sweep_report;

/* params: "key=v1,v2,..." (commas inside [] or {} do not split). */
int r2i2_sweep_run(const char *case_dir, int nparams, const char *const *params, const r2i2_sweep_opts *o,
                   r2i2_log *log, r2i2_sweep_report *rep);

#endif
