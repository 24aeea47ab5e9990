/* The process pool: every job's exit status reaches `done` (an r2i2 code as its exit
 * status, a signal as 128 + its number), skipped jobs never start, no more than `jobs`
 * children run at once, a stop flag starts nothing, and a failing callback returns its
 * error only after every running child has been reaped. */
#include <errno.h>
#include <signal.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "check.h"
#include "core/error.h"
#include "core/pool.h"

enum { NJOBS = 7 };

typedef struct {
  int status[NJOBS];
  int ndone, running, most;
} pool_log;

static int skip_two(void *ctx, int j)
{
  pool_log *l = ctx;
  if (j == 2)
    return 0;
  l->running++;
  if (l->running > l->most)
    l->most = l->running;
  return 1;
}

/* job 4 fails as a bad case would (exit 65), job 5 is killed by a signal */
static int exit_by_job(void *ctx, int j)
{
  (void)ctx;
  nanosleep(&(struct timespec){0, 20000000}, NULL);
  if (j == 5)
    raise(SIGKILL);
  return j == 4 ? R2I2_CASE : 0;
}

static int record(void *ctx, int j, int status)
{
  pool_log *l = ctx;
  l->status[j] = status;
  l->ndone++;
  l->running--;
  return 0;
}

static int fail_at_first(void *ctx, int j, int status)
{
  (void)j;
  (void)status;
  ((pool_log *)ctx)->ndone++;
  return r2i2_error_set(R2I2_IO, __FILE__, __LINE__, __func__, "a job's result cannot be kept");
}

int main(void)
{
  pool_log l;
  memset(&l, 0, sizeof l);
  for (int j = 0; j < NJOBS; ++j)
    l.status[j] = -1;
  r2i2_pool p = {3, NULL, skip_two, exit_by_job, record, &l};
  CHECK_OK(r2i2_pool_run(&p, NJOBS));
  CHECK(l.ndone == NJOBS - 1);
  CHECK(l.status[2] == -1); /* skipped: never started, never done */
  CHECK(l.status[0] == 0 && l.status[6] == 0);
  CHECK(l.status[4] == r2i2_code_exit_status(R2I2_CASE));
  CHECK(l.status[5] == 128 + SIGKILL);
  CHECK(l.most == 3); /* 6 jobs, 3 at once: the pool was full */
  CHECK(l.running == 0);

  volatile sig_atomic_t stop = 1;
  memset(&l, 0, sizeof l);
  r2i2_pool stopped = {2, &stop, NULL, exit_by_job, record, &l};
  CHECK_OK(r2i2_pool_run(&stopped, NJOBS));
  CHECK(l.ndone == 0);

  memset(&l, 0, sizeof l);
  r2i2_pool failing = {3, NULL, NULL, exit_by_job, fail_at_first, &l};
  CHECK_FAILS(r2i2_pool_run(&failing, NJOBS), R2I2_IO, "cannot be kept");
  CHECK(l.ndone == 1);                                      /* no done after the error, no new job */
  CHECK(waitpid(-1, NULL, WNOHANG) < 0 && errno == ECHILD); /* every child reaped */
  return check_result("test_core_pool");
}
