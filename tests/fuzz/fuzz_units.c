/* Fuzz the quantity and unit parser: the input is one value as a user would write it
 * in a case file ("120 mm", "-80 kPa"), read as every named quantity in turn. A value
 * that parses must be finite and must survive formatting and re-reading within the
 * printed precision. */
#include <math.h>
#include <string.h>

#include "core/units.h"
#include "tests/fuzz/fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (size > 4096)
    return 0; /* a case value is a few dozen characters; longer tells nothing new */
  char *text = fuzz_string(data, size);
  double scale = 0, offset = 0;
  r2i2_dim dim;
  int rc = r2i2_unit_parse(text, &scale, &offset, &dim);
  if (rc == 0 && !(isfinite(scale) && isfinite(offset)))
    abort();
  fuzz_expect(rc, "r2i2_unit_parse");
  for (int q = 0; q < R2I2_Q_COUNT; ++q) {
    double si = NAN;
    rc = r2i2_quantity_parse(text, (r2i2_quantity)q, &si);
    fuzz_expect(rc, "r2i2_quantity_parse");
    if (rc < 0)
      continue;
    if (!isfinite(si))
      abort();
    char buf[128];
    const char *shown = r2i2_quantity_format(si, (r2i2_quantity)q, buf, sizeof buf);
    if (!shown || strlen(shown) >= sizeof buf)
      abort();
    /* "%.6g" keeps 6 significant digits: relative error <= 5e-6 (denormals excepted) */
    double back = NAN;
    rc = r2i2_quantity_parse(shown, (r2i2_quantity)q, &back);
    if (rc < 0 || !(fabs(back - si) <= 5e-6 * fabs(si) + 1e-300)) {
      fprintf(stderr, "fuzz: \"%s\" read as %s gave %.17g; its formatted \"%s\" reads back as "
                      "%.17g (rc %d)\n", text, r2i2_quantity_name((r2i2_quantity)q), si, shown, back, rc);
      abort();
    }
  }
  free(text);
  return 0;
}
