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

/* The definition of one property of a card kind. */
typedef struct {
  const char *name;
  r2i2_quantity q;         /* value (or y of a table) */
  r2i2_quantity qx;        /* x of a table; R2I2_Q_COUNT for scalars */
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
/* NULL-terminated list of definitions for a kind (static storage). */
const r2i2_prop_def *r2i2_card_props(r2i2_card_kind k, int *n);

/* Find and read card `name` for `kind`: CASE_DIR/materials/NAME.yaml first, then each
 * directory of $R2I2_MATERIALS_PATH (colon separated), then the built-in materials/
 * folder. R2I2_MISSING lists where it looked. ref is the case node that named the card
 * (for messages). */
int r2i2_material_load(const char *case_dir, const char *name, r2i2_card_kind kind,
                       const r2i2_node *ref, const char *ref_path, r2i2_material *m);
/* Apply per-case overrides: a MAP of property -> value (or {x: [...], y: [...]}) */
int r2i2_material_override(r2i2_reader *rd, r2i2_node *map, const char *path, r2i2_material *m);

/* SI value of a scalar property; NAN if it was not set. */
double r2i2_material_value(const r2i2_material *m, const char *prop);
const r2i2_property *r2i2_material_prop(const r2i2_material *m, const char *prop);

#endif
