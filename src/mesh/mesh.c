/* Meshing a layout with gmsh (through src/mesh/gmsh.c).
 *
 * The boundaries of every region (outline, perimeter band, heaters, pads, seals) and
 * the electrode segments are noded together with GEOS into a planar arrangement
 * (r2i2_arrangement_build); each face of it becomes a plane surface of gmsh's built-in
 * kernel, sharing points and lines with its neighbours, and electrode pieces inside a
 * face are embedded in it. So the partition is conforming by construction and gmsh is
 * asked for no boolean operation (gmsh 4.8.4's OpenCASCADE fragment kept stale
 * surfaces for some layouts, e.g. a single diamond heater in a rectangle). Surfaces
 * and curves are then identified geometrically (point in polygon, point on segment),
 * so nothing depends on how gmsh numbers them.
 *
 * The model is built in millimetres so that gmsh's geometric tolerance (1e-7 model
 * units) is well below any feature; coordinates go back to metres when read. */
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
/* Geometric tolerance handed to gmsh (mm). */
#define GEO_TOL_MM 1e-7
/* Samples per size_min along each graded curve in the Distance field. */
#define SAMPLES_PER_SIZE 4.0
/* Cap on the total number of Distance field samples. */
#define MAX_SAMPLES 400000.0

void r2i2_mesh_opts_default(r2i2_mesh_opts *o)
{
  memset(o, 0, sizeof *o); /* no refinement boxes */
  o->size_max = 2e-3;
  o->size_min = 0.5e-3;
  o->grading = 5e-3;
  o->min_angle_warn = 20;
  o->optimize = 1;
  o->threads = 1;
  o->algorithm = R2I2_MESH_FRONTAL;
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

/* Count electrodes; reject what gmsh could only fail on obscurely. */
static int plan(const r2i2_layout *L, mesh_work *w)
{
  R2I2_CHECK(L->outline.n > 0, R2I2_GEOMETRY, "the layout has an empty outline: nothing to mesh");
  int nelec = 0;
  for (int h = 0; h < L->nheaters; ++h) {
    const r2i2_heater *H = &L->heaters[h];
    R2I2_CHECK(H->shape.n > 0, R2I2_GEOMETRY, "heater '%s' has an empty shape", H->name);
    for (int e = 0; e < H->nelectrodes; ++e) {
      const r2i2_electrode *E = &H->electrodes[e];
      if (E->kind == R2I2_ELECTRODE_SEGMENT) {
        double a[2] = {E->a.x * MM_PER_M, E->a.y * MM_PER_M};
        R2I2_CHECK(hypot(E->b.x * MM_PER_M - a[0], E->b.y * MM_PER_M - a[1]) > ON_TOL_MM,
                   R2I2_GEOMETRY,
                   "electrode '%s' of heater '%s' is a segment of zero length at (%g, %g) mm",
                   E->name, H->name, a[0], a[1]);
      } else {
        R2I2_CHECK(E->pad.n > 0, R2I2_GEOMETRY,
                   "electrode '%s' of heater '%s' is a pad with an empty region", E->name,
                   H->name);
      }
      ++nelec;
    }
  }
  for (int s = 0; s < L->nseals; ++s) {
    R2I2_CHECK(L->seals[s].shape.n > 0, R2I2_GEOMETRY, "seal '%s' has an empty shape",
               L->seals[s].name);
  }
  w->elec = malloc((size_t)(nelec > 0 ? nelec : 1) * sizeof *w->elec);
  w->elec_heater = malloc((size_t)(nelec > 0 ? nelec : 1) * sizeof *w->elec_heater);
  R2I2_CHECK(w->elec && w->elec_heater, R2I2_MEMORY,
             "cannot allocate the list of %d electrodes", nelec);
  for (int h = 0; h < L->nheaters; ++h)
    for (int e = 0; e < L->heaters[h].nelectrodes; ++e) {
      w->elec[w->nelec] = &L->heaters[h].electrodes[e];
      w->elec_heater[w->nelec++] = h;
    }
  return 0;
}

/* ---- geometry ---- */

typedef struct {
  double x, y;   /* mm */
  int tag;
} pt_entry;

typedef struct {
  int a, b;      /* point indices, a < b */
  int tag;       /* gmsh line a -> b */
} ln_entry;

static int cmp_pt(const void *p, const void *q)
{
  const pt_entry *a = p, *b = q;
  if (a->x != b->x)
    return a->x < b->x ? -1 : 1;
  return (a->y > b->y) - (a->y < b->y);
}

static int cmp_ln(const void *p, const void *q)
{
  const ln_entry *a = p, *b = q;
  if (a->a != b->a)
    return a->a < b->a ? -1 : 1;
  return (a->b > b->b) - (a->b < b->b);
}

typedef struct {
  int npts, nlns;
  pt_entry *pts;
  ln_entry *lns;
} geo_tables;

static int point_index(const geo_tables *t, r2i2_point p)
{
  pt_entry key = {p.x * MM_PER_M, p.y * MM_PER_M, 0};
  const pt_entry *e = bsearch(&key, t->pts, (size_t)t->npts, sizeof key, cmp_pt);
  return e ? (int)(e - t->pts) : -1;
}

/* Signed gmsh line tag of the edge p -> q (0 if unknown). */
static int line_tag(const geo_tables *t, r2i2_point p, r2i2_point q)
{
  int i = point_index(t, p), j = point_index(t, q);
  if (i < 0 || j < 0 || i == j)
    return 0;
  ln_entry key = {i < j ? i : j, i < j ? j : i, 0};
  const ln_entry *e = bsearch(&key, t->lns, (size_t)t->nlns, sizeof key, cmp_ln);
  return e ? (i < j ? e->tag : -e->tag) : 0;
}

static void arrangement_points(const r2i2_arrangement *A, pt_entry *out, int *n)
{
  int k = 0;
  for (int f = 0; f < A->faces.n; ++f) {
    const r2i2_polygon *p = &A->faces.polys[f];
    for (int h = -1; h < p->nholes; ++h) {
      const r2i2_ring *r = h < 0 ? &p->outer : &p->holes[h];
      for (int i = 0; i < r->n; ++i)
        out[k++] = (pt_entry){r->pts[i].x * MM_PER_M, r->pts[i].y * MM_PER_M, 0};
    }
  }
  for (int i = 0; i < 2 * A->ninner; ++i)
    out[k++] = (pt_entry){A->inner[i].x * MM_PER_M, A->inner[i].y * MM_PER_M, 0};
  *n = k;
}

/* One gmsh point per distinct vertex and one line per distinct edge, so boundaries
 * that regions share are a single gmsh curve. */
static int build_tables(const r2i2_arrangement *A, geo_tables *t)
{
  int cap = 2 * A->ninner, nedges = A->ninner;
  for (int f = 0; f < A->faces.n; ++f) {
    const r2i2_polygon *p = &A->faces.polys[f];
    cap += p->outer.n;
    nedges += p->outer.n;
    for (int h = 0; h < p->nholes; ++h) {
      cap += p->holes[h].n;
      nedges += p->holes[h].n;
    }
  }
  t->pts = malloc((size_t)(cap > 0 ? cap : 1) * sizeof *t->pts);
  t->lns = malloc((size_t)(nedges > 0 ? nedges : 1) * sizeof *t->lns);
  R2I2_CHECK(t->pts && t->lns, R2I2_MEMORY, "cannot allocate %d mesh vertices", cap);
  int n = 0;
  arrangement_points(A, t->pts, &n);
  qsort(t->pts, (size_t)n, sizeof *t->pts, cmp_pt);
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (m == 0 || cmp_pt(&t->pts[m - 1], &t->pts[i]) != 0)
      t->pts[m++] = t->pts[i];
  t->npts = m;
  for (int i = 0; i < m; ++i)
    R2I2_CALL(r2i2_gmsh_add_point(t->pts[i].x, t->pts[i].y, &t->pts[i].tag));
  int k = 0;
  for (int f = 0; f < A->faces.n; ++f) {
    const r2i2_polygon *p = &A->faces.polys[f];
    for (int h = -1; h < p->nholes; ++h) {
      const r2i2_ring *r = h < 0 ? &p->outer : &p->holes[h];
      for (int i = 0; i < r->n; ++i) {
        int a = point_index(t, r->pts[i]), b = point_index(t, r->pts[(i + 1) % r->n]);
        if (a != b)
          t->lns[k++] = (ln_entry){a < b ? a : b, a < b ? b : a, 0};
      }
    }
  }
  for (int i = 0; i < A->ninner; ++i) {
    int a = point_index(t, A->inner[2 * i]), b = point_index(t, A->inner[2 * i + 1]);
    if (a != b)
      t->lns[k++] = (ln_entry){a < b ? a : b, a < b ? b : a, 0};
  }
  qsort(t->lns, (size_t)k, sizeof *t->lns, cmp_ln);
  m = 0;
  for (int i = 0; i < k; ++i)
    if (m == 0 || cmp_ln(&t->lns[m - 1], &t->lns[i]) != 0)
      t->lns[m++] = t->lns[i];
  t->nlns = m;
  for (int i = 0; i < m; ++i)
    R2I2_CALL(r2i2_gmsh_add_line(t->pts[t->lns[i].a].tag, t->pts[t->lns[i].b].tag, &t->lns[i].tag));
  return 0;
}

static int add_loop(const geo_tables *t, const r2i2_ring *r, int *loop)
{
  int rc = 0, n = 0, *tags = malloc((size_t)r->n * sizeof *tags);
  R2I2_CHECK(tags, R2I2_MEMORY, "cannot allocate a loop of %d curves", r->n);
  for (int i = 0; i < r->n; ++i) {
    int tag = line_tag(t, r->pts[i], r->pts[(i + 1) % r->n]);
    if (tag != 0)
      tags[n++] = tag;
  }
  R2I2_CHECK_GOTO(rc, done, n >= 3, R2I2_GEOMETRY,
                  "a face of the layout near (%g, %g) mm has only %d distinct edges",
                  r->pts[0].x * MM_PER_M, r->pts[0].y * MM_PER_M, n);
  R2I2_CALL_GOTO(rc, done, r2i2_gmsh_add_curve_loop(tags, n, loop));
done:
  free(tags);
  return rc;
}

static int polygon_contains(const r2i2_polygon *p, double x, double y)
{
  if (!ring_contains(&p->outer, x, y))
    return 0;
  for (int h = 0; h < p->nholes; ++h)
    if (ring_contains(&p->holes[h], x, y))
      return 0;
  return 1;
}

/* The faces of the layout's arrangement become plane surfaces sharing their curves;
 * electrode segments inside a face are embedded in it. No boolean operation is asked
 * of gmsh: the arrangement (GEOS noding and polygonize) already is conforming. */
static int build_geometry(const r2i2_layout *L, mesh_work *w)
{
  int nreg = 2 + L->nheaters + L->nseals, nseg = 0;
  for (int h = 0; h < L->nheaters; ++h)
    nreg += L->heaters[h].nelectrodes;
  const r2i2_region **regs = malloc((size_t)nreg * sizeof *regs);
  r2i2_point *segs = malloc(2 * (size_t)nreg * sizeof *segs);
  int *surf = NULL, *loops = NULL, *embed = NULL, rc = 0, k = 0;
  r2i2_arrangement A = {{0, NULL}, 0, NULL};
  geo_tables t = {0, 0, NULL, NULL};
  R2I2_CHECK_GOTO(rc, done, regs && segs, R2I2_MEMORY, "cannot allocate %d regions", nreg);
  regs[k++] = &L->outline;
  if (L->perimeter.n)
    regs[k++] = &L->perimeter;
  for (int h = 0; h < L->nheaters; ++h) {
    const r2i2_heater *H = &L->heaters[h];
    regs[k++] = &H->shape;
    for (int e = 0; e < H->nelectrodes; ++e) {
      const r2i2_electrode *E = &H->electrodes[e];
      if (E->kind == R2I2_ELECTRODE_PAD) {
        regs[k++] = &E->pad;
      } else {
        segs[2 * nseg] = E->a;
        segs[2 * nseg + 1] = E->b;
        ++nseg;
      }
    }
  }
  for (int s = 0; s < L->nseals; ++s)
    regs[k++] = &L->seals[s].shape;
  R2I2_CALL_GOTO(rc, done, r2i2_arrangement_build(k, regs, nseg, segs, &A));
  R2I2_CHECK_GOTO(rc, done, A.faces.n > 0, R2I2_GEOMETRY, "the layout bounds no area: nothing to mesh");
  R2I2_CALL_GOTO(rc, done, build_tables(&A, &t));
  int maxloops = 1;
  for (int f = 0; f < A.faces.n; ++f)
    maxloops = A.faces.polys[f].nholes + 1 > maxloops ? A.faces.polys[f].nholes + 1 : maxloops;
  surf = malloc((size_t)A.faces.n * sizeof *surf);
  loops = malloc((size_t)maxloops * sizeof *loops);
  embed = malloc((size_t)(A.ninner > 0 ? A.ninner : 1) * sizeof *embed);
  R2I2_CHECK_GOTO(rc, done, surf && loops && embed, R2I2_MEMORY, "cannot allocate %d faces", A.faces.n);
  for (int f = 0; f < A.faces.n; ++f) {
    const r2i2_polygon *p = &A.faces.polys[f];
    R2I2_CALL_GOTO(rc, done, add_loop(&t, &p->outer, &loops[0]));
    for (int h = 0; h < p->nholes; ++h)
      R2I2_CALL_GOTO(rc, done, add_loop(&t, &p->holes[h], &loops[1 + h]));
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_add_plane_surface(loops, 1 + p->nholes, &surf[f]));
  }
  R2I2_CALL_GOTO(rc, done, r2i2_gmsh_synchronize());
  /* embed the inner pieces, face by face */
  for (int f = 0; f < A.faces.n; ++f) {
    int n = 0;
    for (int i = 0; i < A.ninner; ++i) {
      const r2i2_point *q = &A.inner[2 * i];
      double mx = 0.5 * (q[0].x + q[1].x), my = 0.5 * (q[0].y + q[1].y);
      int tag = line_tag(&t, q[0], q[1]);
      if (tag != 0 && polygon_contains(&A.faces.polys[f], mx, my))
        embed[n++] = abs(tag);
    }
    if (n > 0)
      R2I2_CALL_GOTO(rc, done, r2i2_gmsh_embed_lines(embed, n, surf[f]));
  }
done:
  free(regs);
  free(segs);
  free(surf);
  free(loops);
  free(embed);
  free(t.pts);
  free(t.lns);
  r2i2_arrangement_free(&A);
  return rc;
}

/* Which layout curves does each model curve lie on? */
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

/* Distance from the graded curves, Threshold size_min .. size_max over grading; each
 * refinement box its own size inside, growing to size_max over grading outside (gmsh's Box
 * field); the background size is the smallest of them. */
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
  int rc = 0, fields[1 + R2I2_MESH_MAX_BOXES], nf = 0;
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
    fields[nf++] = thr;
  }
  for (int b = 0; b < o->nboxes; ++b) { /* the box's size inside, size_max beyond grading */
    const r2i2_mesh_box *bx = &o->boxes[b];
    int f;
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_field_add("Box", &f));
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_field_set_number(f, "VIn", bx->size * MM_PER_M));
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_field_set_number(f, "VOut", o->size_max * MM_PER_M));
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_field_set_number(f, "XMin", bx->x0 * MM_PER_M));
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_field_set_number(f, "XMax", bx->x1 * MM_PER_M));
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_field_set_number(f, "YMin", bx->y0 * MM_PER_M));
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_field_set_number(f, "YMax", bx->y1 * MM_PER_M));
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_field_set_number(f, "ZMin", -1.0));
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_field_set_number(f, "ZMax", 1.0));
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_field_set_number(f, "Thickness", o->grading * MM_PER_M));
    fields[nf++] = f;
  }
  if (nf == 1)
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_field_background(fields[0]));
  else if (nf > 1) { /* the smallest size any of them asks for */
    double in[1 + R2I2_MESH_MAX_BOXES];
    for (int k = 0; k < nf; ++k)
      in[k] = fields[k];
    int mn;
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_field_add("Min", &mn));
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_field_set_numbers(mn, "FieldsList", in, nf));
    R2I2_CALL_GOTO(rc, done, r2i2_gmsh_field_background(mn));
  }
done:
  free(list);
  return rc;
}

static int set_options(const r2i2_mesh_opts *o)
{
  R2I2_CALL(r2i2_gmsh_set_number("General.NumThreads", o->threads));
  R2I2_CALL(r2i2_gmsh_set_number("Geometry.Tolerance", GEO_TOL_MM));
  R2I2_CALL(r2i2_gmsh_set_number("Mesh.Algorithm", o->algorithm == R2I2_MESH_DELAUNAY ? R2I2_MESH_DELAUNAY
                                                                                      : R2I2_MESH_FRONTAL));
  R2I2_CALL(r2i2_gmsh_set_number("Mesh.MeshSizeExtendFromBoundary", 0));
  R2I2_CALL(r2i2_gmsh_set_number("Mesh.MeshSizeFromPoints", 0));
  R2I2_CALL(r2i2_gmsh_set_number("Mesh.MeshSizeFromCurvature", 0));
  double hmin = o->size_min;
  for (int b = 0; b < o->nboxes; ++b)
    hmin = fmin(hmin, o->boxes[b].size);
  R2I2_CALL(r2i2_gmsh_set_number("Mesh.MeshSizeMin", hmin * MM_PER_M));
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

/* The surfaces must tile the outline exactly (all boundaries are straight): a gap or
 * an overlap means gmsh kept a surface it should have split. */
static int check_tiling(const r2i2_layout *L, const r2i2_mesh *m)
{
  double want = r2i2_region_area(&L->outline), got = r2i2_mesh_area(m, 0);
  R2I2_CHECK(fabs(got - want) <= 1e-9 * want, R2I2_INTERNAL,
             "the mesh covers %.9g mm2 but the outline has %.9g mm2: the faces do "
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

static int mesh_once(const r2i2_layout *L, const r2i2_mesh_opts *o, r2i2_log *log, r2i2_mesh **mesh)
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
  r2i2_log_file_only(log, "mesh: gmsh %s, %s, size %g mm at heater and seal "
                     "edges to %g mm over %g mm, %d threads\n", r2i2_gmsh_api_version(),
                     o->algorithm == R2I2_MESH_DELAUNAY ? "Delaunay" : "Frontal-Delaunay",
                     o->size_min * MM_PER_M, o->size_max * MM_PER_M, o->grading * MM_PER_M,
                     o->threads);
  r2i2_mesh_log_summary(m, o, "", log);
done:
  work_free(&w);
  if (rc < 0)
    r2i2_mesh_destroy(&m);
  *mesh = m;
  return rc;
}

void r2i2_mesh_log_summary(const r2i2_mesh *m, const r2i2_mesh_opts *o, const char *origin, r2i2_log *log)
{
  r2i2_log_info(log, "mesh: %d triangles, %d nodes, %d embedded edges, smallest angle %.1f deg, "
                "edges %.3g to %.3g mm%s", m->ntri, m->nnodes, m->nedges, m->min_angle,
                m->h_min * MM_PER_M, m->h_max * MM_PER_M, origin);
  if (m->min_angle < o->min_angle_warn)
    r2i2_log_warn(log, "mesh: smallest triangle angle %.1f deg is below %.1f deg; "
                  "accuracy may suffer near it (try a smaller size_min or a longer grading)",
                  m->min_angle, o->min_angle_warn);
}

int r2i2_mesh_generate(const r2i2_layout *L, const r2i2_mesh_opts *o, r2i2_log *log,
                       r2i2_mesh **mesh)
{
  int rc = mesh_once(L, o, log, mesh);
  if (rc != R2I2_LIBRARY || o->algorithm == R2I2_MESH_DELAUNAY)
    return rc;
  /* gmsh refused the layout with Frontal-Delaunay: its Delaunay algorithm recovers
   * edges differently and often meshes what the frontal one cannot */
  r2i2_log_warn(log, "mesh: gmsh failed with Frontal-Delaunay (%s); trying its Delaunay algorithm",
                r2i2_error_message());
  r2i2_error_clear();
  r2i2_mesh_opts d = *o;
  d.algorithm = R2I2_MESH_DELAUNAY;
  return mesh_once(L, &d, log, mesh);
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
