/* The one file that calls gmsh. gmsh reports failure through an int *ierr on every
 * call; each is checked here and turned into R2I2_LIBRARY with gmsh's own text.
 * Arrays gmsh allocates are copied to malloc'd memory and released with gmshFree. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gmshc.h>

#include "core/error.h"
#include "mesh/gmsh_api.h"

static int gmsh_fail(const char *call, int ierr, int line, const char *func)
{
  char *text = NULL;
  int ierr2 = 0;
  gmshLoggerGetLastError(&text, &ierr2);
  int rc = r2i2_error_set(R2I2_LIBRARY, __FILE__, line, func, "gmsh %s failed (ierr %d): %s",
                          call, ierr, ierr2 == 0 && text && text[0] ? text : "no message");
  if (ierr2 == 0)
    gmshFree(text);
  return rc;
}

#define GMSH_CHECK(call, ierr)                               \
  do {                                                       \
    if ((ierr) != 0)                                         \
      return gmsh_fail((call), (ierr), __LINE__, __func__);  \
  } while (0)

int r2i2_gmsh_initialize(int terminal)
{
  int ierr = 0;
  gmshInitialize(0, NULL, 0, &ierr);
  GMSH_CHECK("initialize", ierr);
  /* gmsh sets Terminal to 1 on initialisation; only debug runs want its chatter */
  int rc = r2i2_gmsh_set_number("General.Terminal", terminal ? 1 : 0);
  if (rc < 0) {
    gmshFinalize(&ierr);
    R2I2_CALL(rc);
  }
  return 0;
}

int r2i2_gmsh_finalize(void)
{
  int ierr = 0;
  gmshFinalize(&ierr);
  GMSH_CHECK("finalize", ierr);
  return 0;
}

int r2i2_gmsh_set_number(const char *name, double value)
{
  int ierr = 0;
  gmshOptionSetNumber(name, value, &ierr);
  if (ierr != 0) {
    char call[128];
    snprintf(call, sizeof call, "option %s = %g", name, value);
    return gmsh_fail(call, ierr, __LINE__, __func__);
  }
  return 0;
}

int r2i2_gmsh_add_point(double x, double y, int *tag)
{
  int ierr = 0;
  *tag = gmshModelGeoAddPoint(x, y, 0, 0, -1, &ierr);
  GMSH_CHECK("geo addPoint", ierr);
  return 0;
}

int r2i2_gmsh_add_line(int start, int end, int *tag)
{
  int ierr = 0;
  *tag = gmshModelGeoAddLine(start, end, -1, &ierr);
  GMSH_CHECK("geo addLine", ierr);
  return 0;
}

/* gmsh declares its input arrays non-const but does not write to them. */
int r2i2_gmsh_add_curve_loop(const int *curves, int n, int *tag)
{
  int ierr = 0;
  *tag = gmshModelGeoAddCurveLoop((int *)curves, (size_t)n, -1, 0, &ierr);
  GMSH_CHECK("geo addCurveLoop", ierr);
  return 0;
}

int r2i2_gmsh_add_plane_surface(const int *loops, int n, int *tag)
{
  int ierr = 0;
  *tag = gmshModelGeoAddPlaneSurface((int *)loops, (size_t)n, -1, &ierr);
  GMSH_CHECK("geo addPlaneSurface", ierr);
  return 0;
}

int r2i2_gmsh_embed_lines(const int *lines, int n, int surface)
{
  int ierr = 0;
  gmshModelMeshEmbed(1, (int *)lines, (size_t)n, 2, surface, &ierr);
  GMSH_CHECK("mesh embed", ierr);
  return 0;
}

int r2i2_gmsh_synchronize(void)
{
  int ierr = 0;
  gmshModelGeoSynchronize(&ierr);
  GMSH_CHECK("geo synchronize", ierr);
  return 0;
}

/* Copy the tags out of a gmsh (dim, tag) array and release it. */
static int take_tags(int *dt, size_t ndt, int **tags, int *n)
{
  int m = (int)(ndt / 2);
  int *t = malloc((size_t)(m > 0 ? m : 1) * sizeof *t);
  if (!t) {
    gmshFree(dt);
    R2I2_FAIL(R2I2_MEMORY, "cannot allocate %d entity tags", m);
  }
  for (int i = 0; i < m; ++i)
    t[i] = dt[2 * i + 1];
  gmshFree(dt);
  *tags = t;
  *n = m;
  return 0;
}

int r2i2_gmsh_entities(int dim, int **tags, int *n)
{
  int ierr = 0, *dt = NULL;
  size_t ndt = 0;
  *tags = NULL;
  *n = 0;
  gmshModelGetEntities(&dt, &ndt, dim, &ierr);
  GMSH_CHECK("getEntities", ierr);
  return take_tags(dt, ndt, tags, n);
}

int r2i2_gmsh_curve_ends(int curve, double a[2], double b[2])
{
  int ierr = 0, in[2] = {1, curve}, *pts = NULL;
  size_t npts = 0;
  gmshModelGetBoundary(in, 2, &pts, &npts, 0, 0, 0, &ierr);
  GMSH_CHECK("getBoundary", ierr);
  if (npts != 4) {
    gmshFree(pts);
    R2I2_FAIL(R2I2_INTERNAL, "curve %d has %zu end points, expected 2 (a straight segment)",
              curve, npts / 2);
  }
  double *ends[2] = {a, b};
  for (int k = 0; k < 2; ++k) {
    double *xyz = NULL;
    size_t nxyz = 0;
    gmshModelGetValue(0, pts[2 * k + 1], NULL, 0, &xyz, &nxyz, &ierr);
    if (ierr != 0) {
      gmshFree(pts);
      return gmsh_fail("getValue", ierr, __LINE__, __func__);
    }
    if (nxyz >= 2) {
      ends[k][0] = xyz[0];
      ends[k][1] = xyz[1];
    }
    gmshFree(xyz);
    if (nxyz < 2) {
      int point = pts[2 * k + 1];
      gmshFree(pts);
      R2I2_FAIL(R2I2_INTERNAL, "gmsh returned no coordinates for point %d", point);
    }
  }
  gmshFree(pts);
  return 0;
}

int r2i2_gmsh_field_add(const char *type, int *tag)
{
  int ierr = 0;
  *tag = gmshModelMeshFieldAdd(type, -1, &ierr);
  GMSH_CHECK("mesh field add", ierr);
  return 0;
}

int r2i2_gmsh_field_set_number(int field, const char *option, double value)
{
  int ierr = 0;
  gmshModelMeshFieldSetNumber(field, option, value, &ierr);
  GMSH_CHECK(option, ierr);
  return 0;
}

int r2i2_gmsh_field_set_numbers(int field, const char *option, const double *values, int n)
{
  int ierr = 0;
  gmshModelMeshFieldSetNumbers(field, option, (double *)values, (size_t)n, &ierr);
  GMSH_CHECK(option, ierr);
  return 0;
}

int r2i2_gmsh_field_background(int field)
{
  int ierr = 0;
  gmshModelMeshFieldSetAsBackgroundMesh(field, &ierr);
  GMSH_CHECK("mesh field setAsBackgroundMesh", ierr);
  return 0;
}

int r2i2_gmsh_generate(int dim)
{
  int ierr = 0;
  gmshModelMeshGenerate(dim, &ierr);
  GMSH_CHECK("mesh generate", ierr);
  return 0;
}

int r2i2_gmsh_optimize(const char *method, int niter)
{
  int ierr = 0;
  gmshModelMeshOptimize(method, 0, niter, NULL, 0, &ierr);
  GMSH_CHECK("mesh optimize", ierr);
  return 0;
}

int r2i2_gmsh_nodes(size_t **tags, double **xy, size_t *n)
{
  int ierr = 0;
  size_t *t = NULL, nt = 0, nc = 0, np = 0;
  double *c = NULL, *p = NULL;
  *tags = NULL;
  *xy = NULL;
  *n = 0;
  gmshModelMeshGetNodes(&t, &nt, &c, &nc, &p, &np, -1, -1, 0, 0, &ierr);
  GMSH_CHECK("mesh getNodes", ierr);
  size_t *tt = malloc((nt ? nt : 1) * sizeof *tt);
  double *cc = malloc((nt ? 2 * nt : 1) * sizeof *cc);
  if (!tt || !cc || nc != 3 * nt) {
    free(tt);
    free(cc);
    gmshFree(t);
    gmshFree(c);
    gmshFree(p);
    R2I2_CHECK(nc == 3 * nt, R2I2_INTERNAL, "gmsh returned %zu coordinates for %zu nodes",
               nc, nt);
    R2I2_FAIL(R2I2_MEMORY, "cannot allocate %zu mesh nodes", nt);
  }
  for (size_t i = 0; i < nt; ++i) {
    tt[i] = t[i];
    cc[2 * i] = c[3 * i];
    cc[2 * i + 1] = c[3 * i + 1];
  }
  gmshFree(t);
  gmshFree(c);
  gmshFree(p);
  *tags = tt;
  *xy = cc;
  *n = nt;
  return 0;
}

int r2i2_gmsh_elements(int type, int tag, size_t **nodes, size_t *nelem)
{
  int ierr = 0;
  size_t *et = NULL, net = 0, *nt = NULL, nnt = 0;
  size_t per = type == 1 ? 2 : type == 2 ? 3 : 0;
  *nodes = NULL;
  *nelem = 0;
  R2I2_CHECK(per > 0, R2I2_INTERNAL, "element type %d is not a line (1) or triangle (2)", type);
  gmshModelMeshGetElementsByType(type, &et, &net, &nt, &nnt, tag, 0, 1, &ierr);
  GMSH_CHECK("mesh getElementsByType", ierr);
  size_t *out = malloc((nnt ? nnt : 1) * sizeof *out);
  if (!out || nnt != per * net) {
    free(out);
    gmshFree(et);
    gmshFree(nt);
    R2I2_CHECK(nnt == per * net, R2I2_INTERNAL,
               "gmsh returned %zu node tags for %zu elements of type %d", nnt, net, type);
    R2I2_FAIL(R2I2_MEMORY, "cannot allocate %zu elements", net);
  }
  if (nnt)
    memcpy(out, nt, nnt * sizeof *out);
  gmshFree(et);
  gmshFree(nt);
  *nodes = out;
  *nelem = net;
  return 0;
}

const char *r2i2_gmsh_api_version(void)
{
  return GMSH_API_VERSION;
}
