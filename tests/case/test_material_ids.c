/* Material properties by identifier: every r2i2_prop_id names the property of its card
 * kind at the same place as the card reader's definitions (so a value read by id is the
 * one the card gave under that name), and asking a card of another kind for an id is
 * refused loudly (the process aborts) rather than answered with NAN. */
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "case/material.h"
#include "check.h"

/* The property of card m named name, found by name as the card reader stores it. */
static const r2i2_property *by_name(const r2i2_material *m, const char *name)
{
  for (int i = 0; i < m->nprops; ++i)
    if (strcmp(m->props[i].def->name, name) == 0)
      return m->props[i].set ? &m->props[i] : NULL;
  return NULL;
}

int main(void)
{
  static const char *const cards[R2I2_CARD_KIND_COUNT] = {"nylon-200d-tpu", "copper-taffeta", "tpu-bond", "still-air"};
  static r2i2_material m[R2I2_CARD_KIND_COUNT];
  for (int k = 0; k < R2I2_CARD_KIND_COUNT; ++k)
    CHECK_OK(r2i2_material_load(R2I2_SOURCE_DIR, cards[k], (r2i2_card_kind)k, NULL, "materials", &m[k]));

  /* the ids run through the kinds in order, each kind's in the order of its definitions */
  int id = 0;
  for (int k = 0; k < R2I2_CARD_KIND_COUNT; ++k) {
    int n = 0;
    const r2i2_prop_def *defs = r2i2_card_props((r2i2_card_kind)k, &n);
    CHECK(n == m[k].nprops);
    for (int i = 0; i < n; ++i, ++id) {
      const r2i2_property *p = by_name(&m[k], defs[i].name);
      CHECK(strcmp(r2i2_prop_name((r2i2_prop_id)id), defs[i].name) == 0);
      CHECK(r2i2_material_prop(&m[k], (r2i2_prop_id)id) == p);
      double v = r2i2_material_value(&m[k], (r2i2_prop_id)id);
      if (p && p->def->qx == R2I2_PROP_SCALAR)
        CHECK(v == p->value);
      else
        CHECK(isnan(v)); /* a table, or an optional property the card does not give */
    }
  }
  CHECK(id == R2I2_PROP_COUNT);

  struct {
    r2i2_card_kind kind;
    r2i2_prop_id id;
    const char *name;
  } const spot[] = {
      {R2I2_CARD_SHEET, R2I2_SHEET_YOUNGS_MODULUS, "youngs_modulus"},
      {R2I2_CARD_SHEET, R2I2_SHEET_MAX_TEMPERATURE, "max_temperature"},
      {R2I2_CARD_HEATER, R2I2_HEATER_SHEET_RESISTANCE, "sheet_resistance"},
      {R2I2_CARD_HEATER, R2I2_HEATER_THICKNESS, "thickness"},
      {R2I2_CARD_HEATER, R2I2_HEATER_YOUNGS_MODULUS, "youngs_modulus"},
      {R2I2_CARD_BOND, R2I2_BOND_FLOW_ONSET, "flow_onset"},
      {R2I2_CARD_BOND, R2I2_BOND_PEEL_TABLE, "peel_table"},
      {R2I2_CARD_ENVIRONMENT, R2I2_ENV_AMBIENT_TEMPERATURE, "ambient_temperature"},
      {R2I2_CARD_ENVIRONMENT, R2I2_ENV_AIR_PRANDTL, "air_prandtl"},
  };
  for (size_t i = 0; i < sizeof spot / sizeof spot[0]; ++i) {
    const r2i2_material *c = &m[spot[i].kind];
    CHECK(strcmp(r2i2_prop_name(spot[i].id), spot[i].name) == 0);
    CHECK(r2i2_material_prop(c, spot[i].id) == by_name(c, spot[i].name));
  }
  CHECK(isnan(r2i2_material_value(&m[R2I2_CARD_BOND], R2I2_BOND_PEEL_TABLE)));
  CHECK(r2i2_material_value(&m[R2I2_CARD_SHEET], R2I2_SHEET_THICKNESS) !=
        r2i2_material_value(&m[R2I2_CARD_HEATER], R2I2_HEATER_THICKNESS)); /* 2 different "thickness" */

  /* a heater id asked of the sheet card: a programming error, the process aborts */
  fflush(NULL);
  pid_t pid = fork();
  if (pid == 0) {
    (void)freopen("/dev/null", "w", stderr);
    (void)r2i2_material_value(&m[R2I2_CARD_SHEET], R2I2_HEATER_TCR);
    _exit(0);
  }
  int status = 0;
  CHECK(pid > 0 && waitpid(pid, &status, 0) == pid);
  CHECK(WIFSIGNALED(status) && WTERMSIG(status) == SIGABRT);
  return check_result("material_ids");
}
