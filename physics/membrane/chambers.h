/* r2i2 membrane — chambers: the connected unsealed regions of the two sheets.
 *
 * Two unsealed planar triangles are in one chamber when they share an edge; sealed
 * (laminate) triangles separate chambers. A chamber's surface is its triangles in both
 * sheets; the sheets are fused along its border (every border node touches a sealed
 * triangle), so the surface is closed and V_c = sum x0 . (x1 x x2) / 6 over its
 * triangles of both sheets is the volume it encloses. An isolated chamber keeps its gas
 * at constant temperature: p_abs V = const (docs/membrane.md, "Chambers"). */
#ifndef R2I2_PHYSICS_MEMBRANE_CHAMBERS_H
#define R2I2_PHYSICS_MEMBRANE_CHAMBERS_H

/* Atmospheric pressure used for the gas of isolated chambers, Pa (ISO 2533 sea level). */
#define R2I2_P_ATM 101325.0

typedef struct {
  int n;          /* chambers */
  int *of_tri;    /* ntri: chamber of each planar triangle, -1 for a sealed one */
  double *area;   /* n: reference area of each chamber (one sheet), m^2 */
} r2i2_chambers;

/* Chambers of the unsealed triangles (sealed may be NULL: one region per connected
 * component of the whole mesh). Numbered by their lowest triangle index. */
int r2i2_chambers_find(int ntri, const int *tri, const double *xy, const unsigned char *sealed, r2i2_chambers *ch);
void r2i2_chambers_free(r2i2_chambers *ch);

/* The chamber fed by an inlet at (x, y): the chamber of the unsealed triangle whose
 * centroid is nearest (the inlet lies in the perimeter band, next to the chamber it
 * feeds). -1 when there is no unsealed triangle. */
int r2i2_chambers_at(const r2i2_chambers *ch, int ntri, const int *tri, const double *xy, double x, double y);

/* Volume of every chamber, V[ch->n], from the node positions of the top and bottom sheet
 * (3*nnodes each, planar node order). The bottom sheet's triangles are taken with the
 * reversed node order, so that both sheets' normals point out of the chamber. */
void r2i2_chambers_volumes(const r2i2_chambers *ch, int ntri, const int *tri, const double *top, const double *bot,
                           double *V);

/* Gauge pressure of an isolated chamber holding gas = p_abs V (J) at volume V:
 * gas / V - p_atm. An empty chamber (gas 0) is at -p_atm; V is floored at 1e-3 of the
 * gas's volume at atmospheric pressure so that a crushed chamber stays finite. */
static inline double r2i2_chamber_gauge(double gas, double V, double p_atm)
{
  if (!(gas > 0))
    return -p_atm;
  double vmin = 1e-3 * gas / p_atm;
  return gas / (V > vmin ? V : vmin) - p_atm;
}

#endif
