/* r2i2 — physical quantities: "<number> <unit expression>" to SI.
 *
 * A unit expression is read by a small recursive-descent parser:
 *   expr   := term { ('*' | '.' | '/' | space) term }      (left associative)
 *   term   := factor [ '^' [+-] digits | '²' | '³' ]
 *   factor := symbol | integer | '(' expr ')'
 * A symbol is a unit from the table below, optionally behind an SI prefix.
 *
 * Scales are kept as a mantissa times an integer power of ten, so that "120 mm" is
 * computed as 120 / 1000 (one correctly rounded division) rather than 120 * 0.001.
 * Angles carry a seventh, private exponent so that "90 deg" is never taken for a
 * dimensionless number and a bare number is never taken for an angle. */
#include "core/units.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"

enum {
  DIM_M, DIM_KG, DIM_S, DIM_K, DIM_A, DIM_MOL, DIM_RAD, DIM_N, /* DIM_RAD is private */
  MAX_EXPONENT = 24,  /* |dimension exponent| beyond this is a typo, not physics */
  MAX_POW10 = 300,
  MAX_DEPTH = 16,     /* parenthesis nesting */
  MAX_NUMBER = 64     /* characters in the number of a quantity */
};

typedef struct {
  double mant;  /* SI value of one unit = mant * 10^exp10 (plus zero, see below) */
  int exp10;
  double zero;  /* affine units: kelvin = (x + zero) * scale; only for a whole unit */
  int e[DIM_N];
} unit_value;

typedef struct {
  const char *sym;
  double mant;
  int exp10;
  double zero;
  signed char e[DIM_N];
  int prefixable;
} unit_entry;

/* Dimension exponents in the order m, kg, s, K, A, mol, rad. */
#define D_NONE {0, 0, 0, 0, 0, 0, 0}
#define D_M {1, 0, 0, 0, 0, 0, 0}
#define D_KG {0, 1, 0, 0, 0, 0, 0}
#define D_S {0, 0, 1, 0, 0, 0, 0}
#define D_K {0, 0, 0, 1, 0, 0, 0}
#define D_A {0, 0, 0, 0, 1, 0, 0}
#define D_MOL {0, 0, 0, 0, 0, 1, 0}
#define D_RAD {0, 0, 0, 0, 0, 0, 1}
#define D_HZ {0, 0, -1, 0, 0, 0, 0}
#define D_N {1, 1, -2, 0, 0, 0, 0}
#define D_PA {-1, 1, -2, 0, 0, 0, 0}
#define D_J {2, 1, -2, 0, 0, 0, 0}
#define D_W {2, 1, -3, 0, 0, 0, 0}
#define D_V {2, 1, -3, 0, -1, 0, 0}
#define D_OHM {2, 1, -3, 0, -2, 0, 0}

/* 1 psi = 0.45359237 kg * 9.80665 m/s^2 / (0.0254 m)^2, exactly by definition. */
#define PSI_IN_PA 6894.757293168361
#define PI_OVER_180 0.017453292519943295

static const unit_entry unit_table[] = {
    {"m", 1, 0, 0, D_M, 1},
    {"g", 1, -3, 0, D_KG, 1},
    {"s", 1, 0, 0, D_S, 1},
    {"min", 60, 0, 0, D_S, 0},
    {"h", 3600, 0, 0, D_S, 0},
    {"K", 1, 0, 0, D_K, 1},
    {"degC", 1, 0, 273.15, D_K, 0},
    {"\xc2\xb0" "C", 1, 0, 273.15, D_K, 0},
    {"degF", 5.0 / 9.0, 0, 459.67, D_K, 0},
    {"\xc2\xb0" "F", 5.0 / 9.0, 0, 459.67, D_K, 0},
    {"A", 1, 0, 0, D_A, 1},
    {"mol", 1, 0, 0, D_MOL, 1},
    {"Hz", 1, 0, 0, D_HZ, 1},
    {"N", 1, 0, 0, D_N, 1},
    {"Pa", 1, 0, 0, D_PA, 1},
    {"bar", 1, 5, 0, D_PA, 1},
    {"atm", 101325, 0, 0, D_PA, 0},
    {"psi", PSI_IN_PA, 0, 0, D_PA, 0},
    {"J", 1, 0, 0, D_J, 1},
    {"W", 1, 0, 0, D_W, 1},
    {"V", 1, 0, 0, D_V, 1},
    {"ohm", 1, 0, 0, D_OHM, 1},
    {"\xce\xa9", 1, 0, 0, D_OHM, 1},     /* Greek capital omega */
    {"\xe2\x84\xa6", 1, 0, 0, D_OHM, 1}, /* ohm sign */
    {"rad", 1, 0, 0, D_RAD, 1},
    {"deg", PI_OVER_180, 0, 0, D_RAD, 0},
    {"\xc2\xb0", PI_OVER_180, 0, 0, D_RAD, 0},
    {"sq", 1, 0, 0, D_NONE, 0}, /* "per square" of a sheet resistance */
    {"%", 1, -2, 0, D_NONE, 0},
};

typedef struct {
  const char *sym;
  int exp10;
} prefix_entry;

static const prefix_entry prefix_table[] = {
    {"p", -12}, {"n", -9}, {"u", -6}, {"\xc2\xb5", -6}, {"\xce\xbc", -6},
    {"m", -3},  {"c", -2}, {"d", -1}, {"h", 2},         {"k", 3},
    {"M", 6},   {"G", 9},
};

typedef struct {
  const char *name;
  const char *si_unit;
  const char *example; /* unit used in "expected a length such as "120 mm"" */
  signed char e[DIM_N];
  int alias; /* same dimension as an earlier, more general entry: not used to name one */
} quantity_entry;

static const quantity_entry quantity_table[R2I2_Q_COUNT] = {
    [R2I2_Q_DIMENSIONLESS] = {"dimensionless number", "", "", D_NONE, 0},
    [R2I2_Q_LENGTH] = {"length", "m", "mm", D_M, 0},
    [R2I2_Q_AREA] = {"area", "m^2", "mm^2", {2, 0, 0, 0, 0, 0, 0}, 0},
    [R2I2_Q_TIME] = {"time", "s", "s", D_S, 0},
    [R2I2_Q_TEMPERATURE] = {"temperature", "K", "degC", D_K, 0},
    [R2I2_Q_TEMPERATURE_DIFF] = {"temperature difference", "K", "K", D_K, 1},
    [R2I2_Q_PRESSURE] = {"pressure", "Pa", "kPa", D_PA, 0},
    [R2I2_Q_POWER] = {"power", "W", "W", D_W, 0},
    [R2I2_Q_VOLTAGE] = {"voltage", "V", "V", D_V, 0},
    [R2I2_Q_CURRENT] = {"current", "A", "A", D_A, 0},
    [R2I2_Q_RESISTANCE] = {"resistance", "ohm", "ohm", D_OHM, 0},
    [R2I2_Q_SHEET_RESISTANCE] = {"sheet resistance", "ohm/sq", "ohm/sq", D_OHM, 1},
    [R2I2_Q_DENSITY] = {"density", "kg/m^3", "kg/m^3", {-3, 1, 0, 0, 0, 0, 0}, 0},
    [R2I2_Q_AREAL_DENSITY] = {"areal density", "kg/m^2", "g/m^2", {-2, 1, 0, 0, 0, 0, 0}, 0},
    [R2I2_Q_CONDUCTIVITY] = {"thermal conductivity", "W/(m*K)", "W/(m*K)",
                             {1, 1, -3, -1, 0, 0, 0}, 0},
    [R2I2_Q_THERMAL_CONDUCTANCE] = {"thermal conductance", "W/K", "W/K",
                                    {2, 1, -3, -1, 0, 0, 0}, 0},
    [R2I2_Q_SPECIFIC_HEAT] = {"specific heat", "J/(kg*K)", "J/(kg*K)",
                              {2, 0, -2, -1, 0, 0, 0}, 0},
    [R2I2_Q_HEAT_TRANSFER] = {"heat transfer coefficient", "W/(m^2*K)", "W/(m^2*K)",
                              {0, 1, -3, -1, 0, 0, 0}, 0},
    [R2I2_Q_PER_KELVIN] = {"temperature coefficient", "1/K", "1/K", {0, 0, 0, -1, 0, 0, 0}, 0},
    [R2I2_Q_MOLAR_ENERGY] = {"molar energy", "J/mol", "kJ/mol", {2, 1, -2, 0, 0, -1, 0}, 0},
    [R2I2_Q_ENERGY] = {"energy", "J", "J", D_J, 0},
    [R2I2_Q_ENERGY_PER_AREA] = {"energy per area", "J/m^2", "J/m^2", {0, 1, -2, 0, 0, 0, 0}, 0},
    [R2I2_Q_FORCE_PER_LENGTH] = {"force per length", "N/m", "N/m", {0, 1, -2, 0, 0, 0, 0}, 0},
    [R2I2_Q_FORCE] = {"force", "N", "N", D_N, 0},
    [R2I2_Q_FREQUENCY] = {"frequency", "Hz", "Hz", D_HZ, 0},
    [R2I2_Q_ANGLE] = {"angle", "rad", "deg", D_RAD, 0},
    [R2I2_Q_VISCOSITY] = {"viscosity", "Pa*s", "Pa*s", {-1, 1, -1, 0, 0, 0, 0}, 0},
};

static int quantity_valid(r2i2_quantity q) { return (int)q >= 0 && q < R2I2_Q_COUNT; }

r2i2_dim r2i2_quantity_dim(r2i2_quantity q)
{
  r2i2_dim d = {{0}};
  if (quantity_valid(q))
    for (int i = 0; i < 6; ++i)
      d.e[i] = quantity_table[q].e[i];
  return d;
}

const char *r2i2_quantity_name(r2i2_quantity q)
{
  return quantity_valid(q) ? quantity_table[q].name : "unknown quantity";
}

const char *r2i2_quantity_si_unit(r2i2_quantity q)
{
  return quantity_valid(q) ? quantity_table[q].si_unit : "";
}

static const char *article(const char *noun) { return strchr("aeiou", noun[0]) ? "an" : "a"; }

/* ---- the unit-expression parser ---- */

typedef struct {
  const char *s;     /* the unit expression */
  size_t pos;
  const char *whole; /* the text it came from, for messages */
} unit_parser;

static int parse_expr(unit_parser *p, unit_value *v, int depth);

static void unit_one(unit_value *v)
{
  memset(v, 0, sizeof *v);
  v->mant = 1;
}

static int parse_error(const unit_parser *p, const char *what)
{
  R2I2_FAIL(R2I2_UNIT, "cannot read unit \"%s\" in \"%s\": %s", p->s, p->whole, what);
}

static int combine(const unit_parser *p, unit_value *v, const unit_value *w, int sign)
{
  v->mant = sign > 0 ? v->mant * w->mant : v->mant / w->mant;
  v->exp10 += sign * w->exp10;
  for (int i = 0; i < DIM_N; ++i) {
    v->e[i] += sign * w->e[i];
    if (abs(v->e[i]) > MAX_EXPONENT)
      return parse_error(p, "an exponent is out of range");
  }
  if (abs(v->exp10) > MAX_POW10)
    return parse_error(p, "the scale is out of range");
  return 0;
}

/* UTF-8 sequences that may appear in a unit symbol: µ, μ, Ω, Ω, °. */
static size_t symbol_char_len(const char *c)
{
  static const char *const multibyte[] = {"\xc2\xb5", "\xce\xbc", "\xce\xa9", "\xe2\x84\xa6",
                                          "\xc2\xb0"};
  if (isalpha((unsigned char)c[0]) || c[0] == '%')
    return 1;
  for (size_t i = 0; i < sizeof multibyte / sizeof multibyte[0]; ++i)
    if (strncmp(c, multibyte[i], strlen(multibyte[i])) == 0)
      return strlen(multibyte[i]);
  return 0;
}

static const unit_entry *find_unit(const char *sym, size_t len, int need_prefixable)
{
  for (size_t i = 0; i < sizeof unit_table / sizeof unit_table[0]; ++i) {
    const unit_entry *u = &unit_table[i];
    if (strlen(u->sym) == len && strncmp(u->sym, sym, len) == 0 &&
        (!need_prefixable || u->prefixable))
      return u;
  }
  return NULL;
}

static int parse_symbol(unit_parser *p, unit_value *v)
{
  const char *sym = p->s + p->pos;
  size_t len = 0, k;
  while ((k = symbol_char_len(sym + len)) > 0)
    len += k;
  p->pos += len;

  int exp10 = 0;
  const unit_entry *u = find_unit(sym, len, 0);
  for (size_t i = 0; !u && i < sizeof prefix_table / sizeof prefix_table[0]; ++i) {
    size_t plen = strlen(prefix_table[i].sym);
    if (plen < len && strncmp(sym, prefix_table[i].sym, plen) == 0) {
      u = find_unit(sym + plen, len - plen, 1);
      exp10 = prefix_table[i].exp10;
    }
  }
  R2I2_CHECK(u, R2I2_UNIT, "unknown unit \"%.*s\" in \"%s\"", (int)len, sym, p->whole);
  v->mant = u->mant;
  v->exp10 = u->exp10 + exp10;
  v->zero = 0; /* a difference unless it is the whole unit, see unit_parse */
  for (int i = 0; i < DIM_N; ++i)
    v->e[i] = u->e[i];
  return 0;
}

static int parse_factor(unit_parser *p, unit_value *v, int depth)
{
  const char *c = p->s + p->pos;
  if (*c == '(') {
    if (depth >= MAX_DEPTH)
      return parse_error(p, "parentheses nested too deeply");
    ++p->pos;
    R2I2_CALL(parse_expr(p, v, depth + 1));
    if (p->s[p->pos] != ')')
      return parse_error(p, "missing \")\"");
    ++p->pos;
    return 0;
  }
  if (isdigit((unsigned char)*c)) {
    /* "1", as in "1/K"; any other number would silently rescale the value. */
    char *end;
    errno = 0;
    long n = strtol(c, &end, 10);
    if (errno || n != 1)
      return parse_error(p, "the only number allowed in a unit is 1, as in \"1/K\"");
    p->pos += (size_t)(end - c);
    unit_one(v);
    return 0;
  }
  if (symbol_char_len(c) > 0)
    return parse_symbol(p, v);
  if (*c == '\0')
    return parse_error(p, "expected a unit at the end");
  char what[64];
  snprintf(what, sizeof what, "expected a unit at \"%.20s\"", c);
  return parse_error(p, what);
}

static int parse_term(unit_parser *p, unit_value *v, int depth)
{
  R2I2_CALL(parse_factor(p, v, depth));
  const char *c = p->s + p->pos;
  int power;
  if (*c == '^') {
    ++c;
    int sign = 1;
    if (*c == '-' || *c == '+')
      sign = *c++ == '-' ? -1 : 1;
    if (!isdigit((unsigned char)*c))
      return parse_error(p, "expected an integer exponent after \"^\"");
    power = 0;
    while (isdigit((unsigned char)*c)) {
      power = 10 * power + (*c++ - '0');
      if (power > MAX_EXPONENT)
        return parse_error(p, "an exponent is out of range");
    }
    power *= sign;
  } else if (strncmp(c, "\xc2\xb2", 2) == 0) {
    power = 2, c += 2;
  } else if (strncmp(c, "\xc2\xb3", 2) == 0) {
    power = 3, c += 2;
  } else {
    return 0;
  }
  p->pos = (size_t)(c - p->s);
  unit_value base = *v;
  unit_one(v);
  for (int i = 0; i < abs(power); ++i)
    R2I2_CALL(combine(p, v, &base, power > 0 ? 1 : -1));
  return 0;
}

static int parse_expr(unit_parser *p, unit_value *v, int depth)
{
  R2I2_CALL(parse_term(p, v, depth));
  for (;;) {
    size_t spaces = 0;
    while (p->s[p->pos] == ' ' || p->s[p->pos] == '\t')
      ++p->pos, ++spaces;
    char c = p->s[p->pos];
    int sign;
    if (c == '*' || c == '.' || c == '/') {
      sign = c == '/' ? -1 : 1;
      ++p->pos;
      while (p->s[p->pos] == ' ' || p->s[p->pos] == '\t')
        ++p->pos;
    } else if (c == '\0' || c == ')') {
      return 0;
    } else if (spaces > 0 && (c == '(' || isdigit((unsigned char)c) ||
                              symbol_char_len(p->s + p->pos) > 0)) {
      sign = 1; /* "Pa s" */
    } else {
      char what[64];
      snprintf(what, sizeof what, "unexpected \"%.20s\"", p->s + p->pos);
      return parse_error(p, what);
    }
    unit_value w;
    R2I2_CALL(parse_term(p, &w, depth));
    R2I2_CALL(combine(p, v, &w, sign));
  }
}

/* Parse unit (already trimmed of surrounding blanks); whole is quoted in messages. */
static int unit_parse(const char *unit, const char *whole, unit_value *v)
{
  unit_parser p = {unit, 0, whole};
  unit_one(v);
  R2I2_CHECK(unit[0], R2I2_UNIT, "empty unit in \"%s\"", whole);
  R2I2_CALL(parse_expr(&p, v, 0));
  if (unit[p.pos] == ')')
    return parse_error(&p, "unmatched \")\"");
  /* An affine temperature keeps its zero only when it is the whole unit. */
  for (size_t i = 0; i < sizeof unit_table / sizeof unit_table[0]; ++i)
    if (unit_table[i].zero != 0 && strcmp(unit, unit_table[i].sym) == 0)
      v->zero = unit_table[i].zero;
  return 0;
}

/* x * 10^k with one rounding while 10^|k| is exact (|k| <= 22). */
static double scale_pow10(double x, int k)
{
  static const double exact[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                 1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  int a = abs(k);
  double p = a <= 22 ? exact[a] : pow(10.0, a);
  return k >= 0 ? x * p : x / p;
}

static int copy_trimmed(const char *in, char *out, size_t n, const char *whole)
{
  while (isspace((unsigned char)*in))
    ++in;
  size_t len = strlen(in);
  while (len > 0 && isspace((unsigned char)in[len - 1]))
    --len;
  R2I2_CHECK(len < n, R2I2_UNIT, "unit \"%s\" is too long (at most %zu characters)", whole,
             n - 1);
  memcpy(out, in, len);
  out[len] = '\0';
  return 0;
}

int r2i2_unit_parse(const char *unit, double *scale, double *offset, r2i2_dim *dim)
{
  R2I2_CHECK(unit, R2I2_UNIT, "no unit given");
  char buf[256];
  R2I2_CALL(copy_trimmed(unit, buf, sizeof buf, unit));
  unit_value v;
  R2I2_CALL(unit_parse(buf, buf, &v));
  double s = scale_pow10(v.mant, v.exp10);
  if (scale)
    *scale = s;
  if (offset)
    *offset = v.zero * s;
  if (dim)
    for (int i = 0; i < 6; ++i)
      dim->e[i] = (signed char)v.e[i];
  return 0;
}

/* ---- quantities ---- */

static int dims_equal(const int *e, const signed char *f)
{
  for (int i = 0; i < DIM_N; ++i)
    if (e[i] != f[i])
      return 0;
  return 1;
}

/* "a power", "an energy per area or force per length", or "has dimension m^5". */
static void describe_dim(const int *e, char *buf, size_t n)
{
  size_t len = 0;
  buf[0] = '\0';
  for (int q = 0; q < R2I2_Q_COUNT; ++q) {
    if (quantity_table[q].alias || !dims_equal(e, quantity_table[q].e))
      continue;
    const char *name = quantity_table[q].name;
    if (len == 0)
      len += (size_t)snprintf(buf, n, "is %s %s", article(name), name);
    else if (len < n)
      len += (size_t)snprintf(buf + len, n - len, " or %s", name);
  }
  if (len > 0)
    return;
  static const char *const base[DIM_N] = {"m", "kg", "s", "K", "A", "mol", "rad"};
  len = (size_t)snprintf(buf, n, "has dimension");
  for (int i = 0; i < DIM_N && len < n; ++i) {
    if (e[i] == 1)
      len += (size_t)snprintf(buf + len, n - len, " %s", base[i]);
    else if (e[i] != 0)
      len += (size_t)snprintf(buf + len, n - len, " %s^%d", base[i], e[i]);
  }
}

static int expected(r2i2_quantity q, char *buf, size_t n)
{
  const quantity_entry *Q = &quantity_table[q];
  if (Q->si_unit[0])
    return snprintf(buf, n, "%s %s (%s)", article(Q->name), Q->name, Q->si_unit);
  return snprintf(buf, n, "%s %s", article(Q->name), Q->name);
}

/* What a bare number most likely meant: the first of a quantity's candidate units (SI
 * first) in which it is a plausible value for an inflatable of fabric and copper
 * taffeta, |SI value| in [lo, hi]. A number plausible in none gets no unit suggested:
 * advice that, followed, reads "-80000 kPa" for a vacuum is worse than none. */
typedef struct {
  double lo, hi;
  const char *units[3];
} advice_entry;

static const advice_entry advice_table[R2I2_Q_COUNT] = {
    [R2I2_Q_LENGTH] = {1e-6, 10, {"m", "mm"}},
    [R2I2_Q_AREA] = {1e-12, 10, {"m^2", "mm^2"}},
    [R2I2_Q_TIME] = {1e-6, 1e7, {"s"}},
    [R2I2_Q_TEMPERATURE] = {200, 1500, {"K", "degC"}},
    [R2I2_Q_PRESSURE] = {100, 1e12, {"Pa", "kPa"}},
    [R2I2_Q_POWER] = {1e-4, 1e5, {"W"}},
    [R2I2_Q_AREAL_DENSITY] = {1e-4, 10, {"kg/m^2", "g/m^2"}},
    [R2I2_Q_MOLAR_ENERGY] = {1e3, 1e7, {"J/mol", "kJ/mol"}},
    [R2I2_Q_ANGLE] = {0, 360 * PI_OVER_180, {"deg"}},
};

/* The unit to suggest for the bare number x, or NULL when no unit makes it plausible. */
static const char *advised_unit(double x, r2i2_quantity q)
{
  const advice_entry *a = &advice_table[q];
  if (!a->units[0]) /* no table entry: the quantity's SI unit, whatever the number */
    return quantity_table[q].si_unit[0] ? quantity_table[q].si_unit : NULL;
  for (int k = 0; k < 3 && a->units[k]; ++k) {
    unit_value v;
    if (unit_parse(a->units[k], a->units[k], &v) < 0) {
      r2i2_error_clear();
      continue;
    }
    double y = q == R2I2_Q_TEMPERATURE ? (x + v.zero) * v.mant : x * v.mant;
    y = fabs(scale_pow10(y, v.exp10));
    if ((x == 0 && q != R2I2_Q_TEMPERATURE) || (y >= a->lo && y <= a->hi))
      return a->units[k];
  }
  return NULL;
}

/* Accept [+-] digits [. digits] [e [+-] digits] (or a leading '.'); nothing else, so
 * "nan", "inf" and hexadecimal are refused. Returns the length, 0 when none. */
static size_t scan_number(const char *s)
{
  size_t i = 0, digits = 0;
  if (s[i] == '+' || s[i] == '-')
    ++i;
  while (isdigit((unsigned char)s[i]))
    ++i, ++digits;
  if (s[i] == '.') {
    ++i;
    while (isdigit((unsigned char)s[i]))
      ++i, ++digits;
  }
  if (digits == 0)
    return 0;
  if (s[i] == 'e' || s[i] == 'E') {
    size_t j = i + 1;
    if (s[j] == '+' || s[j] == '-')
      ++j;
    if (isdigit((unsigned char)s[j])) {
      while (isdigit((unsigned char)s[j]))
        ++j;
      i = j;
    }
  }
  return i;
}

int r2i2_quantity_parse(const char *text, r2i2_quantity q, double *si)
{
  R2I2_CHECK(quantity_valid(q), R2I2_INTERNAL, "unknown quantity %d", (int)q);
  R2I2_CHECK(si, R2I2_INTERNAL, "r2i2_quantity_parse: NULL result pointer");
  const quantity_entry *Q = &quantity_table[q];
  const char *example = Q->example[0] ? Q->example : "";
  char want[128];
  expected(q, want, sizeof want);

  char whole[256];
  R2I2_CALL(copy_trimmed(text ? text : "", whole, sizeof whole, text ? text : ""));
  R2I2_CHECK(whole[0], R2I2_UNIT, "empty value; expected %s such as \"1%s%s\"",
             want, example[0] ? " " : "", example);

  size_t nlen = scan_number(whole);
  R2I2_CHECK(nlen > 0, R2I2_UNIT, "\"%s\" does not start with a number; expected %s such as "
             "\"1%s%s\"", whole, want, example[0] ? " " : "", example);
  R2I2_CHECK(nlen < MAX_NUMBER, R2I2_UNIT, "the number in \"%s\" is too long", whole);
  char number[MAX_NUMBER];
  memcpy(number, whole, nlen);
  number[nlen] = '\0';
  errno = 0;
  double x = strtod(number, NULL);
  R2I2_CHECK(errno != ERANGE && isfinite(x), R2I2_UNIT,
             "the number %s in \"%s\" is out of range for a double", number, whole);

  const char *unit = whole + nlen;
  while (isspace((unsigned char)*unit))
    ++unit;
  if (*unit == '\0') {
    if (q != R2I2_Q_DIMENSIONLESS) {
      const char *advice = advised_unit(x, q);
      if (advice)
        R2I2_FAIL(R2I2_UNIT, "\"%s\" has no unit; expected %s %s such as \"%s %s\"", whole,
                  article(Q->name), Q->name, number, advice);
      R2I2_FAIL(R2I2_UNIT, "\"%s\" has no unit; expected %s %s with a unit, such as \"1 %s\" "
                "(no unit makes %s a plausible %s)", whole, article(Q->name), Q->name, example,
                number, Q->name);
    }
    *si = x;
    return 0;
  }

  unit_value v;
  R2I2_CALL(unit_parse(unit, whole, &v));
  if (!dims_equal(v.e, Q->e)) {
    char have[160];
    describe_dim(v.e, have, sizeof have);
    R2I2_FAIL(R2I2_UNIT, "\"%s\" %s, expected %s", whole, have, want);
  }
  double y = x * v.mant;
  if (q == R2I2_Q_TEMPERATURE && v.zero != 0)
    y = (x + v.zero) * v.mant;
  y = scale_pow10(y, v.exp10);
  R2I2_CHECK(isfinite(y), R2I2_UNIT, "\"%s\" is out of range in SI units", whole);
  *si = y;
  return 0;
}

const char *r2i2_quantity_format(double si, r2i2_quantity q, char *buf, size_t n)
{
  if (!buf || n == 0)
    return buf;
  const char *unit = r2i2_quantity_si_unit(q);
  if (unit[0])
    snprintf(buf, n, "%.6g %s", si, unit);
  else
    snprintf(buf, n, "%.6g", si);
  return buf;
}
