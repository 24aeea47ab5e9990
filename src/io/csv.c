/* r2i2 — CSV time series. Header cells are "name [unit]" ("name" when the unit is
 * empty), quoted when they hold a comma or a quote; values use %.10g (ten significant
 * digits, more than any result is known to). Each row is flushed so a long run can be
 * watched and an interrupted one keeps its rows. */
#define _POSIX_C_SOURCE 200809L /* getline */
#include "io/csv.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"

struct r2i2_csv {
  FILE *fp;
  int ncols;
  char *path;
};

static void put_header_cell(FILE *fp, const char *name, const char *unit)
{
  int quote = strpbrk(name, ",\"\n") || (unit && strpbrk(unit, ",\"\n"));
  if (quote)
    fputc('"', fp);
  for (const char *c = name; *c; ++c) {
    if (*c == '"')
      fputc('"', fp);
    fputc(*c, fp);
  }
  if (unit && unit[0]) {
    fputs(" [", fp);
    for (const char *c = unit; *c; ++c) {
      if (*c == '"')
        fputc('"', fp);
      fputc(*c, fp);
    }
    fputc(']', fp);
  }
  if (quote)
    fputc('"', fp);
}

int r2i2_csv_open(const char *path, int ncols, const char *const *names,
                  const char *const *units, r2i2_csv **csv)
{
  R2I2_CHECK(csv, R2I2_INTERNAL, "r2i2_csv_open: csv is NULL");
  *csv = NULL;
  R2I2_CHECK(path && path[0], R2I2_INTERNAL, "r2i2_csv_open: no file name");
  R2I2_CHECK(ncols > 0 && names, R2I2_INTERNAL,
             "CSV file '%s': %d columns requested, expected at least one named column", path,
             ncols);
  for (int i = 0; i < ncols; ++i)
    R2I2_CHECK(names[i] && names[i][0], R2I2_INTERNAL, "CSV file '%s': column %d has no name",
               path, i + 1);

  r2i2_csv *c = calloc(1, sizeof *c);
  R2I2_CHECK(c, R2I2_MEMORY, "out of memory opening '%s'", path);
  size_t n = strlen(path) + 1;
  c->path = malloc(n);
  c->ncols = ncols;
  if (!c->path) {
    free(c);
    R2I2_FAIL(R2I2_MEMORY, "out of memory opening '%s'", path);
  }
  memcpy(c->path, path, n);
  c->fp = fopen(path, "w");
  if (!c->fp) {
    int err = errno;
    free(c->path);
    free(c);
    R2I2_FAIL(R2I2_IO, "cannot write the CSV file '%s': %s", path, strerror(err));
  }
  for (int i = 0; i < ncols; ++i) {
    if (i)
      fputc(',', c->fp);
    put_header_cell(c->fp, names[i], units ? units[i] : NULL);
  }
  fputc('\n', c->fp);
  if (fflush(c->fp) != 0 || ferror(c->fp)) {
    int err = errno;
    r2i2_csv_close(&c);
    R2I2_FAIL(R2I2_IO, "cannot write the CSV file '%s': %s", path, strerror(err));
  }
  *csv = c;
  return 0;
}

int r2i2_csv_row(r2i2_csv *csv, const double *values)
{
  R2I2_CHECK(csv && values, R2I2_INTERNAL, "r2i2_csv_row: no file or no values");
  for (int i = 0; i < csv->ncols; ++i)
    fprintf(csv->fp, i ? ",%.10g" : "%.10g", values[i]);
  fputc('\n', csv->fp);
  R2I2_CHECK(fflush(csv->fp) == 0 && !ferror(csv->fp), R2I2_IO,
             "cannot write a row to the CSV file '%s': %s", csv->path, strerror(errno));
  return 0;
}

int r2i2_csv_row_label(r2i2_csv *csv, int col, const char *label, const double *values)
{
  R2I2_CHECK(csv && values && label && col >= 0 && col < csv->ncols, R2I2_INTERNAL,
             "r2i2_csv_row_label: no file, no values, no label or column %d of %d", col, csv ? csv->ncols : 0);
  for (int i = 0; i < csv->ncols; ++i) {
    if (i)
      fputc(',', csv->fp);
    if (i != col) {
      fprintf(csv->fp, "%.10g", values[i]);
      continue;
    }
    int quote = strpbrk(label, ",\"\n") != NULL;
    if (quote)
      fputc('"', csv->fp);
    for (const char *c = label; *c; ++c) {
      if (*c == '"')
        fputc('"', csv->fp);
      fputc(*c, csv->fp);
    }
    if (quote)
      fputc('"', csv->fp);
  }
  fputc('\n', csv->fp);
  R2I2_CHECK(fflush(csv->fp) == 0 && !ferror(csv->fp), R2I2_IO,
             "cannot write a row to the CSV file '%s': %s", csv->path, strerror(errno));
  return 0;
}

int r2i2_csv_close(r2i2_csv **csv)
{
  if (!csv || !*csv)
    return 0;
  r2i2_csv *c = *csv;
  *csv = NULL;
  int bad = ferror(c->fp);
  int closed = fclose(c->fp) == 0;
  int err = errno;
  int rc = 0;
  if (bad || !closed)
    rc = r2i2_error_set(R2I2_IO, __FILE__, __LINE__, __func__,
                        "cannot finish the CSV file '%s': %s", c->path, strerror(err));
  free(c->path);
  free(c);
  return rc;
}

int r2i2_csv_offset(r2i2_csv *csv, long *bytes)
{
  R2I2_CHECK(csv && csv->fp, R2I2_INTERNAL, "r2i2_csv_offset: no open CSV file");
  R2I2_CHECK(fflush(csv->fp) == 0 && (*bytes = ftell(csv->fp)) >= 0, R2I2_IO, "cannot write '%s': %s", csv->path,
             strerror(errno));
  return 0;
}

int r2i2_csv_resume(r2i2_csv *csv, const char *from, long bytes)
{
  R2I2_CHECK(csv && csv->fp, R2I2_INTERNAL, "r2i2_csv_resume: no open CSV file");
  FILE *in = fopen(from, "rb");
  R2I2_CHECK(in, R2I2_MISSING, "restart: cannot open '%s' (the failed run's CSV file): %s", from, strerror(errno));
  int rc = 0;
  FILE *out = freopen(csv->path, "wb", csv->fp);
  csv->fp = out;
  R2I2_CHECK_GOTO(rc, done, out, R2I2_IO, "cannot write '%s': %s", csv->path, strerror(errno));
  char buf[65536];
  long left = bytes;
  while (left > 0) {
    size_t want = left < (long)sizeof buf ? (size_t)left : sizeof buf;
    size_t got = fread(buf, 1, want, in);
    R2I2_CHECK_GOTO(rc, done, got == want, R2I2_CASE,
                    "restart: '%s' is shorter than the %ld bytes the checkpoint recorded", from, bytes);
    R2I2_CHECK_GOTO(rc, done, fwrite(buf, 1, got, out) == got, R2I2_IO, "cannot write '%s': %s", csv->path,
                    strerror(errno));
    left -= (long)got;
  }
done:
  fclose(in);
  return rc;
}

/* The next cell of a line at *p (quotes undone in place), or NULL past the line's end;
 * *p moves past the cell's comma. */
static char *next_cell(char **p)
{
  char *c = *p;
  if (!c)
    return NULL;
  char *out = c, *cell = c;
  int quoted = *c == '"';
  if (quoted)
    ++c;
  for (; *c; ++c) {
    if (quoted && *c == '"' && c[1] == '"')
      ++c; /* an escaped quote */
    else if (quoted && *c == '"') {
      quoted = 0;
      continue;
    } else if (!quoted && (*c == ',' || *c == '\n' || *c == '\r'))
      break;
    *out++ = *c;
  }
  *p = *c == ',' ? c + 1 : NULL;
  *out = '\0';
  return cell;
}

/* A header cell's name: the text before " [unit]". */
static void strip_unit(char *cell)
{
  size_t n = strlen(cell);
  if (n > 0 && cell[n - 1] == ']') {
    char *b = strrchr(cell, '[');
    if (b && b > cell && b[-1] == ' ')
      b[-1] = '\0';
  }
}

int r2i2_csv_read_columns(const char *path, int ncols, const char *const *names, r2i2_csv_columns *out)
{
  R2I2_CHECK(out && path && ncols > 0 && names, R2I2_INTERNAL, "r2i2_csv_read_columns: no file, columns or output");
  memset(out, 0, sizeof *out);
  FILE *fp = fopen(path, "r");
  R2I2_CHECK(fp, R2I2_MISSING, "cannot read the CSV file '%s': %s", path, strerror(errno));
  char *line = NULL;
  size_t cap = 0;
  int rc = 0, *at = NULL, ncells = 0, nrows = 0, caprows = 0;
  double *v = NULL, *cells = NULL;
  R2I2_CHECK_GOTO(rc, done, getline(&line, &cap, fp) > 0, R2I2_IO, "CSV file '%s' has no header line", path);
  at = malloc((size_t)ncols * sizeof *at);
  R2I2_CHECK_GOTO(rc, done, at, R2I2_MEMORY, "cannot read '%s'", path);
  for (int j = 0; j < ncols; ++j)
    at[j] = -1;
  char *p = line;
  for (char *cell; (cell = next_cell(&p)); ++ncells) {
    strip_unit(cell);
    for (int j = 0; j < ncols; ++j)
      if (at[j] < 0 && strcmp(cell, names[j]) == 0)
        at[j] = ncells;
  }
  for (int j = 0; j < ncols; ++j)
    R2I2_CHECK_GOTO(rc, done, at[j] >= 0, R2I2_MISSING, "CSV file '%s' has no column '%s'", path, names[j]);
  cells = malloc((size_t)ncells * sizeof *cells);
  R2I2_CHECK_GOTO(rc, done, cells, R2I2_MEMORY, "cannot read '%s'", path);
  while (getline(&line, &cap, fp) > 0) {
    if (line[0] == '\n')
      continue;
    if (nrows == caprows) {
      caprows = caprows ? 2 * caprows : 256;
      double *g = realloc(v, (size_t)caprows * (size_t)ncols * sizeof *g);
      R2I2_CHECK_GOTO(rc, done, g, R2I2_MEMORY, "cannot read %d rows of '%s'", caprows, path);
      v = g;
    }
    int k = 0;
    p = line;
    for (char *cell; (cell = next_cell(&p)) && k < ncells; ++k) {
      char *end;
      cells[k] = strtod(cell, &end);
      if (end == cell || *end)
        cells[k] = NAN;
    }
    for (; k < ncells; ++k)
      cells[k] = NAN;
    for (int j = 0; j < ncols; ++j)
      v[(size_t)nrows * ncols + j] = cells[at[j]];
    ++nrows;
  }
  out->nrows = nrows;
  out->ncols = ncols;
  out->v = v;
  v = NULL;
done:
  free(v);
  free(cells);
  free(at);
  free(line);
  fclose(fp);
  return rc;
}

void r2i2_csv_columns_free(r2i2_csv_columns *c)
{
  if (!c)
    return;
  free(c->v);
  c->v = NULL;
  c->nrows = c->ncols = 0;
}
