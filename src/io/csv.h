/* r2i2 — CSV time series: a header row "name [unit]" and one row per call. */
#ifndef R2I2_IO_CSV_H
#define R2I2_IO_CSV_H

typedef struct r2i2_csv r2i2_csv;

int r2i2_csv_open(const char *path, int ncols, const char *const *names,
                  const char *const *units, r2i2_csv **csv);
int r2i2_csv_row(r2i2_csv *csv, const double *values);
int r2i2_csv_close(r2i2_csv **csv);

#endif
