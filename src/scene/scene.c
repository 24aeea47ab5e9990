#define _POSIX_C_SOURCE 200809L /* fork, poll, kill */
#include "scene/scene.h"

#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "io/results.h"
#include "plot/plot.h"
#include "scene/checkpoint.h"
#include "scene/meshcache.h"
#include "scene/progress.h"
#include "scene/transitions.h"

struct r2i2_scene {
  const r2i2_case *c;
  r2i2_log *log;
  r2i2_mesh *mesh;
  r2i2_results *res;
  r2i2_fields *fields;
  r2i2_summary *summary;
  r2i2_store *store;
  r2i2_plan plan;
  void *content[R2I2_PHYS_COUNT];
  int built[R2I2_PHYS_COUNT];
  double wall[R2I2_PHYS_COUNT]; /* wall time in setup and advance, s */
  int stage;                 /* the stage being run */
  double stage_start;        /* its start time, s */
  int have_step;             /* a field output time has begun */
  double step_time;          /* the current field output time */
  /* checkpoints (docs/robustness.md) */
  const r2i2_run_opts *o;
  r2i2_run_report *rep;
  r2i2_ckpt_id id;           /* the case and mesh this run is of */
  char ckpt_path[1200];      /* results.partial/checkpoint.r2i2 */
  double wall0;              /* wall clock at the start of this run */
  double wall_before;        /* wall time of the runs this one continues, s */
  double last_ckpt;          /* wall clock of the last checkpoint */
  long polls;                /* r2i2_scene_poll() calls */
  r2i2_progress *prog;       /* the live progress line of run_stages (NULL outside it) */
  int in_poll;
  double macro_t0;           /* start of the advance call in progress */
  int skip_noted;            /* said once why no stage-boundary checkpoint is written */
  int event_by;              /* the physics whose event ended the stage (-1: none) */
  char restart_dir[1100];    /* the failed run's folder a restart continues ("" if none) */
};

const r2i2_case *r2i2_scene_case(const r2i2_scene *s) { return s->c; }
const r2i2_mesh *r2i2_scene_mesh(const r2i2_scene *s) { return s->mesh; }
r2i2_store *r2i2_scene_store(r2i2_scene *s) { return s->store; }
r2i2_log *r2i2_scene_log(r2i2_scene *s) { return s->log; }
r2i2_fields *r2i2_scene_fields(r2i2_scene *s) { return s->fields; }
r2i2_summary *r2i2_scene_summary(r2i2_scene *s) { return s->summary; }
int r2i2_scene_stage(const r2i2_scene *s) { return s->stage; }
double r2i2_scene_stage_start(const r2i2_scene *s) { return s->stage_start; }

int r2i2_scene_in_poll(const r2i2_scene *s) { return s->in_poll; }

int r2i2_scene_event_physics(const r2i2_scene *s) { return s->event_by; }

int r2i2_scene_runs(const r2i2_scene *s, int stage, int id)
{
  return stage >= 0 && stage < s->plan.nstages && id >= 0 && id < R2I2_PHYS_COUNT && s->plan.stages[stage].run[id];
}

int r2i2_scene_coupled(const r2i2_scene *s, int stage, int self)
{
  for (int k = 0; k < R2I2_PHYS_COUNT; ++k)
    if (k != self && r2i2_scene_runs(s, stage, k))
      return 1;
  return 0;
}

const char *r2i2_scene_path(const r2i2_scene *s, const char *name, char *buf, size_t n)
{
  return r2i2_results_path(s->res, name, buf, n);
}

int r2i2_scene_output_time(r2i2_scene *s, double t)
{
  if (s->prog) /* output times come from inside the physics' step loops: live progress */
    r2i2_progress_update(s->prog, t - s->stage_start);
  if (s->have_step && s->step_time == t)
    return 0;
  R2I2_CALL(r2i2_fields_begin_step(s->fields, t));
  s->have_step = 1;
  s->step_time = t;
  return 0;
}

/* Mesh preview classes. */
enum { CLS_FREE, CLS_PERIMETER, CLS_SEAL, CLS_TOP, CLS_BOTTOM, CLS_BOTH, CLS_COUNT };

static int tri_class(unsigned r)
{
  int top = (r & R2I2_REGION_HEATER_TOP) != 0, bot = (r & R2I2_REGION_HEATER_BOTTOM) != 0;
  if (top && bot)
    return CLS_BOTH;
  if (top)
    return CLS_TOP;
  if (bot)
    return CLS_BOTTOM;
  if (r & R2I2_REGION_SEAL)
    return CLS_SEAL;
  if (r & R2I2_REGION_PERIMETER)
    return CLS_PERIMETER;
  return CLS_FREE;
}

static int write_mesh_outputs(r2i2_scene *s)
{
  const r2i2_mesh *m = s->mesh;
  char path[1200], title[300];
  int *cls = malloc((size_t)m->ntri * sizeof *cls);
  int *ids = malloc((size_t)m->ntri * sizeof *ids);
  int rc = 0;
  R2I2_CHECK_GOTO(rc, done, cls && ids, R2I2_MEMORY, "cannot allocate %d cell tags", m->ntri);
  for (int t = 0; t < m->ntri; ++t)
    cls[t] = tri_class(m->region[t]);
  static const char *const names[CLS_COUNT] = {"free", "perimeter seal", "pre-patterned seal", "heater (top)",
                                               "heater (bottom)", "heaters top+bottom"};
  snprintf(title, sizeof title, "%s: %d nodes, %d triangles, min angle %.1f deg", s->c->name, m->nnodes, m->ntri,
           m->min_angle);
  R2I2_CALL_GOTO(rc, done, r2i2_plot_mesh(r2i2_results_path(s->res, "mesh.png", path, sizeof path), title,
                                          m->nnodes, m->xy, m->ntri, m->tri, cls, CLS_COUNT, names, m->nedges,
                                          m->edges, m->ntri < 40000,
                                          s->c->layout.has_inlet ? (double[2]){s->c->layout.inlet.x, s->c->layout.inlet.y}
                                                                 : NULL,
                                          "inlet"));
  char h5[1200], xdmf[1200];
  R2I2_CALL_GOTO(rc, done, r2i2_fields_create(r2i2_results_path(s->res, "fields.h5", h5, sizeof h5),
                                              r2i2_results_path(s->res, "fields.xdmf", xdmf, sizeof xdmf), 2,
                                              m->nnodes, m->xy, m->ntri, m->tri, &s->fields));
  R2I2_CALL_GOTO(rc, done, r2i2_scene_output_time(s, 0.0));
  for (int t = 0; t < m->ntri; ++t)
    ids[t] = (int)m->region[t];
  R2I2_CALL_GOTO(rc, done, r2i2_fields_cell_int(s->fields, "region", ids));
  R2I2_CALL_GOTO(rc, done, r2i2_fields_cell_int(s->fields, "heater_top", m->heater_top));
  R2I2_CALL_GOTO(rc, done, r2i2_fields_cell_int(s->fields, "heater_bottom", m->heater_bottom));
  R2I2_CALL_GOTO(rc, done, r2i2_fields_cell_int(s->fields, "seal", m->seal));

  r2i2_summary *sm = s->summary;
  R2I2_CALL_GOTO(rc, done, r2i2_summary_int(sm, "mesh.nodes", m->nnodes));
  R2I2_CALL_GOTO(rc, done, r2i2_summary_int(sm, "mesh.triangles", m->ntri));
  R2I2_CALL_GOTO(rc, done, r2i2_summary_number(sm, "mesh.min_angle", m->min_angle, "deg"));
  R2I2_CALL_GOTO(rc, done, r2i2_summary_number(sm, "mesh.edge_min", m->h_min, "m"));
  R2I2_CALL_GOTO(rc, done, r2i2_summary_number(sm, "mesh.edge_max", m->h_max, "m"));
  R2I2_CALL_GOTO(rc, done, r2i2_summary_number(sm, "mesh.area.total", r2i2_mesh_area(m, 0), "m^2"));
  R2I2_CALL_GOTO(rc, done, r2i2_summary_number(sm, "mesh.area.perimeter", r2i2_mesh_area(m, R2I2_REGION_PERIMETER), "m^2"));
  R2I2_CALL_GOTO(rc, done, r2i2_summary_number(sm, "mesh.area.heater_top", r2i2_mesh_area(m, R2I2_REGION_HEATER_TOP), "m^2"));
  R2I2_CALL_GOTO(rc, done, r2i2_summary_number(sm, "mesh.area.heater_bottom", r2i2_mesh_area(m, R2I2_REGION_HEATER_BOTTOM), "m^2"));
  R2I2_CALL_GOTO(rc, done, r2i2_summary_number(sm, "mesh.area.seal", r2i2_mesh_area(m, R2I2_REGION_SEAL), "m^2"));
done:
  free(cls);
  free(ids);
  return rc;
}

static int write_case_outputs(r2i2_scene *s)
{
  char path[1200];
  FILE *f = fopen(r2i2_results_path(s->res, "resolved.yaml", path, sizeof path), "w");
  R2I2_CHECK(f, R2I2_IO, "cannot write %s", path);
  int rc = r2i2_case_write_resolved(s->c, f);
  if (fclose(f) != 0 && rc == 0)
    rc = r2i2_error_set(R2I2_IO, __FILE__, __LINE__, __func__, "cannot write %s", path);
  R2I2_CALL(rc);
  /* run.log: versions, the resolved case and the plan */
  r2i2_log_file_only(s->log, "----- versions -----\n");
  FILE *tmp = tmpfile();
  if (tmp) {
    r2i2_versions_write(tmp);
    rewind(tmp);
    char line[512];
    while (fgets(line, sizeof line, tmp))
      r2i2_log_file_only(s->log, "%s", line);
    fclose(tmp);
  }
  r2i2_log_file_only(s->log, "----- resolved parameters (SI) -----\n");
  f = fopen(path, "r");
  if (f) {
    char line[1024];
    while (fgets(line, sizeof line, f))
      r2i2_log_file_only(s->log, "%s", line);
    fclose(f);
  }
  return 0;
}

static int record_plan(r2i2_scene *s)
{
  const r2i2_physics_entry *table = r2i2_physics_table();
  FILE *tmp = tmpfile();
  if (tmp) {
    r2i2_plan_print(s->c, &s->plan, tmp);
    rewind(tmp);
    char line[1024];
    r2i2_log_file_only(s->log, "----- plan -----\n");
    while (fgets(line, sizeof line, tmp))
      r2i2_log_file_only(s->log, "%s", line);
    fclose(tmp);
  }
  for (int st = 0; st < s->plan.nstages; ++st) {
    char key[256];
    for (int k = 0; k < R2I2_PHYS_COUNT; ++k) {
      snprintf(key, sizeof key, "stages.%s.physics.%s.run", s->c->stages[st].name, table[k].name);
      R2I2_CALL(r2i2_summary_bool(s->summary, key, s->plan.stages[st].run[k]));
      snprintf(key, sizeof key, "stages.%s.physics.%s.why", s->c->stages[st].name, table[k].name);
      R2I2_CALL(r2i2_summary_string(s->summary, key, s->plan.stages[st].why[k]));
    }
  }
  /* probes read the electrothermal temperature: with no stage running it they record
   * nothing, which the case should hear rather than find missing */
  int et = 0;
  for (int st = 0; st < s->plan.nstages; ++st)
    et |= s->plan.stages[st].run[R2I2_PHYS_ELECTROTHERMAL];
  if (s->c->nprobes > 0 && !et)
    r2i2_log_warn(s->log, "probes: %d probe%s ('%s'%s) but no stage runs the electrothermal physics (the plan above "
                          "says why), so they record no temperature and probes.csv is not written",
                  s->c->nprobes, s->c->nprobes == 1 ? "" : "s", s->c->probes[0].name, s->c->nprobes > 1 ? ", ..." : "");
  return 0;
}

/* A stop asked for by a signal (see r2i2_run_opts.stop), checked between the run's
 * phases: where says which phase was done, for the INCOMPLETE note. */
static int check_stop(const r2i2_run_opts *o, const char *where)
{
  R2I2_CHECK(!(o->stop && *o->stop), R2I2_INTERRUPT, "interrupted by a signal %s", where);
  return 0;
}

/* Build the physics a stage needs, the first time it is needed (never before). */
static int ensure_built(r2i2_scene *s, int k)
{
  const r2i2_physics_entry *e = &r2i2_physics_table()[k];
  if (s->built[k] || !e->ops)
    return 0;
  double t0 = r2i2_wall_time();
  R2I2_CALL(e->ops->setup(s, &s->content[k]));
  s->built[k] = 1;
  s->wall[k] += r2i2_wall_time() - t0;
  r2i2_log_info(s->log, "built %s (%s) in %.3f s", e->name, e->summary, r2i2_wall_time() - t0);
  return 0;
}

/* Advance every physics the stage runs from t0 to the stage's end or its event. One
 * physics advances over the whole stage in one call; coupled physics advance together
 * in macro-steps of solver.coupling_step, in coupling order (electrothermal, seal,
 * membrane), each reading the fields the previous ones published for that step. An
 * event (t_end < t1 from any physics) ends the stage at the earliest event time. */
static int check_wall_budget(r2i2_scene *s, const char *where);

static int advance_stage(r2i2_scene *s, const r2i2_run_opts *o, int st, double t0, double t_from, r2i2_progress *prog,
                         double *t_end)
{
  const r2i2_physics_entry *table = r2i2_physics_table();
  const r2i2_stage *stage = &s->c->stages[st];
  const r2i2_stage_plan *p = &s->plan.stages[st];
  int nrun = 0;
  for (int k = 0; k < R2I2_PHYS_COUNT; ++k)
    nrun += p->run[k];
  double t_final = t0 + stage->duration;
  double step = nrun > 1 ? s->c->solver.coupling_step : stage->duration;
  double tc = t_from;
  s->stage = st;
  s->stage_start = t0;
  s->event_by = -1;
  while (tc < t_final) {
    R2I2_CHECK(!(o->stop && *o->stop), R2I2_INTERRUPT, "interrupted in stage '%s' at t = %.6g s", stage->name, tc);
    char where[160];
    snprintf(where, sizeof where, "in stage '%s' at t = %.6g s", stage->name, tc);
    R2I2_CALL(check_wall_budget(s, where));
    s->macro_t0 = tc;
    double t1 = tc + step;
    if (t1 > t_final - 1e-12 * stage->duration)
      t1 = t_final;
    double t_stop = t1;
    int event = 0, by = -1;
    for (int k = 0; k < R2I2_PHYS_COUNT; ++k)
      if (p->run[k]) {
        double tk = t1, w0 = r2i2_wall_time();
        int rc = table[k].ops->advance(s, s->content[k], st, tc, t1, &tk);
        s->wall[k] += r2i2_wall_time() - w0;
        if (rc == R2I2_NUMERIC && !strstr(r2i2_error_message(), "stage '"))
          r2i2_error_prefix(rc, "%s in stage '%s' (t = %.6g to %.6g s): ", table[k].name, stage->name, tc, t1);
        R2I2_CALL(rc);
        if (rc > 0 || tk < t1) {
          if (!event || tk < t_stop)
            by = k;
          event = 1;
          t_stop = fmin(t_stop, tk);
        }
      }
    tc = t_stop;
    r2i2_progress_update(prog, tc - t0);
    if (event) { /* an event ended the stage */
      s->event_by = by;
      r2i2_log_info(s->log, "stage '%s' ends at t = %.6g s on the event of %s", stage->name, tc, table[by].name);
      break;
    }
  }
  *t_end = tc;
  return 0;
}

static int checkpoint_write(r2i2_scene *s, int mid);

/* Where the stages start: 0 at time 0, or where a checkpoint left them. */
typedef struct {
  int stage, mid;
  double t, tc;
} stage_start;



/* ---------------------------------------------------------------- meshing a signal can stop */

/* gmsh 4.8's API cannot interrupt a meshing call (General.AbortOnError only governs its
 * own errors, its logger has no callback), so when the caller can ask for a stop the
 * meshing runs in a child process that sends the mesh back through a pipe; the parent
 * checks the stop flag every 50 ms and kills the child when it is set. */
static void write_all(int fd, const void *data, size_t n)
{
  const char *p = data;
  while (n > 0) {
    ssize_t k = write(fd, p, n);
    if (k < 0 && errno == EINTR)
      continue;
    if (k <= 0)
      return;
    p += k;
    n -= (size_t)k;
  }
}

static _Noreturn void mesh_child(int fd, pid_t parent, const r2i2_case *c, const r2i2_mesh_opts *mo,
                                 r2i2_log *log)
{
  /* the child dies with its parent: a killed run leaves no gmsh computing on (the check
   * after prctl covers a parent that died before it) */
  if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent)
    _exit(1);
  signal(SIGINT, SIG_IGN); /* the parent decides; a terminal's Ctrl-C reaches the whole group */
  signal(SIGTERM, SIG_DFL);
  if (log && r2i2_log_verbosity(log) >= R2I2_LOG_DEBUG)
    dup2(STDERR_FILENO, STDOUT_FILENO); /* gmsh's chatter (-v) is a log, not a result */
  if (isatty(STDERR_FILENO))
    r2i2_log_live_line(log, 2); /* the parent may be drawing its meshing line */
  r2i2_mesh *m = NULL;
  r2i2_ckpt_out o = {0};
  int64_t rc = r2i2_mesh_generate(&c->layout, mo, log, &m);
  if (rc == 0)
    rc = r2i2_mesh_bytes_put(&o, m);
  if (rc < 0) {
    const char *msg = r2i2_error_message();
    int64_t len = (int64_t)strlen(msg);
    write_all(fd, &rc, sizeof rc);
    write_all(fd, &len, sizeof len);
    write_all(fd, msg, (size_t)len);
  } else {
    int64_t len = (int64_t)o.len;
    write_all(fd, &rc, sizeof rc);
    write_all(fd, &len, sizeof len);
    write_all(fd, o.p, o.len);
  }
  r2i2_ckpt_out_free(&o);
  r2i2_mesh_destroy(&m);
  close(fd);
  fflush(NULL);
  _exit(0);
}

/* Mesh in a child process with these options; *died is set when the child ended without
 * sending anything (gmsh aborted), so that another algorithm can be tried. */
static int mesh_in_child(r2i2_scene *s, const r2i2_run_opts *o, const r2i2_mesh_opts *mo, r2i2_log *log,
                         r2i2_mesh **out, int *died);

/* The layout meshed with mo into *out (its log lines to log), in a child process when the
 * run can be stopped (gmsh can end the process it runs in), with gmsh's Delaunay algorithm
 * once more when Frontal-Delaunay ends the child. */
static int generate_mesh(r2i2_scene *s, const r2i2_run_opts *o, const r2i2_mesh_opts *mo, r2i2_log *log,
                         r2i2_mesh **out)
{
  if (!o || !o->stop)
    return r2i2_mesh_generate(&s->c->layout, mo, log, out);
  int died = 0;
  int rc = mesh_in_child(s, o, mo, log, out, &died);
  if (!died || mo->algorithm == R2I2_MESH_DELAUNAY)
    return rc;
  /* gmsh ended the process with Frontal-Delaunay: once more with its Delaunay algorithm */
  r2i2_log_warn(s->log, "mesh: %s; trying gmsh's Delaunay algorithm", r2i2_error_message());
  r2i2_error_clear();
  r2i2_mesh_opts d = *mo;
  d.algorithm = R2I2_MESH_DELAUNAY;
  return mesh_in_child(s, o, &d, log, out, &died);
}

/* generate_mesh through the run's mesh cache, when it has one: a hit logs what the
 * mesher would have (the sizes, the quality warning) and where the mesh came from; a
 * mesh that cannot be kept there is a warning, not a failed run. */
static int cached_mesh(r2i2_scene *s, const r2i2_run_opts *o, const r2i2_mesh_opts *mo, r2i2_log *log,
                       r2i2_mesh **out)
{
  const char *dir = o ? o->mesh_cache : NULL;
  if (!dir)
    return generate_mesh(s, o, mo, log, out);
  char file[4200];
  r2i2_mesh_cache_find(dir, &s->c->layout, mo, out, file, sizeof file);
  if (*out) {
    char origin[4300];
    snprintf(origin, sizeof origin, " (from the mesh cache: %s)", file);
    r2i2_mesh_log_summary(*out, mo, origin, log);
    return 0;
  }
  R2I2_CALL(generate_mesh(s, o, mo, log, out));
  if (r2i2_mesh_cache_store(dir, &s->c->layout, mo, *out) < 0) {
    r2i2_log_warn(s->log, "mesh: not kept in the mesh cache: %s", r2i2_error_message());
    r2i2_error_clear();
  }
  return 0;
}

int r2i2_scene_mesh_layout(r2i2_scene *s, const r2i2_mesh_opts *mo, r2i2_mesh **out)
{
  *out = NULL;
  return cached_mesh(s, s->o, mo, NULL, out);
}

static int mesh_in_child(r2i2_scene *s, const r2i2_run_opts *o, const r2i2_mesh_opts *mo, r2i2_log *log,
                         r2i2_mesh **out, int *died)
{
  *died = 0;
  int fd[2];
  R2I2_CHECK(pipe(fd) == 0, R2I2_IO, "cannot open a pipe for the meshing process: %s", strerror(errno));
  fflush(NULL);
  pid_t parent = getpid();
  pid_t pid = fork();
  if (pid < 0) {
    close(fd[0]);
    close(fd[1]);
    R2I2_FAIL(R2I2_INTERNAL, "cannot start the meshing process: %s", strerror(errno));
  }
  if (pid == 0) {
    close(fd[0]);
    mesh_child(fd[1], parent, s->c, mo, log);
  }
  close(fd[1]);
  r2i2_ckpt_out buf = {0};
  int rc = 0, stopped = 0, over = 0;
  double lim = s->c->limits.max_wall_time, mesh0 = r2i2_wall_time(), next_note = 10;
  r2i2_progress prog;
  r2i2_progress_init(&prog, o->progress, r2i2_log_verbosity(s->log) < R2I2_LOG_INFO);
  r2i2_progress_set_log(&prog, s->log);
  for (;;) {
    if (*o->stop) {
      stopped = 1;
      kill(pid, SIGKILL);
      break;
    }
    double now = r2i2_wall_time();
    if (lim > 0 && s->wall_before + now - s->wall0 > lim) { /* gmsh cannot be asked to stop: kill it */
      over = 1;
      kill(pid, SIGKILL);
      break;
    }
    r2i2_progress_meshing(&prog, now - mesh0, s->c->limits.triangles_estimate);
    if (!prog.live && now - mesh0 >= next_note) { /* off a terminal: a note every 10 s, then every minute */
      r2i2_log_info(s->log, "mesh: gmsh still meshing after %.0f s (about %.3g triangles estimated)", now - mesh0,
                    s->c->limits.triangles_estimate);
      next_note = next_note < 60 ? 60 : next_note + 60;
    }
    struct pollfd pf = {fd[0], POLLIN, 0};
    int k = poll(&pf, 1, 50);
    if (k < 0 && errno == EINTR)
      continue;
    if (k <= 0)
      continue;
    char chunk[65536];
    ssize_t n = read(fd[0], chunk, sizeof chunk);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
      break;
    if ((rc = r2i2_ckpt_put(&buf, chunk, (size_t)n)) < 0)
      break;
  }
  close(fd[0]);
  if (rc < 0)
    kill(pid, SIGKILL);
  int ws = 0;
  while (waitpid(pid, &ws, 0) < 0 && errno == EINTR)
    ;
  r2i2_progress_meshing_end(&prog);
  if (rc == 0 && stopped)
    rc = r2i2_error_set(R2I2_INTERRUPT, __FILE__, __LINE__, __func__,
                        "interrupted by a signal during meshing (the meshing process was stopped)");
  if (rc == 0 && over)
    rc = r2i2_error_set(R2I2_LIMIT, __FILE__, __LINE__, __func__,
                        "meshing was stopped after %.3g s of wall time, more than limits.max_wall_time = %.6g s "
                        "(about %.3g triangles were estimated): coarsen mesh.size_min or raise the limit "
                        "(--set limits.max_wall_time=\"%.0f s\")",
                        r2i2_wall_time() - mesh0, lim, s->c->limits.triangles_estimate, ceil(2 * lim));
  if (rc == 0 && buf.len < 2 * sizeof(int64_t)) { /* gmsh ended the process: a mesher failure */
    *died = 1;
    char how[64];
    if (WIFSIGNALED(ws))
      snprintf(how, sizeof how, "was killed by signal %d (%s)", WTERMSIG(ws), strsignal(WTERMSIG(ws)));
    else
      snprintf(how, sizeof how, "exited with status %d", WIFEXITED(ws) ? WEXITSTATUS(ws) : -1);
    rc = r2i2_error_set(R2I2_LIBRARY, __FILE__, __LINE__, __func__,
                        "gmsh failed to mesh the layout with %s: the meshing process %s before it sent a "
                        "mesh (run with -v for gmsh's messages; another mesh.size_min may mesh)",
                        mo->algorithm == R2I2_MESH_DELAUNAY ? "Delaunay" : "Frontal-Delaunay", how);
  }
  if (rc == 0) {
    r2i2_ckpt_in in = {buf.p, buf.len, 0, "the meshing process"};
    int64_t crc = 0, len = 0;
    rc = r2i2_ckpt_get_i64(&in, &crc, "the meshing result");
    if (rc == 0)
      rc = r2i2_ckpt_get_i64(&in, &len, "the meshing result");
    if (rc == 0 && (len < 0 || (uint64_t)len != buf.len - in.pos))
      rc = r2i2_error_set(R2I2_INTERNAL, __FILE__, __LINE__, __func__,
                          "the meshing process ended without sending its mesh (exit status %d)",
                          WIFEXITED(ws) ? WEXITSTATUS(ws) : -1);
    else if (rc == 0 && crc < 0)
      rc = r2i2_error_set((int)crc, __FILE__, __LINE__, __func__, "%.*s", (int)len, (const char *)in.p + in.pos);
    else if (rc == 0)
      rc = r2i2_mesh_bytes_get(&in, out);
  }
  r2i2_ckpt_out_free(&buf);
  return rc;
}

/* ---------------------------------------------------------------- checkpoints */

/* The case's identity for checkpoints: its resolved text without the keys a restart may
 * change: the budgets (limits.*, solver.membrane.max_steps), solver.checkpoint_* and
 * solver.membrane.threads (the answer does not depend on the thread count). */
static int case_hash(const r2i2_case *c, uint64_t *h)
{
  FILE *f = tmpfile();
  R2I2_CHECK(f, R2I2_IO, "cannot open a temporary file to identify the case");
  int rc = r2i2_case_write_resolved(c, f);
  if (rc < 0) {
    fclose(f);
    return rc;
  }
  rewind(f);
  char line[4096];
  int in_limits = 0, first = 1;
  *h = R2I2_FNV_SEED;
  while (fgets(line, sizeof line, f)) {
    if (first) { /* "# r2i2 VERSION: ..." */
      first = 0;
      continue;
    }
    if (line[0] != ' ' && line[0] != '-')
      in_limits = !strncmp(line, "limits:", 7);
    const char *k = line + strspn(line, " -");
    if (in_limits || !strncmp(k, "checkpoint_interval:", 20) || !strncmp(k, "checkpoint_steps:", 17) ||
        !strncmp(k, "threads:", 8) || !strncmp(k, "max_steps:", 10))
      continue;
    *h = r2i2_fnv(*h, line, strlen(line));
  }
  fclose(f);
  return 0;
}

static uint64_t mesh_hash(const r2i2_mesh *m)
{
  uint64_t h = r2i2_fnv(R2I2_FNV_SEED, m->xy, 2 * (size_t)m->nnodes * sizeof(double));
  return r2i2_fnv(h, m->tri, 3 * (size_t)m->ntri * sizeof(int));
}

enum { CKPT_NAME = 64 };

/* Write CASE/results.partial/checkpoint.r2i2. mid = 0: at the start of stage s->stage
 * (about to begin); 1: inside the advance call that began at s->macro_t0, from the
 * physics that called r2i2_scene_poll(). Skipped (0 returned) when a built physics has
 * no checkpoint hooks, or mid-stage when the stage runs more than one physics. */
static int checkpoint_write(r2i2_scene *s, int mid)
{
  const r2i2_physics_entry *table = r2i2_physics_table();
  const char *missing = NULL;
  for (int k = 0; k < R2I2_PHYS_COUNT; ++k)
    if (s->built[k] && (!table[k].ops->checkpoint_write || !table[k].ops->checkpoint_read))
      missing = table[k].name;
  int nrun = 0;
  if (mid)
    for (int k = 0; k < R2I2_PHYS_COUNT; ++k)
      nrun += s->plan.stages[s->stage].run[k];
  if (missing || nrun > 1) {
    if (!s->skip_noted)
      r2i2_log_info(s->log, "checkpoint: none written %s (%s%s)", mid ? "inside this stage" : "from here on",
                    missing ? missing : "the stage couples several physics",
                    missing ? " has no checkpoint hooks yet" : "; the last stage-boundary checkpoint stands");
    s->skip_noted = 1;
    return 0;
  }
  double w0 = r2i2_wall_time();
  r2i2_ckpt_out o = {0};
  int rc = 0;
  R2I2_CALL_GOTO(rc, done, r2i2_ckpt_put_i64(&o, s->stage));
  R2I2_CALL_GOTO(rc, done, r2i2_ckpt_put_i64(&o, mid));
  R2I2_CALL_GOTO(rc, done, r2i2_ckpt_put_f64(&o, s->stage_start));
  R2I2_CALL_GOTO(rc, done, r2i2_ckpt_put_f64(&o, mid ? s->macro_t0 : s->stage_start));
  R2I2_CALL_GOTO(rc, done, r2i2_ckpt_put_i64(&o, s->rep->stages_simulated));
  R2I2_CALL_GOTO(rc, done, r2i2_ckpt_put_f64(&o, s->wall_before + r2i2_wall_time() - s->wall0));
  int64_t mask = 0;
  for (int k = 0; k < R2I2_PHYS_COUNT; ++k)
    mask |= (int64_t)s->built[k] << k;
  R2I2_CALL_GOTO(rc, done, r2i2_ckpt_put_i64(&o, mask));
  int nf = r2i2_store_count(s->store);
  R2I2_CALL_GOTO(rc, done, r2i2_ckpt_put_i64(&o, nf));
  for (int i = 0; i < nf; ++i) {
    r2i2_location loc;
    int ncomp, nv;
    double *d = r2i2_store_field(s->store, i, &loc, &ncomp, &nv);
    char name[CKPT_NAME] = {0};
    snprintf(name, sizeof name, "%s", r2i2_store_name(s->store, i));
    R2I2_CALL_GOTO(rc, done, r2i2_ckpt_put(&o, name, sizeof name));
    R2I2_CALL_GOTO(rc, done, r2i2_ckpt_put_i64(&o, loc));
    R2I2_CALL_GOTO(rc, done, r2i2_ckpt_put_i64(&o, ncomp));
    R2I2_CALL_GOTO(rc, done, r2i2_ckpt_put_doubles(&o, d, (size_t)nv));
  }
  char *text = NULL;
  R2I2_CALL_GOTO(rc, done, r2i2_summary_dump(s->summary, &text));
  size_t tl = strlen(text);
  rc = r2i2_ckpt_put_i64(&o, (int64_t)tl);
  if (rc == 0)
    rc = r2i2_ckpt_put(&o, text, tl);
  free(text);
  R2I2_CALL_GOTO(rc, done, rc);
  for (int k = 0; k < R2I2_PHYS_COUNT; ++k)
    if (s->built[k])
      R2I2_CALL_GOTO(rc, done, table[k].ops->checkpoint_write(s, s->content[k], &o));
  R2I2_CALL_GOTO(rc, done, r2i2_ckpt_write_file(s->ckpt_path, &s->id, &o));
  s->last_ckpt = r2i2_wall_time();
  r2i2_log_debug(s->log, "checkpoint: %s of stage '%s'%s, %zu bytes in %.3f s", mid ? "inside" : "at the start",
                 s->c->stages[s->stage].name, mid ? " (explicit steps)" : "", o.len, s->last_ckpt - w0);
done:
  r2i2_ckpt_out_free(&o);
  return rc;
}

/* Take the scene's part of a checkpoint back; builds the physics it holds and has them
 * read theirs. */
static int checkpoint_restore(r2i2_scene *s, r2i2_ckpt_in *in, stage_start *from)
{
  const r2i2_physics_entry *table = r2i2_physics_table();
  int64_t stage, mid, nsim, mask, nf;
  R2I2_CALL(r2i2_ckpt_get_i64(in, &stage, "the stage"));
  R2I2_CALL(r2i2_ckpt_get_i64(in, &mid, "the stage"));
  R2I2_CALL(r2i2_ckpt_get_f64(in, &from->t, "the stage start"));
  R2I2_CALL(r2i2_ckpt_get_f64(in, &from->tc, "the stage time"));
  R2I2_CALL(r2i2_ckpt_get_i64(in, &nsim, "the stage count"));
  R2I2_CALL(r2i2_ckpt_get_f64(in, &s->wall_before, "the wall time"));
  R2I2_CALL(r2i2_ckpt_get_i64(in, &mask, "the physics built"));
  R2I2_CHECK(stage >= 0 && stage < s->c->nstages && nsim >= 0 && nsim <= stage && (mid == 0 || mid == 1) &&
                 mask >= 0 && mask < (1 << R2I2_PHYS_COUNT),
             R2I2_CASE, "checkpoint '%s': stage %lld of %d, %lld simulated: not a checkpoint of this case", in->file,
             (long long)stage, s->c->nstages, (long long)nsim);
  from->stage = (int)stage;
  from->mid = (int)mid;
  s->rep->stages_simulated = (int)nsim;
  for (int k = 0; k < R2I2_PHYS_COUNT; ++k)
    if (mask >> k & 1) {
      R2I2_CHECK(table[k].ops && table[k].ops->checkpoint_read, R2I2_CASE,
                 "checkpoint '%s' holds the state of %s, which this build cannot read", in->file, table[k].name);
      R2I2_CALL(ensure_built(s, k));
    }
  R2I2_CALL(r2i2_ckpt_get_i64(in, &nf, "the field count"));
  R2I2_CHECK(nf >= 0 && nf <= 64, R2I2_CASE, "checkpoint '%s': %lld fields", in->file, (long long)nf);
  for (int i = 0; i < nf; ++i) {
    char name[CKPT_NAME];
    int64_t loc, ncomp;
    R2I2_CALL(r2i2_ckpt_get(in, name, sizeof name, "a field name"));
    name[CKPT_NAME - 1] = '\0';
    R2I2_CALL(r2i2_ckpt_get_i64(in, &loc, name));
    R2I2_CALL(r2i2_ckpt_get_i64(in, &ncomp, name));
    R2I2_CHECK((loc == R2I2_ON_NODES || loc == R2I2_ON_CELLS) && ncomp >= 1 && ncomp <= 9, R2I2_CASE,
               "checkpoint '%s': field '%s' has location %lld and %lld components", in->file, name, (long long)loc,
               (long long)ncomp);
    double *d;
    R2I2_CALL(r2i2_store_publish(s->store, name, (r2i2_location)loc, (int)ncomp, &d));
    size_t nv = (size_t)ncomp * (size_t)(loc == R2I2_ON_NODES ? s->mesh->nnodes : s->mesh->ntri);
    R2I2_CALL(r2i2_ckpt_get_doubles(in, d, nv, name));
  }
  int64_t tl;
  R2I2_CALL(r2i2_ckpt_get_i64(in, &tl, "the summary"));
  R2I2_CHECK(tl >= 0 && (uint64_t)tl <= in->len - in->pos, R2I2_CASE, "checkpoint '%s': summary of %lld bytes",
             in->file, (long long)tl);
  char *text = malloc((size_t)tl + 1);
  R2I2_CHECK(text, R2I2_MEMORY, "out of memory reading the checkpoint summary");
  int rc = r2i2_ckpt_get(in, text, (size_t)tl, "the summary");
  text[tl] = '\0';
  if (rc == 0)
    rc = r2i2_summary_load(s->summary, text);
  free(text);
  R2I2_CALL(rc);
  for (int k = 0; k < R2I2_PHYS_COUNT; ++k)
    if (mask >> k & 1) {
      s->stage = from->stage;
      s->stage_start = from->t;
      R2I2_CALL(table[k].ops->checkpoint_read(s, s->content[k], in));
    }
  R2I2_CHECK(in->pos == in->len, R2I2_CASE, "checkpoint '%s': %zu bytes left over after its last section",
             in->file, in->len - in->pos);
  r2i2_log_info(s->log, "restart: continuing %s stage '%s' (t = %.6g s) from the checkpoint %s",
                from->mid ? "inside" : "at the start of", s->c->stages[from->stage].name, from->mid ? from->tc : from->t,
                in->file);
  return 0;
}

static int check_wall_budget(r2i2_scene *s, const char *where)
{
  double lim = s->c->limits.max_wall_time;
  if (lim <= 0)
    return 0;
  double used = s->wall_before + r2i2_wall_time() - s->wall0;
  R2I2_CHECK(used <= lim, R2I2_LIMIT,
             "the run has used %.3g s of wall time %s, more than limits.max_wall_time = %.6g s; what it wrote is "
             "kept in results.failed/ with its last checkpoint: raise the limit (--set limits.max_wall_time=\"%.0f "
             "s\") and continue with `r2i2 run CASE --restart`",
             used, where, lim, ceil(2 * lim));
  return 0;
}

const char *r2i2_scene_restart_path(const r2i2_scene *s, const char *name, char *buf, size_t n)
{
  if (n == 0)
    return buf;
  buf[0] = '\0';
  if (s->restart_dir[0] && snprintf(buf, n, "%s/%s", s->restart_dir, name) >= (int)n)
    buf[0] = '\0';
  return buf;
}

double r2i2_scene_wall_used(const r2i2_scene *s) { return s->wall_before + r2i2_wall_time() - s->wall0; }

void r2i2_scene_progress_quantity(r2i2_scene *s, double t, const char *name, double value, const char *unit)
{
  if (!s->prog)
    return;
  r2i2_progress_quantity(s->prog, name, value, unit);
  if (isfinite(t))
    r2i2_progress_update(s->prog, t - s->stage_start);
}

int r2i2_scene_poll(r2i2_scene *s)
{
  const r2i2_run_opts *o = s->o;
  const r2i2_solver_settings *sv = &s->c->solver;
  ++s->polls;
  if (s->prog)
    r2i2_progress_step(s->prog);
  int stop = o && o->stop && *o->stop;
  int due = sv->checkpoint_steps > 0 && s->polls % sv->checkpoint_steps == 0;
  int over = 0;
  if ((s->polls & 15) == 0 || stop || due) {
    double now = r2i2_wall_time();
    if (sv->checkpoint_interval > 0 && now - s->last_ckpt >= sv->checkpoint_interval)
      due = 1;
    if (s->c->limits.max_wall_time > 0 && s->wall_before + now - s->wall0 > s->c->limits.max_wall_time)
      over = 1;
  }
  if (stop || due || over) {
    s->in_poll = 1;
    int rc = checkpoint_write(s, 1);
    s->in_poll = 0;
    R2I2_CALL(rc);
  }
  R2I2_CHECK(!stop, R2I2_INTERRUPT, "interrupted by a signal in stage '%s' (`r2i2 run CASE --restart` continues "
                                    "from the last checkpoint)",
             s->c->stages[s->stage].name);
  if (over) {
    char where[160];
    snprintf(where, sizeof where, "in stage '%s'", s->c->stages[s->stage].name);
    R2I2_CALL(check_wall_budget(s, where));
  }
  return 0;
}

static int run_stages(r2i2_scene *s, const r2i2_run_opts *o, r2i2_run_report *rep, const stage_start *from)
{
  const r2i2_physics_entry *table = r2i2_physics_table();
  r2i2_progress prog;
  r2i2_progress_init(&prog, o->progress, r2i2_log_verbosity(s->log) < R2I2_LOG_INFO);
  r2i2_progress_set_log(&prog, s->log);
  s->prog = &prog; /* until run_stages returns: the physics' polls and outputs update it */
  double t = from->t;
  for (int st = from->stage; st < s->c->nstages; ++st) {
    int resume_mid = st == from->stage && from->mid;
    const r2i2_stage *stage = &s->c->stages[st];
    const r2i2_stage_plan *p = &s->plan.stages[st];
    char key[256];
    int nrun = 0;
    for (int k = 0; k < R2I2_PHYS_COUNT; ++k)
      nrun += p->run[k];
    char where[128];
    snprintf(where, sizeof where, "before stage '%s'", stage->name);
    s->stage = st;
    s->stage_start = t;
    s->event_by = -1;
    if (!resume_mid)
      R2I2_CALL(checkpoint_write(s, 0)); /* at the stage boundary (also when stopping here) */
    R2I2_CALL(check_stop(o, where));
    R2I2_CALL(check_wall_budget(s, where));
    r2i2_progress_begin(&prog, st, s->c->nstages, stage->name, stage->duration);
    snprintf(key, sizeof key, "stages.%s.start", stage->name);
    R2I2_CALL(r2i2_summary_number(s->summary, key, t, "s"));
    const char *status;
    double t_end = t + stage->duration;
    if (nrun == 0) {
      status = "nothing to simulate";
      r2i2_log_info(s->log, "stage '%s': no physics needed (see the plan in run.log)", stage->name);
      rep->stages_simulated++;
    } else {
      status = "simulated";
      for (int k = 0; k < R2I2_PHYS_COUNT; ++k)
        if (p->run[k])
          R2I2_CALL(ensure_built(s, k));
      R2I2_CALL(advance_stage(s, o, st, t, resume_mid ? from->tc : t, &prog, &t_end));
      for (int k = 0; k < R2I2_PHYS_COUNT; ++k)
        if (p->run[k] && table[k].ops->stage_end)
          R2I2_CALL(table[k].ops->stage_end(s, s->content[k], st, t_end));
      rep->stages_simulated++;
    }
    r2i2_progress_end(&prog, t_end - t, status);
    snprintf(key, sizeof key, "stages.%s.status", stage->name);
    R2I2_CALL(r2i2_summary_string(s->summary, key, status));
    snprintf(key, sizeof key, "stages.%s.end", stage->name);
    R2I2_CALL(r2i2_summary_number(s->summary, key, t_end, "s"));
    t = t_end;
  }
  R2I2_CALL(check_stop(o, "after the last stage, before the physics wrote their results"));
  for (int k = 0; k < R2I2_PHYS_COUNT; ++k)
    if (s->built[k] && table[k].ops->write)
      R2I2_CALL(table[k].ops->write(s, s->content[k]));
  R2I2_CALL(r2i2_transitions_write(s)); /* from what the physics have just written */
  /* which physics were built, and the wall time each took (setup and advance) */
  for (int k = 0; k < R2I2_PHYS_COUNT; ++k) {
    char key[128];
    snprintf(key, sizeof key, "physics.%s.built", table[k].name);
    R2I2_CALL(r2i2_summary_bool(s->summary, key, s->built[k]));
    snprintf(key, sizeof key, "physics.%s.wall_time", table[k].name);
    R2I2_CALL(r2i2_summary_number(s->summary, key, s->wall[k], "s"));
  }
  return 0;
}

static void scene_free(r2i2_scene *s)
{
  const r2i2_physics_entry *table = r2i2_physics_table();
  for (int k = 0; k < R2I2_PHYS_COUNT; ++k)
    if (s->built[k])
      table[k].ops->destroy(&s->content[k]);
  r2i2_fields_close(&s->fields);
  r2i2_summary_destroy(&s->summary);
  r2i2_store_destroy(&s->store);
  r2i2_mesh_destroy(&s->mesh);
  r2i2_plan_free(&s->plan);
}

int r2i2_scene_run(const r2i2_case *c, r2i2_log *log, const r2i2_run_opts *o, r2i2_run_report *rep)
{
  memset(rep, 0, sizeof *rep);
  r2i2_scene s = {0};
  s.c = c;
  s.log = log;
  s.o = o;
  s.rep = rep;
  int rc = 0;
  double wall0 = r2i2_wall_time();
  s.wall0 = s.last_ckpt = wall0;
  char path[1200], old_ckpt[1200];
  unsigned char *raw = NULL;
  size_t rawlen = 0;
  r2i2_ckpt_in in = {0};
  r2i2_ckpt_id got = {0};
  stage_start from = {0, 0, 0.0, 0.0};
  const char *parent = o->results_parent ? o->results_parent : c->dir;
  R2I2_CALL(case_hash(c, &s.id.case_hash));
  if (o->restart && !o->mesh_only) {
    snprintf(old_ckpt, sizeof old_ckpt, "%s/results.failed/checkpoint.r2i2", parent);
    snprintf(s.restart_dir, sizeof s.restart_dir, "%s/results.failed", parent);
    R2I2_CALL(r2i2_ckpt_read_file(old_ckpt, &got, &raw, &rawlen, &in));
    if (got.case_hash != s.id.case_hash) {
      free(raw);
      R2I2_FAIL(R2I2_CASE,
                "checkpoint '%s' is of another case (its resolved parameters differ from this case's; only limits.*, "
                "solver.checkpoint_*, solver.membrane.max_steps and solver.membrane.threads may change for a restart): run without --restart",
                old_ckpt);
    }
  }
  /* a mesh preview has its own folder: meshing never replaces a run's results/ */
  rc = r2i2_results_open_named(parent, o->mesh_only ? "mesh" : "results", &s.res);
  if (rc < 0) {
    free(raw);
    return rc;
  }
  r2i2_results_path(s.res, "checkpoint.r2i2", s.ckpt_path, sizeof s.ckpt_path);
  if (raw) /* the restarted run keeps the checkpoint it started from until it writes its own */
    R2I2_CALL_GOTO(rc, fail, r2i2_ckpt_write_raw(s.ckpt_path, raw, rawlen));
  snprintf(rep->results_dir, sizeof rep->results_dir, "%s", r2i2_results_final_dir(s.res));
  R2I2_CALL_GOTO(rc, fail, r2i2_log_set_file(log, r2i2_results_path(s.res, "run.log", path, sizeof path)));
  R2I2_CALL_GOTO(rc, fail, r2i2_summary_create(&s.summary));
  R2I2_CALL_GOTO(rc, fail, r2i2_summary_string(s.summary, "case", c->name));
  R2I2_CALL_GOTO(rc, fail, r2i2_summary_string(s.summary, "r2i2_version", R2I2_VERSION));
  R2I2_CALL_GOTO(rc, fail, write_case_outputs(&s));
  R2I2_CALL_GOTO(rc, fail, r2i2_plan_make(c, &s.plan));
  if (o->all_physics)
    r2i2_plan_force_all(&s.plan);
  R2I2_CALL_GOTO(rc, fail, r2i2_summary_bool(s.summary, "all_physics", o->all_physics != 0));
  R2I2_CALL_GOTO(rc, fail, record_plan(&s));

  R2I2_CALL_GOTO(rc, fail, check_stop(o, "before meshing"));
  double tm = r2i2_wall_time();
  R2I2_CALL_GOTO(rc, fail, cached_mesh(&s, o, &s.c->mesh, s.log, &s.mesh));
  R2I2_CALL_GOTO(rc, fail, check_stop(o, "after meshing"));
  R2I2_CALL_GOTO(rc, fail, r2i2_summary_number(s.summary, "mesh.wall_time", r2i2_wall_time() - tm, "s"));
  rep->nodes = s.mesh->nnodes;
  rep->triangles = s.mesh->ntri;
  rep->min_angle = s.mesh->min_angle;
  s.id.mesh_hash = mesh_hash(s.mesh);
  s.id.nnodes = s.mesh->nnodes;
  s.id.ntri = s.mesh->ntri;
  R2I2_CHECK_GOTO(rc, fail, !raw || (got.mesh_hash == s.id.mesh_hash && got.nnodes == s.id.nnodes &&
                                     got.ntri == s.id.ntri),
                  R2I2_CASE,
                  "checkpoint '%s' is of another mesh (%d nodes, %d triangles; this run meshed %d nodes, %d "
                  "triangles%s): run without --restart",
                  old_ckpt, got.nnodes, got.ntri, s.id.nnodes, s.id.ntri,
                  got.nnodes == s.id.nnodes && got.ntri == s.id.ntri ? ", at other positions" : "");
  R2I2_CALL_GOTO(rc, fail, r2i2_store_create(s.mesh->nnodes, s.mesh->ntri, &s.store));
  R2I2_CALL_GOTO(rc, fail, write_mesh_outputs(&s));
  R2I2_CALL_GOTO(rc, fail, check_stop(o, "after writing the mesh"));
  rep->stages_total = o->mesh_only ? 0 : c->nstages;
  if (raw)
    R2I2_CALL_GOTO(rc, fail, checkpoint_restore(&s, &in, &from));
  if (!o->mesh_only) {
    rc = run_stages(&s, o, rep, &from);
    s.prog = NULL; /* it pointed into run_stages */
    R2I2_CALL_GOTO(rc, fail, rc);
  }
  R2I2_CALL_GOTO(rc, fail, r2i2_summary_int(s.summary, "stages_total", rep->stages_total));
  R2I2_CALL_GOTO(rc, fail, r2i2_summary_int(s.summary, "stages_simulated", rep->stages_simulated));
  R2I2_CALL_GOTO(rc, fail, r2i2_summary_bool(s.summary, "complete", rep->stages_simulated == rep->stages_total));
  R2I2_CALL_GOTO(rc, fail, r2i2_summary_number(s.summary, "wall_time", r2i2_wall_time() - wall0, "s"));
  if (raw)
    R2I2_CALL_GOTO(rc, fail, r2i2_summary_number(s.summary, "restart.wall_time_before", s.wall_before, "s"));
  remove(s.ckpt_path); /* a finished run needs no checkpoint */
  R2I2_CALL_GOTO(rc, fail, r2i2_fields_close(&s.fields));
  R2I2_CALL_GOTO(rc, fail, r2i2_summary_write(s.summary, r2i2_results_path(s.res, "summary.json", path, sizeof path)));
  r2i2_log_info(log, "results in %s (wall %.2f s)", rep->results_dir, r2i2_wall_time() - wall0);
  r2i2_log_set_file(log, NULL);
  scene_free(&s);
  free(raw);
  R2I2_CALL(r2i2_results_commit(&s.res));
  if (!o->mesh_only) { /* the failed run's checkpoint is spent (or stale) once a run of the case finished */
    snprintf(old_ckpt, sizeof old_ckpt, "%s/results.failed/checkpoint.r2i2", parent);
    remove(old_ckpt);
  }
  return 0;
fail:
  {
    /* keep what this run wrote, marked incomplete; never touch the previous results */
    char reason[2100];
    snprintf(reason, sizeof reason, "%s: %s\n", r2i2_code_text(rc), r2i2_error_message());
    r2i2_log_msg(log, R2I2_LOG_ERROR, "run failed: %s", r2i2_error_message());
    if (s.summary) {
      r2i2_summary_bool(s.summary, "complete", 0);
      r2i2_summary_string(s.summary, "failure", r2i2_error_message());
      r2i2_summary_write(s.summary, r2i2_results_path(s.res, "summary.json", path, sizeof path));
    }
    r2i2_log_set_file(log, NULL);
    scene_free(&s);
    free(raw);
    r2i2_results_abandon(&s.res, reason);
  }
  return rc;
}
