/* Named fields: publish once, update in place, read by name, location and components. */
#include "check.h"
#include "scene/store.h"

int main(void)
{
  r2i2_store *s = NULL;
  CHECK_OK(r2i2_store_create(5, 3, &s));
  double *T = NULL, *again = NULL, *u = NULL;
  CHECK_OK(r2i2_store_publish(s, "temperature", R2I2_ON_NODES, 1, &T));
  for (int i = 0; i < 5; ++i) {
    CHECK(T[i] == 0.0);
    T[i] = 296.15 + 2.385 * i;
  }
  CHECK_OK(r2i2_store_publish(s, "temperature", R2I2_ON_NODES, 1, &again));
  CHECK(again == T);
  CHECK(r2i2_store_get(s, "temperature", R2I2_ON_NODES, 1)[4] == 296.15 + 2.385 * 4);
  CHECK(r2i2_store_get(s, "temperature", R2I2_ON_CELLS, 1) == NULL);
  CHECK(r2i2_store_get(s, "displacement", R2I2_ON_NODES, 3) == NULL);
  CHECK_OK(r2i2_store_publish(s, "displacement", R2I2_ON_NODES, 3, &u));
  u[14] = 1.5;
  CHECK(r2i2_store_count(s) == 2);
  CHECK(strcmp(r2i2_store_name(s, 1), "displacement") == 0);
  CHECK_FAILS(r2i2_store_publish(s, "temperature", R2I2_ON_CELLS, 1, &again), R2I2_INTERNAL,
              "field 'temperature' published as nodes x 1 and again as cells x 1");
  r2i2_store_destroy(&s);
  CHECK(s == NULL);
  r2i2_store_destroy(&s);
  return check_result("test_scene_store");
}
