/* Mirror symmetry of the inflated twist (cases/twist-actuator, docs/membrane.md "Twist
 * and mirror-image seals"). The pouch of tests/membrane/data/twist-mirror (three +45 deg
 * seals across its chamber, prescribed) is inflated on its mesh M, then on the exact
 * mirror image of M (y -> -y, each triangle's order reversed to stay counter-clockwise)
 * with the mirror-image seals. Every input of the second problem is the mirror image of
 * the first (the seeded bow z = a cos(pi x / L) does not depend on y), so a solver and a
 * twist measure without a handedness of their own must give the opposite signed twist and
 * the same bend angle and step count. Tolerance 1e-6 relative: the two runs differ only by
 * rounding in sums over mirrored coordinates (measured: the same digits to 1e-12 and the same
 * steps). The state must be twisted (|twist| > 1 deg; on this mesh about 10 deg) for the
 * check to mean anything.
 *
 * Not asserted, because it is not so: that the mirror-image geometry meshed on its own gives
 * the opposite twist. Its mesh is not the mirror image of M, and the twist of these pouches
 * is a symmetry-breaking choice (a seal through both sheets is the same seen from above or
 * below, and that swap turns a right-handed twist into a left-handed one) that the
 * mesh can make: re-meshed at size_min 1.3 / 1.4 / 1.5 / 1.6 mm the +45 and -45 deg pouches
 * twist +4.5 / -4.4, +5.0 / +1.7, +9.7 / -9.9, +11.6 / -11.5 deg.
 *
 * Usage: test_membrane_twist_mirror [--steps N] [CASE_DIR [HEATER ...]] (default: the data
 * case, all its heaters sealed). --steps N stops both relaxations after N steps (sanitizer
 * builds, where the full run takes minutes): the mirror symmetry holds at every step, so the
 * two states must still be mirror images; only the twisted-and-converged checks are skipped. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case/case.h"
#include "check.h"
#include "mesh/mesh.h"
#include "physics/membrane/measures.h"
#include "physics/membrane/solver.h"

typedef struct {
  double twist, included;
  long steps;
  int converged;
} twist_run;

/* Inflate on (xy, tri) with the seals given; cover (or NULL): the heater fabric bonded on
 * the top (1) / bottom (2) sheet per triangle, with the heater card's values; bow: the
 * seeded imperfection, m (< 0: bowed down). */
static twist_run inflate(const r2i2_case *c, int nn, const double *xy, int nt, const int *tri,
                         const unsigned char *sealed, const unsigned char *cover, double bow)
{
  twist_run out = {NAN, NAN, 0, 0};
  const r2i2_material *sheet = &c->materials[R2I2_CARD_SHEET];
  r2i2_mem_problem p;
  r2i2_mem_problem_default(&p);
  p.nnodes = nn;
  p.xy = xy;
  p.ntri = nt;
  p.tri = tri;
  p.sealed = sealed;
  p.E = r2i2_material_value(sheet, R2I2_SHEET_YOUNGS_MODULUS);
  p.nu = r2i2_material_value(sheet, R2I2_SHEET_POISSON_RATIO);
  p.thickness = r2i2_material_value(sheet, R2I2_SHEET_THICKNESS);
  p.density = r2i2_material_value(sheet, R2I2_SHEET_DENSITY);
  p.set = c->solver.membrane;
  p.set.imperfection = bow;
  if (cover) {
    const r2i2_material *ht = &c->materials[R2I2_CARD_HEATER];
    p.cover = cover;
    p.lam_E = r2i2_material_value(ht, R2I2_HEATER_YOUNGS_MODULUS);
    p.lam_h = r2i2_material_value(ht, R2I2_HEATER_THICKNESS);
    p.lam_areal_mass = r2i2_material_value(ht, R2I2_HEATER_AREAL_MASS);
  }
  r2i2_mem *m = NULL;
  CHECK_OK(r2i2_mem_create(&p, &m));
  if (!m)
    return out;
  r2i2_mem_status st;
  CHECK_OK(r2i2_mem_relax(m, c->stages[0].pressure, 0.0, c->solver.membrane.max_steps, &st));
  double *top = malloc((size_t)nn * 3 * sizeof(double)), *bot = malloc((size_t)nn * 3 * sizeof(double));
  r2i2_mem_positions(m, 0, top);
  r2i2_mem_positions(m, 1, bot);
  for (int i = 0; i < 3 * nn; ++i)
    top[i] = 0.5 * (top[i] + bot[i]);
  r2i2_bend_measure b;
  CHECK(r2i2_mem_bend_measure(nn, xy, top, &b) == 0);
  out = (twist_run){b.twist_signed, b.included, st.steps, st.converged};
  free(top);
  free(bot);
  r2i2_mem_destroy(&m);
  return out;
}

int main(int argc, char **argv)
{
  long steps = 0;
  if (argc > 2 && strcmp(argv[1], "--steps") == 0) {
    steps = atol(argv[2]);
    argv[2] = argv[0];
    argv += 2;
    argc -= 2;
  }
  char dir[1200];
  const char *src = getenv("R2I2_SOURCE_DIR");
  if (argc > 1)
    snprintf(dir, sizeof dir, "%s", argv[1]);
  else
    snprintf(dir, sizeof dir, "%s/tests/membrane/data/twist-mirror", src ? src : "../../..");
  r2i2_case *c = NULL;
  CHECK_OK(r2i2_case_load(dir, 0, NULL, NULL, &c));
  r2i2_mesh *mesh = NULL;
  if (c)
    CHECK_OK(r2i2_mesh_generate(&c->layout, &c->mesh, NULL, &mesh));
  if (!c || !mesh) {
    r2i2_case_destroy(&c);
    return check_result("test_membrane_twist_mirror");
  }
  if (steps > 0)
    c->solver.membrane.max_steps = steps;
  int nn = mesh->nnodes, nt = mesh->ntri;
  unsigned char *sealed = malloc((size_t)nt);
  double *xy2 = malloc((size_t)nn * 2 * sizeof(double));
  int *tri2 = malloc((size_t)nt * 3 * sizeof(int));
  for (int i = 0; i < nn; ++i) {
    xy2[2 * i] = mesh->xy[2 * i];
    xy2[2 * i + 1] = -mesh->xy[2 * i + 1];
  }
  for (int t = 0; t < nt; ++t) {
    tri2[3 * t] = mesh->tri[3 * t];
    tri2[3 * t + 1] = mesh->tri[3 * t + 2];
    tri2[3 * t + 2] = mesh->tri[3 * t + 1];
  }
  /* perimeter and pre-patterned seals, and the heaters named (default: all) */
  for (int t = 0; t < nt; ++t) {
    sealed[t] = (mesh->region[t] & (R2I2_REGION_PERIMETER | R2I2_REGION_SEAL)) != 0;
    for (int h = 0; h < c->layout.nheaters; ++h) {
      int want = argc <= 2;
      for (int a = 2; a < argc; ++a)
        want |= strcmp(argv[a], c->layout.heaters[h].name) == 0;
      if (want && (mesh->heater_top[t] == h || mesh->heater_bottom[t] == h))
        sealed[t] = 1;
    }
  }
  const double bow = c->solver.membrane.imperfection;
  twist_run r0 = inflate(c, nn, mesh->xy, nt, mesh->tri, sealed, NULL, bow);
  twist_run r1 = inflate(c, nn, xy2, nt, tri2, sealed, NULL, bow);
  printf("%s: %d triangles\n  mesh M:          twist %+.12f deg, included %.9f deg, %ld steps, converged %d\n"
         "  mirror image:    twist %+.12f deg, included %.9f deg, %ld steps, converged %d\n",
         dir, nt, r0.twist, r0.included, r0.steps, r0.converged, r1.twist, r1.included, r1.steps, r1.converged);
  if (steps == 0) {
    CHECK(r0.converged && r1.converged);
    CHECK(fabs(r0.twist) > 1.0);
  } else {
    CHECK(isfinite(r0.twist) && r0.twist != 0);
  }
  CHECK_REL(r1.twist, -r0.twist, 1e-6);
  CHECK_REL(r1.included, r0.included, 1e-6);
  CHECK(labs(r1.steps - r0.steps) <= r0.steps / 100);

  /* The heater fabric bonded on one face is what breaks the up/down symmetry (docs/membrane.md,
   * "Heater laminate"). Without a bow: (a) seals alone keep the symmetry, no twist; (b) the
   * heaters bonded on the top sheet twist the pouch; (c) the same heaters on the bottom sheet
   * are the mirror image through the sheet's plane: the opposite twist; (d) those bottom
   * heaters on the plan-mirror mesh M' are (b) turned half a turn about the long axis, a
   * rotation: the same twist. (d) is why a layout whose bottom heater is the plan mirror of
   * the top one cannot twist two ways by the heaters alone. Tolerances as above (1e-6: the
   * runs differ by rounding only) for (c) and (d); (a) is bounded by 1 % of (b): measured
   * 0.00 deg against about 17 deg. */
  unsigned char *cov = malloc((size_t)nt), *cov2 = malloc((size_t)nt);
  for (int t = 0; t < nt; ++t) {
    cov[t] = (unsigned char)((mesh->heater_top[t] >= 0 ? 1 : 0) | (mesh->heater_bottom[t] >= 0 ? 2 : 0));
    cov2[t] = (unsigned char)(((cov[t] & 1) << 1) | ((cov[t] & 2) >> 1));
  }
  twist_run ra = inflate(c, nn, mesh->xy, nt, mesh->tri, sealed, NULL, 0.0);
  twist_run rb = inflate(c, nn, mesh->xy, nt, mesh->tri, sealed, cov, 0.0);
  twist_run rc = inflate(c, nn, mesh->xy, nt, mesh->tri, sealed, cov2, 0.0);
  twist_run rd = inflate(c, nn, xy2, nt, tri2, sealed, cov2, 0.0);
  printf("  no bow: seals alone    twist %+.12f deg, included %.9f deg, %ld steps\n"
         "          heaters top    twist %+.12f deg, included %.9f deg, %ld steps\n"
         "          heaters bottom twist %+.12f deg, included %.9f deg, %ld steps\n"
         "          bottom on M'   twist %+.12f deg, included %.9f deg, %ld steps\n",
         ra.twist, ra.included, ra.steps, rb.twist, rb.included, rb.steps, rc.twist, rc.included, rc.steps, rd.twist,
         rd.included, rd.steps);
  if (steps == 0) {
    CHECK(ra.converged && rb.converged && rc.converged && rd.converged);
    CHECK(fabs(rb.twist) > 5.0);
    CHECK(fabs(ra.twist) < 0.01 * fabs(rb.twist));
  }
  CHECK_REL(rc.twist, -rb.twist, 1e-6);
  CHECK_REL(rd.twist, rb.twist, 1e-6);
  CHECK_REL(rc.included, rb.included, 1e-6);
  CHECK_REL(rd.included, rb.included, 1e-6);
  free(cov);
  free(cov2);
  free(sealed);
  free(xy2);
  free(tri2);
  r2i2_mesh_destroy(&mesh);
  r2i2_case_destroy(&c);
  return check_result("test_membrane_twist_mirror");
}
