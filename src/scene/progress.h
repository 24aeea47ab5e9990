/* r2i2 — progress on stderr: a live line (stage, simulated time, wall time, estimate)
 * when stderr is a terminal, one line per stage otherwise. */
#ifndef R2I2_SCENE_PROGRESS_H
#define R2I2_SCENE_PROGRESS_H

typedef struct {
  int live;               /* stderr is a terminal and progress is on */
  int quiet;
  char stage[64];
  double duration;        /* simulated length of the stage, s */
  double wall_start;      /* s */
  double last_print;      /* s */
} r2i2_progress;

double r2i2_wall_time(void);
void r2i2_progress_init(r2i2_progress *p, int enabled, int quiet);
void r2i2_progress_begin(r2i2_progress *p, int index, int count, const char *stage, double duration);
/* Simulated time t within the stage; rate-limited to a few updates per second. */
void r2i2_progress_update(r2i2_progress *p, double t);
/* t: simulated length of the stage, or negative when nothing was simulated. */
void r2i2_progress_end(r2i2_progress *p, double t, const char *status);

#endif
