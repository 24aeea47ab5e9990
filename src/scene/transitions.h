/* r2i2 — a run's transitions (docs/scene.md, "Transition times"): every formation and
 * release of a seal, from the command that started it (heaters on under vacuum, heaters
 * on while inflated) through the seal event (set, released) to the end of the membrane
 * stage in which the new shape came to rest. Built once the physics have written, from
 * what they recorded (the seal's seal.formations.* and seal.releases.*, each stage's start
 * and end, the membrane's stages.NAME.membrane.*, electrothermal.csv and seal.csv): no
 * second bookkeeping of the events. */
#ifndef R2I2_SCENE_TRANSITIONS_H
#define R2I2_SCENE_TRANSITIONS_H

#include "scene/scene.h"

/* `transitions.NAME.*` in the summary (NAME formation_K or release_K, K from 1 in time
 * order), and results/timeline.png when the case's outputs include transition_times. */
int r2i2_transitions_write(r2i2_scene *s);

#endif
