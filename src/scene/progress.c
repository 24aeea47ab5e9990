#include "scene/progress.h"

#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

double r2i2_wall_time(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void r2i2_progress_init(r2i2_progress *p, int enabled, int quiet)
{
  memset(p, 0, sizeof *p);
  p->live = enabled && !quiet && isatty(STDERR_FILENO);
  p->quiet = quiet;
}

void r2i2_progress_begin(r2i2_progress *p, int index, int count, const char *stage, double duration)
{
  snprintf(p->stage, sizeof p->stage, "%s", stage);
  p->duration = duration;
  p->wall_start = r2i2_wall_time();
  p->last_print = 0;
  if (p->live)
    fprintf(stderr, "r2i2: stage %d/%d '%s' ...", index + 1, count, stage);
}

void r2i2_progress_update(r2i2_progress *p, double t)
{
  if (!p->live)
    return;
  double now = r2i2_wall_time();
  if (now - p->last_print < 0.25)
    return;
  p->last_print = now;
  double wall = now - p->wall_start;
  double frac = p->duration > 0 ? t / p->duration : 0;
  if (frac > 0.01)
    fprintf(stderr, "\r\033[Kr2i2: stage '%s'  t = %.3g / %.3g s  wall %.1f s  remaining ~%.0f s", p->stage, t,
            p->duration, wall, wall * (1 - frac) / frac);
  else
    fprintf(stderr, "\r\033[Kr2i2: stage '%s'  t = %.3g / %.3g s  wall %.1f s", p->stage, t, p->duration, wall);
}

void r2i2_progress_end(r2i2_progress *p, double t, const char *status)
{
  double wall = r2i2_wall_time() - p->wall_start;
  if (p->live)
    fprintf(stderr, "\r\033[K");
  if (p->quiet)
    return;
  if (t >= 0)
    fprintf(stderr, "r2i2: stage '%s': %s (simulated %.6g s, wall %.2f s)\n", p->stage, status, t, wall);
  else
    fprintf(stderr, "r2i2: stage '%s': %s\n", p->stage, status);
}
