/* r2i2 la — a sparse symmetric positive definite solver (CHOLMOD behind it, wrapped in
 * spd.c only), for the electrothermal and the membrane physics alike: analyse once for a
 * fixed pattern, then factor and solve as often as the values change; no allocation
 * after the first solve. A matrix that is not positive definite is a status of
 * try_factor (the quasi-static membrane solver reads the inertia from it), an error of
 * factor. */
#ifndef R2I2_LA_SPD_H
#define R2I2_LA_SPD_H

typedef struct r2i2_la_spd r2i2_la_spd;

/* How the factor is computed: supernodal LL^T (BLAS-bound: fast on large shell-like
 * matrices such as the membrane's Hessian), simplicial LL^T (no BLAS calls: as fast on
 * the electrothermal matrices of a 2-D mesh), or CHOLMOD's own choice. */
typedef enum { R2I2_LA_SPD_AUTO, R2I2_LA_SPD_SUPERNODAL, R2I2_LA_SPD_SIMPLICIAL } r2i2_la_spd_kind;

/* The upper triangle (row <= column) of an n x n matrix in compressed columns:
 * colptr[n+1], rowind[colptr[n]] sorted within each column, diagonal present. */
int r2i2_la_spd_create(int n, const int *colptr, const int *rowind, r2i2_la_spd_kind kind, r2i2_la_spd **s);
void r2i2_la_spd_destroy(r2i2_la_spd **s);
/* The values array (colptr[n] entries, matching rowind) to fill before factoring. */
double *r2i2_la_spd_values(r2i2_la_spd *s);
/* Numeric factorisation of the current values. *posdef = 1 when it succeeded, 0 when
 * the matrix is not positive definite (a pivot <= 0 at column *minor); errors (memory,
 * library) are negative returns. */
int r2i2_la_spd_try_factor(r2i2_la_spd *s, int *posdef, int *minor);
/* As try_factor, with R2I2_NUMERIC naming `what` when the matrix is not positive definite. */
int r2i2_la_spd_factor(r2i2_la_spd *s, const char *what);
/* x = A^-1 b with the last successful factorisation (x and b n long, may not alias). */
int r2i2_la_spd_solve(r2i2_la_spd *s, const double *b, double *x);
/* Entries of L (after a factorisation) and the flops CHOLMOD counted for it. */
double r2i2_la_spd_factor_nnz(const r2i2_la_spd *s);
double r2i2_la_spd_factor_flops(const r2i2_la_spd *s);

#endif
