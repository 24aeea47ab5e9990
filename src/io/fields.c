/* r2i2 — fields.h5 + fields.xdmf (the one file that calls HDF5).
 *
 * HDF5 layout:
 *   /mesh/coordinates       nnodes x 3 float64 (z = 0 for planar meshes)
 *   /mesh/topology          ntri x 3 int32 (0-based node numbers)
 *   /steps/<k>              group per output time, attribute "time" [s]
 *   /steps/<k>/node/<name>  nnodes (scalar) or nnodes x 3 (vector) float64
 *   /steps/<k>/cell/<name>  ntri or ntri x 3 float64; int32 for integer cell fields
 * Every dataset has the string attributes "unit" (SI, "1" for a pure number) and
 * "description"; each step group has "time_unit" = "s".
 *
 * The XDMF 3 file is a Temporal collection of Uniform grids, one per step, each with
 * its Time, the Topology and Geometry (the same /mesh datasets referenced from every
 * grid, never copied) and one Attribute per field, with its Unit; the integer cell
 * fields of step 0 (region tags) are referenced from every later grid too. Data are referenced through the
 * HDF5 file's base name, so the two files can be moved together. This is the layout
 * ParaView's XDMF3 reader and meshio's xdmf.TimeSeriesReader both read.
 *
 * HDF5's own error printing is turned off; every failure becomes an r2i2 error naming
 * the file, the dataset and HDF5's innermost message. */
#include "io/fields.h"

#include <errno.h>
#include <hdf5.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"

_Static_assert(sizeof(int) == 4, "integer fields are stored as int32 from int arrays");

enum { FIELDS_NAME_MAX = 128 };

typedef enum { CENTER_NODE, CENTER_CELL } field_center;
typedef enum { KIND_FLOAT, KIND_INT } field_kind;

typedef struct {
  char name[FIELDS_NAME_MAX];
  field_center center;
  field_kind kind;
  int ncomp; /* 1 or 3 as stored */
} field_record;

typedef struct {
  double time;
  field_record *fields;
  int nfields, capfields;
} step_record;

struct r2i2_fields {
  char *h5_path;
  char *xdmf_path;
  const char *h5_base; /* points into h5_path */
  int nnodes, ntri;
  hid_t file;
  hid_t step_group; /* the open /steps/<k>, or H5I_INVALID_HID */
  step_record *steps;
  int nsteps, capsteps;
};

/* ---------------------------------------------------------------- HDF5 errors */

typedef struct {
  char text[256];
} h5_message;

static herr_t keep_innermost(unsigned n, const H5E_error2_t *e, void *data)
{
  h5_message *m = data;
  if (n == 0 && e->desc)
    snprintf(m->text, sizeof m->text, "%s", e->desc);
  return 0;
}

/* Record an r2i2 error for a failed HDF5 call on dataset or group `what` (NULL for the
 * file itself), with HDF5's message from where the failure was detected. */
static int h5_error(const char *file, int line, const char *func, const char *h5_path,
                    const char *what, const char *action)
{
  h5_message m = {"no detail from HDF5"};
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, keep_innermost, &m); /* innermost first */
  H5Eclear2(H5E_DEFAULT);
  return r2i2_error_set(R2I2_IO, file, line, func, "HDF5 file '%s'%s%s: cannot %s (%s)", h5_path,
                        what ? ", " : "", what ? what : "", action, m.text);
}

#define H5_CHECK_GOTO(rc, label, cond, f, what, action)                              \
  do {                                                                              \
    if (!(cond)) {                                                                  \
      (rc) = h5_error(__FILE__, __LINE__, __func__, (f)->h5_path, (what), (action)); \
      goto label;                                                                   \
    }                                                                               \
  } while (0)

/* ---------------------------------------------------------------- units */

/* What each field the physics write is, in SI: written as the HDF5 attributes "unit" and
 * "description" of its dataset and as the XDMF attribute's Unit. This is the output
 * edge where units are labelled (docs/results.md lists the same); a field not in the
 * table gets the unit "unknown" (add it here). */
typedef struct {
  const char *name, *unit, *description;
} field_unit;

static const field_unit field_units[] = {
    {"temperature", "K", "temperature of the laminate"},
    {"joule_heat", "W/m^2", "Joule heat per area of the heater trace"},
    {"bond_degree", "1", "degree of bonding of the seal interface, 0 to 1"},
    {"seal_strength", "J/m^2", "fracture energy of the seal interface"},
    {"seal_set", "1", "1 where the seal has set (solid), else 0"},
    {"displacement", "m", "displacement of the mid-surface of the two sheets"},
    {"displacement_top", "m", "displacement of the top sheet"},
    {"displacement_bottom", "m", "displacement of the bottom sheet"},
    {"stress_max_top", "Pa", "larger principal stress of the top sheet (2nd Piola-Kirchhoff)"},
    {"stress_min_top", "Pa", "smaller principal stress of the top sheet (2nd Piola-Kirchhoff)"},
    {"wrinkle_top", "1", "top sheet: 0 taut, 1 wrinkled, 2 slack"},
    {"stress_max_bottom", "Pa", "larger principal stress of the bottom sheet (2nd Piola-Kirchhoff)"},
    {"stress_min_bottom", "Pa", "smaller principal stress of the bottom sheet (2nd Piola-Kirchhoff)"},
    {"wrinkle_bottom", "1", "bottom sheet: 0 taut, 1 wrinkled, 2 slack"},
    {"membrane_sealed", "1", "1 where the membrane holds the two sheets sealed"},
    {"cohesive_seal", "1", "cohesive seal: 0 none, 1 closed, 2 open (pressurised)"},
    {"chamber", "1", "index of the chamber the triangle bounds"},
    {"gaussian_curvature", "1/m^2", "Gaussian curvature of the mid-surface"},
    {"region", "1", "region bits: 1 perimeter, 2 seal, 4 top heater, 8 bottom heater, 16 pad"},
    {"heater_top", "1", "index of the top heater (layout order), -1 for none"},
    {"heater_bottom", "1", "index of the bottom heater (layout order), -1 for none"},
    {"seal", "1", "index of the pre-patterned seal (layout order), -1 for none"},
};

static const field_unit *unit_of(const char *name)
{
  static const field_unit unknown = {"", "unknown", "not in the unit table of src/io/fields.c"};
  for (size_t i = 0; i < sizeof field_units / sizeof field_units[0]; ++i)
    if (!strcmp(field_units[i].name, name))
      return &field_units[i];
  return &unknown;
}

/* A string attribute name = text on the object loc. */
static int put_string_attribute(r2i2_fields *f, hid_t loc, const char *what, const char *name, const char *text)
{
  int rc = 0;
  hid_t type = H5Tcopy(H5T_C_S1), space = H5I_INVALID_HID, attr = H5I_INVALID_HID;
  H5_CHECK_GOTO(rc, done, type >= 0 && H5Tset_size(type, strlen(text) + 1) >= 0, f, what, "make a string type");
  space = H5Screate(H5S_SCALAR);
  H5_CHECK_GOTO(rc, done, space >= 0, f, what, "create an attribute");
  attr = H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5_CHECK_GOTO(rc, done, attr >= 0, f, what, "create an attribute");
  H5_CHECK_GOTO(rc, done, H5Awrite(attr, type, text) >= 0, f, what, "write an attribute");
done:
  if (attr >= 0)
    H5Aclose(attr);
  if (space >= 0)
    H5Sclose(space);
  if (type >= 0)
    H5Tclose(type);
  return rc;
}

static int put_unit(r2i2_fields *f, hid_t loc, const char *dset, const char *what, const char *unit,
                    const char *description)
{
  int rc = 0;
  hid_t d = H5Dopen2(loc, dset, H5P_DEFAULT);
  H5_CHECK_GOTO(rc, done, d >= 0, f, what, "open the dataset");
  R2I2_CALL_GOTO(rc, done, put_string_attribute(f, d, what, "unit", unit));
  if (description)
    R2I2_CALL_GOTO(rc, done, put_string_attribute(f, d, what, "description", description));
done:
  if (d >= 0)
    H5Dclose(d);
  return rc;
}

/* ---------------------------------------------------------------- helpers */

static char *copy_string(const char *s)
{
  size_t n = strlen(s) + 1;
  char *p = malloc(n);
  if (p)
    memcpy(p, s, n);
  return p;
}

static const char *base_name(const char *path)
{
  const char *slash = strrchr(path, '/');
  return slash ? slash + 1 : path;
}

/* Write a 1-D (ncomp == 0) or n x ncomp dataset in group `loc`. */
static int write_dataset(r2i2_fields *f, hid_t loc, const char *name, const char *what,
                         hid_t file_type, hid_t mem_type, hsize_t n, hsize_t ncomp,
                         const void *data)
{
  int rc = 0;
  hsize_t dims[2] = {n, ncomp};
  hid_t space = H5Screate_simple(ncomp ? 2 : 1, dims, NULL);
  hid_t dset = H5I_INVALID_HID;
  H5_CHECK_GOTO(rc, done, space >= 0, f, what, "create the dataspace");
  dset = H5Dcreate2(loc, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5_CHECK_GOTO(rc, done, dset >= 0, f, what, "create the dataset");
  H5_CHECK_GOTO(rc, done, H5Dwrite(dset, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0, f,
                what, "write the dataset");
done:
  if (dset >= 0)
    H5Dclose(dset);
  if (space >= 0)
    H5Sclose(space);
  return rc;
}

static void fields_free(r2i2_fields *f)
{
  if (!f)
    return;
  if (f->step_group >= 0)
    H5Gclose(f->step_group);
  if (f->file >= 0)
    H5Fclose(f->file);
  for (int k = 0; k < f->nsteps; ++k)
    free(f->steps[k].fields);
  free(f->steps);
  free(f->h5_path);
  free(f->xdmf_path);
  free(f);
}

/* ---------------------------------------------------------------- create */

static int write_mesh(r2i2_fields *f, int dim, const double *coords, const int *tri)
{
  int rc = 0;
  double *xyz = malloc((size_t)f->nnodes * 3 * sizeof *xyz);
  hid_t mesh = H5I_INVALID_HID;
  R2I2_CHECK_GOTO(rc, done, xyz, R2I2_MEMORY, "out of memory writing the mesh to '%s'",
                  f->h5_path);
  for (int i = 0; i < f->nnodes; ++i)
    for (int c = 0; c < 3; ++c)
      xyz[3 * i + c] = c < dim ? coords[dim * i + c] : 0.0;
  mesh = H5Gcreate2(f->file, "mesh", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5_CHECK_GOTO(rc, done, mesh >= 0, f, "group /mesh", "create the group");
  R2I2_CALL_GOTO(rc, done,
                 write_dataset(f, mesh, "coordinates", "dataset /mesh/coordinates",
                               H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, (hsize_t)f->nnodes, 3, xyz));
  R2I2_CALL_GOTO(rc, done,
                 write_dataset(f, mesh, "topology", "dataset /mesh/topology", H5T_STD_I32LE,
                               H5T_NATIVE_INT, (hsize_t)f->ntri, 3, tri));
  R2I2_CALL_GOTO(rc, done, put_unit(f, mesh, "coordinates", "dataset /mesh/coordinates", "m",
                                     "node positions (z = 0 for planar meshes)"));
  R2I2_CALL_GOTO(rc, done, put_unit(f, mesh, "topology", "dataset /mesh/topology", "1",
                                     "triangles: three 0-based node numbers each"));
  hid_t steps = H5Gcreate2(f->file, "steps", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5_CHECK_GOTO(rc, done, steps >= 0, f, "group /steps", "create the group");
  H5Gclose(steps);
done:
  if (mesh >= 0)
    H5Gclose(mesh);
  free(xyz);
  return rc;
}

int r2i2_fields_create(const char *h5_path, const char *xdmf_path, int dim, int nnodes,
                       const double *coords, int ntri, const int *tri, r2i2_fields **f)
{
  R2I2_CHECK(f, R2I2_INTERNAL, "r2i2_fields_create: f is NULL");
  *f = NULL;
  R2I2_CHECK(h5_path && h5_path[0] && xdmf_path && xdmf_path[0], R2I2_INTERNAL,
             "field output: the HDF5 and XDMF file names must be given");
  R2I2_CHECK(!strchr(base_name(h5_path), ':'), R2I2_INTERNAL,
             "field output '%s': the HDF5 file name must not contain ':' (XDMF uses it to "
             "separate file and dataset)",
             h5_path);
  R2I2_CHECK(dim == 2 || dim == 3, R2I2_INTERNAL,
             "field output '%s': dimension %d, expected 2 or 3", h5_path, dim);
  R2I2_CHECK(nnodes > 0 && coords, R2I2_INTERNAL,
             "field output '%s': %d nodes, expected a mesh with at least one node", h5_path,
             nnodes);
  R2I2_CHECK(ntri > 0 && tri, R2I2_INTERNAL,
             "field output '%s': %d triangles, expected at least one", h5_path, ntri);
  for (int i = 0; i < 3 * ntri; ++i)
    R2I2_CHECK(tri[i] >= 0 && tri[i] < nnodes, R2I2_INTERNAL,
               "field output '%s': triangle %d uses node %d, expected 0 to %d", h5_path, i / 3,
               tri[i], nnodes - 1);

  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  r2i2_fields *p = calloc(1, sizeof *p);
  R2I2_CHECK(p, R2I2_MEMORY, "out of memory opening '%s'", h5_path);
  p->file = H5I_INVALID_HID;
  p->step_group = H5I_INVALID_HID;
  p->nnodes = nnodes;
  p->ntri = ntri;
  p->h5_path = copy_string(h5_path);
  p->xdmf_path = copy_string(xdmf_path);
  int rc = 0;
  R2I2_CHECK_GOTO(rc, fail, p->h5_path && p->xdmf_path, R2I2_MEMORY,
                  "out of memory opening '%s'", h5_path);
  p->h5_base = base_name(p->h5_path);
  p->file = H5Fcreate(h5_path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  H5_CHECK_GOTO(rc, fail, p->file >= 0, p, NULL, "create the file");
  R2I2_CALL_GOTO(rc, fail, write_mesh(p, dim, coords, tri));
  *f = p;
  return 0;
fail:
  fields_free(p);
  return rc;
}

/* ---------------------------------------------------------------- steps and fields */

int r2i2_fields_begin_step(r2i2_fields *f, double time)
{
  R2I2_CHECK(f, R2I2_INTERNAL, "r2i2_fields_begin_step: no field output");
  R2I2_CHECK(isfinite(time), R2I2_INTERNAL,
             "field output '%s': output time %g is not finite", f->h5_path, time);
  if (f->nsteps == f->capsteps) {
    int cap = f->capsteps ? 2 * f->capsteps : 16;
    step_record *grown = realloc(f->steps, (size_t)cap * sizeof *grown);
    R2I2_CHECK(grown, R2I2_MEMORY, "out of memory adding a step to '%s'", f->h5_path);
    f->steps = grown;
    f->capsteps = cap;
  }
  if (f->step_group >= 0) {
    H5Gclose(f->step_group);
    f->step_group = H5I_INVALID_HID;
  }
  int k = f->nsteps;
  char name[64];
  snprintf(name, sizeof name, "/steps/%d", k);
  int rc = 0;
  hid_t g = H5Gcreate2(f->file, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  hid_t space = H5I_INVALID_HID, attr = H5I_INVALID_HID, sub = H5I_INVALID_HID;
  H5_CHECK_GOTO(rc, fail, g >= 0, f, name, "create the step group");
  space = H5Screate(H5S_SCALAR);
  H5_CHECK_GOTO(rc, fail, space >= 0, f, name, "create the time attribute");
  attr = H5Acreate2(g, "time", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5_CHECK_GOTO(rc, fail, attr >= 0, f, name, "create the time attribute");
  H5_CHECK_GOTO(rc, fail, H5Awrite(attr, H5T_NATIVE_DOUBLE, &time) >= 0, f, name,
                "write the time attribute");
  R2I2_CALL_GOTO(rc, fail, put_string_attribute(f, g, name, "time_unit", "s"));
  sub = H5Gcreate2(g, "node", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5_CHECK_GOTO(rc, fail, sub >= 0, f, name, "create the node group");
  H5Gclose(sub);
  sub = H5Gcreate2(g, "cell", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5_CHECK_GOTO(rc, fail, sub >= 0, f, name, "create the cell group");
  H5Gclose(sub);
  H5Aclose(attr);
  H5Sclose(space);
  f->step_group = g;
  f->steps[k] = (step_record){.time = time};
  f->nsteps = k + 1;
  return 0;
fail:
  if (attr >= 0)
    H5Aclose(attr);
  if (space >= 0)
    H5Sclose(space);
  if (g >= 0)
    H5Gclose(g);
  return rc;
}

static const char *center_name(field_center c)
{
  return c == CENTER_NODE ? "node" : "cell";
}

/* Check the name and step, and reserve a record for the field. */
static int add_record(r2i2_fields *f, const char *name, field_center center, field_kind kind,
                      int ncomp, field_record **out)
{
  R2I2_CHECK(f, R2I2_INTERNAL, "field output: no field output");
  R2I2_CHECK(name && name[0], R2I2_INTERNAL, "field output '%s': a field has no name",
             f->h5_path);
  R2I2_CHECK(strlen(name) < FIELDS_NAME_MAX, R2I2_INTERNAL,
             "field output '%s': field name '%s' is longer than %d characters", f->h5_path,
             name, FIELDS_NAME_MAX - 1);
  R2I2_CHECK(!strpbrk(name, "/:") && strcmp(name, ".") != 0, R2I2_INTERNAL,
             "field output '%s': field name '%s' must not contain '/' or ':'", f->h5_path,
             name);
  R2I2_CHECK(f->nsteps > 0, R2I2_INTERNAL,
             "field output '%s': field '%s' written before any output time was begun",
             f->h5_path, name);
  R2I2_CHECK(ncomp >= 1 && ncomp <= 3, R2I2_INTERNAL,
             "field output '%s': field '%s' has %d components, expected 1, 2 or 3", f->h5_path,
             name, ncomp);
  step_record *s = &f->steps[f->nsteps - 1];
  for (int i = 0; i < s->nfields; ++i)
    R2I2_CHECK(!(s->fields[i].center == center && strcmp(s->fields[i].name, name) == 0),
               R2I2_INTERNAL, "field output '%s': %s field '%s' written twice at step %d",
               f->h5_path, center_name(center), name, f->nsteps - 1);
  if (s->nfields == s->capfields) {
    int cap = s->capfields ? 2 * s->capfields : 8;
    field_record *grown = realloc(s->fields, (size_t)cap * sizeof *grown);
    R2I2_CHECK(grown, R2I2_MEMORY, "out of memory adding field '%s' to '%s'", name,
               f->h5_path);
    s->fields = grown;
    s->capfields = cap;
  }
  field_record *r = &s->fields[s->nfields];
  snprintf(r->name, sizeof r->name, "%s", name);
  r->center = center;
  r->kind = kind;
  r->ncomp = ncomp == 1 ? 1 : 3;
  *out = r;
  return 0;
}

static int write_field(r2i2_fields *f, const char *name, field_center center, field_kind kind,
                       int ncomp, const void *data)
{
  field_record *r = NULL;
  R2I2_CALL(add_record(f, name, center, kind, ncomp, &r));
  int n = center == CENTER_NODE ? f->nnodes : f->ntri;
  R2I2_CHECK(data, R2I2_INTERNAL, "field output '%s': field '%s' has no data", f->h5_path,
             name);
  char what[FIELDS_NAME_MAX + 64];
  snprintf(what, sizeof what, "dataset /steps/%d/%s/%s", f->nsteps - 1, center_name(center),
           name);
  char path[FIELDS_NAME_MAX + 16];
  snprintf(path, sizeof path, "%s/%s", center_name(center), name);

  int rc = 0;
  double *padded = NULL;
  const void *buf = data;
  if (ncomp == 2) {
    padded = malloc((size_t)n * 3 * sizeof *padded);
    R2I2_CHECK(padded, R2I2_MEMORY, "out of memory writing %s to '%s'", what, f->h5_path);
    const double *d = data;
    for (int i = 0; i < n; ++i) {
      padded[3 * i] = d[2 * i];
      padded[3 * i + 1] = d[2 * i + 1];
      padded[3 * i + 2] = 0.0;
    }
    buf = padded;
  }
  if (kind == KIND_INT)
    rc = write_dataset(f, f->step_group, path, what, H5T_STD_I32LE, H5T_NATIVE_INT, (hsize_t)n,
                       0, buf);
  else
    rc = write_dataset(f, f->step_group, path, what, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                       (hsize_t)n, r->ncomp == 1 ? 0 : 3, buf);
  free(padded);
  R2I2_CALL(rc);
  const field_unit *u = unit_of(name);
  R2I2_CALL(put_unit(f, f->step_group, path, what, u->unit, u->description));
  f->steps[f->nsteps - 1].nfields++;
  return 0;
}

int r2i2_fields_node(r2i2_fields *f, const char *name, int ncomp, const double *data)
{
  R2I2_CALL(write_field(f, name, CENTER_NODE, KIND_FLOAT, ncomp, data));
  return 0;
}

int r2i2_fields_cell(r2i2_fields *f, const char *name, int ncomp, const double *data)
{
  R2I2_CALL(write_field(f, name, CENTER_CELL, KIND_FLOAT, ncomp, data));
  return 0;
}

int r2i2_fields_cell_int(r2i2_fields *f, const char *name, const int *data)
{
  R2I2_CALL(write_field(f, name, CENTER_CELL, KIND_INT, 1, data));
  return 0;
}

/* ---------------------------------------------------------------- XDMF */

static void put_xml_text(FILE *fp, const char *s)
{
  for (; *s; ++s) {
    switch (*s) {
    case '&': fputs("&amp;", fp); break;
    case '<': fputs("&lt;", fp); break;
    case '>': fputs("&gt;", fp); break;
    case '"': fputs("&quot;", fp); break;
    default: fputc(*s, fp);
    }
  }
}

static void put_mesh(FILE *fp, const r2i2_fields *f, const char *indent)
{
  fprintf(fp, "%s<Topology TopologyType=\"Triangle\" NumberOfElements=\"%d\" "
              "NodesPerElement=\"3\">\n", indent, f->ntri);
  fprintf(fp, "%s  <DataItem Dimensions=\"%d 3\" DataType=\"Int\" Precision=\"4\" "
              "Format=\"HDF\">", indent, f->ntri);
  put_xml_text(fp, f->h5_base);
  fprintf(fp, ":/mesh/topology</DataItem>\n%s</Topology>\n", indent);
  fprintf(fp, "%s<Geometry GeometryType=\"XYZ\">\n", indent);
  fprintf(fp, "%s  <DataItem Dimensions=\"%d 3\" DataType=\"Float\" Precision=\"8\" "
              "Format=\"HDF\">", indent, f->nnodes);
  put_xml_text(fp, f->h5_base);
  fprintf(fp, ":/mesh/coordinates</DataItem>\n%s</Geometry>\n", indent);
}

static void put_attribute(FILE *fp, const r2i2_fields *f, int k, const field_record *r)
{
  int n = r->center == CENTER_NODE ? f->nnodes : f->ntri;
  fputs("        <Attribute Name=\"", fp);
  put_xml_text(fp, r->name);
  fprintf(fp, "\" AttributeType=\"%s\" Center=\"%s\" Unit=\"", r->ncomp == 1 ? "Scalar" : "Vector",
          r->center == CENTER_NODE ? "Node" : "Cell");
  put_xml_text(fp, unit_of(r->name)->unit);
  fputs("\">\n", fp);
  if (r->ncomp == 1)
    fprintf(fp, "          <DataItem Dimensions=\"%d\"", n);
  else
    fprintf(fp, "          <DataItem Dimensions=\"%d 3\"", n);
  fprintf(fp, " DataType=\"%s\" Precision=\"%s\" Format=\"HDF\">",
          r->kind == KIND_INT ? "Int" : "Float", r->kind == KIND_INT ? "4" : "8");
  put_xml_text(fp, f->h5_base);
  fprintf(fp, ":/steps/%d/%s/", k, center_name(r->center));
  put_xml_text(fp, r->name);
  fputs("</DataItem>\n        </Attribute>\n", fp);
}

static int write_xdmf(const r2i2_fields *f)
{
  FILE *fp = fopen(f->xdmf_path, "w");
  R2I2_CHECK(fp, R2I2_IO, "cannot write the XDMF file '%s': %s", f->xdmf_path,
             strerror(errno));
  fputs("<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n", fp);
  if (f->nsteps == 0) {
    /* No output time: the mesh alone, as one grid. */
    fputs("    <Grid Name=\"mesh\" GridType=\"Uniform\">\n", fp);
    put_mesh(fp, f, "      ");
    fputs("    </Grid>\n", fp);
  } else {
    fputs("    <Grid Name=\"r2i2\" GridType=\"Collection\" CollectionType=\"Temporal\">\n", fp);
    for (int k = 0; k < f->nsteps; ++k) {
      const step_record *s = &f->steps[k];
      fprintf(fp, "      <Grid Name=\"step %d\" GridType=\"Uniform\">\n", k);
      fprintf(fp, "        <Time Value=\"%.17g\"/>\n", s->time);
      put_mesh(fp, f, "        ");
      for (int i = 0; i < s->nfields; ++i)
        put_attribute(fp, f, k, &s->fields[i]);
      /* integer cell fields of the first step (the region tags) hold for every step:
       * later grids reference them, so region can be shown with temperature */
      for (int i = 0; k > 0 && i < f->steps[0].nfields; ++i) {
        const field_record *r0 = &f->steps[0].fields[i];
        int own = 0;
        for (int j = 0; j < s->nfields && !own; ++j)
          own = s->fields[j].center == r0->center && !strcmp(s->fields[j].name, r0->name);
        if (r0->kind == KIND_INT && !own)
          put_attribute(fp, f, 0, r0);
      }
      fputs("      </Grid>\n", fp);
    }
    fputs("    </Grid>\n", fp);
  }
  fputs("  </Domain>\n</Xdmf>\n", fp);
  int bad = ferror(fp);
  int closed = fclose(fp) == 0;
  R2I2_CHECK(!bad && closed, R2I2_IO, "cannot write the XDMF file '%s': %s", f->xdmf_path,
             strerror(errno));
  return 0;
}

int r2i2_fields_close(r2i2_fields **f)
{
  if (!f || !*f)
    return 0;
  r2i2_fields *p = *f;
  *f = NULL;
  int rc = 0;
  if (p->step_group >= 0) {
    H5Gclose(p->step_group);
    p->step_group = H5I_INVALID_HID;
  }
  herr_t closed = H5Fclose(p->file);
  p->file = H5I_INVALID_HID;
  H5_CHECK_GOTO(rc, done, closed >= 0, p, NULL, "close the file");
  R2I2_CALL_GOTO(rc, done, write_xdmf(p));
done:
  fields_free(p);
  return rc;
}

const char *r2i2_fields_hdf5_version(void)
{
  static _Thread_local char text[32];
  unsigned maj = 0, min = 0, rel = 0;
  if (H5get_libversion(&maj, &min, &rel) < 0)
    return H5_VERS_INFO;
  snprintf(text, sizeof text, "%u.%u.%u", maj, min, rel);
  return text;
}
