/* Quantities convert to SI exactly (up to rounding), and every kind of bad input is
 * refused with R2I2_UNIT and a message naming what was read and what was expected. */
#include "check.h"
#include "core/units.h"

/* Each conversion is x times a power of ten (one correctly rounded multiplication or
 * division by an exact 10^k), times at most one inexact mantissa (5/9, pi/180, psi)
 * and plus at most one offset (273.15, 459.67): at most ~3 roundings of 1.1e-16 each,
 * so 1e-15 is the tightest tolerance that does not depend on the rounding direction. */
#define RTOL 1e-15

typedef struct {
  const char *text;
  r2i2_quantity q;
  double want;
} conversion;

static const conversion conversions[] = {
    {"120 mm", R2I2_Q_LENGTH, 0.12},
    {"120mm", R2I2_Q_LENGTH, 0.12},
    {"  120 mm  ", R2I2_Q_LENGTH, 0.12},
    {"25 um", R2I2_Q_LENGTH, 2.5e-5},
    {"25 \xc2\xb5m", R2I2_Q_LENGTH, 2.5e-5},
    {"1e3 mm", R2I2_Q_LENGTH, 1.0},
    {"2.5 cm^2", R2I2_Q_AREA, 2.5e-4},
    {"0.2 mm\xc2\xb2", R2I2_Q_AREA, 2e-7},
    {"2 min", R2I2_Q_TIME, 120.0},
    {"1.5 h", R2I2_Q_TIME, 5400.0},
    {"250 ms", R2I2_Q_TIME, 0.25},
    {"180 degC", R2I2_Q_TEMPERATURE, 453.15},
    {"180 \xc2\xb0" "C", R2I2_Q_TEMPERATURE, 453.15},
    {"300 K", R2I2_Q_TEMPERATURE, 300.0},
    {"212 degF", R2I2_Q_TEMPERATURE, 373.15},
    {"-40 degF", R2I2_Q_TEMPERATURE, 233.15},
    {"25 degC", R2I2_Q_TEMPERATURE_DIFF, 25.0},
    {"9 degF", R2I2_Q_TEMPERATURE_DIFF, 5.0},
    {"-80 kPa", R2I2_Q_PRESSURE, -80000.0},
    {"15 kPa", R2I2_Q_PRESSURE, 15000.0},
    {"3 GPa", R2I2_Q_PRESSURE, 3e9},
    {"2 bar", R2I2_Q_PRESSURE, 2e5},
    {"1 psi", R2I2_Q_PRESSURE, 6894.757293168361},
    {"1 atm", R2I2_Q_PRESSURE, 101325.0},
    {"35 W", R2I2_Q_POWER, 35.0},
    {"1.5 kW", R2I2_Q_POWER, 1500.0},
    {"12 V", R2I2_Q_VOLTAGE, 12.0},
    {"350 mA", R2I2_Q_CURRENT, 0.35},
    {"4.7 kohm", R2I2_Q_RESISTANCE, 4700.0},
    {"4.7 k\xce\xa9", R2I2_Q_RESISTANCE, 4700.0},
    {"0.05 ohm/sq", R2I2_Q_SHEET_RESISTANCE, 0.05},
    {"950 kg/m^3", R2I2_Q_DENSITY, 950.0},
    {"0.95 g/cm^3", R2I2_Q_DENSITY, 950.0},
    {"0.080 kg/m^2", R2I2_Q_AREAL_DENSITY, 0.08},
    {"80 g/m^2", R2I2_Q_AREAL_DENSITY, 0.08},
    {"0.25 W/(m*K)", R2I2_Q_CONDUCTIVITY, 0.25},
    {"0.25 W/m/K", R2I2_Q_CONDUCTIVITY, 0.25},
    {"1.46e-4 W/K", R2I2_Q_THERMAL_CONDUCTANCE, 1.46e-4},
    {"1100 J/kg/K", R2I2_Q_SPECIFIC_HEAT, 1100.0},
    {"2.1 J/(g.K)", R2I2_Q_SPECIFIC_HEAT, 2100.0},
    {"10 W/m^2/K", R2I2_Q_HEAT_TRANSFER, 10.0},
    {"10 W / (m^2 K)", R2I2_Q_HEAT_TRANSFER, 10.0},
    {"25 W/m^2/degC", R2I2_Q_HEAT_TRANSFER, 25.0},
    {"0.0039 1/K", R2I2_Q_PER_KELVIN, 0.0039},
    {"0.39 %/K", R2I2_Q_PER_KELVIN, 0.0039},
    {"131 kJ/mol", R2I2_Q_MOLAR_ENERGY, 131000.0},
    {"5 mJ", R2I2_Q_ENERGY, 0.005},
    {"250 J/m^2", R2I2_Q_ENERGY_PER_AREA, 250.0},
    {"1.2 N/mm", R2I2_Q_FORCE_PER_LENGTH, 1200.0},
    {"3.5 N", R2I2_Q_FORCE, 3.5},
    {"50 Hz", R2I2_Q_FREQUENCY, 50.0},
    {"90 deg", R2I2_Q_ANGLE, 1.5707963267948966},
    {"0.5 rad", R2I2_Q_ANGLE, 0.5},
    {"1.8e-5 Pa s", R2I2_Q_VISCOSITY, 1.8e-5},
    {"1.8e-5 Pa*s", R2I2_Q_VISCOSITY, 1.8e-5},
    {"30 %", R2I2_Q_DIMENSIONLESS, 0.3},
    {"0.3", R2I2_Q_DIMENSIONLESS, 0.3},
    {"-2.385e2", R2I2_Q_DIMENSIONLESS, -238.5},
};

static void check_conversions(void)
{
  for (size_t i = 0; i < sizeof conversions / sizeof conversions[0]; ++i) {
    const conversion *c = &conversions[i];
    double si = -1.0;
    CHECK_OK(r2i2_quantity_parse(c->text, c->q, &si));
    if (fabs(si - c->want) > RTOL * fabs(c->want))
      fprintf(stderr, "conversion of \"%s\":\n", c->text);
    CHECK_REL(si, c->want, RTOL);
  }
}

static int dim_is(r2i2_dim d, int m, int kg, int s, int k, int a, int mol)
{
  return d.e[0] == m && d.e[1] == kg && d.e[2] == s && d.e[3] == k && d.e[4] == a &&
         d.e[5] == mol;
}

static void check_unit_parse(void)
{
  double scale = 0, offset = 0;
  r2i2_dim dim;
  CHECK_OK(r2i2_unit_parse("kJ/mol", &scale, &offset, &dim));
  CHECK_REL(scale, 1000.0, RTOL);
  CHECK(offset == 0.0);
  CHECK(dim_is(dim, 2, 1, -2, 0, 0, -1));

  CHECK_OK(r2i2_unit_parse("degC", &scale, &offset, &dim));
  CHECK(scale == 1.0 && offset == 273.15 && dim_is(dim, 0, 0, 0, 1, 0, 0));
  /* Inside a compound unit degC is a difference: no offset. */
  CHECK_OK(r2i2_unit_parse("W/m^2/degC", &scale, &offset, &dim));
  CHECK(scale == 1.0 && offset == 0.0 && dim_is(dim, 0, 1, -3, -1, 0, 0));
  CHECK_OK(r2i2_unit_parse("degF", &scale, &offset, &dim));
  CHECK_REL(scale, 5.0 / 9.0, RTOL);
  CHECK_REL(offset, 459.67 * 5.0 / 9.0, RTOL);
  CHECK_OK(r2i2_unit_parse("(m*K)^-2", &scale, NULL, &dim));
  CHECK(scale == 1.0 && dim_is(dim, -2, 0, 0, -2, 0, 0));
  CHECK_OK(r2i2_unit_parse("mm", &scale, NULL, NULL));
  CHECK(scale == 1e-3);
  CHECK_OK(r2i2_unit_parse("min", &scale, NULL, &dim));
  CHECK(scale == 60.0 && dim_is(dim, 0, 0, 1, 0, 0, 0));
  CHECK_FAILS(r2i2_unit_parse("furlong", &scale, &offset, &dim), R2I2_UNIT,
              "unknown unit \"furlong\"");

  /* Every SI unit string we print parses back as scale 1 with the quantity's dimension. */
  for (int q = 1; q < R2I2_Q_COUNT; ++q) {
    r2i2_dim want = r2i2_quantity_dim((r2i2_quantity)q);
    scale = 0;
    CHECK_OK(r2i2_unit_parse(r2i2_quantity_si_unit((r2i2_quantity)q), &scale, NULL, &dim));
    CHECK(scale == 1.0);
    CHECK(memcmp(dim.e, want.e, sizeof want.e) == 0);
  }
  CHECK(strcmp(r2i2_quantity_name(R2I2_Q_CONDUCTIVITY), "thermal conductivity") == 0);
  CHECK(strcmp(r2i2_quantity_si_unit(R2I2_Q_LENGTH), "m") == 0);
}

static void check_format(void)
{
  char buf[64];
  CHECK(strcmp(r2i2_quantity_format(0.12, R2I2_Q_LENGTH, buf, sizeof buf), "0.12 m") == 0);
  CHECK(strcmp(r2i2_quantity_format(453.15, R2I2_Q_TEMPERATURE, buf, sizeof buf),
               "453.15 K") == 0);
  CHECK(strcmp(r2i2_quantity_format(1.0 / 3.0, R2I2_Q_HEAT_TRANSFER, buf, sizeof buf),
               "0.333333 W/(m^2*K)") == 0);
  CHECK(strcmp(r2i2_quantity_format(0.3, R2I2_Q_DIMENSIONLESS, buf, sizeof buf), "0.3") == 0);
  /* A formatted value reads back within the 6 significant digits it was printed with. */
  double si = 0;
  r2i2_quantity_format(2.385e-4, R2I2_Q_PER_KELVIN, buf, sizeof buf);
  CHECK_OK(r2i2_quantity_parse(buf, R2I2_Q_PER_KELVIN, &si));
  CHECK_REL(si, 2.385e-4, 5e-7);
}

static void check_errors(void)
{
  double si = 0;
  CHECK_FAILS(r2i2_quantity_parse("120", R2I2_Q_LENGTH, &si), R2I2_UNIT,
              "\"120\" has no unit; expected a length such as \"120 mm\"");
  CHECK_FAILS(r2i2_quantity_parse("90", R2I2_Q_ANGLE, &si), R2I2_UNIT,
              "\"90\" has no unit; expected an angle such as \"90 deg\"");
  /* a bare number is advised the unit it is plausible in, SI first (issue 20, item 3) */
  CHECK_FAILS(r2i2_quantity_parse("-80000", R2I2_Q_PRESSURE, &si), R2I2_UNIT,
              "expected a pressure such as \"-80000 Pa\"");
  CHECK_FAILS(r2i2_quantity_parse("510e6", R2I2_Q_PRESSURE, &si), R2I2_UNIT,
              "expected a pressure such as \"510e6 Pa\"");
  CHECK_FAILS(r2i2_quantity_parse("15", R2I2_Q_PRESSURE, &si), R2I2_UNIT,
              "expected a pressure such as \"15 kPa\"");
  CHECK_FAILS(r2i2_quantity_parse("296", R2I2_Q_TEMPERATURE, &si), R2I2_UNIT,
              "expected a temperature such as \"296 K\"");
  CHECK_FAILS(r2i2_quantity_parse("180", R2I2_Q_TEMPERATURE, &si), R2I2_UNIT,
              "expected a temperature such as \"180 degC\"");
  CHECK_FAILS(r2i2_quantity_parse("0.003", R2I2_Q_LENGTH, &si), R2I2_UNIT,
              "expected a length such as \"0.003 m\"");
  CHECK_FAILS(r2i2_quantity_parse("131", R2I2_Q_MOLAR_ENERGY, &si), R2I2_UNIT,
              "expected a molar energy such as \"131 kJ/mol\"");
  CHECK_FAILS(r2i2_quantity_parse("5000", R2I2_Q_TEMPERATURE, &si), R2I2_UNIT,
              "\"5000\" has no unit; expected a temperature with a unit, such as \"1 degC\" "
              "(no unit makes 5000 a plausible temperature)");
  CHECK_FAILS(r2i2_quantity_parse("3 furlong", R2I2_Q_LENGTH, &si), R2I2_UNIT,
              "unknown unit \"furlong\" in \"3 furlong\"");
  CHECK_FAILS(r2i2_quantity_parse("3 mmin", R2I2_Q_TIME, &si), R2I2_UNIT,
              "unknown unit \"mmin\" in \"3 mmin\"");
  CHECK_FAILS(r2i2_quantity_parse("7 W", R2I2_Q_LENGTH, &si), R2I2_UNIT,
              "\"7 W\" is a power, expected a length (m)");
  CHECK_FAILS(r2i2_quantity_parse("180 degC", R2I2_Q_PRESSURE, &si), R2I2_UNIT,
              "\"180 degC\" is a temperature, expected a pressure (Pa)");
  CHECK_FAILS(r2i2_quantity_parse("5 N/m", R2I2_Q_LENGTH, &si), R2I2_UNIT,
              "\"5 N/m\" is an energy per area or force per length, expected a length (m)");
  CHECK_FAILS(r2i2_quantity_parse("3 m^5", R2I2_Q_LENGTH, &si), R2I2_UNIT,
              "\"3 m^5\" has dimension m^5, expected a length (m)");
  CHECK_FAILS(r2i2_quantity_parse("90 deg", R2I2_Q_DIMENSIONLESS, &si), R2I2_UNIT,
              "\"90 deg\" is an angle, expected a dimensionless number");
  CHECK_FAILS(r2i2_quantity_parse("50 %", R2I2_Q_ANGLE, &si), R2I2_UNIT,
              "\"50 %\" is a dimensionless number, expected an angle (rad)");
  /* trailing junk and malformed expressions */
  CHECK_FAILS(r2i2_quantity_parse("120 mm,", R2I2_Q_LENGTH, &si), R2I2_UNIT,
              "cannot read unit \"mm,\" in \"120 mm,\": unexpected \",\"");
  CHECK_FAILS(r2i2_quantity_parse("120 mm garbage", R2I2_Q_LENGTH, &si), R2I2_UNIT,
              "unknown unit \"garbage\" in \"120 mm garbage\"");
  CHECK_FAILS(r2i2_quantity_parse("120 mm)", R2I2_Q_LENGTH, &si), R2I2_UNIT,
              "unmatched \")\"");
  CHECK_FAILS(r2i2_quantity_parse("3 W/(m*K", R2I2_Q_CONDUCTIVITY, &si), R2I2_UNIT,
              "cannot read unit \"W/(m*K\" in \"3 W/(m*K\": missing \")\"");
  CHECK_FAILS(r2i2_quantity_parse("3 m^", R2I2_Q_LENGTH, &si), R2I2_UNIT,
              "expected an integer exponent after \"^\"");
  CHECK_FAILS(r2i2_quantity_parse("3 m^99", R2I2_Q_LENGTH, &si), R2I2_UNIT,
              "an exponent is out of range");
  CHECK_FAILS(r2i2_quantity_parse("3 m/", R2I2_Q_LENGTH, &si), R2I2_UNIT,
              "expected a unit at the end");
  CHECK_FAILS(r2i2_quantity_parse("5 2 m", R2I2_Q_LENGTH, &si), R2I2_UNIT,
              "the only number allowed in a unit is 1");
  CHECK_FAILS(r2i2_quantity_parse("1/K", R2I2_Q_PER_KELVIN, &si), R2I2_UNIT,
              "expected a unit at \"/K\"");
  /* empty and non-numbers */
  CHECK_FAILS(r2i2_quantity_parse("", R2I2_Q_LENGTH, &si), R2I2_UNIT,
              "empty value; expected a length (m) such as \"1 mm\"");
  CHECK_FAILS(r2i2_quantity_parse("  \t", R2I2_Q_LENGTH, &si), R2I2_UNIT, "empty value");
  CHECK_FAILS(r2i2_quantity_parse(NULL, R2I2_Q_LENGTH, &si), R2I2_UNIT, "empty value");
  CHECK_FAILS(r2i2_quantity_parse("nan", R2I2_Q_DIMENSIONLESS, &si), R2I2_UNIT,
              "\"nan\" does not start with a number");
  CHECK_FAILS(r2i2_quantity_parse("inf K", R2I2_Q_TEMPERATURE, &si), R2I2_UNIT,
              "\"inf K\" does not start with a number; expected a temperature (K)");
  CHECK_FAILS(r2i2_quantity_parse("0x10 m", R2I2_Q_LENGTH, &si), R2I2_UNIT,
              "unknown unit \"x\" in \"0x10 m\"");
  /* out of range */
  CHECK_FAILS(r2i2_quantity_parse("1e400 m", R2I2_Q_LENGTH, &si), R2I2_UNIT,
              "the number 1e400 in \"1e400 m\" is out of range for a double");
  CHECK_FAILS(r2i2_quantity_parse("1e-400 m", R2I2_Q_LENGTH, &si), R2I2_UNIT,
              "is out of range for a double");
  CHECK_FAILS(r2i2_quantity_parse("1e300 GPa", R2I2_Q_PRESSURE, &si), R2I2_UNIT,
              "\"1e300 GPa\" is out of range in SI units");
  /* a failed parse leaves the result alone */
  si = 2.385;
  CHECK(r2i2_quantity_parse("7 W", R2I2_Q_LENGTH, &si) == R2I2_UNIT && si == 2.385);
  r2i2_error_clear();
}

int main(void)
{
  check_conversions();
  check_unit_parse();
  check_format();
  check_errors();
  return check_result("test_core_units");
}
