/* r2i2 — summary.json with cJSON (the one file that calls cJSON to write).
 *
 * A dotted path "stages.heat.peak_temperature" makes nested objects "stages" and
 * "heat" and a leaf "peak_temperature". Leaves are remembered so that a later path
 * cannot nest inside a value ({"value", "unit"} objects are JSON objects too). Setting
 * a leaf twice replaces it in place; keys keep their first insertion order. */
#include "io/summary.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"

struct r2i2_summary {
  cJSON *root;
  cJSON **leaves; /* every leaf item, to tell values from groups */
  int nleaves, capleaves;
};

int r2i2_summary_create(r2i2_summary **s)
{
  R2I2_CHECK(s, R2I2_INTERNAL, "r2i2_summary_create: s is NULL");
  *s = NULL;
  r2i2_summary *p = calloc(1, sizeof *p);
  R2I2_CHECK(p, R2I2_MEMORY, "out of memory creating the summary");
  p->root = cJSON_CreateObject();
  if (!p->root) {
    free(p);
    R2I2_FAIL(R2I2_MEMORY, "out of memory creating the summary");
  }
  *s = p;
  return 0;
}

void r2i2_summary_destroy(r2i2_summary **s)
{
  if (!s || !*s)
    return;
  cJSON_Delete((*s)->root);
  free((*s)->leaves);
  free(*s);
  *s = NULL;
}

static int leaf_index(const r2i2_summary *s, const cJSON *item)
{
  for (int i = 0; i < s->nleaves; ++i)
    if (s->leaves[i] == item)
      return i;
  return -1;
}

/* Put item at path, taking ownership of it in every case (deleted on failure). */
static int put(r2i2_summary *s, const char *path, cJSON *item)
{
  int rc = 0;
  char *copy = NULL;
  R2I2_CHECK_GOTO(rc, fail, s, R2I2_INTERNAL, "summary: no summary object");
  R2I2_CHECK_GOTO(rc, fail, path && path[0], R2I2_INTERNAL, "summary: empty key");
  R2I2_CHECK_GOTO(rc, fail, item, R2I2_MEMORY, "out of memory adding '%s' to the summary", path);
  size_t len = strlen(path);
  R2I2_CHECK_GOTO(rc, fail, path[0] != '.' && path[len - 1] != '.' && !strstr(path, ".."),
                  R2I2_INTERNAL,
                  "summary key '%s' has an empty part (expected names joined by single dots)",
                  path);
  if (s->nleaves == s->capleaves) {
    int cap = s->capleaves ? 2 * s->capleaves : 32;
    cJSON **grown = realloc(s->leaves, (size_t)cap * sizeof *grown);
    R2I2_CHECK_GOTO(rc, fail, grown, R2I2_MEMORY, "out of memory adding '%s' to the summary",
                    path);
    s->leaves = grown;
    s->capleaves = cap;
  }
  copy = malloc(len + 1);
  R2I2_CHECK_GOTO(rc, fail, copy, R2I2_MEMORY, "out of memory adding '%s' to the summary", path);
  memcpy(copy, path, len + 1);

  cJSON *node = s->root;
  char *part = copy;
  for (char *dot = strchr(part, '.'); dot; part = dot + 1, dot = strchr(part, '.')) {
    *dot = '\0';
    cJSON *child = cJSON_GetObjectItemCaseSensitive(node, part);
    if (!child) {
      child = cJSON_AddObjectToObject(node, part);
      R2I2_CHECK_GOTO(rc, fail, child, R2I2_MEMORY, "out of memory adding '%s' to the summary",
                      path);
    }
    R2I2_CHECK_GOTO(rc, fail, leaf_index(s, child) < 0, R2I2_INTERNAL,
                    "summary key '%s': '%s' already holds a value, it cannot also hold a group",
                    path, part);
    node = child;
  }
  cJSON *old = cJSON_GetObjectItemCaseSensitive(node, part);
  if (old) {
    int k = leaf_index(s, old);
    R2I2_CHECK_GOTO(rc, fail, k >= 0, R2I2_INTERNAL,
                    "summary key '%s' is already a group of results, it cannot hold a value",
                    path);
    R2I2_CHECK_GOTO(rc, fail, cJSON_ReplaceItemInObjectCaseSensitive(node, part, item), R2I2_MEMORY,
                    "cannot replace '%s' in the summary", path);
    s->leaves[k] = item;
  } else {
    R2I2_CHECK_GOTO(rc, fail, cJSON_AddItemToObject(node, part, item), R2I2_MEMORY,
                    "out of memory adding '%s' to the summary", path);
    s->leaves[s->nleaves++] = item;
  }
  free(copy);
  return 0;
fail:
  free(copy);
  cJSON_Delete(item);
  return rc;
}

/* A dimensionless quantity is given unit "1" when the caller passes NULL. */
static const char *unit_or_one(const char *unit)
{
  return unit ? unit : "1";
}

int r2i2_summary_number(r2i2_summary *s, const char *path, double v, const char *unit)
{
  cJSON *o = cJSON_CreateObject();
  if (o) {
    int ok = isfinite(v) ? cJSON_AddNumberToObject(o, "value", v) != NULL
                         : cJSON_AddNullToObject(o, "value") != NULL;
    ok = ok && cJSON_AddStringToObject(o, "unit", unit_or_one(unit));
    if (ok && !isfinite(v))
      ok = cJSON_AddStringToObject(o, "note", "not finite") != NULL;
    if (!ok) {
      cJSON_Delete(o);
      o = NULL;
    }
  }
  R2I2_CALL(put(s, path, o));
  return 0;
}

int r2i2_summary_string(r2i2_summary *s, const char *path, const char *text)
{
  R2I2_CALL(put(s, path, text ? cJSON_CreateString(text) : cJSON_CreateNull()));
  return 0;
}

int r2i2_summary_int(r2i2_summary *s, const char *path, long v)
{
  R2I2_CALL(put(s, path, cJSON_CreateNumber((double)v)));
  return 0;
}

int r2i2_summary_bool(r2i2_summary *s, const char *path, int v)
{
  R2I2_CALL(put(s, path, cJSON_CreateBool(v != 0)));
  return 0;
}

/* {"value": [...], "unit": u}; non-finite entries are null and a note says so. */
int r2i2_summary_array(r2i2_summary *s, const char *path, int n, const double *v,
                       const char *unit)
{
  R2I2_CHECK(n >= 0 && (n == 0 || v), R2I2_INTERNAL,
             "summary array '%s': %d values with %s data", path ? path : "", n,
             v ? "some" : "no");
  cJSON *o = cJSON_CreateObject();
  cJSON *arr = o ? cJSON_AddArrayToObject(o, "value") : NULL;
  int ok = arr != NULL, nonfinite = 0;
  for (int i = 0; ok && i < n; ++i) {
    cJSON *e = isfinite(v[i]) ? cJSON_CreateNumber(v[i]) : cJSON_CreateNull();
    nonfinite += !isfinite(v[i]);
    ok = e && cJSON_AddItemToArray(arr, e);
    if (!ok)
      cJSON_Delete(e);
  }
  ok = ok && cJSON_AddStringToObject(o, "unit", unit_or_one(unit));
  if (ok && nonfinite)
    ok = cJSON_AddStringToObject(o, "note", "not finite values written as null") != NULL;
  if (!ok) {
    cJSON_Delete(o);
    o = NULL;
  }
  R2I2_CALL(put(s, path, o));
  return 0;
}

/* Written to FILE.tmp and renamed, so a reader never sees half a file. */
int r2i2_summary_write(const r2i2_summary *s, const char *file)
{
  R2I2_CHECK(s && file && file[0], R2I2_INTERNAL, "r2i2_summary_write: no summary or file");
  int rc = 0;
  char *text = cJSON_Print(s->root);
  size_t n = strlen(file) + 5;
  char *tmp = malloc(n);
  FILE *fp = NULL;
  R2I2_CHECK_GOTO(rc, done, text && tmp, R2I2_MEMORY, "out of memory writing '%s'", file);
  snprintf(tmp, n, "%s.tmp", file);
  fp = fopen(tmp, "w");
  R2I2_CHECK_GOTO(rc, done, fp, R2I2_IO, "cannot write '%s': %s", tmp, strerror(errno));
  size_t len = strlen(text);
  int ok = fwrite(text, 1, len, fp) == len && fputc('\n', fp) != EOF;
  ok = (fclose(fp) == 0) && ok;
  fp = NULL;
  R2I2_CHECK_GOTO(rc, done, ok, R2I2_IO, "cannot write '%s': %s", tmp, strerror(errno));
  R2I2_CHECK_GOTO(rc, done, rename(tmp, file) == 0, R2I2_IO, "cannot rename '%s' to '%s': %s",
                  tmp, file, strerror(errno));
done:
  if (fp)
    fclose(fp);
  if (rc < 0 && tmp)
    remove(tmp);
  free(tmp);
  cJSON_free(text);
  return rc;
}

typedef struct {
  char *buf;
  size_t len, cap;
} dump_buf;

static int dump_add(dump_buf *d, const char *a, const char *b)
{
  size_t need = d->len + strlen(a) + strlen(b) + 3;
  if (need > d->cap) {
    size_t cap = need * 2;
    char *g = realloc(d->buf, cap);
    R2I2_CHECK(g, R2I2_MEMORY, "out of memory saving the summary");
    d->buf = g;
    d->cap = cap;
  }
  d->len += (size_t)snprintf(d->buf + d->len, d->cap - d->len, "%s\t%s\n", a, b);
  return 0;
}

static int dump_walk(const r2i2_summary *s, const cJSON *node, const char *prefix, dump_buf *d)
{
  for (const cJSON *c = node->child; c; c = c->next) {
    char path[512];
    snprintf(path, sizeof path, "%s%s%s", prefix, prefix[0] ? "." : "", c->string);
    if (leaf_index(s, c) >= 0) {
      char *json = cJSON_PrintUnformatted(c);
      R2I2_CHECK(json, R2I2_MEMORY, "out of memory saving the summary");
      int rc = dump_add(d, path, json);
      cJSON_free(json);
      R2I2_CALL(rc);
    } else {
      R2I2_CALL(dump_walk(s, c, path, d));
    }
  }
  return 0;
}

int r2i2_summary_dump(const r2i2_summary *s, char **text)
{
  dump_buf d = {0};
  int rc = dump_add(&d, "", "") == 0 ? dump_walk(s, s->root, "", &d) : -1;
  if (rc < 0) {
    free(d.buf);
    return rc < 0 ? rc : R2I2_MEMORY;
  }
  *text = d.buf; /* the first line is an empty "\t": it keeps an empty summary non-empty */
  return 0;
}

int r2i2_summary_load(r2i2_summary *s, const char *text)
{
  const char *p = text;
  while (*p) {
    const char *tab = strchr(p, '\t'), *nl = strchr(p, '\n');
    R2I2_CHECK(tab && nl && tab < nl, R2I2_CASE, "checkpoint: a summary line is not PATH<TAB>JSON");
    if (tab > p) {
      char path[512];
      size_t n = (size_t)(tab - p);
      R2I2_CHECK(n < sizeof path, R2I2_CASE, "checkpoint: a summary key is %zu characters long", n);
      memcpy(path, p, n);
      path[n] = '\0';
      cJSON *item = cJSON_ParseWithLength(tab + 1, (size_t)(nl - tab - 1));
      R2I2_CHECK(item, R2I2_CASE, "checkpoint: the summary value of '%s' is not JSON", path);
      R2I2_CALL(put(s, path, item));
    }
    p = nl + 1;
  }
  return 0;
}

/* The leaf at a dotted path (NULL when there is none or path names a group). */
static const cJSON *leaf_at(const r2i2_summary *s, const char *path)
{
  if (!s || !path)
    return NULL;
  const cJSON *node = s->root;
  char part[160];
  for (const char *p = path; node;) {
    size_t n = strcspn(p, ".");
    if (n == 0 || n >= sizeof part)
      return NULL;
    memcpy(part, p, n);
    part[n] = '\0';
    node = cJSON_GetObjectItemCaseSensitive(node, part);
    if (!p[n])
      break;
    p += n + 1;
  }
  return node && leaf_index(s, node) >= 0 ? node : NULL;
}

int r2i2_summary_get_number(const r2i2_summary *s, const char *path, double *v)
{
  const cJSON *x = leaf_at(s, path);
  if (x && cJSON_IsObject(x))
    x = cJSON_GetObjectItemCaseSensitive(x, "value");
  if (x && cJSON_IsNull(x))
    *v = NAN;
  else if (x && cJSON_IsNumber(x))
    *v = x->valuedouble;
  else if (x && cJSON_IsBool(x))
    *v = cJSON_IsTrue(x) ? 1.0 : 0.0;
  else
    return 0;
  return 1;
}

int r2i2_summary_get_array(const r2i2_summary *s, const char *path, int nmax, double *v, int *n)
{
  const cJSON *x = leaf_at(s, path);
  const cJSON *a = x && cJSON_IsObject(x) ? cJSON_GetObjectItemCaseSensitive(x, "value") : NULL;
  if (!a || !cJSON_IsArray(a))
    return 0;
  int k = 0;
  for (const cJSON *e = a->child; e; e = e->next, ++k)
    if (k < nmax)
      v[k] = cJSON_IsNumber(e) ? e->valuedouble : NAN;
  *n = k;
  return 1;
}

int r2i2_summary_get_string(const r2i2_summary *s, const char *path, const char **text)
{
  const cJSON *x = leaf_at(s, path);
  if (!x || !cJSON_IsString(x))
    return 0;
  *text = x->valuestring;
  return 1;
}

const char *r2i2_summary_cjson_version(void)
{
  return cJSON_Version();
}

/* ---- reading back ---- */

static int push_scalar(r2i2_scalar_list *l, int *cap, const char *key, double v, const char *unit)
{
  if (l->n == *cap) {
    int ncap = *cap ? 2 * *cap : 64;
    r2i2_scalar *p = realloc(l->items, (size_t)ncap * sizeof *p);
    R2I2_CHECK(p, R2I2_MEMORY, "cannot allocate %d scalars", ncap);
    l->items = p;
    *cap = ncap;
  }
  r2i2_scalar *x = &l->items[l->n++];
  snprintf(x->key, sizeof x->key, "%s", key);
  snprintf(x->unit, sizeof x->unit, "%s", unit ? unit : "");
  x->value = v;
  return 0;
}

static int walk(const cJSON *node, const char *prefix, r2i2_scalar_list *l, int *cap)
{
  for (const cJSON *c = node->child; c; c = c->next) {
    char key[160];
    if (snprintf(key, sizeof key, "%s%s%s", prefix, *prefix ? "." : "", c->string ? c->string : "") >= (int)sizeof key)
      continue; /* too deep to be a study quantity */
    if (cJSON_IsNumber(c)) {
      R2I2_CALL(push_scalar(l, cap, key, c->valuedouble, ""));
    } else if (cJSON_IsBool(c)) {
      R2I2_CALL(push_scalar(l, cap, key, cJSON_IsTrue(c) ? 1.0 : 0.0, ""));
    } else if (cJSON_IsObject(c)) {
      const cJSON *v = cJSON_GetObjectItemCaseSensitive(c, "value");
      const cJSON *u = cJSON_GetObjectItemCaseSensitive(c, "unit");
      if (v && u && cJSON_IsString(u) && (cJSON_IsNumber(v) || cJSON_IsNull(v)))
        R2I2_CALL(push_scalar(l, cap, key, cJSON_IsNumber(v) ? v->valuedouble : NAN, u->valuestring));
      else if (!v)
        R2I2_CALL(walk(c, key, l, cap));
    }
  }
  return 0;
}

int r2i2_summary_read_scalars(const char *file, r2i2_scalar_list *out)
{
  out->n = 0;
  out->items = NULL;
  FILE *f = fopen(file, "rb");
  R2I2_CHECK(f, R2I2_MISSING, "cannot open summary '%s': %s", file, strerror(errno));
  char *text = NULL;
  size_t len = 0, cap = 0;
  int rc = 0;
  for (;;) {
    if (len + 4096 + 1 > cap) {
      cap = 2 * (len + 4096 + 1);
      char *p = realloc(text, cap);
      R2I2_CHECK_GOTO(rc, done, p, R2I2_MEMORY, "cannot read '%s'", file);
      text = p;
    }
    size_t got = fread(text + len, 1, 4096, f);
    len += got;
    if (got < 4096)
      break;
  }
  text[len] = '\0';
  cJSON *root = cJSON_Parse(text);
  if (!root || !cJSON_IsObject(root)) {
    cJSON_Delete(root);
    rc = r2i2_error_set(R2I2_IO, __FILE__, __LINE__, __func__, "'%s' is not a JSON object", file);
    goto done;
  }
  int icap = 0;
  rc = walk(root, "", out, &icap);
  cJSON_Delete(root);
  if (rc < 0)
    r2i2_scalar_list_free(out);
done:
  free(text);
  fclose(f);
  return rc;
}

void r2i2_scalar_list_free(r2i2_scalar_list *l)
{
  if (!l)
    return;
  free(l->items);
  l->items = NULL;
  l->n = 0;
}

const r2i2_scalar *r2i2_scalar_find(const r2i2_scalar_list *l, const char *key)
{
  for (int i = 0; i < l->n; ++i)
    if (strcmp(l->items[i].key, key) == 0)
      return &l->items[i];
  return NULL;
}
