/* r2i2 electrothermal — a sparse symmetric positive definite solver (CHOLMOD behind
 * it, wrapped in cholmod.c only). Analyse once for a fixed pattern, then factor and
 * solve as often as the values change; no allocation after create. */
#ifndef R2I2_ELECTROTHERMAL_SPD_H
#define R2I2_ELECTROTHERMAL_SPD_H

typedef struct r2i2_spd r2i2_spd;

/* The upper triangle (row <= column) of an n x n matrix in compressed columns:
 * colptr[n+1], rowind[colptr[n]] sorted within each column, diagonal present. */
int r2i2_spd_create(int n, const int *colptr, const int *rowind, r2i2_spd **s);
void r2i2_spd_destroy(r2i2_spd **s);
/* The values array (colptr[n] entries, matching rowind) to fill before factor. */
double *r2i2_spd_values(r2i2_spd *s);
/* Numeric factorisation of the current values; R2I2_NUMERIC if not positive definite. */
int r2i2_spd_factor(r2i2_spd *s, const char *what);
/* x = A^-1 b (x and b n long, may not alias). */
int r2i2_spd_solve(r2i2_spd *s, const double *b, double *x);

#endif
