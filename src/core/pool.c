#include "core/pool.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "core/error.h"

int r2i2_pool_exit_status(int ws)
{
  return WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + (WIFSIGNALED(ws) ? WTERMSIG(ws) : 0);
}

/* In the child: the job, then exit with its status without running the caller's atexit
 * handlers or flushing its copies of the caller's buffers twice (they were flushed
 * before the fork). */
static void run_child(const r2i2_pool *p, int j)
{
  int rc = p->run(p->ctx, j);
  fflush(NULL);
  _exit(rc < 0 ? r2i2_code_exit_status(rc) : 0);
}

int r2i2_pool_run(const r2i2_pool *p, int njobs)
{
  int jobs = p->jobs < 1 ? 1 : p->jobs;
  if (jobs > njobs)
    jobs = njobs;
  if (jobs < 1)
    return 0;
  /* slot i runs job job[i] in process pid[i] (0: free) */
  pid_t *pid = calloc((size_t)jobs, sizeof *pid);
  int *job = calloc((size_t)jobs, sizeof *job);
  int rc = 0, running = 0, next = 0;
  if (!pid || !job) {
    free(pid);
    free(job);
    R2I2_FAIL(R2I2_MEMORY, "cannot allocate a pool of %d processes", jobs);
  }
  for (;;) {
    while (rc == 0 && running < jobs && next < njobs && !(p->stop && *p->stop)) {
      int j = next++;
      int go = p->prepare ? p->prepare(p->ctx, j) : 1;
      if (go < 0) {
        rc = r2i2_error_trace(go, __FILE__, __LINE__, __func__);
        break;
      }
      if (go == 0)
        continue;
      fflush(NULL);
      pid_t child = fork();
      if (child < 0) {
        rc = r2i2_error_set(R2I2_INTERNAL, __FILE__, __LINE__, __func__, "cannot start a process: %s", strerror(errno));
        break;
      }
      if (child == 0)
        run_child(p, j);
      int s = 0;
      while (pid[s])
        ++s;
      pid[s] = child;
      job[s] = j;
      running++;
    }
    if (running == 0)
      break;
    int ws = 0;
    pid_t w = waitpid(-1, &ws, 0);
    if (w < 0 && errno == EINTR)
      continue; /* a signal: look at the stop flag again */
    if (w < 0) {
      if (rc == 0)
        rc = r2i2_error_set(R2I2_INTERNAL, __FILE__, __LINE__, __func__, "waiting for the processes: %s",
                            strerror(errno));
      break; /* no child left to wait for */
    }
    for (int s = 0; s < jobs; ++s)
      if (pid[s] == w) {
        pid[s] = 0;
        running--;
        if (rc == 0 && p->done) {
          int d = p->done(p->ctx, job[s], r2i2_pool_exit_status(ws));
          if (d < 0)
            rc = r2i2_error_trace(d, __FILE__, __LINE__, __func__);
        }
      }
  }
  free(pid);
  free(job);
  return rc;
}
