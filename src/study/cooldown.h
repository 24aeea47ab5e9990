/* r2i2 — the cool-down study: per drive value (power, voltage or current) of the case's
 * heater, the heat-up time, the steady peak temperature and seal width, and the time to
 * cool to a temperature (the cooling stage's until_temperature, else the seal's set
 * temperature); two sweeps over the first heating stage's drive (cooldown.c). */
#ifndef R2I2_STUDY_COOLDOWN_H
#define R2I2_STUDY_COOLDOWN_H

#include "core/log.h"
#include "study/sweep.h"

/* powers: "1,3,5,7 W", "0.4,0.6 V" or "2,3 A" (a value without a unit takes the unit of
 * the last one). Writes CASE/study-cooldown/cooldown.csv and cooldown.png and prints the table;
 * R2I2_NUMERIC after writing them when any point failed (each marked with its reason). */
int r2i2_study_cooldown(const char *case_dir, const char *powers, const r2i2_sweep_opts *o, r2i2_log *log,
                        r2i2_sweep_report *rep);

#endif
