/* r2i2 — physical quantities with units, parsed at the edges and converted to SI.
 *
 * A quantity is "<number> <unit expression>", e.g. "120 mm", "-80 kPa", "180 degC",
 * "0.05 ohm/sq", "10 W/m^2/K", "1.46e-4 W/K", "131 kJ/mol", "0.0039 1/K".
 * Unit expressions: products with '*' or '.', quotients with '/', powers with '^'
 * (integer, may be negative), parentheses, SI prefixes (p n u µ m c d k M G) on the
 * base units. Affine temperatures (degC, degF) are allowed only as the whole unit of
 * an absolute temperature; inside a compound unit "K" and "degC" mean a difference. */
#ifndef R2I2_CORE_UNITS_H
#define R2I2_CORE_UNITS_H

#include <stddef.h>

/* Exponents of the SI base dimensions: m, kg, s, K, A, mol. */
typedef struct {
  signed char e[6];
} r2i2_dim;

/* Named dimensions the case schema asks for. */
typedef enum {
  R2I2_Q_DIMENSIONLESS,
  R2I2_Q_LENGTH,
  R2I2_Q_AREA,
  R2I2_Q_TIME,
  R2I2_Q_TEMPERATURE,      /* absolute: degC and degF are shifted to kelvin */
  R2I2_Q_TEMPERATURE_DIFF, /* a difference: degC = K, no shift */
  R2I2_Q_PRESSURE,         /* also stress, modulus */
  R2I2_Q_POWER,
  R2I2_Q_VOLTAGE,
  R2I2_Q_CURRENT,
  R2I2_Q_RESISTANCE,
  R2I2_Q_SHEET_RESISTANCE, /* ohm/sq: "sq" is dimensionless */
  R2I2_Q_DENSITY,          /* kg/m^3 */
  R2I2_Q_AREAL_DENSITY,    /* kg/m^2 */
  R2I2_Q_CONDUCTIVITY,     /* W/(m K) */
  R2I2_Q_THERMAL_CONDUCTANCE, /* W/K (sheet conductance) */
  R2I2_Q_SPECIFIC_HEAT,    /* J/(kg K) */
  R2I2_Q_HEAT_TRANSFER,    /* W/(m^2 K) */
  R2I2_Q_PER_KELVIN,       /* 1/K */
  R2I2_Q_MOLAR_ENERGY,     /* J/mol */
  R2I2_Q_ENERGY,
  R2I2_Q_ENERGY_PER_AREA,  /* J/m^2, fracture energy */
  R2I2_Q_FORCE_PER_LENGTH, /* N/m, peel force per width */
  R2I2_Q_FORCE,
  R2I2_Q_FREQUENCY,
  R2I2_Q_ANGLE,            /* rad; deg accepted */
  R2I2_Q_VISCOSITY,        /* Pa s */
  R2I2_Q_COUNT             /* number of entries, not a quantity */
} r2i2_quantity;

/* Dimension vector of a named quantity. */
r2i2_dim r2i2_quantity_dim(r2i2_quantity q);
/* Human name ("length") and the SI unit it is reported in ("m"). */
const char *r2i2_quantity_name(r2i2_quantity q);
const char *r2i2_quantity_si_unit(r2i2_quantity q);

/* Parse a unit expression: SI value = scale * x + offset. */
int r2i2_unit_parse(const char *unit, double *scale, double *offset, r2i2_dim *dim);

/* Parse "<number> <unit>" as quantity q and return its SI value.
 * Errors (R2I2_UNIT) say what was read and what was expected; the caller adds file,
 * line and key. A bare number is accepted only for R2I2_Q_DIMENSIONLESS (and angles
 * are never bare). */
int r2i2_quantity_parse(const char *text, r2i2_quantity q, double *si);

/* Format an SI value with its SI unit ("0.12 m") into buf. */
const char *r2i2_quantity_format(double si, r2i2_quantity q, char *buf, size_t n);

#endif
