/* Electrode node sets: electrodes numbered heater by heater; every node of a segment
 * electrode lies on its segment and both end points are among them; every node of a
 * pad electrode lies on the pad boundary, with all four corners. "On" means within
 * 1e-9 m: nodes on a straight embedded curve are interpolated on it, so they are off
 * by round-off only (~1e-17 m), while the nearest node not on it is >= 0.1 mm away. */
#include "check.h"
#include "mesh/mesh.h"
#include "mesh_fixture.h"

#define ON_TOL 1e-9

static int node_at(const r2i2_mesh *m, const int *nodes, int n, r2i2_point p)
{
  for (int i = 0; i < n; ++i)
    if (hypot(m->xy[2 * nodes[i]] - p.x, m->xy[2 * nodes[i] + 1] - p.y) < ON_TOL)
      return 1;
  return 0;
}

static double ring_dist(const r2i2_ring *r, const double p[2])
{
  double d = INFINITY;
  for (int j = 0; j < r->n; ++j)
    d = fmin(d, fix_seg_dist(p, r->pts[j], r->pts[(j + 1) % r->n]));
  return d;
}

int main(void)
{
  r2i2_layout L;
  fix_layout(&L);
  r2i2_mesh_opts o;
  r2i2_mesh_opts_default(&o);
  r2i2_mesh *m = NULL;
  CHECK_OK(r2i2_mesh_generate(&L, &o, NULL, &m));
  if (!m)
    return check_result("test_mesh_electrodes");

  const int want_heater[5] = {0, 0, 1, 2, 2};
  CHECK(m->nelec == 5);
  CHECK(m->elec_ptr[0] == 0);
  int e = 0;
  for (int h = 0; h < L.nheaters; ++h)
    for (int k = 0; k < L.heaters[h].nelectrodes && e < m->nelec; ++k, ++e) {
      const r2i2_electrode *E = &L.heaters[h].electrodes[k];
      const int *nodes = m->elec_nodes + m->elec_ptr[e];
      int n = m->elec_ptr[e + 1] - m->elec_ptr[e];
      CHECK(m->elec_heater[e] == want_heater[e]);
      int off = 0, dup = 0;
      for (int i = 0; i < n; ++i) {
        const double *p = &m->xy[2 * nodes[i]];
        double d = E->kind == R2I2_ELECTRODE_SEGMENT ? fix_seg_dist(p, E->a, E->b)
                                                     : ring_dist(&E->pad.polys[0].outer, p);
        off += !(d < ON_TOL);
        dup += i > 0 && nodes[i] <= nodes[i - 1]; /* sorted, no repeats */
      }
      CHECK(off == 0);
      CHECK(dup == 0);
      double len;
      if (E->kind == R2I2_ELECTRODE_SEGMENT) {
        CHECK(node_at(m, nodes, n, E->a));
        CHECK(node_at(m, nodes, n, E->b));
        len = hypot(E->b.x - E->a.x, E->b.y - E->a.y);
        /* a straight curve of length len meshed at size ~size_min: len/size_min + 1
         * nodes, allowing sizes up to 1.5 size_min */
        CHECK(n >= (int)(len / (1.5 * o.size_min)) + 1);
      } else {
        const r2i2_ring *r = &E->pad.polys[0].outer;
        for (int j = 0; j < r->n; ++j)
          CHECK(node_at(m, nodes, n, r->pts[j]));
        len = 4 * 1.5 * FIX_MM;
        CHECK(n >= (int)(len / (1.5 * o.size_min)));
      }
      printf("electrode %s/%s: %d nodes on %.3f mm\n", L.heaters[h].name, E->name, n,
             len / FIX_MM);
    }

  /* the north electrode crosses the band inside the heater: its interior nodes are
   * shared by triangles on both sides (the line is embedded, not a boundary) */
  const int *north = m->elec_nodes + m->elec_ptr[0];
  int nn = m->elec_ptr[1] - m->elec_ptr[0], left = 0, right = 0;
  for (int t = 0; t < m->ntri; ++t)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < nn; ++i)
        if (m->tri[3 * t + j] == north[i]) {
          double cx = 0;
          for (int q = 0; q < 3; ++q)
            cx += m->xy[2 * m->tri[3 * t + q]] / 3;
          left += cx < FIX_DIAMOND_X * FIX_MM;
          right += cx > FIX_DIAMOND_X * FIX_MM;
        }
  CHECK(left > 0 && right > 0);

  r2i2_mesh_destroy(&m);
  fix_layout_free(&L);
  return check_result("test_mesh_electrodes");
}
