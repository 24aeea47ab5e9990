#include "opt/surface.h"

#include <hdf5.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/error.h"
#include "la/rotation.h"
#include "mesh/locate.h"

/* ---- reading fields.h5 ---- */

/* rows x cols of a 2-D dataset (cols 1 for 1-D); -1 when absent. */
static int dataset_shape(hid_t file, const char *name, hsize_t *rows, hsize_t *cols)
{
  if (H5Lexists(file, name, H5P_DEFAULT) <= 0)
    return -1;
  hid_t d = H5Dopen2(file, name, H5P_DEFAULT);
  if (d < 0)
    return -1;
  hid_t s = H5Dget_space(d);
  hsize_t dims[2] = {0, 1};
  int nd = s >= 0 ? H5Sget_simple_extent_ndims(s) : -1;
  if (nd >= 1 && nd <= 2)
    H5Sget_simple_extent_dims(s, dims, NULL);
  if (s >= 0)
    H5Sclose(s);
  H5Dclose(d);
  if (nd < 1 || nd > 2)
    return -1;
  *rows = dims[0];
  *cols = nd == 2 ? dims[1] : 1;
  return 0;
}

static int read_dataset(hid_t file, const char *path, const char *name, hid_t type, void *buf)
{
  hid_t d = H5Dopen2(file, name, H5P_DEFAULT);
  herr_t e = d >= 0 ? H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) : -1;
  if (d >= 0)
    H5Dclose(d);
  R2I2_CHECK(e >= 0, R2I2_IO, "'%s': cannot read dataset %s", path, name);
  return 0;
}

/* "/steps/K/node/displacement" exists (every group on the way). */
static int has_displacement(hid_t file, int k, char *name, size_t n)
{
  snprintf(name, n, "/steps/%d", k);
  if (H5Lexists(file, name, H5P_DEFAULT) <= 0)
    return -1; /* no step k: the steps end here */
  snprintf(name, n, "/steps/%d/node", k);
  if (H5Lexists(file, name, H5P_DEFAULT) <= 0)
    return 0;
  snprintf(name, n, "/steps/%d/node/displacement", k);
  return H5Lexists(file, name, H5P_DEFAULT) > 0;
}

int r2i2_opt_midsurface_read(const char *path, r2i2_opt_midsurface *m)
{
  memset(m, 0, sizeof *m);
  R2I2_CHECK(access(path, R_OK) == 0, R2I2_MISSING,
             "'%s': no such file (a target surface is the fields.h5 of a run with the shape output)", path);
  /* HDF5 prints its error stack on a failed open; the message below says it better */
  H5E_auto2_t efn = NULL;
  void *edata = NULL;
  H5Eget_auto2(H5E_DEFAULT, &efn, &edata);
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  hid_t file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  H5Eset_auto2(H5E_DEFAULT, efn, edata);
  R2I2_CHECK(file >= 0, R2I2_IO, "'%s': not an HDF5 file r2i2 can open", path);
  int rc = 0;
  double *xyz = NULL, *u = NULL;
  hsize_t nn = 0, c3 = 0, nt = 0, t3 = 0, un = 0, u3 = 0;
  R2I2_CHECK_GOTO(rc, done, dataset_shape(file, "/mesh/coordinates", &nn, &c3) == 0 && c3 == 3 && nn > 0,
                  R2I2_CASE, "'%s': no /mesh/coordinates (nodes x 3); not a fields.h5 of r2i2", path);
  R2I2_CHECK_GOTO(rc, done, dataset_shape(file, "/mesh/topology", &nt, &t3) == 0 && t3 == 3 && nt > 0, R2I2_CASE,
                  "'%s': no /mesh/topology (triangles x 3); not a fields.h5 of r2i2", path);
  char name[128], last[128] = "";
  for (int k = 0;; ++k) {
    int h = has_displacement(file, k, name, sizeof name);
    if (h < 0)
      break;
    if (h > 0)
      snprintf(last, sizeof last, "%s", name);
  }
  R2I2_CHECK_GOTO(rc, done, last[0], R2I2_CASE,
                  "'%s': no output time has the node field displacement (run the case with the shape output)",
                  path);
  R2I2_CHECK_GOTO(rc, done, dataset_shape(file, last, &un, &u3) == 0 && un == nn && u3 == 3, R2I2_CASE,
                  "'%s': %s is not nodes x 3", path, last);
  m->nnodes = (int)nn;
  m->ntri = (int)nt;
  xyz = malloc(nn * 3 * sizeof *xyz);
  u = malloc(nn * 3 * sizeof *u);
  m->xy = malloc(nn * 2 * sizeof *m->xy);
  m->x = malloc(nn * 3 * sizeof *m->x);
  m->tri = malloc(nt * 3 * sizeof *m->tri);
  R2I2_CHECK_GOTO(rc, done, xyz && u && m->xy && m->x && m->tri, R2I2_MEMORY, "'%s': out of memory", path);
  R2I2_CALL_GOTO(rc, done, read_dataset(file, path, "/mesh/coordinates", H5T_NATIVE_DOUBLE, xyz));
  R2I2_CALL_GOTO(rc, done, read_dataset(file, path, "/mesh/topology", H5T_NATIVE_INT, m->tri));
  R2I2_CALL_GOTO(rc, done, read_dataset(file, path, last, H5T_NATIVE_DOUBLE, u));
  for (int i = 0; i < 3 * m->ntri; ++i)
    R2I2_CHECK_GOTO(rc, done, m->tri[i] >= 0 && m->tri[i] < m->nnodes, R2I2_CASE,
                    "'%s': triangle %d uses node %d of %d", path, i / 3, m->tri[i], m->nnodes);
  for (int i = 0; i < m->nnodes; ++i) {
    m->xy[2 * i] = xyz[3 * i];
    m->xy[2 * i + 1] = xyz[3 * i + 1];
    for (int c = 0; c < 3; ++c)
      m->x[3 * i + c] = xyz[3 * i + c] + u[3 * i + c];
  }
done:
  free(xyz);
  free(u);
  H5Fclose(file);
  if (rc < 0)
    r2i2_opt_midsurface_free(m);
  return rc;
}

void r2i2_opt_midsurface_free(r2i2_opt_midsurface *m)
{
  free(m->xy);
  free(m->x);
  free(m->tri);
  memset(m, 0, sizeof *m);
}

/* ---- normals ---- */

int r2i2_opt_midsurface_normals(const r2i2_opt_midsurface *m, int npts, const double *pts, double *normals,
                                const char *what)
{
  R2I2_CHECK(m->nnodes > 0 && m->ntri > 0, R2I2_INTERNAL, "%s: an empty surface", what);
  double *nn = calloc((size_t)m->nnodes * 3, sizeof *nn);
  R2I2_CHECK(nn, R2I2_MEMORY, "%s: out of memory", what);
  /* area-weighted node normals: the cross product of two edges is twice the area times
   * the unit normal, so summing it weights by area */
  for (int t = 0; t < m->ntri; ++t) {
    const int *v = &m->tri[3 * t];
    const double *p0 = &m->x[3 * v[0]], *p1 = &m->x[3 * v[1]], *p2 = &m->x[3 * v[2]];
    double e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
    double e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
    double c[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d)
        nn[3 * v[k] + d] += c[d];
  }
  r2i2_mesh mesh;
  memset(&mesh, 0, sizeof mesh);
  mesh.nnodes = m->nnodes;
  mesh.xy = m->xy;
  mesh.ntri = m->ntri;
  mesh.tri = m->tri;
  r2i2_locator *loc = NULL;
  int rc = r2i2_locator_create(&mesh, &loc);
  for (int i = 0; rc == 0 && i < npts; ++i) {
    double b[3];
    int t = r2i2_locator_find(loc, pts[2 * i], pts[2 * i + 1], b);
    if (t < 0) {
      rc = r2i2_error_set(R2I2_GEOMETRY, __FILE__, __LINE__, __func__,
                          "%s: sample point (%.6g, %.6g) mm is outside the reference mesh", what, pts[2 * i] * 1e3,
                          pts[2 * i + 1] * 1e3);
      break;
    }
    double n[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      const double *q = &nn[3 * m->tri[3 * t + k]];
      double len = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
      for (int d = 0; d < 3 && len > 0; ++d)
        n[d] += b[k] * q[d] / len;
    }
    double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(len > 0)) {
      rc = r2i2_error_set(R2I2_NUMERIC, __FILE__, __LINE__, __func__,
                          "%s: no normal at (%.6g, %.6g) mm (a degenerate deformed triangle)", what,
                          pts[2 * i] * 1e3, pts[2 * i + 1] * 1e3);
      break;
    }
    for (int d = 0; d < 3; ++d)
      normals[3 * i + d] = n[d] / len;
  }
  r2i2_locator_destroy(&loc);
  free(nn);
  return rc;
}

void r2i2_opt_cylinder_normals(int npts, const double *pts, double r, double x0, double *normals)
{
  for (int i = 0; i < npts; ++i) {
    double phi = (pts[2 * i] - x0) / r;
    normals[3 * i] = -sin(phi);
    normals[3 * i + 1] = 0;
    normals[3 * i + 2] = cos(phi);
  }
}

void r2i2_opt_grid_points(int nx, int ny, const double lo[2], const double hi[2], double *pts)
{
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      pts[2 * (j * nx + i)] = lo[0] + (hi[0] - lo[0]) * (i + 0.5) / nx;
      pts[2 * (j * nx + i) + 1] = lo[1] + (hi[1] - lo[1]) * (j + 0.5) / ny;
    }
}

/* ---- the misfit ---- */

double r2i2_opt_normal_misfit(int n, const double *a, const double *b, int align, double Rout[9])
{
  if (n < 1)
    return NAN;
  double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  if (align)
    r2i2_la_best_rotation(n, a, b, NULL, R);
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    double ra[3], dot = 0, cr[3];
    for (int r = 0; r < 3; ++r)
      ra[r] = R[3 * r] * a[3 * i] + R[3 * r + 1] * a[3 * i + 1] + R[3 * r + 2] * a[3 * i + 2];
    const double *q = &b[3 * i];
    for (int r = 0; r < 3; ++r)
      dot += ra[r] * q[r];
    cr[0] = ra[1] * q[2] - ra[2] * q[1];
    cr[1] = ra[2] * q[0] - ra[0] * q[2];
    cr[2] = ra[0] * q[1] - ra[1] * q[0];
    /* atan2 of |a x b| and a . b: accurate at small angles, where acos is not */
    double ang = atan2(sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]), dot) * 180 / M_PI;
    sum += ang * ang;
  }
  if (Rout)
    memcpy(Rout, R, sizeof R);
  return sum / n;
}
