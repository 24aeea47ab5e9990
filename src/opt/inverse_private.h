/* Private to src/opt: the parts of `r2i2 inverse` (opt/inverse.h), one file a job:
 *   inverse_spec.c  the inverse section read into an inv_spec; designs as --set overrides
 *   inverse_eval.c  evaluations: a case run per design through the process pool, the
 *                   slots that bound the runs, the claims that share a design between
 *                   targets, the evaluation cache files
 *   inverse.c       the search: one basin-hopping process per target, or the joint search
 *   inverse_out.c   the targets' result files, designs.csv, history, pattern.svg, designs/ */
#ifndef R2I2_OPT_INVERSE_PRIVATE_H
#define R2I2_OPT_INVERSE_PRIVATE_H

#include <stdio.h>

#include "case/case.h"
#include "io/tree.h"
#include "opt/basinhop.h"
#include "opt/inverse.h"

enum { INV_MAX_VARS = 4 * R2I2_OPT_MAX_VARS, INV_MAX_TARGETS = 16, INV_MAX_SETS = 128 };

typedef struct {
  char name[64];
  char key[256];
  int tied;                 /* index (into vars) of the free variable it equals; -1: free */
  double scale, offset;     /* tied: x = scale * x_tied + offset (SI) */
  double lower, upper, start, resolution; /* free: SI */
  int shared;               /* free: one value for every target's design (a joint search) */
  char unit[32];            /* how the value is written into the case ("mm", "" bare) */
  double unit_scale, unit_offset;
  r2i2_dim dim;
} inv_var;

typedef struct {
  char name[64];
  double angle;             /* deg (objective angle) */
  int cylinder;             /* objective surface: 1 analytic cylinder, 0 a run's fields.h5 */
  double radius, axis_x;    /* cylinder: signed radius, axis position (m) */
  char fields[1024];        /* fields.h5 path (relative paths: to the case folder) */
  int own_start;            /* 1: start below, else the variables' start */
  double start[R2I2_OPT_MAX_VARS]; /* per free variable, SI */
} inv_target;

enum { INV_OBJ_ANGLE, INV_OBJ_SURFACE };

typedef struct {
  int nvars;
  inv_var vars[INV_MAX_VARS];
  int nfree;
  int free_var[R2I2_OPT_MAX_VARS]; /* vars index of free variable k */
  int nshared;              /* free variables with shared: true; > 0 makes the search joint */
  int ntargets;
  inv_target targets[INV_MAX_TARGETS];
  char measure[160];
  int objective;            /* INV_OBJ_ANGLE, INV_OBJ_SURFACE */
  int align;                /* surface: 1 best rotation before comparing */
  int grid[2];              /* surface: sample grid over the outline's bounding box */
  int npts;                 /* surface: sample points inside the outline */
  double *pts;              /* 2 npts, m */
  double *target_normals;   /* 3 npts, of target 0 */
  double tolerance;         /* deg */
  int jobs;
  r2i2_opt_settings opt;
} inv_spec;

typedef struct {
  char case_dir[1024];
  char out[1200];           /* CASE/inverse.partial */
  char final_dir[1200];     /* CASE/inverse */
  const r2i2_inverse_opts *o;
  const inv_spec *spec;
} inv_ctx;

typedef struct {
  int n;
  const char *sets[INV_MAX_SETS + INV_MAX_VARS];
  char text[INV_MAX_VARS][400];
} inv_sets;

typedef struct {
  int evaluations, hits, accepted;
  char stop[16];
  double f, angle;
  double x[R2I2_OPT_MAX_VARS];
  int nrec;
  double *call, *resp;      /* per record: index and angle */
} inv_outcome;

/* One evaluation of a target's search (the basin-hopping objective's context). */
typedef struct {
  const inv_ctx *ic;
  const char *label;        /* target name or "start" */
  int count;
  r2i2_opt_cache *cache;    /* the target's cache, to wait for another target's run */
} inv_eval_ctx;

/* A batch of designs run side by side, at most the inverse's jobs at once: design j
 * (when run is NULL or run[j]) in the folder dirs[j]; its measured response in
 * response[j] and, with a cache, stored under key[j]. what: a name for the log lines
 * ("start simplex vertex"), NULL for none. */
typedef struct {
  int n;
  const double (*x)[R2I2_OPT_MAX_VARS];
  const long (*key)[R2I2_OPT_MAX_VARS];
  const int *run;
  char (*dirs)[1400];
  double *response;
  r2i2_opt_cache *cache;
  r2i2_log *log;
  const char *what;
} inv_batch;

/* inverse_spec.c */
int r2i2_inverse_read_spec(r2i2_tree *tree, inv_spec *sp);
void r2i2_inverse_design_sets(const inv_ctx *ic, const double *xf, inv_sets *out);
void r2i2_inverse_space(const inv_spec *sp, r2i2_opt_space *s);
void r2i2_inverse_design_key(const inv_spec *sp, const double *xf, long *key);
int r2i2_inverse_sample_points(const r2i2_case *c, inv_spec *sp);
int r2i2_inverse_target_normals(const inv_ctx *ic, inv_spec *sp);

/* inverse_eval.c */
int r2i2_inverse_mkdir(const char *path);
void r2i2_inverse_rm_tree(const char *path);
int r2i2_inverse_jobs(const inv_ctx *ic);
int r2i2_inverse_run_designs(const inv_ctx *ic, const inv_batch *b);
int r2i2_inverse_eval_case(void *p, int n, const double *xf, double *response);
int r2i2_inverse_merge_cache(const inv_ctx *ic, int nfree);
int r2i2_inverse_evaluate_start(const inv_ctx *ic, r2i2_log *log);
void r2i2_inverse_remove_claims(const inv_ctx *ic);

/* inverse_out.c */
int r2i2_inverse_write_target(const inv_ctx *ic, int t, const r2i2_opt_result *res);
int r2i2_inverse_read_target(const inv_ctx *ic, int t, inv_outcome *oc, FILE *history);
int r2i2_inverse_write_outputs(const inv_ctx *ic, inv_outcome *oc, double wall);
void r2i2_inverse_history_header(const inv_spec *sp, FILE *hist);

#endif
