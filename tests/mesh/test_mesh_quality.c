/* Mesh quality and size grading with the default options (size_min 0.5 mm, size_max
 * 2 mm over 5 mm): (4) edges within 0.5 mm of a heater boundary average below
 * 1.5 size_min (the Threshold field asks for at most size_min + 0.1 (size_max -
 * size_min) = 0.65 mm there) and edges farther than grading + size_max from every
 * graded curve average above 0.5 size_max (the field asks for size_max there);
 * (5) smallest angle above 20 degrees and the reported min angle, h_min and h_max match
 * a recomputation; (7) a second call in the same process gives the same mesh; the log
 * reports the counts and warns when the smallest angle is below min_angle_warn. */
#include <stdlib.h>

#include "check.h"
#include "mesh/mesh.h"
#include "mesh_fixture.h"

static double region_dist(const r2i2_region *g, const double p[2])
{
  double d = INFINITY;
  for (int i = 0; i < g->n; ++i)
    for (int h = -1; h < g->polys[i].nholes; ++h) {
      const r2i2_ring *r = h < 0 ? &g->polys[i].outer : &g->polys[i].holes[h];
      for (int j = 0; j < r->n; ++j)
        d = fmin(d, fix_seg_dist(p, r->pts[j], r->pts[(j + 1) % r->n]));
    }
  return d;
}

static double heater_dist(const r2i2_layout *L, const double p[2])
{
  double d = INFINITY;
  for (int h = 0; h < L->nheaters; ++h)
    d = fmin(d, region_dist(&L->heaters[h].shape, p));
  return d;
}

/* distance to every curve that carries size_min: heaters, seals, electrodes */
static double graded_dist(const r2i2_layout *L, const double p[2])
{
  double d = heater_dist(L, p);
  for (int s = 0; s < L->nseals; ++s)
    d = fmin(d, region_dist(&L->seals[s].shape, p));
  for (int h = 0; h < L->nheaters; ++h)
    for (int e = 0; e < L->heaters[h].nelectrodes; ++e) {
      const r2i2_electrode *E = &L->heaters[h].electrodes[e];
      d = fmin(d, E->kind == R2I2_ELECTRODE_PAD ? region_dist(&E->pad, p)
                                                : fix_seg_dist(p, E->a, E->b));
    }
  return d;
}

static char *slurp(const char *path)
{
  FILE *f = fopen(path, "r");
  if (!f)
    return NULL;
  char *s = calloc(1, 1 << 16);
  size_t n = s ? fread(s, 1, (1 << 16) - 1, f) : 0;
  (void)n;
  fclose(f);
  return s;
}

int main(void)
{
  r2i2_layout L;
  fix_layout(&L);
  r2i2_mesh_opts o;
  r2i2_mesh_opts_default(&o);
  CHECK_ABS(o.size_max, 2e-3, 0);
  CHECK_ABS(o.size_min, 0.5e-3, 0);
  CHECK_ABS(o.grading, 5e-3, 0);
  CHECK_ABS(o.min_angle_warn, 20, 0);
  CHECK(o.optimize == 1 && o.threads == 1);

  r2i2_log *log = NULL;
  CHECK_OK(r2i2_log_create(R2I2_LOG_WARN, &log));
  CHECK_OK(r2i2_log_set_file(log, "test_mesh_quality.log"));
  r2i2_mesh *m = NULL;
  CHECK_OK(r2i2_mesh_generate(&L, &o, log, &m));
  if (!m)
    return check_result("test_mesh_quality");

  double near = 0, far = 0, amin = 180, hmin = INFINITY, hmax = 0;
  int nnear = 0, nfar = 0;
  for (int t = 0; t < m->ntri; ++t)
    for (int j = 0; j < 3; ++j) {
      const double *p = &m->xy[2 * m->tri[3 * t + j]];
      const double *q = &m->xy[2 * m->tri[3 * t + (j + 1) % 3]];
      const double *r = &m->xy[2 * m->tri[3 * t + (j + 2) % 3]];
      double mid[2] = {(p[0] + q[0]) / 2, (p[1] + q[1]) / 2}, h = hypot(q[0] - p[0], q[1] - p[1]);
      if (heater_dist(&L, mid) < 0.5e-3) {
        near += h;
        ++nnear;
      }
      if (graded_dist(&L, mid) > o.grading + o.size_max) {
        far += h;
        ++nfar;
      }
      double ux = q[0] - p[0], uy = q[1] - p[1], wx = r[0] - p[0], wy = r[1] - p[1];
      amin = fmin(amin, atan2(fabs(ux * wy - uy * wx), ux * wx + uy * wy) * 180 / 3.14159265358979);
      hmin = fmin(hmin, h);
      hmax = fmax(hmax, h);
    }
  CHECK(nnear > 100 && nfar > 100);
  near /= nnear > 0 ? nnear : 1;
  far /= nfar > 0 ? nfar : 1;
  printf("mean edge near heaters %.3f mm (%d), far %.3f mm (%d); min angle %.2f deg, "
         "h %.3f..%.3f mm\n", near * 1e3, nnear, far * 1e3, nfar, m->min_angle, m->h_min * 1e3,
         m->h_max * 1e3);
  CHECK(near < 1.5 * o.size_min);
  CHECK(far > 0.5 * o.size_max);
  CHECK(m->min_angle > 20);
  CHECK_ABS(m->min_angle, amin, 1e-9);
  CHECK_REL(m->h_min, hmin, 1e-12);
  CHECK_REL(m->h_max, hmax, 1e-12);

  /* (7) twice in one process, same mesh (threads = 1 is deterministic) */
  r2i2_mesh *m2 = NULL;
  o.min_angle_warn = 89; /* no triangle has all angles above 60, so this warns */
  CHECK_OK(r2i2_mesh_generate(&L, &o, log, &m2));
  if (m2) {
    CHECK(m2->nnodes == m->nnodes && m2->ntri == m->ntri && m2->nedges == m->nedges);
    CHECK(m2->nnodes == m->nnodes &&
          memcmp(m2->xy, m->xy, 2 * (size_t)m->nnodes * sizeof *m->xy) == 0);
    CHECK(m2->ntri == m->ntri &&
          memcmp(m2->tri, m->tri, 3 * (size_t)m->ntri * sizeof *m->tri) == 0);
    CHECK_ABS(m2->min_angle, m->min_angle, 0);
  }
  r2i2_log_destroy(&log);
  char *text = slurp("test_mesh_quality.log");
  CHECK(text != NULL);
  if (text) {
    char want[64];
    snprintf(want, sizeof want, "%d triangles, %d nodes", m->ntri, m->nnodes);
    CHECK(strstr(text, want) != NULL);
    const char *w = strstr(text, "warning: mesh: smallest triangle angle");
    CHECK(w != NULL && strstr(w, "below 89.0 deg") != NULL);
    /* the first mesh, with min_angle_warn 20, did not warn */
    CHECK(w != NULL && strstr(w + 1, "warning: mesh: smallest") == NULL);
    free(text);
  }
  r2i2_mesh_destroy(&m2);
  r2i2_mesh_destroy(&m);
  fix_layout_free(&L);
  return check_result("test_mesh_quality");
}
