/* The version of every library r2i2 links, for --version and run.log. */
#include <cholmod.h>
#include <gsl/gsl_version.h>
#include <klu.h>
#include <stdio.h>
#include <sundials/sundials_version.h>
#include <yaml.h>

#include "geom/geom.h"
#include "io/fields.h"
#include "io/summary.h"
#include "mesh/mesh.h"
#include "plot/plot.h"
#include "scene/scene.h"

void r2i2_versions_write(FILE *out)
{
  char sundials[64] = "unknown";
  SUNDIALSGetVersion(sundials, (int)sizeof sundials);
  fprintf(out, "r2i2 %s\n", R2I2_VERSION);
  fprintf(out, "  SUNDIALS     %s (CVODE, IDA, SUNLinSol_KLU)\n", sundials);
  fprintf(out, "  SuiteSparse  KLU %d.%d.%d, CHOLMOD %d.%d.%d\n", KLU_MAIN_VERSION, KLU_SUB_VERSION,
          KLU_SUBSUB_VERSION, CHOLMOD_MAIN_VERSION, CHOLMOD_SUB_VERSION, CHOLMOD_SUBSUB_VERSION);
  fprintf(out, "  GSL          %s\n", gsl_version);
  fprintf(out, "  HDF5         %s\n", r2i2_fields_hdf5_version());
  fprintf(out, "  gmsh         %s\n", r2i2_mesh_gmsh_version());
  fprintf(out, "  GEOS         %s\n", r2i2_geom_geos_version());
  fprintf(out, "  libyaml      %s\n", yaml_get_version_string());
  fprintf(out, "  cJSON        %s\n", r2i2_summary_cjson_version());
  fprintf(out, "  cairo        %s\n", r2i2_plot_cairo_version());
}
