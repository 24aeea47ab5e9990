/* r2i2 — the layout of an actuator: outline, heaters with electrodes, pre-patterned
 * seals and the inlet, all in the plane, in metres. Built by the case reader (from
 * parametric shapes or SVG), checked here, meshed by src/mesh. */
#ifndef R2I2_GEOM_LAYOUT_H
#define R2I2_GEOM_LAYOUT_H

#include "geom/geom.h"

typedef enum { R2I2_SIDE_TOP = 1, R2I2_SIDE_BOTTOM = 2 } r2i2_side;

typedef enum { R2I2_ELECTRODE_SEGMENT, R2I2_ELECTRODE_PAD } r2i2_electrode_kind;

typedef struct {
  char name[64];
  r2i2_electrode_kind kind;
  int terminal;         /* +1 positive, -1 negative (ground), 0 floating (not connected) */
  r2i2_point a, b;      /* SEGMENT: end points (on the heater boundary or inside it) */
  r2i2_region pad;      /* PAD: a region inside the heater */
} r2i2_electrode;

typedef struct {
  char name[64];
  r2i2_side side;
  r2i2_region shape;
  int nelectrodes;
  r2i2_electrode *electrodes;
  /* Centreline of a trace-like heater (strip, trace, diamond, band, serpentine,
   * spiral), where seal width is measured across it; n == 0 for other shapes. */
  r2i2_polyline centreline;
  int centreline_closed;  /* 1: the last point joins the first (diamond, band) */
  double trace_width;     /* nominal width of the trace, m (0 when variable or unknown) */
} r2i2_heater;

typedef struct {
  char name[64];
  r2i2_region shape;
} r2i2_seal;

typedef struct {
  r2i2_region outline;       /* the whole device, to its outer contour */
  double perimeter_width;    /* width of the sealed band inside the contour, m */
  r2i2_region perimeter;     /* outline minus its inward offset by perimeter_width */
  int nheaters;
  r2i2_heater *heaters;
  int nseals;
  r2i2_seal *seals;
  int has_inlet;
  r2i2_point inlet;          /* a point on the perimeter band where the gas enters */
  double inlet_width;        /* width of the gap cut into the perimeter band, m (0: none) */
} r2i2_layout;

void r2i2_layout_init(r2i2_layout *L);
void r2i2_layout_free(r2i2_layout *L);

/* Derive the perimeter band from outline and perimeter_width. */
int r2i2_layout_build_perimeter(r2i2_layout *L);

/* Check that the layout can exist: every region valid (no self-intersection), heaters
 * and seals inside the outline, electrodes on their heaters, no two heaters on one side
 * overlapping, inlet on the perimeter band. Errors are R2I2_GEOMETRY naming the part
 * ("heater 'diamond' extends 2.1 mm outside the outline"). */
int r2i2_layout_check(const r2i2_layout *L);

/* The part a failed check is about, so that the case reader can name its file, line and
 * key: kind is what failed, index the heater or seal (in layout order), sub the
 * electrode of that heater (-1 when not about one). */
typedef enum { R2I2_FAULT_NONE, R2I2_FAULT_OUTLINE, R2I2_FAULT_HEATER, R2I2_FAULT_SEAL,
               R2I2_FAULT_INLET } r2i2_layout_fault_kind;
typedef struct {
  r2i2_layout_fault_kind kind;
  int index, sub;
} r2i2_layout_fault;

/* r2i2_layout_check() that also says which part failed (*fault; NONE on success). */
int r2i2_layout_check_part(const r2i2_layout *L, r2i2_layout_fault *fault);

#endif
