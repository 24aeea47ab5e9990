/* r2i2 — the cool-down study: heat-up, cool-down and total transition time against the
 * power of the case's heater, as a sweep over the first heating stage's drive. */
#ifndef R2I2_STUDY_COOLDOWN_H
#define R2I2_STUDY_COOLDOWN_H

#include "core/log.h"
#include "study/sweep.h"

/* powers: "1,3,5,7 W" (a value without a unit takes the unit of the last one). Writes
 * CASE/sweep/cooldown.csv and cooldown.png and prints the table. */
int r2i2_study_cooldown(const char *case_dir, const char *powers, const r2i2_sweep_opts *o, r2i2_log *log,
                        r2i2_sweep_report *rep);

#endif
