/* r2i2 — typed, unit-aware reading of YAML trees with messages that point at the file,
 * the line, the key and the value, and say what was expected.
 *
 * A reader walks one document. Every read marks the key as used; r2i2_reader_close_map
 * then reports any key that nobody read as unknown (with the keys that are allowed). */
#ifndef R2I2_CASE_READER_H
#define R2I2_CASE_READER_H

#include "core/units.h"
#include "geom/geom.h"
#include "io/tree.h"

typedef struct {
  r2i2_tree *tree;
  const char *length_unit; /* unit for bare numbers in coordinate lists, or NULL */
} r2i2_reader;

enum { R2I2_OPTIONAL = 0, R2I2_REQUIRED = 1 };

/* Location prefix "FILE:LINE: " for a node (FILE only when line is 0). */
const char *r2i2_reader_where(const r2i2_node *node, char *buf, size_t n);

/* Fail with R2I2_CASE at node: "FILE:LINE: key 'path': <message>". */
int r2i2_reader_fail(const r2i2_node *node, const char *path, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Append item to the comma-separated list in buf (n bytes, *len used): "a, b, c" for the
 * messages that name what was allowed; a list that does not fit ends in "...". */
void r2i2_reader_list_add(char *buf, size_t n, size_t *len, const char *item);

/* The current error happened reading node: put "FILE:LINE: key 'path': " in front of
 * its message (a unit or SVG failure that does not know where it was written). */
int r2i2_reader_context(const r2i2_node *node, const char *path, int code);

/* Require node to be a MAP / SEQ. */
int r2i2_reader_expect_map(const r2i2_node *node, const char *path);
int r2i2_reader_expect_seq(const r2i2_node *node, const char *path);

/* A required key is absent from map: when an unread key of map is one slip away from it
 * ("widht", "duraton"), fail naming that key, its line and the one it likely meant;
 * otherwise return 0 and let the caller say what is missing. */
int r2i2_reader_misspelt(const r2i2_node *map, const char *key, const char *path);

/* The one of allowed (NULL-terminated) that key is most likely a misspelling of: one
 * edit (insertion, deletion, substitution, swap of neighbours) away for keys of 4 to 7
 * characters, two from 8 on; NULL when none is that close. */
const char *r2i2_closest_key(const char *key, const char *const *allowed);

/* Report unread keys of a MAP as unknown; allowed is a NULL-terminated list shown
 * in the message. */
int r2i2_reader_close_map(r2i2_node *map, const char *path, const char *const *allowed);

/* Scalars. The value is left untouched when an optional key is absent and *found = 0
 * (found may be NULL). lo/hi bound the SI value (use -INFINITY/INFINITY for none);
 * lo_open/hi_open make the bound strict. Quantities are rewritten in the tree to their
 * resolved SI text so that resolved.yaml echoes SI values. */
typedef struct {
  double lo, hi;
  int lo_open, hi_open;
} r2i2_range;
extern const r2i2_range R2I2_ANY;      /* (-inf, inf) */
extern const r2i2_range R2I2_POSITIVE; /* (0, inf) */
extern const r2i2_range R2I2_NONNEG;   /* [0, inf) */

int r2i2_read_quantity(r2i2_reader *rd, r2i2_node *map, const char *key, const char *path,
                       r2i2_quantity q, r2i2_range range, int required, double *value,
                       int *found);
/* A scalar node already in hand (sequence items). */
int r2i2_read_quantity_node(r2i2_reader *rd, r2i2_node *node, const char *path,
                            r2i2_quantity q, r2i2_range range, double *value);
int r2i2_read_string(r2i2_node *map, const char *key, const char *path, int required,
                     char *buf, size_t n, int *found);
int r2i2_read_int(r2i2_node *map, const char *key, const char *path, int required,
                  long lo, long hi, long *value, int *found);
int r2i2_read_bool(r2i2_node *map, const char *key, const char *path, int required,
                   int *value, int *found);
/* choices is NULL-terminated; *index gets the position of the match. */
int r2i2_read_enum(r2i2_node *map, const char *key, const char *path, int required,
                   const char *const *choices, int *index, int *found);

/* A point [x, y] of lengths; bare numbers take rd->length_unit. */
int r2i2_read_point_node(r2i2_reader *rd, r2i2_node *node, const char *path, r2i2_point *p);
int r2i2_read_point(r2i2_reader *rd, r2i2_node *map, const char *key, const char *path,
                    int required, r2i2_point *p, int *found);
/* A list of points [[x, y], ...] with at least min_points; *pts is malloc'd. */
int r2i2_read_points(r2i2_reader *rd, r2i2_node *map, const char *key, const char *path,
                     int min_points, int *n, r2i2_point **pts);
/* A list of quantities; *v is malloc'd. */
int r2i2_read_quantities(r2i2_reader *rd, r2i2_node *map, const char *key, const char *path,
                         r2i2_quantity q, r2i2_range range, int min_n, int *n, double **v);

#endif
