#include "opt/inverse.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <sys/file.h>
#include <signal.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "case/case.h"
#include "case/reader.h"
#include "core/error.h"
#include "core/units.h"
#include "io/summary.h"
#include "io/tree.h"
#include "opt/basinhop.h"
#include "opt/surface.h"
#include "plot/plot.h"
#include "scene/scene.h"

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

/* ---- reading the inverse section ---- */

/* "<number> [unit]" of any dimension: SI value, dimension, unit text and its scale. */
static int read_value(r2i2_node *map, const char *key, const char *path, int required, double *si, r2i2_dim *dim,
                      char *unit, size_t nunit, double *scale, double *offset, int *found)
{
  r2i2_node *node = r2i2_node_get(map, key);
  if (found)
    *found = node != NULL;
  if (!node) {
    if (required)
      return r2i2_reader_fail(map, path, "missing; expected a number with a unit, e.g. \"14 mm\"");
    return 0;
  }
  if (node->kind != R2I2_NODE_SCALAR)
    return r2i2_reader_fail(node, path, "expected a number with a unit, e.g. \"14 mm\"");
  char *end = NULL;
  double v = strtod(node->text, &end);
  if (end == node->text || !isfinite(v))
    return r2i2_reader_fail(node, path, "\"%s\" is not a number with a unit (e.g. \"14 mm\")", node->text);
  while (*end == ' ')
    ++end;
  double s = 1, o = 0;
  r2i2_dim d = {{0}};
  if (*end && r2i2_unit_parse(end, &s, &o, &d) < 0)
    return r2i2_reader_context(node, path, R2I2_UNIT);
  if (si)
    *si = v * s + o;
  if (dim)
    *dim = d;
  if (unit)
    snprintf(unit, nunit, "%s", end);
  if (scale)
    *scale = s;
  if (offset)
    *offset = o;
  return 0;
}

static int same_dim(r2i2_dim a, r2i2_dim b) { return memcmp(&a, &b, sizeof a) == 0; }

static int find_var(const inv_spec *sp, const char *name)
{
  for (int i = 0; i < sp->nvars; ++i)
    if (!strcmp(sp->vars[i].name, name))
      return i;
  return -1;
}

static int read_variable(r2i2_tree *tree, r2i2_node *v, const char *path, inv_spec *sp)
{
  R2I2_CALL(r2i2_reader_expect_map(v, path));
  inv_var *x = &sp->vars[sp->nvars];
  memset(x, 0, sizeof *x);
  x->tied = -1;
  char sub[400];
  snprintf(sub, sizeof sub, "%s.name", path);
  R2I2_CALL(r2i2_read_string(v, "name", sub, R2I2_REQUIRED, x->name, sizeof x->name, NULL));
  if (find_var(sp, x->name) >= 0)
    return r2i2_reader_fail(v, sub, "variable name '%s' is used twice", x->name);
  snprintf(sub, sizeof sub, "%s.key", path);
  R2I2_CALL(r2i2_read_string(v, "key", sub, R2I2_REQUIRED, x->key, sizeof x->key, NULL));
  r2i2_node *target = r2i2_tree_find(tree, x->key);
  if (!target || target->kind != R2I2_NODE_SCALAR)
    return r2i2_reader_fail(r2i2_node_get(v, "key"), sub,
                            "'%s' is not a value of the case; expected the path of a number in case.yaml, "
                            "e.g. geometry.heaters[0].span[0]", x->key);
  for (int i = 0; i < sp->nvars; ++i)
    if (!strcmp(sp->vars[i].key, x->key))
      return r2i2_reader_fail(r2i2_node_get(v, "key"), sub, "'%s' is already the key of variable '%s'", x->key,
                              sp->vars[i].name);
  char eq[64] = "";
  int tied = 0;
  snprintf(sub, sizeof sub, "%s.equals", path);
  R2I2_CALL(r2i2_read_string(v, "equals", sub, R2I2_OPTIONAL, eq, sizeof eq, &tied));
  if (tied) {
    int j = find_var(sp, eq);
    if (j < 0)
      return r2i2_reader_fail(r2i2_node_get(v, "equals"), sub,
                              "'%s' is not a variable listed before this one (ties name a free variable)", eq);
    if (sp->vars[j].tied >= 0)
      return r2i2_reader_fail(r2i2_node_get(v, "equals"), sub,
                              "'%s' is itself tied to '%s'; tie to the free variable directly", eq,
                              sp->vars[sp->vars[j].tied].name);
    x->tied = j;
    x->scale = 1;
    snprintf(sub, sizeof sub, "%s.scale", path);
    r2i2_reader rd = {tree, NULL};
    R2I2_CALL(r2i2_read_quantity(&rd, v, "scale", sub, R2I2_Q_DIMENSIONLESS, R2I2_ANY, R2I2_OPTIONAL, &x->scale,
                                 NULL));
    int found = 0;
    snprintf(sub, sizeof sub, "%s.offset", path);
    r2i2_dim d;
    R2I2_CALL(read_value(v, "offset", sub, R2I2_OPTIONAL, &x->offset, &d, x->unit, sizeof x->unit, &x->unit_scale,
                         &x->unit_offset, &found));
    x->dim = sp->vars[j].dim;
    if (found && x->offset != 0 && !same_dim(d, x->dim))
      return r2i2_reader_fail(r2i2_node_get(v, "offset"), sub, "the offset's unit '%s' is not that of '%s' ('%s')",
                              x->unit, eq, sp->vars[j].unit);
    memcpy(x->unit, sp->vars[j].unit, sizeof x->unit);
    x->unit_scale = sp->vars[j].unit_scale;
    x->unit_offset = sp->vars[j].unit_offset;
    R2I2_CALL(r2i2_reader_close_map(v, path, (const char *const[]){"name", "key", "equals", "scale", "offset", NULL}));
  } else {
    if (sp->nfree == R2I2_OPT_MAX_VARS)
      return r2i2_reader_fail(v, path, "more than %d free variables", R2I2_OPT_MAX_VARS);
    r2i2_dim d;
    char u[32];
    snprintf(sub, sizeof sub, "%s.lower", path);
    R2I2_CALL(read_value(v, "lower", sub, R2I2_REQUIRED, &x->lower, &x->dim, x->unit, sizeof x->unit, &x->unit_scale,
                         &x->unit_offset, NULL));
    snprintf(sub, sizeof sub, "%s.upper", path);
    R2I2_CALL(read_value(v, "upper", sub, R2I2_REQUIRED, &x->upper, &d, u, sizeof u, NULL, NULL, NULL));
    if (!same_dim(d, x->dim))
      return r2i2_reader_fail(r2i2_node_get(v, "upper"), sub, "unit '%s' is not that of lower ('%s')", u, x->unit);
    if (!(x->upper > x->lower))
      return r2i2_reader_fail(r2i2_node_get(v, "upper"), sub, "upper must be greater than lower (%s)",
                              r2i2_node_get(v, "lower")->text);
    int found = 0;
    x->start = 0.5 * (x->lower + x->upper);
    snprintf(sub, sizeof sub, "%s.start", path);
    R2I2_CALL(read_value(v, "start", sub, R2I2_OPTIONAL, &x->start, &d, u, sizeof u, NULL, NULL, &found));
    if (found && (!same_dim(d, x->dim) || x->start < x->lower || x->start > x->upper))
      return r2i2_reader_fail(r2i2_node_get(v, "start"), sub, "expected a value between lower and upper (%s to %s)",
                              r2i2_node_get(v, "lower")->text, r2i2_node_get(v, "upper")->text);
    x->resolution = (x->upper - x->lower) * 1e-4;
    snprintf(sub, sizeof sub, "%s.resolution", path);
    R2I2_CALL(read_value(v, "resolution", sub, R2I2_OPTIONAL, &x->resolution, &d, u, sizeof u, NULL, NULL, &found));
    if (found && (!same_dim(d, x->dim) || !(x->resolution > 0) || x->resolution > 0.5 * (x->upper - x->lower)))
      return r2i2_reader_fail(r2i2_node_get(v, "resolution"), sub,
                              "expected a positive value in the unit of lower, at most half of upper - lower");
    snprintf(sub, sizeof sub, "%s.shared", path);
    R2I2_CALL(r2i2_read_bool(v, "shared", sub, R2I2_OPTIONAL, &x->shared, NULL));
    sp->nshared += x->shared;
    R2I2_CALL(r2i2_reader_close_map(v, path, (const char *const[]){"name", "key", "lower", "upper", "start",
                                                                    "resolution", "shared", NULL}));
    sp->free_var[sp->nfree++] = sp->nvars;
  }
  sp->nvars++;
  return 0;
}

/* targets[i].start: {VARIABLE: value, ...} for free variables (a warm start, e.g. from a
 * scan); the others start at their variable's start. */
static int read_target_start(r2i2_node *t, const char *path, const inv_spec *sp, inv_target *tg)
{
  for (int k = 0; k < sp->nfree; ++k)
    tg->start[k] = sp->vars[sp->free_var[k]].start;
  char sub[120];
  snprintf(sub, sizeof sub, "%s.start", path);
  r2i2_node *s = r2i2_node_get(t, "start");
  if (!s)
    return 0;
  R2I2_CALL(r2i2_reader_expect_map(s, sub));
  for (int i = 0; i < s->n; ++i) {
    char k[300];
    snprintf(k, sizeof k, "%s.%s", sub, s->keys[i]);
    int j = find_var(sp, s->keys[i]), f = -1;
    for (int q = 0; q < sp->nfree; ++q)
      if (sp->free_var[q] == j)
        f = q;
    if (f < 0)
      return r2i2_reader_fail(s->items[i], k, "'%s' is not a free variable (a start is given for variables with "
                              "bounds)", s->keys[i]);
    const inv_var *v = &sp->vars[j];
    if (v->shared)
      return r2i2_reader_fail(s->items[i], k, "'%s' is shared by every target: its start is the variable's start",
                              s->keys[i]);
    double x = 0;
    r2i2_dim d;
    char u[32];
    R2I2_CALL(read_value(s, s->keys[i], k, R2I2_REQUIRED, &x, &d, u, sizeof u, NULL, NULL, NULL));
    if (!same_dim(d, v->dim) || x < v->lower || x > v->upper)
      return r2i2_reader_fail(s->items[i], k, "expected a value between the bounds of '%s' (%.6g to %.6g %s)",
                              v->name, (v->lower - v->unit_offset) / v->unit_scale,
                              (v->upper - v->unit_offset) / v->unit_scale, v->unit);
    tg->start[f] = x;
  }
  tg->own_start = 1;
  return 0;
}

/* targets[i].surface: {fields: PATH} or {cylinder: RADIUS, axis_x: X} */
static int read_target_surface(r2i2_reader *rd, r2i2_node *t, const char *path, inv_target *tg)
{
  char sub[120];
  snprintf(sub, sizeof sub, "%s.surface", path);
  r2i2_node *s = r2i2_node_get(t, "surface");
  if (!s)
    return r2i2_reader_fail(t, sub, "missing; objective surface needs a target surface: {fields: run/fields.h5} "
                            "or {cylinder: 80 mm}");
  R2I2_CALL(r2i2_reader_expect_map(s, sub));
  int hf = 0, hc = 0;
  char k[160];
  snprintf(k, sizeof k, "%s.fields", sub);
  R2I2_CALL(r2i2_read_string(s, "fields", k, R2I2_OPTIONAL, tg->fields, sizeof tg->fields, &hf));
  snprintf(k, sizeof k, "%s.cylinder", sub);
  R2I2_CALL(r2i2_read_quantity(rd, s, "cylinder", k, R2I2_Q_LENGTH, R2I2_ANY, R2I2_OPTIONAL, &tg->radius, &hc));
  if (hf == hc)
    return r2i2_reader_fail(s, sub, "expected exactly one of fields (a run's fields.h5) and cylinder (a signed "
                            "radius, e.g. 80 mm)");
  if (hc && !(fabs(tg->radius) > 0))
    return r2i2_reader_fail(r2i2_node_get(s, "cylinder"), k, "a radius must not be 0 (a flat target is a large radius)");
  tg->cylinder = hc;
  snprintf(k, sizeof k, "%s.axis_x", sub);
  int ha = 0;
  R2I2_CALL(r2i2_read_quantity(rd, s, "axis_x", k, R2I2_Q_LENGTH, R2I2_ANY, R2I2_OPTIONAL, &tg->axis_x, &ha));
  if (ha && !hc)
    return r2i2_reader_fail(r2i2_node_get(s, "axis_x"), k, "only with cylinder");
  R2I2_CALL(r2i2_reader_close_map(s, sub, (const char *const[]){"fields", "cylinder", "axis_x", NULL}));
  return 0;
}

static int read_spec(r2i2_tree *tree, inv_spec *sp)
{
  memset(sp, 0, sizeof *sp);
  r2i2_node *root = r2i2_tree_root(tree);
  r2i2_node *inv = r2i2_node_get(root, "inverse");
  if (!inv)
    return r2i2_reader_fail(root, "inverse", "missing: `r2i2 inverse` needs an inverse section (variables, targets, "
                            "optimizer; see docs/inverse.md)");
  R2I2_CALL(r2i2_reader_expect_map(inv, "inverse"));
  r2i2_reader rd = {tree, NULL};
  int found = 0;
  R2I2_CALL(r2i2_read_enum(inv, "objective", "inverse.objective", R2I2_OPTIONAL,
                           (const char *const[]){"angle", "surface", NULL}, &sp->objective, &found));
  sp->align = 1;
  sp->grid[0] = 24;
  sp->grid[1] = 8;
  r2i2_node *sf = r2i2_node_get(inv, "surface");
  if (sf && sp->objective != INV_OBJ_SURFACE)
    return r2i2_reader_fail(sf, "inverse.surface", "only with objective: surface");
  if (sf) {
    R2I2_CALL(r2i2_reader_expect_map(sf, "inverse.surface"));
    int al = 0;
    R2I2_CALL(r2i2_read_enum(sf, "align", "inverse.surface.align", R2I2_OPTIONAL,
                             (const char *const[]){"rotation", "none", NULL}, &al, &found));
    sp->align = al == 0;
    r2i2_node *g = r2i2_node_get(sf, "grid");
    if (g) {
      int ok = g->kind == R2I2_NODE_SEQ && g->n == 2;
      for (int k = 0; ok && k < 2; ++k) {
        char *end = NULL;
        long v = g->items[k]->kind == R2I2_NODE_SCALAR ? strtol(g->items[k]->text, &end, 10) : 0;
        ok = end && *end == 0 && v >= 2 && v <= 1000;
        sp->grid[k] = (int)v;
      }
      if (!ok)
        return r2i2_reader_fail(g, "inverse.surface.grid", "expected [nx, ny], two integers from 2 to 1000");
    }
    R2I2_CALL(r2i2_reader_close_map(sf, "inverse.surface", (const char *const[]){"grid", "align", NULL}));
  }

  r2i2_node *vars = r2i2_node_get(inv, "variables");
  if (!vars)
    return r2i2_reader_fail(inv, "inverse.variables", "missing; expected a list of design variables");
  R2I2_CALL(r2i2_reader_expect_seq(vars, "inverse.variables"));
  if (vars->n < 1 || vars->n > INV_MAX_VARS)
    return r2i2_reader_fail(vars, "inverse.variables", "expected 1 to %d variables, got %d", INV_MAX_VARS, vars->n);
  for (int i = 0; i < vars->n; ++i) {
    char path[64];
    snprintf(path, sizeof path, "inverse.variables[%d]", i);
    R2I2_CALL(read_variable(tree, vars->items[i], path, sp));
  }
  if (sp->nfree == 0)
    return r2i2_reader_fail(vars, "inverse.variables", "every variable is tied; at least one must have bounds");

  r2i2_node *tg = r2i2_node_get(inv, "targets");
  if (!tg)
    return r2i2_reader_fail(inv, "inverse.targets", "missing; expected a list of {name, angle}");
  R2I2_CALL(r2i2_reader_expect_seq(tg, "inverse.targets"));
  if (tg->n < 1 || tg->n > INV_MAX_TARGETS)
    return r2i2_reader_fail(tg, "inverse.targets", "expected 1 to %d targets, got %d", INV_MAX_TARGETS, tg->n);
  for (int i = 0; i < tg->n; ++i) {
    char path[64], sub[80];
    snprintf(path, sizeof path, "inverse.targets[%d]", i);
    R2I2_CALL(r2i2_reader_expect_map(tg->items[i], path));
    inv_target *t = &sp->targets[sp->ntargets];
    snprintf(sub, sizeof sub, "%s.name", path);
    R2I2_CALL(r2i2_read_string(tg->items[i], "name", sub, R2I2_REQUIRED, t->name, sizeof t->name, NULL));
    for (const char *c = t->name; *c; ++c)
      if (!(*c == '-' || *c == '_' || (*c >= '0' && *c <= '9') || (*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z')))
        return r2i2_reader_fail(r2i2_node_get(tg->items[i], "name"), sub,
                                "'%s': a target name is a folder name: letters, digits, '-' and '_' only", t->name);
    for (int j = 0; j < sp->ntargets; ++j)
      if (!strcmp(sp->targets[j].name, t->name))
        return r2i2_reader_fail(r2i2_node_get(tg->items[i], "name"), sub, "target name '%s' is used twice", t->name);
    R2I2_CALL(read_target_start(tg->items[i], path, sp, t));
    if (sp->objective == INV_OBJ_ANGLE) {
      snprintf(sub, sizeof sub, "%s.angle", path);
      double rad = 0;
      R2I2_CALL(r2i2_read_quantity(&rd, tg->items[i], "angle", sub, R2I2_Q_ANGLE, (r2i2_range){0, 2 * M_PI, 0, 0},
                                   R2I2_REQUIRED, &rad, NULL));
      t->angle = rad * 180 / M_PI;
      R2I2_CALL(r2i2_reader_close_map(tg->items[i], path, (const char *const[]){"name", "angle", "start", NULL}));
    } else {
      R2I2_CALL(read_target_surface(&rd, tg->items[i], path, t));
      R2I2_CALL(r2i2_reader_close_map(tg->items[i], path, (const char *const[]){"name", "surface", "start", NULL}));
    }
    sp->ntargets++;
  }
  if (sp->nshared > 0) {
    int n = sp->nshared + sp->ntargets * (sp->nfree - sp->nshared);
    if (n > R2I2_OPT_MAX_VARS)
      return r2i2_reader_fail(vars, "inverse.variables",
                              "the joint search (shared variables) has %d shared + %d targets x %d own = %d "
                              "variables; at most %d", sp->nshared, sp->ntargets, sp->nfree - sp->nshared, n,
                              R2I2_OPT_MAX_VARS);
    if (sp->objective == INV_OBJ_SURFACE)
      return r2i2_reader_fail(vars, "inverse.variables", "shared variables are for objective angle (several "
                              "targets); the surface objective has one target");
  }
  if (sp->objective == INV_OBJ_SURFACE && sp->ntargets != 1)
    return r2i2_reader_fail(tg, "inverse.targets",
                            "objective surface takes one target (the evaluation cache holds one misfit per "
                            "design), got %d; design each target surface in its own case", sp->ntargets);
  snprintf(sp->measure, sizeof sp->measure, "membrane.bend_angle.included");
  R2I2_CALL(r2i2_read_string(inv, "measure", "inverse.measure", R2I2_OPTIONAL, sp->measure, sizeof sp->measure, &found));
  if (found && sp->objective == INV_OBJ_SURFACE)
    return r2i2_reader_fail(r2i2_node_get(inv, "measure"), "inverse.measure",
                            "objective surface measures the normal misfit; measure is for objective angle");
  if (sp->objective == INV_OBJ_SURFACE)
    snprintf(sp->measure, sizeof sp->measure, "surface.normal_misfit");
  if (found && strcmp(sp->measure, "membrane.bend_angle.included") && strcmp(sp->measure, "membrane.bend_angle.deflection"))
    return r2i2_reader_fail(r2i2_node_get(inv, "measure"), "inverse.measure",
                            "'%s': expected membrane.bend_angle.included or membrane.bend_angle.deflection", sp->measure);

  r2i2_opt_settings *s = &sp->opt;
  r2i2_opt_settings_default(s);
  s->hops = 3;
  s->budget = 10;
  s->temperature = 25;
  s->step = 0.2;
  sp->tolerance = 1;
  sp->jobs = 2;
  r2i2_node *op = r2i2_node_get(inv, "optimizer");
  if (op) {
    R2I2_CALL(r2i2_reader_expect_map(op, "inverse.optimizer"));
    long v = 0;
    R2I2_CALL(r2i2_read_int(op, "seed", "inverse.optimizer.seed", R2I2_OPTIONAL, 0, 4294967295L, &v, &found));
    if (found)
      s->seed = (unsigned long)v;
    R2I2_CALL(r2i2_read_int(op, "hops", "inverse.optimizer.hops", R2I2_OPTIONAL, 0, 10000, &v, &found));
    if (found)
      s->hops = (int)v;
    R2I2_CALL(r2i2_read_int(op, "budget", "inverse.optimizer.budget", R2I2_OPTIONAL, 1, 100000, &v, &found));
    if (found)
      s->budget = (int)v;
    R2I2_CALL(r2i2_read_int(op, "local_iterations", "inverse.optimizer.local_iterations", R2I2_OPTIONAL, 1, 10000, &v,
                            &found));
    if (found)
      s->local_iterations = (int)v;
    R2I2_CALL(r2i2_read_int(op, "jobs", "inverse.optimizer.jobs", R2I2_OPTIONAL, 1, 256, &v, &found));
    if (found)
      sp->jobs = (int)v;
    R2I2_CALL(r2i2_read_quantity(&rd, op, "step", "inverse.optimizer.step", R2I2_Q_DIMENSIONLESS,
                                 (r2i2_range){0, 1, 1, 0}, R2I2_OPTIONAL, &s->step, NULL));
    R2I2_CALL(r2i2_read_quantity(&rd, op, "temperature", "inverse.optimizer.temperature", R2I2_Q_DIMENSIONLESS,
                                 R2I2_POSITIVE, R2I2_OPTIONAL, &s->temperature, NULL));
    R2I2_CALL(r2i2_read_quantity(&rd, op, "target_accept", "inverse.optimizer.target_accept", R2I2_Q_DIMENSIONLESS,
                                 (r2i2_range){0, 1, 1, 1}, R2I2_OPTIONAL, &s->target_accept, NULL));
    double tol = sp->tolerance * M_PI / 180;
    R2I2_CALL(r2i2_read_quantity(&rd, op, "tolerance", "inverse.optimizer.tolerance", R2I2_Q_ANGLE, R2I2_NONNEG,
                                 R2I2_OPTIONAL, &tol, NULL));
    sp->tolerance = tol * 180 / M_PI;
    R2I2_CALL(r2i2_reader_close_map(op, "inverse.optimizer",
                                    (const char *const[]){"seed", "hops", "step", "temperature", "budget", "tolerance",
                                                          "jobs", "local_iterations", "target_accept", NULL}));
  }
  s->ftol = sp->tolerance * sp->tolerance;
  R2I2_CALL(r2i2_reader_close_map(inv, "inverse",
                                  (const char *const[]){"variables", "targets", "measure", "objective", "surface", "optimizer",
                                                        NULL}));
  return 0;
}

/* ---- designs as overrides ---- */

/* Full variable vector (SI) from the free ones. */
static void expand(const inv_spec *sp, const double *xf, double *x)
{
  for (int k = 0; k < sp->nfree; ++k)
    x[sp->free_var[k]] = xf[k];
  for (int i = 0; i < sp->nvars; ++i)
    if (sp->vars[i].tied >= 0)
      x[i] = sp->vars[i].scale * x[sp->vars[i].tied] + sp->vars[i].offset;
}

typedef struct {
  int n;
  const char *sets[INV_MAX_SETS + INV_MAX_VARS];
  char text[INV_MAX_VARS][400];
} inv_sets;

static void design_sets(const inv_ctx *ic, const double *xf, inv_sets *out)
{
  const inv_spec *sp = ic->spec;
  double x[INV_MAX_VARS];
  expand(sp, xf, x);
  out->n = 0;
  for (int i = 0; i < ic->o->nsets && i < INV_MAX_SETS; ++i)
    out->sets[out->n++] = ic->o->sets[i];
  for (int i = 0; i < sp->nvars; ++i) {
    const inv_var *v = &sp->vars[i];
    double user = v->unit_scale != 0 ? (x[i] - v->unit_offset) / v->unit_scale : x[i];
    snprintf(out->text[i], sizeof out->text[i], "%s=%.10g%s%s", v->key, user, *v->unit ? " " : "", v->unit);
    out->sets[out->n++] = out->text[i];
  }
}

/* ---- files and folders ---- */
static int mkdir_p(const char *path)
{
  if (mkdir(path, 0777) == 0 || errno == EEXIST)
    return 0;
  R2I2_FAIL(R2I2_IO, "cannot create folder '%s': %s", path, strerror(errno));
}

static int rm_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
  (void)st;
  (void)flag;
  (void)ftw;
  return remove(path);
}

static void rm_tree(const char *path) { nftw(path, rm_entry, 16, FTW_DEPTH | FTW_PHYS); }

/* ---- one evaluation: the case run with the design, in its own process ---- */
typedef struct {
  const inv_ctx *ic;
  const char *label;        /* target name or "start" */
  int count;
  r2i2_opt_cache *cache;    /* the target's cache, to wait for another target's run */
} inv_eval_ctx;

static pid_t start_run(const inv_ctx *ic, const double *xf, const char *run_dir)
{
  fflush(NULL);
  pid_t pid = fork();
  if (pid != 0)
    return pid;
  inv_sets s;
  design_sets(ic, xf, &s);
  r2i2_log *log = NULL;
  r2i2_case *c = NULL;
  int rc = r2i2_log_create(R2I2_LOG_WARN, &log);
  if (rc == 0)
    rc = mkdir_p(run_dir);
  if (rc == 0)
    rc = r2i2_case_load(ic->case_dir, s.n, s.sets, log, &c);
  if (rc == 0 && ic->spec->objective == INV_OBJ_SURFACE)
    c->outputs[R2I2_OUT_SHAPE] = 1; /* the mid-surface, in fields.h5 */
  if (rc == 0) {
    r2i2_run_opts ro = {.stop = ic->o->stop, .results_parent = run_dir};
    r2i2_run_report rr;
    rc = r2i2_scene_run(c, log, &ro, &rr);
  }
  if (rc < 0) {
    fprintf(stderr, "r2i2: inverse evaluation (%s): ", run_dir);
    r2i2_error_print(stderr, 0);
  }
  r2i2_case_destroy(&c);
  r2i2_log_destroy(&log);
  fflush(NULL);
  _exit(rc < 0 ? r2i2_code_exit_status(rc) : 0);
}

/* The measured angle (deg) of a finished run, NAN if the run failed; the run's
 * summary is kept as runs/NAME.json and the rest of its results removed. */
static int finish_run(const inv_ctx *ic, const char *run_dir, int status, double *angle)
{
  *angle = NAN;
  R2I2_CHECK(!(ic->o->stop && *ic->o->stop), R2I2_INTERRUPT,
             "inverse design interrupted: the evaluations done are kept in %s/cache and a rerun reuses them", ic->out);
  char path[1400], keep[1400];
  snprintf(path, sizeof path, "%s/results/summary.json", run_dir);
  snprintf(keep, sizeof keep, "%s.json", run_dir);
  r2i2_scalar_list l = {0, NULL};
  if (status == 0 && r2i2_summary_read_scalars(path, &l) == 0) {
    const r2i2_scalar *s = r2i2_scalar_find(&l, ic->spec->measure);
    if (ic->spec->objective == INV_OBJ_SURFACE) {
      char h5[1400];
      snprintf(h5, sizeof h5, "%s/results/fields.h5", run_dir);
      r2i2_opt_midsurface m;
      int rc = r2i2_opt_midsurface_read(h5, &m);
      double *n = rc == 0 ? malloc((size_t)ic->spec->npts * 3 * sizeof *n) : NULL;
      if (rc == 0 && n)
        rc = r2i2_opt_midsurface_normals(&m, ic->spec->npts, ic->spec->pts, n, h5);
      if (rc == 0 && n)
        *angle = r2i2_opt_normal_misfit(ic->spec->npts, n, ic->spec->target_normals, ic->spec->align, NULL);
      if (rc < 0) {
        fprintf(stderr, "r2i2: inverse evaluation (%s): ", run_dir);
        r2i2_error_print(stderr, 0);
      }
      free(n);
      r2i2_opt_midsurface_free(&m);
    } else if (s && isfinite(s->value) && !strcmp(s->unit, "deg"))
      *angle = s->value;
    rename(path, keep);
  }
  r2i2_error_clear();
  r2i2_scalar_list_free(&l);
  if (!isfinite(*angle))
    fprintf(stderr, "r2i2: inverse: evaluation %s gave no %s (exit %d); counted as failed, see its run.log\n",
            run_dir, ic->spec->measure, status);
  else
    rm_tree(run_dir);
  return 0;
}

static int wait_status(pid_t pid, int *status)
{
  int ws = 0;
  pid_t r;
  do
    r = waitpid(pid, &ws, 0);
  while (r < 0 && errno == EINTR);
  R2I2_CHECK(r == pid, R2I2_INTERNAL, "waiting for an evaluation: %s", strerror(errno));
  *status = WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + (WIFSIGNALED(ws) ? WTERMSIG(ws) : 0);
  return 0;
}

/* At most `jobs` membrane runs at once over all targets: a run holds an flock on one of
 * the files runs/slot-0 .. slot-(jobs-1) (released when it closes, or when it dies).
 * Targets that wait (for a slot or for another target's run) use no CPU, so every target
 * runs at once and the cores go to whichever has a design to run. */
static int take_slot(const inv_ctx *ic, int *fd)
{
  int jobs = ic->o->jobs > 0 ? ic->o->jobs : ic->spec->jobs;
  for (;;) {
    for (int i = 0; i < jobs; ++i) {
      char path[1400];
      snprintf(path, sizeof path, "%s/runs/slot-%d", ic->out, i);
      int f = open(path, O_CREAT | O_RDWR, 0666);
      R2I2_CHECK(f >= 0, R2I2_IO, "cannot open '%s': %s", path, strerror(errno));
      if (flock(f, LOCK_EX | LOCK_NB) == 0) {
        *fd = f;
        return 0;
      }
      close(f);
    }
    R2I2_CHECK(!(ic->o->stop && *ic->o->stop), R2I2_INTERRUPT, "inverse design interrupted");
    sleep(1);
  }
}

/* A design two targets ask for at once is run by one of them: the first creates
 * runs/claim-KEY with its process id, the other waits for the result to appear in its
 * cache (it rereads the claimant's file). A claim whose process has ended without a result
 * is taken over; claims left by an interrupted run are removed when the next one starts. */
static int wait_for_claim(inv_eval_ctx *e, int n, const double *xf, double *response, int *claimed, char *claim,
                          size_t nclaim)
{
  const inv_spec *sp = e->ic->spec;
  long key[R2I2_OPT_MAX_VARS];
  size_t len = (size_t)snprintf(claim, nclaim, "%s/runs/claim", e->ic->out);
  for (int k = 0; k < n; ++k) {
    const inv_var *v = &sp->vars[sp->free_var[k]];
    key[k] = lround((xf[k] - v->lower) / v->resolution);
    len += (size_t)snprintf(claim + len, len < nclaim ? nclaim - len : 0, "-%ld", key[k]);
  }
  *claimed = 0;
  for (int waited = 0;; ++waited) {
    FILE *f = fopen(claim, "wx");
    if (f) {
      fprintf(f, "%d\n", (int)getpid());
      fclose(f);
      *claimed = 1;
      return 0;
    }
    if (waited == 0)
      fprintf(stderr, "r2i2: inverse: %s waits for another target's run of the same design\n", e->label);
    int hit = r2i2_opt_cache_lookup(e->cache, key, response);
    R2I2_CALL(hit);
    if (hit)
      return 1;
    R2I2_CHECK(!(e->ic->o->stop && *e->ic->o->stop), R2I2_INTERRUPT, "inverse design interrupted");
    /* the claimant ended without a result: take the claim over */
    FILE *c = fopen(claim, "r");
    int owner = 0;
    if (c) {
      if (fscanf(c, "%d", &owner) != 1)
        owner = 0;
      fclose(c);
    }
    if (owner > 0 && kill((pid_t)owner, 0) != 0 && errno == ESRCH)
      remove(claim);
    sleep(1);
  }
}

static int eval_case(void *p, int n, const double *xf, double *response)
{
  inv_eval_ctx *e = p;
  char claim[1500];
  int claimed = 0;
  if (e->cache) {
    int got = wait_for_claim(e, n, xf, response, &claimed, claim, sizeof claim);
    R2I2_CALL(got);
    if (got == 1)
      return 0;
  }
  int slot = -1;
  R2I2_CALL(take_slot(e->ic, &slot));
  char run_dir[1400];
  snprintf(run_dir, sizeof run_dir, "%s/runs/%s-%03d-%d", e->ic->out, e->label, ++e->count, (int)getpid());
  pid_t pid = start_run(e->ic, xf, run_dir);
  if (pid <= 0)
    close(slot);
  R2I2_CHECK(pid > 0, R2I2_INTERNAL, "cannot start a process for an evaluation: %s", strerror(errno));
  int status = 0;
  int rc = wait_status(pid, &status);
  close(slot);
  R2I2_CALL(rc);
  /* the claim stays: the result reaches the cache file right after this returns */
  (void)claimed;
  return finish_run(e->ic, run_dir, status, response);
}

/* ---- the cache files ---- */

/* Merge every row of CASE/inverse/cache/ and CASE/inverse.partial/cache/ into
 * inverse.partial/cache/evaluations.csv (one row per key), removing the per-target files. */
static int merge_cache(const inv_ctx *ic, int nfree)
{
  char dirs[2][1250], merged[1300], tmp[1300];
  snprintf(dirs[0], sizeof dirs[0], "%s/cache", ic->final_dir);
  snprintf(dirs[1], sizeof dirs[1], "%s/cache", ic->out);
  snprintf(merged, sizeof merged, "%s/evaluations.csv", dirs[1]);
  snprintf(tmp, sizeof tmp, "%s/evaluations.csv.tmp", dirs[1]);
  R2I2_CALL(mkdir_p(dirs[1]));
  int cap = 256, nrows = 0, rc = 0;
  char **rows = calloc((size_t)cap, sizeof *rows);
  char (*files)[1600] = calloc(64, sizeof *files); /* names up to 255 bytes */
  int nfiles = 0;
  R2I2_CHECK_GOTO(rc, done, rows && files, R2I2_MEMORY, "cannot merge the evaluation cache");
  for (int d = 0; d < 2; ++d) {
    DIR *dir = opendir(dirs[d]);
    if (!dir)
      continue;
    struct dirent *de;
    while ((de = readdir(dir)) && nfiles < 64) {
      size_t len = strlen(de->d_name);
      if (len > 4 && !strcmp(de->d_name + len - 4, ".csv"))
        snprintf(files[nfiles++], sizeof files[0], "%.1250s/%.255s", dirs[d], de->d_name);
    }
    closedir(dir);
  }
  for (int f = 0; f < nfiles; ++f) {
    FILE *in = fopen(files[f], "r");
    if (!in)
      continue;
    char line[4096];
    while (fgets(line, sizeof line, in)) {
      size_t len = strlen(line);
      if (line[0] == '#' || len < 2 || line[len - 1] != '\n')
        continue;
      /* the key: up to the nfree-th comma */
      size_t klen = 0;
      for (int commas = 0; klen < len && commas < nfree; ++klen)
        commas += line[klen] == ',';
      int dup = 0;
      for (int r = 0; r < nrows && !dup; ++r)
        dup = !strncmp(rows[r], line, klen);
      if (dup)
        continue;
      if (nrows == cap) {
        char **p = realloc(rows, (size_t)(2 * cap) * sizeof *rows);
        if (!p) {
          fclose(in);
          R2I2_CHECK_GOTO(rc, done, 0, R2I2_MEMORY, "cannot merge the evaluation cache");
        }
        rows = p;
        cap *= 2;
      }
      rows[nrows] = strdup(line);
      if (!rows[nrows]) {
        fclose(in);
        R2I2_CHECK_GOTO(rc, done, 0, R2I2_MEMORY, "cannot merge the evaluation cache");
      }
      nrows++;
    }
    fclose(in);
  }
  FILE *out = fopen(tmp, "w");
  R2I2_CHECK_GOTO(rc, done, out, R2I2_IO, "cannot write '%s': %s", tmp, strerror(errno));
  fprintf(out, "# r2i2 inverse evaluation cache: %d design key(s) (integer steps of the resolution), %d value(s) (SI), "
          "the measured angle [deg]\n", nfree, nfree);
  for (int r = 0; r < nrows; ++r)
    fputs(rows[r], out);
  R2I2_CHECK_GOTO(rc, done, fclose(out) == 0 && rename(tmp, merged) == 0, R2I2_IO, "cannot write '%s'", merged);
  for (int f = 0; f < nfiles; ++f)
    if (strncmp(files[f], dirs[1], strlen(dirs[1])) == 0 && strcmp(files[f], merged) != 0)
      remove(files[f]);
done:
  for (int r = 0; rows && r < nrows; ++r)
    free(rows[r]);
  free(rows);
  free(files);
  return rc;
}

static void space_of(const inv_spec *sp, r2i2_opt_space *s)
{
  memset(s, 0, sizeof *s);
  s->n = sp->nfree;
  for (int k = 0; k < sp->nfree; ++k) {
    const inv_var *v = &sp->vars[sp->free_var[k]];
    s->lower[k] = v->lower;
    s->upper[k] = v->upper;
    s->start[k] = v->start;
    s->resolution[k] = v->resolution;
  }
}

/* The first local search of every target starts from the same simplex (start, and start
 * moved by the step in each variable, as gsl_multimin_fminimizer_set builds it): its
 * n + 1 vertices are evaluated here, side by side, before the targets are. */
static int evaluate_start(const inv_ctx *ic, r2i2_log *log)
{
  const inv_spec *sp = ic->spec;
  r2i2_opt_space s;
  space_of(sp, &s);
  char file[1500];
  snprintf(file, sizeof file, "%s/cache/evaluations.csv", ic->out);
  r2i2_opt_cache *cache = NULL;
  R2I2_CALL(r2i2_opt_cache_create(s.n, file, &cache));
  int nv = s.n + 1, rc = 0, running = 0, next = 0;
  double xs[R2I2_OPT_MAX_VARS + 1][R2I2_OPT_MAX_VARS];
  long keys[R2I2_OPT_MAX_VARS + 1][R2I2_OPT_MAX_VARS];
  pid_t pids[R2I2_OPT_MAX_VARS + 1] = {0};
  char dirs[R2I2_OPT_MAX_VARS + 1][1400];
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < s.n; ++i) {
      double range = s.upper[i] - s.lower[i], a = 2 * (s.start[i] - s.lower[i]) / range - 1;
      double u = asin(a < -1 ? -1 : a > 1 ? 1 : a) + (j == i + 1 ? (sp->opt.step < 1 ? sp->opt.step : 1) : 0);
      double x = s.lower[i] + range * 0.5 * (1 + sin(u));
      double q = s.resolution[i];
      long kmax = (long)floor(range / q * (1 + 1e-12)), k = lround((x - s.lower[i]) / q);
      keys[j][i] = k < 0 ? 0 : k > kmax ? kmax : k;
      xs[j][i] = fmin(s.lower[i] + (double)keys[j][i] * q, s.upper[i]);
    }
  int jobs = ic->o->jobs > 0 ? ic->o->jobs : sp->jobs;
  while (next < nv || running > 0) {
    while (running < jobs && next < nv) {
      int j = next++;
      double r;
      int hit = r2i2_opt_cache_lookup(cache, keys[j], &r);
      R2I2_CALL_GOTO(rc, done, hit);
      int dup = 0;
      for (int k = 0; k < j; ++k)
        dup |= !memcmp(keys[k], keys[j], sizeof keys[j]);
      if (hit || dup)
        continue;
      snprintf(dirs[j], sizeof dirs[j], "%s/runs/start-%d-%d", ic->out, j, (int)getpid());
      pids[j] = start_run(ic, xs[j], dirs[j]);
      R2I2_CHECK_GOTO(rc, done, pids[j] > 0, R2I2_INTERNAL, "cannot start an evaluation: %s", strerror(errno));
      running++;
      r2i2_log_info(log, "inverse: start simplex vertex %d of %d running", j + 1, nv);
    }
    for (int j = 0; j < nv && running > 0; ++j)
      if (pids[j] > 0) {
        int status = 0;
        double angle;
        R2I2_CALL_GOTO(rc, done, wait_status(pids[j], &status));
        pids[j] = 0;
        running--;
        R2I2_CALL_GOTO(rc, done, finish_run(ic, dirs[j], status, &angle));
        R2I2_CALL_GOTO(rc, done, r2i2_opt_cache_store(cache, keys[j], xs[j], angle));
        r2i2_log_info(log, "inverse: start simplex vertex %d: %s = %.4g %s", j + 1, sp->measure, angle,
                      sp->objective == INV_OBJ_SURFACE ? "deg^2" : "deg");
        break;
      }
  }
done:
  for (int j = 0; j < nv; ++j)
    if (pids[j] > 0) {
      int st;
      wait_status(pids[j], &st);
    }
  r2i2_opt_cache_destroy(&cache);
  return rc;
}

/* No target runs (before they start, after they end): every claim and slot file is
 * stale. */
static void remove_claims(const inv_ctx *ic)
{
  char dir[1300], path[1600];
  snprintf(dir, sizeof dir, "%s/runs", ic->out);
  DIR *d = opendir(dir);
  if (!d)
    return;
  struct dirent *de;
  while ((de = readdir(d)))
    if (!strncmp(de->d_name, "claim-", 6) || !strncmp(de->d_name, "slot-", 5)) {
      snprintf(path, sizeof path, "%s/%.255s", dir, de->d_name);
      remove(path);
    }
  closedir(d);
}

/* ---- one target, in its own process ---- */
static int write_target(const inv_ctx *ic, int t, const r2i2_opt_result *res)
{
  const inv_spec *sp = ic->spec;
  char path[1500];
  snprintf(path, sizeof path, "%s/targets/%s.csv", ic->out, sp->targets[t].name);
  FILE *f = fopen(path, "w");
  R2I2_CHECK(f, R2I2_IO, "cannot write '%s': %s", path, strerror(errno));
  /* first line: the result; then the history */
  fprintf(f, "result,%d,%d,%d,%s,%.17g,%.17g", res->evaluations, res->cache_hits, res->accepted,
          r2i2_opt_stop_name(res->stop), res->best_f, res->best_response);
  for (int k = 0; k < sp->nfree; ++k)
    fprintf(f, ",%.17g", res->best_x[k]);
  fputc('\n', f);
  for (int r = 0; r < res->nrecords; ++r) {
    const r2i2_opt_record *rec = &res->records[r];
    fprintf(f, "%d,%d,%d", rec->hop, rec->evaluation, rec->cached);
    for (int k = 0; k < sp->nfree; ++k)
      fprintf(f, ",%.17g", rec->x[k]);
    if (isfinite(rec->response))
      fprintf(f, ",%.17g,%.17g\n", rec->response, rec->f);
    else
      fprintf(f, ",nan,%.17g\n", rec->f);
  }
  R2I2_CHECK(fclose(f) == 0, R2I2_IO, "cannot write '%s'", path);
  return 0;
}

static void run_target(const inv_ctx *ic, int t)
{
  const inv_spec *sp = ic->spec;
  r2i2_opt_space s;
  space_of(sp, &s);
  for (int k = 0; k < sp->nfree; ++k)
    s.start[k] = sp->targets[t].start[k];
  r2i2_opt_settings set = sp->opt;
  set.progress = stderr;
  set.name = sp->targets[t].name;
  set.seed = sp->opt.seed + (unsigned long)t;
  /* angle: f = (theta - theta*)^2; surface: the response is the misfit itself */
  r2i2_opt_objective obj = {sp->objective == INV_OBJ_SURFACE ? 0 : sp->targets[t].angle,
                            sp->objective == INV_OBJ_SURFACE ? 0 : 1};
  inv_eval_ctx e = {ic, sp->targets[t].name, 0, NULL};
  char file[1500];
  snprintf(file, sizeof file, "%s/cache/%s.csv", ic->out, sp->targets[t].name);
  r2i2_opt_cache *cache = NULL;
  r2i2_opt_result res;
  memset(&res, 0, sizeof res);
  int rc = r2i2_opt_cache_create(s.n, file, &cache);
  snprintf(file, sizeof file, "%s/cache/evaluations.csv", ic->out);
  if (rc == 0)
    rc = r2i2_opt_cache_attach(cache, file);
  for (int k = 0; rc == 0 && k < sp->ntargets; ++k)
    if (k != t) {
      snprintf(file, sizeof file, "%s/cache/%s.csv", ic->out, sp->targets[k].name);
      rc = r2i2_opt_cache_attach(cache, file);
    }
  e.cache = cache;
  if (rc == 0)
    rc = r2i2_opt_basinhop(&s, &set, &obj, eval_case, &e, cache, &res);
  if (rc == 0)
    rc = write_target(ic, t, &res);
  if (rc < 0) {
    fprintf(stderr, "r2i2: inverse target '%s': ", sp->targets[t].name);
    r2i2_error_print(stderr, 0);
  }
  r2i2_opt_result_free(&res);
  r2i2_opt_cache_destroy(&cache);
  fflush(NULL);
  _exit(rc < 0 ? r2i2_code_exit_status(rc) : 0);
}

/* ---- outputs ---- */
typedef struct {
  int evaluations, hits, accepted;
  char stop[16];
  double f, angle;
  double x[R2I2_OPT_MAX_VARS];
  int nrec;
  double *call, *resp;      /* per record: index and angle */
} inv_outcome;

static int read_target(const inv_ctx *ic, int t, inv_outcome *oc, FILE *history)
{
  const inv_spec *sp = ic->spec;
  char path[1500], line[4096];
  snprintf(path, sizeof path, "%s/targets/%s.csv", ic->out, sp->targets[t].name);
  FILE *f = fopen(path, "r");
  R2I2_CHECK(f, R2I2_INTERNAL, "target '%s' wrote no result ('%s')", sp->targets[t].name, path);
  int rc = 0, cap = 0;
  memset(oc, 0, sizeof *oc);
  oc->angle = NAN;
  int ok = fgets(line, sizeof line, f) != NULL;
  char *p = line + 7, *end;
  ok = ok && !strncmp(line, "result,", 7);
  if (ok) {
    oc->evaluations = (int)strtol(p, &end, 10);
    oc->hits = (int)strtol(end + 1, &end, 10);
    oc->accepted = (int)strtol(end + 1, &end, 10);
    p = end + 1;
    size_t n = strcspn(p, ",");
    snprintf(oc->stop, sizeof oc->stop, "%.*s", (int)(n < 15 ? n : 15), p);
    oc->f = strtod(p + n + 1, &end);
    oc->angle = strtod(end + 1, &end);
    for (int k = 0; k < sp->nfree; ++k)
      oc->x[k] = strtod(end + 1, &end);
  }
  R2I2_CHECK_GOTO(rc, done, ok, R2I2_INTERNAL, "'%s': not a target result", path);
  while (fgets(line, sizeof line, f)) {
    if (oc->nrec == cap) {
      cap = cap ? 2 * cap : 64;
      double *a = realloc(oc->call, (size_t)cap * sizeof *a), *b = a ? realloc(oc->resp, (size_t)cap * sizeof *b) : NULL;
      if (a)
        oc->call = a;
      if (b)
        oc->resp = b;
      R2I2_CHECK_GOTO(rc, done, a && b, R2I2_MEMORY, "cannot read the history");
    }
    /* hop,evaluation,cached,x...,response,f */
    char *q = line;
    double vals[R2I2_OPT_MAX_VARS + 5];
    int nv = 0;
    while (nv < sp->nfree + 5) {
      vals[nv++] = strncmp(q, "nan", 3) == 0 ? NAN : strtod(q, &end);
      if (strncmp(q, "nan", 3) == 0)
        end = q + 3;
      if (*end != ',')
        break;
      q = end + 1;
    }
    oc->call[oc->nrec] = oc->nrec + 1;
    oc->resp[oc->nrec] = vals[3 + sp->nfree];
    oc->nrec++;
    fprintf(history, "%s,%d,%d,%d,%d", sp->targets[t].name, oc->nrec, (int)vals[0], (int)vals[1], (int)vals[2]);
    for (int k = 0; k < sp->nfree; ++k) {
      const inv_var *v = &sp->vars[sp->free_var[k]];
      fprintf(history, ",%.10g", (vals[3 + k] - v->unit_offset) / v->unit_scale);
    }
    fprintf(history, !isfinite(vals[3 + sp->nfree]) ? ",,%.6g\n" : sp->objective == INV_OBJ_SURFACE ? ",%.6g,%.6g\n" : ",%.6f,%.6g\n",
            isfinite(vals[3 + sp->nfree]) ? vals[3 + sp->nfree] : vals[4 + sp->nfree], vals[4 + sp->nfree]);
  }
done:
  fclose(f);
  return rc;
}

static void ring_path(FILE *f, const r2i2_ring *r)
{
  for (int i = 0; i < r->n; ++i)
    fprintf(f, "%s%.4f %.4f", i ? " L " : "M ", r->pts[i].x * 1e3 + 0.0, -r->pts[i].y * 1e3 + 0.0);
  fprintf(f, " Z");
}

int r2i2_inverse_write_svg(const char *path, const r2i2_region *r, const char *id, double margin)
{
  double lo[2], hi[2];
  r2i2_region_bbox(r, lo, hi);
  R2I2_CHECK(r->n > 0 && hi[0] > lo[0] && hi[1] > lo[1], R2I2_GEOMETRY, "the heater pattern for '%s' is empty", path);
  double x0 = (lo[0] - margin) * 1e3, y0 = (-hi[1] - margin) * 1e3;
  double w = (hi[0] - lo[0] + 2 * margin) * 1e3, h = (hi[1] - lo[1] + 2 * margin) * 1e3;
  FILE *f = fopen(path, "w");
  R2I2_CHECK(f, R2I2_IO, "cannot write '%s': %s", path, strerror(errno));
  fprintf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
             "<!-- r2i2 inverse: the designed heater pattern, to cut from the conductive fabric. mm, y up in the\n"
             "     actuator is y down here. Hairline red strokes (0.01 mm) for a vector cut. -->\n"
             "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"%.4fmm\" height=\"%.4fmm\" "
             "viewBox=\"%.4f %.4f %.4f %.4f\">\n",
          w, h, x0, y0, w, h);
  fprintf(f, "  <g id=\"%s\" fill=\"none\" stroke=\"#ff0000\" stroke-width=\"0.01\">\n", id);
  for (int p = 0; p < r->n; ++p) {
    fprintf(f, "    <path id=\"%s-%d\" d=\"", id, p + 1);
    ring_path(f, &r->polys[p].outer);
    for (int hl = 0; hl < r->polys[p].nholes; ++hl) {
      fputc(' ', f);
      ring_path(f, &r->polys[p].holes[hl]);
    }
    fprintf(f, "\"/>\n");
  }
  fprintf(f, "  </g>\n</svg>\n");
  R2I2_CHECK(fclose(f) == 0, R2I2_IO, "cannot write '%s'", path);
  return 0;
}

/* CASE/inverse.partial/designs/NAME/case.yaml: the case as written with the design's
 * overrides, without its inverse section. */
static int write_design_case(const inv_ctx *ic, const char *name, const double *xf)
{
  char path[1500];
  snprintf(path, sizeof path, "%s/case.yaml", ic->case_dir);
  r2i2_tree *tree = NULL;
  int rc = 0;
  R2I2_CALL(r2i2_tree_load(path, &tree));
  inv_sets s;
  design_sets(ic, xf, &s);
  for (int i = 0; i < s.n; ++i)
    R2I2_CALL_GOTO(rc, done, r2i2_tree_set(tree, s.sets[i]));
  snprintf(path, sizeof path, "%s/designs", ic->out);
  R2I2_CALL_GOTO(rc, done, mkdir_p(path));
  snprintf(path, sizeof path, "%s/designs/%s", ic->out, name);
  R2I2_CALL_GOTO(rc, done, mkdir_p(path));
  snprintf(path, sizeof path, "%s/designs/%s/case.yaml", ic->out, name);
  r2i2_node *root = r2i2_tree_root(tree);
  /* hide the inverse section from the emitter: move it last and shorten the map */
  int k = -1;
  for (int i = 0; i < root->n; ++i)
    if (!strcmp(root->keys[i], "inverse"))
      k = i;
  if (k >= 0) {
    char *key = root->keys[k];
    r2i2_node *item = root->items[k];
    int line = root->key_lines[k];
    for (int i = k; i + 1 < root->n; ++i) {
      root->keys[i] = root->keys[i + 1];
      root->items[i] = root->items[i + 1];
      root->key_lines[i] = root->key_lines[i + 1];
    }
    root->keys[root->n - 1] = key;
    root->items[root->n - 1] = item;
    root->key_lines[root->n - 1] = line;
    root->n--;
  }
  FILE *f = fopen(path, "w");
  R2I2_CHECK_GOTO(rc, done, f, R2I2_IO, "cannot write '%s': %s", path, strerror(errno));
  fprintf(f, "# Written by `r2i2 inverse %s`: design '%s' (run it with `r2i2 run` on this folder).\n", ic->case_dir,
          name);
  rc = r2i2_tree_emit(tree, f);
  if (fclose(f) != 0 && rc == 0)
    rc = r2i2_error_set(R2I2_IO, __FILE__, __LINE__, __func__, "cannot write '%s'", path);
  if (k >= 0)
    root->n++;
done:
  r2i2_tree_destroy(&tree);
  return rc;
}

/* The heaters of design xf (every heater of the case with the design applied). */
static int design_heaters(const inv_ctx *ic, const double *xf, r2i2_region *out)
{
  inv_sets s;
  design_sets(ic, xf, &s);
  r2i2_case *c = NULL;
  int rc = 0;
  R2I2_CALL(r2i2_case_load(ic->case_dir, s.n, s.sets, NULL, &c));
  r2i2_region acc = {0, NULL};
  for (int h = 0; h < c->layout.nheaters; ++h) {
    r2i2_region u = {0, NULL};
    R2I2_CALL_GOTO(rc, done, r2i2_region_union(&acc, &c->layout.heaters[h].shape, &u));
    r2i2_region_free(&acc);
    acc = u;
  }
  *out = acc;
  acc.n = 0;
  acc.polys = NULL;
done:
  r2i2_region_free(&acc);
  r2i2_case_destroy(&c);
  return rc;
}

static int write_outputs(const inv_ctx *ic, inv_outcome *oc, double wall)
{
  const inv_spec *sp = ic->spec;
  char path[1500];
  int rc = 0;
  /* designs.csv and stdout */
  snprintf(path, sizeof path, "%s/designs.csv", ic->out);
  FILE *f = fopen(path, "w");
  R2I2_CHECK(f, R2I2_IO, "cannot write '%s': %s", path, strerror(errno));
  int surf = sp->objective == INV_OBJ_SURFACE;
  fprintf(f, surf ? "target" : "target,target_angle [deg]");
  for (int k = 0; k < sp->nfree; ++k)
    fprintf(f, *sp->vars[sp->free_var[k]].unit ? ",%s [%s]" : ",%s", sp->vars[sp->free_var[k]].name,
            sp->vars[sp->free_var[k]].unit);
  fprintf(f, surf ? ",%s [deg^2],rms_normal_angle [deg]" : ",%s [deg],error [deg]", sp->measure);
  fprintf(f, ",within_tolerance,designs_evaluated,cache_hits,accepted_hops,stop\n");
  printf("%-12s %10s", "target", surf ? "" : "angle*");
  for (int k = 0; k < sp->nfree; ++k)
    printf(" %14s", sp->vars[sp->free_var[k]].name);
  printf(" %10s %9s  %s\n", surf ? "misfit" : "reached", surf ? "RMS" : "error", "designs (hits), stop");
  for (int t = 0; t < sp->ntargets; ++t) {
    /* surface: the RMS normal angle sqrt(E) is the error, compared with the tolerance */
    double err = surf ? sqrt(oc[t].angle) : oc[t].angle - sp->targets[t].angle;
    if (surf) {
      fprintf(f, "%s", sp->targets[t].name);
      printf("%-12s %10s", sp->targets[t].name, "");
    } else {
      fprintf(f, "%s,%.6g", sp->targets[t].name, sp->targets[t].angle);
      printf("%-12s %8.2f d", sp->targets[t].name, sp->targets[t].angle);
    }
    for (int k = 0; k < sp->nfree; ++k) {
      const inv_var *v = &sp->vars[sp->free_var[k]];
      double u = (oc[t].x[k] - v->unit_offset) / v->unit_scale;
      fprintf(f, ",%.10g", u);
      printf(" %11.4g %-2s", u, v->unit);
    }
    int within = isfinite(err) && fabs(err) <= sp->tolerance;
    if (isfinite(err))
      fprintf(f, ",%.6f,%.6f", oc[t].angle, err);
    else
      fprintf(f, ",,");
    fprintf(f, ",%d,%d,%d,%d,%s\n", within, oc[t].evaluations, oc[t].hits, oc[t].accepted, oc[t].stop);
    printf(surf ? " %8.4g d2 %8.4g d  %d (%d), %s%s\n" : " %8.2f d %+8.2f d  %d (%d), %s%s\n", oc[t].angle, err, oc[t].evaluations, oc[t].hits, oc[t].stop,
           within ? "" : "  NOT within tolerance");
  }
  R2I2_CHECK(fclose(f) == 0, R2I2_IO, "cannot write '%s'", path);
  printf("wall time %.1f s\n", wall);

  /* history plot: the measured angle of every call, one series per target, and the targets */
  r2i2_series ser[2 * INV_MAX_TARGETS];
  double tx[INV_MAX_TARGETS][2], ty[INV_MAX_TARGETS][2];
  char labels[2 * INV_MAX_TARGETS][96];
  int ns = 0;
  for (int t = 0; t < sp->ntargets; ++t) {
    int m = 0;
    for (int r = 0; r < oc[t].nrec; ++r)
      if (isfinite(oc[t].resp[r])) {
        oc[t].call[m] = oc[t].call[r];
        oc[t].resp[m++] = oc[t].resp[r];
      }
    if (m == 0)
      continue;
    snprintf(labels[ns], sizeof labels[ns], "%s", sp->targets[t].name);
    ser[ns] = (r2i2_series){m, oc[t].call, oc[t].resp, labels[ns], 1};
    ns++;
    tx[t][0] = 1;
    tx[t][1] = oc[t].call[m - 1] > 1 ? oc[t].call[m - 1] : 2;
    ty[t][0] = ty[t][1] = surf ? 0 : sp->targets[t].angle;
    snprintf(labels[ns], sizeof labels[ns], "%s target", sp->targets[t].name);
    ser[ns] = (r2i2_series){2, tx[t], ty[t], labels[ns], 0};
    ns++;
  }
  if (ns > 0) {
    char yl[200];
    snprintf(path, sizeof path, "%s/history.png", ic->out);
    snprintf(yl, sizeof yl, "%s [%s]", sp->measure, surf ? "deg^2" : "deg");
    r2i2_plot_opts po = {"r2i2 inverse: every design the search asked for", "call [-]", yl, 0, 0, 0, 0, 0};
    R2I2_CALL(r2i2_plot_lines(path, &po, ns, ser));
  }

  /* the united pattern and a case per design */
  r2i2_region all = {0, NULL};
  for (int t = 0; t < sp->ntargets && rc == 0; ++t) {
    if (!isfinite(oc[t].angle))
      continue;
    r2i2_region h = {0, NULL}, u = {0, NULL};
    R2I2_CALL_GOTO(rc, done, write_design_case(ic, sp->targets[t].name, oc[t].x));
    R2I2_CALL_GOTO(rc, done, design_heaters(ic, oc[t].x, &h));
    rc = r2i2_region_union(&all, &h, &u);
    r2i2_region_free(&h);
    R2I2_CALL_GOTO(rc, done, rc);
    r2i2_region_free(&all);
    all = u;
  }
  if (all.n > 0) {
    snprintf(path, sizeof path, "%s/pattern.svg", ic->out);
    R2I2_CALL_GOTO(rc, done, r2i2_inverse_write_svg(path, &all, "heater", 5e-3));
  }
done:
  r2i2_region_free(&all);
  return rc;
}

static int commit(const inv_ctx *ic)
{
  char previous[1300];
  snprintf(previous, sizeof previous, "%s.previous", ic->final_dir);
  struct stat st;
  rm_tree(previous);
  if (stat(ic->final_dir, &st) == 0)
    R2I2_CHECK(rename(ic->final_dir, previous) == 0, R2I2_IO, "cannot move '%s' aside: %s", ic->final_dir,
               strerror(errno));
  R2I2_CHECK(rename(ic->out, ic->final_dir) == 0, R2I2_IO, "cannot rename '%s' to '%s': %s", ic->out, ic->final_dir,
             strerror(errno));
  rm_tree(previous);
  return 0;
}

/* The surface objective's sample points: the cell centres of a grid[0] x grid[1] grid
 * over the outline's bounding box that lie inside the outline (the reference plane is the
 * same for every design: only heaters move). */
static int sample_points(const r2i2_case *c, inv_spec *sp)
{
  double lo[2], hi[2];
  r2i2_region_bbox(&c->layout.outline, lo, hi);
  int n = sp->grid[0] * sp->grid[1];
  double *g = malloc((size_t)n * 2 * sizeof *g);
  R2I2_CHECK(g, R2I2_MEMORY, "cannot allocate the surface sample points");
  r2i2_opt_grid_points(sp->grid[0], sp->grid[1], lo, hi, g);
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (r2i2_point_in_region((r2i2_point){g[2 * i], g[2 * i + 1]}, &c->layout.outline)) {
      g[2 * m] = g[2 * i];
      g[2 * m + 1] = g[2 * i + 1];
      m++;
    }
  free(sp->pts);
  sp->pts = g;
  sp->npts = m;
  R2I2_CHECK(m >= 3, R2I2_CASE, "inverse.surface.grid: only %d of the %d x %d sample points lie inside the outline; "
             "use a finer grid", m, sp->grid[0], sp->grid[1]);
  return 0;
}

/* The target's normals at the sample points: a cylinder, or a run's fields.h5. */
static int target_normals(const inv_ctx *ic, inv_spec *sp)
{
  const inv_target *t = &sp->targets[0];
  sp->target_normals = malloc((size_t)sp->npts * 3 * sizeof *sp->target_normals);
  R2I2_CHECK(sp->target_normals, R2I2_MEMORY, "cannot allocate the target normals");
  if (t->cylinder) {
    r2i2_opt_cylinder_normals(sp->npts, sp->pts, t->radius, t->axis_x, sp->target_normals);
    return 0;
  }
  char path[2100];
  if (t->fields[0] == '/')
    snprintf(path, sizeof path, "%s", t->fields);
  else
    snprintf(path, sizeof path, "%s/%s", ic->case_dir, t->fields);
  r2i2_opt_midsurface m;
  int rc = r2i2_opt_midsurface_read(path, &m);
  if (rc == 0)
    rc = r2i2_opt_midsurface_normals(&m, sp->npts, sp->pts, sp->target_normals, path);
  r2i2_opt_midsurface_free(&m);
  if (rc < 0)
    r2i2_error_prefix(rc, "inverse.targets[0].surface.fields: ");
  return rc;
}

static void history_header(const inv_spec *sp, FILE *hist)
{
  fprintf(hist, "target,call,hop,design,cached");
  for (int k = 0; k < sp->nfree; ++k)
    fprintf(hist, *sp->vars[sp->free_var[k]].unit ? ",%s [%s]" : ",%s", sp->vars[sp->free_var[k]].name,
            sp->vars[sp->free_var[k]].unit);
  fprintf(hist, sp->objective == INV_OBJ_SURFACE ? ",%s [deg^2],objective [deg^2]\n" : ",%s [deg],objective [deg^2]\n",
          sp->measure);
}

/* ---- the joint search: variables shared by every target's design ----
 * One basin-hopping search over x = [shared free variables, then for each target its own
 * free variables], minimising sum_s (theta_s - theta*_s)^2: an evaluation runs every
 * target's design (jobs at once), each design cached on its own (cache/evaluations.csv),
 * the joint objective in joint.csv. */
typedef struct {
  const inv_ctx *ic;
  r2i2_opt_cache *designs;
  int count;
} inv_joint;

static void joint_design(const inv_spec *sp, const double *xj, int t, double *xf)
{
  int js = 0, jp = sp->nshared + t * (sp->nfree - sp->nshared);
  for (int k = 0; k < sp->nfree; ++k)
    xf[k] = sp->vars[sp->free_var[k]].shared ? xj[js++] : xj[jp++];
}

static void joint_space(const inv_spec *sp, r2i2_opt_space *s)
{
  memset(s, 0, sizeof *s);
  int nper = sp->nfree - sp->nshared;
  s->n = sp->nshared + sp->ntargets * nper;
  int js = 0;
  for (int k = 0; k < sp->nfree; ++k) {
    const inv_var *v = &sp->vars[sp->free_var[k]];
    int idx[INV_MAX_TARGETS], m = 0;
    if (v->shared)
      idx[m++] = js++;
    else
      for (int t = 0; t < sp->ntargets; ++t) {
        int before = 0; /* own variables before k */
        for (int q = 0; q < k; ++q)
          before += !sp->vars[sp->free_var[q]].shared;
        idx[m++] = sp->nshared + t * nper + before;
      }
    for (int i = 0; i < m; ++i) {
      s->lower[idx[i]] = v->lower;
      s->upper[idx[i]] = v->upper;
      s->resolution[idx[i]] = v->resolution;
      /* shared: the first target's start (all agree unless given per target) */
      s->start[idx[i]] = v->shared ? sp->targets[0].start[k] : sp->targets[i].start[k];
    }
  }
}

static void design_key(const inv_spec *sp, const double *xf, long *key)
{
  for (int k = 0; k < sp->nfree; ++k) {
    const inv_var *v = &sp->vars[sp->free_var[k]];
    key[k] = lround((xf[k] - v->lower) / v->resolution);
  }
}

static int eval_joint(void *p, int n, const double *xj, double *response)
{
  (void)n;
  inv_joint *J = p;
  const inv_ctx *ic = J->ic;
  const inv_spec *sp = ic->spec;
  int T = sp->ntargets, jobs = ic->o->jobs > 0 ? ic->o->jobs : sp->jobs, rc = 0;
  double xf[INV_MAX_TARGETS][R2I2_OPT_MAX_VARS], ang[INV_MAX_TARGETS];
  long key[INV_MAX_TARGETS][R2I2_OPT_MAX_VARS];
  pid_t pid[INV_MAX_TARGETS] = {0};
  int need[INV_MAX_TARGETS] = {0}, running = 0;
  char (*dirs)[1400] = calloc(INV_MAX_TARGETS, sizeof *dirs);
  R2I2_CHECK(dirs, R2I2_MEMORY, "cannot allocate the joint evaluation");
  for (int t = 0; t < T; ++t) {
    joint_design(sp, xj, t, xf[t]);
    design_key(sp, xf[t], key[t]);
    int hit = r2i2_opt_cache_lookup(J->designs, key[t], &ang[t]);
    R2I2_CALL_GOTO(rc, done, hit);
    need[t] = !hit;
    for (int q = 0; q < t && need[t]; ++q)
      if (!memcmp(key[q], key[t], sizeof key[t]))
        need[t] = 2 + q; /* the same design as target q: its run */
  }
  for (int next = 0; next < T || running > 0;) {
    while (running < jobs && next < T) {
      int t = next++;
      if (need[t] != 1)
        continue;
      snprintf(dirs[t], sizeof dirs[t], "%s/runs/joint-%03d-%s-%d", ic->out, ++J->count, sp->targets[t].name,
               (int)getpid());
      pid[t] = start_run(ic, xf[t], dirs[t]);
      R2I2_CHECK_GOTO(rc, done, pid[t] > 0, R2I2_INTERNAL, "cannot start an evaluation: %s", strerror(errno));
      running++;
    }
    if (running == 0)
      break;
    int ws = 0;
    pid_t w = waitpid(-1, &ws, 0);
    if (w < 0 && errno == EINTR)
      continue;
    R2I2_CHECK_GOTO(rc, done, w > 0, R2I2_INTERNAL, "waiting for an evaluation: %s", strerror(errno));
    for (int t = 0; t < T; ++t)
      if (pid[t] == w) {
        pid[t] = 0;
        running--;
        int status = WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + (WIFSIGNALED(ws) ? WTERMSIG(ws) : 0);
        R2I2_CALL_GOTO(rc, done, finish_run(ic, dirs[t], status, &ang[t]));
        R2I2_CALL_GOTO(rc, done, r2i2_opt_cache_store(J->designs, key[t], xf[t], ang[t]));
      }
  }
  double sum = 0;
  for (int t = 0; t < T; ++t) {
    if (need[t] >= 2)
      ang[t] = ang[need[t] - 2];
    double e = ang[t] - sp->targets[t].angle;
    sum += e * e;
  }
  *response = sum; /* NAN when a run failed: the objective is then R2I2_OPT_FAILED */
done:
  for (int t = 0; t < T; ++t)
    if (pid[t] > 0) {
      int st;
      wait_status(pid[t], &st);
    }
  free(dirs);
  return rc;
}

static int run_joint(const inv_ctx *ic, inv_outcome *oc, FILE *hist)
{
  const inv_spec *sp = ic->spec;
  r2i2_opt_space s;
  joint_space(sp, &s);
  r2i2_opt_settings set = sp->opt;
  set.progress = stderr;
  set.name = "joint";
  r2i2_opt_objective obj = {0, 0};
  char file[1500];
  snprintf(file, sizeof file, "%s/cache/evaluations.csv", ic->out);
  inv_joint J = {ic, NULL, 0};
  r2i2_opt_cache *jc = NULL;
  r2i2_opt_result res;
  memset(&res, 0, sizeof res);
  int rc = r2i2_opt_cache_create(sp->nfree, file, &J.designs);
  snprintf(file, sizeof file, "%s/joint.csv", ic->out);
  if (rc == 0)
    rc = r2i2_opt_cache_create(s.n, file, &jc);
  if (rc == 0)
    rc = r2i2_opt_basinhop(&s, &set, &obj, eval_joint, &J, jc, &res);
  for (int t = 0; rc == 0 && t < sp->ntargets; ++t) {
    inv_outcome *o = &oc[t];
    memset(o, 0, sizeof *o);
    o->evaluations = res.evaluations;
    o->hits = res.cache_hits;
    o->accepted = res.accepted;
    snprintf(o->stop, sizeof o->stop, "%s", r2i2_opt_stop_name(res.stop));
    o->f = res.best_f;
    joint_design(sp, res.best_x, t, o->x);
    long key[R2I2_OPT_MAX_VARS];
    design_key(sp, o->x, key);
    o->angle = NAN;
    if (r2i2_opt_cache_lookup(J.designs, key, &o->angle) != 1)
      o->angle = NAN;
    o->call = malloc((size_t)(res.nrecords + 1) * sizeof *o->call);
    o->resp = malloc((size_t)(res.nrecords + 1) * sizeof *o->resp);
    if (!o->call || !o->resp) {
      rc = r2i2_error_set(R2I2_MEMORY, __FILE__, __LINE__, __func__, "cannot keep the joint history");
      break;
    }
    for (int r = 0; r < res.nrecords; ++r) {
      const r2i2_opt_record *rec = &res.records[r];
      double xf[R2I2_OPT_MAX_VARS], a = NAN;
      joint_design(sp, rec->x, t, xf);
      design_key(sp, xf, key);
      if (r2i2_opt_cache_lookup(J.designs, key, &a) != 1)
        a = NAN;
      o->call[o->nrec] = r + 1;
      o->resp[o->nrec++] = a;
      fprintf(hist, "%s,%d,%d,%d,%d", sp->targets[t].name, r + 1, rec->hop, rec->evaluation, rec->cached);
      for (int k = 0; k < sp->nfree; ++k) {
        const inv_var *v = &sp->vars[sp->free_var[k]];
        fprintf(hist, ",%.10g", (xf[k] - v->unit_offset) / v->unit_scale);
      }
      if (isfinite(a))
        fprintf(hist, ",%.6f,%.6g\n", a, rec->f);
      else
        fprintf(hist, ",,%.6g\n", rec->f);
    }
  }
  if (rc < 0) {
    fprintf(stderr, "r2i2: inverse joint search: ");
    r2i2_error_print(stderr, 0);
  }
  r2i2_opt_result_free(&res);
  r2i2_opt_cache_destroy(&jc);
  r2i2_opt_cache_destroy(&J.designs);
  return rc;
}

int r2i2_inverse_run(const char *case_dir, const r2i2_inverse_opts *o, r2i2_log *log)
{
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  inv_spec *sp = calloc(1, sizeof *sp);
  inv_outcome *oc = calloc(INV_MAX_TARGETS, sizeof *oc);
  r2i2_tree *tree = NULL;
  int rc = 0;
  R2I2_CHECK_GOTO(rc, done, sp && oc, R2I2_MEMORY, "cannot allocate the inverse design");
  inv_ctx ic;
  memset(&ic, 0, sizeof ic);
  snprintf(ic.case_dir, sizeof ic.case_dir, "%s", case_dir);
  snprintf(ic.out, sizeof ic.out, "%s/inverse.partial", case_dir);
  snprintf(ic.final_dir, sizeof ic.final_dir, "%s/inverse", case_dir);
  ic.o = o;
  ic.spec = sp;
  char path[1400];
  snprintf(path, sizeof path, "%s/case.yaml", case_dir);
  R2I2_CALL_GOTO(rc, done, r2i2_tree_load(path, &tree));
  for (int i = 0; i < o->nsets; ++i)
    R2I2_CALL_GOTO(rc, done, r2i2_tree_set(tree, o->sets[i]));
  R2I2_CALL_GOTO(rc, done, read_spec(tree, sp));
  r2i2_opt_space s;
  space_of(sp, &s);
  /* every corner of the design space, the start and the targets' own starts must be
   * valid cases */
  int ncorners = (1 << (sp->nfree < 4 ? sp->nfree : 4)) + 1;
  for (int corner = 0; corner < ncorners + sp->ntargets; ++corner) {
    double xf[R2I2_OPT_MAX_VARS];
    if (corner >= ncorners && !sp->targets[corner - ncorners].own_start)
      continue;
    for (int k = 0; k < sp->nfree; ++k)
      xf[k] = corner >= ncorners ? sp->targets[corner - ncorners].start[k]
              : corner == 0      ? s.start[k]
              : (((corner - 1) >> k) & 1) ? s.upper[k]
                                          : s.lower[k];
    inv_sets ds;
    design_sets(&ic, xf, &ds);
    r2i2_case *c = NULL;
    rc = r2i2_case_load(case_dir, ds.n, ds.sets, NULL, &c);
    if (rc == 0 && corner == 0 && sp->objective == INV_OBJ_SURFACE)
      rc = sample_points(c, sp);
    if (rc == 0 && sp->objective == INV_OBJ_ANGLE && !c->outputs[R2I2_OUT_BEND_ANGLE])
      rc = r2i2_error_set(R2I2_CASE, __FILE__, __LINE__, __func__,
                          "%s: key 'outputs': the design is measured by its bend angle; add bend_angle", c->file);
    r2i2_case_destroy(&c);
    if (rc < 0) {
      char at[400] = "";
      size_t len = 0;
      for (int k = 0; k < sp->nfree && len < sizeof at; ++k) {
        const inv_var *v = &sp->vars[sp->free_var[k]];
        len += (size_t)snprintf(at + len, sizeof at - len, "%s%s = %.6g %s", k ? ", " : "", v->name,
                                (xf[k] - v->unit_offset) / v->unit_scale, v->unit);
      }
      r2i2_error_prefix(rc, "inverse: the design at the %s%s (%s) is not a valid case: ",
                        corner >= ncorners ? "start of target " : corner ? "corner of the bounds" : "start",
                        corner >= ncorners ? sp->targets[corner - ncorners].name : "", at);
      goto done;
    }
  }
  if (sp->objective == INV_OBJ_SURFACE)
    R2I2_CALL_GOTO(rc, done, target_normals(&ic, sp));
  /* the output folder; an interrupted run's partial folder is kept and resumed */
  R2I2_CALL_GOTO(rc, done, mkdir_p(ic.out));
  snprintf(path, sizeof path, "%s/runs", ic.out);
  R2I2_CALL_GOTO(rc, done, mkdir_p(path));
  snprintf(path, sizeof path, "%s/targets", ic.out);
  R2I2_CALL_GOTO(rc, done, mkdir_p(path));
  R2I2_CALL_GOTO(rc, done, merge_cache(&ic, sp->nfree));
  remove_claims(&ic);
  r2i2_log_info(log, "inverse: %d target(s), %d free variable(s), budget %d design(s) per target", sp->ntargets,
                sp->nfree, sp->opt.budget);
  /* the shared start simplex, run side by side first; targets with their own start
   * begin at once (their runs share the slots) */
  int own = 0;
  for (int t = 0; t < sp->ntargets; ++t)
    own += sp->targets[t].own_start;
  if (own == 0 && sp->nshared == 0)
    R2I2_CALL_GOTO(rc, done, evaluate_start(&ic, log));

  int jobs = sp->nshared > 0 ? 0 : sp->ntargets; /* every target at once; the runs share `jobs` slots */
  pid_t pids[INV_MAX_TARGETS] = {0};
  int status[INV_MAX_TARGETS] = {0}, running = 0, next = 0, failed = 0;
  while (jobs > 0 && (next < sp->ntargets || running > 0)) {
    while (running < jobs && next < sp->ntargets && !(o->stop && *o->stop)) {
      int t = next++;
      fflush(NULL);
      pids[t] = fork();
      R2I2_CHECK_GOTO(rc, done, pids[t] >= 0, R2I2_INTERNAL, "cannot start a process for target '%s': %s",
                      sp->targets[t].name, strerror(errno));
      if (pids[t] == 0)
        run_target(&ic, t);
      running++;
    }
    if (running == 0)
      break;
    int ws = 0;
    pid_t pid = wait(&ws);
    if (pid < 0 && errno == EINTR)
      continue;
    R2I2_CHECK_GOTO(rc, done, pid > 0, R2I2_INTERNAL, "waiting for the targets: %s", strerror(errno));
    for (int t = 0; t < sp->ntargets; ++t)
      if (pids[t] == pid) {
        status[t] = WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + (WIFSIGNALED(ws) ? WTERMSIG(ws) : 0);
        pids[t] = 0;
        running--;
        failed += status[t] != 0;
      }
  }
  snprintf(path, sizeof path, "%s/history.csv", ic.out);
  FILE *hist = NULL;
  if (sp->nshared > 0) {
    hist = fopen(path, "w");
    R2I2_CHECK_GOTO(rc, done, hist, R2I2_IO, "cannot write '%s': %s", path, strerror(errno));
    history_header(sp, hist);
    rc = run_joint(&ic, oc, hist);
    if (fclose(hist) != 0 && rc == 0)
      rc = r2i2_error_set(R2I2_IO, __FILE__, __LINE__, __func__, "cannot write '%s'", path);
    R2I2_CALL_GOTO(rc, done, rc);
  }
  R2I2_CALL_GOTO(rc, done, merge_cache(&ic, sp->nfree));
  remove_claims(&ic);
  R2I2_CHECK_GOTO(rc, done, !(o->stop && *o->stop), R2I2_INTERRUPT,
                  "inverse design interrupted: evaluations done are kept in %s/cache; a rerun reuses them", ic.out);
  R2I2_CHECK_GOTO(rc, done, failed == 0, R2I2_NUMERIC, "%d of %d target(s) failed (messages above); evaluations done "
                  "are kept in %s/cache and a rerun reuses them", failed, sp->ntargets, ic.out);
  if (sp->nshared == 0) {
    hist = fopen(path, "w");
    R2I2_CHECK_GOTO(rc, done, hist, R2I2_IO, "cannot write '%s': %s", path, strerror(errno));
    history_header(sp, hist);
    for (int t = 0; t < sp->ntargets && rc == 0; ++t)
      rc = read_target(&ic, t, &oc[t], hist);
    if (fclose(hist) != 0 && rc == 0)
      rc = r2i2_error_set(R2I2_IO, __FILE__, __LINE__, __func__, "cannot write '%s'", path);
    R2I2_CALL_GOTO(rc, done, rc);
  }
  clock_gettime(CLOCK_MONOTONIC, &t1);
  R2I2_CALL_GOTO(rc, done, write_outputs(&ic, oc, (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec)));
  snprintf(path, sizeof path, "%s/targets", ic.out);
  rm_tree(path);
  R2I2_CALL_GOTO(rc, done, commit(&ic));
  printf("results in %s/ (designs.csv, history.csv, history.png, pattern.svg, designs/)\n", ic.final_dir);
done:
  for (int t = 0; oc && t < INV_MAX_TARGETS; ++t) {
    free(oc[t].call);
    free(oc[t].resp);
  }
  free(oc);
  if (sp) {
    free(sp->pts);
    free(sp->target_normals);
  }
  free(sp);
  r2i2_tree_destroy(&tree);
  return rc;
}
