/* Hard case "a very fine mesh": the 40 x 20 mm pillow of test_membrane_stability at
 * four times its resolution in each direction (h = 0.42 mm, 2 x 9216 elements).
 *
 * What makes a fine mesh hard for an explicit solver is the stable step: the membrane
 * bound falls as h, the hinge (bending) bound as h^2, so a 4x finer mesh needs a step
 * about 16x smaller where bending governs. The test checks that
 *  - the solver's stable step does fall with the mesh as the bounds say (ratio to the
 *    coarse mesh between the membrane's 1/4 and the bending's 1/16),
 *  - with mass scaling to the coarse mesh's own step the fine mesh relaxes to rest with
 *    no NaN and the energy balance W = U + U_b + KE + D within 1 %, and
 *  - its volume continues the refinement sequence 24 x 12 -> 48 x 24 -> 96 x 48: the
 *    change from the middle to the fine mesh is smaller than the change from the coarse
 *    to the middle one (a converging sequence; linear triangles converge as h^2 in
 *    displacement, so the ratio is about 4 in the asymptotic range: at least 2 is asked
 *    for, which the residual tolerance 1e-4 of every run cannot blur), and the fine
 *    volume is within 3 % of the coarse one (the coarse mesh is within about 1 % of a
 *    free tube's section in the tube test; more means the fine run found another state). */
#include "check.h"
#include "sheet_problem.h"
#include "physics/membrane/solver.h"

static r2i2_mem *run(const test_mesh *mesh, double mass_scaling, double p, r2i2_mem_status *st, double *dt_stable)
{
  r2i2_mem_problem pb;
  test_sheet_problem(&pb, mesh);
  pb.set.residual_tol = 1e-4;
  pb.set.energy_tol = 1e-6;
  pb.set.ramp_time = 2e-3;
  pb.set.mass_scaling = mass_scaling;
  r2i2_mem *m = NULL;
  CHECK_OK(r2i2_mem_create(&pb, &m));
  if (!m)
    return NULL;
  *dt_stable = r2i2_mem_stable_step(m);
  if (p != 0)
    CHECK_OK(r2i2_mem_relax(m, p, 0, 400000, st));
  return m;
}

int main(void)
{
  const double p = 5e3;
  test_mesh coarse = test_rect(0.04, 0.02, 24, 12), mid = test_rect(0.04, 0.02, 48, 24),
            fine = test_rect(0.04, 0.02, 96, 48);
  r2i2_mem_status sc = {0}, sm = {0}, sf = {0};
  double dtc = 0, dtm = 0, dtf = 0, dtf_raw = 0;
  r2i2_mem *mc = run(&coarse, 0, p, &sc, &dtc);
  r2i2_mem *mm = run(&mid, dtc, p, &sm, &dtm);
  r2i2_mem *probe = run(&fine, 0, 0, &sf, &dtf_raw); /* the fine mesh's own step, not run */
  r2i2_mem_destroy(&probe);
  r2i2_mem *mf = run(&fine, dtc, p, &sf, &dtf);
  if (!mc || !mm || !mf)
    return check_result("test_membrane_fine_mesh");
  double ratio = dtf_raw / dtc;
  fprintf(stderr, "stable step: coarse %.3g s, fine %.3g s (ratio %.4f; membrane bound 0.25, bending 0.0625)\n", dtc,
          dtf_raw, ratio);
  CHECK(ratio <= 0.25 * 1.05 && ratio >= 0.0625 * 0.95);
  r2i2_mem_energy ec, em, ef;
  r2i2_mem_energy_get(mc, &ec);
  r2i2_mem_energy_get(mm, &em);
  r2i2_mem_energy_get(mf, &ef);
  double rhs = ef.strain_energy + ef.bending_energy + ef.kinetic_energy + ef.dissipated;
  fprintf(stderr,
          "fine mesh (%d elements, mass scaled to %.3g s, +%.3g x mass): %ld steps, converged %d, residual %.2e, "
          "volume %.6g m^3 (coarse %.6g m^3, %+.3f %%), energy error %.3g %%\n",
          r2i2_mem_triangles(mf), r2i2_mem_step(mf), r2i2_mem_added_mass(mf), sf.steps, sf.converged, sf.residual,
          ef.volume, ec.volume, 100 * (ef.volume / ec.volume - 1), 100 * (rhs - ef.pressure_work) / ef.pressure_work);
  double d1 = em.volume - ec.volume, d2 = ef.volume - em.volume;
  fprintf(stderr, "volumes 24/48/96: %.6g %.6g %.6g m^3, changes %.4g %.4g (ratio %.2f)\n", ec.volume, em.volume,
          ef.volume, d1, d2, d1 / d2);
  CHECK(sc.converged);
  CHECK(sm.converged);
  CHECK(sf.converged);
  CHECK(fabs(d2) * 2 <= fabs(d1));
  CHECK(isfinite(ef.volume) && ef.volume > 0);
  CHECK_REL(rhs, ef.pressure_work, 0.01);
  CHECK_REL(ef.volume, ec.volume, 0.03);
  r2i2_mem_destroy(&mc);
  r2i2_mem_destroy(&mm);
  r2i2_mem_destroy(&mf);
  test_mesh_free(&mid);
  test_mesh_free(&coarse);
  test_mesh_free(&fine);
  return check_result("test_membrane_fine_mesh");
}
