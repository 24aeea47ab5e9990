/* Failures are clean: bad layouts and options are rejected with a message naming the
 * part and value, a gmsh failure becomes R2I2_LIBRARY carrying gmsh's text, and
 * meshing works again in the same process after each failure. */
#include "check.h"
#include "mesh/gmsh_api.h"
#include "mesh/mesh.h"
#include "mesh_fixture.h"

static void add_heater(r2i2_layout *L, const char *name, double x0, double y0, double x1,
                       double y1)
{
  L->heaters = realloc(L->heaters, (size_t)(L->nheaters + 1) * sizeof *L->heaters);
  r2i2_heater *H = &L->heaters[L->nheaters++];
  memset(H, 0, sizeof *H);
  snprintf(H->name, sizeof H->name, "%s", name);
  H->side = R2I2_SIDE_TOP;
  fix_rect(&H->shape, x0, y0, x1, y1);
}

int main(void)
{
  r2i2_mesh_opts o;
  r2i2_mesh_opts_default(&o);
  o.size_min = 1e-3;
  r2i2_mesh *m = NULL;

  /* (8) an empty outline */
  r2i2_layout L;
  memset(&L, 0, sizeof L);
  CHECK_FAILS(r2i2_mesh_generate(&L, &o, NULL, &m), R2I2_GEOMETRY, "empty outline");
  CHECK(m == NULL);

  /* a ring of two points */
  double two[4] = {0, 0, 10, 0};
  fix_region(&L.outline, 2, two, 0, NULL);
  CHECK_FAILS(r2i2_mesh_generate(&L, &o, NULL, &m), R2I2_GEOMETRY,
              "a ring of 2 points cannot bound a region");
  fix_layout_free(&L);

  /* bad options name the option and value */
  fix_layout(&L);
  r2i2_mesh_opts bad = o;
  bad.size_min = -1e-3;
  CHECK_FAILS(r2i2_mesh_generate(&L, &bad, NULL, &m), R2I2_CASE, "size_min is -0.001 m");
  bad = o;
  bad.size_max = 0.5 * o.size_min;
  CHECK_FAILS(r2i2_mesh_generate(&L, &bad, NULL, &m), R2I2_CASE, "size_max is 0.0005 m");
  bad = o;
  bad.grading = 0;
  CHECK_FAILS(r2i2_mesh_generate(&L, &bad, NULL, &m), R2I2_CASE, "grading is 0 m");
  bad = o;
  bad.threads = 0;
  CHECK_FAILS(r2i2_mesh_generate(&L, &bad, NULL, &m), R2I2_CASE, "threads is 0");

  /* a zero-length electrode segment */
  r2i2_electrode *west = &L.heaters[2].electrodes[0];
  r2i2_point b = west->b;
  west->b = west->a;
  CHECK_FAILS(r2i2_mesh_generate(&L, &o, NULL, &m), R2I2_GEOMETRY,
              "electrode 'west' of heater 'strip' is a segment of zero length at (10, -2) mm");
  west->b = b;

  /* an electrode segment entirely outside the device */
  r2i2_point a = west->a;
  west->a = fix_pt(70, -2);
  west->b = fix_pt(70, 2);
  CHECK_FAILS(r2i2_mesh_generate(&L, &o, NULL, &m), R2I2_GEOMETRY,
              "lies outside the meshed outline");
  west->a = a;
  west->b = b;

  /* a heater reaching past the outline is named */
  add_heater(&L, "overhang", 50, -5, 70, 5);
  CHECK_FAILS(r2i2_mesh_generate(&L, &o, NULL, &m), R2I2_GEOMETRY,
              "part 'overhang' of the layout reaches outside the outline");
  CHECK(m == NULL);
  r2i2_region_free(&L.heaters[--L.nheaters].shape);

  /* a gmsh failure: the translation carries the call and gmsh's own text */
  CHECK_OK(r2i2_gmsh_initialize(0));
  CHECK_FAILS(r2i2_gmsh_set_number("Mesh.NoSuchOption", 1), R2I2_LIBRARY,
              "gmsh option Mesh.NoSuchOption = 1 failed");
  r2i2_error_clear();
  (void)r2i2_gmsh_set_number("Mesh.NoSuchOption", 1);
  CHECK(strstr(r2i2_error_message(), "NoSuchOption") != NULL);
  printf("gmsh error: %s\n", r2i2_error_message());
  r2i2_error_clear();
  int lines[1] = {12345};
  CHECK_FAILS(r2i2_gmsh_embed_lines(lines, 1, 999), R2I2_LIBRARY, "mesh embed");
  CHECK_OK(r2i2_gmsh_finalize());

  /* after all of that, meshing still works */
  CHECK_OK(r2i2_mesh_generate(&L, &o, NULL, &m));
  CHECK(m != NULL);
  if (m)
    CHECK_REL(r2i2_mesh_area(m, 0), 120 * 60 * FIX_MM * FIX_MM, 1e-10);
  r2i2_mesh_destroy(&m);
  fix_layout_free(&L);

  CHECK(strcmp(r2i2_mesh_gmsh_version(), "4") > 0);
  printf("gmsh %s\n", r2i2_mesh_gmsh_version());
  return check_result("test_mesh_errors");
}
