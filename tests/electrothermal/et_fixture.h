/* r2i2 tests — electrothermal fixtures: a case directory written to a temporary
 * folder from YAML text, loaded, meshed and turned into a model. */
#ifndef R2I2_TESTS_ET_FIXTURE_H
#define R2I2_TESTS_ET_FIXTURE_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "case/case.h"
#include "mesh/mesh.h"
#include "physics/electrothermal/electrothermal.h"

typedef struct {
  char dir[256];
  r2i2_case *c;
  r2i2_mesh *m;
  r2i2_et *et;
} et_fix;

/* Write yaml as DIR/case.yaml, load it with the --set overrides, mesh it, build the model. */
static inline int et_fix_open(et_fix *f, const char *yaml, int nsets, const char *const *sets)
{
  memset(f, 0, sizeof *f);
  snprintf(f->dir, sizeof f->dir, "/tmp/r2i2-et-XXXXXX");
  if (!mkdtemp(f->dir))
    return r2i2_error_set(R2I2_IO, __FILE__, __LINE__, __func__, "mkdtemp failed");
  char path[400];
  snprintf(path, sizeof path, "%s/case.yaml", f->dir);
  FILE *out = fopen(path, "w");
  if (!out)
    return r2i2_error_set(R2I2_IO, __FILE__, __LINE__, __func__, "cannot write %s", path);
  fputs(yaml, out);
  fclose(out);
  R2I2_CALL(r2i2_case_load(f->dir, nsets, sets, NULL, &f->c));
  R2I2_CALL(r2i2_mesh_generate(&f->c->layout, &f->c->mesh, NULL, &f->m));
  R2I2_CALL(r2i2_et_create(f->c, f->m, NULL, &f->et));
  return 0;
}

/* et_fix_open on a uniform mesh of h_mm millimetres with elements of the given order. */
static inline int et_fix_open_uniform(et_fix *f, const char *yaml, double h_mm, int order)
{
  char s1[64], s2[64], s3[64];
  snprintf(s1, sizeof s1, "mesh.size_min=%g mm", h_mm);
  snprintf(s2, sizeof s2, "mesh.size_max=%g mm", h_mm);
  snprintf(s3, sizeof s3, "solver.electrothermal.order=%d", order);
  const char *sets[] = {s1, s2, s3};
  return et_fix_open(f, yaml, 3, sets);
}

static inline void et_fix_close(et_fix *f)
{
  r2i2_et_destroy(&f->et);
  r2i2_mesh_destroy(&f->m);
  r2i2_case_destroy(&f->c);
  if (f->dir[0]) {
    char path[400];
    snprintf(path, sizeof path, "%s/case.yaml", f->dir);
    remove(path);
    rmdir(f->dir);
  }
}

#endif
