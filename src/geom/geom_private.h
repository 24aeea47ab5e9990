/* r2i2 — helpers shared inside src/geom only (not part of the public contract). */
#ifndef R2I2_GEOM_GEOM_PRIVATE_H
#define R2I2_GEOM_GEOM_PRIVATE_H

#include "geom/geom.h"

/* Buffer of an open polyline by half_width on each side with flat (square-cut) ends
 * and mitred joins (GEOS, in geos.c). The caller validates the arguments. */
int r2i2_geos_polyline_buffer(const r2i2_polyline *l, double half_width, r2i2_region *out);

#endif
