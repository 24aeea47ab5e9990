/* The fused seal width (physics/seal/width.h: the triangles whose three nodes are set,
 * what the membrane seals) on bands of known width, and the nodal 0.5 crossing beside it.
 *
 * (1) Structured meshes of squares of side h = 0.25 mm, each cut into two triangles (the
 * diagonal alternating like a checkerboard), with the nodes set on a band whose edges are
 * mesh lines, so the triangles with three set nodes are that band exactly:
 *   - a straight band w = 2.5 mm wide along a 30 mm centreline, set 2.25 mm past each
 *     end: the fused area along the centreline is 30 mm x w (the triangles past the ends
 *     do not count), the fused width w; the total fused area is larger by the ends;
 *   - a square band w = 1.5 mm wide round a closed centreline of half side R = 6.25 mm
 *     (mitred corners): its area 8 R w is the length 8 R times w, so the fused width is w.
 * At every station the fused width is w to the 1e-6-step bisection (1e-9 m here). The
 * nodal crossing reads w + h: across the row of triangles outside the band the set field
 * falls from 1 to 0 linearly at every x, so it crosses 0.5 half a row out on each side
 * (1e-9 m: the linear interpolation between marching steps is exact inside that row).
 * (2) A gmsh mesh of a 30 x 4 mm strip heater (size_min 0.25 mm), nodes set on the trace,
 * whose edges the mesh embeds: the fused triangles are the trace, so the fused area is its
 * 120 mm^2 and the fused width 4 mm, both to 1e-9 relative (round-off of the triangle
 * areas; any triangle more or less is 1e-4 of it), and 4 mm at every station. The nodal
 * crossing lies in the first ring of triangles outside the trace on each side: at least
 * half their smallest altitude (the field's slope is at most 1 / altitude) and at most
 * their longest edge away from the trace (beyond that ring the field is 0), so it reads
 * w + [a_min, 2 e_max], with a marching step (a quarter of the shortest edge) of slack. */
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "strip_layout.h"
#include "geom/geom.h"
#include "mesh/locate.h"
#include "physics/seal/width.h"

enum { MAXST = 512 };

/* A structured mesh of [x0, x1] x [y0, y1] in squares of side h. */
static r2i2_mesh *grid(double x0, double y0, double x1, double y1, double h)
{
  int nx = (int)lround((x1 - x0) / h), ny = (int)lround((y1 - y0) / h);
  r2i2_mesh *m = calloc(1, sizeof *m);
  m->nnodes = (nx + 1) * (ny + 1);
  m->ntri = 2 * nx * ny;
  m->xy = malloc((size_t)m->nnodes * 2 * sizeof *m->xy);
  m->tri = malloc((size_t)m->ntri * 3 * sizeof *m->tri);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      m->xy[2 * (j * (nx + 1) + i)] = x0 + i * h;
      m->xy[2 * (j * (nx + 1) + i) + 1] = y0 + j * h;
    }
  int t = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 2, d = a + nx + 1;
      int q[6] = {a, b, c, a, c, d}, r[6] = {a, b, d, b, c, d};
      const int *v = (i + j) % 2 ? r : q; /* both counter-clockwise */
      for (int k = 0; k < 6; ++k)
        m->tri[3 * t + k] = v[k];
      t += 2;
    }
  m->h_min = h;
  m->h_max = h * sqrt(2.0);
  return m;
}

/* cell[t] = 1 where the triangle's three nodes are set: the seal physics' seal_set */
static void cells_set(const r2i2_mesh *m, const double *node, double *cell)
{
  for (int t = 0; t < m->ntri; ++t) {
    const int *v = &m->tri[3 * t];
    cell[t] = node[v[0]] > 0 && node[v[1]] > 0 && node[v[2]] > 0;
  }
}

static double tri_area(const r2i2_mesh *m, int t)
{
  const int *v = &m->tri[3 * t];
  const double *p = &m->xy[2 * v[0]], *q = &m->xy[2 * v[1]], *r = &m->xy[2 * v[2]];
  return 0.5 * fabs((q[0] - p[0]) * (r[1] - p[1]) - (r[0] - p[0]) * (q[1] - p[1]));
}

/* A layout of one heater of nominal width w along the n points of pts. */
static void one_heater(r2i2_layout *L, int n, const r2i2_point *pts, int closed, double w)
{
  r2i2_layout_init(L);
  L->heaters = calloc(1, sizeof *L->heaters);
  L->nheaters = 1;
  r2i2_heater *H = &L->heaters[0];
  H->centreline.pts = malloc((size_t)n * sizeof *pts);
  for (int i = 0; i < n; ++i)
    H->centreline.pts[i] = pts[i];
  H->centreline.n = n;
  H->centreline_closed = closed;
  H->trace_width = w;
}

/* Every station of the heater's fused (cells) and set (nodes) profiles, with the
 * spacing, margin, step and reach the seal physics measures with. */
static int profiles(const r2i2_locator *loc, const r2i2_mesh *m, const r2i2_heater *H, const double *node,
                    const double *cell, double *fused, double *nodal)
{
  double s[MAXST], w = H->trace_width;
  int n = 0, n2 = 0;
  CHECK_OK(r2i2_seal_width_profile(loc, cell, R2I2_ON_CELLS, &H->centreline, H->centreline_closed, 0.5 * w, 1.5 * w,
                                   0.25 * m->h_min, 3 * w, MAXST, s, fused, &n));
  CHECK_OK(r2i2_seal_width_profile(loc, node, R2I2_ON_NODES, &H->centreline, H->centreline_closed, 0.5 * w, 1.5 * w,
                                   0.25 * m->h_min, 3 * w, MAXST, s, nodal, &n2));
  CHECK(n == n2 && n > 0);
  return n;
}

/* (1) a band of known width on the structured mesh: nodes set where inside(x, y). */
static void band(const char *what, const r2i2_layout *L, int (*inside)(double, double), double want_span_area,
                 double want_total_area)
{
  const double h = 0.25e-3;
  r2i2_mesh *m = grid(-20e-3, -10e-3, 20e-3, 10e-3, h);
  r2i2_locator *loc = NULL;
  CHECK_OK(r2i2_locator_create(m, &loc));
  double *node = malloc((size_t)m->nnodes * sizeof *node), *cell = malloc((size_t)m->ntri * sizeof *cell);
  for (int i = 0; i < m->nnodes; ++i)
    node[i] = inside(m->xy[2 * i], m->xy[2 * i + 1]);
  cells_set(m, node, cell);
  double total = 0, area = 0, fused[MAXST], nodal[MAXST];
  for (int t = 0; t < m->ntri; ++t)
    total += cell[t] * tri_area(m, t);
  CHECK_REL(total, want_total_area, 1e-9);
  const r2i2_heater *H = &L->heaters[0];
  r2i2_seal_width_fused_area(m, cell, L, &area);
  double w = H->trace_width, length = r2i2_seal_width_length(H);
  CHECK_REL(area, want_span_area, 1e-9);
  CHECK_REL(area / length, w, 1e-9);
  int n = loc ? profiles(loc, m, H, node, cell, fused, nodal) : 0;
  for (int k = 0; k < n; ++k) {
    CHECK_ABS(fused[k], w, 1e-9);
    CHECK_ABS(nodal[k], w + h, 1e-9);
  }
  printf("%s: fused width %.6f mm (area %.4f mm^2 over %.3f mm), stations %.6f mm; nodal %.6f mm = w + h\n", what,
         1e3 * area / length, 1e6 * area, 1e3 * length, n ? 1e3 * fused[0] : NAN, n ? 1e3 * nodal[0] : NAN);
  free(node);
  free(cell);
  r2i2_locator_destroy(&loc);
  r2i2_mesh_destroy(&m);
}

static int in_strip(double x, double y) { return fabs(x) <= 17.25e-3 + 1e-9 && fabs(y) <= 1.25e-3 + 1e-9; }

static int in_square_band(double x, double y)
{
  double d = fmax(fabs(x), fabs(y));
  return d >= 5.5e-3 - 1e-9 && d <= 7e-3 + 1e-9;
}

/* (2) the trace of a gmsh-meshed strip heater set. */
static int on_trace(const double *p) { return fabs(p[0]) <= 15e-3 + 1e-9 && fabs(p[1]) <= 2e-3 + 1e-9; }

static void gmsh_strip(void)
{
  r2i2_layout L;
  r2i2_heater *H = strip_layout(&L);
  H->centreline.pts = malloc(2 * sizeof *H->centreline.pts);
  H->centreline.pts[0] = (r2i2_point){-0.015, 0};
  H->centreline.pts[1] = (r2i2_point){0.015, 0};
  H->centreline.n = 2;
  H->trace_width = 0.004;
  r2i2_mesh_opts o;
  r2i2_mesh_opts_default(&o);
  o.size_min = 0.25e-3;
  o.size_max = 3e-3;
  r2i2_mesh *m = NULL;
  r2i2_locator *loc = NULL;
  CHECK_OK(r2i2_mesh_generate(&L, &o, NULL, &m));
  CHECK_OK(r2i2_locator_create(m, &loc));
  if (m && loc) {
    double *node = malloc((size_t)m->nnodes * sizeof *node), *cell = malloc((size_t)m->ntri * sizeof *cell);
    for (int i = 0; i < m->nnodes; ++i)
      node[i] = on_trace(&m->xy[2 * i]);
    cells_set(m, node, cell);
    /* the first ring outside the trace along its long sides: smallest altitude, longest edge */
    double a_min = INFINITY, e_max = 0, area = 0, fused[MAXST], nodal[MAXST];
    for (int t = 0; t < m->ntri; ++t) {
      const int *v = &m->tri[3 * t];
      int nset = (node[v[0]] > 0) + (node[v[1]] > 0) + (node[v[2]] > 0);
      if (nset == 0 || nset == 3)
        continue;
      double emax = 0;
      for (int k = 0; k < 3; ++k) {
        const double *p = &m->xy[2 * v[k]], *q = &m->xy[2 * v[(k + 1) % 3]];
        emax = fmax(emax, hypot(q[0] - p[0], q[1] - p[1]));
      }
      a_min = fmin(a_min, 2 * tri_area(m, t) / emax);
      e_max = fmax(e_max, emax);
    }
    r2i2_seal_width_fused_area(m, cell, &L, &area);
    double w = 4e-3, length = r2i2_seal_width_length(H);
    CHECK_REL(area, 30e-3 * w, 1e-9);
    CHECK_REL(area / length, w, 1e-9);
    int n = profiles(loc, m, H, node, cell, fused, nodal);
    double slack = 0.25 * m->h_min, lo = INFINITY, hi = 0;
    for (int k = 0; k < n; ++k) {
      CHECK_ABS(fused[k], w, 1e-9);
      CHECK(nodal[k] >= w + a_min - slack && nodal[k] <= w + 2 * e_max + slack);
      lo = fmin(lo, nodal[k]);
      hi = fmax(hi, nodal[k]);
    }
    printf("gmsh strip: fused width %.6f mm (area %.4f mm^2), stations %.6f mm; nodal %.4f to %.4f mm over %d "
           "stations (bounds w + %.4f to w + %.4f mm)\n",
           1e3 * area / length, 1e6 * area, n ? 1e3 * fused[0] : NAN, 1e3 * lo, 1e3 * hi, n, 1e3 * a_min,
           2e3 * e_max);
    CHECK(lo > w); /* the nodal crossing reads wider than the triangles the membrane seals */
    free(node);
    free(cell);
  }
  r2i2_locator_destroy(&loc);
  r2i2_mesh_destroy(&m);
  r2i2_layout_free(&L);
}

int main(void)
{
  r2i2_layout L;
  one_heater(&L, 2, (r2i2_point[]){{-15e-3, 0}, {15e-3, 0}}, 0, 2.5e-3);
  band("straight band", &L, in_strip, 30e-3 * 2.5e-3, 34.5e-3 * 2.5e-3);
  r2i2_layout_free(&L);
  const double R = 6.25e-3;
  one_heater(&L, 4, (r2i2_point[]){{R, -R}, {R, R}, {-R, R}, {-R, -R}}, 1, 1.5e-3);
  band("square band", &L, in_square_band, 8 * R * 1.5e-3, 8 * R * 1.5e-3);
  r2i2_layout_free(&L);
  gmsh_strip();
  return check_result("test_seal_width_fused");
}
