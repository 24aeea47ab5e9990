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
  p->t = -1;
}

void r2i2_progress_set_log(r2i2_progress *p, r2i2_log *log)
{
  p->log = log;
}

void r2i2_progress_begin(r2i2_progress *p, int index, int count, const char *stage, double duration)
{
  snprintf(p->stage, sizeof p->stage, "%s", stage);
  p->index = index;
  p->count = count;
  p->duration = duration;
  p->t = -1;
  p->steps = 0;
  p->qname = NULL;
  p->wall_start = r2i2_wall_time();
  p->last_print = 0;
}

/* Wall seconds as "12.3 s", "4 min 05 s" or "2 h 03 min". */
static void wall_text(double s, char *buf, size_t n)
{
  if (s < 60)
    snprintf(buf, n, "%.1f s", s);
  else if (s < 3600)
    snprintf(buf, n, "%d min %02d s", (int)(s / 60), (int)s % 60);
  else
    snprintf(buf, n, "%d h %02d min", (int)(s / 3600), (int)(s / 60) % 60);
}

const char *r2i2_progress_text(const r2i2_progress *p, double wall, char *buf, size_t n)
{
  char w[32], left[48] = "";
  wall_text(wall, w, sizeof w);
  size_t len = (size_t)snprintf(buf, n, "r2i2: stage %d/%d '%s'", p->index + 1, p->count, p->stage);
  if (p->t >= 0 && len < n)
    len += (size_t)snprintf(buf + len, n - len, "  t %.4g / %.4g s", p->t, p->duration);
  if (len < n)
    len += (size_t)snprintf(buf + len, n - len, "  wall %s", w);
  if (p->steps > 0 && len < n)
    len += (size_t)snprintf(buf + len, n - len, "  %ld step%s", p->steps, p->steps == 1 ? "" : "s");
  if (p->qname && len < n)
    len += (size_t)snprintf(buf + len, n - len, "  %s %.4g%s", p->qname, p->qvalue, p->qunit ? p->qunit : "");
  /* the rate so far, once a twentieth of the stage and 2 s of wall are behind: an estimate
   * of the wall time to the stage's end (its end at the latest, with until) */
  double frac = p->duration > 0 && p->t >= 0 ? p->t / p->duration : 0;
  if (frac >= 0.05 && frac < 1 && wall >= 2) {
    char rest[32];
    wall_text(wall * (1 - frac) / frac, rest, sizeof rest);
    snprintf(left, sizeof left, "  ~%s left", rest);
  }
  if (len < n)
    snprintf(buf + len, n - len, "%s", left);
  return buf;
}

static void draw(r2i2_progress *p, double now)
{
  char line[256];
  r2i2_progress_text(p, now - p->wall_start, line, sizeof line);
  fprintf(stderr, "\r\033[K%s", line);
  fflush(stderr);
  r2i2_log_live_line(p->log, 1);
}

void r2i2_progress_quantity(r2i2_progress *p, const char *name, double value, const char *unit)
{
  p->qname = name;
  p->qvalue = value;
  p->qunit = unit;
}

void r2i2_progress_update(r2i2_progress *p, double t)
{
  p->t = t;
  if (!p->live)
    return;
  double now = r2i2_wall_time();
  if (now - p->last_print < 0.25)
    return;
  p->last_print = now;
  draw(p, now);
}

void r2i2_progress_step(r2i2_progress *p)
{
  ++p->steps;
  if (!p->live || (p->steps & 63) != 1)
    return; /* the clock is read every 64 steps, not on every one */
  double now = r2i2_wall_time();
  if (now - p->last_print < 0.25)
    return;
  p->last_print = now;
  draw(p, now);
}

void r2i2_progress_end(r2i2_progress *p, double t, const char *status)
{
  double wall = r2i2_wall_time() - p->wall_start;
  if (p->live) {
    fprintf(stderr, "\r\033[K");
    r2i2_log_live_line(p->log, 0);
  }
  if (p->quiet)
    return;
  char w[32];
  if (wall < 60)
    snprintf(w, sizeof w, "%.2f s", wall);
  else
    wall_text(wall, w, sizeof w);
  if (t >= 0)
    fprintf(stderr, "r2i2: stage '%s': %s (simulated %.6g s, wall %s)\n", p->stage, status, t, w);
  else
    fprintf(stderr, "r2i2: stage '%s': %s\n", p->stage, status);
}

void r2i2_progress_meshing(r2i2_progress *p, double wall, double estimate)
{
  if (!p->live || wall < 1) /* a mesh made in under a second needs no line */
    return;
  double now = r2i2_wall_time();
  if (now - p->last_print < 0.25)
    return;
  p->last_print = now;
  char w[32];
  wall_text(wall, w, sizeof w);
  fprintf(stderr, "\r\033[Kr2i2: meshing (about %.3g triangles)  wall %s", estimate, w);
  fflush(stderr);
  r2i2_log_live_line(p->log, 1);
}

void r2i2_progress_meshing_end(r2i2_progress *p)
{
  if (p->live && p->last_print > 0) {
    fprintf(stderr, "\r\033[K");
    r2i2_log_live_line(p->log, 0);
  }
}
