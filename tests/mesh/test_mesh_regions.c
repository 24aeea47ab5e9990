/* The mesh tiles every layout region exactly and embeds every layout boundary.
 *
 * All boundaries are straight and embedded, so each region is a union of whole
 * triangles and its triangulated area equals the polygon area up to round-off: the
 * tolerance 1e-10 is some 1e5 round-offs of a sum of ~1e4 triangle areas. Likewise the
 * embedded edges on a boundary sum to its length exactly. */
#include "check.h"
#include "mesh/mesh.h"
#include "mesh_fixture.h"

#define RTOL 1e-10
#define ON_TOL 1e-9 /* m: a mesh node this close to a segment lies on it */

/* Sutherland-Hodgman: clip polygon p (n points, <= 16 after clipping) by the convex
 * counter-clockwise ring c; returns the clipped point count. */
static int clip_convex(const r2i2_ring *c, int n, r2i2_point *p)
{
  r2i2_point in[32];
  for (int e = 0; e < c->n; ++e) {
    r2i2_point a = c->pts[e], b = c->pts[(e + 1) % c->n];
    int m = n;
    memcpy(in, p, (size_t)m * sizeof *p);
    n = 0;
    for (int i = 0; i < m; ++i) {
      r2i2_point s = in[i], t = in[(i + 1) % m];
      double ds = (b.x - a.x) * (s.y - a.y) - (b.y - a.y) * (s.x - a.x);
      double dt = (b.x - a.x) * (t.y - a.y) - (b.y - a.y) * (t.x - a.x);
      if (ds >= 0)
        p[n++] = s;
      if ((ds >= 0) != (dt >= 0)) {
        double u = ds / (ds - dt);
        p[n].x = s.x + u * (t.x - s.x);
        p[n].y = s.y + u * (t.y - s.y);
        ++n;
      }
    }
  }
  return n;
}

static double convex_overlap(const r2i2_ring *convex, const r2i2_ring *rect)
{
  r2i2_point p[32];
  memcpy(p, rect->pts, (size_t)rect->n * sizeof *p);
  r2i2_ring r = {clip_convex(convex, rect->n, p), p};
  return r2i2_ring_signed_area(&r);
}

static double area_where(const r2i2_mesh *m, const int *index, int value)
{
  double a = 0;
  for (int t = 0; t < m->ntri; ++t) {
    if (index[t] != value)
      continue;
    const int *v = &m->tri[3 * t];
    const double *p = &m->xy[2 * v[0]], *q = &m->xy[2 * v[1]], *r = &m->xy[2 * v[2]];
    a += 0.5 * ((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]));
  }
  return a;
}

static int edge_on_segment(const r2i2_mesh *m, int k, r2i2_point a, r2i2_point b)
{
  const double *p = &m->xy[2 * m->edges[2 * k]], *q = &m->xy[2 * m->edges[2 * k + 1]];
  return fix_seg_dist(p, a, b) < ON_TOL && fix_seg_dist(q, a, b) < ON_TOL;
}

static double edge_length(const r2i2_mesh *m, int k)
{
  const double *p = &m->xy[2 * m->edges[2 * k]], *q = &m->xy[2 * m->edges[2 * k + 1]];
  return hypot(q[0] - p[0], q[1] - p[1]);
}

/* Embedded edge length on one ring segment, and count of edges on any ring segment. */
static double covered(const r2i2_mesh *m, r2i2_point a, r2i2_point b, unsigned char *seen)
{
  double len = 0;
  for (int k = 0; k < m->nedges; ++k)
    if (edge_on_segment(m, k, a, b)) {
      len += edge_length(m, k);
      seen[k] = 1;
    }
  return len;
}

/* Every segment of every ring of g is covered by embedded edges of its full length;
 * returns the length on the region's boundary. */
static double check_region_covered(const r2i2_mesh *m, const r2i2_region *g,
                                   unsigned char *seen)
{
  double total = 0;
  for (int i = 0; i < g->n; ++i)
    for (int h = -1; h < g->polys[i].nholes; ++h) {
      const r2i2_ring *r = h < 0 ? &g->polys[i].outer : &g->polys[i].holes[h];
      for (int j = 0; j < r->n; ++j) {
        r2i2_point a = r->pts[j], b = r->pts[(j + 1) % r->n];
        double len = covered(m, a, b, seen);
        CHECK_REL(len, hypot(b.x - a.x, b.y - a.y), RTOL);
        total += len;
      }
    }
  return total;
}

int main(void)
{
  r2i2_layout L;
  fix_layout(&L);
  r2i2_mesh_opts o;
  r2i2_mesh_opts_default(&o);
  o.size_min = 0.8e-3;
  r2i2_mesh *m = NULL;
  CHECK_OK(r2i2_mesh_generate(&L, &o, NULL, &m));
  if (!m)
    return check_result("test_mesh_regions");

  /* (6) every triangle counter-clockwise with positive area */
  int bad = 0;
  for (int t = 0; t < m->ntri; ++t) {
    const int *v = &m->tri[3 * t];
    const double *p = &m->xy[2 * v[0]], *q = &m->xy[2 * v[1]], *r = &m->xy[2 * v[2]];
    bad += !((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]) > 0);
  }
  CHECK(bad == 0);

  /* (1) areas by region, in mm^2 converted */
  const double mm2 = FIX_MM * FIX_MM, R = FIX_DIAMOND_R, r = fix_diamond_inner();
  const double diamond = 2 * R * R - 2 * r * r, rect = 25 * 10, strip = 30 * 4;
  CHECK_REL(r2i2_mesh_area(m, 0), 120 * 60 * mm2, RTOL);
  CHECK_REL(r2i2_mesh_area(m, 0), r2i2_region_area(&L.outline), RTOL);
  CHECK_REL(r2i2_mesh_area(m, R2I2_REGION_PERIMETER), (120 * 60 - 110 * 50) * mm2, RTOL);
  CHECK_REL(r2i2_mesh_area(m, R2I2_REGION_HEATER_TOP), (diamond + strip) * mm2, RTOL);
  CHECK_REL(r2i2_mesh_area(m, R2I2_REGION_HEATER_BOTTOM), rect * mm2, RTOL);
  CHECK_REL(r2i2_mesh_area(m, R2I2_REGION_SEAL), 20 * 8 * mm2, RTOL);
  CHECK_REL(r2i2_mesh_area(m, R2I2_REGION_PAD), 1.5 * 1.5 * mm2, RTOL);
  CHECK_REL(area_where(m, m->heater_top, 0), diamond * mm2, RTOL);
  CHECK_REL(area_where(m, m->heater_top, 2), strip * mm2, RTOL);
  CHECK_REL(area_where(m, m->heater_bottom, 1), rect * mm2, RTOL);
  CHECK_REL(area_where(m, m->seal, 0), 20 * 8 * mm2, RTOL);
  CHECK_REL(area_where(m, m->seal, -1), (120 * 60 - 160) * mm2, RTOL);
  /* top and bottom overlap: rectangle within the outer rhombus minus within the inner */
  const r2i2_polygon *dp = &L.heaters[0].shape.polys[0];
  r2i2_ring ccw_hole;
  CHECK_OK(r2i2_ring_copy(&dp->holes[0], &ccw_hole));
  for (int i = 0, j = ccw_hole.n - 1; i < j; ++i, --j) {
    r2i2_point tmp = ccw_hole.pts[i];
    ccw_hole.pts[i] = ccw_hole.pts[j];
    ccw_hole.pts[j] = tmp;
  }
  const r2i2_ring *br = &L.heaters[1].shape.polys[0].outer;
  double both = convex_overlap(&dp->outer, br) - convex_overlap(&ccw_hole, br);
  r2i2_ring_free(&ccw_hole);
  CHECK(both > 50 * mm2); /* the fixture does overlap them */
  CHECK_REL(r2i2_mesh_area(m, R2I2_REGION_HEATER_TOP | R2I2_REGION_HEATER_BOTTOM), both, RTOL);
  printf("areas: total %.6g mm2, top&bottom overlap %.6f mm2\n",
         r2i2_mesh_area(m, 0) / mm2, both / mm2);

  /* (2) embedded edges: every one is a triangle edge and lies on a layout segment; every
   * layout segment is covered over its full length */
  unsigned char *seen = calloc((size_t)m->nedges, 1);
  int not_tri = 0;
  for (int k = 0; k < m->nedges; ++k)
    not_tri += !r2i2_mesh_has_edge(m, m->edges[2 * k], m->edges[2 * k + 1]);
  CHECK(not_tri == 0);
  check_region_covered(m, &L.outline, seen);
  check_region_covered(m, &L.perimeter, seen);
  double dlen = check_region_covered(m, &L.heaters[0].shape, seen);
  CHECK_REL(dlen, 4 * sqrt(2.0) * (R + r) * FIX_MM, RTOL);
  for (int h = 1; h < L.nheaters; ++h)
    check_region_covered(m, &L.heaters[h].shape, seen);
  CHECK_REL(check_region_covered(m, &L.heaters[2].shape, seen), 2 * (30 + 4) * FIX_MM, RTOL);
  check_region_covered(m, &L.heaters[1].electrodes[0].pad, seen);
  check_region_covered(m, &L.seals[0].shape, seen);
  for (int h = 0; h < L.nheaters; ++h)
    for (int e = 0; e < L.heaters[h].nelectrodes; ++e) {
      const r2i2_electrode *E = &L.heaters[h].electrodes[e];
      if (E->kind == R2I2_ELECTRODE_SEGMENT)
        CHECK_REL(covered(m, E->a, E->b, seen), hypot(E->b.x - E->a.x, E->b.y - E->a.y), RTOL);
    }
  int stray = 0;
  for (int k = 0; k < m->nedges; ++k)
    stray += !seen[k];
  CHECK(stray == 0);
  printf("mesh: %d nodes, %d triangles, %d embedded edges, diamond boundary %.9f mm\n",
         m->nnodes, m->ntri, m->nedges, dlen / FIX_MM);
  free(seen);

  r2i2_mesh_destroy(&m);
  CHECK(m == NULL);
  r2i2_mesh_destroy(&m);
  r2i2_mesh_destroy(NULL);
  fix_layout_free(&L);
  return check_result("test_mesh_regions");
}
