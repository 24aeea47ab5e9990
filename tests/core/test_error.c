/* The error list maps each code to its documented exit status, and R2I2_CALL keeps the
 * innermost message while adding frames. */
#include "check.h"

static int inner(int x)
{
  R2I2_CHECK(x > 0, R2I2_CASE, "x must be positive, got %d", x);
  return 0;
}

static int outer(int x)
{
  R2I2_CALL(inner(x));
  return 0;
}

int main(void)
{
  CHECK(r2i2_code_exit_status(R2I2_OK) == 0);
  CHECK(r2i2_code_exit_status(R2I2_USAGE) == 64);
  CHECK(r2i2_code_exit_status(R2I2_CASE) == 65);
  CHECK(r2i2_code_exit_status(R2I2_UNIT) == 65);
  CHECK(r2i2_code_exit_status(R2I2_GEOMETRY) == 65);
  CHECK(r2i2_code_exit_status(R2I2_MISSING) == 66);
  CHECK(r2i2_code_exit_status(R2I2_INTERNAL) == 70);
  CHECK(r2i2_code_exit_status(R2I2_NUMERIC) == 1);
  CHECK(outer(3) == 0);
  CHECK_FAILS(outer(-2), R2I2_CASE, "x must be positive, got -2");
  CHECK(r2i2_error_code() == R2I2_OK);
  return check_result("test_core_error");
}
