#include "case/material.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "core/error.h"

#define PROP_DEF(id, name, q, qx, lo, hi, required, meaning) {name, q, qx, lo, hi, required, meaning},
#define PROP_ONE(...) +1

static const r2i2_prop_def sheet_props[] = {R2I2_SHEET_PROPS(PROP_DEF)};
static const r2i2_prop_def heater_props[] = {R2I2_HEATER_PROPS(PROP_DEF)};
static const r2i2_prop_def bond_props[] = {R2I2_BOND_PROPS(PROP_DEF)};
static const r2i2_prop_def environment_props[] = {R2I2_ENVIRONMENT_PROPS(PROP_DEF)};

/* The number of properties of each kind; the ids of a kind follow those of the kinds
 * before it in r2i2_prop_id. */
static const int kind_nprops[R2I2_CARD_KIND_COUNT] = {0 R2I2_SHEET_PROPS(PROP_ONE), 0 R2I2_HEATER_PROPS(PROP_ONE),
                                                      0 R2I2_BOND_PROPS(PROP_ONE), 0 R2I2_ENVIRONMENT_PROPS(PROP_ONE)};
_Static_assert(0 R2I2_SHEET_PROPS(PROP_ONE) R2I2_HEATER_PROPS(PROP_ONE) R2I2_BOND_PROPS(PROP_ONE)
                       R2I2_ENVIRONMENT_PROPS(PROP_ONE) == R2I2_PROP_COUNT,
               "every property id belongs to one card kind");

static const char *const kind_names[R2I2_CARD_KIND_COUNT] = {"sheet", "heater", "bond", "environment"};

const char *r2i2_card_kind_name(r2i2_card_kind k)
{
  return (unsigned)k < R2I2_CARD_KIND_COUNT ? kind_names[k] : "unknown";
}

const r2i2_prop_def *r2i2_card_props(r2i2_card_kind k, int *n)
{
  static const r2i2_prop_def *const tables[R2I2_CARD_KIND_COUNT] = {sheet_props, heater_props, bond_props,
                                                                    environment_props};
  if (n)
    *n = kind_nprops[k];
  return tables[k];
}

static r2i2_property *find_prop(r2i2_material *m, const char *name)
{
  for (int i = 0; i < m->nprops; ++i)
    if (strcmp(m->props[i].def->name, name) == 0)
      return &m->props[i];
  return NULL;
}

/* The card kind of a property id and its position in that kind's list. */
static r2i2_card_kind prop_kind(r2i2_prop_id id, int *index)
{
  int first = 0, k = 0;
  while (k + 1 < R2I2_CARD_KIND_COUNT && (int)id >= first + kind_nprops[k])
    first += kind_nprops[k++];
  *index = (int)id - first;
  return (r2i2_card_kind)k;
}

const char *r2i2_prop_name(r2i2_prop_id id)
{
  int index = 0;
  r2i2_card_kind k = prop_kind(id, &index);
  return (unsigned)id < R2I2_PROP_COUNT ? r2i2_card_props(k, NULL)[index].name : "unknown";
}

const r2i2_property *r2i2_material_prop(const r2i2_material *m, r2i2_prop_id id)
{
  int index = 0;
  r2i2_card_kind k = prop_kind(id, &index);
  if ((unsigned)id >= R2I2_PROP_COUNT || k != m->kind || index >= m->nprops) {
    /* a call site that asks a card for another kind's property: a bug, not an input error */
    fprintf(stderr, "r2i2: internal error: property id %d is not one of a %s card (%s)\n", (int)id,
            r2i2_card_kind_name(m->kind), m->card);
    abort();
  }
  return m->props[index].set ? &m->props[index] : NULL;
}

double r2i2_material_value(const r2i2_material *m, r2i2_prop_id id)
{
  const r2i2_property *p = r2i2_material_prop(m, id);
  return p && p->def->qx == R2I2_PROP_SCALAR ? p->value : NAN;
}

static void prop_names(const r2i2_material *m, char *buf, size_t n)
{
  size_t len = 0;
  buf[0] = '\0';
  for (int i = 0; i < m->nprops && len < n; ++i)
    len += (size_t)snprintf(buf + len, n - len, "%s%s", i ? ", " : "", m->props[i].def->name);
}

/* Read one property value: a scalar quantity, or a table {x: [...], y: [...]}. */
static int read_value(r2i2_reader *rd, r2i2_node *holder, const char *key, const char *path,
                      r2i2_property *p)
{
  const r2i2_prop_def *d = p->def;
  r2i2_range range = {d->lo, d->hi, 0, 0};
  char origin_where[sizeof p->origin];
  r2i2_node *node = r2i2_node_get(holder, key);
  if (d->qx == R2I2_Q_COUNT) {
    R2I2_CALL(r2i2_read_quantity(rd, holder, key, path, d->q, range, R2I2_REQUIRED, &p->value, NULL));
  } else {
    R2I2_CALL(r2i2_reader_expect_map(node, path));
    char sub[512];
    int nx = 0, ny = 0;
    double *x = NULL, *y = NULL;
    snprintf(sub, sizeof sub, "%s.x", path);
    R2I2_CALL(r2i2_read_quantities(rd, node, "x", sub, d->qx, R2I2_ANY, 2, &nx, &x));
    snprintf(sub, sizeof sub, "%s.y", path);
    int rc = r2i2_read_quantities(rd, node, "y", sub, d->q, range, 2, &ny, &y);
    if (rc == 0 && nx != ny)
      rc = r2i2_reader_fail(node, path, "has %d x values and %d y values; they must pair up", nx, ny);
    if (rc == 0 && nx > R2I2_TABLE_MAX)
      rc = r2i2_reader_fail(node, path, "has %d points, at most %d allowed", nx, R2I2_TABLE_MAX);
    for (int i = 1; rc == 0 && i < nx; ++i)
      if (!(x[i] > x[i - 1]))
        rc = r2i2_reader_fail(node->items[0], sub, "x values must increase strictly (x[%d] <= x[%d])", i, i - 1);
    if (rc == 0) {
      memcpy(p->x, x, (size_t)nx * sizeof *x);
      memcpy(p->y, y, (size_t)nx * sizeof *y);
      p->ntable = nx;
    }
    free(x);
    free(y);
    R2I2_CALL(rc);
    /* the table's own map may carry its source */
    r2i2_node *src = r2i2_node_get(node, "source");
    if (src && src->kind == R2I2_NODE_SCALAR)
      snprintf(p->source, sizeof p->source, "%s", src->text);
    R2I2_CALL(r2i2_reader_close_map(node, path, (const char *const[]){"x", "y", "source", NULL}));
  }
  r2i2_reader_where(node, origin_where, sizeof origin_where);
  size_t len = strlen(origin_where);
  if (len >= 2)
    origin_where[len - 2] = '\0'; /* drop the trailing ": " */
  snprintf(p->origin, sizeof p->origin, "%s", origin_where);
  p->set = 1;
  return 0;
}

static int file_exists(const char *path)
{
  struct stat st;
  return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

static int find_card(const char *case_dir, const char *name, char *out, size_t n, char *looked,
                     size_t nlooked)
{
  size_t len = 0;
  char cand[2048];
  looked[0] = '\0';
  snprintf(cand, sizeof cand, "%s/materials/%s.yaml", case_dir, name);
  len += (size_t)snprintf(looked + len, nlooked - len, "%s", cand);
  if (file_exists(cand))
    return snprintf(out, n, "%s", cand) < (int)n;
  const char *env = getenv("R2I2_MATERIALS_PATH");
  if (env && *env) {
    char dirs[2048];
    snprintf(dirs, sizeof dirs, "%s", env);
    char *save = NULL;
    for (char *d = strtok_r(dirs, ":", &save); d; d = strtok_r(NULL, ":", &save)) {
      snprintf(cand, sizeof cand, "%s/%s.yaml", d, name);
      if (len < nlooked)
        len += (size_t)snprintf(looked + len, nlooked - len, ", %s", cand);
      if (file_exists(cand))
        return snprintf(out, n, "%s", cand) < (int)n;
    }
  }
  snprintf(cand, sizeof cand, "%s/materials/%s.yaml", R2I2_SOURCE_DIR, name);
  if (len < nlooked)
    snprintf(looked + len, nlooked - len, ", %s", cand);
  if (file_exists(cand))
    return snprintf(out, n, "%s", cand) < (int)n;
  return 0;
}

static int valid_card_name(const char *name)
{
  if (!*name)
    return 0;
  for (const char *c = name; *c; ++c)
    if (!((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') ||
          *c == '-' || *c == '_' || *c == '.') || (c[0] == '.' && c[1] == '.'))
      return 0;
  return 1;
}

static int read_card(r2i2_tree *tree, r2i2_card_kind kind, r2i2_material *m)
{
  r2i2_reader rd = {tree, NULL};
  r2i2_node *root = r2i2_tree_root(tree);
  R2I2_CALL(r2i2_reader_expect_map(root, "(card)"));
  long schema = 0;
  R2I2_CALL(r2i2_read_int(root, "schema", "schema", R2I2_REQUIRED, 1, 1, &schema, NULL));
  char name[64], kind_text[32];
  R2I2_CALL(r2i2_read_string(root, "name", "name", R2I2_REQUIRED, name, sizeof name, NULL));
  R2I2_CALL(r2i2_read_string(root, "kind", "kind", R2I2_REQUIRED, kind_text, sizeof kind_text, NULL));
  if (strcmp(kind_text, r2i2_card_kind_name(kind)) != 0)
    R2I2_CALL(r2i2_reader_fail(r2i2_node_get(root, "kind"), "kind",
                               "card '%s' is of kind '%s', but it is used as a %s card", name,
                               kind_text, r2i2_card_kind_name(kind)));
  R2I2_CALL(r2i2_read_string(root, "description", "description", R2I2_OPTIONAL, m->description,
                             sizeof m->description, NULL));
  r2i2_node *props = r2i2_node_get(root, "properties");
  if (!props)
    R2I2_CALL(r2i2_reader_fail(root, "properties", "missing required key"));
  R2I2_CALL(r2i2_reader_expect_map(props, "properties"));
  for (int i = 0; i < m->nprops; ++i) {
    r2i2_property *p = &m->props[i];
    r2i2_node *entry = r2i2_node_get(props, p->def->name);
    char path[256];
    snprintf(path, sizeof path, "properties.%s", p->def->name);
    if (!entry) {
      if (p->def->required)
        R2I2_CALL(r2i2_reader_fail(props, path, "missing: a %s card must give %s (%s)",
                                   r2i2_card_kind_name(kind), p->def->name, p->def->meaning));
      continue;
    }
    R2I2_CALL(r2i2_reader_expect_map(entry, path));
    if (p->def->qx == R2I2_Q_COUNT) {
      char vpath[300];
      snprintf(vpath, sizeof vpath, "%s.value", path);
      R2I2_CALL(read_value(&rd, entry, "value", vpath, p));
      R2I2_CALL(r2i2_read_string(entry, "source", path, R2I2_OPTIONAL, p->source, sizeof p->source, NULL));
      R2I2_CALL(r2i2_reader_close_map(entry, path, (const char *const[]){"value", "source", NULL}));
    } else {
      R2I2_CALL(read_value(&rd, props, p->def->name, path, p));
    }
    if (!p->source[0])
      R2I2_CALL(r2i2_reader_fail(entry, path, "has no source: every value states where it comes "
                                              "from, or says \"assumed\""));
  }
  char allowed[1024];
  prop_names(m, allowed, sizeof allowed);
  for (int i = 0; i < props->n; ++i)
    if (!props->items[i]->used) {
      char where[1100];
      snprintf(where, sizeof where, "%s:%d: ", props->items[i]->file,
               props->key_lines ? props->key_lines[i] : props->items[i]->line);
      R2I2_FAIL(R2I2_CASE, "%sunknown property '%s' for a %s card; known: %s", where,
                props->keys[i], r2i2_card_kind_name(kind), allowed);
    }
  R2I2_CALL(r2i2_reader_close_map(root, "",
                                  (const char *const[]){"schema", "name", "kind", "description",
                                                        "properties", NULL}));
  return 0;
}

static int check_consistency(r2i2_material *m)
{
  if (m->kind == R2I2_CARD_BOND) {
    const r2i2_property *a = r2i2_material_prop(m, R2I2_BOND_FLOW_ONSET), *b = r2i2_material_prop(m, R2I2_BOND_FULL_MELT);
    if (a && b && !(a->value < b->value))
      R2I2_FAIL(R2I2_CASE, "%s: flow_onset (%.2f K) must be below full_melt (%.2f K)", a->origin,
                a->value, b->value);
  }
  return 0;
}

int r2i2_material_load(const char *case_dir, const char *name, r2i2_card_kind kind,
                       const r2i2_node *ref, const char *ref_path, r2i2_material *m)
{
  memset(m, 0, sizeof *m);
  m->kind = kind;
  snprintf(m->card, sizeof m->card, "%s", name);
  int ndefs;
  const r2i2_prop_def *defs = r2i2_card_props(kind, &ndefs);
  for (int i = 0; i < ndefs; ++i)
    m->props[i].def = &defs[i];
  m->nprops = ndefs;
  if (!valid_card_name(name))
    R2I2_CALL(r2i2_reader_fail(ref, ref_path, "card name \"%s\" may hold only letters, digits, "
                                              "'-', '_' and '.'", name));
  char looked[4096];
  if (!find_card(case_dir, name, m->file, sizeof m->file, looked, sizeof looked)) {
    char where[1024];
    r2i2_reader_where(ref, where, sizeof where);
    R2I2_FAIL(R2I2_MISSING, "%skey '%s': material card '%s' not found (looked for %s)", where,
              ref_path, name, looked);
  }
  r2i2_tree *tree = NULL;
  R2I2_CALL(r2i2_tree_load(m->file, &tree));
  int rc = read_card(tree, kind, m);
  r2i2_tree_destroy(&tree);
  R2I2_CALL(rc);
  /* origins point into the card tree's file name, which we copy now */
  R2I2_CALL(check_consistency(m));
  return 0;
}

int r2i2_material_override(r2i2_reader *rd, r2i2_node *map, const char *path, r2i2_material *m)
{
  R2I2_CALL(r2i2_reader_expect_map(map, path));
  char allowed[1024];
  prop_names(m, allowed, sizeof allowed);
  for (int i = 0; i < map->n; ++i) {
    char sub[512];
    snprintf(sub, sizeof sub, "%s.%s", path, map->keys[i]);
    r2i2_property *p = find_prop(m, map->keys[i]);
    if (!p)
      R2I2_CALL(r2i2_reader_fail(map->items[i], sub, "no such property for a %s card; known: %s",
                                 r2i2_card_kind_name(m->kind), allowed));
    R2I2_CALL(read_value(rd, map, map->keys[i], sub, p));
    snprintf(p->source, sizeof p->source, "case override");
  }
  R2I2_CALL(check_consistency(m));
  return 0;
}
