/* r2i2 — the `study` subcommands: cooldown (study/cooldown.h), seal-width and accuracy
 * (below), all built on the sweep engine (study/sweep.h), so they resume, take --force
 * and share their points among MPI ranks like sweeps. */
#ifndef R2I2_STUDY_STUDY_H
#define R2I2_STUDY_STUDY_H

#include "core/log.h"
#include "core/units.h"
#include "study/sweep.h"

typedef struct {
  const char *study;            /* cooldown, seal-width, accuracy */
  const char *power;            /* --power list */
  const char *time;             /* --time list */
  int nparams;                  /* accuracy: --param KEY=L1,L2,... (the ladder) */
  const char *const *params;
  int nreport;                  /* accuracy: --report KEY (the quantities) */
  const char *const *report;
  const char *compare;          /* accuracy: --compare KEY=A,B,... (the ladder per value), NULL: none */
} r2i2_study_args;

/* 0 if the options fit the study, else R2I2_USAGE with the message set. */
int r2i2_study_check_args(const char *study, const char *power, const char *time, int nparams, int nreport,
                          const char *compare);
int r2i2_study_run(const char *case_dir, const r2i2_study_args *a, const r2i2_sweep_opts *o, r2i2_log *log);

/* "1,3,5 W": values of quantity q in SI (a value without a unit takes the last one's). */
enum { R2I2_STUDY_MAX_VALUES = 64, R2I2_STUDY_MAX_SETS = 160, R2I2_STUDY_VALUE_LEN = 160 };
int r2i2_study_values(const char *option, const char *text, r2i2_quantity q, double *si, int *count);
/* The comma-separated values of text, each written with its unit (a value without one
 * takes the last value's) into out[0 .. *count-1]; hint ends the message when the last
 * value has no unit ("write <hint>"). */
int r2i2_study_split_values(const char *option, const char *text, const char *hint,
                            char (*out)[R2I2_STUDY_VALUE_LEN], int *count);

int r2i2_study_seal_width(const char *case_dir, const r2i2_study_args *a, const r2i2_sweep_opts *o, r2i2_log *log);
int r2i2_study_accuracy(const char *case_dir, const r2i2_study_args *a, const r2i2_sweep_opts *o, r2i2_log *log);

#endif
