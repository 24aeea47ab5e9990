/* CSV time series: header "name [unit]", rows with %.10g, read back and compared. */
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

  CHECK_FAILS(r2i2_csv_open("no_such_dir/x.csv", 2, names, units, &csv), R2I2_IO,
              "no_such_dir/x.csv");
  CHECK(csv == NULL);
  CHECK_FAILS(r2i2_csv_open(file, 0, names, units, &csv), R2I2_INTERNAL, "0 columns");
  remove(file);
  return check_result("test_io_csv");
}
