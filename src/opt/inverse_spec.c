/* `r2i2 inverse`: the case's inverse section read into an inv_spec (every key checked
 * with file:line, key, value and what was expected; docs/inverse.md lists them), and a
 * design (the free variables' values) turned into the --set overrides of a case. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case/reader.h"
#include "core/error.h"
#include "core/units.h"
#include "opt/inverse_private.h"
#include "opt/surface.h"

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

/* inverse.surface: {grid: [nx, ny], align: rotation | none}, only with objective surface. */
static int read_surface(r2i2_node *inv, inv_spec *sp)
{
  int found = 0;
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
  return 0;
}

/* inverse.variables: a list of free (bounded) and tied variables. */
static int read_variables(r2i2_tree *tree, r2i2_node *inv, inv_spec *sp)
{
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
  return 0;
}

/* inverse.targets: a list of {name, angle} (objective angle) or {name, surface}. */
static int read_targets(r2i2_reader *rd, r2i2_node *inv, inv_spec *sp)
{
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
      R2I2_CALL(r2i2_read_quantity(rd, tg->items[i], "angle", sub, R2I2_Q_ANGLE, (r2i2_range){0, 2 * M_PI, 0, 0},
                                   R2I2_REQUIRED, &rad, NULL));
      t->angle = rad * 180 / M_PI;
      R2I2_CALL(r2i2_reader_close_map(tg->items[i], path, (const char *const[]){"name", "angle", "start", NULL}));
    } else {
      R2I2_CALL(read_target_surface(rd, tg->items[i], path, t));
      R2I2_CALL(r2i2_reader_close_map(tg->items[i], path, (const char *const[]){"name", "surface", "start", NULL}));
    }
    sp->ntargets++;
  }
  return 0;
}

/* inverse.optimizer: the basin-hopping settings and the processes at once. */
static int read_optimizer(r2i2_reader *rd, r2i2_node *inv, inv_spec *sp)
{
  int found = 0;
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
    R2I2_CALL(r2i2_read_quantity(rd, op, "step", "inverse.optimizer.step", R2I2_Q_DIMENSIONLESS,
                                 (r2i2_range){0, 1, 1, 0}, R2I2_OPTIONAL, &s->step, NULL));
    R2I2_CALL(r2i2_read_quantity(rd, op, "temperature", "inverse.optimizer.temperature", R2I2_Q_DIMENSIONLESS,
                                 R2I2_POSITIVE, R2I2_OPTIONAL, &s->temperature, NULL));
    R2I2_CALL(r2i2_read_quantity(rd, op, "target_accept", "inverse.optimizer.target_accept", R2I2_Q_DIMENSIONLESS,
                                 (r2i2_range){0, 1, 1, 1}, R2I2_OPTIONAL, &s->target_accept, NULL));
    double tol = sp->tolerance * M_PI / 180;
    R2I2_CALL(r2i2_read_quantity(rd, op, "tolerance", "inverse.optimizer.tolerance", R2I2_Q_ANGLE, R2I2_NONNEG,
                                 R2I2_OPTIONAL, &tol, NULL));
    sp->tolerance = tol * 180 / M_PI;
    R2I2_CALL(r2i2_reader_close_map(op, "inverse.optimizer",
                                    (const char *const[]){"seed", "hops", "step", "temperature", "budget", "tolerance",
                                                          "jobs", "local_iterations", "target_accept", NULL}));
  }
  return 0;
}

int r2i2_inverse_read_spec(r2i2_tree *tree, inv_spec *sp)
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
  R2I2_CALL(read_surface(inv, sp));
  R2I2_CALL(read_variables(tree, inv, sp));
  R2I2_CALL(read_targets(&rd, inv, sp));
  r2i2_node *vars = r2i2_node_get(inv, "variables"), *tg = r2i2_node_get(inv, "targets");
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

  R2I2_CALL(read_optimizer(&rd, inv, sp));
  sp->opt.ftol = sp->tolerance * sp->tolerance;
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


void r2i2_inverse_design_sets(const inv_ctx *ic, const double *xf, inv_sets *out)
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

void r2i2_inverse_space(const inv_spec *sp, r2i2_opt_space *s)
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

void r2i2_inverse_design_key(const inv_spec *sp, const double *xf, long *key)
{
  for (int k = 0; k < sp->nfree; ++k) {
    const inv_var *v = &sp->vars[sp->free_var[k]];
    key[k] = lround((xf[k] - v->lower) / v->resolution);
  }
}

/* The surface objective's sample points: the cell centres of a grid[0] x grid[1] grid
 * over the outline's bounding box that lie inside the outline (the reference plane is the
 * same for every design: only heaters move). */
int r2i2_inverse_sample_points(const r2i2_case *c, inv_spec *sp)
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
int r2i2_inverse_target_normals(const inv_ctx *ic, inv_spec *sp)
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
