/* r2i2 — material cards: YAML files under materials/ (or CASE/materials/) holding SI
 * values with units written out, each with its source or "assumed".
 *
 *   schema: 1
 *   name: nylon-200d-tpu
 *   kind: sheet                      # sheet | heater | bond | environment
 *   description: ...
 *   properties:
 *     youngs_modulus: {value: 510 MPa, source: "paper, Fig. 3A"}
 *     peel_table: {x: [23 degC, 180 degC], y: [1.4 N/mm, 0.2 N/mm], source: ...}
 *
 * Each kind has a fixed list of properties (r2i2_card_props); an unknown property, a
 * missing required one, a value without source, a bad unit or an out-of-range value is
 * an error naming the card file and line. A case may override any property. */
#ifndef R2I2_CASE_MATERIAL_H
#define R2I2_CASE_MATERIAL_H

#include "case/reader.h"
#include "core/units.h"

typedef enum {
  R2I2_CARD_SHEET,
  R2I2_CARD_HEATER,
  R2I2_CARD_BOND,
  R2I2_CARD_ENVIRONMENT,
  R2I2_CARD_KIND_COUNT
} r2i2_card_kind;

enum { R2I2_PROP_MAX = 24, R2I2_TABLE_MAX = 32 };

/* The properties of each card kind, one X-list per kind: X(ID, name, quantity of the value
 * (or of y of a table), quantity of x of a table (R2I2_PROP_SCALAR for a scalar), allowed
 * SI range lo and hi (closed), required, meaning). The definitions the cards are read
 * with (r2i2_card_props) and the identifiers code reads them by (r2i2_prop_id:
 * R2I2_<ID>) are generated from these lists, so a misspelt property does not compile. */
#define R2I2_PROP_SCALAR R2I2_Q_COUNT
#define R2I2_PROP_TMAX 2000.0 /* K: far above anything a fabric survives */

#define R2I2_SHEET_PROPS(X)                                                                                         \
  X(SHEET_YOUNGS_MODULUS, "youngs_modulus", R2I2_Q_PRESSURE, R2I2_PROP_SCALAR, 1e3, 1e12, 1,                        \
    "in-plane Young's modulus E")                                                                                   \
  X(SHEET_POISSON_RATIO, "poisson_ratio", R2I2_Q_DIMENSIONLESS, R2I2_PROP_SCALAR, 0.0, 0.499, 1, "Poisson's ratio") \
  X(SHEET_THICKNESS, "thickness", R2I2_Q_LENGTH, R2I2_PROP_SCALAR, 1e-6, 1e-2, 1, "sheet thickness")                \
  X(SHEET_DENSITY, "density", R2I2_Q_DENSITY, R2I2_PROP_SCALAR, 1.0, 1e5, 1, "mass density")                        \
  X(SHEET_THERMAL_CONDUCTIVITY, "thermal_conductivity", R2I2_Q_CONDUCTIVITY, R2I2_PROP_SCALAR, 1e-3, 1e3, 1,        \
    "through- and in-plane conductivity")                                                                           \
  X(SHEET_SPECIFIC_HEAT, "specific_heat", R2I2_Q_SPECIFIC_HEAT, R2I2_PROP_SCALAR, 1.0, 1e5, 1,                      \
    "specific heat capacity")                                                                                       \
  X(SHEET_EMISSIVITY, "emissivity", R2I2_Q_DIMENSIONLESS, R2I2_PROP_SCALAR, 0.0, 1.0, 1,                            \
    "thermal emissivity of the face")                                                                               \
  X(SHEET_MAX_TEMPERATURE, "max_temperature", R2I2_Q_TEMPERATURE, R2I2_PROP_SCALAR, 1.0, R2I2_PROP_TMAX, 0,         \
    "the electrothermal run stops above it (the laminate does not survive)")

#define R2I2_HEATER_PROPS(X)                                                                                          \
  X(HEATER_SHEET_RESISTANCE, "sheet_resistance", R2I2_Q_SHEET_RESISTANCE, R2I2_PROP_SCALAR, 1e-6, 1e6, 1,             \
    "sheet resistance R_s0 at reference_temperature")                                                                 \
  X(HEATER_TCR, "tcr", R2I2_Q_PER_KELVIN, R2I2_PROP_SCALAR, -0.1, 0.1, 1,                                             \
    "temperature coefficient of resistance alpha")                                                                    \
  X(HEATER_REFERENCE_TEMPERATURE, "reference_temperature", R2I2_Q_TEMPERATURE, R2I2_PROP_SCALAR, 1.0, R2I2_PROP_TMAX, \
    1, "temperature T0 of R_s0")                                                                                      \
  X(HEATER_THICKNESS, "thickness", R2I2_Q_LENGTH, R2I2_PROP_SCALAR, 1e-6, 1e-2, 1, "fabric thickness")                \
  X(HEATER_AREAL_MASS, "areal_mass", R2I2_Q_AREAL_DENSITY, R2I2_PROP_SCALAR, 1e-4, 10.0, 1, "mass per unit area")     \
  X(HEATER_SPECIFIC_HEAT, "specific_heat", R2I2_Q_SPECIFIC_HEAT, R2I2_PROP_SCALAR, 1.0, 1e5, 1,                       \
    "specific heat capacity")                                                                                         \
  X(HEATER_SHEET_CONDUCTANCE, "sheet_conductance", R2I2_Q_THERMAL_CONDUCTANCE, R2I2_PROP_SCALAR, 0.0, 1.0, 1,         \
    "in-plane thermal sheet conductance k*t")                                                                         \
  X(HEATER_EMISSIVITY, "emissivity", R2I2_Q_DIMENSIONLESS, R2I2_PROP_SCALAR, 0.0, 1.0, 1,                             \
    "thermal emissivity of the face")                                                                                 \
  X(HEATER_YOUNGS_MODULUS, "youngs_modulus", R2I2_Q_PRESSURE, R2I2_PROP_SCALAR, 1e3, 1e12, 0,                         \
    "in-plane Young's modulus of the bonded fabric (solver.membrane.heater_laminate)")

#define R2I2_BOND_PROPS(X)                                                                                             \
  X(BOND_FLOW_ONSET, "flow_onset", R2I2_Q_TEMPERATURE, R2I2_PROP_SCALAR, 250.0, R2I2_PROP_TMAX, 1,                     \
    "resin starts to flow and bond")                                                                                   \
  X(BOND_FULL_MELT, "full_melt", R2I2_Q_TEMPERATURE, R2I2_PROP_SCALAR, 250.0, R2I2_PROP_TMAX, 1, "resin fully molten") \
  X(BOND_ACTIVATION_ENERGY, "activation_energy", R2I2_Q_MOLAR_ENERGY, R2I2_PROP_SCALAR, 1e3, 1e6, 1,                   \
    "healing activation energy")                                                                                       \
  X(BOND_HEALING_TIME, "healing_time", R2I2_Q_TIME, R2I2_PROP_SCALAR, 1e-6, 1e6, 1, "reptation time t_r at full_melt") \
  X(BOND_PEEL_TABLE, "peel_table", R2I2_Q_FORCE_PER_LENGTH, R2I2_Q_TEMPERATURE, 0.0, 1e6, 1,                           \
    "T-peel force per width against temperature")                                                                      \
  X(BOND_FRACTURE_ENERGY_RATIO, "fracture_energy_ratio", R2I2_Q_DIMENSIONLESS, R2I2_PROP_SCALAR, 0.0, 1e3, 0,          \
    "G_c / (2 F/b), 1 for the symmetric T-peel")                                                                       \
  X(BOND_COHESIVE_STRENGTH, "cohesive_strength", R2I2_Q_PRESSURE, R2I2_PROP_SCALAR, 1.0, 1e10, 1,                      \
    "peak traction of the fully bonded, cold seal")

#define R2I2_ENVIRONMENT_PROPS(X)                                                                                 \
  X(ENV_AMBIENT_TEMPERATURE, "ambient_temperature", R2I2_Q_TEMPERATURE, R2I2_PROP_SCALAR, 1.0, R2I2_PROP_TMAX, 1, \
    "air and surroundings temperature")                                                                           \
  X(ENV_CONVECTION_TOP, "convection_top", R2I2_Q_HEAT_TRANSFER, R2I2_PROP_SCALAR, 0.0, 1e5, 1,                    \
    "heat transfer coefficient, top face")                                                                        \
  X(ENV_CONVECTION_BOTTOM, "convection_bottom", R2I2_Q_HEAT_TRANSFER, R2I2_PROP_SCALAR, 0.0, 1e5, 1,              \
    "heat transfer coefficient, bottom face")                                                                     \
  X(ENV_CONVECTION_EDGE, "convection_edge", R2I2_Q_HEAT_TRANSFER, R2I2_PROP_SCALAR, 0.0, 1e5, 1,                  \
    "heat transfer coefficient at free edges")                                                                    \
  X(ENV_AIR_CONDUCTIVITY, "air_conductivity", R2I2_Q_CONDUCTIVITY, R2I2_Q_TEMPERATURE, 1e-3, 1.0, 0,              \
    "air k(T) for convection: natural")                                                                           \
  X(ENV_AIR_VISCOSITY, "air_viscosity", R2I2_Q_VISCOSITY, R2I2_Q_TEMPERATURE, 1e-7, 1e-3, 0,                      \
    "air dynamic viscosity mu(T)")                                                                                \
  X(ENV_AIR_DENSITY, "air_density", R2I2_Q_DENSITY, R2I2_Q_TEMPERATURE, 1e-3, 100.0, 0, "air density rho(T)")     \
  X(ENV_AIR_PRANDTL, "air_prandtl", R2I2_Q_DIMENSIONLESS, R2I2_Q_TEMPERATURE, 0.1, 10.0, 0, "air Prandtl number Pr(T)")

/* Every property of every kind, by kind: R2I2_SHEET_THICKNESS, R2I2_HEATER_THICKNESS, ...
 * An id belongs to one card kind; asking a card of another kind for it is a programming
 * error (r2i2_material_prop aborts with a message). */
#define R2I2_PROP_ENUM_ENTRY(id, ...) R2I2_##id,
typedef enum {
  R2I2_SHEET_PROPS(R2I2_PROP_ENUM_ENTRY) R2I2_HEATER_PROPS(R2I2_PROP_ENUM_ENTRY) R2I2_BOND_PROPS(R2I2_PROP_ENUM_ENTRY)
      R2I2_ENVIRONMENT_PROPS(R2I2_PROP_ENUM_ENTRY) R2I2_PROP_COUNT
} r2i2_prop_id;

/* The definition of one property of a card kind. */
typedef struct {
  const char *name;
  r2i2_quantity q;         /* value (or y of a table) */
  r2i2_quantity qx;        /* x of a table; R2I2_PROP_SCALAR (R2I2_Q_COUNT) for scalars */
  double lo, hi;           /* allowed SI range (closed) */
  int required;
  const char *meaning;     /* one line for docs and messages */
} r2i2_prop_def;

typedef struct {
  const r2i2_prop_def *def;
  int set;
  double value;                      /* scalar, SI */
  int ntable;                        /* table points */
  double x[R2I2_TABLE_MAX], y[R2I2_TABLE_MAX];
  char source[256];
  char origin[512];                  /* "FILE:LINE" where the value came from */
} r2i2_property;

typedef struct {
  r2i2_card_kind kind;
  char role[32];                     /* the case's name for it: sheet, heater, ... */
  char card[64];                     /* card name */
  char file[1024];                   /* card file read */
  char description[256];
  int nprops;
  r2i2_property props[R2I2_PROP_MAX];
} r2i2_material;

const char *r2i2_card_kind_name(r2i2_card_kind k);
/* The definitions of a kind's properties (static storage), in the order of its X-list;
 * *n (if n is not NULL) is their number. */
const r2i2_prop_def *r2i2_card_props(r2i2_card_kind k, int *n);

/* Find and read card `name` for `kind`: CASE_DIR/materials/NAME.yaml first, then each
 * directory of $R2I2_MATERIALS_PATH (colon separated), then the built-in materials/
 * folder. R2I2_MISSING lists where it looked. ref is the case node that named the card
 * (for messages). */
int r2i2_material_load(const char *case_dir, const char *name, r2i2_card_kind kind,
                       const r2i2_node *ref, const char *ref_path, r2i2_material *m);
/* Apply per-case overrides: a MAP of property -> value (or {x: [...], y: [...]}) */
int r2i2_material_override(r2i2_reader *rd, r2i2_node *map, const char *path, r2i2_material *m);

/* SI value of a scalar property of card m; NAN if it was not set (an optional property
 * the card does not give) or if it is a table. */
double r2i2_material_value(const r2i2_material *m, r2i2_prop_id id);
/* The property of card m; NULL if it was not set. */
const r2i2_property *r2i2_material_prop(const r2i2_material *m, r2i2_prop_id id);
/* The name a card gives the property ("thickness"). */
const char *r2i2_prop_name(r2i2_prop_id id);

#endif
