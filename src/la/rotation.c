/* r2i2 la — Wahba's problem by GSL's SVD (rotation.h). */
#include "la/rotation.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>

static double det3(const double *M)
{
  return M[0] * (M[4] * M[8] - M[5] * M[7]) - M[1] * (M[3] * M[8] - M[5] * M[6]) + M[2] * (M[3] * M[7] - M[4] * M[6]);
}

void r2i2_la_best_rotation(int n, const double *a, const double *b, const double *w, double R[9])
{
  double Bd[9] = {0}, Vd[9], Sd[3], wd[3];
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        Bd[3 * r + c] += (w ? w[i] : 1.0) * b[3 * i + r] * a[3 * i + c];
  gsl_matrix_view B = gsl_matrix_view_array(Bd, 3, 3);
  gsl_matrix_view V = gsl_matrix_view_array(Vd, 3, 3);
  gsl_vector_view S = gsl_vector_view_array(Sd, 3), wv = gsl_vector_view_array(wd, 3);
  gsl_error_handler_t *old = gsl_set_error_handler_off();
  int e = gsl_linalg_SV_decomp(&B.matrix, &V.matrix, &S.vector, &wv.vector);
  gsl_set_error_handler(old);
  for (int k = 0; k < 9; ++k)
    R[k] = k % 4 == 0;
  if (e)
    return;
  const double *U = Bd; /* B was replaced by U */
  double D[3] = {1, 1, det3(U) * det3(Vd) < 0 ? -1 : 1};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      double s = 0;
      for (int k = 0; k < 3; ++k)
        s += U[3 * r + k] * D[k] * Vd[3 * c + k];
      R[3 * r + c] = s;
    }
}
