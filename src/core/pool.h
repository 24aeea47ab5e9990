/* r2i2 — a pool of forked worker processes: jobs 0 .. n-1, at most `jobs` of them
 * running at once, each in a child process of its own, their exit statuses handed
 * back as they end. Sweeps (a case run per point) and inverse design (a case run per
 * design, a search per target) run their processes through it.
 *
 * A job runs in a forked copy of the caller: it sees the caller's memory as it was at
 * the fork and returns an r2i2 code, which becomes the child's exit status
 * (r2i2_code_exit_status; 0 on success). The caller learns of it through `done`, in the
 * caller's process, in the order the children end.
 *
 * On an error (a failed fork, a callback's negative return) and when *stop is set, no
 * new job starts and the pool waits for the running ones before it returns, so no
 * child outlives the call: an interrupt (SIGINT reaches the whole process group) stops
 * the children themselves, which end their runs and exit. */
#ifndef R2I2_CORE_POOL_H
#define R2I2_CORE_POOL_H

#include <signal.h>

typedef struct {
  int jobs;                    /* processes at once (values below 1 count as 1) */
  volatile sig_atomic_t *stop; /* no new job once *stop is set; may be NULL */
  /* In the caller, before job j is forked: 1 to start it, 0 to skip it, negative to
   * fail. May be NULL (every job starts). */
  int (*prepare)(void *ctx, int j);
  /* In the child: the job's work; 0 or a negative r2i2 code (the child's message
   * printed by the job itself). */
  int (*run)(void *ctx, int j);
  /* In the caller, when job j has ended: its exit status (128 + the signal for a child
   * killed by one); 0 or negative to fail. May be NULL. */
  int (*done)(void *ctx, int j, int status);
  void *ctx;
} r2i2_pool;

/* Run jobs 0 .. njobs-1 through the pool; 0, or the first error (a failed fork or
 * wait, a callback's code). */
int r2i2_pool_run(const r2i2_pool *p, int njobs);

/* The exit status of a wait status: the child's exit code, or 128 + the signal that
 * ended it (as a shell reports it). */
int r2i2_pool_exit_status(int wait_status);

#endif
