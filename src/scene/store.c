#include "scene/store.h"

#include <stdlib.h>
#include <string.h>

#include "core/error.h"

enum { STORE_MAX = 64 };

typedef struct {
  char name[64];
  r2i2_location loc;
  int ncomp;
  double *data;
} store_field;

struct r2i2_store {
  int nnodes, ncells;
  int n;
  store_field f[STORE_MAX];
};

int r2i2_store_create(int nnodes, int ncells, r2i2_store **s)
{
  *s = calloc(1, sizeof **s);
  R2I2_CHECK(*s, R2I2_MEMORY, "cannot allocate the field store");
  (*s)->nnodes = nnodes;
  (*s)->ncells = ncells;
  return 0;
}

void r2i2_store_destroy(r2i2_store **s)
{
  if (!s || !*s)
    return;
  for (int i = 0; i < (*s)->n; ++i)
    free((*s)->f[i].data);
  free(*s);
  *s = NULL;
}

static store_field *lookup(const r2i2_store *s, const char *name)
{
  for (int i = 0; i < s->n; ++i)
    if (strcmp(s->f[i].name, name) == 0)
      return (store_field *)&s->f[i];
  return NULL;
}

int r2i2_store_publish(r2i2_store *s, const char *name, r2i2_location loc, int ncomp, double **data)
{
  store_field *f = lookup(s, name);
  if (f) {
    R2I2_CHECK(f->loc == loc && f->ncomp == ncomp, R2I2_INTERNAL,
               "field '%s' published as %s x %d and again as %s x %d", name,
               f->loc == R2I2_ON_NODES ? "nodes" : "cells", f->ncomp, loc == R2I2_ON_NODES ? "nodes" : "cells",
               ncomp);
    *data = f->data;
    return 0;
  }
  R2I2_CHECK(s->n < STORE_MAX, R2I2_INTERNAL, "more than %d named fields", STORE_MAX);
  R2I2_CHECK(strlen(name) < sizeof s->f[0].name, R2I2_INTERNAL, "field name '%s' too long", name);
  R2I2_CHECK(ncomp >= 1 && ncomp <= 9, R2I2_INTERNAL, "field '%s': %d components", name, ncomp);
  size_t count = (size_t)(loc == R2I2_ON_NODES ? s->nnodes : s->ncells) * (size_t)ncomp;
  f = &s->f[s->n];
  f->data = calloc(count ? count : 1, sizeof *f->data);
  R2I2_CHECK(f->data, R2I2_MEMORY, "cannot allocate field '%s' (%zu values)", name, count);
  snprintf(f->name, sizeof f->name, "%s", name);
  f->loc = loc;
  f->ncomp = ncomp;
  s->n++;
  *data = f->data;
  return 0;
}

double *r2i2_store_get(const r2i2_store *s, const char *name, r2i2_location loc, int ncomp)
{
  store_field *f = lookup(s, name);
  return f && f->loc == loc && f->ncomp == ncomp ? f->data : NULL;
}

int r2i2_store_count(const r2i2_store *s) { return s->n; }

const char *r2i2_store_name(const r2i2_store *s, int i) { return i >= 0 && i < s->n ? s->f[i].name : NULL; }

double *r2i2_store_field(const r2i2_store *s, int i, r2i2_location *loc, int *ncomp, int *nvalues)
{
  if (!s || i < 0 || i >= s->n)
    return NULL;
  const store_field *f = &s->f[i];
  *loc = f->loc;
  *ncomp = f->ncomp;
  *nvalues = f->ncomp * (f->loc == R2I2_ON_NODES ? s->nnodes : s->ncells);
  return f->data;
}
