/* Field output writer: a 3 x 3 node mesh (8 triangles) with 2 output times of a node
 * scalar T, a planar node vector v, a cell scalar q and an integer cell tag. Values
 * follow formulas that check_xdmf_meshio.py evaluates independently:
 *   node (i, j), i, j = 0..2, number 3 j + i:
 *     x = 0.0125 i + 0.001 j,  y = 0.0075 j + 0.0005 i^2
 *   cells (i, j) of the 2 x 2 grid, a = 3 j + i: triangles (a, a+1, a+4), (a, a+4, a+3)
 *   step k: t = 0.25 + 1.5 k
 *     T = 300 + 2.385 x - 1.25 y + 10 t       v = (x t + 1, y - t)
 *     q = 1000 (mean x of the cell) + t        region = (7 c + 3 k) mod 5 for cell c
 * Also checks the error paths. Writes fields_test.h5 and fields_test.xdmf in the
 * working directory for the meshio and h5dump checks. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "io/fields.h"

enum { NN = 9, NT = 8 };

static void mesh(double *xy, int *tri)
{
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      xy[2 * (3 * j + i)] = 0.0125 * i + 0.001 * j;
      xy[2 * (3 * j + i) + 1] = 0.0075 * j + 0.0005 * i * i;
    }
  int t = 0;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      int a = 3 * j + i;
      int v[6] = {a, a + 1, a + 4, a, a + 4, a + 3};
      memcpy(&tri[3 * t], v, sizeof v);
      t += 2;
    }
}

static char *read_all(const char *path)
{
  FILE *fp = fopen(path, "rb");
  if (!fp)
    return NULL;
  fseek(fp, 0, SEEK_END);
  long n = ftell(fp);
  fseek(fp, 0, SEEK_SET);
  char *buf = malloc((size_t)n + 1);
  if (buf) {
    size_t got = fread(buf, 1, (size_t)n, fp);
    buf[got] = '\0';
  }
  fclose(fp);
  return buf;
}

static int count(const char *text, const char *needle)
{
  int n = 0;
  for (const char *p = text; (p = strstr(p, needle)); p += strlen(needle))
    ++n;
  return n;
}

int main(void)
{
  double xy[2 * NN];
  int tri[3 * NT];
  mesh(xy, tri);
  r2i2_fields *f = NULL;
  CHECK_OK(r2i2_fields_create("fields_test.h5", "fields_test.xdmf", 2, NN, xy, NT, tri, &f));

  double T[NN], v[2 * NN], q[NT];
  int region[NT];
  CHECK_FAILS(r2i2_fields_node(f, "T", 1, T), R2I2_INTERNAL, "before any output time");
  for (int k = 0; k < 2; ++k) {
    double t = 0.25 + 1.5 * k;
    CHECK_OK(r2i2_fields_begin_step(f, t));
    for (int n = 0; n < NN; ++n) {
      double x = xy[2 * n], y = xy[2 * n + 1];
      T[n] = 300 + 2.385 * x - 1.25 * y + 10 * t;
      v[2 * n] = x * t + 1;
      v[2 * n + 1] = y - t;
    }
    for (int c = 0; c < NT; ++c) {
      const int *p = &tri[3 * c];
      q[c] = 1000 * (xy[2 * p[0]] + xy[2 * p[1]] + xy[2 * p[2]]) / 3 + t;
      region[c] = (7 * c + 3 * k) % 5;
    }
    CHECK_OK(r2i2_fields_node(f, "T", 1, T));
    CHECK_OK(r2i2_fields_node(f, "v", 2, v));
    CHECK_OK(r2i2_fields_cell(f, "q", 1, q));
    CHECK_OK(r2i2_fields_cell_int(f, "region", region));
  }
  CHECK_FAILS(r2i2_fields_node(f, "T", 1, T), R2I2_INTERNAL, "'T' written twice at step 1");
  CHECK_FAILS(r2i2_fields_node(f, "a/b", 1, T), R2I2_INTERNAL, "must not contain '/'");
  CHECK_FAILS(r2i2_fields_node(f, "w", 4, T), R2I2_INTERNAL, "4 components");
  CHECK_OK(r2i2_fields_close(&f));
  CHECK(f == NULL);
  CHECK_OK(r2i2_fields_close(&f)); /* NULL is accepted */

  /* The XDMF references the mesh once per grid by path, never a copy, and the h5 file
   * by its base name. */
  char *x = read_all("fields_test.xdmf");
  CHECK(x != NULL);
  if (x) {
    CHECK(count(x, "CollectionType=\"Temporal\"") == 1);
    CHECK(count(x, "GridType=\"Uniform\"") == 2);
    CHECK(count(x, ">fields_test.h5:/mesh/coordinates<") == 2);
    CHECK(count(x, ">fields_test.h5:/mesh/topology<") == 2);
    CHECK(count(x, "<Time Value=\"0.25\"/>") == 1);
    CHECK(count(x, "<Time Value=\"1.75\"/>") == 1);
    CHECK(count(x, "AttributeType=\"Vector\" Center=\"Node\"") == 2);
    CHECK(count(x, "AttributeType=\"Scalar\" Center=\"Cell\"") == 4);
    CHECK(count(x, "fields_test.h5:/steps/1/cell/region<") == 1);
    free(x);
  }

  /* Errors name the file and what was wrong. */
  CHECK_FAILS(r2i2_fields_create("no_such_dir/f.h5", "no_such_dir/f.xdmf", 2, NN, xy, NT, tri,
                                 &f),
              R2I2_IO, "HDF5 file 'no_such_dir/f.h5'");
  CHECK(f == NULL);
  int bad[3 * NT];
  memcpy(bad, tri, sizeof bad);
  bad[7] = NN;
  CHECK_FAILS(r2i2_fields_create("bad.h5", "bad.xdmf", 2, NN, xy, NT, bad, &f), R2I2_INTERNAL,
              "triangle 2 uses node 9, expected 0 to 8");
  CHECK_FAILS(r2i2_fields_create("bad.h5", "bad.xdmf", 4, NN, xy, NT, tri, &f), R2I2_INTERNAL,
              "dimension 4");
  /* An XDMF that cannot be written is reported at close. */
  CHECK_OK(r2i2_fields_create("closefail.h5", "no_such_dir/f.xdmf", 2, NN, xy, NT, tri, &f));
  CHECK_FAILS(r2i2_fields_close(&f), R2I2_IO, "XDMF file 'no_such_dir/f.xdmf'");
  CHECK(f == NULL);
  remove("closefail.h5");

  const char *ver = r2i2_fields_hdf5_version();
  CHECK(ver[0] >= '1' && ver[0] <= '9' && strchr(ver, '.'));
  return check_result("test_io_fields");
}
