/* r2i2 la — the rotation that best aligns one point or vector set with another
 * (Wahba's problem, solved by the SVD as Kabsch does). */
#ifndef R2I2_LA_ROTATION_H
#define R2I2_LA_ROTATION_H

/* Rotation R (row-major) maximising sum_i w_i b_i . R a_i over proper rotations (w = NULL:
 * all 1): B = sum w_i b_i a_i^T = U S V^T, R = U diag(1, 1, det U det V) V^T (a proper
 * rotation even for a reflection-like B). The identity when the SVD fails. */
void r2i2_la_best_rotation(int n, const double *a, const double *b, const double *w, double R[9]);

#endif
