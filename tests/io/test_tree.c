/* YAML trees: nodes keep kind, text, quoting, line and column; bad documents are refused
 * with the place and the reason; --set overrides create and replace nodes; emitting and
 * parsing again gives the same tree. */
#include <stdlib.h>

#include "check.h"
#include "io/tree.h"

static const char case_text[] =
    "# demo case\n"                            /* 1 */
    "name: demo\n"                             /* 2 */
    "mesh:\n"                                  /* 3 */
    "  size_max: 2 mm\n"                       /* 4 */
    "  order: 2\n"                             /* 5 */
    "stages:\n"                                /* 6 */
    "  - duration: 5 s\n"                      /* 7 */
    "    power: 12 W\n"                        /* 8 */
    "  - {duration: 3 s, power: \"0 W\"}\n"    /* 9 */
    "heaters: [a, 'b: c']\n"                   /* 10 */
    "note: |\n"                                /* 11 */
    "  two lines\n"                            /* 12 */
    "  of text\n"                              /* 13 */
    "empty:\n"                                 /* 14 */
    "tagged: !!str 3\n";                       /* 15 */

static int is_scalar(const r2i2_node *node, const char *text, int quoted, int line, int column)
{
  return node && node->kind == R2I2_NODE_SCALAR && strcmp(node->text, text) == 0 &&
         node->quoted == quoted && node->line == line && node->column == column;
}

static void check_parse(void)
{
  r2i2_tree *tree = NULL;
  CHECK_OK(r2i2_tree_parse(case_text, "demo.yaml", &tree));
  r2i2_node *root = r2i2_tree_root(tree);
  CHECK(root && root->kind == R2I2_NODE_MAP && root->n == 7);
  CHECK(strcmp(r2i2_tree_file(tree), "demo.yaml") == 0);
  CHECK(root && strcmp(root->file, "demo.yaml") == 0);
  if (!root || root->n != 7) {
    r2i2_tree_destroy(&tree);
    return;
  }
  static const char *const keys[] = {"name", "mesh", "stages", "heaters",
                                     "note", "empty", "tagged"};
  static const int key_lines[] = {2, 3, 6, 10, 11, 14, 15};
  for (int i = 0; i < 7; ++i)
    CHECK(strcmp(root->keys[i], keys[i]) == 0 && root->key_lines[i] == key_lines[i]);

  CHECK(is_scalar(r2i2_node_get(root, "name"), "demo", 0, 2, 7));
  r2i2_node *mesh = r2i2_node_get(root, "mesh");
  CHECK(mesh && mesh->kind == R2I2_NODE_MAP && mesh->n == 2 && mesh->line == 4 &&
        mesh->column == 3);
  CHECK(is_scalar(r2i2_node_get(mesh, "size_max"), "2 mm", 0, 4, 13));
  CHECK(is_scalar(r2i2_node_get(mesh, "order"), "2", 0, 5, 10));
  r2i2_node *stages = r2i2_node_get(root, "stages");
  CHECK(stages && stages->kind == R2I2_NODE_SEQ && stages->n == 2);
  if (stages && stages->n == 2) {
    r2i2_node *s0 = stages->items[0], *s1 = stages->items[1];
    CHECK(s0->kind == R2I2_NODE_MAP && s0->line == 7 && s0->column == 5);
    CHECK(is_scalar(r2i2_node_get(s0, "power"), "12 W", 0, 8, 12));
    CHECK(s1->kind == R2I2_NODE_MAP && s1->line == 9 && s1->column == 5);
    CHECK(is_scalar(r2i2_node_get(s1, "duration"), "3 s", 0, 9, 16));
    CHECK(is_scalar(r2i2_node_get(s1, "power"), "0 W", 1, 9, 28));
  }
  r2i2_node *heaters = r2i2_node_get(root, "heaters");
  CHECK(heaters && heaters->kind == R2I2_NODE_SEQ && heaters->n == 2 && heaters->line == 10 &&
        heaters->column == 10);
  if (heaters && heaters->n == 2) {
    CHECK(is_scalar(heaters->items[0], "a", 0, 10, 11));
    CHECK(is_scalar(heaters->items[1], "b: c", 1, 10, 14));
  }
  CHECK(is_scalar(r2i2_node_get(root, "note"), "two lines\nof text\n", 1, 11, 7));
  r2i2_node *empty = r2i2_node_get(root, "empty");
  CHECK(empty && empty->kind == R2I2_NODE_SCALAR && empty->text[0] == '\0' && !empty->quoted &&
        empty->line == 14);
  CHECK(is_scalar(r2i2_node_get(root, "tagged"), "3", 1, 15, 9));
  r2i2_tree_destroy(&tree);
  CHECK(tree == NULL);
  r2i2_tree_destroy(&tree);
  r2i2_tree_destroy(NULL);

  /* An empty document is an empty map, so overrides still have somewhere to go. */
  CHECK_OK(r2i2_tree_parse("# nothing\n", "empty.yaml", &tree));
  root = r2i2_tree_root(tree);
  CHECK(root && root->kind == R2I2_NODE_MAP && root->n == 0);
  r2i2_tree_destroy(&tree);
}

static void check_used(void)
{
  r2i2_tree *tree = NULL;
  CHECK_OK(r2i2_tree_parse(case_text, "demo.yaml", &tree));
  r2i2_node *root = r2i2_tree_root(tree);
  for (int i = 0; i < root->n; ++i)
    CHECK(root->items[i]->used == 0);
  r2i2_node *mesh = r2i2_node_get(root, "mesh");
  CHECK(mesh && mesh->used == 1);
  CHECK(r2i2_node_get(root, "absent") == NULL);
  CHECK(r2i2_node_get(NULL, "mesh") == NULL);
  CHECK(r2i2_node_get(root, NULL) == NULL);
  CHECK(r2i2_node_get(r2i2_node_get(root, "heaters"), "a") == NULL); /* not a map */
  int used = 0;
  for (int i = 0; i < root->n; ++i)
    used += root->items[i]->used;
  CHECK(used == 2); /* mesh and heaters, nothing else */
  CHECK(mesh && mesh->items[0]->used == 0 && mesh->items[1]->used == 0);
  /* find is a reader too: it marks the nodes on its path, and only those */
  r2i2_node *order = r2i2_tree_find(tree, "mesh.order");
  CHECK(order && order->used == 1 && mesh && mesh->items[0]->used == 0);
  r2i2_tree_destroy(&tree);
}

static void check_errors(void)
{
  r2i2_tree *tree = NULL;
  CHECK_FAILS(r2i2_tree_parse("a: 1\nmesh: x\nb: 2\nmesh: y\n", "dup.yaml", &tree), R2I2_CASE,
              "dup.yaml:4: duplicate key 'mesh' (first at line 2)");
  CHECK(tree == NULL);
  CHECK_FAILS(r2i2_tree_parse("outer:\n  k: 1\n  k: 2\n", "dup.yaml", &tree), R2I2_CASE,
              "dup.yaml:3: duplicate key 'k' (first at line 2)");
  CHECK_FAILS(r2i2_tree_parse("base: &b 3\nother: *b\n", "x.yaml", &tree), R2I2_CASE,
              "x.yaml:1:7: YAML anchors (&b) are not supported");
  CHECK_FAILS(r2i2_tree_parse("a: 1\nother: *b\n", "x.yaml", &tree), R2I2_CASE,
              "x.yaml:2:8: YAML aliases (*b) are not supported");
  CHECK_FAILS(r2i2_tree_parse("a: b: c\n", "bad.yaml", &tree), R2I2_CASE,
              "bad.yaml:1:5: mapping values are not allowed in this context");
  CHECK_FAILS(r2i2_tree_parse("a: [1, 2\nb: 3\n", "bad.yaml", &tree), R2I2_CASE,
              "bad.yaml:2:2: did not find expected ',' or ']' (while parsing a flow sequence "
              "at line 1)");
  CHECK_FAILS(r2i2_tree_parse("a: 1\n---\nb: 2\n", "multi.yaml", &tree), R2I2_CASE,
              "multi.yaml:2:1: a second YAML document starts here");
  CHECK_FAILS(r2i2_tree_parse("? [a]\n: 1\n", "key.yaml", &tree), R2I2_CASE,
              "key.yaml:1:3: map keys must be plain scalars, not a sequence");
  CHECK_FAILS(r2i2_tree_parse("a: !foo 3\n", "tag.yaml", &tree), R2I2_CASE,
              "tag.yaml:1:4: YAML tags (!foo) are not supported");
  CHECK_FAILS(r2i2_tree_parse("a: \xff\n", "utf.yaml", &tree), R2I2_CASE,
              "utf.yaml: invalid leading UTF-8 octet at byte 3");
  CHECK_FAILS(r2i2_tree_load("/nonexistent/case.yaml", &tree), R2I2_MISSING,
              "cannot open \"/nonexistent/case.yaml\": No such file or directory");
  CHECK(tree == NULL);
}

static void check_load(void)
{
  const char *path = "test_tree_load.yaml";
  FILE *f = fopen(path, "w");
  CHECK(f != NULL);
  if (!f)
    return;
  fputs(case_text, f);
  fclose(f);
  r2i2_tree *tree = NULL;
  CHECK_OK(r2i2_tree_load(path, &tree));
  r2i2_node *size = r2i2_tree_find(tree, "mesh.size_max");
  CHECK(is_scalar(size, "2 mm", 0, 4, 13) && strcmp(size->file, path) == 0);
  r2i2_tree_destroy(&tree);

  f = fopen(path, "w");
  fputs("a: 1\nb: [\n", f);
  fclose(f);
  CHECK_FAILS(r2i2_tree_load(path, &tree), R2I2_CASE, "test_tree_load.yaml:3:1: ");
  remove(path);
}

static void check_find(void)
{
  r2i2_tree *tree = NULL;
  CHECK_OK(r2i2_tree_parse(case_text, "demo.yaml", &tree));
  CHECK(is_scalar(r2i2_tree_find(tree, "stages[1].duration"), "3 s", 0, 9, 16));
  CHECK(is_scalar(r2i2_tree_find(tree, "heaters[1]"), "b: c", 1, 10, 14));
  CHECK(r2i2_tree_find(tree, "stages")->kind == R2I2_NODE_SEQ);
  CHECK(r2i2_tree_find(tree, "mesh.nope") == NULL);
  CHECK(r2i2_tree_find(tree, "stages[2]") == NULL);
  CHECK(r2i2_tree_find(tree, "stages[") == NULL);
  CHECK(r2i2_tree_find(tree, "name.x") == NULL);
  CHECK(r2i2_tree_find(tree, "mesh[0]") == NULL);
  CHECK(r2i2_tree_find(tree, "") == NULL);
  CHECK(r2i2_tree_find(NULL, "mesh") == NULL);
  r2i2_tree_destroy(&tree);
}

static void check_set(void)
{
  r2i2_tree *tree = NULL;
  CHECK_OK(r2i2_tree_parse(case_text, "demo.yaml", &tree));
  r2i2_node *root = r2i2_tree_root(tree);
  int n0 = root->n;

  /* replace a scalar */
  CHECK_OK(r2i2_tree_set(tree, "mesh.size_max=1.5 mm"));
  r2i2_node *size = r2i2_tree_find(tree, "mesh.size_max");
  CHECK(is_scalar(size, "1.5 mm", 0, 0, 0) && strcmp(size->file, "--set") == 0);
  CHECK(r2i2_tree_find(tree, "mesh")->n == 2);
  /* add a key to an existing map, with blanks around '=' */
  CHECK_OK(r2i2_tree_set(tree, " mesh.algorithm = delaunay "));
  CHECK(is_scalar(r2i2_tree_find(tree, "mesh.algorithm"), "delaunay", 0, 0, 0));
  CHECK(r2i2_tree_find(tree, "mesh")->n == 3);
  /* replace inside a sequence item, and a whole item */
  CHECK_OK(r2i2_tree_set(tree, "stages[1].power=7 W"));
  CHECK(is_scalar(r2i2_tree_find(tree, "stages[1].power"), "7 W", 0, 0, 0));
  CHECK_OK(r2i2_tree_set(tree, "heaters[0]='quoted'"));
  CHECK(is_scalar(r2i2_tree_find(tree, "heaters[0]"), "quoted", 1, 0, 0));
  /* a flow sequence value becomes a SEQ */
  CHECK_OK(r2i2_tree_set(tree, "mesh.sizes=[1 mm, 2 mm]"));
  r2i2_node *sizes = r2i2_tree_find(tree, "mesh.sizes");
  CHECK(sizes && sizes->kind == R2I2_NODE_SEQ && sizes->n == 2 && sizes->line == 0);
  CHECK(is_scalar(r2i2_tree_find(tree, "mesh.sizes[1]"), "2 mm", 0, 0, 0));
  /* missing maps are created, deeply */
  CHECK_OK(r2i2_tree_set(tree, "geometry.heaters=[{shape: {width: 1 mm}}]"));
  CHECK_OK(r2i2_tree_set(tree, "geometry.heaters[0].shape.width=3 mm"));
  CHECK(is_scalar(r2i2_tree_find(tree, "geometry.heaters[0].shape.width"), "3 mm", 0, 0, 0));
  CHECK_OK(r2i2_tree_set(tree, "new.deep.key=5"));
  r2i2_node *deep = r2i2_tree_find(tree, "new.deep");
  CHECK(deep && deep->kind == R2I2_NODE_MAP && deep->n == 1 && strcmp(deep->file, "--set") == 0);
  CHECK(is_scalar(r2i2_tree_find(tree, "new.deep.key"), "5", 0, 0, 0));
  CHECK_OK(r2i2_tree_set(tree, "name="));
  CHECK(is_scalar(r2i2_tree_find(tree, "name"), "", 0, 0, 0));
  CHECK(root->n == n0 + 2); /* geometry and new */

  /* malformed assignments */
  CHECK_FAILS(r2i2_tree_set(tree, "novalue"), R2I2_USAGE,
              "--set \"novalue\": expected KEY=VALUE");
  CHECK_FAILS(r2i2_tree_set(tree, " =3"), R2I2_USAGE,
              "--set \" =3\": the key before '=' is empty");
  CHECK_FAILS(r2i2_tree_set(tree, "stages[x].power=1 W"), R2I2_USAGE,
              "--set \"stages[x].power=1 W\": bad key \"stages[x].power\": an index must be");
  CHECK_FAILS(r2i2_tree_set(tree, "stages[-1].power=1 W"), R2I2_USAGE, "an index must be");
  CHECK_FAILS(r2i2_tree_set(tree, "stages[1.power=1 W"), R2I2_USAGE, "an index must be");
  CHECK_FAILS(r2i2_tree_set(tree, "mesh..size=1"), R2I2_USAGE,
              "bad key \"mesh..size\": a key between dots is empty");
  CHECK_FAILS(r2i2_tree_set(tree, "mesh.size_max.x=1"), R2I2_USAGE,
              "\"mesh.size_max\" is a scalar, not a map");
  CHECK_FAILS(r2i2_tree_set(tree, "name[0]=x"), R2I2_USAGE,
              "\"name\" is a scalar, not a sequence");
  CHECK_FAILS(r2i2_tree_set(tree, "stages[5].power=1 W"), R2I2_USAGE,
              "\"stages[5]\" does not exist (the sequence has 2 items)");
  CHECK_FAILS(r2i2_tree_set(tree, "heaters[2]=c"), R2I2_USAGE,
              "\"heaters[2]\" does not exist (the sequence has 2 items)");
  CHECK_FAILS(r2i2_tree_set(tree, "zzz.list[0].x=1"), R2I2_USAGE,
              "--set \"zzz.list[0].x=1\": \"zzz.list\" does not exist, so it has no item [0]");
  CHECK(r2i2_tree_find(tree, "zzz") == NULL); /* a refused override changes nothing */
  CHECK_FAILS(r2i2_tree_set(tree, "mesh.sizes=[1 mm, 2 mm"), R2I2_USAGE,
              "--set \"mesh.sizes=[1 mm, 2 mm\": the value is not valid YAML: --set:2:1: did not find expected");
  CHECK(r2i2_tree_find(tree, "mesh.sizes")->n == 2);
  CHECK(root->n == n0 + 2);
  r2i2_tree_destroy(&tree);

  /* an override can name the whole document only as a map */
  CHECK_OK(r2i2_tree_parse("[1, 2]\n", "seq.yaml", &tree));
  CHECK_FAILS(r2i2_tree_set(tree, "a=1"), R2I2_USAGE, "the document is a sequence");
  CHECK_OK(r2i2_tree_set(tree, "[1]=3"));
  CHECK(is_scalar(r2i2_tree_find(tree, "[1]"), "3", 0, 0, 0));
  r2i2_tree_destroy(&tree);
}

/* Same kind, text, quoting and keys, recursively. */
static int same_tree(const r2i2_node *a, const r2i2_node *b)
{
  if (!a || !b || a->kind != b->kind || a->n != b->n)
    return 0;
  if (a->kind == R2I2_NODE_SCALAR)
    return strcmp(a->text, b->text) == 0 && a->quoted == b->quoted;
  for (int i = 0; i < a->n; ++i) {
    if (a->kind == R2I2_NODE_MAP && strcmp(a->keys[i], b->keys[i]) != 0)
      return 0;
    if (!same_tree(a->items[i], b->items[i]))
      return 0;
  }
  return 1;
}

/* Emit the tree and return the text (caller frees). */
static char *emit_to_string(r2i2_tree *tree)
{
  FILE *f = tmpfile();
  if (!f)
    return NULL;
  CHECK_OK(r2i2_tree_emit(tree, f));
  long len = ftell(f);
  rewind(f);
  char *text = calloc((size_t)(len > 0 ? len : 0) + 1, 1);
  if (text && len > 0 && fread(text, 1, (size_t)len, f) != (size_t)len)
    text[0] = '\0';
  fclose(f);
  return text;
}

static void check_emit(void)
{
  static const char tricky[] =
      "plain: 2 mm\n"
      "colon: \"a: b\"\n"
      "hash: \"# not a comment\"\n"
      "dash: \"- x\"\n"
      "empty_quoted: \"\"\n"
      "empty_plain:\n"
      "bool_like: yes\n"
      "multi: \"line1\\nline2\"\n"
      "spaces: \"  padded  \"\n"
      "unicode: 25 \xc2\xb5m\n"
      "\"key with: colon\": 1\n"
      "\"\": empty key\n"
      "list: [1, \"two\", {x: 3}, [], {}]\n"
      "nested:\n"
      "  deeper:\n"
      "    - a\n"
      "    - b\n";
  r2i2_tree *tree = NULL, *back = NULL, *again = NULL;
  CHECK_OK(r2i2_tree_parse(case_text, "demo.yaml", &tree));
  CHECK_OK(r2i2_tree_set(tree, "stages[0].power=[1 W, 2 W]"));
  char *text = emit_to_string(tree);
  CHECK(text != NULL);
  CHECK_OK(r2i2_tree_parse(text ? text : "", "emitted.yaml", &back));
  CHECK(same_tree(r2i2_tree_root(tree), r2i2_tree_root(back)));
  r2i2_tree_destroy(&back);
  free(text);
  r2i2_tree_destroy(&tree);

  CHECK_OK(r2i2_tree_parse(tricky, "tricky.yaml", &tree));
  text = emit_to_string(tree);
  CHECK_OK(r2i2_tree_parse(text ? text : "", "emitted.yaml", &back));
  CHECK(same_tree(r2i2_tree_root(tree), r2i2_tree_root(back)));
  /* Emitting the re-read tree gives the same text: the output is a fixed point. */
  char *text2 = emit_to_string(back);
  CHECK(text && text2 && strcmp(text, text2) == 0);
  free(text);
  free(text2);
  r2i2_tree_destroy(&back);

  /* A plain scalar given text that YAML would misread is quoted on output. */
  static const char *const needs_quotes[] = {"x: y", "#z", "- a", "[b", "{c", "*d", "&e",
                                             "!f", "%g", "@h", "'i", "\"j", ""};
  r2i2_node *plain = r2i2_tree_find(tree, "plain");
  for (size_t i = 0; i < sizeof needs_quotes / sizeof needs_quotes[0]; ++i) {
    CHECK_OK(r2i2_node_set_text(tree, plain, needs_quotes[i]));
    text = emit_to_string(tree);
    CHECK_OK(r2i2_tree_parse(text ? text : "", "emitted.yaml", &again));
    r2i2_node *got = r2i2_tree_find(again, "plain");
    CHECK(got && got->kind == R2I2_NODE_SCALAR && strcmp(got->text, needs_quotes[i]) == 0);
    if (!got || strcmp(got->text, needs_quotes[i]) != 0)
      fprintf(stderr, "emitted:\n%s\n", text ? text : "(null)");
    r2i2_tree_destroy(&again);
    free(text);
  }
  CHECK_FAILS(r2i2_node_set_text(tree, r2i2_tree_find(tree, "list"), "x"), R2I2_INTERNAL,
              "cannot set the text of a sequence");
  r2i2_tree_destroy(&tree);
}

int main(void)
{
  check_parse();
  check_used();
  check_errors();
  check_load();
  check_find();
  check_set();
  check_emit();
  return check_result("test_io_tree");
}
