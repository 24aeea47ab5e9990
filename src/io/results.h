/* r2i2 — the results folder of a case, written so that a failed or interrupted run
 * never destroys the previous successful one.
 *
 * open() creates CASE/results.partial/ and every file is written there; commit()
 * renames results/ to results.previous/, results.partial/ to results/, then removes
 * results.previous/. abandon() leaves results/ untouched and renames the partial
 * folder to results.failed/ (keeping what the failed run wrote, marked incomplete). */
#ifndef R2I2_IO_RESULTS_H
#define R2I2_IO_RESULTS_H

#include <stddef.h>

typedef struct r2i2_results r2i2_results;

int r2i2_results_open(const char *case_dir, r2i2_results **res);
/* The same for CASE/NAME/ (NAME.partial/, NAME.failed/, ...): `r2i2 mesh` writes its
 * preview to CASE/mesh/ so that it never replaces a run's results/. */
int r2i2_results_open_named(const char *case_dir, const char *name, r2i2_results **res);
/* Full path of a file inside the partial folder; returns buf. */
const char *r2i2_results_path(const r2i2_results *res, const char *name, char *buf, size_t n);
/* The folder the results will finally be in (CASE/results). */
const char *r2i2_results_final_dir(const r2i2_results *res);
/* commit() and abandon() release *res and set it to NULL, whether or not they succeed. */
int r2i2_results_commit(r2i2_results **res);
/* reason is written to INCOMPLETE in the kept folder. */
int r2i2_results_abandon(r2i2_results **res, const char *reason);

#endif
