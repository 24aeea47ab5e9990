#include "case/reader.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"

const r2i2_range R2I2_ANY = {-INFINITY, INFINITY, 0, 0};
const r2i2_range R2I2_POSITIVE = {0, INFINITY, 1, 0};
const r2i2_range R2I2_NONNEG = {0, INFINITY, 0, 0};

const char *r2i2_reader_where(const r2i2_node *node, char *buf, size_t n)
{
  if (!node || !node->file)
    snprintf(buf, n, "%s", "");
  else if (node->line > 0)
    snprintf(buf, n, "%s:%d: ", node->file, node->line);
  else
    snprintf(buf, n, "%s: ", node->file);
  return buf;
}

int r2i2_reader_fail(const r2i2_node *node, const char *path, const char *fmt, ...)
{
  char where[1024], what[1536];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(what, sizeof what, fmt, ap);
  va_end(ap);
  r2i2_reader_where(node, where, sizeof where);
  R2I2_FAIL(R2I2_CASE, "%skey '%s': %s", where, path, what);
}

void r2i2_reader_list_add(char *buf, size_t n, size_t *len, const char *item)
{
  if (*len >= n)
    return; /* full: already ends in "..." */
  int w = snprintf(buf + *len, n - *len, "%s%s", *len ? ", " : "", item);
  if (w >= 0 && (size_t)w < n - *len) {
    *len += (size_t)w;
    return;
  }
  if (n >= 4)
    memcpy(buf + n - 4, "...", 4);
  *len = n;
}

int r2i2_reader_context(const r2i2_node *node, const char *path, int code)
{
  char where[1024];
  r2i2_reader_where(node, where, sizeof where);
  return r2i2_error_prefix(code, "%skey '%s': ", where, path);
}

static const char *kind_name(r2i2_node_kind k)
{
  switch (k) {
  case R2I2_NODE_SCALAR:
    return "a single value";
  case R2I2_NODE_SEQ:
    return "a list";
  default:
    return "a map of keys";
  }
}

int r2i2_reader_expect_map(const r2i2_node *node, const char *path)
{
  if (node->kind != R2I2_NODE_MAP)
    R2I2_CALL(r2i2_reader_fail(node, path, "is %s, expected a map of keys", kind_name(node->kind)));
  return 0;
}

int r2i2_reader_expect_seq(const r2i2_node *node, const char *path)
{
  if (node->kind != R2I2_NODE_SEQ)
    R2I2_CALL(r2i2_reader_fail(node, path, "is %s, expected a list", kind_name(node->kind)));
  return 0;
}

/* Optimal-string-alignment distance (insertions, deletions, substitutions and swaps of
 * neighbours, each 1) between two keys, capped at CAP: enough to tell a slip of the
 * keyboard ("widht", "duraton") from another key. */
enum { KEY_DIST_CAP = 3, KEY_MAX = 64 };

static int key_distance(const char *a, const char *b)
{
  size_t na = strlen(a), nb = strlen(b);
  if (na >= KEY_MAX || nb >= KEY_MAX)
    return KEY_DIST_CAP;
  int d[KEY_MAX + 1][KEY_MAX + 1];
  for (size_t i = 0; i <= na; ++i)
    d[i][0] = (int)i;
  for (size_t j = 0; j <= nb; ++j)
    d[0][j] = (int)j;
  for (size_t i = 1; i <= na; ++i)
    for (size_t j = 1; j <= nb; ++j) {
      int cost = a[i - 1] != b[j - 1];
      int v = d[i - 1][j] + 1;
      if (d[i][j - 1] + 1 < v)
        v = d[i][j - 1] + 1;
      if (d[i - 1][j - 1] + cost < v)
        v = d[i - 1][j - 1] + cost;
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] && d[i - 2][j - 2] + 1 < v)
        v = d[i - 2][j - 2] + 1;
      d[i][j] = v;
    }
  return d[na][nb] < KEY_DIST_CAP ? d[na][nb] : KEY_DIST_CAP;
}

/* 1 when written is close enough to want to be a misspelling of it: one edit in a key of
 * 4 to 7 characters, two from 8 on; short keys (x, y, h) are never guessed. */
static int misspelt(const char *written, const char *want)
{
  size_t n = strlen(want);
  int allowed = n >= 8 ? 2 : n >= 4 ? 1 : 0;
  return allowed > 0 && strcmp(written, want) && key_distance(written, want) <= allowed;
}

const char *r2i2_closest_key(const char *key, const char *const *allowed)
{
  const char *best = NULL;
  int bestd = KEY_DIST_CAP;
  for (int k = 0; allowed && allowed[k]; ++k) {
    int d = key_distance(key, allowed[k]);
    if (d < bestd && misspelt(key, allowed[k])) {
      bestd = d;
      best = allowed[k];
    }
  }
  return best;
}

int r2i2_reader_misspelt(const r2i2_node *map, const char *key, const char *path)
{
  /* a key written but not read that is one slip away names the likely cause */
  for (int i = 0; map && map->kind == R2I2_NODE_MAP && i < map->n; ++i) {
    if (map->items[i]->used || !misspelt(map->keys[i], key))
      continue;
    size_t np = strlen(path), nk = strlen(key);
    int prefix = np >= nk ? (int)(np - nk) : 0; /* "geometry.heaters[0]." of the path */
    R2I2_FAIL(R2I2_CASE, "%s:%d: unknown key '%.*s%s' (did you mean '%s'?); the required key '%s' is missing",
              map->items[i]->file ? map->items[i]->file : "",
              map->key_lines ? map->key_lines[i] : map->items[i]->line, prefix, path, map->keys[i], key, path);
  }
  return 0;
}

int r2i2_reader_close_map(r2i2_node *map, const char *path, const char *const *allowed)
{
  for (int i = 0; i < map->n; ++i) {
    if (map->items[i]->used)
      continue;
    char list[1024] = "";
    size_t len = 0;
    for (int k = 0; allowed && allowed[k]; ++k)
      len += (size_t)snprintf(list + len, len < sizeof list ? sizeof list - len : 0, "%s%s",
                              k ? ", " : "", allowed[k]);
    char where[1024];
    const char *file = map->items[i]->file ? map->items[i]->file : "";
    int line = map->key_lines ? map->key_lines[i] : map->items[i]->line;
    if (line > 0)
      snprintf(where, sizeof where, "%s:%d: ", file, line);
    else
      snprintf(where, sizeof where, "%s: ", file);
    const char *guess = r2i2_closest_key(map->keys[i], allowed);
    char mean[160] = "";
    if (guess)
      snprintf(mean, sizeof mean, " (did you mean '%s'?)", guess);
    /* a key only --set wrote is a bad path on the command line: a usage error */
    R2I2_FAIL(strcmp(file, "--set") ? R2I2_CASE : R2I2_USAGE, "%sunknown key '%s%s%s'%s; allowed here: %s", where,
              path, *path ? "." : "", map->keys[i], mean, list);
  }
  return 0;
}

static r2i2_node *lookup(r2i2_node *map, const char *key, const char *path, int required,
                         int *found, int *rc)
{
  *rc = 0;
  r2i2_node *node = r2i2_node_get(map, key);
  if (found)
    *found = node != NULL;
  if (!node && required) {
    char where[1024];
    r2i2_reader_where(map, where, sizeof where);
    *rc = r2i2_reader_misspelt(map, key, path);
    if (*rc < 0)
      return NULL;
    *rc = r2i2_error_set(R2I2_CASE, __FILE__, __LINE__, __func__,
                         "%smissing required key '%s'", where, path);
  }
  if (node)
    node->used = 1;
  return node;
}

static int in_range(double v, r2i2_range r)
{
  if (r.lo_open ? !(v > r.lo) : !(v >= r.lo))
    return 0;
  if (r.hi_open ? !(v < r.hi) : !(v <= r.hi))
    return 0;
  return 1;
}

static const char *range_text(r2i2_range r, r2i2_quantity q, char *buf, size_t n)
{
  char a[64], b[64];
  const char *u = r2i2_quantity_si_unit(q);
  if (isinf(r.lo) && isinf(r.hi))
    snprintf(buf, n, "any value");
  else if (isinf(r.hi))
    snprintf(buf, n, "%s %.6g %s", r.lo_open ? ">" : ">=", r.lo, u);
  else if (isinf(r.lo))
    snprintf(buf, n, "%s %.6g %s", r.hi_open ? "<" : "<=", r.hi, u);
  else {
    snprintf(a, sizeof a, "%.6g", r.lo);
    snprintf(b, sizeof b, "%.6g", r.hi);
    snprintf(buf, n, "in %s%s, %s%s %s", r.lo_open ? "(" : "[", a, b, r.hi_open ? ")" : "]", u);
  }
  return buf;
}

/* A bare number in a coordinate list takes the reader's length unit. */
static int with_default_unit(const r2i2_reader *rd, const char *text, r2i2_quantity q,
                             char *buf, size_t n)
{
  if (q != R2I2_Q_LENGTH || !rd->length_unit)
    return 0;
  char *end = NULL;
  errno = 0;
  (void)strtod(text, &end);
  if (end == text)
    return 0;
  while (*end == ' ' || *end == '\t')
    ++end;
  if (*end)
    return 0;
  snprintf(buf, n, "%s %s", text, rd->length_unit);
  return 1;
}

int r2i2_read_quantity_node(r2i2_reader *rd, r2i2_node *node, const char *path,
                            r2i2_quantity q, r2i2_range range, double *value)
{
  node->used = 1;
  if (node->kind != R2I2_NODE_SCALAR)
    R2I2_CALL(r2i2_reader_fail(node, path, "is %s, expected %s such as a value with a unit",
                               kind_name(node->kind), r2i2_quantity_name(q)));
  char buf[256];
  const char *text = node->text;
  if (with_default_unit(rd, text, q, buf, sizeof buf))
    text = buf;
  double v;
  if (r2i2_quantity_parse(text, q, &v) < 0)
    return r2i2_reader_context(node, path, R2I2_UNIT);
  if (!in_range(v, range)) {
    char rt[256], si[64];
    R2I2_CALL(r2i2_reader_fail(node, path, "value \"%s\" (%s) is out of range; expected %s",
                               node->text, r2i2_quantity_format(v, q, si, sizeof si),
                               range_text(range, q, rt, sizeof rt)));
  }
  char si[64];
  R2I2_CALL(r2i2_node_set_text(rd->tree, node, r2i2_quantity_format(v, q, si, sizeof si)));
  *value = v;
  return 0;
}

int r2i2_read_quantity(r2i2_reader *rd, r2i2_node *map, const char *key, const char *path,
                       r2i2_quantity q, r2i2_range range, int required, double *value,
                       int *found)
{
  int rc;
  r2i2_node *node = lookup(map, key, path, required, found, &rc);
  R2I2_CALL(rc);
  if (node)
    R2I2_CALL(r2i2_read_quantity_node(rd, node, path, q, range, value));
  return 0;
}

int r2i2_read_string(r2i2_node *map, const char *key, const char *path, int required,
                     char *buf, size_t n, int *found)
{
  int rc;
  r2i2_node *node = lookup(map, key, path, required, found, &rc);
  R2I2_CALL(rc);
  if (!node)
    return 0;
  if (node->kind != R2I2_NODE_SCALAR)
    R2I2_CALL(r2i2_reader_fail(node, path, "is %s, expected a text value", kind_name(node->kind)));
  if (strlen(node->text) >= n)
    R2I2_CALL(r2i2_reader_fail(node, path, "is %zu characters long, at most %zu allowed",
                               strlen(node->text), n - 1));
  snprintf(buf, n, "%s", node->text);
  return 0;
}

int r2i2_read_int(r2i2_node *map, const char *key, const char *path, int required, long lo,
                  long hi, long *value, int *found)
{
  int rc;
  r2i2_node *node = lookup(map, key, path, required, found, &rc);
  R2I2_CALL(rc);
  if (!node)
    return 0;
  if (node->kind != R2I2_NODE_SCALAR)
    R2I2_CALL(r2i2_reader_fail(node, path, "is %s, expected a whole number", kind_name(node->kind)));
  char *end = NULL;
  errno = 0;
  long v = strtol(node->text, &end, 10);
  if (end == node->text || *end || errno)
    R2I2_CALL(r2i2_reader_fail(node, path, "value \"%s\" is not a whole number", node->text));
  if (v < lo || v > hi)
    R2I2_CALL(r2i2_reader_fail(node, path, "value %ld is out of range; expected %ld to %ld", v,
                               lo, hi));
  *value = v;
  return 0;
}

int r2i2_read_bool(r2i2_node *map, const char *key, const char *path, int required,
                   int *value, int *found)
{
  static const char *const choices[] = {"false", "true", "no", "yes", "off", "on", NULL};
  int idx = 0;
  R2I2_CALL(r2i2_read_enum(map, key, path, required, choices, &idx, found));
  if (found && !*found)
    return 0;
  if (r2i2_node_get(map, key))
    *value = idx % 2;
  return 0;
}

int r2i2_read_enum(r2i2_node *map, const char *key, const char *path, int required,
                   const char *const *choices, int *index, int *found)
{
  int rc;
  r2i2_node *node = lookup(map, key, path, required, found, &rc);
  R2I2_CALL(rc);
  if (!node)
    return 0;
  if (node->kind != R2I2_NODE_SCALAR)
    R2I2_CALL(r2i2_reader_fail(node, path, "is %s, expected one word", kind_name(node->kind)));
  char list[512] = "";
  size_t len = 0;
  for (int k = 0; choices[k]; ++k) {
    if (strcmp(node->text, choices[k]) == 0) {
      *index = k;
      return 0;
    }
    r2i2_reader_list_add(list, sizeof list, &len, choices[k]);
  }
  R2I2_CALL(r2i2_reader_fail(node, path, "value \"%s\" is not one of: %s", node->text, list));
  return 0;
}

int r2i2_read_point_node(r2i2_reader *rd, r2i2_node *node, const char *path, r2i2_point *p)
{
  node->used = 1;
  if (node->kind != R2I2_NODE_SEQ || node->n != 2)
    R2I2_CALL(r2i2_reader_fail(node, path, "expected a point [x, y] with two lengths, "
                                           "such as [12 mm, -3 mm]"));
  char sub[512];
  snprintf(sub, sizeof sub, "%s[0]", path);
  R2I2_CALL(r2i2_read_quantity_node(rd, node->items[0], sub, R2I2_Q_LENGTH, R2I2_ANY, &p->x));
  snprintf(sub, sizeof sub, "%s[1]", path);
  R2I2_CALL(r2i2_read_quantity_node(rd, node->items[1], sub, R2I2_Q_LENGTH, R2I2_ANY, &p->y));
  return 0;
}

int r2i2_read_point(r2i2_reader *rd, r2i2_node *map, const char *key, const char *path,
                    int required, r2i2_point *p, int *found)
{
  int rc;
  r2i2_node *node = lookup(map, key, path, required, found, &rc);
  R2I2_CALL(rc);
  if (node)
    R2I2_CALL(r2i2_read_point_node(rd, node, path, p));
  return 0;
}

int r2i2_read_points(r2i2_reader *rd, r2i2_node *map, const char *key, const char *path,
                     int min_points, int *n, r2i2_point **pts)
{
  int rc;
  *n = 0;
  *pts = NULL;
  r2i2_node *node = lookup(map, key, path, R2I2_REQUIRED, NULL, &rc);
  R2I2_CALL(rc);
  R2I2_CALL(r2i2_reader_expect_seq(node, path));
  if (node->n < min_points)
    R2I2_CALL(r2i2_reader_fail(node, path, "has %d points, at least %d needed", node->n,
                               min_points));
  r2i2_point *p = malloc((size_t)node->n * sizeof *p);
  R2I2_CHECK(p, R2I2_MEMORY, "cannot allocate %d points", node->n);
  for (int i = 0; i < node->n; ++i) {
    char sub[512];
    snprintf(sub, sizeof sub, "%s[%d]", path, i);
    rc = r2i2_read_point_node(rd, node->items[i], sub, &p[i]);
    if (rc < 0) {
      free(p);
      R2I2_CALL(rc);
    }
  }
  *n = node->n;
  *pts = p;
  return 0;
}

int r2i2_read_quantities(r2i2_reader *rd, r2i2_node *map, const char *key, const char *path,
                         r2i2_quantity q, r2i2_range range, int min_n, int *n, double **v)
{
  int rc;
  *n = 0;
  *v = NULL;
  r2i2_node *node = lookup(map, key, path, R2I2_REQUIRED, NULL, &rc);
  R2I2_CALL(rc);
  R2I2_CALL(r2i2_reader_expect_seq(node, path));
  if (node->n < min_n)
    R2I2_CALL(r2i2_reader_fail(node, path, "has %d values, at least %d needed", node->n, min_n));
  double *out = malloc((size_t)(node->n ? node->n : 1) * sizeof *out);
  R2I2_CHECK(out, R2I2_MEMORY, "cannot allocate %d values", node->n);
  for (int i = 0; i < node->n; ++i) {
    char sub[512];
    snprintf(sub, sizeof sub, "%s[%d]", path, i);
    rc = r2i2_read_quantity_node(rd, node->items[i], sub, q, range, &out[i]);
    if (rc < 0) {
      free(out);
      R2I2_CALL(rc);
    }
  }
  *n = node->n;
  *v = out;
  return 0;
}
