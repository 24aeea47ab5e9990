/* r2i2 — summary.json: every scalar result with its unit, plus strings and small
 * arrays, written with cJSON. Keys are dotted paths ("stages.heat.peak_temperature"). */
#ifndef R2I2_IO_SUMMARY_H
#define R2I2_IO_SUMMARY_H

typedef struct r2i2_summary r2i2_summary;

int r2i2_summary_create(r2i2_summary **s);
void r2i2_summary_destroy(r2i2_summary **s);
/* {"value": v, "unit": unit}; a non-finite v is written as null with "note". */
int r2i2_summary_number(r2i2_summary *s, const char *path, double v, const char *unit);
int r2i2_summary_string(r2i2_summary *s, const char *path, const char *text);
int r2i2_summary_int(r2i2_summary *s, const char *path, long v);
int r2i2_summary_bool(r2i2_summary *s, const char *path, int v);
int r2i2_summary_array(r2i2_summary *s, const char *path, int n, const double *v,
                       const char *unit);
int r2i2_summary_write(const r2i2_summary *s, const char *file);
/* Checkpoints: every leaf as a line "PATH<TAB>JSON" in insertion order (malloc'd text,
 * numbers printed so they read back exactly), and those lines put back into s. */
int r2i2_summary_dump(const r2i2_summary *s, char **text);
int r2i2_summary_load(r2i2_summary *s, const char *text);

/* Looking a leaf up in a summary being written (what the physics recorded, for the
 * scene's own results): each returns 1 when path holds a leaf of that type, 0 otherwise.
 * A number is a {"value", "unit"} object (null reads NAN), a count, or a flag (0/1); an
 * array is {"value": [...]}, *n its length and its first nmax values in v (null: NAN);
 * a string stays owned by the summary (valid until that leaf is set again). */
int r2i2_summary_get_number(const r2i2_summary *s, const char *path, double *v);
int r2i2_summary_get_array(const r2i2_summary *s, const char *path, int nmax, double *v, int *n);
int r2i2_summary_get_string(const r2i2_summary *s, const char *path, const char **text);

/* Reading a summary back (studies collect the scalars of many runs). */
typedef struct {
  char key[160];        /* dotted path */
  char unit[24];        /* "" for counts and flags */
  double value;         /* NAN for null */
} r2i2_scalar;

typedef struct {
  int n;
  r2i2_scalar *items;
} r2i2_scalar_list;

/* Every numeric leaf of a summary.json ({"value", "unit"} objects, plain numbers and
 * booleans as 0/1), in file order. R2I2_MISSING if the file does not exist, R2I2_IO if it
 * is not valid JSON. */
int r2i2_summary_read_scalars(const char *file, r2i2_scalar_list *out);
void r2i2_scalar_list_free(r2i2_scalar_list *l);
/* The scalar at key, or NULL. */
const r2i2_scalar *r2i2_scalar_find(const r2i2_scalar_list *l, const char *key);

const char *r2i2_summary_cjson_version(void);

#endif
