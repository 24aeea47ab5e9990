/* limits.max_triangles: the up-front mesh estimate against the mesh gmsh makes, and the
 * refusal when the estimate exceeds the limit.
 *
 * The estimate counts equilateral triangles of the local target size, times the factor
 * gmsh's Frontal-Delaunay makes more where the size is strongly graded (1.45 measured at
 * small size_min); the rest of the error is in overlapping bands, counted high. Measured
 * ratios estimate/gmsh 0.84 to 1.45; the test allows 0.8 to 1.5, where it allowed 0.5 to
 * 2 before the factor (a small size_min was then underestimated by a third). */
#include <stdlib.h>

#include "case/case.h"
#include "tests/check.h"

static void estimate_vs_mesh(r2i2_log *log, const char *dir, int nsets, const char *const *sets)
{
  r2i2_case *c = NULL;
  CHECK_OK(r2i2_case_load(dir, nsets, sets, log, &c));
  if (!c)
    return;
  r2i2_mesh *m = NULL;
  CHECK_OK(r2i2_mesh_generate(&c->layout, &c->mesh, log, &m));
  if (m) {
    double ratio = c->limits.triangles_estimate / m->ntri;
    printf("%s %s %s: estimate %.0f, gmsh %d triangles (ratio %.3f)\n", dir, nsets ? sets[0] : "",
           nsets > 1 ? sets[1] : "", c->limits.triangles_estimate, m->ntri, ratio);
    CHECK(ratio > 0.8 && ratio < 1.5); /* a guard may overestimate (overlapping bands), not halve */
    CHECK(c->limits.max_triangles == 2e6); /* the documented default */
  }
  r2i2_mesh_destroy(&m);
  r2i2_case_destroy(&c);
}

int main(void)
{
  const char *src = getenv("R2I2_SOURCE_DIR");
  char bend[1024], svg[1024];
  snprintf(bend, sizeof bend, "%s/cases/bend-diamond-28x28", src ? src : R2I2_SOURCE_DIR);
  snprintf(svg, sizeof svg, "%s/cases/svg-diamond", src ? src : R2I2_SOURCE_DIR);
  r2i2_log *log = NULL;
  CHECK_OK(r2i2_log_create(R2I2_LOG_ERROR, &log));

  estimate_vs_mesh(log, bend, 0, NULL);
  estimate_vs_mesh(log, svg, 0, NULL);
  estimate_vs_mesh(log, bend, 2, (const char *const[]){"mesh.size_min=0.3 mm", "mesh.grading=3 mm"});
  estimate_vs_mesh(log, bend, 2, (const char *const[]){"mesh.size_max=1.5 mm", "mesh.size_min=1.5 mm"});
  estimate_vs_mesh(log, bend, 2, (const char *const[]){"mesh.size_max=6 mm", "mesh.grading=20 mm"});
  /* a small size_min, where the graded band is most of the mesh (~1 s of gmsh) */
  estimate_vs_mesh(log, bend, 1, (const char *const[]){"mesh.size_min=0.1 mm"});

  /* over the limit: refused when the case is read, naming the estimate and the key */
  r2i2_case *c = NULL;
  CHECK_FAILS(r2i2_case_load(bend, 1, (const char *const[]){"limits.max_triangles=1000"}, log, &c),
              R2I2_CASE, "more than limits.max_triangles = 1e+03");
  CHECK(c == NULL);
  CHECK_FAILS(r2i2_case_load(bend, 2, (const char *const[]){"mesh.size_min=0.001 mm", "mesh.size_max=0.5 mm"}, log, &c),
              R2I2_CASE, "--set limits.max_triangles=");
  /* raised: accepted, and the estimate is what the refusal reported */
  CHECK_OK(r2i2_case_load(bend, 3, (const char *const[]){"mesh.size_min=0.001 mm", "mesh.size_max=0.5 mm", "limits.max_triangles=1e9"},
                          log, &c));
  if (c) {
    CHECK(c->limits.max_triangles == 1e9);
    CHECK(c->limits.triangles_estimate > 2e6);
  }
  r2i2_case_destroy(&c);
  /* a bad limit is a bad case */
  CHECK_FAILS(r2i2_case_load(bend, 1, (const char *const[]){"limits.max_triangles=0"}, log, &c), R2I2_CASE,
              "limits.max_triangles");
  /* an unknown key written only by --set is a bad path on the command line (usage, 64) */
  CHECK_FAILS(r2i2_case_load(bend, 1, (const char *const[]){"limits.max_nodes=5"}, log, &c), R2I2_USAGE,
              "unknown key 'limits.max_nodes'");
  r2i2_log_destroy(&log);
  return check_result("test_limits");
}
