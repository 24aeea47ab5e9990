/* r2i2 — parameter sweeps: a case run at every point of a grid of overrides, each
 * point in its own folder CASE/sweep/NNN/ (results/ and point.yaml), several points at
 * once in separate processes, then one table of every point's scalar results.
 *
 * A point's folder is named by its own values, CASE/sweep/points/KEY=VALUE,.../, so
 * that another sweep never overwrites it; CASE/sweep/NNN is a link to point NNN's folder
 * of the latest sweep (the address studies read their points by).
 *
 * A point is not run again when its results are complete (results/summary.json with
 * "complete": true) and its point.yaml matches: the same overrides and the same
 * fingerprint of the case as resolved (case.yaml, --set values, material cards) and of
 * the case folder's input files. `force` reruns every point.
 *
 * Under `mpirun` (built with MPI) the points are dealt round-robin to the ranks, each
 * rank runs its own (jobs at once); rank 0 then collects the statuses and alone writes
 * tables and plots and prints (study/par.h). */
#ifndef R2I2_STUDY_SWEEP_H
#define R2I2_STUDY_SWEEP_H

#include <signal.h>

#include "core/log.h"

enum { R2I2_SWEEP_MAX_PARAMS = 8, R2I2_SWEEP_MAX_VALUES = 256, R2I2_SWEEP_MAX_REPORT = 16 };

typedef struct {
  int jobs;                     /* processes at once per rank (0: cores, 1 under MPI) */
  int nsets;                    /* overrides applied to every point */
  const char *const *sets;
  int nreport;                  /* summary keys shown on stdout and plotted */
  const char *report[R2I2_SWEEP_MAX_REPORT];
  volatile sig_atomic_t *stop;  /* caller's stop flag, may be NULL */
  int force;                    /* rerun points that are done */
  const char *folder;           /* CASE/<folder>/NNN (NULL: "sweep") */
  int strict_report;            /* 1 (r2i2 sweep): a report key no point's summary has is an
                                   error, not a column of "-" */
  const char *mesh_cache;       /* the points' mesh cache folder (NULL: CASE/<folder>/mesh-cache) */
} r2i2_sweep_opts;

typedef struct {
  int npoints;
  int nrun;                     /* run now (all ranks) */
  int nreused;                  /* finished earlier, not run again */
  int nfailed;
  int root;                     /* 1 on the rank that writes tables (always 1 without MPI) */
  int nranks;
  char table[1200];             /* CASE/sweep/sweep.csv */
} r2i2_sweep_report;

/* One point: its overrides "key=value" (applied after the options' sets). */
typedef struct {
  int nsets;
  const char *sets[R2I2_SWEEP_MAX_PARAMS * 2];
} r2i2_sweep_point;

/* Split s in place at the commas outside [] and {} into at most max values (leading
 * spaces trimmed); the messages (empty value, too many values, unbalanced brackets) name
 * the option ("--param", "--compare") and its text. */
int r2i2_split_values(const char *option, const char *text, char *s, char **out, int max, int *count);

/* params: "key=v1,v2,..." (commas inside [] or {} do not split). */
int r2i2_sweep_run(const char *case_dir, int nparams, const char *const *params, const r2i2_sweep_opts *o,
                   r2i2_log *log, r2i2_sweep_report *rep);

/* The engine under sweeps and studies: check every point as a case, run those not done
 * in CASE/<folder>/NNN/, fill status[k] (0 ok, else the point's exit status) on every
 * rank. */
int r2i2_sweep_points(const char *case_dir, int npoints, const r2i2_sweep_point *pts, const r2i2_sweep_opts *o,
                      r2i2_log *log, int *status, r2i2_sweep_report *rep);

/* CASE/<folder>/NNN/results/summary.json of point k. */
const char *r2i2_sweep_point_summary(const char *case_dir, const r2i2_sweep_opts *o, int k, char *buf, size_t n);

#endif
