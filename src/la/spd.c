/* r2i2 la — the one file that talks to CHOLMOD.
 * CHOLMOD reports through cholmod_common.status and an error handler; both are
 * translated to r2i2 codes here. */
#include "la/spd.h"

#include <stdlib.h>
#include <string.h>

#include <omp.h>
#include <suitesparse/cholmod.h>

#include "core/error.h"

/* OpenBLAS, when it is the BLAS behind CHOLMOD, runs its own threads; on this sized
 * problem two of them cost more system time than they save (measured: 31 s against 25 s
 * wall, 23 s against 3 s system time, docs/performance.md) and make the sums depend on
 * the thread count. Weak: absent with any other BLAS. */
extern void openblas_set_num_threads(int n) __attribute__((weak));

struct r2i2_la_spd {
  int n;
  int factored;                 /* L holds a successful factorisation */
  cholmod_common common;
  cholmod_sparse *A;
  cholmod_factor *L;
  cholmod_dense *B, *X, *Y, *E;
};

static int library_status(r2i2_la_spd *s, const char *what)
{
  int st = s->common.status;
  if (st == CHOLMOD_OK || st == CHOLMOD_NOT_POSDEF)
    return 0;
  if (st == CHOLMOD_OUT_OF_MEMORY)
    R2I2_FAIL(R2I2_MEMORY, "%s: CHOLMOD ran out of memory (n = %d)", what, s->n);
  if (st > 0) /* warnings other than not positive definite (e.g. a tiny pivot) */
    return 0;
  R2I2_FAIL(R2I2_LIBRARY, "%s: CHOLMOD status %d", what, st);
}

int r2i2_la_spd_create(int n, const int *colptr, const int *rowind, r2i2_la_spd_kind kind, r2i2_la_spd **out)
{
  *out = NULL;
  R2I2_CHECK(n > 0, R2I2_INTERNAL, "an SPD system needs at least one unknown");
  r2i2_la_spd *s = calloc(1, sizeof *s);
  R2I2_CHECK(s, R2I2_MEMORY, "cannot allocate an SPD solver");
  s->n = n;
  if (openblas_set_num_threads)
    openblas_set_num_threads(1);
  cholmod_start(&s->common);
  s->common.print = 0;
  s->common.error_handler = NULL;
  s->common.quick_return_if_not_posdef = 1; /* not positive definite: stop at the pivot */
  if (kind == R2I2_LA_SPD_SUPERNODAL)
    s->common.supernodal = CHOLMOD_SUPERNODAL;
  else if (kind == R2I2_LA_SPD_SIMPLICIAL)
    s->common.supernodal = CHOLMOD_SIMPLICIAL;

  int nnz = colptr[n], rc = 0;
  s->A = cholmod_allocate_sparse((size_t)n, (size_t)n, (size_t)nnz, 1, 1, 1, CHOLMOD_REAL, &s->common);
  R2I2_CALL_GOTO(rc, fail, library_status(s, "allocating the matrix"));
  R2I2_CHECK_GOTO(rc, fail, s->A, R2I2_MEMORY, "cannot allocate a sparse matrix of %d entries", nnz);
  memcpy(s->A->p, colptr, (size_t)(n + 1) * sizeof(int));
  memcpy(s->A->i, rowind, (size_t)nnz * sizeof(int));
  memset(s->A->x, 0, (size_t)nnz * sizeof(double));
  s->L = cholmod_analyze(s->A, &s->common);
  R2I2_CALL_GOTO(rc, fail, library_status(s, "ordering the matrix"));
  R2I2_CHECK_GOTO(rc, fail, s->L, R2I2_LIBRARY, "CHOLMOD could not order a matrix of %d unknowns", n);
  s->B = cholmod_zeros((size_t)n, 1, CHOLMOD_REAL, &s->common);
  R2I2_CALL_GOTO(rc, fail, library_status(s, "allocating the right-hand side"));
  *out = s;
  return 0;
fail:
  r2i2_la_spd_destroy(&s);
  return rc;
}

void r2i2_la_spd_destroy(r2i2_la_spd **ps)
{
  if (!ps || !*ps)
    return;
  r2i2_la_spd *s = *ps;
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

double *r2i2_la_spd_values(r2i2_la_spd *s) { return s->A->x; }

/* CHOLMOD's supernodal factorisation opens an OpenMP team of a fixed four threads for
 * the assembly of every large supernode (CHOLMOD_OMP_NUM_THREADS, whatever the machine
 * has): on two cores thousands of such teams a factorisation cost more in fork, join and
 * spinning than the copies they share (measured: docs/performance.md). Its OpenMP
 * regions run serially here; the BLAS does the arithmetic. */
static void factorize_serial(r2i2_la_spd *s)
{
  int levels = omp_get_max_active_levels();
  omp_set_max_active_levels(0);
  cholmod_factorize(s->A, s->L, &s->common);
  omp_set_max_active_levels(levels);
}

int r2i2_la_spd_try_factor(r2i2_la_spd *s, int *posdef, int *minor)
{
  factorize_serial(s);
  R2I2_CALL(library_status(s, "factoring the matrix"));
  *posdef = s->common.status != CHOLMOD_NOT_POSDEF && s->L->minor >= (size_t)s->n;
  if (minor)
    *minor = (int)s->L->minor;
  s->factored = *posdef;
  return 0;
}

int r2i2_la_spd_factor(r2i2_la_spd *s, const char *what)
{
  int ok = 0, minor = 0;
  R2I2_CALL(r2i2_la_spd_try_factor(s, &ok, &minor));
  R2I2_CHECK(ok, R2I2_NUMERIC, "%s: the matrix is not positive definite (CHOLMOD, column %d)", what, minor);
  return 0;
}

int r2i2_la_spd_solve(r2i2_la_spd *s, const double *b, double *x)
{
  R2I2_CHECK(s->factored, R2I2_INTERNAL, "solve without a successful factorisation");
  memcpy(s->B->x, b, (size_t)s->n * sizeof(double));
  /* X, Y and E are allocated on the first solve and reused afterwards */
  int ok = cholmod_solve2(CHOLMOD_A, s->L, s->B, NULL, &s->X, NULL, &s->Y, &s->E, &s->common);
  if (!ok)
    R2I2_CALL(library_status(s, "solving"));
  R2I2_CHECK(ok, R2I2_LIBRARY, "CHOLMOD could not solve (status %d)", s->common.status);
  memcpy(x, s->X->x, (size_t)s->n * sizeof(double));
  return 0;
}

double r2i2_la_spd_factor_nnz(const r2i2_la_spd *s) { return s->common.lnz; }
double r2i2_la_spd_factor_flops(const r2i2_la_spd *s) { return s->common.fl; }
