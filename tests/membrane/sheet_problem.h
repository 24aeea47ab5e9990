/* r2i2 membrane tests — a solver problem on a test mesh with the sheet card's values
 * (nylon-200d-tpu: E 510 MPa, nu 0.38, h 0.15 mm, rho 1100 kg/m^3), the outer boundary
 * fused (a pillow sealed all round); the caller sets the load path and tolerances. */
#ifndef R2I2_TESTS_MEMBRANE_SHEET_PROBLEM_H
#define R2I2_TESTS_MEMBRANE_SHEET_PROBLEM_H

#include "meshes.h"
#include "physics/membrane/solver.h"

static inline void test_problem_mesh(r2i2_mem_problem *pb, const test_mesh *m)
{
  pb->nnodes = m->nnodes;
  pb->xy = m->xy;
  pb->ntri = m->ntri;
  pb->tri = m->tri;
}

/* The sheet card's values (nylon-200d-tpu). */
static inline void test_sheet_card(r2i2_mem_problem *pb)
{
  pb->E = 510e6;
  pb->nu = 0.38;
  pb->thickness = 1.5e-4;
  pb->density = 1100;
}

static inline void test_sheet_problem(r2i2_mem_problem *pb, const test_mesh *m)
{
  r2i2_mem_problem_default(pb);
  test_problem_mesh(pb, m);
  pb->fused = m->boundary;
  test_sheet_card(pb);
}

/* The inextensible-membrane checks (balloon, tube): test_sheet_problem with bending off,
 * the tension field, no imperfection, this ramp and tolerances 1e-4 / 1e-6. */
static inline void test_inextensible_problem(r2i2_mem_problem *pb, const test_mesh *m, double ramp)
{
  test_sheet_problem(pb, m);
  pb->bending = 0;
  pb->set.wrinkles = R2I2_WRINKLE_TENSION_FIELD;
  pb->set.ramp_time = ramp;
  pb->set.imperfection = 0;
  pb->set.residual_tol = 1e-4;
  pb->set.energy_tol = 1e-6;
}

/* Hencky's problem on the disc dm (test_disc): one sheet, the rim clamped, bending off
 * (the theory is a membrane theory), no imperfection, a 2 ms ramp and tolerances 1e-5 /
 * 1e-7; the caller sets the material (and a heater cover). */
static inline void test_clamped_disc_problem(r2i2_mem_problem *pb, const test_mesh *dm)
{
  test_problem_mesh(pb, dm);
  pb->clamped = dm->boundary;
  pb->single_sheet = 1;
  pb->bending = 0;
  pb->set.ramp_time = 2e-3;
  pb->set.imperfection = 0;
  pb->set.residual_tol = 1e-5;
  pb->set.energy_tol = 1e-7;
}

/* A relaxation hook (r2i2_mem_set_hook) that takes the solver state at its at-th call, as
 * a checkpoint inside a relaxation would; the caller frees snap. */
typedef struct {
  long at, calls;
  double *snap;
  size_t n;
} test_snap;

static inline int test_snap_hook(void *ctx, r2i2_mem *m)
{
  test_snap *s = ctx;
  if (++s->calls == s->at) {
    s->n = r2i2_mem_state_size(m);
    s->snap = malloc(s->n * sizeof(double));
    r2i2_mem_state_get(m, 1, s->snap);
  }
  return 0;
}

#endif
