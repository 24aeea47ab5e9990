/* Sparsity patterns: sorting (i, j) pairs and dropping repeats, for the CSC pattern of
 * the current solve and the CSR pattern of the heat Jacobian. */
#include <stdlib.h>

#include "physics/electrothermal/et_private.h"

static int cmp_row_major(const void *a, const void *b)
{
  const int *p = a, *q = b;
  if (p[0] != q[0])
    return p[0] < q[0] ? -1 : 1;
  return (p[1] > q[1]) - (p[1] < q[1]);
}

static int cmp_column_major(const void *a, const void *b)
{
  const int *p = a, *q = b;
  if (p[1] != q[1])
    return p[1] < q[1] ? -1 : 1;
  return (p[0] > q[0]) - (p[0] < q[0]);
}

int et_sort_unique_pairs(int *pairs, int np, int column_major)
{
  qsort(pairs, (size_t)np, 2 * sizeof *pairs, column_major ? cmp_column_major : cmp_row_major);
  int nu = 0;
  for (int k = 0; k < np; ++k)
    if (nu == 0 || pairs[2 * k] != pairs[2 * (nu - 1)] || pairs[2 * k + 1] != pairs[2 * (nu - 1) + 1]) {
      pairs[2 * nu] = pairs[2 * k];
      pairs[2 * nu + 1] = pairs[2 * k + 1];
      ++nu;
    }
  return nu;
}
