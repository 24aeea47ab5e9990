/* r2i2 — a scene: one case being run. Owns the mesh, the results folder, the field
 * store and the physics instances (case -> scene -> physics -> workspaces), and drives
 * the stage schedule. */
#ifndef R2I2_SCENE_SCENE_H
#define R2I2_SCENE_SCENE_H

#include "case/case.h"
#include "core/log.h"
#include "io/fields.h"
#include "io/summary.h"
#include "mesh/mesh.h"
#include "scene/plan.h"
#include "scene/store.h"

#include <signal.h>

typedef struct {
  int progress;           /* live progress line on stderr (when it is a terminal) */
  int mesh_only;          /* `r2i2 mesh`: mesh, preview, no stages */
  /* Set (by the caller's signal handler) to ask the run to stop cleanly; may be NULL. */
  volatile sig_atomic_t *stop;
  /* Folder that gets results/ (NULL: the case directory); sweeps give each point its own. */
  const char *results_parent;
  /* Run every built physics in every stage (r2i2_plan_force_all): the baseline that
   * measures what the planner saves. */
  int all_physics;
  /* 1: continue from the checkpoint in results.failed/ (`r2i2 run CASE --restart`). */
  int restart;
  /* Folder of meshes reused by runs of the same layout and mesh options (scene/meshcache.h;
   * NULL: mesh every run). Sweeps and studies give their points one. */
  const char *mesh_cache;
} r2i2_run_opts;

/* What a run did, for the caller's report. */
typedef struct {
  char results_dir[1100];
  int stages_total;
  int stages_simulated;   /* stages all of whose physics are built and ran */
  int nodes, triangles;
  double min_angle;
} r2i2_run_report;

/* Run the case; results land in CASE/results (see io/results.h for the guarantee). */
int r2i2_scene_run(const r2i2_case *c, r2i2_log *log, const r2i2_run_opts *o, r2i2_run_report *rep);

/* For physics modules. */
const r2i2_case *r2i2_scene_case(const r2i2_scene *s);
const r2i2_mesh *r2i2_scene_mesh(const r2i2_scene *s);
/* The case's layout meshed with other options (the quasi-static solver's coarse levels),
 * the way the case mesh is (a child process where the run can be stopped, the Delaunay
 * fallback); quiet: its mesh line is not logged. The caller destroys *out. */
int r2i2_scene_mesh_layout(r2i2_scene *s, const r2i2_mesh_opts *mo, r2i2_mesh **out);
r2i2_store *r2i2_scene_store(r2i2_scene *s);
r2i2_log *r2i2_scene_log(r2i2_scene *s);
r2i2_fields *r2i2_scene_fields(r2i2_scene *s);
r2i2_summary *r2i2_scene_summary(r2i2_scene *s);
/* The stage being run and its start time (s, on the case's clock). */
int r2i2_scene_stage(const r2i2_scene *s);
double r2i2_scene_stage_start(const r2i2_scene *s);
/* 1 if the plan runs physics id in stage (so a physics can leave an event to the one
 * that owns it: `until: set` belongs to the seal when it runs). */
int r2i2_scene_runs(const r2i2_scene *s, int stage, int id);
/* 1 when a physics other than self runs in the stage: a physics asks whether it is coupled,
 * never which other physics runs (what crosses between them is the store's fields). */
int r2i2_scene_coupled(const r2i2_scene *s, int stage, int self);
/* The physics whose event ended the stage being run (its id; -1 while the stage runs
 * or when it ran for its duration): valid in the stage_end calls. */
int r2i2_scene_event_physics(const r2i2_scene *s);
/* Path of a file in the results being written (CSV, PNG). */
const char *r2i2_scene_path(const r2i2_scene *s, const char *name, char *buf, size_t n);
/* Make t the current field output time (a new step in fields.h5 unless t is already
 * the current one), so that several physics writing at one time share a step. */
int r2i2_scene_output_time(r2i2_scene *s, double t);

/* For physics with long inner loops (explicit steps): call between steps. Returns 0 to
 * go on, or a negative code to stop with (R2I2_INTERRUPT after a signal, R2I2_LIMIT past
 * limits.max_wall_time), after writing a checkpoint from which the physics can resume
 * this step when the stage runs it alone; also writes the periodic checkpoints
 * (solver.checkpoint_steps, solver.checkpoint_interval). */
int r2i2_scene_poll(r2i2_scene *s);
/* A physics' measure of its progress for the live line (progress.h), at case time t
 * (NAN: no time to report); name and unit are static strings. */
void r2i2_scene_progress_quantity(r2i2_scene *s, double t, const char *name, double value, const char *unit);
/* 1 while r2i2_scene_poll() writes a checkpoint from inside the current step loop. */
int r2i2_scene_in_poll(const r2i2_scene *s);
/* Wall time used by the run so far, s, including the runs a restart continues. */
double r2i2_scene_wall_used(const r2i2_scene *s);
/* In a restarted run, the path of a file the failed run wrote (its results.failed/), so
 * a physics can carry on a file it streams (CSV); "" otherwise. */
const char *r2i2_scene_restart_path(const r2i2_scene *s, const char *name, char *buf, size_t n);

/* Versions of r2i2 and of every library it links, one per line. */
void r2i2_versions_write(FILE *out);

#endif
