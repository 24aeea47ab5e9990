/* r2i2 electrothermal — the one file that talks to CHOLMOD. CHOLMOD reports through
 * cholmod_common.status and an error handler; both are translated to r2i2 codes here. */
#include "physics/electrothermal/spd.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <suitesparse/cholmod.h>

#include "core/error.h"

struct r2i2_spd {
  int n;
  cholmod_common common;
  cholmod_sparse *A;
  cholmod_factor *L;
  cholmod_dense *B, *X, *Y, *E;
};

static int cholmod_status(r2i2_spd *s, const char *what)
{
  int st = s->common.status;
  if (st == CHOLMOD_OK)
    return 0;
  if (st == CHOLMOD_NOT_POSDEF)
    R2I2_FAIL(R2I2_NUMERIC, "%s: the matrix is not positive definite (CHOLMOD, column %d)", what,
              s->L ? (int)s->L->minor : -1);
  if (st == CHOLMOD_OUT_OF_MEMORY)
    R2I2_FAIL(R2I2_MEMORY, "%s: CHOLMOD ran out of memory (n = %d)", what, s->n);
  R2I2_FAIL(R2I2_LIBRARY, "%s: CHOLMOD status %d", what, st);
}

int r2i2_spd_create(int n, const int *colptr, const int *rowind, r2i2_spd **out)
{
  *out = NULL;
  R2I2_CHECK(n > 0, R2I2_INTERNAL, "an SPD system needs at least one unknown");
  r2i2_spd *s = calloc(1, sizeof *s);
  R2I2_CHECK(s, R2I2_MEMORY, "cannot allocate an SPD solver");
  s->n = n;
  cholmod_start(&s->common);
  s->common.print = 0;
  s->common.error_handler = NULL;
  /* simplicial LL^T: the heater and laminate matrices of a 2D mesh factor as fast without
   * the supernodal BLAS calls, and threaded OpenBLAS spins on both cores for these sizes
   * (P2 heat strip with R(T), a current solve per residual: 1.15 s CPU for 0.75 s wall) */
  s->common.supernodal = CHOLMOD_SIMPLICIAL;
  int nnz = colptr[n], rc = 0;
  s->A = cholmod_allocate_sparse((size_t)n, (size_t)n, (size_t)nnz, 1, 1, 1, CHOLMOD_REAL, &s->common);
  R2I2_CALL_GOTO(rc, fail, cholmod_status(s, "allocating the matrix"));
  memcpy(s->A->p, colptr, (size_t)(n + 1) * sizeof(int));
  memcpy(s->A->i, rowind, (size_t)nnz * sizeof(int));
  memset(s->A->x, 0, (size_t)nnz * sizeof(double));
  s->L = cholmod_analyze(s->A, &s->common);
  R2I2_CALL_GOTO(rc, fail, cholmod_status(s, "ordering the matrix"));
  s->B = cholmod_zeros((size_t)n, 1, CHOLMOD_REAL, &s->common);
  R2I2_CALL_GOTO(rc, fail, cholmod_status(s, "allocating the right-hand side"));
  *out = s;
  return 0;
fail:
  r2i2_spd_destroy(&s);
  return rc;
}

void r2i2_spd_destroy(r2i2_spd **ps)
{
  if (!ps || !*ps)
    return;
  r2i2_spd *s = *ps;
  cholmod_free_sparse(&s->A, &s->common);
  cholmod_free_factor(&s->L, &s->common);
  cholmod_free_dense(&s->B, &s->common);
  cholmod_free_dense(&s->X, &s->common);
  cholmod_free_dense(&s->Y, &s->common);
  cholmod_free_dense(&s->E, &s->common);
  cholmod_finish(&s->common);
  free(s);
  *ps = NULL;
}

double *r2i2_spd_values(r2i2_spd *s) { return s->A->x; }

int r2i2_spd_factor(r2i2_spd *s, const char *what)
{
  cholmod_factorize(s->A, s->L, &s->common);
  return cholmod_status(s, what);
}

int r2i2_spd_solve(r2i2_spd *s, const double *b, double *x)
{
  memcpy(s->B->x, b, (size_t)s->n * sizeof(double));
  /* X, Y and E are allocated on the first solve and reused afterwards */
  int ok = cholmod_solve2(CHOLMOD_A, s->L, s->B, NULL, &s->X, NULL, &s->Y, &s->E, &s->common);
  if (!ok)
    R2I2_CALL(cholmod_status(s, "solving"));
  memcpy(x, s->X->x, (size_t)s->n * sizeof(double));
  return 0;
}
