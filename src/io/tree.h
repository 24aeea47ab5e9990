/* r2i2 — a YAML document as a tree of nodes that remember file, line and column,
 * so every validation error can point at the place the user wrote. Wraps libyaml. */
#ifndef R2I2_IO_TREE_H
#define R2I2_IO_TREE_H

#include <stdio.h>

typedef enum { R2I2_NODE_SCALAR, R2I2_NODE_SEQ, R2I2_NODE_MAP } r2i2_node_kind;

typedef struct r2i2_node r2i2_node;
struct r2i2_node {
  r2i2_node_kind kind;
  int line;               /* 1-based, in file */
  int column;             /* 1-based */
  const char *file;       /* owned by the tree */
  char *text;             /* SCALAR: the value as written (NUL-terminated) */
  int quoted;             /* SCALAR: written in quotes (always a string) */
  int n;                  /* SEQ and MAP: number of items */
  char **keys;            /* MAP: keys[i] */
  int *key_lines;         /* MAP: line of keys[i] */
  r2i2_node **items;      /* SEQ and MAP: items[i] */
  int used;               /* set by readers; unread MAP keys are "unknown keys" */
};

typedef struct r2i2_tree r2i2_tree;

/* Load a file. Missing file: R2I2_MISSING; YAML syntax error: R2I2_CASE with
 * "FILE:LINE:COL: <libyaml problem>". Anchors/aliases are rejected (R2I2_CASE). */
int r2i2_tree_load(const char *path, r2i2_tree **tree);
/* Parse text; name is used in messages in place of a file name. */
int r2i2_tree_parse(const char *text, const char *name, r2i2_tree **tree);
void r2i2_tree_destroy(r2i2_tree **tree);

r2i2_node *r2i2_tree_root(r2i2_tree *tree);
const char *r2i2_tree_file(const r2i2_tree *tree);

/* MAP lookup; NULL if absent or map is not a MAP. Marks the key as used. */
r2i2_node *r2i2_node_get(r2i2_node *map, const char *key);

/* Apply an override "a.b[2].c=value": the value is parsed as YAML (so "[1, 2]" is a
 * sequence); missing map keys are created, a missing sequence index is an error
 * (R2I2_USAGE naming the path). Overridden nodes report file "--set" and line 0. */
int r2i2_tree_set(r2i2_tree *tree, const char *assignment);

/* Look up a node by a path of the same form ("stages[1].duration"); NULL if absent. */
r2i2_node *r2i2_tree_find(r2i2_tree *tree, const char *path);

/* Replace a scalar's text (used to write resolved SI values). */
int r2i2_node_set_text(r2i2_tree *tree, r2i2_node *scalar, const char *text);

/* Emit as YAML (block style, strings quoted where YAML needs it). */
int r2i2_tree_emit(r2i2_tree *tree, FILE *out);

#endif
