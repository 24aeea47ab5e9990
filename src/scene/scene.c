#include "scene/scene.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "io/results.h"
#include "plot/plot.h"
#include "scene/progress.h"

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
};

const r2i2_case *r2i2_scene_case(const r2i2_scene *s) { return s->c; }
const r2i2_mesh *r2i2_scene_mesh(const r2i2_scene *s) { return s->mesh; }
r2i2_store *r2i2_scene_store(r2i2_scene *s) { return s->store; }
r2i2_log *r2i2_scene_log(r2i2_scene *s) { return s->log; }
r2i2_fields *r2i2_scene_fields(r2i2_scene *s) { return s->fields; }
r2i2_summary *r2i2_scene_summary(r2i2_scene *s) { return s->summary; }
int r2i2_scene_stage(const r2i2_scene *s) { return s->stage; }
double r2i2_scene_stage_start(const r2i2_scene *s) { return s->stage_start; }

int r2i2_scene_runs(const r2i2_scene *s, int stage, int id)
{
  return stage >= 0 && stage < s->plan.nstages && id >= 0 && id < R2I2_PHYS_COUNT && s->plan.stages[stage].run[id];
}

const char *r2i2_scene_path(const r2i2_scene *s, const char *name, char *buf, size_t n)
{
  return r2i2_results_path(s->res, name, buf, n);
}

int r2i2_scene_output_time(r2i2_scene *s, double t)
{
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
                                          m->edges, m->ntri < 40000));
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
static int advance_stage(r2i2_scene *s, const r2i2_run_opts *o, int st, double t0, r2i2_progress *prog,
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
  double tc = t0;
  s->stage = st;
  s->stage_start = t0;
  while (tc < t_final) {
    R2I2_CHECK(!(o->stop && *o->stop), R2I2_INTERRUPT, "interrupted in stage '%s' at t = %.6g s", stage->name, tc);
    double t1 = tc + step;
    if (t1 > t_final - 1e-12 * stage->duration)
      t1 = t_final;
    double t_stop = t1;
    int event = 0;
    for (int k = 0; k < R2I2_PHYS_COUNT; ++k)
      if (p->run[k]) {
        double tk = t1, w0 = r2i2_wall_time();
        int rc = table[k].ops->advance(s, s->content[k], st, tc, t1, &tk);
        s->wall[k] += r2i2_wall_time() - w0;
        R2I2_CALL(rc);
        if (rc > 0 || tk < t1) {
          event = 1;
          t_stop = fmin(t_stop, tk);
        }
      }
    tc = t_stop;
    r2i2_progress_update(prog, tc - t0);
    if (event)
      break; /* an event ended the stage */
  }
  *t_end = tc;
  return 0;
}

static int run_stages(r2i2_scene *s, const r2i2_run_opts *o, r2i2_run_report *rep)
{
  const r2i2_physics_entry *table = r2i2_physics_table();
  r2i2_progress prog;
  r2i2_progress_init(&prog, o->progress, r2i2_log_verbosity(s->log) < R2I2_LOG_INFO);
  double t = 0;
  for (int st = 0; st < s->c->nstages; ++st) {
    const r2i2_stage *stage = &s->c->stages[st];
    const r2i2_stage_plan *p = &s->plan.stages[st];
    char missing[256] = "", key[256];
    size_t len = 0;
    int nrun = 0;
    for (int k = 0; k < R2I2_PHYS_COUNT; ++k) {
      if (!p->run[k])
        continue;
      ++nrun;
      if (!table[k].ops)
        len += (size_t)snprintf(missing + len, sizeof missing - len, "%s%s", len ? ", " : "", table[k].name);
    }
    char where[128];
    snprintf(where, sizeof where, "before stage '%s'", stage->name);
    R2I2_CALL(check_stop(o, where));
    r2i2_progress_begin(&prog, st, s->c->nstages, stage->name, stage->duration);
    snprintf(key, sizeof key, "stages.%s.start", stage->name);
    R2I2_CALL(r2i2_summary_number(s->summary, key, t, "s"));
    const char *status;
    double t_end = t + stage->duration;
    if (len) {
      status = "not simulated";
      r2i2_log_warn(s->log, "stage '%s' needs %s, not built in r2i2 %s: the stage is not simulated", stage->name,
                    missing, R2I2_VERSION);
      snprintf(key, sizeof key, "stages.%s.not_built", stage->name);
      R2I2_CALL(r2i2_summary_string(s->summary, key, missing));
    } else if (nrun == 0) {
      status = "nothing to simulate";
      r2i2_log_info(s->log, "stage '%s': no physics needed (see the plan in run.log)", stage->name);
      rep->stages_simulated++;
    } else {
      status = "simulated";
      for (int k = 0; k < R2I2_PHYS_COUNT; ++k)
        if (p->run[k])
          R2I2_CALL(ensure_built(s, k));
      R2I2_CALL(advance_stage(s, o, st, t, &prog, &t_end));
      for (int k = 0; k < R2I2_PHYS_COUNT; ++k)
        if (p->run[k] && table[k].ops->stage_end)
          R2I2_CALL(table[k].ops->stage_end(s, s->content[k], st, t_end));
      rep->stages_simulated++;
    }
    r2i2_progress_end(&prog, len ? -1.0 : t_end - t, status);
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
  int rc = 0;
  double wall0 = r2i2_wall_time();
  char path[1200];
  R2I2_CALL(r2i2_results_open(o->results_parent ? o->results_parent : c->dir, &s.res));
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
  R2I2_CALL_GOTO(rc, fail, r2i2_mesh_generate(&c->layout, &c->mesh, log, &s.mesh));
  R2I2_CALL_GOTO(rc, fail, check_stop(o, "after meshing"));
  R2I2_CALL_GOTO(rc, fail, r2i2_summary_number(s.summary, "mesh.wall_time", r2i2_wall_time() - tm, "s"));
  rep->nodes = s.mesh->nnodes;
  rep->triangles = s.mesh->ntri;
  rep->min_angle = s.mesh->min_angle;
  R2I2_CALL_GOTO(rc, fail, r2i2_store_create(s.mesh->nnodes, s.mesh->ntri, &s.store));
  R2I2_CALL_GOTO(rc, fail, write_mesh_outputs(&s));
  R2I2_CALL_GOTO(rc, fail, check_stop(o, "after writing the mesh"));
  rep->stages_total = o->mesh_only ? 0 : c->nstages;
  if (!o->mesh_only)
    R2I2_CALL_GOTO(rc, fail, run_stages(&s, o, rep));
  R2I2_CALL_GOTO(rc, fail, r2i2_summary_int(s.summary, "stages_total", rep->stages_total));
  R2I2_CALL_GOTO(rc, fail, r2i2_summary_int(s.summary, "stages_simulated", rep->stages_simulated));
  R2I2_CALL_GOTO(rc, fail, r2i2_summary_bool(s.summary, "complete", rep->stages_simulated == rep->stages_total));
  R2I2_CALL_GOTO(rc, fail, r2i2_summary_number(s.summary, "wall_time", r2i2_wall_time() - wall0, "s"));
  R2I2_CALL_GOTO(rc, fail, r2i2_fields_close(&s.fields));
  R2I2_CALL_GOTO(rc, fail, r2i2_summary_write(s.summary, r2i2_results_path(s.res, "summary.json", path, sizeof path)));
  r2i2_log_info(log, "results in %s (wall %.2f s)", rep->results_dir, r2i2_wall_time() - wall0);
  r2i2_log_set_file(log, NULL);
  scene_free(&s);
  R2I2_CALL(r2i2_results_commit(&s.res));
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
    r2i2_results_abandon(&s.res, reason);
  }
  return rc;
}
