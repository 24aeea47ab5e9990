/* r2i2 — YAML documents as trees of located nodes. The one file that talks to libyaml:
 * its parser events become nodes carrying file, line and column (libyaml marks are
 * 0-based, ours 1-based), and its error reports become r2i2 errors. */
#include "io/tree.h"

#include <ctype.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <yaml.h>

#include "core/error.h"

enum {
  MAX_DEPTH = 128,   /* nesting of sequences and maps */
  MAX_SEGMENTS = 64, /* segments in a path such as "a.b[2].c" */
  MAX_MESSAGE = 1024
};

#define SET_FILE "--set"
#define STR_TAG "tag:yaml.org,2002:str"

struct r2i2_tree {
  char *file;             /* name used in messages and in node->file */
  char set_file[8];       /* node->file of overridden nodes */
  r2i2_node *root;
};

/* ---- nodes ---- */

static char *dup_n(const char *s, size_t n)
{
  char *d = malloc(n + 1);
  if (d) {
    memcpy(d, s, n);
    d[n] = '\0';
  }
  return d;
}

static r2i2_node *node_new(r2i2_node_kind kind, int line, int column, const char *file)
{
  r2i2_node *node = calloc(1, sizeof *node);
  if (node) {
    node->kind = kind;
    node->line = line;
    node->column = column;
    node->file = file;
  }
  return node;
}

static void node_free(r2i2_node *node)
{
  if (!node)
    return;
  for (int i = 0; i < node->n; ++i) {
    if (node->keys)
      free(node->keys[i]);
    node_free(node->items[i]);
  }
  free(node->keys);
  free(node->key_lines);
  free(node->items);
  free(node->text);
  free(node);
}

/* Append an item (key NULL for a SEQ). Takes ownership of key and item, also on
 * failure. Capacity doubles at powers of two, so it is implied by n. */
static int node_append(r2i2_node *node, char *key, int key_line, r2i2_node *item)
{
  int n = node->n;
  if (n == 0 || (n & (n - 1)) == 0) {
    size_t cap = n == 0 ? 4 : 2 * (size_t)n;
    if (n == 0 || n >= 4) {
      r2i2_node **items = realloc(node->items, cap * sizeof *items);
      if (items)
        node->items = items;
      int ok = items != NULL;
      if (ok && node->kind == R2I2_NODE_MAP) {
        char **keys = realloc(node->keys, cap * sizeof *keys);
        if (keys)
          node->keys = keys;
        int *lines = keys ? realloc(node->key_lines, cap * sizeof *lines) : NULL;
        if (lines)
          node->key_lines = lines;
        ok = keys && lines;
      }
      if (!ok) {
        free(key);
        node_free(item);
        R2I2_FAIL(R2I2_MEMORY, "out of memory growing a YAML %s",
                  node->kind == R2I2_NODE_MAP ? "map" : "sequence");
      }
    }
  }
  node->items[n] = item;
  if (node->kind == R2I2_NODE_MAP) {
    node->keys[n] = key;
    node->key_lines[n] = key_line;
  }
  node->n = n + 1;
  return 0;
}

static int map_index(const r2i2_node *map, const char *key, size_t len)
{
  if (!map || map->kind != R2I2_NODE_MAP)
    return -1;
  for (int i = 0; i < map->n; ++i)
    if (strlen(map->keys[i]) == len && strncmp(map->keys[i], key, len) == 0)
      return i;
  return -1;
}

static void node_relocate(r2i2_node *node, const char *file)
{
  node->file = file;
  node->line = 0;
  node->column = 0;
  for (int i = 0; i < node->n; ++i) {
    node_relocate(node->items[i], file);
    if (node->key_lines)
      node->key_lines[i] = 0;
  }
}

static const char *kind_name(r2i2_node_kind kind)
{
  return kind == R2I2_NODE_SCALAR ? "scalar" : kind == R2I2_NODE_SEQ ? "sequence" : "map";
}

/* ---- building a tree from libyaml events ---- */

typedef struct {
  yaml_parser_t parser;
  const char *file;
} builder;

static int next_event(builder *b, yaml_event_t *ev)
{
  if (yaml_parser_parse(&b->parser, ev))
    return 0;
  const yaml_parser_t *p = &b->parser;
  const char *problem = p->problem ? p->problem : "unknown YAML error";
  if (p->error == YAML_MEMORY_ERROR)
    R2I2_FAIL(R2I2_MEMORY, "%s: out of memory while reading YAML", b->file);
  if (p->error == YAML_READER_ERROR)
    R2I2_FAIL(R2I2_CASE, "%s: %s at byte %zu", b->file, problem, p->problem_offset);
  if (p->context)
    R2I2_FAIL(R2I2_CASE, "%s:%d:%d: %s (%s at line %d)", b->file, (int)p->problem_mark.line + 1,
              (int)p->problem_mark.column + 1, problem, p->context,
              (int)p->context_mark.line + 1);
  R2I2_FAIL(R2I2_CASE, "%s:%d:%d: %s", b->file, (int)p->problem_mark.line + 1,
            (int)p->problem_mark.column + 1, problem);
}

static int event_line(const yaml_event_t *ev) { return (int)ev->start_mark.line + 1; }
static int event_column(const yaml_event_t *ev) { return (int)ev->start_mark.column + 1; }

/* Anchors and tags other than !!str are refused: the tree has no place for them. */
static int check_plain_node(builder *b, const yaml_event_t *ev, const yaml_char_t *anchor,
                            const yaml_char_t *tag)
{
  R2I2_CHECK(!anchor, R2I2_CASE,
             "%s:%d:%d: YAML anchors (&%s) are not supported; write the value out in full",
             b->file, event_line(ev), event_column(ev), (const char *)anchor);
  R2I2_CHECK(!tag || (ev->type == YAML_SCALAR_EVENT && strcmp((const char *)tag, STR_TAG) == 0),
             R2I2_CASE, "%s:%d:%d: YAML tags (%s) are not supported", b->file, event_line(ev),
             event_column(ev), (const char *)tag);
  return 0;
}

static int build_node(builder *b, yaml_event_t *ev, int depth, r2i2_node **out);

static int build_seq(builder *b, r2i2_node *seq, int depth)
{
  for (;;) {
    yaml_event_t ev;
    R2I2_CALL(next_event(b, &ev));
    if (ev.type == YAML_SEQUENCE_END_EVENT) {
      yaml_event_delete(&ev);
      return 0;
    }
    r2i2_node *item;
    R2I2_CALL(build_node(b, &ev, depth + 1, &item));
    R2I2_CALL(node_append(seq, NULL, 0, item));
  }
}

static int build_map(builder *b, r2i2_node *map, int depth)
{
  for (;;) {
    yaml_event_t ev;
    R2I2_CALL(next_event(b, &ev));
    if (ev.type == YAML_MAPPING_END_EVENT) {
      yaml_event_delete(&ev);
      return 0;
    }
    int line = event_line(&ev), column = event_column(&ev);
    int rc = 0;
    if (ev.type != YAML_SCALAR_EVENT)
      rc = r2i2_error_set(R2I2_CASE, __FILE__, __LINE__, __func__,
                          "%s:%d:%d: map keys must be plain scalars, not a %s", b->file, line,
                          column,
                          ev.type == YAML_ALIAS_EVENT          ? "YAML alias"
                          : ev.type == YAML_SEQUENCE_START_EVENT ? "sequence"
                                                               : "map");
    else
      rc = check_plain_node(b, &ev, ev.data.scalar.anchor, ev.data.scalar.tag);
    char *key = NULL;
    if (rc == 0) {
      key = dup_n((const char *)ev.data.scalar.value, ev.data.scalar.length);
      if (!key)
        rc = r2i2_error_set(R2I2_MEMORY, __FILE__, __LINE__, __func__, "out of memory");
    }
    yaml_event_delete(&ev);
    if (rc < 0)
      return r2i2_error_trace(rc, __FILE__, __LINE__, __func__);
    int first = map_index(map, key, strlen(key));
    if (first >= 0) {
      rc = r2i2_error_set(R2I2_CASE, __FILE__, __LINE__, __func__,
                          "%s:%d: duplicate key '%s' (first at line %d)", b->file, line, key,
                          map->key_lines[first]);
      free(key);
      return rc;
    }
    r2i2_node *item = NULL;
    rc = next_event(b, &ev);
    if (rc == 0)
      rc = build_node(b, &ev, depth + 1, &item);
    if (rc < 0) {
      free(key);
      return r2i2_error_trace(rc, __FILE__, __LINE__, __func__);
    }
    R2I2_CALL(node_append(map, key, line, item));
  }
}

/* Build the node that starts with ev; ev is deleted here in every case. */
static int build_node(builder *b, yaml_event_t *ev, int depth, r2i2_node **out)
{
  int rc = 0;
  int line = event_line(ev), column = event_column(ev);
  r2i2_node *node = NULL;
  *out = NULL;
  switch (ev->type) {
  case YAML_ALIAS_EVENT:
    rc = r2i2_error_set(R2I2_CASE, __FILE__, __LINE__, __func__,
                        "%s:%d:%d: YAML aliases (*%s) are not supported; write the value out "
                        "in full",
                        b->file, line, column, (const char *)ev->data.alias.anchor);
    break;
  case YAML_SCALAR_EVENT:
    R2I2_CALL_GOTO(rc, done,
                   check_plain_node(b, ev, ev->data.scalar.anchor, ev->data.scalar.tag));
    node = node_new(R2I2_NODE_SCALAR, line, column, b->file);
    if (node)
      node->text = dup_n((const char *)ev->data.scalar.value, ev->data.scalar.length);
    R2I2_CHECK_GOTO(rc, done, node && node->text, R2I2_MEMORY, "out of memory reading %s",
                    b->file);
    /* Quoted and block scalars are strings; so is anything tagged !!str. */
    node->quoted = ev->data.scalar.style != YAML_PLAIN_SCALAR_STYLE || ev->data.scalar.tag;
    break;
  case YAML_SEQUENCE_START_EVENT:
  case YAML_MAPPING_START_EVENT: {
    int is_map = ev->type == YAML_MAPPING_START_EVENT;
    R2I2_CALL_GOTO(rc, done,
                   check_plain_node(b, ev,
                                    is_map ? ev->data.mapping_start.anchor
                                           : ev->data.sequence_start.anchor,
                                    is_map ? ev->data.mapping_start.tag
                                           : ev->data.sequence_start.tag));
    R2I2_CHECK_GOTO(rc, done, depth < MAX_DEPTH, R2I2_CASE,
                    "%s:%d:%d: YAML nested more than %d levels deep", b->file, line, column,
                    MAX_DEPTH);
    node = node_new(is_map ? R2I2_NODE_MAP : R2I2_NODE_SEQ, line, column, b->file);
    R2I2_CHECK_GOTO(rc, done, node, R2I2_MEMORY, "out of memory reading %s", b->file);
    yaml_event_delete(ev);
    R2I2_CALL_GOTO(rc, done_deleted, is_map ? build_map(b, node, depth) : build_seq(b, node, depth));
    goto done_deleted;
  }
  default:
    rc = r2i2_error_set(R2I2_INTERNAL, __FILE__, __LINE__, __func__,
                        "%s:%d:%d: unexpected YAML event %d", b->file, line, column,
                        (int)ev->type);
    break;
  }
done:
  yaml_event_delete(ev);
done_deleted:
  if (rc < 0) {
    node_free(node);
    return rc;
  }
  *out = node;
  return 0;
}

/* Expect an event of this type and discard it. */
static int expect_event(builder *b, yaml_event_type_t type)
{
  yaml_event_t ev;
  R2I2_CALL(next_event(b, &ev));
  int line = event_line(&ev), column = event_column(&ev);
  yaml_event_type_t got = ev.type;
  yaml_event_delete(&ev);
  if (got == type)
    return 0;
  R2I2_CHECK(got != YAML_DOCUMENT_START_EVENT, R2I2_CASE,
             "%s:%d:%d: a second YAML document starts here; the file must hold one document",
             b->file, line, column);
  R2I2_FAIL(R2I2_INTERNAL, "%s:%d:%d: unexpected YAML event %d (expected %d)", b->file, line,
            column, (int)got, (int)type);
}

/* Parse len bytes of text into *root; an empty stream gives an empty map. */
static int parse_root(const char *text, size_t len, const char *file, r2i2_node **root)
{
  builder b = {.file = file};
  *root = NULL;
  R2I2_CHECK(yaml_parser_initialize(&b.parser), R2I2_MEMORY, "cannot create a YAML parser");
  yaml_parser_set_input_string(&b.parser, (const unsigned char *)text, len);
  int rc = 0;
  yaml_event_t ev;
  R2I2_CALL_GOTO(rc, done, expect_event(&b, YAML_STREAM_START_EVENT));
  R2I2_CALL_GOTO(rc, done, next_event(&b, &ev));
  if (ev.type == YAML_STREAM_END_EVENT) {
    yaml_event_delete(&ev);
    *root = node_new(R2I2_NODE_MAP, 1, 1, file);
    R2I2_CHECK_GOTO(rc, done, *root, R2I2_MEMORY, "out of memory reading %s", file);
    goto done;
  }
  yaml_event_delete(&ev); /* DOCUMENT_START */
  R2I2_CALL_GOTO(rc, done, next_event(&b, &ev));
  R2I2_CALL_GOTO(rc, done, build_node(&b, &ev, 0, root));
  R2I2_CALL_GOTO(rc, done, expect_event(&b, YAML_DOCUMENT_END_EVENT));
  R2I2_CALL_GOTO(rc, done, expect_event(&b, YAML_STREAM_END_EVENT));
done:
  yaml_parser_delete(&b.parser);
  if (rc < 0) {
    node_free(*root);
    *root = NULL;
  }
  return rc;
}

static int tree_new(const char *name, r2i2_tree **tree)
{
  *tree = calloc(1, sizeof **tree);
  R2I2_CHECK(*tree, R2I2_MEMORY, "out of memory");
  strcpy((*tree)->set_file, SET_FILE);
  (*tree)->file = dup_n(name, strlen(name));
  if (!(*tree)->file) {
    free(*tree);
    *tree = NULL;
    R2I2_FAIL(R2I2_MEMORY, "out of memory");
  }
  return 0;
}

static int tree_parse_n(const char *text, size_t len, const char *name, r2i2_tree **tree)
{
  R2I2_CHECK(tree, R2I2_INTERNAL, "r2i2_tree_parse: NULL result pointer");
  *tree = NULL;
  R2I2_CHECK(text, R2I2_INTERNAL, "r2i2_tree_parse: NULL text");
  r2i2_tree *t;
  R2I2_CALL(tree_new(name ? name : "<string>", &t));
  int rc = parse_root(text, len, t->file, &t->root);
  if (rc < 0) {
    r2i2_tree_destroy(&t);
    return r2i2_error_trace(rc, __FILE__, __LINE__, __func__);
  }
  *tree = t;
  return 0;
}

int r2i2_tree_parse(const char *text, const char *name, r2i2_tree **tree)
{
  return tree_parse_n(text, text ? strlen(text) : 0, name, tree);
}

int r2i2_tree_load(const char *path, r2i2_tree **tree)
{
  R2I2_CHECK(tree, R2I2_INTERNAL, "r2i2_tree_load: NULL result pointer");
  *tree = NULL;
  R2I2_CHECK(path, R2I2_USAGE, "no YAML file given");
  struct stat st; /* before opening: opening a FIFO would block until a writer comes */
  if (stat(path, &st) == 0 && !S_ISREG(st.st_mode))
    R2I2_FAIL(R2I2_CASE, "\"%s\" is not a regular file (a %s); expected a YAML file", path,
              S_ISFIFO(st.st_mode) ? "FIFO" : S_ISDIR(st.st_mode) ? "folder" : "device or socket");
  FILE *f = fopen(path, "rb");
  R2I2_CHECK(f, R2I2_MISSING, "cannot open \"%s\": %s", path, strerror(errno));
  size_t len = 0, cap = 4096;
  char *buf = malloc(cap);
  int rc = 0;
  R2I2_CHECK_GOTO(rc, done, buf, R2I2_MEMORY, "out of memory reading \"%s\"", path);
  for (;;) {
    len += fread(buf + len, 1, cap - len, f);
    if (len < cap)
      break;
    char *bigger = realloc(buf, 2 * cap);
    R2I2_CHECK_GOTO(rc, done, bigger, R2I2_MEMORY, "out of memory reading \"%s\"", path);
    buf = bigger;
    cap *= 2;
  }
  R2I2_CHECK_GOTO(rc, done, !ferror(f), R2I2_IO, "cannot read \"%s\": %s", path,
                  strerror(errno));
  R2I2_CALL_GOTO(rc, done, tree_parse_n(buf, len, path, tree));
done:
  free(buf);
  fclose(f);
  return rc;
}

void r2i2_tree_destroy(r2i2_tree **tree)
{
  if (!tree || !*tree)
    return;
  node_free((*tree)->root);
  free((*tree)->file);
  free(*tree);
  *tree = NULL;
}

r2i2_node *r2i2_tree_root(r2i2_tree *tree) { return tree ? tree->root : NULL; }

const char *r2i2_tree_file(const r2i2_tree *tree) { return tree ? tree->file : NULL; }

r2i2_node *r2i2_node_get(r2i2_node *map, const char *key)
{
  if (!key)
    return NULL;
  int i = map_index(map, key, strlen(key));
  if (i < 0)
    return NULL;
  map->items[i]->used = 1;
  return map->items[i];
}

/* ---- paths: name { '.' name | '[' index ']' }, the first segment may be an index ---- */

typedef struct {
  const char *name; /* NULL for an index */
  size_t len;
  int index;
  size_t end;       /* offset just past this segment in the path */
} path_segment;

/* Split path into segments; on failure *why says what is wrong. */
static int path_split(const char *path, path_segment *seg, int *n, const char **why)
{
  size_t i = 0;
  *n = 0;
  *why = NULL;
  if (path[0] == '\0') {
    *why = "the key is empty";
    return -1;
  }
  for (int first = 1; path[i] != '\0'; first = 0) {
    if (*n == MAX_SEGMENTS) {
      *why = "the key has too many parts";
      return -1;
    }
    path_segment *s = &seg[(*n)++];
    if (path[i] == '[') {
      size_t j = ++i;
      long index = 0;
      while (isdigit((unsigned char)path[i]) && i - j < 9)
        index = 10 * index + (path[i++] - '0');
      if (i == j || path[i] != ']') {
        *why = "an index must be a non-negative integer in brackets, as in stages[1]";
        return -1;
      }
      ++i;
      *s = (path_segment){NULL, 0, (int)index, i};
      continue;
    }
    if (!first) {
      if (path[i] != '.') {
        *why = "expected '.' or '[' after a key or index";
        return -1;
      }
      ++i;
    }
    size_t j = i;
    while (path[i] && !strchr(".[]=", path[i]) && !isspace((unsigned char)path[i]))
      ++i;
    if (i == j) {
      *why = path[i] == ']' ? "unmatched ']'"
             : isspace((unsigned char)path[i]) ? "a key cannot contain spaces"
                                               : "a key between dots is empty";
      return -1;
    }
    *s = (path_segment){path + j, i - j, 0, i};
  }
  return 0;
}

r2i2_node *r2i2_tree_find(r2i2_tree *tree, const char *path)
{
  path_segment seg[MAX_SEGMENTS];
  int n;
  const char *why;
  if (!tree || !path || path_split(path, seg, &n, &why) < 0)
    return NULL;
  r2i2_node *node = tree->root;
  for (int i = 0; i < n && node; ++i) {
    if (seg[i].name) {
      int k = map_index(node, seg[i].name, seg[i].len);
      if (k < 0)
        return NULL;
      node->items[k]->used = 1;
      node = node->items[k];
    } else {
      if (node->kind != R2I2_NODE_SEQ || seg[i].index >= node->n)
        return NULL;
      node = node->items[seg[i].index];
    }
  }
  return node;
}

/* Walk the path, stopping at the parent of the last segment. With create, missing map
 * keys are added; without, the walk only checks that the assignment can succeed. */
static int walk_to_parent(r2i2_tree *tree, const char *assignment, const char *key,
                          const path_segment *seg, int n, int create, r2i2_node **parent)
{
  r2i2_node *node = tree->root;
  for (int i = 0; i < n; ++i) {
    int last = i == n - 1;
    const char *want = seg[i].name ? "map" : "sequence";
    r2i2_node_kind kind = seg[i].name ? R2I2_NODE_MAP : R2I2_NODE_SEQ;
    if (i == 0)
      R2I2_CHECK(node->kind == kind, R2I2_USAGE,
                 "--set \"%s\": the document is a %s, so \"%.*s\" cannot name a part of it",
                 assignment, kind_name(node->kind), (int)seg[i].end, key);
    else
      R2I2_CHECK(node->kind == kind, R2I2_USAGE,
                 "--set \"%s\": \"%.*s\" is a %s, not a %s", assignment,
                 (int)seg[i - 1].end, key, kind_name(node->kind), want);
    if (last)
      break;
    if (seg[i].name) {
      int k = map_index(node, seg[i].name, seg[i].len);
      if (k >= 0) {
        node = node->items[k];
        continue;
      }
      /* Missing key: what follows must be keys too, created as maps. */
      for (int j = i + 1; j < n; ++j)
        R2I2_CHECK(seg[j].name, R2I2_USAGE,
                   "--set \"%s\": \"%.*s\" does not exist, so it has no item [%d]", assignment,
                   (int)seg[j - 1].end, key, seg[j].index);
      if (!create) {
        *parent = NULL;
        return 0;
      }
      r2i2_node *child = node_new(R2I2_NODE_MAP, 0, 0, tree->set_file);
      char *name = dup_n(seg[i].name, seg[i].len);
      if (!child || !name) {
        free(child);
        free(name);
        R2I2_FAIL(R2I2_MEMORY, "out of memory");
      }
      R2I2_CALL(node_append(node, name, 0, child));
      node = child;
    } else {
      R2I2_CHECK(seg[i].index < node->n, R2I2_USAGE,
                 "--set \"%s\": \"%.*s\" does not exist (the sequence has %d item%s)",
                 assignment, (int)seg[i].end, key, node->n, node->n == 1 ? "" : "s");
      node = node->items[seg[i].index];
    }
  }
  const path_segment *s = &seg[n - 1];
  if (!s->name)
    R2I2_CHECK(s->index < node->n, R2I2_USAGE,
               "--set \"%s\": \"%s\" does not exist (the sequence has %d item%s)", assignment,
               key, node->n, node->n == 1 ? "" : "s");
  *parent = node;
  return 0;
}

static char *trimmed_copy(const char *s, size_t len)
{
  while (len > 0 && isspace((unsigned char)*s))
    ++s, --len;
  while (len > 0 && isspace((unsigned char)s[len - 1]))
    --len;
  return dup_n(s, len);
}

/* Parse the value of an assignment as YAML; an empty value is an empty scalar. */
static int parse_value(r2i2_tree *tree, const char *assignment, const char *text,
                       r2i2_node **value)
{
  if (text[0] == '\0') {
    *value = node_new(R2I2_NODE_SCALAR, 0, 0, tree->set_file);
    if (*value)
      (*value)->text = dup_n("", 0);
    if (!*value || !(*value)->text) {
      node_free(*value);
      *value = NULL;
      R2I2_FAIL(R2I2_MEMORY, "out of memory");
    }
    return 0;
  }
  int rc = parse_root(text, strlen(text), tree->set_file, value);
  if (rc == R2I2_CASE) {
    char inner[MAX_MESSAGE];
    snprintf(inner, sizeof inner, "%s", r2i2_error_message());
    r2i2_error_clear();
    R2I2_FAIL(R2I2_USAGE, "--set \"%s\": the value is not valid YAML: %s", assignment, inner);
  }
  R2I2_CALL(rc);
  node_relocate(*value, tree->set_file);
  return 0;
}

int r2i2_tree_set(r2i2_tree *tree, const char *assignment)
{
  R2I2_CHECK(tree, R2I2_INTERNAL, "r2i2_tree_set: NULL tree");
  R2I2_CHECK(assignment, R2I2_USAGE, "--set needs KEY=VALUE");
  const char *eq = strchr(assignment, '=');
  R2I2_CHECK(eq, R2I2_USAGE, "--set \"%s\": expected KEY=VALUE, as in mesh.size_max=2 mm",
             assignment);
  int rc = 0;
  r2i2_node *value = NULL;
  char *key = trimmed_copy(assignment, (size_t)(eq - assignment));
  char *text = trimmed_copy(eq + 1, strlen(eq + 1));
  R2I2_CHECK_GOTO(rc, done, key && text, R2I2_MEMORY, "out of memory");
  R2I2_CHECK_GOTO(rc, done, key[0], R2I2_USAGE,
                  "--set \"%s\": the key before '=' is empty; expected KEY=VALUE, as in "
                  "mesh.size_max=2 mm", assignment);
  path_segment seg[MAX_SEGMENTS];
  int n;
  const char *why;
  R2I2_CHECK_GOTO(rc, done, path_split(key, seg, &n, &why) == 0, R2I2_USAGE,
                  "--set \"%s\": bad key \"%s\": %s", assignment, key, why);
  R2I2_CALL_GOTO(rc, done, parse_value(tree, assignment, text, &value));
  if (!tree->root) {
    tree->root = node_new(R2I2_NODE_MAP, 0, 0, tree->set_file);
    R2I2_CHECK_GOTO(rc, done, tree->root, R2I2_MEMORY, "out of memory");
  }
  r2i2_node *parent;
  R2I2_CALL_GOTO(rc, done, walk_to_parent(tree, assignment, key, seg, n, 0, &parent));
  R2I2_CALL_GOTO(rc, done, walk_to_parent(tree, assignment, key, seg, n, 1, &parent));
  const path_segment *last = &seg[n - 1];
  if (!last->name) {
    node_free(parent->items[last->index]);
    parent->items[last->index] = value;
  } else {
    int k = map_index(parent, last->name, last->len);
    if (k >= 0) {
      node_free(parent->items[k]);
      parent->items[k] = value;
    } else {
      char *name = dup_n(last->name, last->len);
      if (!name) {
        rc = r2i2_error_set(R2I2_MEMORY, __FILE__, __LINE__, __func__, "out of memory");
        goto done;
      }
      r2i2_node *item = value;
      value = NULL;
      R2I2_CALL_GOTO(rc, done, node_append(parent, name, 0, item));
    }
  }
  value = NULL;
done:
  node_free(value);
  free(key);
  free(text);
  return rc;
}

int r2i2_node_set_text(r2i2_tree *tree, r2i2_node *scalar, const char *text)
{
  R2I2_CHECK(scalar && text, R2I2_INTERNAL, "r2i2_node_set_text: NULL node or text");
  R2I2_CHECK(scalar->kind == R2I2_NODE_SCALAR, R2I2_INTERNAL,
             "%s:%d: cannot set the text of a %s", scalar->file ? scalar->file : "?",
             scalar->line, kind_name(scalar->kind));
  char *copy = dup_n(text, strlen(text));
  R2I2_CHECK(copy, R2I2_MEMORY, "out of memory");
  free(scalar->text);
  scalar->text = copy;
  scalar->quoted = 0;
  return 0;
}

/* ---- emitting ---- */

static int emit_event(yaml_emitter_t *em, yaml_event_t *ev, int made)
{
  R2I2_CHECK(made, R2I2_MEMORY, "out of memory writing YAML");
  R2I2_CHECK(yaml_emitter_emit(em, ev), em->error == YAML_MEMORY_ERROR ? R2I2_MEMORY : R2I2_IO,
             "cannot write YAML: %s", em->problem ? em->problem : "output error");
  return 0;
}

static int emit_scalar(yaml_emitter_t *em, const char *text, int quoted)
{
  yaml_event_t ev;
  /* Plain where YAML allows it (the emitter checks ": ", "#", leading indicators, ...);
   * a scalar that was quoted stays a quoted string. */
  int made = yaml_scalar_event_initialize(&ev, NULL, NULL, (yaml_char_t *)text,
                                          (int)strlen(text), !quoted, 1,
                                          quoted ? YAML_DOUBLE_QUOTED_SCALAR_STYLE
                                                 : YAML_ANY_SCALAR_STYLE);
  return emit_event(em, &ev, made);
}

static int emit_node(yaml_emitter_t *em, const r2i2_node *node)
{
  yaml_event_t ev;
  if (node->kind == R2I2_NODE_SCALAR)
    return emit_scalar(em, node->text, node->quoted);
  int is_map = node->kind == R2I2_NODE_MAP;
  R2I2_CALL(emit_event(em, &ev,
                       is_map ? yaml_mapping_start_event_initialize(&ev, NULL, NULL, 1,
                                                                    YAML_BLOCK_MAPPING_STYLE)
                              : yaml_sequence_start_event_initialize(
                                    &ev, NULL, NULL, 1, YAML_BLOCK_SEQUENCE_STYLE)));
  for (int i = 0; i < node->n; ++i) {
    if (is_map)
      R2I2_CALL(emit_scalar(em, node->keys[i], 0));
    R2I2_CALL(emit_node(em, node->items[i]));
  }
  return emit_event(em, &ev,
                    is_map ? yaml_mapping_end_event_initialize(&ev)
                           : yaml_sequence_end_event_initialize(&ev));
}

int r2i2_tree_emit(r2i2_tree *tree, FILE *out)
{
  R2I2_CHECK(tree && out, R2I2_INTERNAL, "r2i2_tree_emit: NULL tree or stream");
  yaml_emitter_t em;
  R2I2_CHECK(yaml_emitter_initialize(&em), R2I2_MEMORY, "cannot create a YAML emitter");
  yaml_emitter_set_output_file(&em, out);
  yaml_emitter_set_unicode(&em, 1);
  yaml_emitter_set_width(&em, -1);
  yaml_event_t ev;
  int rc = 0;
  R2I2_CALL_GOTO(rc, done,
                 emit_event(&em, &ev, yaml_stream_start_event_initialize(&ev, YAML_UTF8_ENCODING)));
  R2I2_CALL_GOTO(rc, done,
                 emit_event(&em, &ev, yaml_document_start_event_initialize(&ev, NULL, NULL, NULL, 1)));
  if (tree->root) {
    R2I2_CALL_GOTO(rc, done, emit_node(&em, tree->root));
  } else {
    R2I2_CALL_GOTO(rc, done, emit_event(&em, &ev, yaml_mapping_start_event_initialize(
                                                      &ev, NULL, NULL, 1, YAML_FLOW_MAPPING_STYLE)));
    R2I2_CALL_GOTO(rc, done, emit_event(&em, &ev, yaml_mapping_end_event_initialize(&ev)));
  }
  R2I2_CALL_GOTO(rc, done, emit_event(&em, &ev, yaml_document_end_event_initialize(&ev, 1)));
  R2I2_CALL_GOTO(rc, done, emit_event(&em, &ev, yaml_stream_end_event_initialize(&ev)));
  R2I2_CHECK_GOTO(rc, done, yaml_emitter_flush(&em), R2I2_IO, "cannot write YAML: %s",
                  em.problem ? em.problem : "output error");
done:
  yaml_emitter_delete(&em);
  return rc;
}
