/* The heater laminate (docs/membrane.md, "Heater laminate"): a heater fabric bonded on one
 * face of a sheet adds its E h to the membrane stiffness and its own layer to the bending
 * stiffness about the stack's neutral axis.
 *
 * 1. r2i2_mem_laminate_bending against closed forms: without a heater E (n h)^3/12(1-nu^2);
 *    a heater of the sheet's own modulus makes a homogeneous plate of thickness h + h_l;
 *    for two layers E1 t1, E2 t2 the bimetal result (Timoshenko 1925)
 *      D = (E1^2 t1^4 + E2^2 t2^4 + 2 E1 E2 t1 t2 (2 t1^2 + 3 t1 t2 + 2 t2^2))
 *          / (12 (E1 t1 + E2 t2)(1 - nu^2)),
 *    an independent formula (no neutral-axis sum); the same from either face. Tolerance
 *    1e-12 relative: the same quantity by two orders of rounding.
 * 2. Hencky's clamped disc (test_hencky.c's problem, q = p a/(E h) = 0.003) with a heater
 *    bonded over the whole disc: the membrane is then a sheet of E h + E_l h_l, so
 *    w0 = 0.6320 a (p a / (E h + E_l h_l))^(1/3), within the same 2 % as the bare disc; and
 *    the ratio to the bare disc's w0 on the same mesh, where most of the discretisation
 *    error cancels, within 0.5 % (measured 0.19 % and 0.04 %). */
#include <math.h>

#include "check.h"
#include "meshes.h"
#include "sheet_problem.h"
#include "physics/membrane/solver.h"

static double disc_w0(const test_mesh *dm, double p, const unsigned char *cover, const r2i2_mem_problem *base)
{
  r2i2_mem_problem pb = *base;
  test_clamped_disc_problem(&pb, dm);
  pb.cover = cover;
  r2i2_mem *m = NULL;
  CHECK_OK(r2i2_mem_create(&pb, &m));
  if (!m)
    return NAN;
  r2i2_mem_status st;
  CHECK_OK(r2i2_mem_relax(m, p, 0, 400000, &st));
  CHECK(st.converged);
  double *xyz = malloc((size_t)dm->nnodes * 3 * sizeof(double));
  r2i2_mem_positions(m, 0, xyz);
  double w0 = xyz[2];
  fprintf(stderr, "laminate: disc %s heater: %ld steps, residual %.2e, w0 = %.6g m\n", cover ? "with" : "without",
          st.steps, st.residual, w0);
  free(xyz);
  r2i2_mem_destroy(&m);
  return w0;
}

int main(void)
{
  r2i2_mem_problem pb;
  r2i2_mem_problem_default(&pb);
  pb.E = 510e6;
  pb.nu = 0.38;
  pb.thickness = 1.5e-4;
  pb.density = 1100;
  pb.lam_E = 500e6; /* the copper-taffeta card */
  pb.lam_h = 0.8e-4;
  pb.lam_areal_mass = 0.08;
  const double E = pb.E, h = pb.thickness, El = pb.lam_E, hl = pb.lam_h, c = 1.0 - pb.nu * pb.nu;

  /* 1. closed forms */
  CHECK_REL(r2i2_mem_laminate_bending(&pb, 1, 0, 0), E * h * h * h / (12 * c), 1e-12);
  CHECK_REL(r2i2_mem_laminate_bending(&pb, 2, 0, 0), E * 8 * h * h * h / (12 * c), 1e-12);
  double bimetal = (E * E * pow(h, 4) + El * El * pow(hl, 4) + 2 * E * El * h * hl * (2 * h * h + 3 * h * hl + 2 * hl * hl)) /
                   (12 * (E * h + El * hl) * c);
  CHECK_REL(r2i2_mem_laminate_bending(&pb, 1, 1, 0), bimetal, 1e-12);
  CHECK_REL(r2i2_mem_laminate_bending(&pb, 1, 0, 1), bimetal, 1e-12);
  double H = 2 * h; /* the seal laminate (two sheets as one layer) with one heater */
  double seal1 = (E * E * pow(H, 4) + El * El * pow(hl, 4) + 2 * E * El * H * hl * (2 * H * H + 3 * H * hl + 2 * hl * hl)) /
                 (12 * (E * H + El * hl) * c);
  CHECK_REL(r2i2_mem_laminate_bending(&pb, 2, 1, 0), seal1, 1e-12);
  r2i2_mem_problem same = pb;
  same.lam_E = E;
  double T = h + hl, T2 = 2 * h + 2 * hl;
  CHECK_REL(r2i2_mem_laminate_bending(&same, 1, 1, 0), E * T * T * T / (12 * c), 1e-12);
  CHECK_REL(r2i2_mem_laminate_bending(&same, 2, 1, 1), E * T2 * T2 * T2 / (12 * c), 1e-12);
  fprintf(stderr, "laminate: D sheet %.6g, sheet + heater %.6g, seal + heater %.6g N m\n",
          r2i2_mem_laminate_bending(&pb, 1, 0, 0), bimetal, seal1);

  /* 2. Hencky's disc with and without the heater */
  const double a = 0.05, q = 0.003, p = q * E * h / a;
  test_mesh dm = test_disc(a, 16);
  unsigned char *cover = malloc((size_t)dm.ntri);
  for (int t = 0; t < dm.ntri; ++t)
    cover[t] = 1;
  double w_bare = disc_w0(&dm, p, NULL, &pb), w_lam = disc_w0(&dm, p, cover, &pb);
  double want = 0.6320 * a * cbrt(p * a / (E * h + El * hl)), ratio = cbrt(E * h / (E * h + El * hl));
  fprintf(stderr, "laminate: w0 with heater %.6g m, theory %.6g m (%.3g %%); ratio to bare %.6f, theory %.6f (%.3g %%)\n",
          w_lam, want, 100 * (w_lam - want) / want, w_lam / w_bare, ratio, 100 * (w_lam / w_bare - ratio) / ratio);
  CHECK_REL(w_lam, want, 0.02);
  CHECK_REL(w_lam / w_bare, ratio, 0.005);
  free(cover);
  test_mesh_free(&dm);
  return check_result("test_membrane_laminate");
}
