/* r2i2 — progress on stderr: one live line per stage (stage, simulated time, wall time,
 * steps, the physics' residual or hottest temperature, an estimate of the wall time left) when stderr is a terminal, redrawn a few
 * times a second from inside the physics' step loops and cleared before any log line;
 * one line per stage otherwise (nothing live, no control characters). */
#ifndef R2I2_SCENE_PROGRESS_H
#define R2I2_SCENE_PROGRESS_H

#include "core/log.h"

typedef struct {
  int live;               /* stderr is a terminal and progress is on */
  int quiet;
  char stage[64];
  int index, count;       /* stage index and number of stages */
  double duration;        /* simulated length of the stage, s (the most it lasts with until) */
  double t;               /* simulated time within the stage, last reported; -1 none yet */
  long steps;             /* steps the physics reported in this stage */
  const char *qname;      /* a quantity the physics reports (NULL: none), e.g. "residual", */
  const char *qunit;      /* its unit text (static strings), */
  double qvalue;          /* and its last value */
  double wall_start;      /* s */
  double last_print;      /* s */
  r2i2_log *log;          /* told when the line is on screen, so log lines clear it */
} r2i2_progress;

double r2i2_wall_time(void);
void r2i2_progress_init(r2i2_progress *p, int enabled, int quiet);
/* Log lines written while the live line is shown clear it first (NULL: none). */
void r2i2_progress_set_log(r2i2_progress *p, r2i2_log *log);
void r2i2_progress_begin(r2i2_progress *p, int index, int count, const char *stage, double duration);
/* Simulated time t within the stage; rate-limited to a few updates per second. */
void r2i2_progress_update(r2i2_progress *p, double t);
/* One step of a physics' own loop (simulated time unknown here); rate-limited. */
void r2i2_progress_step(r2i2_progress *p);
/* The physics' own measure of how far it is (the membrane's residual, the hottest
 * temperature), shown in the line as "name value unit"; name and unit are static strings. */
void r2i2_progress_quantity(r2i2_progress *p, const char *name, double value, const char *unit);
/* t: simulated length of the stage, or negative when nothing was simulated. */
void r2i2_progress_end(r2i2_progress *p, double t, const char *status);

/* Meshing, from the parent's poll loop: "r2i2: meshing (about N triangles)  wall 3.2 s",
 * live on a terminal only, rate-limited; _end clears it. */
void r2i2_progress_meshing(r2i2_progress *p, double wall, double estimate);
void r2i2_progress_meshing_end(r2i2_progress *p);

/* The line as it would be drawn at wall time `wall` into the stage (for tests). */
const char *r2i2_progress_text(const r2i2_progress *p, double wall, char *buf, size_t n);

#endif
