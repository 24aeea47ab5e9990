/* The seal physics in the scene: a bond state at every node of the planar mesh (the
 * interface between the sheets), advanced from the temperature the electrothermal
 * physics publishes; the "seal_set" cell field the membrane reads; the seal map, seal
 * width across each heater trace, and the set and release times. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "io/csv.h"
#include "io/fields.h"
#include "io/summary.h"
#include "physics/seal/seal.h"
#include "physics/seal/width.h"
#include "scene/fields.h"
#include "scene/scene.h"

typedef struct {
  r2i2_bond_params par;
  int n;                       /* nodes */
  r2i2_bond_point *pt;
  double *T_prev;              /* temperature at the last step */
  double *degree, *strength, *set_node; /* published node fields */
  double *seal_set;            /* published cell field */
  double *tri_area;            /* triangle areas, m^2 (computed once) */
  int have_T;
  double t_form_on;            /* power on under vacuum (forming), s (NAN: never) */
  double t_power_off;          /* power off after forming */
  double t_set;                /* every bonded point holds the load */
  double t_release_on;         /* power on while inflated (releasing) */
  double t_released;           /* no bonded point is left */
  int nbonded_peak;
  /* the formations and releases before the present ones (repeated cycles), oldest first,
   * three times a transition: power on, power off, set; power on, released, converged */
  double *past_form, *past_rel;
  int npast_form, npast_rel, cap_form, cap_rel;
  /* per heater (layout order): the area of its trace, for the means over its seal */
  int nheaters;
  double *heater_area;
  /* the coupled release (solver.seal.mode cohesive, loaded, membrane running): the
   * membrane's pair damage decides (docs/scene.md, "The coupled release") */
  int coupled_release;         /* the last release ran in such a stage */
  double t_rel_converged;      /* the stage ended on the membrane's release event */
  int rel_by_membrane, rel_by_peel; /* points released by the pair damage, by the peel rule */
  r2i2_seal_width *width;
  r2i2_csv *csv;
  double *row;                 /* a seal.csv row */
} seal_content;

enum { SEAL_CSV_FIXED = 5, SEAL_CSV_PER_HEATER = 2 };

/* seal.csv: the interface as a whole, then per heater the mean bond degree over its
 * trace and the hottest interface temperature on it (the timeline's series). */
static int open_csv(r2i2_scene *scene, seal_content *S)
{
  const r2i2_case *c = r2i2_scene_case(scene);
  int ncols = SEAL_CSV_FIXED + SEAL_CSV_PER_HEATER * S->nheaters, rc = 0;
  const char **names = calloc((size_t)ncols, sizeof *names), **units = calloc((size_t)ncols, sizeof *units);
  char(*buf)[96] = calloc((size_t)ncols, sizeof *buf);
  S->row = calloc((size_t)ncols, sizeof *S->row);
  R2I2_CHECK_GOTO(rc, done, names && units && buf && S->row, R2I2_MEMORY, "cannot allocate the seal.csv header");
  static const char *const fixed[SEAL_CSV_FIXED] = {"time", "bonded_area", "set_area", "max_degree",
                                                    "min_set_temperature"};
  static const char *const fixed_units[SEAL_CSV_FIXED] = {"s", "m^2", "m^2", "1", "K"};
  static const char *const each[SEAL_CSV_PER_HEATER] = {"degree_mean", "temperature_max"};
  static const char *const each_units[SEAL_CSV_PER_HEATER] = {"1", "K"};
  int k = 0;
  for (; k < SEAL_CSV_FIXED; ++k) {
    names[k] = fixed[k];
    units[k] = fixed_units[k];
  }
  for (int h = 0; h < S->nheaters; ++h)
    for (int j = 0; j < SEAL_CSV_PER_HEATER; ++j, ++k) {
      snprintf(buf[k], sizeof buf[k], "%s.%s", c->layout.heaters[h].name, each[j]);
      names[k] = buf[k];
      units[k] = each_units[j];
    }
  char path[1200];
  rc = r2i2_csv_open(r2i2_scene_path(scene, "seal.csv", path, sizeof path), ncols, names, units, &S->csv);
done:
  free(names);
  free(units);
  free(buf);
  return rc;
}

/* The seal.csv columns of each heater at interface temperature T: the area-weighted mean
 * bond degree over its trace (either sheet) and the hottest node on it. */
static void heater_columns(const r2i2_mesh *m, const seal_content *S, const double *T, double *out)
{
  for (int h = 0; h < S->nheaters; ++h) {
    out[SEAL_CSV_PER_HEATER * h] = 0;
    out[SEAL_CSV_PER_HEATER * h + 1] = -INFINITY;
  }
  for (int t = 0; t < m->ntri; ++t) {
    const int *v = &m->tri[3 * t];
    double d = (S->degree[v[0]] + S->degree[v[1]] + S->degree[v[2]]) / 3.0;
    double tmax = fmax(T[v[0]], fmax(T[v[1]], T[v[2]]));
    for (int side = 0; side < 2; ++side) {
      int h = side ? m->heater_bottom[t] : m->heater_top[t];
      if (h < 0 || h >= S->nheaters || (side && m->heater_top[t] == h))
        continue; /* a trace on both sheets counts once */
      out[SEAL_CSV_PER_HEATER * h] += S->tri_area[t] * d;
      out[SEAL_CSV_PER_HEATER * h + 1] = fmax(out[SEAL_CSV_PER_HEATER * h + 1], tmax);
    }
  }
  for (int h = 0; h < S->nheaters; ++h) {
    out[SEAL_CSV_PER_HEATER * h] = S->heater_area[h] > 0 ? out[SEAL_CSV_PER_HEATER * h] / S->heater_area[h] : NAN;
    if (isinf(out[SEAL_CSV_PER_HEATER * h + 1]))
      out[SEAL_CSV_PER_HEATER * h + 1] = NAN;
  }
}

/* Keep a finished formation or release (three times) before the next one begins. */
static int keep_past(double **a, int *n, int *cap, double t0, double t1, double t2)
{
  if (*n == *cap) {
    int c = *cap ? 2 * *cap : 8;
    double *g = realloc(*a, 3 * (size_t)c * sizeof *g);
    R2I2_CHECK(g, R2I2_MEMORY, "cannot keep %d seal transitions", c);
    *a = g;
    *cap = c;
  }
  double *p = &(*a)[3 * (size_t)(*n)++];
  p[0] = t0;
  p[1] = t1;
  p[2] = t2;
  return 0;
}

static int seal_setup(r2i2_scene *scene, void **content)
{
  const r2i2_case *c = r2i2_scene_case(scene);
  const r2i2_mesh *m = r2i2_scene_mesh(scene);
  seal_content *S = calloc(1, sizeof *S);
  R2I2_CHECK(S, R2I2_MEMORY, "cannot allocate the seal physics");
  *content = S;
  R2I2_CALL(r2i2_bond_params_from_case(c, &S->par));
  S->n = m->nnodes;
  S->pt = calloc((size_t)m->nnodes, sizeof *S->pt);
  S->T_prev = malloc((size_t)m->nnodes * sizeof *S->T_prev);
  S->tri_area = malloc((size_t)m->ntri * sizeof *S->tri_area);
  S->nheaters = c->layout.nheaters;
  S->heater_area = calloc((size_t)S->nheaters + 1, sizeof *S->heater_area);
  R2I2_CHECK(S->pt && S->T_prev && S->tri_area && S->heater_area, R2I2_MEMORY,
             "cannot allocate seal states for %d nodes", m->nnodes);
  for (int t = 0; t < m->ntri; ++t) {
    const int *v = &m->tri[3 * t];
    const double *p = &m->xy[2 * v[0]], *q = &m->xy[2 * v[1]], *r = &m->xy[2 * v[2]];
    S->tri_area[t] = 0.5 * ((q[0] - p[0]) * (r[1] - p[1]) - (r[0] - p[0]) * (q[1] - p[1]));
    int top = m->heater_top[t], bot = m->heater_bottom[t];
    if (top >= 0 && top < S->nheaters)
      S->heater_area[top] += S->tri_area[t];
    if (bot >= 0 && bot < S->nheaters && bot != top)
      S->heater_area[bot] += S->tri_area[t];
  }
  r2i2_store *st = r2i2_scene_store(scene);
  R2I2_CALL(r2i2_store_publish(st, R2I2_FIELD_BOND_DEGREE, R2I2_ON_NODES, 1, &S->degree));
  R2I2_CALL(r2i2_store_publish(st, R2I2_FIELD_SEAL_STRENGTH, R2I2_ON_NODES, 1, &S->strength));
  R2I2_CALL(r2i2_store_publish(st, R2I2_FIELD_SEAL_SET_NODE, R2I2_ON_NODES, 1, &S->set_node));
  R2I2_CALL(r2i2_store_publish(st, R2I2_FIELD_SEAL_SET, R2I2_ON_CELLS, 1, &S->seal_set));
  S->t_form_on = S->t_power_off = S->t_set = S->t_release_on = S->t_released = S->t_rel_converged = NAN;
  R2I2_CALL(r2i2_seal_width_create(c, m, &S->width));
  R2I2_CALL(open_csv(scene, S));
  r2i2_log_info(r2i2_scene_log(scene),
                "seal: peel load G = %.4g J/m^2; a full bond holds it below %.1f K (%.1f degC)", S->par.load,
                r2i2_bond_set_temperature(&S->par, 1.0), r2i2_bond_set_temperature(&S->par, 1.0) - 273.15);
  return 0;
}

static int any_drive(const r2i2_case *c, int stage)
{
  for (int h = 0; h < c->layout.nheaters; ++h)
    if (c->stages[stage].drive[h].kind != R2I2_DRIVE_OFF)
      return 1;
  return 0;
}

/* Area of the parts of triangles whose nodes have f >= threshold (each node a third). */
static double area_where(const r2i2_mesh *m, const double *tri_area, const double *f, double threshold)
{
  double a = 0;
  for (int t = 0; t < m->ntri; ++t) {
    const int *v = &m->tri[3 * t];
    a += tri_area[t] * ((f[v[0]] >= threshold) + (f[v[1]] >= threshold) + (f[v[2]] >= threshold)) / 3.0;
  }
  return a;
}

static int write_fields(r2i2_scene *scene, seal_content *S, double t)
{
  r2i2_fields *f = r2i2_scene_fields(scene);
  R2I2_CALL(r2i2_scene_output_time(scene, t));
  R2I2_CALL(r2i2_fields_node(f, "bond_degree", 1, S->degree));
  R2I2_CALL(r2i2_fields_node(f, "seal_strength", 1, S->strength));
  R2I2_CALL(r2i2_fields_node(f, "seal_set", 1, S->set_node));
  return 0;
}

/* A loaded stage with cohesive seals in which the seal is coupled (the plan runs the
 * membrane with it there, docs/scene.md "The coupled release"): the pair damage the store
 * holds decides the release, not the peel-load rule. */
static int coupled_stage(r2i2_scene *scene, int stage)
{
  const r2i2_case *c = r2i2_scene_case(scene);
  return c->solver.seal.mode == R2I2_SEALMODE_COHESIVE && c->stages[stage].pressure > 0 &&
         r2i2_scene_coupled(scene, stage, R2I2_PHYS_SEAL);
}

static const char *decided_by(const seal_content *S)
{
  if (S->rel_by_membrane > 0 && S->rel_by_peel == 0)
    return "membrane (cohesive pair damage)";
  if (S->rel_by_membrane > 0)
    return "membrane (cohesive pair damage) and seal (peel-load rule where the membrane has no pair)";
  return "seal (peel-load rule)";
}

static void note_released(r2i2_scene *scene, seal_content *S, double t)
{
  S->t_released = t;
  r2i2_log_info(r2i2_scene_log(scene), "seal: every bonded point released at t = %.6g s (%.6g s after power on); "
                                       "decided by the %s",
                t, t - S->t_release_on, decided_by(S));
}

/* The published node fields of point i at interface temperature T. */
static void publish_point(seal_content *S, int i, double T)
{
  const r2i2_bond_point *p = &S->pt[i];
  S->degree[i] = p->degree;
  S->strength[i] = r2i2_bond_fracture_energy(&S->par, T, p->degree, p->damage);
  S->set_node[i] = p->set;
}

/* The cell field seal_set from the node flags: a triangle is set when its three nodes are. */
static void cells_set(const r2i2_mesh *m, seal_content *S)
{
  for (int t = 0; t < m->ntri; ++t) {
    const int *v = &m->tri[3 * t];
    S->seal_set[t] = S->set_node[v[0]] > 0 && S->set_node[v[1]] > 0 && S->set_node[v[2]] > 0;
  }
}

/* A seal.csv row of the present state at time t and interface temperature T. */
static int write_row(const r2i2_mesh *m, seal_content *S, const double *T, double t)
{
  double min_set_T = INFINITY, max_degree = 0;
  for (int i = 0; i < S->n; ++i) {
    max_degree = fmax(max_degree, S->degree[i]);
    if (S->pt[i].degree >= 0.5 && !S->pt[i].set)
      min_set_T = fmin(min_set_T, T[i]);
  }
  double *row = S->row;
  row[0] = t;
  row[1] = area_where(m, S->tri_area, S->degree, 0.5);
  row[2] = area_where(m, S->tri_area, S->set_node, 0.5);
  row[3] = max_degree;
  row[4] = isinf(min_set_T) ? NAN : min_set_T;
  heater_columns(m, S, T, row + SEAL_CSV_FIXED);
  return r2i2_csv_row(S->csv, row);
}

static int seal_advance(r2i2_scene *scene, void *content, int stage, double t0, double t1, double *t_end)
{
  seal_content *S = content;
  const r2i2_case *c = r2i2_scene_case(scene);
  const r2i2_mesh *m = r2i2_scene_mesh(scene);
  const r2i2_stage *st = &c->stages[stage];
  r2i2_store *store = r2i2_scene_store(scene);
  const double *T = r2i2_store_get(store, R2I2_FIELD_TEMPERATURE, R2I2_ON_NODES, 1);
  R2I2_CHECK(T, R2I2_INTERNAL, "stage '%s': the seal needs a temperature field and no physics published one",
             st->name);
  double stage_start = r2i2_scene_stage_start(scene);
  /* power switching times, for formation and set times */
  if (t0 == stage_start) {
    int on = any_drive(c, stage), before = stage > 0 && any_drive(c, stage - 1);
    if (on && !before && st->pressure < 0) { /* a new formation */
      if (!isnan(S->t_form_on))
        R2I2_CALL(keep_past(&S->past_form, &S->npast_form, &S->cap_form, S->t_form_on, S->t_power_off, S->t_set));
      S->t_form_on = t0;
      S->t_power_off = S->t_set = NAN;
    }
    if (on && !before && st->pressure > 0) { /* a new release */
      if (!isnan(S->t_release_on))
        R2I2_CALL(keep_past(&S->past_rel, &S->npast_rel, &S->cap_rel, S->t_release_on, S->t_released,
                            S->t_rel_converged));
      S->t_release_on = t0;
      S->t_released = S->t_rel_converged = NAN;
      S->coupled_release = coupled_stage(scene, stage);
      S->rel_by_membrane = S->rel_by_peel = 0;
    }
    if (!on && before && isnan(S->t_power_off) && !isnan(S->t_form_on))
      S->t_power_off = t0;
    /* the step from the last temperature the seal saw: after a stage it did not run in
     * that one is stale (the end of a release, hundreds of kelvin above a cooled
     * laminate, healed the pressed sheets of the next formation within its first step),
     * so the stage's first step is taken at the present temperature */
    if (!S->have_T || (stage > 0 && !r2i2_scene_runs(scene, stage - 1, R2I2_PHYS_SEAL))) {
      memcpy(S->T_prev, T, (size_t)S->n * sizeof *T);
      S->have_T = 1;
    }
  }
  int contact = st->pressure < 0, loaded = st->pressure > 0;
  /* coupled: the membrane's pair damage of the previous macro-step (it advances after the
   * seal: one macro-step of lag, the state at t0); -1 where it has no pair, and no field
   * before the membrane's first macro-step: there the peel-load rule still applies */
  const double *dmg = coupled_stage(scene, stage)
                          ? r2i2_store_get(store, R2I2_FIELD_COHESIVE_DAMAGE, R2I2_ON_NODES, 1) : NULL;
  double dt = t1 - t0;
  int nbonded = 0, nset = 0, nreleased = 0, npair = 0, nrel_mem = 0, nrel_peel = 0;
  for (int i = 0; i < S->n; ++i) {
    r2i2_bond_point *p = &S->pt[i];
    int was_set = p->set;
    if (dmg && dmg[i] >= 0) {
      ++npair;
      r2i2_bond_point_step(&S->par, p, S->T_prev[i], T[i], dt, 0, 0); /* no peel rule */
      int r = r2i2_bond_point_follow(&S->par, p, T[i], dmg[i]);
      nrel_mem += r;
      nreleased += r;
    } else {
      int r = r2i2_bond_point_step(&S->par, p, S->T_prev[i], T[i], dt, contact, loaded);
      nreleased += r && was_set;
      nrel_peel += r && dmg;
    }
    publish_point(S, i, T[i]);
    nbonded += p->degree >= 0.5;
    nset += p->degree >= 0.5 && p->set;
  }
  memcpy(S->T_prev, T, (size_t)S->n * sizeof *T);
  cells_set(m, S);
  if (nbonded > S->nbonded_peak)
    S->nbonded_peak = nbonded;
  R2I2_CALL(write_row(m, S, T, t1));

  *t_end = t1;
  int all_set = nbonded > 0 && nset == nbonded;
  if (all_set && !any_drive(c, stage) && isnan(S->t_set))
    S->t_set = t1;
  S->rel_by_membrane += nrel_mem;
  S->rel_by_peel += nrel_peel;
  if (loaded && nreleased > 0 && isnan(S->t_released) && nbonded == 0) {
    if (dmg)
      note_released(scene, S, nrel_peel > 0 ? t1 : t0); /* the pair damage is the state at t0 */
    else
      S->t_released = t1;
  }
  /* with the membrane's pairs the membrane owns `until: released` (every pair open and
   * the shape converged on it) */
  int event = (st->until == R2I2_UNTIL_SET && all_set && !any_drive(c, stage)) ||
              (st->until == R2I2_UNTIL_RELEASED && S->nbonded_peak > 0 && nbonded == 0 && npair == 0);
  return event;
}

/* At the end of each stage: the seal map and the width of the seal across each trace. */
static int seal_stage_end(r2i2_scene *scene, void *content, int stage, double t)
{
  seal_content *S = content;
  const char *name = r2i2_scene_case(scene)->stages[stage].name;
  r2i2_store *store = r2i2_scene_store(scene);
  const double *dmg = coupled_stage(scene, stage) ? r2i2_store_get(store, R2I2_FIELD_COHESIVE_DAMAGE, R2I2_ON_NODES, 1) : NULL;
  if (dmg) { /* the coupled release catches up with the membrane's last state (no lag at the end) */
    const double *T = r2i2_store_get(store, R2I2_FIELD_TEMPERATURE, R2I2_ON_NODES, 1);
    int nrel = 0, nbonded = 0, npair = 0;
    for (int i = 0; i < S->n; ++i) {
      r2i2_bond_point *p = &S->pt[i];
      if (dmg[i] >= 0 && T) {
        ++npair;
        nrel += r2i2_bond_point_follow(&S->par, p, T[i], dmg[i]);
        publish_point(S, i, T[i]);
      }
      nbonded += p->degree >= 0.5;
    }
    cells_set(r2i2_scene_mesh(scene), S);
    if (nrel > 0 && T) /* the caught-up state, so that seal.csv ends where the seal does */
      R2I2_CALL(write_row(r2i2_scene_mesh(scene), S, T, t));
    S->rel_by_membrane += nrel;
    if (nrel > 0 && nbonded == 0 && isnan(S->t_released))
      note_released(scene, S, t);
    if (npair > 0 && nbonded == 0 && r2i2_scene_event_physics(scene) == R2I2_PHYS_MEMBRANE &&
        isnan(S->t_rel_converged)) {
      S->t_rel_converged = t;
      r2i2_log_info(r2i2_scene_log(scene), "seal: stage '%s': the membrane re-converged on the released shape at "
                                           "t = %.6g s (%.6g s after power on)",
                    name, t, t - S->t_release_on);
    }
  }
  R2I2_CALL(write_fields(scene, S, t));
  R2I2_CALL(r2i2_seal_width_measure(S->width, scene, name, S->degree, S->set_node, S->seal_set));
  return 0;
}

/* Every formation or release of the run, oldest first (the kept ones, then the present
 * one when it began): PREFIX.NAME[k] for the three times of each, s, null where that
 * moment did not come. */
static int write_history(r2i2_summary *sm, const char *prefix, const char *const name[3], const double *past,
                         int npast, const double now[3])
{
  int n = npast + !isnan(now[0]), rc = 0;
  double *v = malloc(((size_t)n + 1) * sizeof *v);
  R2I2_CHECK(v, R2I2_MEMORY, "cannot write %d seal transitions", n);
  for (int j = 0; j < 3 && rc == 0; ++j) {
    for (int k = 0; k < npast; ++k)
      v[k] = past[3 * k + j];
    if (n > npast)
      v[npast] = now[j];
    char key[128];
    snprintf(key, sizeof key, "%s.%s", prefix, name[j]);
    rc = r2i2_summary_array(sm, key, n, v, "s");
  }
  free(v);
  return rc;
}

static int seal_write(r2i2_scene *scene, void *content)
{
  seal_content *S = content;
  r2i2_summary *sm = r2i2_scene_summary(scene);
  R2I2_CALL(r2i2_summary_number(sm, "seal.peel_load", S->par.load, "J/m^2"));
  R2I2_CALL(r2i2_summary_number(sm, "seal.set_temperature_full_bond", r2i2_bond_set_temperature(&S->par, 1.0), "K"));
  R2I2_CALL(r2i2_summary_number(sm, "seal.formation.power_on", S->t_form_on, "s"));
  R2I2_CALL(r2i2_summary_number(sm, "seal.formation.power_off", S->t_power_off, "s"));
  R2I2_CALL(r2i2_summary_number(sm, "seal.formation.set", S->t_set, "s"));
  R2I2_CALL(r2i2_summary_number(sm, "seal.formation.set_after_power_off", S->t_set - S->t_power_off, "s"));
  R2I2_CALL(r2i2_summary_number(sm, "seal.formation.total", S->t_set - S->t_form_on, "s"));
  R2I2_CALL(r2i2_summary_number(sm, "seal.release.power_on", S->t_release_on, "s"));
  R2I2_CALL(r2i2_summary_number(sm, "seal.release.released", S->t_released, "s"));
  /* the membrane decided: power on -> released -> converged; else the peel-load rule */
  int coupled = S->coupled_release && S->rel_by_membrane > 0;
  double end = coupled ? S->t_rel_converged : S->t_released;
  if (coupled)
    R2I2_CALL(r2i2_summary_number(sm, "seal.release.converged", S->t_rel_converged, "s"));
  R2I2_CALL(r2i2_summary_number(sm, "seal.release.total", end - S->t_release_on, "s"));
  if (isfinite(S->t_released)) {
    R2I2_CALL(r2i2_summary_string(sm, "seal.release.decided_by", decided_by(S)));
    R2I2_CALL(r2i2_summary_string(
        sm, "seal.release.meaning",
        coupled ? "coupled release (solver.seal.mode cohesive): power_on = heaters on while inflated, released = the "
                  "membrane state in which the last bonded point's pair was fully open, converged = the membrane at "
                  "rest on that shape (the stage's end), total = converged - power_on; all resolved to "
                  "solver.coupling_step"
                : "fused seals: power_on = heaters on while inflated, released = the last bonded point's strength "
                  "fell below the peel load 2 p R (resolved to solver.coupling_step), total = released - power_on; "
                  "the released shape is relaxed by the next inflation stage (quasi-static, no physical time: its "
                  "stages.NAME.membrane.converged says whether it converged)"));
  }
  R2I2_CALL(write_history(sm, "seal.formations", (const char *const[]){"power_on", "power_off", "set"},
                          S->past_form, S->npast_form, (const double[]){S->t_form_on, S->t_power_off, S->t_set}));
  R2I2_CALL(write_history(sm, "seal.releases", (const char *const[]){"power_on", "released", "converged"},
                          S->past_rel, S->npast_rel,
                          (const double[]){S->t_release_on, S->t_released, S->t_rel_converged}));
  R2I2_CALL(r2i2_seal_width_write(S->width, scene));
  return 0;
}

static void seal_destroy(void **content)
{
  seal_content *S = *content;
  if (!S)
    return;
  free(S->pt);
  free(S->T_prev);
  free(S->tri_area);
  free(S->heater_area);
  free(S->past_form);
  free(S->past_rel);
  free(S->row);
  r2i2_seal_width_destroy(&S->width);
  r2i2_csv_close(&S->csv);
  free(S);
  *content = NULL;
}

/* Checkpoint at a stage boundary: every point's state, the last temperature, the
 * transition times, the width profiles and how far seal.csv got. The published fields
 * travel with the scene's store. */
static int seal_ckpt_write(r2i2_scene *scene, void *content, r2i2_ckpt_out *o)
{
  (void)scene;
  seal_content *S = content;
  long off = 0;
  R2I2_CALL(r2i2_csv_offset(S->csv, &off));
  R2I2_CALL(r2i2_ckpt_put_i64(o, S->n));
  R2I2_CALL(r2i2_ckpt_put(o, S->pt, (size_t)S->n * sizeof *S->pt));
  R2I2_CALL(r2i2_ckpt_put_doubles(o, S->T_prev, (size_t)S->n));
  double v[11] = {S->have_T,        S->t_form_on,        S->t_power_off,   S->t_set,
                  S->t_release_on,  S->t_released,       S->nbonded_peak,  S->coupled_release,
                  S->t_rel_converged, S->rel_by_membrane, S->rel_by_peel};
  R2I2_CALL(r2i2_ckpt_put(o, v, sizeof v));
  R2I2_CALL(r2i2_ckpt_put_i64(o, S->npast_form));
  R2I2_CALL(r2i2_ckpt_put_doubles(o, S->past_form, 3 * (size_t)S->npast_form));
  R2I2_CALL(r2i2_ckpt_put_i64(o, S->npast_rel));
  R2I2_CALL(r2i2_ckpt_put_doubles(o, S->past_rel, 3 * (size_t)S->npast_rel));
  R2I2_CALL(r2i2_ckpt_put_i64(o, off));
  return r2i2_seal_width_save(S->width, o);
}

/* The kept formations or releases of a checkpoint, into a fresh content's empty list. */
static int read_past(r2i2_ckpt_in *in, double **a, int *n, int *cap, const char *what)
{
  int64_t k;
  R2I2_CALL(r2i2_ckpt_get_i64(in, &k, what));
  R2I2_CHECK(k >= 0 && (uint64_t)k <= (in->len - in->pos) / (3 * sizeof(double)), R2I2_CASE,
             "checkpoint '%s': %lld entries in %s", in->file, (long long)k, what);
  double none;
  if (k == 0)
    return r2i2_ckpt_get_doubles(in, &none, 0, what);
  double *g = realloc(*a, 3 * (size_t)k * sizeof *g);
  R2I2_CHECK(g, R2I2_MEMORY, "cannot read %lld seal transitions", (long long)k);
  *a = g;
  *n = *cap = (int)k;
  return r2i2_ckpt_get_doubles(in, g, 3 * (size_t)k, what);
}

static int seal_ckpt_read(r2i2_scene *scene, void *content, r2i2_ckpt_in *in)
{
  seal_content *S = content;
  int64_t n, off;
  R2I2_CALL(r2i2_ckpt_get_i64(in, &n, "the seal"));
  R2I2_CHECK(n == S->n, R2I2_CASE, "checkpoint '%s': the seal has %lld points, this mesh %d", in->file, (long long)n,
             S->n);
  R2I2_CALL(r2i2_ckpt_get(in, S->pt, (size_t)S->n * sizeof *S->pt, "the seal points"));
  R2I2_CALL(r2i2_ckpt_get_doubles(in, S->T_prev, (size_t)S->n, "the seal temperatures"));
  double v[11];
  R2I2_CALL(r2i2_ckpt_get(in, v, sizeof v, "the seal times"));
  S->have_T = (int)v[0];
  S->t_form_on = v[1];
  S->t_power_off = v[2];
  S->t_set = v[3];
  S->t_release_on = v[4];
  S->t_released = v[5];
  S->nbonded_peak = (int)v[6];
  S->coupled_release = (int)v[7];
  S->t_rel_converged = v[8];
  S->rel_by_membrane = (int)v[9];
  S->rel_by_peel = (int)v[10];
  R2I2_CALL(read_past(in, &S->past_form, &S->npast_form, &S->cap_form, "the seal's formations"));
  R2I2_CALL(read_past(in, &S->past_rel, &S->npast_rel, &S->cap_rel, "the seal's releases"));
  R2I2_CALL(r2i2_ckpt_get_i64(in, &off, "the seal CSV"));
  char from[1200];
  R2I2_CALL(r2i2_csv_resume(S->csv, r2i2_scene_restart_path(scene, "seal.csv", from, sizeof from), (long)off));
  return r2i2_seal_width_load(S->width, in);
}

const r2i2_physics_ops r2i2_seal_ops = {
    .name = "seal",
    .summary = "bond formation and the temperature-dependent cohesive seal",
    .plan = r2i2_seal_plan,
    .setup = seal_setup,
    .advance = seal_advance,
    .write = seal_write,
    .destroy = seal_destroy,
    .stage_end = seal_stage_end,
    .checkpoint_write = seal_ckpt_write,
    .checkpoint_read = seal_ckpt_read,
};
