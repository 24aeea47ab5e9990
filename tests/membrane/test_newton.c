/* The quasi-static solver (physics/membrane/newton.h) against the analytic checks and
 * the explicit solver on the same meshes:
 *   g  the assembled Hessian of the whole model against differences of its gradient,
 *      the energy against the explicit solver's energies at the same state, and the
 *      stability certificate saying no for a flat pillow under pressure (a saddle);
 *   h  Hencky's clamped disc (w0 = 0.6320 a q^(1/3), nu = 0.38): the explicit solver's
 *      answer on the same mesh within 0.5 %, the theory within 2 % (16 rings, as
 *      test_hencky), and a stable minimum;
 *   b  the Mylar balloon with bending off (tension field): rim radius, thickness and
 *      volume within 1.5 % of Paulsen's inextensible values on 16 rings (the explicit
 *      test's tolerance; its mesh error) and within 0.5 % of the explicit solver;
 *   s  the answer does not depend on the load path: one step from rest or the default
 *      continuation give the same Hencky state to 1e-6 of w0;
 *   t  the inextensible flat tube (W x 8W, tension field, bending off): section
 *      thickness and seam width within 1 % of 2W/pi (a 24-gon: 0.29 %, as test_tube)
 *      and within 0.5 % of the explicit solver;
 *   j  hard cases (the explicit solver's test_membrane_stability ones) stay finite and
 *      agree with it: 100 kPa in one load step on a 40 x 20 mm pillow with bending, a
 *      mesh of slivers (aspect 20) at 5 kPa; volumes within 0.5 % of the explicit
 *      solver's, stable minima, the work of a path of five or more load steps (the
 *      slivers' path rises by ratios of 2 at most) = the stored energy within 1 % (the
 *      work is p dV integrated over the levels: a coarser path integrates it coarser);
 *      and a path that cannot be followed (an iteration budget of 3) stops with a
 *      diagnostic naming the pressure reached, its state finite;
 *   n  nested iteration: Hencky's disc solved on 8 rings, its shape carried to 16 rings
 *      (r2i2_mem_take_shape: the coarse position exactly at the node both meshes have,
 *      the centre; the rim held) and Newton at the full pressure there: the direct path's
 *      state on 16 rings to 1e-6 of w0, in one load step and fewer Newton iterations;
 *      a shape that cannot be reached from the given state in one step is a
 *      diagnostic, not a silent stop. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "core/error.h"
#include "meshes.h"
#include "physics/membrane/newton.h"
#include "sheet_problem.h"

static const double E = 510e6, H = 1.5e-4; /* the sheet card (test_sheet_card) */

static void print_note(void *ctx, const char *msg)
{
  (void)ctx;
  fprintf(stderr, "  %s\n", msg);
}

static void disc_problem(r2i2_mem_problem *pb, const test_mesh *dm)
{
  r2i2_mem_problem_default(pb);
  test_clamped_disc_problem(pb, dm);
  test_sheet_card(pb);
}

static double centre_deflection(const r2i2_mem *m, int nnodes)
{
  double *xyz = malloc((size_t)nnodes * 3 * sizeof(double));
  r2i2_mem_positions(m, 0, xyz);
  double w0 = xyz[2];
  free(xyz);
  return w0;
}

static void gradient_check(void)
{
  const double a = 0.05, p = 2300.0;
  test_mesh dm = test_disc(a, 6);
  r2i2_mem_problem pb;
  test_sheet_problem(&pb, &dm); /* two sheets, rim fused, bending on */
  pb.set.ramp_time = 1e-3;
  r2i2_mem *m = NULL;
  r2i2_mem_newton *q = NULL;
  CHECK_OK(r2i2_mem_create(&pb, &m));
  r2i2_mem_status st;
  CHECK_OK(r2i2_mem_relax(m, p, 0, 400, &st)); /* an inflating, not yet equilibrated state */
  CHECK_OK(r2i2_mem_newton_create(m, &q));
  if (!q) {
    r2i2_mem_destroy(&m);
    test_mesh_free(&dm);
    return;
  }
  int n = 3 * (2 * dm.nnodes);
  double *g = calloc((size_t)n, sizeof(double)), pi = 0;
  CHECK_OK(r2i2_mem_newton_gradient(q, p, g, &pi));
  /* the same state's energy as the explicit solver sums it: strain + bending - p V */
  r2i2_mem_energy en;
  r2i2_mem_energy_get(m, &en);
  double pi_explicit = en.strain_energy + en.bending_energy - p * en.volume;
  fprintf(stderr, "gradient: Pi %.9e J (explicit solver's terms %.9e J)\n", pi, pi_explicit);
  CHECK_REL(pi, pi_explicit, 1e-9);
  double herr = r2i2_mem_newton_hessian_error(q, p, 1e-9);
  fprintf(stderr, "gradient: assembled Hessian against differences of the gradient: %.2e\n", herr);
  CHECK(herr < 1e-6);
  r2i2_mem_newton_destroy(&q);
  r2i2_mem_destroy(&m);
  /* the certificate can say no: the flat pillow under pressure without bending has no
   * out-of-plane stiffness, and the pressure's Hessian (no diagonal blocks) makes it
   * indefinite, so it is not a stable minimum and its lowest eigenvalue is negative */
  pb.bending = 0;
  pb.set.imperfection = 0;
  CHECK_OK(r2i2_mem_create(&pb, &m));
  CHECK_OK(r2i2_mem_newton_create(m, &q));
  if (q) {
    r2i2_mem_newton_status cs;
    CHECK_OK(r2i2_mem_newton_certify(q, p, 30, &cs));
    fprintf(stderr, "certificate of the flat pillow at %.0f Pa: stable %d, lowest eigenvalue %.3g N/m\n", p,
            cs.stable, cs.lambda_min);
    CHECK(!cs.stable);
    CHECK(cs.lambda_min < 0);
    CHECK(!cs.converged);
  }
  r2i2_mem_newton_destroy(&q);
  r2i2_mem_destroy(&m);
  free(g);
  test_mesh_free(&dm);
}

static void hencky(int path_check)
{
  const double a = 0.05, qq = 0.003, p = qq * E * H / a;
  test_mesh dm = test_disc(a, 16);
  r2i2_mem_problem pb;
  disc_problem(&pb, &dm);
  r2i2_mem *m = NULL, *mx = NULL;
  r2i2_mem_newton *q = NULL;
  CHECK_OK(r2i2_mem_create(&pb, &m));
  CHECK_OK(r2i2_mem_newton_create(m, &q));
  if (!q)
    return;
  r2i2_mem_newton_settings set;
  r2i2_mem_newton_settings_default(&set);
  r2i2_mem_newton_status st;
  CHECK_OK(r2i2_mem_newton_solve(q, p, &set, &st));
  double w0 = centre_deflection(m, dm.nnodes), want = 0.6320 * a * cbrt(qq);
  fprintf(stderr, "hencky (quasi-static): w0 %.7g m, theory %.7g m (%+.3f %%), %d load steps, %d iterations, "
                  "%d factorisations, residual %.2e, stable %d, lambda_min %.3g N/m, %.3f s\n",
          w0, want, 100 * (w0 - want) / want, st.load_steps, st.iterations, st.factorizations, st.residual, st.stable,
          st.lambda_min, st.t_total);
  CHECK(st.converged);
  CHECK(st.stable);
  CHECK(st.lambda_min > 0);
  CHECK_REL(w0, want, 0.02);
  if (path_check) { /* one load step from rest */
    r2i2_mem_newton_destroy(&q);
    r2i2_mem_destroy(&m);
    CHECK_OK(r2i2_mem_create(&pb, &m));
    CHECK_OK(r2i2_mem_newton_create(m, &q));
    set.first_fraction = 1.0;
    CHECK_OK(r2i2_mem_newton_solve(q, p, &set, &st));
    double w1 = centre_deflection(m, dm.nnodes);
    fprintf(stderr, "hencky, one load step: w0 %.9g m against %.9g m on the continuation path\n", w1, w0);
    CHECK(st.converged);
    CHECK_REL(w1, w0, 1e-6);
  } else { /* the explicit solver on the same mesh */
    CHECK_OK(r2i2_mem_create(&pb, &mx));
    r2i2_mem_status sx;
    CHECK_OK(r2i2_mem_relax(mx, p, 0, 400000, &sx));
    double wx = centre_deflection(mx, dm.nnodes);
    fprintf(stderr, "hencky (explicit): w0 %.7g m, quasi-static %+.4f %% from it\n", wx, 100 * (w0 - wx) / wx);
    CHECK(sx.converged);
    CHECK_REL(w0, wx, 0.005);
    r2i2_mem_destroy(&mx);
  }
  r2i2_mem_newton_destroy(&q);
  r2i2_mem_destroy(&m);
  test_mesh_free(&dm);
}

/* One problem solved by both methods: the quasi-static one (first load fraction first)
 * on m, the explicit one on mx. Returns 0 when both ran. */
typedef struct {
  r2i2_mem *m, *mx;
  r2i2_mem_newton *q;
  r2i2_mem_newton_status st;
  r2i2_mem_status sx;
} both_methods;

static int solve_both(const r2i2_mem_problem *pb, double p, double first, double max_growth, both_methods *b)
{
  memset(b, 0, sizeof *b);
  CHECK_OK(r2i2_mem_create(pb, &b->m));
  CHECK_OK(r2i2_mem_create(pb, &b->mx));
  if (b->m)
    CHECK_OK(r2i2_mem_newton_create(b->m, &b->q));
  if (!b->q || !b->mx)
    return -1;
  r2i2_mem_newton_settings set;
  r2i2_mem_newton_settings_default(&set);
  set.first_fraction = first;
  set.max_growth = max_growth;
  set.note = print_note;
  CHECK_OK(r2i2_mem_newton_solve(b->q, p, &set, &b->st));
  CHECK_OK(r2i2_mem_relax(b->mx, p, 0, 600000, &b->sx));
  return 0;
}

static void both_free(both_methods *b)
{
  r2i2_mem_newton_destroy(&b->q);
  r2i2_mem_destroy(&b->m);
  r2i2_mem_destroy(&b->mx);
}

static void balloon_measures(const r2i2_mem *m, const test_mesh *dm, double a, double out[3])
{
  double *top = malloc((size_t)dm->nnodes * 3 * sizeof(double)), *bot = malloc((size_t)dm->nnodes * 3 * sizeof(double));
  r2i2_mem_positions(m, 0, top);
  r2i2_mem_positions(m, 1, bot);
  double rim = 0;
  int nb = 0;
  for (int i = 0; i < dm->nnodes; ++i)
    if (dm->boundary[i]) {
      rim += hypot(top[3 * i], top[3 * i + 1]);
      ++nb;
    }
  r2i2_mem_energy en;
  r2i2_mem_energy_get(m, &en);
  out[0] = rim / nb / a;
  out[1] = (top[2] - bot[2]) / a;
  out[2] = en.volume / (a * a * a);
  free(top);
  free(bot);
}

static void balloon(void)
{
  const double a = 0.05, p = 1000;
  test_mesh dm = test_disc(a, 16);
  r2i2_mem_problem pb;
  test_inextensible_problem(&pb, &dm, 5e-3);
  both_methods bm;
  if (solve_both(&pb, p, 1.0, 8.0, &bm) < 0) /* an inextensible balloon takes its shape at any pressure */
    return;
  const r2i2_mem_newton_status st = bm.st;
  double qs[3], ex[3];
  balloon_measures(bm.m, &dm, a, qs);
  fprintf(stderr, "balloon (quasi-static): rim %.5f a (0.76276), thickness %.5f a (0.91389), volume %.5f a^3 "
                  "(1.21852); %d load steps, %d iterations, residual %.2e, stable %d, lambda_min %.3g N/m, %.3f s\n",
          qs[0], qs[1], qs[2], st.load_steps, st.iterations, st.residual, st.stable, st.lambda_min, st.t_total);
  CHECK(st.converged);
  CHECK_REL(qs[0], 0.76276, 0.015);
  CHECK_REL(qs[1], 0.91389, 0.015);
  CHECK_REL(qs[2], 1.21852, 0.015);
  balloon_measures(bm.mx, &dm, a, ex);
  fprintf(stderr, "balloon (explicit): rim %.5f a, thickness %.5f a, volume %.5f a^3\n", ex[0], ex[1], ex[2]);
  CHECK(bm.sx.converged);
  for (int k = 0; k < 3; ++k)
    CHECK_REL(qs[k], ex[k], 0.005);
  both_free(&bm);
  test_mesh_free(&dm);
}

static void tube_measures(const r2i2_mem *m, const test_mesh *rm, int nx, int ny, double out[2])
{
  double *top = malloc((size_t)rm->nnodes * 3 * sizeof(double)), *bot = malloc((size_t)rm->nnodes * 3 * sizeof(double));
  r2i2_mem_positions(m, 0, top);
  r2i2_mem_positions(m, 1, bot);
  int i = nx / 2, c = (ny / 2) * (nx + 1) + i, s0 = i, s1 = ny * (nx + 1) + i;
  out[0] = hypot(hypot(top[3 * c] - bot[3 * c], top[3 * c + 1] - bot[3 * c + 1]), top[3 * c + 2] - bot[3 * c + 2]);
  out[1] = hypot(hypot(top[3 * s1] - top[3 * s0], top[3 * s1 + 1] - top[3 * s0 + 1]), top[3 * s1 + 2] - top[3 * s0 + 2]);
  free(top);
  free(bot);
}

static void tube(void)
{
  const double W = 0.02, p = 1000;
  const int nx = 64, ny = 12;
  test_mesh rm = test_rect(8 * W, W, nx, ny);
  r2i2_mem_problem pb;
  test_inextensible_problem(&pb, &rm, 2e-3);
  both_methods bm;
  if (solve_both(&pb, p, 1.0, 8.0, &bm) < 0) /* inextensible: the shape at any pressure */
    return;
  const r2i2_mem_newton_status st = bm.st;
  double a[2], b[2], want = 2 * W / M_PI;
  tube_measures(bm.m, &rm, nx, ny, a);
  tube_measures(bm.mx, &rm, nx, ny, b);
  fprintf(stderr, "tube (quasi-static): thickness %.5f W, width %.5f W (2/pi = %.5f); explicit %.5f W, %.5f W; %d "
                  "iterations, stable %d, %.2f s\n",
          a[0] / W, a[1] / W, 2 / M_PI, b[0] / W, b[1] / W, st.iterations, st.stable, st.t_total);
  CHECK(st.converged && bm.sx.converged);
  for (int k = 0; k < 2; ++k) {
    CHECK_REL(a[k], want, 0.01);
    CHECK_REL(a[k], b[k], 0.005);
  }
  both_free(&bm);
  test_mesh_free(&rm);
}

static void pillow_case(const char *what, const test_mesh *rm, double p, double first, double max_growth)
{
  r2i2_mem_problem pb;
  test_sheet_problem(&pb, rm);
  pb.set.residual_tol = 1e-5;
  pb.set.energy_tol = 1e-7;
  pb.set.ramp_time = 2e-3;
  pb.set.mass_scaling = 5e-7;
  both_methods bm;
  if (solve_both(&pb, p, first, max_growth, &bm) < 0)
    return;
  const r2i2_mem_newton_status st = bm.st;
  r2i2_mem_energy e, ex;
  r2i2_mem_energy_get(bm.m, &e);
  r2i2_mem_energy_get(bm.mx, &ex);
  double stored = e.strain_energy + e.bending_energy + e.dissipated;
  fprintf(stderr, "%s: quasi-static V %.6e m^3 (explicit %.6e, %+.4f %%), %d load steps, %d iterations, stable %d "
                  "(lambda_min %.3g N/m), work %.6e J, stored %.6e J (%+.3f %%)\n",
          what, e.volume, ex.volume, 100 * (e.volume - ex.volume) / ex.volume, st.load_steps, st.iterations, st.stable,
          st.lambda_min, e.pressure_work, stored, 100 * (stored - e.pressure_work) / e.pressure_work);
  CHECK(st.converged && bm.sx.converged);
  CHECK(st.stable && st.lambda_min > 0);
  CHECK(isfinite(e.volume));
  CHECK_REL(e.volume, ex.volume, 0.005);
  if (st.load_steps >= 5) /* the work integrates p dV over the levels: a path of one step has no such integral */
    CHECK_REL(stored, e.pressure_work, 0.01);
  both_free(&bm);
}

static void hard_cases(void)
{
  test_mesh rm = test_rect(0.04, 0.02, 24, 12);
  pillow_case("sudden 100 kPa", &rm, 100e3, 1.0, 8.0);
  test_mesh sm = test_rect(0.04, 0.02, 24, 12); /* every other column squeezed to its neighbour */
  for (int i = 0; i < sm.nnodes; ++i) {
    int col = i % 25;
    if (col % 2 == 1 && col < 24)
      sm.xy[2 * i] -= 0.95 * (0.04 / 24);
  }
  pillow_case("slivers", &sm, 5e3, 1.0 / 64.0, 2.0); /* ratios of 2 at most: a path fine enough for its work */
  /* a budget too small to reach the pressure: a diagnostic, the last equilibrium kept */
  r2i2_mem_problem pb;
  test_sheet_problem(&pb, &rm);
  r2i2_mem *m = NULL;
  r2i2_mem_newton *q = NULL;
  CHECK_OK(r2i2_mem_create(&pb, &m));
  CHECK_OK(r2i2_mem_newton_create(m, &q));
  if (q) {
    r2i2_mem_newton_settings set;
    r2i2_mem_newton_settings_default(&set);
    set.max_total_iterations = 3;
    r2i2_mem_newton_status st;
    CHECK_FAILS(r2i2_mem_newton_solve(q, 5e3, &set, &st), R2I2_NUMERIC, "the budget");
    r2i2_mem_energy e;
    r2i2_mem_energy_get(m, &e);
    CHECK(isfinite(e.volume) && isfinite(e.strain_energy));
  }
  r2i2_mem_newton_destroy(&q);
  r2i2_mem_destroy(&m);
  test_mesh_free(&rm);
  test_mesh_free(&sm);
}

/* The 16-ring disc's equilibrium from the 8-ring one's shape (nested iteration) against
 * the direct path on 16 rings. */
static void nested(void)
{
  const double a = 0.05, qq = 0.003, p = qq * E * H / a;
  test_mesh cm = test_disc(a, 8), fm = test_disc(a, 16);
  r2i2_mem_problem pc, pf;
  disc_problem(&pc, &cm);
  disc_problem(&pf, &fm);
  r2i2_mem *mc = NULL, *mf = NULL;
  r2i2_mem_newton *qc = NULL, *qf = NULL;
  r2i2_mem_newton_settings set;
  r2i2_mem_newton_settings_default(&set);
  r2i2_mem_newton_status sc, sf, sd;
  CHECK_OK(r2i2_mem_create(&pc, &mc));
  CHECK_OK(r2i2_mem_newton_create(mc, &qc));
  CHECK_OK(r2i2_mem_create(&pf, &mf));
  CHECK_OK(r2i2_mem_newton_create(mf, &qf));
  if (!qc || !qf)
    return;
  CHECK(r2i2_mem_at_rest_flat(mf));
  CHECK_OK(r2i2_mem_newton_solve(qc, p, &set, &sc));
  CHECK(sc.converged);
  /* the coarse mesh as the locator sees it */
  r2i2_mesh cmesh = {0};
  cmesh.nnodes = cm.nnodes;
  cmesh.xy = cm.xy;
  cmesh.ntri = cm.ntri;
  cmesh.tri = cm.tri;
  CHECK_OK(r2i2_mem_take_shape(mf, mc, &cmesh));
  CHECK(!r2i2_mem_at_rest_flat(mf));
  /* where the meshes share a node the carried position is the coarse one */
  double *xc = malloc(3 * (size_t)cm.nnodes * sizeof(double)), *xf = malloc(3 * (size_t)fm.nnodes * sizeof(double));
  r2i2_mem_positions(mc, 0, xc);
  r2i2_mem_positions(mf, 0, xf);
  double shared = 0, err = 0, rim = 0;
  for (int i = 0; i < fm.nnodes; ++i) {
    if (fm.boundary[i])
      rim = fmax(rim, fabs(xf[3 * i + 2]) + fabs(hypot(xf[3 * i], xf[3 * i + 1]) - a));
    for (int j = 0; j < cm.nnodes; ++j)
      if (hypot(fm.xy[2 * i] - cm.xy[2 * j], fm.xy[2 * i + 1] - cm.xy[2 * j + 1]) < 1e-12 * a && !fm.boundary[i]) {
        shared++;
        for (int k = 0; k < 3; ++k)
          err = fmax(err, fabs(xf[3 * i + k] - xc[3 * j + k]));
      }
  }
  fprintf(stderr, "nested: %.0f shared interior nodes carried to %.2e m, the rim held to %.2e m\n", shared, err, rim);
  CHECK(shared > 0);
  CHECK(err < 1e-12 * a);
  CHECK(rim < 1e-12 * a);
  CHECK_OK(r2i2_mem_newton_solve(qf, p, &set, &sf));
  double wn = centre_deflection(mf, fm.nnodes);
  /* the direct path on 16 rings */
  r2i2_mem_newton_destroy(&qf);
  r2i2_mem_destroy(&mf);
  CHECK_OK(r2i2_mem_create(&pf, &mf));
  CHECK_OK(r2i2_mem_newton_create(mf, &qf));
  CHECK_OK(r2i2_mem_newton_solve(qf, p, &set, &sd));
  double wd = centre_deflection(mf, fm.nnodes);
  fprintf(stderr, "nested: w0 %.9g m in %d load step(s), %d Newton iterations on 16 rings (8 rings: %d); direct path "
                  "%.9g m in %d load steps, %d iterations\n",
          wn, sf.load_steps, sf.iterations, sc.iterations, wd, sd.load_steps, sd.iterations);
  CHECK(sf.converged && sf.stable);
  CHECK(sf.load_steps == 1);
  CHECK(sf.iterations < sd.iterations);
  CHECK_REL(wn, wd, 1e-6);
  /* the cut-free single step can say no: one iteration from the carried shape */
  r2i2_mem_newton_destroy(&qf);
  r2i2_mem_destroy(&mf);
  CHECK_OK(r2i2_mem_create(&pf, &mf));
  CHECK_OK(r2i2_mem_newton_create(mf, &qf));
  CHECK_OK(r2i2_mem_take_shape(mf, mc, &cmesh));
  set.max_iterations = 1;
  int rc = r2i2_mem_newton_solve(qf, p, &set, &sf);
  fprintf(stderr, "nested, one iteration allowed: rc %d (%s)\n", rc, rc ? r2i2_error_message() : "");
  CHECK(rc == R2I2_NUMERIC);
  CHECK(strstr(r2i2_error_message(), "from the given shape") != NULL);
  r2i2_error_clear();
  free(xc);
  free(xf);
  r2i2_mem_newton_destroy(&qc);
  r2i2_mem_newton_destroy(&qf);
  r2i2_mem_destroy(&mc);
  r2i2_mem_destroy(&mf);
  test_mesh_free(&cm);
  test_mesh_free(&fm);
}

int main(int argc, char **argv)
{
  const char *which = argc > 1 ? argv[1] : "ghsbtjn";
  if (strchr(which, 'g'))
    gradient_check();
  if (strchr(which, 'h'))
    hencky(0);
  if (strchr(which, 's'))
    hencky(1);
  if (strchr(which, 'b'))
    balloon();
  if (strchr(which, 't'))
    tube();
  if (strchr(which, 'j'))
    hard_cases();
  if (strchr(which, 'n'))
    nested();
  return check_result("test_membrane_newton");
}
