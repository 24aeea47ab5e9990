#include "case/case.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "case/case_private.h"
#include "core/error.h"

const char *r2i2_output_name(r2i2_output o)
{
  static const char *const names[] = {
#define R2I2_OUTPUT_NAME(id, name, text) name,
      R2I2_OUTPUT_LIST(R2I2_OUTPUT_NAME)
#undef R2I2_OUTPUT_NAME
  };
  return (unsigned)o < R2I2_OUT_COUNT ? names[o] : "unknown";
}

int r2i2_case_heater_index(const r2i2_case *c, const char *name)
{
  for (int i = 0; i < c->layout.nheaters; ++i)
    if (strcmp(c->layout.heaters[i].name, name) == 0)
      return i;
  return -1;
}

/* ---- materials ---- */
static int read_materials(r2i2_reader *rd, r2i2_node *root, r2i2_case *c)
{
  static const char *const defaults[R2I2_CARD_KIND_COUNT] = {"nylon-200d-tpu", "copper-taffeta",
                                                            "tpu-bond", "still-air"};
  r2i2_node *mat = r2i2_node_get(root, "materials");
  if (mat)
    R2I2_CALL(r2i2_reader_expect_map(mat, "materials"));
  for (int k = 0; k < R2I2_CARD_KIND_COUNT; ++k) {
    const char *role = r2i2_card_kind_name((r2i2_card_kind)k);
    char name[64], path[64];
    int found = 0;
    snprintf(path, sizeof path, "materials.%s", role);
    if (mat)
      R2I2_CALL(r2i2_read_string(mat, role, path, R2I2_OPTIONAL, name, sizeof name, &found));
    if (!found)
      snprintf(name, sizeof name, "%s", defaults[k]);
    const r2i2_node *ref = mat && found ? r2i2_node_get(mat, role) : (mat ? mat : root);
    R2I2_CALL(r2i2_material_load(c->dir, name, (r2i2_card_kind)k, ref, path, &c->materials[k]));
    snprintf(c->materials[k].role, sizeof c->materials[k].role, "%s", role);
  }
  if (!mat)
    return 0;
  r2i2_node *ov = r2i2_node_get(mat, "overrides");
  if (ov) {
    R2I2_CALL(r2i2_reader_expect_map(ov, "materials.overrides"));
    for (int i = 0; i < ov->n; ++i) {
      int k = 0;
      while (k < R2I2_CARD_KIND_COUNT && strcmp(ov->keys[i], r2i2_card_kind_name((r2i2_card_kind)k)))
        ++k;
      char path[128];
      snprintf(path, sizeof path, "materials.overrides.%s", ov->keys[i]);
      if (k == R2I2_CARD_KIND_COUNT)
        R2I2_CALL(r2i2_reader_fail(ov->items[i], path, "no material role '%s'; roles are sheet, heater, bond, environment",
                                   ov->keys[i]));
      ov->items[i]->used = 1;
      R2I2_CALL(r2i2_material_override(rd, ov->items[i], path, &c->materials[k]));
    }
  }
  R2I2_CALL(r2i2_reader_close_map(mat, "materials",
                                  (const char *const[]){"sheet", "heater", "bond", "environment", "overrides", NULL}));
  return 0;
}

/* ---- mesh ---- */
/* `mesh.refine: [{box: [[x0, y0], [x1, y1]], size: 0.3 mm}, ...]`: rectangles meshed at
 * their own size (corners read like geometry points: bare numbers in geometry.units),
 * each overlapping the device outline's bounding box, at most R2I2_MESH_MAX_BOXES. */
static int read_refine(r2i2_reader *rd, r2i2_node *root, r2i2_node *m, r2i2_case *c)
{
  r2i2_node *rf = r2i2_node_get(m, "refine");
  if (!rf)
    return 0;
  R2I2_CALL(r2i2_reader_expect_seq(rf, "mesh.refine"));
  if (rf->n > R2I2_MESH_MAX_BOXES)
    R2I2_CALL(r2i2_reader_fail(rf, "mesh.refine", "%d refinement boxes; expected at most %d", rf->n,
                               R2I2_MESH_MAX_BOXES));
  r2i2_node *geo = r2i2_node_get(root, "geometry");
  r2i2_node *units = geo && geo->kind == R2I2_NODE_MAP ? r2i2_node_get(geo, "units") : NULL;
  const char *unit = units && units->kind == R2I2_NODE_SCALAR ? units->text : NULL;
  double lo[2], hi[2]; /* the outline's bounding box */
  r2i2_region_bbox(&c->layout.outline, lo, hi);
  const double bb[4] = {lo[0], lo[1], hi[0], hi[1]};
  for (int i = 0; i < rf->n; ++i) {
    r2i2_node *it = rf->items[i];
    char path[64], pbox[64];
    snprintf(path, sizeof path, "mesh.refine[%d]", i);
    snprintf(pbox, sizeof pbox, "mesh.refine[%d].box", i);
    R2I2_CALL(r2i2_reader_expect_map(it, path));
    r2i2_mesh_box *bx = &c->mesh.boxes[i];
    rd->length_unit = unit;
    r2i2_point *pts = NULL;
    int np = 0;
    int rc = r2i2_read_points(rd, it, "box", pbox, 2, &np, &pts);
    rd->length_unit = NULL;
    R2I2_CALL(rc);
    r2i2_node *bn = r2i2_node_get(it, "box");
    if (np != 2) {
      free(pts);
      R2I2_CALL(r2i2_reader_fail(bn, pbox, "%d points; expected two opposite corners [[x0, y0], [x1, y1]]", np));
    }
    bx->x0 = fmin(pts[0].x, pts[1].x);
    bx->x1 = fmax(pts[0].x, pts[1].x);
    bx->y0 = fmin(pts[0].y, pts[1].y);
    bx->y1 = fmax(pts[0].y, pts[1].y);
    free(pts);
    if (!(bx->x1 > bx->x0 && bx->y1 > bx->y0))
      R2I2_CALL(r2i2_reader_fail(bn, pbox, "the corners (%.6g, %.6g) and (%.6g, %.6g) mm span no area; expected two "
                                           "opposite corners of a rectangle",
                                 1e3 * bx->x0, 1e3 * bx->y0, 1e3 * bx->x1, 1e3 * bx->y1));
    if (bx->x0 > bb[2] || bx->x1 < bb[0] || bx->y0 > bb[3] || bx->y1 < bb[1])
      R2I2_CALL(r2i2_reader_fail(bn, pbox, "the box (%.6g, %.6g) .. (%.6g, %.6g) mm lies outside the device "
                                           "(%.6g, %.6g) .. (%.6g, %.6g) mm; expected a box over part of it",
                                 1e3 * bx->x0, 1e3 * bx->y0, 1e3 * bx->x1, 1e3 * bx->y1, 1e3 * bb[0], 1e3 * bb[1],
                                 1e3 * bb[2], 1e3 * bb[3]));
    char psize[64];
    snprintf(psize, sizeof psize, "mesh.refine[%d].size", i);
    R2I2_CALL(r2i2_read_quantity(rd, it, "size", psize, R2I2_Q_LENGTH, (r2i2_range){1e-6, 1.0, 0, 0}, R2I2_REQUIRED,
                                 &bx->size, NULL));
    R2I2_CALL(r2i2_reader_close_map(it, path, (const char *const[]){"box", "size", NULL}));
    c->mesh.nboxes = i + 1;
  }
  return 0;
}

static int read_mesh(r2i2_reader *rd, r2i2_node *root, r2i2_case *c)
{
  r2i2_mesh_opts_default(&c->mesh);
  r2i2_node *m = r2i2_node_get(root, "mesh");
  if (!m)
    return 0;
  R2I2_CALL(r2i2_reader_expect_map(m, "mesh"));
  r2i2_range size = {1e-6, 1.0, 0, 0};
  R2I2_CALL(r2i2_read_quantity(rd, m, "size_max", "mesh.size_max", R2I2_Q_LENGTH, size, R2I2_OPTIONAL, &c->mesh.size_max, NULL));
  R2I2_CALL(r2i2_read_quantity(rd, m, "size_min", "mesh.size_min", R2I2_Q_LENGTH, size, R2I2_OPTIONAL, &c->mesh.size_min, NULL));
  R2I2_CALL(r2i2_read_quantity(rd, m, "grading", "mesh.grading", R2I2_Q_LENGTH, R2I2_POSITIVE, R2I2_OPTIONAL, &c->mesh.grading, NULL));
  double angle = c->mesh.min_angle_warn * M_PI / 180;
  int found = 0;
  R2I2_CALL(r2i2_read_quantity(rd, m, "min_angle_warn", "mesh.min_angle_warn", R2I2_Q_ANGLE,
                               (r2i2_range){0, M_PI / 3, 0, 0}, R2I2_OPTIONAL, &angle, &found));
  if (found)
    c->mesh.min_angle_warn = angle * 180 / M_PI;
  R2I2_CALL(r2i2_read_bool(m, "optimize", "mesh.optimize", R2I2_OPTIONAL, &c->mesh.optimize, NULL));
  if (c->mesh.size_min > c->mesh.size_max)
    R2I2_CALL(r2i2_reader_fail(r2i2_node_get(m, "size_min") ? r2i2_node_get(m, "size_min") : m, "mesh.size_min",
                               "size_min (%.6g m) exceeds size_max (%.6g m)", c->mesh.size_min, c->mesh.size_max));
  R2I2_CALL(read_refine(rd, root, m, c));
  R2I2_CALL(r2i2_reader_close_map(m, "mesh", (const char *const[]){"size_max", "size_min", "grading",
                                                                   "min_angle_warn", "optimize", "refine", NULL}));
  return 0;
}

/* ---- limits ---- */
static double region_boundary_length(const r2i2_region *r)
{
  double len = 0;
  for (int i = 0; i < r->n; ++i)
    for (int k = -1; k < r->polys[i].nholes; ++k) {
      const r2i2_ring *g = k < 0 ? &r->polys[i].outer : &r->polys[i].holes[k];
      for (int j = 0; j < g->n; ++j) {
        r2i2_point a = g->pts[j], b = g->pts[(j + 1) % g->n];
        len += hypot(b.x - a.x, b.y - a.y);
      }
    }
  return len;
}

/* Triangles a ring's segments shorter than the local size h add: every vertex is a mesh
 * node, and from a boundary noded at spacing l the elements grow to h over a layer whose
 * count per unit length and side is (1/l - 1/h) / (tri * GROWTH): (1 - l/h) / (tri *
 * GROWTH) per short segment and side. GROWTH (the size's gain per unit distance) was
 * fitted on an SVG circle outline flattened at 1e-6 and 1e-7 m (tests/mesh/svg-arc: 5226
 * and 11658 triangles where the area alone gives 2460). */
#define SHORT_SEGMENT_GROWTH 1.35
static double short_segments(const r2i2_region *r, int holes_only, double h, double sides)
{
  const double tri = sqrt(3.0) / 4;
  double n = 0;
  for (int i = 0; i < r->n; ++i)
    for (int k = holes_only ? 0 : -1; k < r->polys[i].nholes; ++k) {
      const r2i2_ring *g = k < 0 ? &r->polys[i].outer : &r->polys[i].holes[k];
      for (int j = 0; j < g->n; ++j) {
        r2i2_point a = g->pts[j], b = g->pts[(j + 1) % g->n];
        double l = hypot(b.x - a.x, b.y - a.y);
        if (l < h)
          n += sides * (1 - l / h) / (tri * SHORT_SEGMENT_GROWTH);
      }
    }
  return n;
}

double r2i2_case_triangles_estimate(const r2i2_layout *L, const r2i2_mesh_opts *o)
{
  const double tri = sqrt(3.0) / 4; /* area of an equilateral triangle of side 1 */
  double area = r2i2_region_area(&L->outline), edges = 0;
  for (int h = 0; h < L->nheaters; ++h)
    edges += region_boundary_length(&L->heaters[h].shape);
  for (int s = 0; s < L->nseals; ++s)
    edges += region_boundary_length(&L->seals[s].shape);
  /* per unit edge length, one side: integral over 0..g of dx / (tri h(x)^2) with h
   * linear from h0 to h1 is g / (tri h0 h1) */
  double h0 = o->size_min, h1 = o->size_max, g = o->grading;
  double near_area = 2 * edges * g, near = 2 * edges * g / (tri * h0 * h1);
  if (near_area > area) { /* graded bands overlap: scale down to the outline */
    near *= area / near_area;
    near_area = area;
  }
  /* gmsh's Frontal-Delaunay makes more than the equilateral count where the size is
   * strongly graded: 1.43 times at size_min 0.05 mm, 1.46 at 0.02 mm (bend-diamond-28x28,
   * size_max 2 mm, where the band is nearly all of the mesh), about 1 at uniform size.
   * Without the factor a small size_min was underestimated by a third. */
  double q = 1 - h0 / h1;
  /* the outline's curves (one side), the perimeter band's inner edge (two), the heaters'
   * and seals' edges (two, at size_min) */
  double curves = short_segments(&L->outline, 0, h1, 1) + short_segments(&L->perimeter, 1, h1, 2);
  for (int h = 0; h < L->nheaters; ++h)
    curves += short_segments(&L->heaters[h].shape, 0, h0, 2);
  for (int s = 0; s < L->nseals; ++s)
    curves += short_segments(&L->seals[s].shape, 0, h0, 2);
  double boxes = 0; /* the refinement boxes at their size (an upper bound: overlaps counted twice) */
  for (int b = 0; b < o->nboxes; ++b) {
    const r2i2_mesh_box *bx = &o->boxes[b];
    boxes += (bx->x1 - bx->x0) * (bx->y1 - bx->y0) / (tri * bx->size * bx->size);
  }
  return (1 + 0.45 * q * q) * near + (area - near_area) / (tri * h1 * h1) + curves + boxes;
}

static int read_limits(r2i2_reader *rd, r2i2_node *root, r2i2_case *c)
{
  c->limits.max_triangles = 2e6;
  c->limits.max_wall_time = 0;
  c->limits.max_explicit_steps = 0;
  c->limits.triangle_step_cost = 6e-7; /* s, measured: docs/robustness.md "Budgets" */
  r2i2_node *lim = r2i2_node_get(root, "limits");
  if (lim) {
    R2I2_CALL(r2i2_reader_expect_map(lim, "limits"));
    R2I2_CALL(r2i2_read_quantity(rd, lim, "max_triangles", "limits.max_triangles", R2I2_Q_DIMENSIONLESS,
                                 (r2i2_range){1, 1e10, 0, 0}, R2I2_OPTIONAL, &c->limits.max_triangles, NULL));
    R2I2_CALL(r2i2_read_quantity(rd, lim, "max_wall_time", "limits.max_wall_time", R2I2_Q_TIME, R2I2_NONNEG,
                                 R2I2_OPTIONAL, &c->limits.max_wall_time, NULL));
    R2I2_CALL(r2i2_read_quantity(rd, lim, "max_explicit_steps", "limits.max_explicit_steps", R2I2_Q_DIMENSIONLESS,
                                 (r2i2_range){0, 1e15, 0, 0}, R2I2_OPTIONAL, &c->limits.max_explicit_steps, NULL));
    R2I2_CALL(r2i2_read_quantity(rd, lim, "triangle_step_cost", "limits.triangle_step_cost", R2I2_Q_TIME,
                                 R2I2_POSITIVE, R2I2_OPTIONAL, &c->limits.triangle_step_cost, NULL));
    R2I2_CALL(r2i2_reader_close_map(lim, "limits", (const char *const[]){"max_triangles", "max_wall_time",
                                                                         "max_explicit_steps", "triangle_step_cost",
                                                                         NULL}));
  }
  double n = r2i2_case_triangles_estimate(&c->layout, &c->mesh);
  c->limits.triangles_estimate = n;
  if (!(n <= c->limits.max_triangles)) {
    r2i2_node *m = r2i2_node_get(root, "mesh");
    R2I2_CALL(r2i2_reader_fail(m ? m : root, "mesh",
                               "the mesh would have about %.3g triangles (outline %.4g mm^2, size_min %.4g mm, "
                               "size_max %.4g mm, grading %.4g mm), more than limits.max_triangles = %.3g; "
                               "coarsen the mesh or raise the limit (--set limits.max_triangles=%.0f)",
                               n, 1e6 * r2i2_region_area(&c->layout.outline), 1e3 * c->mesh.size_min,
                               1e3 * c->mesh.size_max, 1e3 * c->mesh.grading, c->limits.max_triangles,
                               ceil(2 * n / 1e6) * 1e6));
  }
  return 0;
}

/* ---- stages ---- */
static int read_drive(r2i2_node *node, const char *path, r2i2_drive *d)
{
  if (node->kind != R2I2_NODE_SCALAR)
    R2I2_CALL(r2i2_reader_fail(node, path, "expected a power, voltage or current such as \"3 W\", \"1.2 V\" or \"2 A\", or \"off\""));
  node->used = 1;
  if (strcmp(node->text, "off") == 0) {
    d->kind = R2I2_DRIVE_OFF;
    d->value = 0;
    return 0;
  }
  static const struct {
    r2i2_quantity q;
    r2i2_drive_kind kind;
    const char *unit;
  } kinds[] = {{R2I2_Q_POWER, R2I2_DRIVE_POWER, "W"},
               {R2I2_Q_VOLTAGE, R2I2_DRIVE_VOLTAGE, "V"},
               {R2I2_Q_CURRENT, R2I2_DRIVE_CURRENT, "A"}};
  for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; ++i) {
    double v;
    if (r2i2_quantity_parse(node->text, kinds[i].q, &v) == 0) {
      if (!(v >= 0 && v < 1e4))
        R2I2_CALL(r2i2_reader_fail(node, path, "value \"%s\" is out of range; expected 0 to 1e4 %s",
                                   node->text, kinds[i].unit));
      d->kind = v > 0 ? kinds[i].kind : R2I2_DRIVE_OFF;
      d->value = v;
      return 0;
    }
    r2i2_error_clear();
  }
  char where[1024];
  r2i2_reader_where(node, where, sizeof where);
  R2I2_FAIL(R2I2_UNIT, "%skey '%s': \"%s\" is not a power, voltage or current; expected a value "
                       "such as \"3 W\", \"1.2 V\", \"2 A\", or \"off\"", where, path, node->text);
}

/* The electrothermal integrator's tolerances in map t (solver.electrothermal, case-level
 * or a stage's): the keys found overwrite *tol and set their R2I2_STAGE_OWN_* bits. */
static int read_thermal_tolerances(r2i2_reader *rd, r2i2_node *t, const char *prefix, r2i2_stage_thermal *tol)
{
  static const char *const keys[] = {"rtol", "atol", "max_step", "sigma_tolerance"};
  static const unsigned bits[] = {R2I2_STAGE_OWN_RTOL, R2I2_STAGE_OWN_ATOL, R2I2_STAGE_OWN_MAX_STEP,
                                  R2I2_STAGE_OWN_SIGMA_TOL};
  const r2i2_quantity qs[] = {R2I2_Q_DIMENSIONLESS, R2I2_Q_TEMPERATURE_DIFF, R2I2_Q_TIME, R2I2_Q_DIMENSIONLESS};
  const r2i2_range ranges[] = {{1e-12, 1e-1, 0, 0}, {1e-12, 10, 0, 0}, R2I2_POSITIVE, {1e-12, 0.1, 0, 0}};
  double *vals[] = {&tol->rtol, &tol->atol, &tol->max_step, &tol->sigma_tol};
  for (int k = 0; k < 4; ++k) {
    char path[256];
    int found = 0;
    snprintf(path, sizeof path, "%s.%s", prefix, keys[k]);
    R2I2_CALL(r2i2_read_quantity(rd, t, keys[k], path, qs[k], ranges[k], R2I2_OPTIONAL, vals[k], &found));
    if (found)
      tol->own |= bits[k];
  }
  return 0;
}

/* A stage's `solver: {electrothermal: {rtol, atol, max_step, sigma_tolerance}}`: the
 * integrator's settings for that stage. The model's structure (fidelity, order, layers,
 * convection) is built once for every stage, so those keys are refused here. */
static int read_stage_solver(r2i2_reader *rd, r2i2_node *s, const char *path, r2i2_stage *st)
{
  r2i2_node *sv = r2i2_node_get(s, "solver");
  if (!sv)
    return 0;
  char sub[200];
  snprintf(sub, sizeof sub, "%s.solver", path);
  R2I2_CALL(r2i2_reader_expect_map(sv, sub));
  r2i2_node *t = r2i2_node_get(sv, "electrothermal");
  if (t) {
    snprintf(sub, sizeof sub, "%s.solver.electrothermal", path);
    R2I2_CALL(r2i2_reader_expect_map(t, sub));
    static const char *const whole[] = {"fidelity", "order", "layers", "convection", NULL};
    for (int k = 0; whole[k]; ++k) {
      r2i2_node *n = r2i2_node_get(t, whole[k]);
      if (n) {
        char key[256];
        snprintf(key, sizeof key, "%s.%s", sub, whole[k]);
        R2I2_CALL(r2i2_reader_fail(n, key, "is a setting of the whole case (the model is built once for all stages): "
                                   "set solver.electrothermal.%s; a stage may set rtol, atol, max_step, sigma_tolerance",
                                   whole[k]));
      }
    }
    R2I2_CALL(read_thermal_tolerances(rd, t, sub, &st->thermal));
    R2I2_CALL(r2i2_reader_close_map(t, sub, (const char *const[]){"rtol", "atol", "max_step", "sigma_tolerance", NULL}));
  }
  snprintf(sub, sizeof sub, "%s.solver", path);
  return r2i2_reader_close_map(sv, sub, (const char *const[]){"electrothermal", NULL});
}

/* A stage's `supply: {tube_length, tube_diameter, viscosity}`: the chamber fills from a
 * source at the stage's pressure through that tube (the gas's viscosity: air at 20 degC,
 * 1.81e-5 Pa s, unless given). */
static int read_stage_supply(r2i2_reader *rd, r2i2_node *s, const char *path, r2i2_stage *st)
{
  st->tube_length = 0.0;
  st->tube_diameter = 0.0;
  st->gas_viscosity = 1.81e-5;
  r2i2_node *n = r2i2_node_get(s, "supply");
  if (!n)
    return 0;
  char sub[200];
  snprintf(sub, sizeof sub, "%s.supply", path);
  R2I2_CALL(r2i2_reader_expect_map(n, sub));
  if (!(st->pressure > 0))
    R2I2_CALL(r2i2_reader_fail(n, sub, "a supply fills the chamber from a source at the stage's pressure, which must "
                               "be positive (it is %g Pa)", st->pressure));
  char key[240];
  snprintf(key, sizeof key, "%s.tube_length", sub);
  R2I2_CALL(r2i2_read_quantity(rd, n, "tube_length", key, R2I2_Q_LENGTH, (r2i2_range){1e-3, 100, 0, 0}, R2I2_REQUIRED,
                               &st->tube_length, NULL));
  snprintf(key, sizeof key, "%s.tube_diameter", sub);
  R2I2_CALL(r2i2_read_quantity(rd, n, "tube_diameter", key, R2I2_Q_LENGTH, (r2i2_range){1e-5, 0.1, 0, 0},
                               R2I2_REQUIRED, &st->tube_diameter, NULL));
  snprintf(key, sizeof key, "%s.viscosity", sub);
  R2I2_CALL(r2i2_read_quantity(rd, n, "viscosity", key, R2I2_Q_VISCOSITY, (r2i2_range){1e-7, 1, 0, 0}, R2I2_OPTIONAL,
                               &st->gas_viscosity, NULL));
  return r2i2_reader_close_map(n, sub, (const char *const[]){"tube_length", "tube_diameter", "viscosity", NULL});
}

/* Each stage's electrothermal settings: its own keys, the case-level ones for the rest. */
static void resolve_stage_solvers(r2i2_case *c)
{
  const r2i2_thermal_settings *t = &c->solver.thermal;
  for (int i = 0; i < c->nstages; ++i) {
    r2i2_stage_thermal *s = &c->stages[i].thermal;
    if (!(s->own & R2I2_STAGE_OWN_RTOL))
      s->rtol = t->rtol;
    if (!(s->own & R2I2_STAGE_OWN_ATOL))
      s->atol = t->atol;
    if (!(s->own & R2I2_STAGE_OWN_MAX_STEP))
      s->max_step = t->max_step;
    if (!(s->own & R2I2_STAGE_OWN_SIGMA_TOL))
      s->sigma_tol = t->sigma_tol;
  }
}

/* path: where the stage is in the file ("stages[2]", "stages[1].stages[0]"); index: its
 * place in the schedule; cycle: 1-based repetition inside a `repeat:` (0: none), which
 * becomes the name's suffix "-N". */
static int read_stage(r2i2_reader *rd, r2i2_node *s, const char *path, int index, int cycle, r2i2_case *c,
                      r2i2_stage *st)
{
  char sub[160];
  R2I2_CALL(r2i2_reader_expect_map(s, path));
  st->line = s->line;
  snprintf(sub, sizeof sub, "%s.name", path);
  R2I2_CALL(r2i2_read_string(s, "name", sub, R2I2_REQUIRED, st->name, sizeof st->name, NULL));
  if (cycle > 0) {
    char named[sizeof st->name];
    int w = snprintf(named, sizeof named, "%s-%d", st->name, cycle);
    if (w < 0 || (size_t)w >= sizeof named)
      R2I2_CALL(r2i2_reader_fail(r2i2_node_get(s, "name"), sub, "stage name '%s' is too long to number", st->name));
    memcpy(st->name, named, sizeof named);
  }
  for (int i = 0; i < index; ++i)
    if (strcmp(c->stages[i].name, st->name) == 0)
      R2I2_CALL(r2i2_reader_fail(r2i2_node_get(s, "name"), sub, "stage name '%s' is used twice (also stage %d)", st->name, i + 1));
  int nh = c->layout.nheaters;
  st->drive = calloc((size_t)(nh ? nh : 1), sizeof *st->drive);
  st->prescribed = calloc((size_t)(nh ? nh : 1), sizeof *st->prescribed);
  R2I2_CHECK(st->drive && st->prescribed, R2I2_MEMORY, "cannot allocate stage '%s'", st->name);

  snprintf(sub, sizeof sub, "%s.pressure", path);
  R2I2_CALL(r2i2_read_quantity(rd, s, "pressure", sub, R2I2_Q_PRESSURE, (r2i2_range){-101325.0, 1e6, 1, 0},
                               R2I2_OPTIONAL, &st->pressure, NULL));
  r2i2_node *heat = r2i2_node_get(s, "heaters");
  if (heat) {
    snprintf(sub, sizeof sub, "%s.heaters", path);
    R2I2_CALL(r2i2_reader_expect_map(heat, sub));
    for (int i = 0; i < heat->n; ++i) {
      char hp[256];
      snprintf(hp, sizeof hp, "%s.heaters.%s", path, heat->keys[i]);
      int h = r2i2_case_heater_index(c, heat->keys[i]);
      if (h < 0) {
        char names[512] = "";
        size_t len = 0;
        for (int k = 0; k < nh; ++k)
          r2i2_reader_list_add(names, sizeof names, &len, c->layout.heaters[k].name);
        R2I2_CALL(r2i2_reader_fail(heat->items[i], hp, "no heater named '%s'; heaters are: %s",
                                   heat->keys[i], nh ? names : "(none)"));
      }
      R2I2_CALL(read_drive(heat->items[i], hp, &st->drive[h]));
    }
  }
  r2i2_node *pre = r2i2_node_get(s, "sealed");
  if (pre) {
    snprintf(sub, sizeof sub, "%s.sealed", path);
    R2I2_CALL(r2i2_reader_expect_seq(pre, sub));
    for (int i = 0; i < pre->n; ++i) {
      r2i2_node *it = pre->items[i];
      it->used = 1;
      int h = it->kind == R2I2_NODE_SCALAR ? r2i2_case_heater_index(c, it->text) : -1;
      if (h < 0)
        R2I2_CALL(r2i2_reader_fail(it, sub, "\"%s\" is not a heater name", it->kind == R2I2_NODE_SCALAR ? it->text : "(list)"));
      st->prescribed[h] = 1;
    }
  }
  static const char *const untils[] = {"duration", "set", "released", "converged", "cooled", "hot", "steady", NULL};
  int until = 0, found_until = 0, found_dur = 0;
  snprintf(sub, sizeof sub, "%s.until", path);
  R2I2_CALL(r2i2_read_enum(s, "until", sub, R2I2_OPTIONAL, untils, &until, &found_until));
  st->until = (r2i2_until)until;
  snprintf(sub, sizeof sub, "%s.duration", path);
  R2I2_CALL(r2i2_read_quantity(rd, s, "duration", sub, R2I2_Q_TIME, (r2i2_range){0, 1e7, 1, 0},
                               R2I2_OPTIONAL, &st->duration, &found_dur));
  if (!found_dur)
    R2I2_CALL(r2i2_reader_misspelt(s, "duration", sub));
  if (!found_dur)
    R2I2_CALL(r2i2_reader_fail(s, sub, "missing: every stage needs a duration (with 'until', the longest it may last)"));
  snprintf(sub, sizeof sub, "%s.until_temperature", path);
  if (st->until == R2I2_UNTIL_COOLED || st->until == R2I2_UNTIL_HOT) {
    R2I2_CALL(r2i2_read_quantity(rd, s, "until_temperature", sub, R2I2_Q_TEMPERATURE, (r2i2_range){1, 2000, 0, 0},
                                 R2I2_REQUIRED, &st->until_temperature, NULL));
  } else if (r2i2_node_get(s, "until_temperature")) {
    R2I2_CALL(r2i2_reader_fail(r2i2_node_get(s, "until_temperature"), sub,
                               "until_temperature needs 'until: hot' or 'until: cooled' (this stage has until: %s)",
                               untils[until]));
  }
  (void)found_until;
  R2I2_CALL(read_stage_supply(rd, s, path, st));
  R2I2_CALL(read_stage_solver(rd, s, path, st));
  R2I2_CALL(r2i2_reader_close_map(s, path, (const char *const[]){"name", "pressure", "heaters", "sealed", "duration",
                                                                 "until", "until_temperature", "supply", "solver", NULL}));
  return 0;
}

static int read_stages(r2i2_reader *rd, r2i2_node *root, r2i2_case *c)
{
  r2i2_node *s = r2i2_node_get(root, "stages");
  if (!s)
    R2I2_CALL(r2i2_reader_misspelt(root, "stages", "stages"));
  if (!s)
    R2I2_CALL(r2i2_reader_fail(root, "stages", "missing: a case is a schedule of at least one stage"));
  R2I2_CALL(r2i2_reader_expect_seq(s, "stages"));
  if (s->n == 0)
    R2I2_CALL(r2i2_reader_fail(s, "stages", "is empty: a case needs at least one stage"));
  /* an item is a stage, or {repeat: N, stages: [...]}: the list N times, names numbered */
  long total = 0;
  int reps[4096];
  R2I2_CHECK(s->n <= 4096, R2I2_CASE, "stages: more than 4096 items");
  for (int i = 0; i < s->n; ++i) {
    r2i2_node *it = s->items[i];
    reps[i] = 0;
    if (it->kind == R2I2_NODE_MAP && r2i2_node_get(it, "repeat")) {
      char path[64];
      snprintf(path, sizeof path, "stages[%d]", i);
      double n = 0;
      char sub[96];
      snprintf(sub, sizeof sub, "%s.repeat", path);
      R2I2_CALL(r2i2_read_quantity(rd, it, "repeat", sub, R2I2_Q_DIMENSIONLESS, (r2i2_range){1, 10000, 0, 0},
                                   R2I2_REQUIRED, &n, NULL));
      if (n != (int)n)
        R2I2_CALL(r2i2_reader_fail(r2i2_node_get(it, "repeat"), sub, "expected a whole number of repetitions"));
      snprintf(sub, sizeof sub, "%s.stages", path);
      r2i2_node *list = r2i2_node_get(it, "stages");
      if (!list)
        R2I2_CALL(r2i2_reader_fail(it, sub, "missing: 'repeat' needs the list of stages to repeat"));
      R2I2_CALL(r2i2_reader_expect_seq(list, sub));
      if (list->n == 0)
        R2I2_CALL(r2i2_reader_fail(list, sub, "is empty: nothing to repeat"));
      for (int j = 0; j < list->n; ++j)
        if (list->items[j]->kind == R2I2_NODE_MAP && r2i2_node_get(list->items[j], "repeat"))
          R2I2_CALL(r2i2_reader_fail(list->items[j], sub, "a repeat inside a repeat is not supported"));
      R2I2_CALL(r2i2_reader_close_map(it, path, (const char *const[]){"repeat", "stages", NULL}));
      reps[i] = (int)n;
      total += (long)n * list->n;
    } else {
      total += 1;
    }
    R2I2_CHECK(total <= 100000, R2I2_CASE, "stages: more than 100000 stages after repetition");
  }
  c->stages = calloc((size_t)total, sizeof *c->stages);
  R2I2_CHECK(c->stages, R2I2_MEMORY, "cannot allocate %ld stages", total);
  int k = 0;
  for (int i = 0; i < s->n; ++i) {
    char path[96];
    if (!reps[i]) {
      snprintf(path, sizeof path, "stages[%d]", i);
      c->nstages = k + 1;
      R2I2_CALL(read_stage(rd, s->items[i], path, k, 0, c, &c->stages[k]));
      ++k;
      continue;
    }
    r2i2_node *list = r2i2_node_get(s->items[i], "stages");
    for (int r = 1; r <= reps[i]; ++r)
      for (int j = 0; j < list->n; ++j) {
        snprintf(path, sizeof path, "stages[%d].stages[%d]", i, j);
        c->nstages = k + 1;
        R2I2_CALL(read_stage(rd, list->items[j], path, k, r, c, &c->stages[k]));
        ++k;
      }
  }
  return 0;
}

/* `stop_after: NAME`: the schedule ends with that stage; the later ones are read and
 * checked as usual, then dropped (a study that needs the seal and the inflation only,
 * or a user who wants the first half of a long schedule, runs no more than that). */
static int read_stop_after(r2i2_node *root, r2i2_case *c)
{
  char name[sizeof c->stages[0].name];
  int found = 0;
  R2I2_CALL(r2i2_read_string(root, "stop_after", "stop_after", R2I2_OPTIONAL, name, sizeof name, &found));
  if (!found)
    return 0;
  int last = -1;
  for (int i = 0; i < c->nstages && last < 0; ++i)
    if (strcmp(c->stages[i].name, name) == 0)
      last = i;
  if (last < 0) {
    char names[512] = "", quoted[sizeof c->stages[0].name + 2];
    size_t len = 0;
    for (int i = 0; i < c->nstages; ++i) {
      snprintf(quoted, sizeof quoted, "'%s'", c->stages[i].name);
      r2i2_reader_list_add(names, sizeof names, &len, quoted);
    }
    R2I2_CALL(r2i2_reader_fail(r2i2_node_get(root, "stop_after"), "stop_after",
                               "no stage is named '%s'; expected one of the schedule's stages: %s", name, names));
  }
  for (int i = last + 1; i < c->nstages; ++i) {
    free(c->stages[i].drive);
    free(c->stages[i].prescribed);
  }
  c->dropped_stages = c->nstages - (last + 1);
  c->nstages = last + 1;
  return 0;
}

/* ---- outputs ---- */
static int read_outputs(r2i2_node *root, r2i2_case *c)
{
  c->outputs[R2I2_OUT_MESH] = 1;
  r2i2_node *o = r2i2_node_get(root, "outputs");
  if (!o)
    return 0;
  R2I2_CALL(r2i2_reader_expect_seq(o, "outputs"));
  for (int i = 0; i < o->n; ++i) {
    r2i2_node *it = o->items[i];
    it->used = 1;
    int k = 0;
    while (k < R2I2_OUT_COUNT && !(it->kind == R2I2_NODE_SCALAR && strcmp(it->text, r2i2_output_name((r2i2_output)k)) == 0))
      ++k;
    if (k == R2I2_OUT_COUNT) {
      char list[1024] = "";
      size_t len = 0;
      for (int j = 0; j < R2I2_OUT_COUNT && len < sizeof list; ++j)
        len += (size_t)snprintf(list + len, sizeof list - len, "%s%s", j ? ", " : "", r2i2_output_name((r2i2_output)j));
      char path[32];
      snprintf(path, sizeof path, "outputs[%d]", i);
      R2I2_CALL(r2i2_reader_fail(it, path, "\"%s\" is not an output; known outputs: %s",
                                 it->kind == R2I2_NODE_SCALAR ? it->text : "(list)", list));
    }
    c->outputs[k] = 1;
  }
  return 0;
}

/* ---- solver ---- */
static void solver_defaults(r2i2_solver_settings *s)
{
  s->output_interval = 0;
  s->coupling_step = 0.1;
  s->checkpoint_interval = 30.0;
  s->checkpoint_steps = 0;
  s->thermal = (r2i2_thermal_settings){R2I2_FIDELITY_SHEET, {R2I2_CONVECTION_CONSTANT, R2I2_CONVECTION_CONSTANT},
                                       1e-3, 1e-6, 1e-3, 0.5, 4, 1};
  s->seal = (r2i2_seal_settings){R2I2_SEALMODE_FUSED, NAN, 0.02, 1e-4};
  s->membrane = r2i2_membrane_settings_default();
}

r2i2_membrane_settings r2i2_membrane_settings_default(void)
{
  return (r2i2_membrane_settings){R2I2_DAMPING_KINETIC, R2I2_WRINKLE_RESOLVED, 0, 0.02, 1e-6, 1e-8, 1e-5, 2000000, 1,
                                  R2I2_CHAMBERS_CONNECTED, 1, 0, R2I2_MEMBRANE_EXPLICIT, 1, 1, 0, 1000, 1e-4};
}

/* solver.electrothermal.convection: `constant` or `natural` for both faces, or a map
 * {top: constant|natural, bottom: constant|natural} (an absent face stays constant). */
static int read_convection(r2i2_node *t, r2i2_thermal_settings *ts)
{
  const char *const kinds[] = {"constant", "natural", NULL};
  r2i2_node *n = r2i2_node_get(t, "convection");
  if (n && n->kind == R2I2_NODE_MAP) {
    n->used = 1;
    const char *const faces[] = {"top", "bottom"};
    for (int f = 0; f < 2; ++f) {
      char path[96];
      snprintf(path, sizeof path, "solver.electrothermal.convection.%s", faces[f]);
      int v = (int)ts->convection[f];
      R2I2_CALL(r2i2_read_enum(n, faces[f], path, R2I2_OPTIONAL, kinds, &v, NULL));
      ts->convection[f] = (r2i2_convection)v;
    }
    return r2i2_reader_close_map(n, "solver.electrothermal.convection", (const char *const[]){"top", "bottom", NULL});
  }
  int v = (int)ts->convection[0];
  R2I2_CALL(r2i2_read_enum(t, "convection", "solver.electrothermal.convection", R2I2_OPTIONAL, kinds, &v, NULL));
  ts->convection[0] = ts->convection[1] = (r2i2_convection)v;
  return 0;
}

static int read_solver(r2i2_reader *rd, r2i2_node *root, r2i2_case *c)
{
  r2i2_solver_settings *s = &c->solver;
  solver_defaults(s);
  r2i2_node *sv = r2i2_node_get(root, "solver");
  if (!sv)
    return 0;
  R2I2_CALL(r2i2_reader_expect_map(sv, "solver"));
  R2I2_CALL(r2i2_read_quantity(rd, sv, "output_interval", "solver.output_interval", R2I2_Q_TIME, R2I2_NONNEG,
                               R2I2_OPTIONAL, &s->output_interval, NULL));
  R2I2_CALL(r2i2_read_quantity(rd, sv, "coupling_step", "solver.coupling_step", R2I2_Q_TIME, R2I2_POSITIVE,
                               R2I2_OPTIONAL, &s->coupling_step, NULL));
  R2I2_CALL(r2i2_read_quantity(rd, sv, "checkpoint_interval", "solver.checkpoint_interval", R2I2_Q_TIME, R2I2_NONNEG,
                               R2I2_OPTIONAL, &s->checkpoint_interval, NULL));
  double ck_steps = 0;
  R2I2_CALL(r2i2_read_quantity(rd, sv, "checkpoint_steps", "solver.checkpoint_steps", R2I2_Q_DIMENSIONLESS,
                               (r2i2_range){0, 1e12, 0, 0}, R2I2_OPTIONAL, &ck_steps, NULL));
  s->checkpoint_steps = (long)ck_steps;
  r2i2_node *t = r2i2_node_get(sv, "electrothermal");
  if (t) {
    int v = (int)s->thermal.fidelity;
    long layers = s->thermal.layers;
    R2I2_CALL(r2i2_reader_expect_map(t, "solver.electrothermal"));
    R2I2_CALL(r2i2_read_enum(t, "fidelity", "solver.electrothermal.fidelity", R2I2_OPTIONAL,
                             (const char *const[]){"lumped", "sheet", "layered", NULL}, &v, NULL));
    s->thermal.fidelity = (r2i2_fidelity)v;
    R2I2_CALL(read_convection(t, &s->thermal));
    r2i2_stage_thermal tol = {s->thermal.rtol, s->thermal.atol, s->thermal.max_step, s->thermal.sigma_tol, 0};
    R2I2_CALL(read_thermal_tolerances(rd, t, "solver.electrothermal", &tol));
    s->thermal.rtol = tol.rtol;
    s->thermal.atol = tol.atol;
    s->thermal.max_step = tol.max_step;
    s->thermal.sigma_tol = tol.sigma_tol;
    R2I2_CALL(r2i2_read_int(t, "layers", "solver.electrothermal.layers", R2I2_OPTIONAL, 1, 64, &layers, NULL));
    s->thermal.layers = (int)layers;
    long order = s->thermal.order;
    R2I2_CALL(r2i2_read_int(t, "order", "solver.electrothermal.order", R2I2_OPTIONAL, 1, 2, &order, NULL));
    s->thermal.order = (int)order;
    R2I2_CALL(r2i2_reader_close_map(t, "solver.electrothermal",
                                    (const char *const[]){"fidelity", "convection", "sigma_tolerance", "rtol", "atol", "max_step", "layers", "order", NULL}));
  }
  r2i2_node *se = r2i2_node_get(sv, "seal");
  if (se) {
    int v = (int)s->seal.mode;
    R2I2_CALL(r2i2_reader_expect_map(se, "solver.seal"));
    R2I2_CALL(r2i2_read_enum(se, "mode", "solver.seal.mode", R2I2_OPTIONAL, (const char *const[]){"fused", "cohesive", NULL}, &v, NULL));
    s->seal.mode = (r2i2_seal_mode)v;
    R2I2_CALL(r2i2_read_quantity(rd, se, "load_pressure", "solver.seal.load_pressure", R2I2_Q_PRESSURE,
                                 (r2i2_range){0, 1e6, 1, 0}, R2I2_OPTIONAL, &s->seal.load_pressure, NULL));
    R2I2_CALL(r2i2_read_quantity(rd, se, "load_radius", "solver.seal.load_radius", R2I2_Q_LENGTH,
                                 (r2i2_range){1e-5, 10, 0, 0}, R2I2_OPTIONAL, &s->seal.load_radius, NULL));
    R2I2_CALL(r2i2_read_quantity(rd, se, "viscosity", "solver.seal.viscosity", R2I2_Q_TIME, R2I2_NONNEG,
                                 R2I2_OPTIONAL, &s->seal.viscosity, NULL));
    R2I2_CALL(r2i2_reader_close_map(se, "solver.seal",
                                    (const char *const[]){"mode", "load_pressure", "load_radius", "viscosity", NULL}));
  }
  r2i2_node *m = r2i2_node_get(sv, "membrane");
  if (m) {
    r2i2_membrane_settings *ms = &s->membrane;
    int v = (int)ms->damping;
    long th = ms->threads, steps = ms->max_steps, inc = ms->increments, lev = ms->coarse_levels;
    R2I2_CALL(r2i2_reader_expect_map(m, "solver.membrane"));
    R2I2_CALL(r2i2_read_enum(m, "damping", "solver.membrane.damping", R2I2_OPTIONAL, (const char *const[]){"kinetic", "rayleigh", NULL}, &v, NULL));
    ms->damping = (r2i2_damping)v;
    v = (int)ms->wrinkles;
    R2I2_CALL(r2i2_read_enum(m, "wrinkles", "solver.membrane.wrinkles", R2I2_OPTIONAL, (const char *const[]){"resolved", "tension_field", NULL}, &v, NULL));
    ms->wrinkles = (r2i2_wrinkle_mode)v;
    R2I2_CALL(r2i2_read_quantity(rd, m, "mass_scaling", "solver.membrane.mass_scaling", R2I2_Q_TIME, R2I2_NONNEG, R2I2_OPTIONAL, &ms->mass_scaling, NULL));
    R2I2_CALL(r2i2_read_quantity(rd, m, "ramp_time", "solver.membrane.ramp_time", R2I2_Q_TIME, R2I2_NONNEG, R2I2_OPTIONAL, &ms->ramp_time, NULL));
    R2I2_CALL(r2i2_read_quantity(rd, m, "residual_tol", "solver.membrane.residual_tol", R2I2_Q_DIMENSIONLESS, (r2i2_range){1e-12, 1, 0, 0}, R2I2_OPTIONAL, &ms->residual_tol, NULL));
    R2I2_CALL(r2i2_read_quantity(rd, m, "energy_tol", "solver.membrane.energy_tol", R2I2_Q_DIMENSIONLESS, (r2i2_range){1e-14, 1, 0, 0}, R2I2_OPTIONAL, &ms->energy_tol, NULL));
    R2I2_CALL(r2i2_read_quantity(rd, m, "imperfection", "solver.membrane.imperfection", R2I2_Q_LENGTH, (r2i2_range){-0.1, 0.1, 0, 0}, R2I2_OPTIONAL, &ms->imperfection, NULL));
    R2I2_CALL(r2i2_read_int(m, "max_steps", "solver.membrane.max_steps", R2I2_OPTIONAL, 1, 1000000000L, &steps, NULL));
    R2I2_CALL(r2i2_read_int(m, "threads", "solver.membrane.threads", R2I2_OPTIONAL, 1, 256, &th, NULL));
    ms->max_steps = steps;
    ms->threads = (int)th;
    v = (int)ms->chambers;
    R2I2_CALL(r2i2_read_enum(m, "chambers", "solver.membrane.chambers", R2I2_OPTIONAL, (const char *const[]){"connected", "inlet", NULL}, &v, NULL));
    ms->chambers = (r2i2_chamber_mode)v;
    R2I2_CALL(r2i2_read_int(m, "increments", "solver.membrane.increments", R2I2_OPTIONAL, 1, 10000, &inc, NULL));
    ms->increments = (int)inc;
    R2I2_CALL(r2i2_read_bool(m, "heater_laminate", "solver.membrane.heater_laminate", R2I2_OPTIONAL, &ms->heater_laminate, NULL));
    v = (int)ms->method;
    R2I2_CALL(r2i2_read_enum(m, "method", "solver.membrane.method", R2I2_OPTIONAL, (const char *const[]){"explicit", "quasistatic", NULL}, &v, NULL));
    ms->method = (r2i2_membrane_method)v;
    R2I2_CALL(r2i2_read_bool(m, "bending", "solver.membrane.bending", R2I2_OPTIONAL, &ms->bending, NULL));
    R2I2_CALL(r2i2_read_bool(m, "certify", "solver.membrane.certify", R2I2_OPTIONAL, &ms->certify, NULL));
    R2I2_CALL(r2i2_read_int(m, "coarse_levels", "solver.membrane.coarse_levels", R2I2_OPTIONAL, 0, 3, &lev, NULL));
    ms->coarse_levels = (int)lev;
    long smooth = ms->coarse_smoothing;
    R2I2_CALL(r2i2_read_int(m, "coarse_smoothing", "solver.membrane.coarse_smoothing", R2I2_OPTIONAL, 0, 1000000L,
                            &smooth, NULL));
    ms->coarse_smoothing = smooth;
    R2I2_CALL(r2i2_read_quantity(rd, m, "handoff_tol", "solver.membrane.handoff_tol", R2I2_Q_DIMENSIONLESS, (r2i2_range){0, 1, 0, 0}, R2I2_OPTIONAL, &ms->handoff_tol, NULL));
    const r2i2_material *ht = &c->materials[R2I2_CARD_HEATER];
    if (ms->heater_laminate && !isfinite(r2i2_material_value(ht, R2I2_HEATER_YOUNGS_MODULUS)))
      R2I2_CALL(r2i2_reader_fail(r2i2_node_get(m, "heater_laminate"), "solver.membrane.heater_laminate",
                                 "'on' needs the heater card's youngs_modulus, which card '%s' (%s) does not give; add "
                                 "it to the card, set it under materials.overrides.heater, or set heater_laminate: off",
                                 ht->card, ht->file));
    R2I2_CALL(r2i2_reader_close_map(m, "solver.membrane",
                                    (const char *const[]){"damping", "wrinkles", "mass_scaling", "ramp_time", "residual_tol",
                                                          "energy_tol", "imperfection", "max_steps", "threads", "chambers", "increments",
                                                          "heater_laminate", "method", "bending", "certify", "coarse_levels", "coarse_smoothing", "handoff_tol", NULL}));
  }
  R2I2_CALL(r2i2_reader_close_map(sv, "solver", (const char *const[]){"output_interval", "coupling_step", "checkpoint_interval", "checkpoint_steps", "electrothermal", "seal", "membrane", NULL}));
  return 0;
}

/* ---- probes and the initial temperature ---- */

/* The value as written, for messages: a scalar's text, "[a, b, c]" for a flat list. */
static const char *written(const r2i2_node *n, char *buf, size_t len)
{
  if (n->kind == R2I2_NODE_SCALAR)
    snprintf(buf, len, "\"%s\"", n->text);
  else if (n->kind == R2I2_NODE_MAP)
    snprintf(buf, len, "a map");
  else {
    size_t k = (size_t)snprintf(buf, len, "[");
    for (int i = 0; i < n->n && k < len; ++i)
      k += (size_t)snprintf(buf + k, len - k, "%s%s", i ? ", " : "",
                            n->items[i]->kind == R2I2_NODE_SCALAR ? n->items[i]->text : "...");
    if (k < len)
      snprintf(buf + k, len - k, "]");
  }
  return buf;
}

/* `probes: {NAME: [x, y], ...}`: named points where the electrothermal physics reports the
 * temperature. Coordinates are read like the geometry's points: bare numbers take
 * geometry.units, a value with its own unit wins. Each point must lie on the device (inside
 * the outline or on it); a name becomes a CSV column and a summary.json key, so it is one
 * word of letters, digits, '_' and '-'. A name written twice is refused by the YAML reader
 * itself (duplicate key, with both lines). */
static int read_probes(r2i2_reader *rd, r2i2_node *root, r2i2_case *c)
{
  r2i2_node *p = r2i2_node_get(root, "probes");
  if (!p)
    return 0;
  R2I2_CALL(r2i2_reader_expect_map(p, "probes"));
  c->probes = calloc((size_t)(p->n ? p->n : 1), sizeof *c->probes);
  R2I2_CHECK(c->probes, R2I2_MEMORY, "cannot allocate %d probes", p->n);
  r2i2_node *geo = r2i2_node_get(root, "geometry");
  r2i2_node *units = geo && geo->kind == R2I2_NODE_MAP ? r2i2_node_get(geo, "units") : NULL;
  const char *unit = units && units->kind == R2I2_NODE_SCALAR ? units->text : NULL;
  for (int i = 0; i < p->n; ++i) {
    r2i2_node *it = p->items[i];
    char path[160], was[256];
    snprintf(path, sizeof path, "probes.%s", p->keys[i]);
    const char *k = p->keys[i];
    int ok = k[0] != '\0' && strlen(k) < sizeof c->probes[0].name;
    for (const char *q = k; ok && *q; ++q)
      ok = (*q >= 'a' && *q <= 'z') || (*q >= 'A' && *q <= 'Z') || (*q >= '0' && *q <= '9') || *q == '_' || *q == '-';
    if (!ok)
      R2I2_CALL(r2i2_reader_fail(it, path, "probe name '%s' is not one word; expected up to %zu letters, digits, "
                                           "'_' or '-' (it names a CSV column and a summary.json key)",
                                 k, sizeof c->probes[0].name - 1));
    if (it->kind != R2I2_NODE_SEQ || it->n != 2)
      R2I2_CALL(r2i2_reader_fail(it, path, "value %s is not a point; expected [x, y], two lengths (%s%s), such as "
                                           "[14 mm, 0 mm]",
                                 written(it, was, sizeof was),
                                 unit ? "bare numbers in geometry.units, " : "each with its unit: geometry.units is not set",
                                 unit ? unit : ""));
    written(it, was, sizeof was);
    r2i2_probe *pr = &c->probes[c->nprobes];
    snprintf(pr->name, sizeof pr->name, "%s", k);
    pr->line = it->line;
    r2i2_point pt;
    rd->length_unit = unit;
    int rc = r2i2_read_point_node(rd, it, path, &pt);
    rd->length_unit = NULL;
    R2I2_CALL(rc);
    pr->x = pt.x;
    pr->y = pt.y;
    int in = r2i2_point_in_region(pt, &c->layout.outline);
    R2I2_CALL(in < 0 ? in : 0);
    if (!in)
      R2I2_CALL(r2i2_reader_fail(it, path, "the point %s = (%.6g, %.6g) mm lies outside the device outline; "
                                           "expected a point on the device (inside the outline or on it)",
                                 was, 1e3 * pt.x, 1e3 * pt.y));
    c->nprobes++;
  }
  return 0;
}

/* `initial_temperature: 40 degC` (top level: it is the state of the device when the
 * schedule starts, not a property of the air around it nor a setting of a solver; the
 * environment card's ambient_temperature stays the air's). Above 0 K and below the sheet
 * card's max_temperature when it has one (the health limit the run would stop at). */
static int read_initial_temperature(r2i2_reader *rd, r2i2_node *root, r2i2_case *c)
{
  c->initial_temperature = NAN;
  int found = 0;
  r2i2_node *node = r2i2_node_get(root, "initial_temperature");
  char was[128] = "";
  if (node && node->kind == R2I2_NODE_SCALAR)
    snprintf(was, sizeof was, "%s", node->text); /* as written: the read rewrites it in SI */
  R2I2_CALL(r2i2_read_quantity(rd, root, "initial_temperature", "initial_temperature", R2I2_Q_TEMPERATURE,
                               (r2i2_range){0, 1e4, 1, 0}, R2I2_OPTIONAL, &c->initial_temperature, &found));
  if (!found)
    return 0;
  const r2i2_material *sh = &c->materials[R2I2_CARD_SHEET];
  const r2i2_property *mx = r2i2_material_prop(sh, R2I2_SHEET_MAX_TEMPERATURE);
  if (mx && !(c->initial_temperature < mx->value))
    R2I2_CALL(r2i2_reader_fail(node, "initial_temperature",
                               "value \"%s\" (%.6g K) is not below the sheet card's max_temperature %.6g K (card "
                               "'%s', %s); expected a temperature the laminate survives",
                               was, c->initial_temperature, mx->value, sh->card, sh->file));
  return 0;
}

/* ---- the case ---- */
static int read_case(r2i2_case *c, r2i2_log *log)
{
  r2i2_reader rd = {c->tree, NULL};
  r2i2_node *root = r2i2_tree_root(c->tree);
  R2I2_CALL(r2i2_reader_expect_map(root, "(document)"));
  long schema = 0;
  R2I2_CALL(r2i2_read_int(root, "schema", "schema", R2I2_REQUIRED, 1, 1, &schema, NULL));
  R2I2_CALL(r2i2_read_string(root, "name", "name", R2I2_REQUIRED, c->name, sizeof c->name, NULL));
  R2I2_CALL(r2i2_read_string(root, "description", "description", R2I2_OPTIONAL, c->description,
                             sizeof c->description, NULL));
  r2i2_node *geo = r2i2_node_get(root, "geometry");
  if (!geo)
    R2I2_CALL(r2i2_reader_misspelt(root, "geometry", "geometry"));
  if (!geo)
    R2I2_CALL(r2i2_reader_fail(root, "geometry", "missing: a case needs a geometry with at least an outline"));
  R2I2_CALL(r2i2_case_read_geometry(&rd, geo, c->dir, log, &c->layout));
  R2I2_CALL(read_materials(&rd, root, c));
  R2I2_CALL(read_mesh(&rd, root, c));
  R2I2_CALL(read_limits(&rd, root, c));
  R2I2_CALL(read_stages(&rd, root, c));
  R2I2_CALL(read_stop_after(root, c));
  R2I2_CALL(read_outputs(root, c));
  R2I2_CALL(read_solver(&rd, root, c));
  resolve_stage_solvers(c);
  R2I2_CALL(read_initial_temperature(&rd, root, c));
  R2I2_CALL(read_probes(&rd, root, c));
  (void)r2i2_node_get(root, "inverse"); /* read and checked by src/opt (`r2i2 inverse`) */
  R2I2_CALL(r2i2_reader_close_map(root, "", (const char *const[]){"schema", "name", "description", "geometry", "materials",
                                                                   "mesh", "limits", "stages", "stop_after", "outputs",
                                                                   "solver", "inverse", "initial_temperature", "probes", NULL}));
  return 0;
}

int r2i2_case_load(const char *case_dir, int nsets, const char *const *sets, r2i2_log *log,
                   r2i2_case **out)
{
  *out = NULL;
  struct stat st;
  R2I2_CHECK(stat(case_dir, &st) == 0, R2I2_MISSING, "case directory '%s' does not exist (%s)", case_dir, strerror(errno));
  R2I2_CHECK(S_ISDIR(st.st_mode), R2I2_MISSING, "'%s' is not a directory; expected a case directory holding case.yaml", case_dir);
  r2i2_case *c = calloc(1, sizeof *c);
  R2I2_CHECK(c, R2I2_MEMORY, "cannot allocate the case");
  int rc = 0;
  snprintf(c->dir, sizeof c->dir, "%s", case_dir);
  size_t len = strlen(c->dir);
  while (len > 1 && c->dir[len - 1] == '/')
    c->dir[--len] = '\0';
  snprintf(c->file, sizeof c->file, "%s/case.yaml", c->dir);
  r2i2_layout_init(&c->layout);
  R2I2_CHECK_GOTO(rc, fail, stat(c->file, &st) == 0, R2I2_MISSING, "%s: no case file (a case directory holds case.yaml)", c->file);
  R2I2_CALL_GOTO(rc, fail, r2i2_tree_load(c->file, &c->tree));
  for (int i = 0; i < nsets; ++i)
    R2I2_CALL_GOTO(rc, fail, r2i2_tree_set(c->tree, sets[i]));
  R2I2_CALL_GOTO(rc, fail, read_case(c, log));
  r2i2_log_debug(log, "case '%s' read from %s: %d heater(s), %d seal(s), %d stage(s)", c->name, c->file,
                 c->layout.nheaters, c->layout.nseals, c->nstages);
  if (c->dropped_stages > 0)
    r2i2_log_info(log, "%s: stop_after '%s': the schedule ends there, %d later stage(s) not run", c->file,
                  c->stages[c->nstages - 1].name, c->dropped_stages);
  *out = c;
  return 0;
fail:
  r2i2_case_destroy(&c);
  return rc;
}

void r2i2_case_destroy(r2i2_case **c)
{
  if (!c || !*c)
    return;
  r2i2_case *p = *c;
  r2i2_layout_free(&p->layout);
  for (int i = 0; i < p->nstages; ++i) {
    free(p->stages[i].drive);
    free(p->stages[i].prescribed);
  }
  free(p->stages);
  free(p->probes);
  r2i2_tree_destroy(&p->tree);
  free(p);
  *c = NULL;
}

int r2i2_case_write_resolved(const r2i2_case *c, FILE *out)
{
  fprintf(out, "# r2i2 %s: the case as resolved, every quantity in SI units\n", R2I2_VERSION);
  R2I2_CALL(r2i2_tree_emit(c->tree, out));
  fprintf(out, "resolved_stage_solvers: # each stage's electrothermal integrator (its own key, or solver.electrothermal)\n");
  static const char *const keys[] = {"rtol", "atol", "max_step", "sigma_tolerance"};
  static const char *const units[] = {"", " K", " s", ""};
  for (int i = 0; i < c->nstages; ++i) {
    const r2i2_stage_thermal *t = &c->stages[i].thermal;
    const double v[] = {t->rtol, t->atol, t->max_step, t->sigma_tol};
    fprintf(out, "  - stage: \"%s\"\n    electrothermal:\n", c->stages[i].name);
    for (int k = 0; k < 4; ++k)
      fprintf(out, "      %s: %.10g%s # %s\n", keys[k], v[k], units[k],
              t->own & (1u << k) ? "the stage's own" : "solver.electrothermal");
  }
  fprintf(out, "resolved_materials:\n");
  for (int k = 0; k < R2I2_CARD_KIND_COUNT; ++k) {
    const r2i2_material *m = &c->materials[k];
    fprintf(out, "  %s:\n    card: %s\n    file: \"%s\"\n    properties:\n", m->role, m->card, m->file);
    for (int i = 0; i < m->nprops; ++i) {
      const r2i2_property *p = &m->props[i];
      if (!p->set)
        continue;
      fprintf(out, "      %s:\n", p->def->name);
      if (p->def->qx == R2I2_Q_COUNT) {
        fprintf(out, "        value: %.10g\n        unit: \"%s\"\n", p->value, r2i2_quantity_si_unit(p->def->q));
      } else {
        fprintf(out, "        x: [");
        for (int j = 0; j < p->ntable; ++j)
          fprintf(out, "%s%.10g", j ? ", " : "", p->x[j]);
        fprintf(out, "]\n        x_unit: \"%s\"\n        y: [", r2i2_quantity_si_unit(p->def->qx));
        for (int j = 0; j < p->ntable; ++j)
          fprintf(out, "%s%.10g", j ? ", " : "", p->y[j]);
        fprintf(out, "]\n        y_unit: \"%s\"\n", r2i2_quantity_si_unit(p->def->q));
      }
      fprintf(out, "        source: \"%s\"\n        from: \"%s\"\n", p->source, p->origin);
    }
  }
  return ferror(out) ? r2i2_error_set(R2I2_IO, __FILE__, __LINE__, __func__, "cannot write resolved.yaml") : 0;
}
