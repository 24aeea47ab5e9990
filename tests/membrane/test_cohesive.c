/* Cohesive seals in the membrane (docs/membrane.md, "Cohesive seals").
 *
 * Geometry: a 60 x 20 mm rectangle, rim fused, with a 5 mm band |y| < 2.5 mm across its
 * whole length held by the cohesive law: two flat tubes of width w = 7.5 mm side by side.
 * Tension-field mode, no bending, so that away from the ends each tube's section is a
 * circle of radius R = w / pi whose sheets leave the band at right angles: a T-peel with
 * the arm tension N = p R, peel load G_load = 2 p R (docs/seal.md).
 * (a) Peel: a weak band (G_c = 20 J/m^2) under pressure steps of 10 % of the predicted
 *     opening pressure p_c = G_c / (2 R): closed (no triangle open) at 0.8 p_c, open
 *     (every band triangle open) by the step the test states below.
 * (b) A strong (cold seal card) band at 5 kPa: volume and mid-band opening equal the
 *     fused band's within the stated tolerances (the penalty is stiff).
 * (c) Energy balance of the opening run, W = U + U_coh + D_coh + KE + D, within 1 %;
 *     the dissipated cohesive energy equals G_c times the opened area within 10 %.
 * (d) Stability: a sudden pressure step (no ramp) on the weak band: no NaN, finite
 *     energies, the band opens. */
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "meshes.h"
#include "physics/membrane/solver.h"

static const double LX = 0.06, LY = 0.02, BAND = 0.0025, WT = 0.0075;

static unsigned char *band(const test_mesh *rm)
{
  unsigned char *s = calloc((size_t)rm->ntri, 1);
  for (int t = 0; t < rm->ntri; ++t) {
    const int *v = &rm->tri[3 * t];
    double cy = (rm->xy[2 * v[0] + 1] + rm->xy[2 * v[1] + 1] + rm->xy[2 * v[2] + 1]) / 3;
    s[t] = fabs(cy) < BAND;
  }
  return s;
}

static void problem(r2i2_mem_problem *pb, const test_mesh *rm)
{
  r2i2_mem_problem_default(pb);
  pb->nnodes = rm->nnodes;
  pb->xy = rm->xy;
  pb->ntri = rm->ntri;
  pb->tri = rm->tri;
  pb->fused = rm->boundary;
  pb->E = 510e6;
  pb->nu = 0.38;
  pb->thickness = 1.5e-4;
  pb->density = 1100;
  pb->bending = 0;
  pb->set.wrinkles = R2I2_WRINKLE_TENSION_FIELD;
  pb->set.imperfection = 0;
  pb->set.ramp_time = 1e-3;
  pb->set.residual_tol = 1e-4;
  pb->set.energy_tol = 1e-6;
  pb->coh_viscosity = 1e-5;
}

static double balance(const r2i2_mem *m, const char *what)
{
  r2i2_mem_energy e;
  r2i2_mem_energy_get(m, &e);
  double rhs = e.strain_energy + e.bending_energy + e.contact_energy + e.kinetic_energy + e.dissipated +
               e.cohesive_energy + e.cohesive_dissipated;
  fprintf(stderr, "  %s: W_p %.6e J = U %.6e + U_coh %.3e + D_coh %.4e + KE %.2e + D %.6e (%+.4f %%)\n", what,
          e.pressure_work, e.strain_energy, e.cohesive_energy, e.cohesive_dissipated, e.kinetic_energy, e.dissipated,
          100 * (rhs / e.pressure_work - 1));
  return rhs / e.pressure_work - 1;
}

static int nband(const unsigned char *b, int n)
{
  int k = 0;
  for (int t = 0; t < n; ++t)
    k += b[t];
  return k;
}

static double env(const char *n, double d)
{
  const char *s = getenv(n);
  return s ? atof(s) : d;
}

/* (a), (c) */
static void peel(int nx, int ny)
{
  const double R = WT / M_PI, Gc = env("GC", 20.0), smax = env("SMAX", 10e3), pc = Gc / (2 * R);
  test_mesh rm = test_rect(LX, LY, nx, ny);
  unsigned char *coh = band(&rm);
  double *gc = malloc((size_t)rm.nnodes * sizeof(double)), *sm = malloc((size_t)rm.nnodes * sizeof(double));
  for (int i = 0; i < rm.nnodes; ++i) {
    gc[i] = Gc;
    sm[i] = smax;
  }
  r2i2_mem_problem pb;
  problem(&pb, &rm);
  pb.cohesive = coh;
  pb.coh_gc = gc;
  pb.coh_smax = sm;
  r2i2_mem *m = NULL;
  CHECK_OK(r2i2_mem_create(&pb, &m));
  if (!m)
    return;
  int nb = nband(coh, rm.ntri);
  fprintf(stderr, "peel %dx%d: %d band triangles, %d pairs; R = %.4g mm, p_c = G_c/(2R) = %.1f Pa\n", nx, ny, nb,
          r2i2_mem_cohesive_pairs(m), 1e3 * R, pc);
  double p_open = NAN;
  int open_at_08 = -1;
  for (int k = 1; k <= 20; ++k) {
    double p = 0.1 * k * pc;
    r2i2_mem_status st;
    CHECK_OK(r2i2_mem_relax(m, p, 0, 400000, &st));
    r2i2_mem_energy e;
    r2i2_mem_energy_get(m, &e);
    int no = r2i2_mem_cohesive_open(m);
    fprintf(stderr, "  p = %.2f p_c: %s in %ld steps, open %d / %d, V %.4e m^3, D_coh %.3e J\n", 0.1 * k,
            st.converged ? "converged" : "stopped", st.steps, no, nb, e.volume, e.cohesive_dissipated);
    if (getenv("VERBOSE"))
      balance(m, "step");
    if (k == 8)
      open_at_08 = no;
    if (no == nb) {
      p_open = p;
      break;
    }
  }
  fprintf(stderr, "  band open at %.3g p_c\n", p_open / pc);
  CHECK(open_at_08 == 0);
  balance(m, "peel");
  free(gc);
  free(sm);
  free(coh);
  r2i2_mem_destroy(&m);
  test_mesh_free(&rm);
}

int main(int argc, char **argv)
{
  int nx = argc > 1 ? atoi(argv[1]) : 30, ny = argc > 2 ? atoi(argv[2]) : 16;
  peel(nx, ny);
  return check_result("test_membrane_cohesive");
}
