/* Meshing a layout with gmsh (through src/mesh/gmsh.c).
 *
 * Every region polygon becomes an OpenCASCADE plane surface and every electrode
 * segment a line; one boolean fragment of all of them gives a conforming partition
 * of the outline whose curves are exactly the layout's boundaries. Surfaces and
 * curves are then identified geometrically (point in polygon, point on segment), so
 * nothing depends on how gmsh numbers the fragments.
 *
 * The model is built in millimetres: OpenCASCADE's tolerances (1e-7 model units) are
 * meant for parts of order 1 to 1000 units, not 0.1 m. Coordinates go back to metres
 * when the mesh is read. */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "core/log.h"
#include "mesh/gmsh_api.h"
#include "mesh/mesh.h"

#define MM_PER_M 1e3
#define DEG_PER_RAD 57.29577951308232
/* A point closer than this (mm) to a layout segment lies on it: far below any feature
 * of a layout (0.1 mm and up), far above the round-off of coordinates of 100 mm. */
#define ON_TOL_MM 1e-6
/* Geometric tolerance handed to OpenCASCADE (mm). */
#define OCC_TOL_MM 1e-7
/* Samples per size_min along each graded curve in the Distance field. */
#define SAMPLES_PER_SIZE 4.0
/* Cap on the total number of Distance field samples. */
#define MAX_SAMPLES 400000.0

void r2i2_mesh_opts_default(r2i2_mesh_opts *o)
{
  o->size_max = 2e-3;
  o->size_min = 0.5e-3;
  o->grading = 5e-3;
  o->min_angle_warn = 20;
  o->optimize = 1;
  o->threads = 1;
}

/* ---- plane geometry ---- */

/* Distance from p to segment a-b. */
static double seg_dist(const double p[2], double ax, double ay, double bx, double by)
{
  double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((p[0] - ax) * dx + (p[1] - ay) * dy) / l2 : 0;
  t = t < 0 ? 0 : t > 1 ? 1 : t;
  return hypot(p[0] - ax - t * dx, p[1] - ay - t * dy);
}

/* 1 if the straight curve a-b (mm) lies on one segment of ring r (m). */
static int ring_has_curve(const r2i2_ring *r, const double a[2], const double b[2])
{
  for (int i = 0; i < r->n; ++i) {
    const r2i2_point *p = &r->pts[i], *q = &r->pts[(i + 1) % r->n];
    double px = p->x * MM_PER_M, py = p->y * MM_PER_M, qx = q->x * MM_PER_M,
           qy = q->y * MM_PER_M;
    if (seg_dist(a, px, py, qx, qy) < ON_TOL_MM && seg_dist(b, px, py, qx, qy) < ON_TOL_MM)
      return 1;
  }
  return 0;
}

static int region_has_curve(const r2i2_region *g, const double a[2], const double b[2])
{
  for (int i = 0; i < g->n; ++i) {
    if (ring_has_curve(&g->polys[i].outer, a, b))
      return 1;
    for (int h = 0; h < g->polys[i].nholes; ++h)
      if (ring_has_curve(&g->polys[i].holes[h], a, b))
        return 1;
  }
  return 0;
}

/* Even-odd test: does the horizontal ray from (x, y) cross ring r an odd number of times? */
static int ring_contains(const r2i2_ring *r, double x, double y)
{
  int in = 0;
  for (int i = 0, j = r->n - 1; i < r->n; j = i++) {
    const r2i2_point *p = &r->pts[i], *q = &r->pts[j];
    if ((p->y > y) != (q->y > y) && x < p->x + (y - p->y) * (q->x - p->x) / (q->y - p->y))
      in = !in;
  }
  return in;
}

static int region_contains(const r2i2_region *g, double x, double y)
{
  for (int i = 0; i < g->n; ++i) {
    const r2i2_polygon *p = &g->polys[i];
    int in = ring_contains(&p->outer, x, y);
    for (int h = 0; in && h < p->nholes; ++h)
      if (ring_contains(&p->holes[h], x, y))
        in = 0;
    if (in)
      return 1;
  }
  return 0;
}

/* ---- the work of one meshing job ---- */

typedef struct {
  int nelec;
  const r2i2_electrode **elec;  /* heater by heater, in layout order */
  int *elec_heater;
  int nobject, ntool, nlines;    /* (dim, tag) pairs for the fragments */
  int *object, *tool, *lines;
  int ncurves;
  int *curves;
  double *ends;                  /* 4 per curve: end points, mm */
  unsigned char *graded;         /* curve carries the fine size */
  unsigned char *on_elec;        /* ncurves * nelec */
  size_t **curve_edges;          /* gmsh node tags, 2 per edge */
  size_t *curve_nedges;
  int nsurf;
  int *surfs;
  size_t **surf_tri;             /* gmsh node tags, 3 per triangle */
  size_t *surf_ntri;
  size_t nall;                   /* all gmsh nodes */
  size_t *node_tags;
  double *node_xy;               /* mm */
  size_t maxtag;
  int *compact;                  /* gmsh tag -> r2i2 node, -1 none */
} mesh_work;

static void work_free(mesh_work *w)
{
  free(w->elec);
  free(w->elec_heater);
  free(w->object);
  free(w->tool);
  free(w->lines);
  for (int i = 0; i < w->ncurves; ++i)
    free(w->curve_edges ? w->curve_edges[i] : NULL);
  free(w->curve_edges);
  free(w->curve_nedges);
  free(w->curves);
  free(w->ends);
  free(w->graded);
  free(w->on_elec);
  for (int i = 0; i < w->nsurf; ++i)
    free(w->surf_tri ? w->surf_tri[i] : NULL);
  free(w->surf_tri);
  free(w->surf_ntri);
  free(w->surfs);
  free(w->node_tags);
  free(w->node_xy);
  free(w->compact);
}

static int check_opts(const r2i2_mesh_opts *o)
{
  R2I2_CHECK(o->size_min > 0 && isfinite(o->size_min), R2I2_CASE,
             "mesh size_min is %g m; expected a positive length", o->size_min);
  R2I2_CHECK(o->size_max >= o->size_min && isfinite(o->size_max), R2I2_CASE,
             "mesh size_max is %g m; expected a length at least size_min (%g m)", o->size_max,
             o->size_min);
  R2I2_CHECK(o->grading > 0 && isfinite(o->grading), R2I2_CASE,
             "mesh grading is %g m; expected a positive distance", o->grading);
  R2I2_CHECK(o->threads >= 1, R2I2_CASE, "mesh threads is %d; expected 1 or more", o->threads);
  return 0;
}

/* Count parts and electrodes; reject what gmsh could only fail on obscurely. */
static int plan(const r2i2_layout *L, mesh_work *w)
{
  R2I2_CHECK(L->outline.n > 0, R2I2_GEOMETRY, "the layout has an empty outline: nothing to mesh");
  int ntool = L->perimeter.n, nlines = 0, nelec = 0;
  for (int h = 0; h < L->nheaters; ++h) {
    const r2i2_heater *H = &L->heaters[h];
    R2I2_CHECK(H->shape.n > 0, R2I2_GEOMETRY, "heater '%s' has an empty shape", H->name);
    ntool += H->shape.n;
    for (int e = 0; e < H->nelectrodes; ++e) {
      const r2i2_electrode *E = &H->electrodes[e];
      if (E->kind == R2I2_ELECTRODE_SEGMENT) {
        double a[2] = {E->a.x * MM_PER_M, E->a.y * MM_PER_M};
        R2I2_CHECK(hypot(E->b.x * MM_PER_M - a[0], E->b.y * MM_PER_M - a[1]) > ON_TOL_MM,
                   R2I2_GEOMETRY,
                   "electrode '%s' of heater '%s' is a segment of zero length at (%g, %g) mm",
                   E->name, H->name, a[0], a[1]);
        nlines += 1;
      } else {
        R2I2_CHECK(E->pad.n > 0, R2I2_GEOMETRY,
                   "electrode '%s' of heater '%s' is a pad with an empty region", E->name,
                   H->name);
        ntool += E->pad.n;
      }
      ++nelec;
    }
  }
  for (int s = 0; s < L->nseals; ++s) {
    R2I2_CHECK(L->seals[s].shape.n > 0, R2I2_GEOMETRY, "seal '%s' has an empty shape",
               L->seals[s].name);
    ntool += L->seals[s].shape.n;
  }
  w->object = malloc(2 * (size_t)L->outline.n * sizeof *w->object);
  w->tool = malloc(2 * (size_t)(ntool > 0 ? ntool : 1) * sizeof *w->tool);
  w->lines = malloc(2 * (size_t)(nlines > 0 ? nlines : 1) * sizeof *w->lines);
  w->elec = malloc((size_t)(nelec > 0 ? nelec : 1) * sizeof *w->elec);
  w->elec_heater = malloc((size_t)(nelec > 0 ? nelec : 1) * sizeof *w->elec_heater);
  R2I2_CHECK(w->object && w->tool && w->lines && w->elec && w->elec_heater, R2I2_MEMORY,
             "cannot allocate the parts of a layout with %d regions", ntool);
  for (int h = 0; h < L->nheaters; ++h)
    for (int e = 0; e < L->heaters[h].nelectrodes; ++e) {
      w->elec[w->nelec] = &L->heaters[h].electrodes[e];
      w->elec_heater[w->nelec++] = h;
    }
  return 0;
}

/* ---- geometry ---- */

static int add_ring(const r2i2_ring *r, const char *what, int *loop)
{
  R2I2_CHECK(r->n >= 3, R2I2_GEOMETRY, "%s has a ring of %d points; a ring needs at least 3",
             what, r->n);
  int rc = 0, *pts = malloc(2 * (size_t)r->n * sizeof *pts), *lines = pts ? pts + r->n : NULL;
  R2I2_CHECK(pts, R2I2_MEMORY, "cannot allocate a ring of %d points", r->n);
  for (int i = 0; i < r->n; ++i) {
    const r2i2_point *p = &r->pts[i], *q = &r->pts[(i + 1) % r->n];
    R2I2_CHECK_GOTO(rc, done,
                    hypot(q->x - p->x, q->y - p->y) * MM_PER_M > ON_TOL_MM, R2I2_GEOMETRY,
                    "%s has two coincident consecutive vertices at (%g, %g) mm", what,
                    p->x * MM_PER_M, p->y * MM_PER_M);
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_add_point(p->x * MM_PER_M, p->y * MM_PER_M, &pts[i]));
  }
  for (int i = 0; i < r->n; ++i)
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_add_line(pts[i], pts[(i + 1) % r->n], &lines[i]));
  R2I2_CALL_GOTO(rc, done, r2i2_gmsh_add_curve_loop(lines, r->n, loop));
done:
  free(pts);
  return rc;
}

/* One plane surface per polygon of g, appended as (2, tag) pairs to dt[*n..]. */
static int add_region(const r2i2_region *g, const char *what, int *dt, int *n)
{
  for (int i = 0; i < g->n; ++i) {
    const r2i2_polygon *p = &g->polys[i];
    int rc = 0, *loops = malloc((size_t)(1 + p->nholes) * sizeof *loops);
    R2I2_CHECK(loops, R2I2_MEMORY, "cannot allocate %d curve loops", 1 + p->nholes);
    R2I2_CALL_GOTO(rc, done, add_ring(&p->outer, what, &loops[0]));
    for (int h = 0; h < p->nholes; ++h)
      R2I2_CALL_GOTO(rc, done, add_ring(&p->holes[h], what, &loops[1 + h]));
    dt[2 * *n] = 2;
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_add_plane_surface(loops, 1 + p->nholes, &dt[2 * *n + 1]));
    ++*n;
  done:
    free(loops);
    R2I2_CALL(rc);
  }
  return 0;
}

static int build_geometry(const r2i2_layout *L, mesh_work *w)
{
  char what[200];
  R2I2_CALL(add_region(&L->outline, "the outline", w->object, &w->nobject));
  R2I2_CALL(add_region(&L->perimeter, "the perimeter band", w->tool, &w->ntool));
  for (int h = 0; h < L->nheaters; ++h) {
    const r2i2_heater *H = &L->heaters[h];
    snprintf(what, sizeof what, "heater '%s'", H->name);
    R2I2_CALL(add_region(&H->shape, what, w->tool, &w->ntool));
    for (int e = 0; e < H->nelectrodes; ++e) {
      const r2i2_electrode *E = &H->electrodes[e];
      if (E->kind == R2I2_ELECTRODE_PAD) {
        snprintf(what, sizeof what, "the pad of electrode '%s' of heater '%s'", E->name,
                 H->name);
        R2I2_CALL(add_region(&E->pad, what, w->tool, &w->ntool));
      } else {
        int a, b;
        R2I2_CALL(r2i2_gmsh_add_point(E->a.x * MM_PER_M, E->a.y * MM_PER_M, &a));
        R2I2_CALL(r2i2_gmsh_add_point(E->b.x * MM_PER_M, E->b.y * MM_PER_M, &b));
        w->lines[2 * w->nlines] = 1;
        R2I2_CALL(r2i2_gmsh_add_line(a, b, &w->lines[2 * w->nlines + 1]));
        ++w->nlines;
      }
    }
  }
  for (int s = 0; s < L->nseals; ++s) {
    snprintf(what, sizeof what, "seal '%s'", L->seals[s].name);
    R2I2_CALL(add_region(&L->seals[s].shape, what, w->tool, &w->ntool));
  }
  /* Surfaces first, then lines into the resulting surfaces: gmsh 4.8 fragmenting
   * surfaces and lines in one call keeps some of the original surfaces. */
  if (w->ntool > 0)
    R2I2_CALL(r2i2_gmsh_fragment(w->object, w->nobject, w->tool, w->ntool));
  if (w->nlines > 0) {
    int *surfs = NULL, ns = 0, rc = 0;
    R2I2_CALL(r2i2_gmsh_occ_entities(2, &surfs, &ns));
    int *dt = malloc(2 * (size_t)(ns > 0 ? ns : 1) * sizeof *dt);
    R2I2_CHECK_GOTO(rc, done, dt, R2I2_MEMORY, "cannot allocate %d surfaces", ns);
    for (int i = 0; i < ns; ++i) {
      dt[2 * i] = 2;
      dt[2 * i + 1] = surfs[i];
    }
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_fragment(dt, ns, w->lines, w->nlines));
  done:
    free(dt);
    free(surfs);
    R2I2_CALL(rc);
  }
  R2I2_CALL(r2i2_gmsh_synchronize());
  return 0;
}

/* Which layout curves does each fragment curve lie on? */
static int classify_curves(const r2i2_layout *L, mesh_work *w)
{
  R2I2_CALL(r2i2_gmsh_entities(1, &w->curves, &w->ncurves));
  size_t nc = (size_t)(w->ncurves > 0 ? w->ncurves : 1);
  w->ends = malloc(4 * nc * sizeof *w->ends);
  w->graded = calloc(nc, 1);
  w->on_elec = calloc(nc * (size_t)(w->nelec > 0 ? w->nelec : 1), 1);
  w->curve_edges = calloc(nc, sizeof *w->curve_edges);
  w->curve_nedges = calloc(nc, sizeof *w->curve_nedges);
  R2I2_CHECK(w->ends && w->graded && w->on_elec && w->curve_edges && w->curve_nedges,
             R2I2_MEMORY, "cannot allocate data for %d curves", w->ncurves);
  for (int c = 0; c < w->ncurves; ++c) {
    double *a = &w->ends[4 * c], *b = a + 2;
    R2I2_CALL(r2i2_gmsh_curve_ends(w->curves[c], a, b));
    for (int e = 0; e < w->nelec; ++e) {
      const r2i2_electrode *E = w->elec[e];
      int on;
      if (E->kind == R2I2_ELECTRODE_SEGMENT) {
        double ax = E->a.x * MM_PER_M, ay = E->a.y * MM_PER_M;
        double bx = E->b.x * MM_PER_M, by = E->b.y * MM_PER_M;
        on = seg_dist(a, ax, ay, bx, by) < ON_TOL_MM && seg_dist(b, ax, ay, bx, by) < ON_TOL_MM;
      } else {
        on = region_has_curve(&E->pad, a, b);
      }
      w->on_elec[(size_t)c * (size_t)w->nelec + (size_t)e] = (unsigned char)on;
      w->graded[c] |= (unsigned char)on;
    }
    for (int h = 0; h < L->nheaters && !w->graded[c]; ++h)
      w->graded[c] = (unsigned char)region_has_curve(&L->heaters[h].shape, a, b);
    for (int s = 0; s < L->nseals && !w->graded[c]; ++s)
      w->graded[c] = (unsigned char)region_has_curve(&L->seals[s].shape, a, b);
  }
  return 0;
}

/* Distance from the graded curves, Threshold size_min .. size_max over grading. */
static int size_field(const r2i2_mesh_opts *o, mesh_work *w)
{
  int n = 0;
  double lmax = 0;
  double *list = malloc((size_t)(w->ncurves > 0 ? w->ncurves : 1) * sizeof *list);
  R2I2_CHECK(list, R2I2_MEMORY, "cannot allocate a list of %d curves", w->ncurves);
  for (int c = 0; c < w->ncurves; ++c)
    if (w->graded[c]) {
      const double *a = &w->ends[4 * c];
      lmax = fmax(lmax, hypot(a[2] - a[0], a[3] - a[1]));
      list[n++] = w->curves[c];
    }
  int rc = 0;
  if (n > 0) {
    /* the Distance field measures distance to sample points: space them a fraction of
     * size_min apart on the longest curve so the size at every curve is size_min */
    double samples = ceil(lmax / (o->size_min * MM_PER_M / SAMPLES_PER_SIZE)) + 2;
    samples = fmin(samples, fmax(20, MAX_SAMPLES / n));
    int dist, thr;
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_field_add("Distance", &dist));
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_field_set_numbers(dist, "CurvesList", list, n));
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_field_set_number(dist, "NumPointsPerCurve", samples));
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_field_add("Threshold", &thr));
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_field_set_number(thr, "InField", dist));
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_field_set_number(thr, "LcMin", o->size_min * MM_PER_M));
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_field_set_number(thr, "LcMax", o->size_max * MM_PER_M));
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_field_set_number(thr, "DistMin", 0));
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_field_set_number(thr, "DistMax", o->grading * MM_PER_M));
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_field_background(thr));
  }
done:
  free(list);
  return rc;
}

static int set_options(const r2i2_mesh_opts *o)
{
  R2I2_CALL(r2i2_gmsh_set_number("General.NumThreads", o->threads));
  R2I2_CALL(r2i2_gmsh_set_number("Geometry.Tolerance", OCC_TOL_MM));
  R2I2_CALL(r2i2_gmsh_set_number("Mesh.Algorithm", 6)); /* Frontal-Delaunay */
  R2I2_CALL(r2i2_gmsh_set_number("Mesh.MeshSizeExtendFromBoundary", 0));
  R2I2_CALL(r2i2_gmsh_set_number("Mesh.MeshSizeFromPoints", 0));
  R2I2_CALL(r2i2_gmsh_set_number("Mesh.MeshSizeFromCurvature", 0));
  R2I2_CALL(r2i2_gmsh_set_number("Mesh.MeshSizeMin", o->size_min * MM_PER_M));
  R2I2_CALL(r2i2_gmsh_set_number("Mesh.MeshSizeMax", o->size_max * MM_PER_M));
  R2I2_CALL(r2i2_gmsh_set_number("Mesh.ElementOrder", 1));
  return 0;
}

/* ---- reading the mesh back ---- */

static int read_nodes(mesh_work *w)
{
  R2I2_CALL(r2i2_gmsh_nodes(&w->node_tags, &w->node_xy, &w->nall));
  for (size_t i = 0; i < w->nall; ++i)
    if (w->node_tags[i] > w->maxtag)
      w->maxtag = w->node_tags[i];
  w->compact = malloc((w->maxtag + 1) * sizeof *w->compact);
  R2I2_CHECK(w->compact, R2I2_MEMORY, "cannot allocate a map of %zu node tags", w->maxtag + 1);
  for (size_t t = 0; t <= w->maxtag; ++t)
    w->compact[t] = -1;
  return 0;
}

static int read_triangles(mesh_work *w, r2i2_mesh *m)
{
  R2I2_CALL(r2i2_gmsh_entities(2, &w->surfs, &w->nsurf));
  size_t ns = (size_t)(w->nsurf > 0 ? w->nsurf : 1);
  w->surf_tri = calloc(ns, sizeof *w->surf_tri);
  w->surf_ntri = calloc(ns, sizeof *w->surf_ntri);
  R2I2_CHECK(w->surf_tri && w->surf_ntri, R2I2_MEMORY, "cannot allocate %d surfaces", w->nsurf);
  size_t ntri = 0;
  for (int s = 0; s < w->nsurf; ++s) {
    R2I2_CALL(r2i2_gmsh_elements(2, w->surfs[s], &w->surf_tri[s], &w->surf_ntri[s]));
    ntri += w->surf_ntri[s];
  }
  R2I2_CHECK(ntri > 0, R2I2_GEOMETRY,
             "gmsh made no triangles from the layout (%d surfaces): is the outline degenerate?",
             w->nsurf);
  R2I2_CHECK(ntri < (size_t)(INT_MAX / 3), R2I2_NUMERIC, "the mesh has %zu triangles, too many",
             ntri);
  /* number the nodes that triangles use, in gmsh's order */
  for (int s = 0; s < w->nsurf; ++s)
    for (size_t k = 0; k < 3 * w->surf_ntri[s]; ++k) {
      size_t t = w->surf_tri[s][k];
      R2I2_CHECK(t <= w->maxtag, R2I2_INTERNAL, "gmsh triangle node %zu is not a mesh node", t);
      w->compact[t] = -2;
    }
  int nn = 0;
  for (size_t i = 0; i < w->nall; ++i)
    if (w->compact[w->node_tags[i]] == -2)
      w->compact[w->node_tags[i]] = nn++;
  m->nnodes = nn;
  m->ntri = (int)ntri;
  m->xy = malloc(2 * (size_t)nn * sizeof *m->xy);
  m->tri = malloc(3 * ntri * sizeof *m->tri);
  m->region = malloc(ntri * sizeof *m->region);
  m->heater_top = malloc(ntri * sizeof *m->heater_top);
  m->heater_bottom = malloc(ntri * sizeof *m->heater_bottom);
  m->seal = malloc(ntri * sizeof *m->seal);
  R2I2_CHECK(m->xy && m->tri && m->region && m->heater_top && m->heater_bottom && m->seal,
             R2I2_MEMORY, "cannot allocate a mesh of %d nodes and %zu triangles", nn, ntri);
  for (size_t i = 0; i < w->nall; ++i) {
    int k = w->compact[w->node_tags[i]];
    if (k >= 0) {
      m->xy[2 * k] = w->node_xy[2 * i] / MM_PER_M;
      m->xy[2 * k + 1] = w->node_xy[2 * i + 1] / MM_PER_M;
    }
  }
  int t = 0;
  for (int s = 0; s < w->nsurf; ++s)
    for (size_t k = 0; k < w->surf_ntri[s]; ++k, ++t) {
      int *v = &m->tri[3 * t];
      for (int j = 0; j < 3; ++j)
        v[j] = w->compact[w->surf_tri[s][3 * k + j]];
      const double *a = &m->xy[2 * v[0]], *b = &m->xy[2 * v[1]], *c = &m->xy[2 * v[2]];
      double area2 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
      R2I2_CHECK(area2 != 0, R2I2_NUMERIC,
                 "gmsh made a degenerate triangle at (%g, %g) mm", a[0] * MM_PER_M,
                 a[1] * MM_PER_M);
      if (area2 < 0) {
        int tmp = v[1];
        v[1] = v[2];
        v[2] = tmp;
      }
    }
  return 0;
}

/* Name of the first part containing (x, y) m, for messages. */
static const char *part_at(const r2i2_layout *L, double x, double y)
{
  for (int h = 0; h < L->nheaters; ++h)
    if (region_contains(&L->heaters[h].shape, x, y))
      return L->heaters[h].name;
  for (int s = 0; s < L->nseals; ++s)
    if (region_contains(&L->seals[s].shape, x, y))
      return L->seals[s].name;
  return "(unnamed)";
}

/* Region tags of each surface, from a point inside it: the centroid of its largest
 * triangle, which lies well inside the surface. */
static int classify_surfaces(const r2i2_layout *L, mesh_work *w, r2i2_mesh *m)
{
  int t0 = 0;
  for (int s = 0; s < w->nsurf; ++s) {
    int nt = (int)w->surf_ntri[s];
    if (nt == 0)
      continue;
    double best = -1, x = 0, y = 0;
    for (int t = t0; t < t0 + nt; ++t) {
      const int *v = &m->tri[3 * t];
      const double *a = &m->xy[2 * v[0]], *b = &m->xy[2 * v[1]], *c = &m->xy[2 * v[2]];
      double area2 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
      if (area2 > best) {
        best = area2;
        x = (a[0] + b[0] + c[0]) / 3;
        y = (a[1] + b[1] + c[1]) / 3;
      }
    }
    R2I2_CHECK(region_contains(&L->outline, x, y), R2I2_GEOMETRY,
               "part '%s' of the layout reaches outside the outline, at (%g, %g) mm",
               part_at(L, x, y), x * MM_PER_M, y * MM_PER_M);
    unsigned bits = R2I2_REGION_FREE;
    int ht = -1, hb = -1, seal = -1;
    if (region_contains(&L->perimeter, x, y))
      bits |= R2I2_REGION_PERIMETER;
    for (int h = 0; h < L->nheaters; ++h) {
      const r2i2_heater *H = &L->heaters[h];
      if (!region_contains(&H->shape, x, y))
        continue;
      if (H->side == R2I2_SIDE_BOTTOM && hb < 0) {
        hb = h;
        bits |= R2I2_REGION_HEATER_BOTTOM;
      } else if (H->side != R2I2_SIDE_BOTTOM && ht < 0) {
        ht = h;
        bits |= R2I2_REGION_HEATER_TOP;
      }
    }
    for (int s2 = 0; s2 < L->nseals && seal < 0; ++s2)
      if (region_contains(&L->seals[s2].shape, x, y)) {
        seal = s2;
        bits |= R2I2_REGION_SEAL;
      }
    for (int e = 0; e < w->nelec; ++e)
      if (w->elec[e]->kind == R2I2_ELECTRODE_PAD && region_contains(&w->elec[e]->pad, x, y))
        bits |= R2I2_REGION_PAD;
    for (int t = t0; t < t0 + nt; ++t) {
      m->region[t] = bits;
      m->heater_top[t] = ht;
      m->heater_bottom[t] = hb;
      m->seal[t] = seal;
    }
    t0 += nt;
  }
  return 0;
}

/* The fragments must tile the outline exactly (all boundaries are straight): a gap or
 * an overlap means gmsh kept a surface it should have split. */
static int check_tiling(const r2i2_layout *L, const r2i2_mesh *m)
{
  double want = r2i2_region_area(&L->outline), got = r2i2_mesh_area(m, 0);
  R2I2_CHECK(fabs(got - want) <= 1e-9 * want, R2I2_INTERNAL,
             "the mesh covers %.9g mm2 but the outline has %.9g mm2: gmsh's fragments do "
             "not tile the layout", got * MM_PER_M * MM_PER_M, want * MM_PER_M * MM_PER_M);
  return 0;
}

static int cmp_int(const void *a, const void *b)
{
  int x = *(const int *)a, y = *(const int *)b;
  return (x > y) - (x < y);
}

static int read_edges(const r2i2_layout *L, mesh_work *w, r2i2_mesh *m)
{
  size_t total = 0;
  for (int c = 0; c < w->ncurves; ++c) {
    R2I2_CALL(r2i2_gmsh_elements(1, w->curves[c], &w->curve_edges[c], &w->curve_nedges[c]));
    const double *a = &w->ends[4 * c];
    for (size_t k = 0; k < 2 * w->curve_nedges[c]; ++k) {
      size_t t = w->curve_edges[c][k];
      R2I2_CHECK(t <= w->maxtag && w->compact[t] >= 0, R2I2_GEOMETRY,
                 "the layout curve from (%g, %g) to (%g, %g) mm lies outside the meshed "
                 "outline (an electrode segment or region outside the device?)",
                 a[0], a[1], a[2], a[3]);
    }
    total += w->curve_nedges[c];
  }
  m->nedges = (int)total;
  m->edges = malloc(2 * (total ? total : 1) * sizeof *m->edges);
  R2I2_CHECK(m->edges, R2I2_MEMORY, "cannot allocate %zu embedded edges", total);
  size_t k = 0;
  for (int c = 0; c < w->ncurves; ++c)
    for (size_t j = 0; j < 2 * w->curve_nedges[c]; ++j)
      m->edges[k++] = w->compact[w->curve_edges[c][j]];

  /* electrode node sets: every node of every edge on the electrode's curves */
  m->nelec = w->nelec;
  m->elec_ptr = calloc((size_t)w->nelec + 1, sizeof *m->elec_ptr);
  m->elec_heater = malloc((size_t)(w->nelec > 0 ? w->nelec : 1) * sizeof *m->elec_heater);
  R2I2_CHECK(m->elec_ptr && m->elec_heater, R2I2_MEMORY, "cannot allocate %d electrodes",
             w->nelec);
  size_t cap = 0;
  for (int e = 0; e < w->nelec; ++e)
    for (int c = 0; c < w->ncurves; ++c)
      if (w->on_elec[(size_t)c * (size_t)w->nelec + (size_t)e])
        cap += 2 * w->curve_nedges[c];
  m->elec_nodes = malloc((cap ? cap : 1) * sizeof *m->elec_nodes);
  R2I2_CHECK(m->elec_nodes, R2I2_MEMORY, "cannot allocate %zu electrode nodes", cap);
  int n = 0;
  for (int e = 0; e < w->nelec; ++e) {
    int start = n;
    for (int c = 0; c < w->ncurves; ++c)
      if (w->on_elec[(size_t)c * (size_t)w->nelec + (size_t)e])
        for (size_t j = 0; j < 2 * w->curve_nedges[c]; ++j)
          m->elec_nodes[n++] = w->compact[w->curve_edges[c][j]];
    qsort(m->elec_nodes + start, (size_t)(n - start), sizeof *m->elec_nodes, cmp_int);
    int u = start;
    for (int j = start; j < n; ++j)
      if (u == start || m->elec_nodes[j] != m->elec_nodes[u - 1])
        m->elec_nodes[u++] = m->elec_nodes[j];
    n = u;
    const r2i2_heater *H = &L->heaters[w->elec_heater[e]];
    R2I2_CHECK(n > start, R2I2_GEOMETRY,
               "electrode '%s' of heater '%s' lies on no curve of the mesh", w->elec[e]->name,
               H->name);
    m->elec_ptr[e + 1] = n;
    m->elec_heater[e] = w->elec_heater[e];
  }
  return 0;
}

static void quality(r2i2_mesh *m)
{
  double amin = 180, hmin = INFINITY, hmax = 0;
  for (int t = 0; t < m->ntri; ++t) {
    const int *v = &m->tri[3 * t];
    for (int j = 0; j < 3; ++j) {
      const double *p = &m->xy[2 * v[j]], *q = &m->xy[2 * v[(j + 1) % 3]],
                   *r = &m->xy[2 * v[(j + 2) % 3]];
      double ux = q[0] - p[0], uy = q[1] - p[1], wx = r[0] - p[0], wy = r[1] - p[1];
      double ang = atan2(fabs(ux * wy - uy * wx), ux * wx + uy * wy) * DEG_PER_RAD;
      double h = hypot(ux, uy);
      amin = fmin(amin, ang);
      hmin = fmin(hmin, h);
      hmax = fmax(hmax, h);
    }
  }
  m->min_angle = amin;
  m->h_min = hmin;
  m->h_max = hmax;
}

static int mesh_layout(const r2i2_layout *L, const r2i2_mesh_opts *o, mesh_work *w,
                       r2i2_mesh *m)
{
  R2I2_CALL(set_options(o));
  R2I2_CALL(build_geometry(L, w));
  R2I2_CALL(classify_curves(L, w));
  R2I2_CALL(size_field(o, w));
  R2I2_CALL(r2i2_gmsh_generate(2));
  if (o->optimize)
    R2I2_CALL(r2i2_gmsh_optimize("Laplace2D", 5));
  R2I2_CALL(read_nodes(w));
  R2I2_CALL(read_triangles(w, m));
  R2I2_CALL(classify_surfaces(L, w, m));
  R2I2_CALL(check_tiling(L, m));
  R2I2_CALL(read_edges(L, w, m));
  return 0;
}

int r2i2_mesh_generate(const r2i2_layout *L, const r2i2_mesh_opts *o, r2i2_log *log,
                       r2i2_mesh **mesh)
{
  *mesh = NULL;
  R2I2_CALL(check_opts(o));
  mesh_work w = {0};
  r2i2_mesh *m = NULL;
  int rc = plan(L, &w);
  if (rc < 0) {
    work_free(&w);
    R2I2_CALL(rc);
  }
  m = calloc(1, sizeof *m);
  R2I2_CHECK_GOTO(rc, done, m, R2I2_MEMORY, "cannot allocate a mesh");
  int debug = log && r2i2_log_verbosity(log) >= R2I2_LOG_DEBUG;
  R2I2_CALL_GOTO(rc, done, r2i2_gmsh_initialize(debug));
  rc = mesh_layout(L, o, &w, m);
  int rc_end = r2i2_gmsh_finalize(); /* always, so the next call starts afresh */
  if (rc < 0) {
    r2i2_error_trace(rc, __FILE__, __LINE__, __func__);
    goto done;
  }
  R2I2_CALL_GOTO(rc, done, rc_end);
  quality(m);
  r2i2_log_file_only(log, "mesh: gmsh %s, Frontal-Delaunay, size %g mm at heater and seal "
                     "edges to %g mm over %g mm, %d threads\n", r2i2_gmsh_api_version(),
                     o->size_min * MM_PER_M, o->size_max * MM_PER_M, o->grading * MM_PER_M,
                     o->threads);
  r2i2_log_info(log, "mesh: %d triangles, %d nodes, %d embedded edges, smallest angle %.1f deg, "
                "edges %.3g to %.3g mm", m->ntri, m->nnodes, m->nedges, m->min_angle,
                m->h_min * MM_PER_M, m->h_max * MM_PER_M);
  if (m->min_angle < o->min_angle_warn)
    r2i2_log_warn(log, "mesh: smallest triangle angle %.1f deg is below %.1f deg; "
                  "accuracy may suffer near it (try a smaller size_min or a longer grading)",
                  m->min_angle, o->min_angle_warn);
done:
  work_free(&w);
  if (rc < 0)
    r2i2_mesh_destroy(&m);
  *mesh = m;
  return rc;
}

void r2i2_mesh_destroy(r2i2_mesh **mesh)
{
  if (!mesh || !*mesh)
    return;
  r2i2_mesh *m = *mesh;
  free(m->xy);
  free(m->tri);
  free(m->region);
  free(m->heater_top);
  free(m->heater_bottom);
  free(m->seal);
  free(m->elec_ptr);
  free(m->elec_nodes);
  free(m->elec_heater);
  free(m->edges);
  free(m);
  *mesh = NULL;
}

double r2i2_mesh_area(const r2i2_mesh *m, unsigned mask)
{
  double a = 0;
  for (int t = 0; t < m->ntri; ++t) {
    if ((m->region[t] & mask) != mask)
      continue;
    const int *v = &m->tri[3 * t];
    const double *p = &m->xy[2 * v[0]], *q = &m->xy[2 * v[1]], *r = &m->xy[2 * v[2]];
    a += 0.5 * ((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]));
  }
  return a;
}

int r2i2_mesh_has_edge(const r2i2_mesh *m, int a, int b)
{
  for (int t = 0; t < m->ntri; ++t) {
    const int *v = &m->tri[3 * t];
    for (int j = 0; j < 3; ++j) {
      int p = v[j], q = v[(j + 1) % 3];
      if ((p == a && q == b) || (p == b && q == a))
        return 1;
    }
  }
  return 0;
}

const char *r2i2_mesh_gmsh_version(void)
{
  return r2i2_gmsh_api_version();
}
