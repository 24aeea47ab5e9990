/* r2i2 — field output: fields.h5 (HDF5) with fields.xdmf beside it, which ParaView
 * and meshio open. The mesh is written once; each output time holds node and cell
 * fields; vectors are written as vectors (3 components, z = 0 for planar data). */
#ifndef R2I2_IO_FIELDS_H
#define R2I2_IO_FIELDS_H

typedef struct r2i2_fields r2i2_fields;

/* xy: 2*nnodes (planar) or xyz: 3*nnodes when dim == 3. tri: 3*ntri. */
int r2i2_fields_create(const char *h5_path, const char *xdmf_path, int dim, int nnodes,
                       const double *coords, int ntri, const int *tri, r2i2_fields **f);
/* Start an output time; fields written after this belong to it. */
int r2i2_fields_begin_step(r2i2_fields *f, double time);
/* ncomp 1 (scalar) or 2/3 (vector, written with 3 components). */
int r2i2_fields_node(r2i2_fields *f, const char *name, int ncomp, const double *data);
int r2i2_fields_cell(r2i2_fields *f, const char *name, int ncomp, const double *data);
/* Integer cell field (region tags), stored as int32. */
int r2i2_fields_cell_int(r2i2_fields *f, const char *name, const int *data);
/* Write the XDMF and close the HDF5 file. Accepts NULL. */
int r2i2_fields_close(r2i2_fields **f);

/* HDF5 library version, for --version. */
const char *r2i2_fields_hdf5_version(void);

#endif
