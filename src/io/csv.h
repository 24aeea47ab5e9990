/* r2i2 — CSV time series: a header row "name [unit]" and one row per call. */
#ifndef R2I2_IO_CSV_H
#define R2I2_IO_CSV_H

typedef struct r2i2_csv r2i2_csv;

int r2i2_csv_open(const char *path, int ncols, const char *const *names,
                  const char *const *units, r2i2_csv **csv);
int r2i2_csv_row(r2i2_csv *csv, const double *values);
/* A row whose column `col` is the text `label` (quoted when it holds a comma, a quote or
 * a line break; values[col] is not used) and the others values[j]. */
int r2i2_csv_row_label(r2i2_csv *csv, int col, const char *label, const double *values);
int r2i2_csv_close(r2i2_csv **csv);
/* Checkpoints: the bytes written so far (after a flush), and, in a restarted run,
 * replace the file with the first `bytes` bytes of `from` (the failed run's copy) and
 * go on appending to it. */
int r2i2_csv_offset(r2i2_csv *csv, long *bytes);
int r2i2_csv_resume(r2i2_csv *csv, const char *from, long bytes);

/* A CSV file read back (the scene's figures from what the physics streamed): the named
 * columns (header names without their " [unit]"), in the order asked, row by row; a cell
 * that is not a number (a label, "nan", a row cut short) reads NAN. */
typedef struct {
  int nrows, ncols;
  double *v;                  /* nrows x ncols, row-major */
} r2i2_csv_columns;

/* R2I2_MISSING when the file cannot be opened or has no column of one of the names (the
 * message names it), R2I2_IO when it has no header line. */
int r2i2_csv_read_columns(const char *path, int ncols, const char *const *names, r2i2_csv_columns *out);
void r2i2_csv_columns_free(r2i2_csv_columns *c);

#endif
