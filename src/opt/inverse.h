/* r2i2 — `r2i2 inverse CASE_DIR`: inverse design of heater geometry by basin-hopping.
 *
 * The case's `inverse:` section names design variables (tree keys of the case with
 * bounds, or tied to another variable by an equality x = scale * y + offset), targets
 * (bend angles, each realised by its own copy of the design) and the optimiser settings;
 * docs/inverse.md documents every key. Each target is minimised on its own (the
 * objective sum_s (theta_s - theta_s*)^2 separates into one term per design), several
 * targets at once in separate processes; each evaluation is a run of the case with the
 * design applied as --set overrides, in its own process. Output in CASE/inverse/
 * (written in CASE/inverse.partial/ and renamed at the end): designs.csv, history.csv
 * and .png, pattern.svg (the designs united, for the laser cutter), designs/NAME/ (a
 * runnable case per target) and cache/evaluations.csv (reused by a rerun). */
#ifndef R2I2_OPT_INVERSE_H
#define R2I2_OPT_INVERSE_H

#include <signal.h>

#include "core/log.h"
#include "geom/geom.h"

typedef struct {
  int nsets;                    /* overrides applied to every evaluation */
  const char *const *sets;
  int jobs;                     /* processes at once (0: the case's optimizer.jobs) */
  volatile sig_atomic_t *stop;  /* caller's stop flag, may be NULL */
} r2i2_inverse_opts;

int r2i2_inverse_run(const char *case_dir, const r2i2_inverse_opts *o, r2i2_log *log);

/* The laser-cutter SVG of a region: every ring a closed path, hairline red stroke
 * (0.01 mm), no fill, width/height in mm and a viewBox in mm with margin m (metres);
 * SVG y points down, so y_doc = -y. id names the paths (r2i2_svg_region reads them). */
int r2i2_inverse_write_svg(const char *path, const r2i2_region *r, const char *id, double margin);

#endif
