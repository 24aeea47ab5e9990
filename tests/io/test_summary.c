/* summary.json: dotted paths nest, numbers carry units, non-finite values become null
 * with a note, keys keep insertion order, the file parses back with cJSON. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "io/summary.h"

static char *read_all(const char *path)
{
  FILE *fp = fopen(path, "rb");
  if (!fp)
    return NULL;
  fseek(fp, 0, SEEK_END);
  long n = ftell(fp);
  fseek(fp, 0, SEEK_SET);
  char *buf = malloc((size_t)n + 1);
  if (buf) {
    size_t got = fread(buf, 1, (size_t)n, fp);
    buf[got] = '\0';
  }
  fclose(fp);
  return buf;
}

static const cJSON *at(const cJSON *o, const char *a, const char *b, const char *c)
{
  const cJSON *x = cJSON_GetObjectItemCaseSensitive(o, a);
  if (x && b)
    x = cJSON_GetObjectItemCaseSensitive(x, b);
  if (x && c)
    x = cJSON_GetObjectItemCaseSensitive(x, c);
  return x;
}

int main(void)
{
  const char *file = "test_summary.json";
  remove(file);
  r2i2_summary *s = NULL;
  CHECK_OK(r2i2_summary_create(&s));
  CHECK_OK(r2i2_summary_number(s, "stages.heat.peak_temperature", 452.385, "K"));
  CHECK_OK(r2i2_summary_number(s, "stages.heat.duration", 2.5e-3, "s"));
  CHECK_OK(r2i2_summary_number(s, "stages.cool.min_temperature", NAN, "K"));
  CHECK_OK(r2i2_summary_number(s, "stages.cool.rate", -INFINITY, "K/s"));
  CHECK_OK(r2i2_summary_string(s, "case.name", "pillow \"A\""));
  CHECK_OK(r2i2_summary_int(s, "mesh.nodes", 123456789L));
  CHECK_OK(r2i2_summary_bool(s, "converged", 1));
  const double arr[3] = {1.25, NAN, -3.5e-7};
  CHECK_OK(r2i2_summary_array(s, "stages.heat.profile", 3, arr, "W"));
  CHECK_OK(r2i2_summary_number(s, "efficiency", 0.8125, NULL));
  /* Setting a value again replaces it in place. */
  CHECK_OK(r2i2_summary_number(s, "stages.heat.duration", 3.75e-3, "s"));

  CHECK_FAILS(r2i2_summary_number(s, "stages.heat.peak_temperature.max", 1, "K"),
              R2I2_INTERNAL, "'peak_temperature' already holds a value");
  CHECK_FAILS(r2i2_summary_number(s, "stages.heat", 1, "K"), R2I2_INTERNAL,
              "already a group of results");
  CHECK_FAILS(r2i2_summary_number(s, "stages..heat", 1, "K"), R2I2_INTERNAL, "empty part");
  CHECK_FAILS(r2i2_summary_number(s, "stages.", 1, "K"), R2I2_INTERNAL, "empty part");
  CHECK_FAILS(r2i2_summary_write(s, "no_such_dir/summary.json"), R2I2_IO,
              "no_such_dir/summary.json.tmp");

  /* Leaves read back from the summary being written: the replaced value, null as NAN,
   * counts and flags as numbers, arrays with their length, strings; groups and missing
   * paths are not leaves. */
  double v = 0, a[2] = {0, 0};
  int n = 0;
  const char *text0 = NULL;
  CHECK(r2i2_summary_get_number(s, "stages.heat.duration", &v) == 1 && v == 3.75e-3);
  CHECK(r2i2_summary_get_number(s, "stages.cool.min_temperature", &v) == 1 && isnan(v));
  CHECK(r2i2_summary_get_number(s, "mesh.nodes", &v) == 1 && v == 123456789.0);
  CHECK(r2i2_summary_get_number(s, "converged", &v) == 1 && v == 1.0);
  CHECK(r2i2_summary_get_number(s, "stages.heat", &v) == 0);
  CHECK(r2i2_summary_get_number(s, "stages.heat.power", &v) == 0);
  CHECK(r2i2_summary_get_number(s, "case.name", &v) == 0);
  CHECK(r2i2_summary_get_number(s, "stages.heat.duration.value", &v) == 0);
  CHECK(r2i2_summary_get_array(s, "stages.heat.profile", 2, a, &n) == 1 && n == 3 && a[0] == 1.25 && isnan(a[1]));
  CHECK(r2i2_summary_get_array(s, "stages.heat.duration", 2, a, &n) == 0);
  CHECK(r2i2_summary_get_string(s, "case.name", &text0) == 1 && strcmp(text0, "pillow \"A\"") == 0);
  CHECK(r2i2_summary_get_string(s, "mesh.nodes", &text0) == 0);

  CHECK_OK(r2i2_summary_write(s, file));
  r2i2_summary_destroy(&s);
  CHECK(s == NULL);
  r2i2_summary_destroy(&s); /* NULL is accepted */

  char *text = read_all(file);
  CHECK(text != NULL);
  FILE *tmp = fopen("test_summary.json.tmp", "r");
  CHECK(tmp == NULL); /* renamed, not left behind */
  if (tmp)
    fclose(tmp);
  cJSON *root = text ? cJSON_Parse(text) : NULL;
  CHECK(root != NULL);
  if (root) {
    /* 452.385 and 3.75e-3 must come back exactly: cJSON prints 17 digits when needed. */
    const cJSON *pt = at(root, "stages", "heat", "peak_temperature");
    CHECK(cJSON_GetNumberValue(cJSON_GetObjectItem(pt, "value")) == 452.385);
    CHECK(strcmp(cJSON_GetStringValue(cJSON_GetObjectItem(pt, "unit")), "K") == 0);
    const cJSON *du = at(root, "stages", "heat", "duration");
    CHECK(cJSON_GetNumberValue(cJSON_GetObjectItem(du, "value")) == 3.75e-3);
    const cJSON *mt = at(root, "stages", "cool", "min_temperature");
    CHECK(cJSON_IsNull(cJSON_GetObjectItem(mt, "value")));
    CHECK(strcmp(cJSON_GetStringValue(cJSON_GetObjectItem(mt, "note")), "not finite") == 0);
    CHECK(strcmp(cJSON_GetStringValue(cJSON_GetObjectItem(mt, "unit")), "K") == 0);
    CHECK(cJSON_IsNull(cJSON_GetObjectItem(at(root, "stages", "cool", "rate"), "value")));
    CHECK(strcmp(cJSON_GetStringValue(at(root, "case", "name", NULL)), "pillow \"A\"") == 0);
    CHECK(cJSON_GetNumberValue(at(root, "mesh", "nodes", NULL)) == 123456789.0);
    CHECK(cJSON_IsTrue(at(root, "converged", NULL, NULL)));
    const cJSON *pr = at(root, "stages", "heat", "profile");
    const cJSON *pv = cJSON_GetObjectItem(pr, "value");
    CHECK(cJSON_GetArraySize(pv) == 3);
    CHECK(cJSON_GetNumberValue(cJSON_GetArrayItem(pv, 0)) == 1.25);
    CHECK(cJSON_IsNull(cJSON_GetArrayItem(pv, 1)));
    CHECK(cJSON_GetNumberValue(cJSON_GetArrayItem(pv, 2)) == -3.5e-7);
    CHECK(strcmp(cJSON_GetStringValue(cJSON_GetObjectItem(pr, "unit")), "W") == 0);
    CHECK(cJSON_GetObjectItem(pr, "note") != NULL);
    CHECK(strcmp(cJSON_GetStringValue(cJSON_GetObjectItem(at(root, "efficiency", NULL, NULL),
                                                          "unit")),
                 "1") == 0);

    /* Insertion order: top-level keys, and the order inside stages.heat (duration keeps
     * its first place after being replaced). */
    const char *top[] = {"stages", "case", "mesh", "converged", "efficiency"};
    int i = 0;
    for (const cJSON *c = root->child; c; c = c->next, ++i)
      CHECK(i < 5 && strcmp(c->string, top[i]) == 0);
    CHECK(i == 5);
    const char *heat[] = {"peak_temperature", "duration", "profile"};
    i = 0;
    for (const cJSON *c = at(root, "stages", "heat", NULL)->child; c; c = c->next, ++i)
      CHECK(i < 3 && strcmp(c->string, heat[i]) == 0);
    CHECK(i == 3);
    cJSON_Delete(root);
  }
  free(text);
  CHECK(strlen(r2i2_summary_cjson_version()) >= 5); /* "1.7.15" */
  remove(file);
  return check_result("test_io_summary");
}
