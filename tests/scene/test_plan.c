/* The planner runs only the effects a scene calls for: a cool-down study never plans the
 * membrane, an inflation with prescribed seals never plans the electrothermal, the full
 * chain plans each physics where it belongs, and a stage needing an unbuilt physics is
 * flagged. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "case/case.h"
#include "check.h"
#include "scene/plan.h"

static const char *geometry =
    "schema: 1\n"
    "name: plan\n"
    "geometry:\n"
    "  units: mm\n"
    "  outline: {shape: rectangle, size: [60, 40], seal_width: 4 mm}\n"
    "  heaters:\n"
    "    - name: h\n"
    "      side: top\n"
    "      shape: strip\n"
    "      from: [-15, 0]\n"
    "      to: [15, 0]\n"
    "      width: 4 mm\n"
    "      electrodes:\n"
    "        - {segment: [[-15, -2], [-15, 2]]}\n"
    "        - {segment: [[15, -2], [15, 2]]}\n";

static int load(const char *stages, r2i2_case **c)
{
  char dir[] = "/tmp/r2i2-plan-XXXXXX";
  if (!mkdtemp(dir))
    return -1;
  char path[256];
  snprintf(path, sizeof path, "%s/case.yaml", dir);
  FILE *f = fopen(path, "w");
  if (!f)
    return -1;
  fprintf(f, "%s%s", geometry, stages);
  fclose(f);
  int rc = r2i2_case_load(dir, 0, NULL, NULL, c);
  unlink(path);
  rmdir(dir);
  return rc;
}

enum { ET = R2I2_PHYS_ELECTROTHERMAL, SEAL = R2I2_PHYS_SEAL, MB = R2I2_PHYS_MEMBRANE };

int main(void)
{
  r2i2_case *c = NULL;
  r2i2_plan p;

  /* cool-down study: heat and cool under vacuum, temperatures wanted */
  CHECK_OK(load("stages:\n"
                "  - {name: heat, pressure: -80 kPa, heaters: {h: 3 W}, duration: 30 s}\n"
                "  - {name: cool, pressure: -80 kPa, duration: 30 s}\n"
                "outputs: [temperature]\n",
                &c));
  if (c) {
    CHECK_OK(r2i2_plan_make(c, &p));
    CHECK(p.stages[0].run[ET] && p.stages[1].run[ET]);
    CHECK(!p.used[MB]);
    CHECK(!p.used[SEAL]); /* nothing asks for seals */
    CHECK(strstr(p.stages[0].why[MB], "flat") != NULL);
    r2i2_plan_free(&p);
    r2i2_case_destroy(&c);
  }

  /* inflation with prescribed seals: no electrothermal, no seal physics */
  CHECK_OK(load("stages:\n"
                "  - {name: inflate, pressure: 15 kPa, sealed: [h], until: converged, duration: 2 s}\n"
                "outputs: [bend_angle]\n",
                &c));
  if (c) {
    CHECK_OK(r2i2_plan_make(c, &p));
    CHECK(!p.used[ET] && !p.used[SEAL]);
    CHECK(p.stages[0].run[MB]);
    r2i2_plan_free(&p);
    r2i2_case_destroy(&c);
  }

  /* the chain: form under vacuum, cool until set, inflate, reheat to release */
  CHECK_OK(load("stages:\n"
                "  - {name: form, pressure: -80 kPa, heaters: {h: 3 W}, duration: 20 s}\n"
                "  - {name: cool, pressure: -80 kPa, until: set, duration: 60 s}\n"
                "  - {name: inflate, pressure: 7 kPa, until: converged, duration: 2 s}\n"
                "  - {name: release, pressure: 7 kPa, heaters: {h: 3 W}, until: released, duration: 30 s}\n"
                "outputs: [seal_width, bend_angle]\n",
                &c));
  if (c) {
    CHECK_OK(r2i2_plan_make(c, &p));
    CHECK(p.stages[0].run[ET] && p.stages[0].run[SEAL] && !p.stages[0].run[MB]);
    CHECK(p.stages[1].run[ET] && p.stages[1].run[SEAL] && !p.stages[1].run[MB]);
    CHECK(p.stages[2].run[MB]);
    /* fused seals (the default mode): the reheat releases by the peel-load rule, no shape */
    CHECK(p.stages[3].run[ET] && p.stages[3].run[SEAL] && !p.stages[3].run[MB]);
    CHECK(strstr(p.stages[3].why[SEAL], "release") != NULL);
    CHECK(strstr(p.stages[3].why[MB], "peel load") != NULL);
    r2i2_plan_free(&p);
    r2i2_case_destroy(&c);
  }

  /* the same chain with cohesive seals: the membrane runs in the reheat and decides */
  CHECK_OK(load("stages:\n"
                "  - {name: form, pressure: -80 kPa, heaters: {h: 3 W}, duration: 20 s}\n"
                "  - {name: cool, pressure: -80 kPa, until: set, duration: 60 s}\n"
                "  - {name: inflate, pressure: 7 kPa, until: converged, duration: 2 s}\n"
                "  - {name: release, pressure: 7 kPa, heaters: {h: 3 W}, until: released, duration: 30 s}\n"
                "outputs: [seal_width, bend_angle]\n"
                "solver:\n  seal: {mode: cohesive}\n",
                &c));
  if (c) {
    CHECK_OK(r2i2_plan_make(c, &p));
    CHECK(p.stages[3].run[ET] && p.stages[3].run[SEAL] && p.stages[3].run[MB]);
    CHECK(strstr(p.stages[3].why[MB], "cohesive") != NULL);
    r2i2_plan_free(&p);
    r2i2_case_destroy(&c);
  }

  /* physics by name */
  CHECK(r2i2_physics_find("membrane") == &r2i2_physics_table()[MB]);
  CHECK(r2i2_physics_find("thermal") == NULL);
  CHECK(strstr(r2i2_error_message(), "no physics named 'thermal'") != NULL);
  r2i2_error_clear();
  return check_result("test_scene_plan");
}
