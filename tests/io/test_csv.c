/* CSV time series: header "name [unit]", rows with %.10g, read back and compared. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "io/csv.h"

int main(void)
{
  const char *file = "test_csv.csv";
  const char *names[] = {"time", "T_max", "count"};
  const char *units[] = {"s", "K", ""};
  r2i2_csv *csv = NULL;
  CHECK_OK(r2i2_csv_open(file, 3, names, units, &csv));
  const int nrows = 4;
  for (int i = 0; i < nrows; ++i) {
    double row[3] = {0.125 * i, 300.0 + 2.385 * i * i + 1.0 / 3.0, i};
    CHECK_OK(r2i2_csv_row(csv, row));
  }
  CHECK_OK(r2i2_csv_close(&csv));
  CHECK(csv == NULL);
  CHECK_OK(r2i2_csv_close(&csv)); /* NULL is accepted */

  FILE *fp = fopen(file, "r");
  CHECK(fp != NULL);
  if (fp) {
    char line[256];
    CHECK(fgets(line, sizeof line, fp) != NULL);
    CHECK(strcmp(line, "time [s],T_max [K],count\n") == 0);
    for (int i = 0; i < nrows; ++i) {
      double t, T, c;
      CHECK(fgets(line, sizeof line, fp) != NULL);
      CHECK(sscanf(line, "%lf,%lf,%lf", &t, &T, &c) == 3);
      CHECK_REL(t, 0.125 * i, 0.0);
      /* %.10g keeps ten significant digits: relative error below 5e-10. */
      CHECK_REL(T, 300.0 + 2.385 * i * i + 1.0 / 3.0, 5e-10);
      CHECK_REL(c, i, 0.0);
    }
    CHECK(fgets(line, sizeof line, fp) == NULL);
    fclose(fp);
  }
  /* Exact text of one row: 300 + 1/3 to ten digits. */
  CHECK_OK(r2i2_csv_open(file, 2, names, units, &csv));
  CHECK_OK(r2i2_csv_row(csv, (const double[]){1.5, 300.0 + 1.0 / 3.0}));
  CHECK_OK(r2i2_csv_close(&csv));
  fp = fopen(file, "r");
  if (fp) {
    char line[256];
    CHECK(fgets(line, sizeof line, fp) && strcmp(line, "time [s],T_max [K]\n") == 0);
    CHECK(fgets(line, sizeof line, fp) && strcmp(line, "1.5,300.3333333\n") == 0);
    fclose(fp);
  }

  /* Read back by name: columns in the order asked, units stripped from the header (a
   * quoted one too), a label and a row cut short read NAN. */
  const char *names3[] = {"time", "stage", "a,b"};
  const char *units3[] = {"s", "", "W"};
  CHECK_OK(r2i2_csv_open(file, 3, names3, units3, &csv));
  CHECK_OK(r2i2_csv_row_label(csv, 1, "heat", (const double[]){0.25, 0, 2.385}));
  CHECK_OK(r2i2_csv_row_label(csv, 1, "cool, then hold", (const double[]){0.5, 0, -1.5e-3}));
  CHECK_OK(r2i2_csv_close(&csv));
  fp = fopen(file, "a");
  if (fp) {
    fputs("0.75\n", fp);
    fclose(fp);
  }
  r2i2_csv_columns cols = {0};
  CHECK_OK(r2i2_csv_read_columns(file, 3, (const char *const[]){"a,b", "time", "stage"}, &cols));
  CHECK(cols.nrows == 3 && cols.ncols == 3);
  if (cols.nrows == 3) {
    CHECK(cols.v[0] == 2.385 && cols.v[1] == 0.25 && isnan(cols.v[2]));
    CHECK(cols.v[3] == -1.5e-3 && cols.v[4] == 0.5 && isnan(cols.v[5]));
    CHECK(isnan(cols.v[6]) && cols.v[7] == 0.75 && isnan(cols.v[8]));
  }
  r2i2_csv_columns_free(&cols);
  CHECK(cols.v == NULL && cols.nrows == 0);
  CHECK_FAILS(r2i2_csv_read_columns(file, 1, (const char *const[]){"power"}, &cols), R2I2_MISSING,
              "no column 'power'");
  CHECK_FAILS(r2i2_csv_read_columns("no_such_dir/x.csv", 1, names, &cols), R2I2_MISSING, "no_such_dir/x.csv");

  CHECK_FAILS(r2i2_csv_open("no_such_dir/x.csv", 2, names, units, &csv), R2I2_IO,
              "no_such_dir/x.csv");
  CHECK(csv == NULL);
  CHECK_FAILS(r2i2_csv_open(file, 0, names, units, &csv), R2I2_INTERNAL, "0 columns");
  remove(file);
  return check_result("test_io_csv");
}
