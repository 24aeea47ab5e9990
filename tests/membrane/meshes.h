/* r2i2 membrane tests — small planar meshes built without gmsh: a disc of rings and a
 * rectangle of right triangles with alternating diagonals. Caller frees xy and tri. */
#ifndef R2I2_TESTS_MEMBRANE_MESHES_H
#define R2I2_TESTS_MEMBRANE_MESHES_H

#include <math.h>
#include <stdlib.h>

typedef struct {
  int nnodes, ntri;
  double *xy;
  int *tri;
  unsigned char *boundary; /* nnodes: 1 on the outer boundary */
} test_mesh;

static inline void test_mesh_free(test_mesh *m)
{
  free(m->xy);
  free(m->tri);
  free(m->boundary);
}

static inline void test_add_tri(test_mesh *m, int a, int b, int c)
{
  const double *p = m->xy;
  double s = (p[2 * b] - p[2 * a]) * (p[2 * c + 1] - p[2 * a + 1]) - (p[2 * c] - p[2 * a]) * (p[2 * b + 1] - p[2 * a + 1]);
  int *t = &m->tri[3 * m->ntri++];
  t[0] = a;
  t[1] = s > 0 ? b : c;
  t[2] = s > 0 ? c : b;
}

/* Disc of radius a with nr rings; ring k has 6k nodes. */
static inline test_mesh test_disc(double a, int nr)
{
  test_mesh m = {0};
  int nn = 1 + 3 * nr * (nr + 1);
  m.xy = malloc((size_t)nn * 2 * sizeof(double));
  m.tri = malloc((size_t)6 * nr * nr * 3 * sizeof(int));
  m.boundary = calloc((size_t)nn, 1);
  m.xy[0] = m.xy[1] = 0;
  int n = 1;
  for (int k = 1; k <= nr; ++k)
    for (int j = 0; j < 6 * k; ++j) {
      double th = 2 * M_PI * j / (6.0 * k) + (k % 2 ? 0.0 : M_PI / (6.0 * k));
      m.xy[2 * n] = a * k / nr * cos(th);
      m.xy[2 * n + 1] = a * k / nr * sin(th);
      m.boundary[n] = k == nr;
      ++n;
    }
  m.nnodes = n;
  for (int k = 1; k <= nr; ++k) {
    int o0 = k == 1 ? 0 : 1 + 3 * (k - 1) * (k - 2), c0 = k == 1 ? 1 : 6 * (k - 1);
    int o1 = 1 + 3 * k * (k - 1), c1 = 6 * k;
    if (k == 1) {
      for (int j = 0; j < 6; ++j)
        test_add_tri(&m, 0, o1 + j, o1 + (j + 1) % 6);
      continue;
    }
    /* march both rings by angle */
    int i = 0, j = 0;
    double ai0 = atan2(m.xy[2 * o0 + 1], m.xy[2 * o0]), aj0 = atan2(m.xy[2 * o1 + 1], m.xy[2 * o1]);
    while (i < c0 || j < c1) {
      double ai = ai0 + 2 * M_PI * (i + 1) / c0, aj = aj0 + 2 * M_PI * (j + 1) / c1;
      int ii = o0 + i % c0, jj = o1 + j % c1;
      if (j < c1 && (i >= c0 || aj <= ai)) {
        test_add_tri(&m, ii, jj, o1 + (j + 1) % c1);
        ++j;
      } else {
        test_add_tri(&m, ii, jj, o0 + (i + 1) % c0);
        ++i;
      }
    }
  }
  return m;
}

/* Rectangle [0, lx] x [-ly/2, ly/2] with nx x ny cells, each split in two with the
 * diagonal alternating (a symmetric pattern). */
static inline test_mesh test_rect(double lx, double ly, int nx, int ny)
{
  test_mesh m = {0};
  int nn = (nx + 1) * (ny + 1);
  m.xy = malloc((size_t)nn * 2 * sizeof(double));
  m.tri = malloc((size_t)nx * ny * 6 * sizeof(int));
  m.boundary = calloc((size_t)nn, 1);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      int id = j * (nx + 1) + i;
      m.xy[2 * id] = lx * i / nx;
      m.xy[2 * id + 1] = -0.5 * ly + ly * j / ny;
      m.boundary[id] = i == 0 || j == 0 || i == nx || j == ny;
    }
  m.nnodes = nn;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      if ((i + j) % 2) {
        test_add_tri(&m, a, b, d);
        test_add_tri(&m, a, d, c);
      } else {
        test_add_tri(&m, a, b, c);
        test_add_tri(&m, b, d, c);
      }
    }
  return m;
}

#endif
