/* Import of SVG drawings (Inkscape, Illustrator) into metre-scale polylines.
 *
 * A small XML tokenizer (declaration, processing instructions, comments, DOCTYPE with
 * an internal subset, CDATA, namespaced names, the five XML entities and character
 * references, self-closing tags) feeds a one-pass walk over the elements with a stack
 * of current transforms. Curves are flattened in output coordinates: cubic Béziers by
 * adaptive subdivision until both control points lie within tol of the chord (the
 * convex-hull property bounds the curve by them), quadratics by exact elevation to
 * cubics, elliptical arcs by uniform steps in the ellipse parameter sized from the
 * largest semi-axis after the transform. Numbers are read with strtod, which assumes
 * the C numeric locale (the default unless a program calls setlocale). */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "core/error.h"
#include "geom/svg.h"

static const double pi = 3.14159265358979323846;
static const double mm_per_px = 25.4 / 96;
enum { NAME_MAX_LEN = 128, MAX_SUBDIVISION = 18 };

/* x' = a x + c y + e, y' = b x + d y + f (SVG's matrix(a b c d e f)). */
typedef struct {
  double a, b, c, d, e, f;
} affine;

static const affine identity = {1, 0, 0, 1, 0, 0};

static affine affine_mul(affine m, affine n) /* m after n */
{
  return (affine){m.a * n.a + m.c * n.b, m.b * n.a + m.d * n.b,
                  m.a * n.c + m.c * n.d, m.b * n.c + m.d * n.d,
                  m.a * n.e + m.c * n.f + m.e, m.b * n.e + m.d * n.f + m.f};
}

static r2i2_point affine_apply(const affine *m, double x, double y)
{
  return (r2i2_point){m->a * x + m->c * y + m->e, m->b * x + m->d * y + m->f};
}

/* ---- the parser ---- */

typedef struct {
  char *name, *value;
  int line;
} svg_attr;

typedef struct {
  svg_attr *a;
  int n, cap;
} svg_attrs;

typedef struct {
  char name[NAME_MAX_LEN];
  int line;
  affine ctm;
  int skip;
  char layer[64];
  int depth;
} svg_frame;

typedef struct {
  r2i2_point *pts;
  int n, cap;
} point_buf;

typedef struct {
  const char *file;
  const char *s;
  size_t len, pos;
  int line;
  double tol;
  r2i2_svg *out;
  int cap;
  svg_frame *stack;
  int depth, stack_cap;
  int root_done;
  int nelements; /* drawing elements seen */
} svg_parser;

/* Everything the path code needs about the element being drawn. */
typedef struct {
  svg_parser *p;
  affine ctm;
  const char *id, *layer;
  int line;         /* line of the attribute being read */
  const char *text; /* start of that attribute, for line counting */
  int element;      /* index of the element in the file (shapes of one element share it) */
  int start_line;   /* line the element starts on */
} svg_element;

static int svg_fail(const svg_parser *p, int line, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static int svg_fail(const svg_parser *p, int line, const char *fmt, ...)
{
  char msg[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return r2i2_error_set(R2I2_CASE, __FILE__, __LINE__, __func__, "%s:%d: %s", p->file, line,
                        msg);
}

static int line_at(const svg_element *el, const char *where)
{
  int line = el->line;
  for (const char *c = el->text; c && c < where && *c; ++c)
    line += *c == '\n';
  return line;
}

/* ---- numbers and small lexing helpers ---- */

static int is_space(char c)
{
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f';
}

static const char *skip_space(const char *s)
{
  while (is_space(*s))
    ++s;
  return s;
}

/* Whitespace, at most one comma, whitespace. */
static const char *skip_comma_space(const char *s)
{
  s = skip_space(s);
  if (*s == ',')
    s = skip_space(s + 1);
  return s;
}

static int is_digit(char c)
{
  return c >= '0' && c <= '9';
}

/* An SVG number at *s (no leading space skipped): sign? (digits ('.' digits?)? | '.'
 * digits) exponent?. "1.5.5" reads 1.5 then .5; "10-5" reads 10 then -5. */
static int read_number(const char **s, double *v)
{
  const char *c = *s;
  if (*c == '+' || *c == '-')
    ++c;
  int digits = 0;
  while (is_digit(*c))
    ++c, ++digits;
  if (*c == '.') {
    ++c;
    while (is_digit(*c))
      ++c, ++digits;
  }
  if (!digits)
    return 0;
  if (*c == 'e' || *c == 'E') {
    const char *e = c + 1;
    if (*e == '+' || *e == '-')
      ++e;
    if (is_digit(*e)) {
      while (is_digit(*e))
        ++e;
      c = e;
    }
  }
  char buf[64];
  size_t n = (size_t)(c - *s);
  if (n >= sizeof buf)
    return 0;
  memcpy(buf, *s, n);
  buf[n] = '\0';
  *v = strtod(buf, NULL);
  *s = c;
  return isfinite(*v);
}

static int starts_number(char c)
{
  return is_digit(c) || c == '.' || c == '+' || c == '-';
}

/* mm per unit for a CSS unit name of length n (n == 0: unitless, px); 0 if unknown. */
static double unit_mm(const char *u, size_t n)
{
  static const struct {
    const char *name;
    double mm;
  } units[] = {{"mm", 1}, {"cm", 10}, {"in", 25.4}, {"pt", 25.4 / 72},
               {"pc", 25.4 / 6}, {"px", 25.4 / 96}};
  if (n == 0)
    return mm_per_px;
  for (size_t i = 0; i < sizeof units / sizeof units[0]; ++i)
    if (strlen(units[i].name) == n && !strncmp(units[i].name, u, n))
      return units[i].mm;
  return 0;
}

/* Parse value as a length: in mm for the page size (user == 0), in user units (px)
 * for element geometry (user == 1, where unitless and px values stay exact). */
static int parse_length(const svg_parser *p, const char *name, const char *value, int line,
                        int user, double *out)
{
  const char *s = skip_space(value);
  double v;
  if (!read_number(&s, &v))
    return svg_fail(p, line, "%s=\"%s\" is not a length (expected a number with an "
                    "optional unit mm, cm, in, pt, pc or px)", name, value);
  const char *u = s;
  while (*s && !is_space(*s))
    ++s;
  size_t n = (size_t)(s - u);
  double mm = unit_mm(u, n);
  if (mm == 0 || *skip_space(s))
    return svg_fail(p, line, "%s=\"%s\": unknown unit '%.*s' (expected mm, cm, in, pt, pc "
                    "or px)", name, value, (int)n, u);
  if (!user)
    *out = v * mm;
  else if (n == 0 || mm == mm_per_px)
    *out = v;
  else
    *out = v * mm / mm_per_px;
  return 0;
}

/* ---- point buffer and shape output ---- */

static int buf_push(point_buf *b, r2i2_point q)
{
  if (b->n > 0 && b->pts[b->n - 1].x == q.x && b->pts[b->n - 1].y == q.y)
    return 0;
  if (b->n == b->cap) {
    int cap = b->cap ? 2 * b->cap : 64;
    r2i2_point *grown = realloc(b->pts, (size_t)cap * sizeof *grown);
    R2I2_CHECK(grown, R2I2_MEMORY, "cannot grow a flattened path to %d points", cap);
    b->pts = grown;
    b->cap = cap;
  }
  b->pts[b->n++] = q;
  return 0;
}

/* Hand the points of a finished subpath to a new shape and empty the buffer. */
static int emit_shape(svg_element *el, point_buf *b, int closed)
{
  if (closed && b->n > 1 && b->pts[b->n - 1].x == b->pts[0].x &&
      b->pts[b->n - 1].y == b->pts[0].y)
    --b->n;
  if (b->n < 2) {
    b->n = 0;
    return 0;
  }
  r2i2_svg *out = el->p->out;
  if (out->n == el->p->cap) {
    int cap = el->p->cap ? 2 * el->p->cap : 16;
    r2i2_svg_shape *grown = realloc(out->shapes, (size_t)cap * sizeof *grown);
    R2I2_CHECK(grown, R2I2_MEMORY, "cannot grow the SVG to %d shapes", cap);
    out->shapes = grown;
    el->p->cap = cap;
  }
  r2i2_svg_shape *sh = &out->shapes[out->n];
  memset(sh, 0, sizeof *sh);
  snprintf(sh->id, sizeof sh->id, "%s", el->id ? el->id : "");
  snprintf(sh->layer, sizeof sh->layer, "%s", el->layer ? el->layer : "");
  sh->closed = closed;
  sh->element = el->element;
  sh->line = el->start_line;
  sh->path.pts = malloc((size_t)b->n * sizeof *sh->path.pts);
  R2I2_CHECK(sh->path.pts, R2I2_MEMORY, "cannot allocate a path of %d points", b->n);
  memcpy(sh->path.pts, b->pts, (size_t)b->n * sizeof *b->pts);
  sh->path.n = b->n;
  out->n++;
  b->n = 0;
  return 0;
}

/* ---- flattening, in output coordinates ---- */

static double segment_distance(r2i2_point q, r2i2_point a, r2i2_point b)
{
  double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((q.x - a.x) * dx + (q.y - a.y) * dy) / l2 : 0;
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  return hypot(q.x - a.x - t * dx, q.y - a.y - t * dy);
}

static r2i2_point mid(r2i2_point a, r2i2_point b)
{
  return (r2i2_point){0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
}

static int flatten_cubic(point_buf *b, r2i2_point p0, r2i2_point p1, r2i2_point p2,
                         r2i2_point p3, double tol, int depth)
{
  if (depth >= MAX_SUBDIVISION ||
      (segment_distance(p1, p0, p3) <= tol && segment_distance(p2, p0, p3) <= tol))
    return buf_push(b, p3);
  r2i2_point a = mid(p0, p1), m = mid(p1, p2), c = mid(p2, p3);
  r2i2_point ab = mid(a, m), bc = mid(m, c), q = mid(ab, bc);
  R2I2_CALL(flatten_cubic(b, p0, a, ab, q, tol, depth + 1));
  return flatten_cubic(b, q, bc, c, p3, tol, depth + 1);
}

/* Largest singular value of the 2x2 matrix [m00 m01; m10 m11]. */
static double sigma_max(double m00, double m01, double m10, double m11)
{
  double s = m00 * m00 + m01 * m01 + m10 * m10 + m11 * m11;
  double det = m00 * m11 - m01 * m10;
  return sqrt(0.5 * (s + sqrt(fmax(0, s * s - 4 * det * det))));
}

/* Arc of the ellipse (centre, radii, rotation phi) from t0 through dt, drawn with
 * uniform steps: the chord error of the image of a circle step is at most
 * R (1 - cos(step/2)) with R the largest semi-axis after the transform. The last
 * point is end (exactly). */
static int flatten_ellipse(point_buf *b, const affine *m, double cx, double cy, double rx,
                           double ry, double phi, double t0, double dt, r2i2_point end,
                           double tol)
{
  double cp = cos(phi), sp = sin(phi);
  double R = sigma_max((m->a * cp + m->c * sp) * rx, (-m->a * sp + m->c * cp) * ry,
                       (m->b * cp + m->d * sp) * rx, (-m->b * sp + m->d * cp) * ry);
  double step = tol < R ? 2 * acos(1 - tol / R) : pi / 2;
  step = fmin(step, pi / 2);
  double nf = ceil(fabs(dt) / step);
  if (!(nf <= 1e7)) /* also a radius so large that the step underflows to 0 */
    R2I2_FAIL(R2I2_CASE, "an arc of radius %.3g m would need more than 1e7 segments at "
                         "tolerance %g m", R, tol);
  int n = nf < 1 ? 1 : (int)nf;
  for (int i = 1; i < n; ++i) {
    double t = t0 + dt * i / n, ct = cos(t), st = sin(t);
    R2I2_CALL(buf_push(b, affine_apply(m, cx + rx * cp * ct - ry * sp * st,
                                       cy + rx * sp * ct + ry * cp * st)));
  }
  return buf_push(b, end);
}

/* SVG elliptical arc from (x1, y1) to (x2, y2), user coordinates (implementation notes
 * F.6.5 and F.6.6: out-of-range radii are scaled up). */
static int flatten_arc(point_buf *b, const affine *m, double x1, double y1, double rx,
                       double ry, double phi_deg, int large, int sweep, double x2, double y2,
                       double tol)
{
  r2i2_point end = affine_apply(m, x2, y2);
  if (x1 == x2 && y1 == y2)
    return 0;
  rx = fabs(rx);
  ry = fabs(ry);
  if (rx == 0 || ry == 0)
    return buf_push(b, end);
  double phi = phi_deg * pi / 180, cp = cos(phi), sp = sin(phi);
  double hx = 0.5 * (x1 - x2), hy = 0.5 * (y1 - y2);
  double xp = cp * hx + sp * hy, yp = -sp * hx + cp * hy;
  double lambda = xp * xp / (rx * rx) + yp * yp / (ry * ry);
  /* when the radii just span the chord the centre is its midpoint; within 1e-14 of
   * that, rounding in lambda would move the centre by sqrt(1 - lambda) r, so snap */
  double k = 0;
  if (lambda > 1 - 1e-14) {
    rx *= sqrt(lambda);
    ry *= sqrt(lambda);
  } else {
    double num = rx * rx * ry * ry - rx * rx * yp * yp - ry * ry * xp * xp;
    double den = rx * rx * yp * yp + ry * ry * xp * xp;
    k = sqrt(fmax(0, num / den)) * (large != sweep ? 1 : -1);
  }
  double cxp = k * rx * yp / ry, cyp = -k * ry * xp / rx;
  double cx = cp * cxp - sp * cyp + 0.5 * (x1 + x2);
  double cy = sp * cxp + cp * cyp + 0.5 * (y1 + y2);
  double t1 = atan2((yp - cyp) / ry, (xp - cxp) / rx);
  double t2 = atan2((-yp - cyp) / ry, (-xp - cxp) / rx);
  double dt = t2 - t1;
  if (sweep && dt < 0)
    dt += 2 * pi;
  else if (!sweep && dt > 0)
    dt -= 2 * pi;
  return flatten_ellipse(b, m, cx, cy, rx, ry, phi, t1, dt, end, tol);
}

/* ---- path data ---- */

static int path_error(svg_element *el, const char *d, const char *at, const char *what)
{
  return svg_fail(el->p, line_at(el, at), "bad path data \"%.40s%s\"%s%s%s: %s at \"%.12s\"",
                  d, strlen(d) > 40 ? "..." : "", el->id && *el->id ? " in '" : "",
                  el->id && *el->id ? el->id : "", el->id && *el->id ? "'" : "", what,
                  *at ? at : "end of data");
}

static int path_numbers(svg_element *el, const char *d, const char **s, int n, double *v,
                        const int *flags)
{
  for (int i = 0; i < n; ++i) {
    *s = i ? skip_comma_space(*s) : skip_space(*s);
    if (flags && flags[i]) {
      if (**s != '0' && **s != '1')
        return path_error(el, d, *s, "expected an arc flag 0 or 1");
      v[i] = **s - '0';
      ++*s;
    } else if (!read_number(s, &v[i])) {
      return path_error(el, d, *s, "expected a number");
    }
  }
  return 0;
}

/* Parse path data d, emitting one shape per subpath (closed when it ends in Z). */
static int parse_path(svg_element *el, const char *d, point_buf *b)
{
  static const int arc_flags[7] = {0, 0, 0, 1, 1, 0, 0};
  const affine *m = &el->ctm;
  double tol = el->p->tol;
  double cx = 0, cy = 0, sx = 0, sy = 0, qx = 0, qy = 0; /* current, start, last control */
  char prev = 0, cmd = 0;
  int open = 0; /* a subpath has points not yet emitted */
  const char *s = skip_space(d);
  if (!*s)
    return 0;
  if (*s != 'M' && *s != 'm')
    return path_error(el, d, s, "path data must start with M or m");
  while (*s) {
    if ((*s >= 'A' && *s <= 'Z') || (*s >= 'a' && *s <= 'z')) {
      cmd = *s++;
      if (!strchr("MmLlHhVvCcSsQqTtAaZz", cmd))
        return path_error(el, d, s - 1, "unknown command");
    } else if (!starts_number(*s) || !cmd || cmd == 'Z' || cmd == 'z') {
      return path_error(el, d, s, "expected a command");
    }
    char lc = (char)(cmd | 0x20);
    if (!open && lc != 'm' && lc != 'z') { /* drawing right after Z: from the start */
      b->n = 0;
      R2I2_CALL(buf_push(b, affine_apply(m, sx, sy)));
      open = 1;
    }
    int rel = cmd >= 'a';
    double ox = rel ? cx : 0, oy = rel ? cy : 0, v[7];
    switch (lc) {
    case 'm':
      R2I2_CALL(path_numbers(el, d, &s, 2, v, NULL));
      if (open)
        R2I2_CALL(emit_shape(el, b, 0));
      cx = sx = ox + v[0];
      cy = sy = oy + v[1];
      b->n = 0;
      R2I2_CALL(buf_push(b, affine_apply(m, cx, cy)));
      open = 1;
      cmd = rel ? 'l' : 'L'; /* further pairs are line-tos */
      break;
    case 'z':
      if (open)
        R2I2_CALL(emit_shape(el, b, 1));
      cx = sx;
      cy = sy;
      open = 0;
      break;
    case 'l':
    case 'h':
    case 'v': {
      int k = (cmd | 0x20) == 'l' ? 2 : 1;
      R2I2_CALL(path_numbers(el, d, &s, k, v, NULL));
      if ((cmd | 0x20) == 'l') {
        cx = ox + v[0];
        cy = oy + v[1];
      } else if ((cmd | 0x20) == 'h') {
        cx = ox + v[0];
      } else {
        cy = oy + v[0];
      }
      break;
    }
    case 'c':
    case 's':
    case 'q':
    case 't': {
      char c = (char)(cmd | 0x20);
      int k = c == 'c' ? 6 : (c == 't' ? 2 : 4);
      R2I2_CALL(path_numbers(el, d, &s, k, v, NULL));
      double x1 = cx, y1 = cy, x2 = cx, y2 = cy, x = cx, y = cy;
      char pc = (char)(prev | 0x20);
      if (c == 's' || c == 't') { /* reflect the previous control point */
        int same = c == 's' ? (pc == 'c' || pc == 's') : (pc == 'q' || pc == 't');
        x1 = same ? 2 * cx - qx : cx;
        y1 = same ? 2 * cy - qy : cy;
      }
      if (c == 'c') {
        x1 = ox + v[0], y1 = oy + v[1], x2 = ox + v[2], y2 = oy + v[3];
        x = ox + v[4], y = oy + v[5];
      } else if (c == 's') {
        x2 = ox + v[0], y2 = oy + v[1], x = ox + v[2], y = oy + v[3];
      } else if (c == 'q') {
        x1 = ox + v[0], y1 = oy + v[1], x = ox + v[2], y = oy + v[3];
        x2 = x1, y2 = y1;
      } else {
        x = ox + v[0], y = oy + v[1];
        x2 = x1, y2 = y1;
      }
      r2i2_point p0 = affine_apply(m, cx, cy), p3 = affine_apply(m, x, y), p1, p2;
      if (c == 'q' || c == 't') { /* elevate: control points 2/3 of the way to q */
        r2i2_point q = affine_apply(m, x1, y1);
        p1 = (r2i2_point){p0.x + 2.0 / 3 * (q.x - p0.x), p0.y + 2.0 / 3 * (q.y - p0.y)};
        p2 = (r2i2_point){p3.x + 2.0 / 3 * (q.x - p3.x), p3.y + 2.0 / 3 * (q.y - p3.y)};
      } else {
        p1 = affine_apply(m, x1, y1);
        p2 = affine_apply(m, x2, y2);
      }
      R2I2_CALL(flatten_cubic(b, p0, p1, p2, p3, tol, 0));
      qx = x2; /* the control point S and T reflect */
      qy = y2;
      cx = x;
      cy = y;
      break;
    }
    case 'a': {
      R2I2_CALL(path_numbers(el, d, &s, 7, v, arc_flags));
      double x = ox + v[5], y = oy + v[6];
      int rc = flatten_arc(b, m, cx, cy, v[0], v[1], v[2], (int)v[3], (int)v[4], x, y, tol);
      if (rc < 0)
        return r2i2_error_prefix(rc, "%s:%d: path%s%s: ", el->p->file, line_at(el, s),
                                 el->id && *el->id ? " " : "", el->id ? el->id : "");
      cx = x;
      cy = y;
      break;
    }
    }
    if (lc == 'l' || lc == 'h' || lc == 'v')
      R2I2_CALL(buf_push(b, affine_apply(m, cx, cy)));
    prev = cmd;
    s = skip_comma_space(s);
  }
  if (open)
    R2I2_CALL(emit_shape(el, b, 0));
  return 0;
}

/* ---- attributes ---- */

static const char *attr_get(const svg_attrs *at, const char *name)
{
  for (int i = 0; i < at->n; ++i)
    if (!strcmp(at->a[i].name, name))
      return at->a[i].value;
  return NULL;
}

static int attr_line(const svg_attrs *at, const char *name, int fallback)
{
  for (int i = 0; i < at->n; ++i)
    if (!strcmp(at->a[i].name, name))
      return at->a[i].line;
  return fallback;
}

static void attrs_clear(svg_attrs *at)
{
  for (int i = 0; i < at->n; ++i) {
    free(at->a[i].name);
    free(at->a[i].value);
  }
  at->n = 0;
}

/* A length attribute in user units; missing gives 0. */
static int user_length(const svg_parser *p, const svg_attrs *at, const char *name, int line,
                       double *v)
{
  const char *s = attr_get(at, name);
  *v = 0;
  if (!s)
    return 0;
  return parse_length(p, name, s, attr_line(at, name, line), 1, v);
}

/* display="none" or display:none inside style. */
static int is_hidden(const svg_attrs *at)
{
  const char *d = attr_get(at, "display");
  if (d && !strncmp(skip_space(d), "none", 4))
    return 1;
  const char *st = attr_get(at, "style");
  for (const char *c = st; c && (c = strstr(c, "display")); c += 7) {
    if (c != st && c[-1] != ';' && !is_space(c[-1]))
      continue;
    const char *v = skip_space(c + 7);
    if (*v == ':' && !strncmp(skip_space(v + 1), "none", 4))
      return 1;
  }
  return 0;
}

/* transform="matrix(...) translate(...) ..." composed left to right onto *m. */
static int parse_transform(const svg_parser *p, const char *t, int line, affine *m)
{
  static const struct {
    const char *name;
    int nmin, nmax;
  } kinds[] = {{"matrix", 6, 6}, {"translate", 1, 2}, {"scale", 1, 2},
               {"rotate", 1, 3}, {"skewX", 1, 1},     {"skewY", 1, 1}};
  const char *s = skip_space(t);
  while (*s) {
    int k = -1;
    size_t len = 0;
    for (int i = 0; i < 6; ++i) {
      len = strlen(kinds[i].name);
      if (!strncmp(s, kinds[i].name, len)) {
        k = i;
        break;
      }
    }
    if (k < 0)
      return svg_fail(p, line, "transform=\"%s\": unknown transform at \"%.12s\" (expected "
                      "matrix, translate, scale, rotate, skewX or skewY)", t, s);
    s = skip_space(s + len);
    if (*s != '(')
      return svg_fail(p, line, "transform=\"%s\": expected '(' after %s", t, kinds[k].name);
    s = skip_space(s + 1);
    double v[6] = {0};
    int n = 0;
    while (*s != ')') {
      if (n == kinds[k].nmax || !read_number(&s, &v[n]))
        return svg_fail(p, line, "transform=\"%s\": %s takes %d to %d numbers", t,
                        kinds[k].name, kinds[k].nmin, kinds[k].nmax);
      ++n;
      s = skip_comma_space(s);
    }
    if (n < kinds[k].nmin || (k == 3 && n == 2))
      return svg_fail(p, line, "transform=\"%s\": %s takes %s numbers", t, kinds[k].name,
                      k == 3 ? "1 or 3" : (k == 0 ? "6" : "1 or 2"));
    ++s;
    affine x = identity;
    double r;
    switch (k) {
    case 0:
      x = (affine){v[0], v[1], v[2], v[3], v[4], v[5]};
      break;
    case 1:
      x.e = v[0];
      x.f = n > 1 ? v[1] : 0;
      break;
    case 2:
      x.a = v[0];
      x.d = n > 1 ? v[1] : v[0];
      break;
    case 3:
      r = v[0] * pi / 180;
      x = (affine){cos(r), sin(r), -sin(r), cos(r), 0, 0};
      if (n == 3) /* translate(cx cy) rotate(a) translate(-cx -cy) */
        x = affine_mul(affine_mul((affine){1, 0, 0, 1, v[1], v[2]}, x),
                       (affine){1, 0, 0, 1, -v[1], -v[2]});
      break;
    case 4:
      x.c = tan(v[0] * pi / 180);
      break;
    default:
      x.b = tan(v[0] * pi / 180);
      break;
    }
    *m = affine_mul(*m, x);
    s = skip_comma_space(s);
  }
  return 0;
}

/* ---- elements ---- */

/* A shape given as synthesized path data (rect, circle, ellipse, line, polygon). */
static int draw_synthetic(svg_element *el, const char *d, point_buf *b)
{
  el->text = NULL;
  return parse_path(el, d, b);
}

static int count_numbers(const char *s, int *count)
{
  *count = 0;
  s = skip_space(s);
  while (*s) {
    double v;
    if (!read_number(&s, &v))
      return 0;
    ++*count;
    s = skip_comma_space(s);
  }
  return 1;
}

static int draw_shape(svg_parser *p, const char *local, const svg_attrs *at, svg_frame *f)
{
  svg_element el = {p, f->ctm, attr_get(at, "id"), f->layer, f->line, NULL, p->nelements++, f->line};
  point_buf b = {NULL, 0, 0};
  int rc = 0;
  char d[1024];
  double x = 0, y = 0, w = 0, h = 0, rx = 0, ry = 0;
  if (!strcmp(local, "path")) {
    const char *data = attr_get(at, "d");
    if (data) {
      el.line = attr_line(at, "d", f->line);
      el.text = data;
      rc = parse_path(&el, data, &b);
    }
  } else if (!strcmp(local, "rect")) {
    R2I2_CALL_GOTO(rc, done, user_length(p, at, "x", f->line, &x));
    R2I2_CALL_GOTO(rc, done, user_length(p, at, "y", f->line, &y));
    R2I2_CALL_GOTO(rc, done, user_length(p, at, "width", f->line, &w));
    R2I2_CALL_GOTO(rc, done, user_length(p, at, "height", f->line, &h));
    R2I2_CALL_GOTO(rc, done, user_length(p, at, "rx", f->line, &rx));
    R2I2_CALL_GOTO(rc, done, user_length(p, at, "ry", f->line, &ry));
    if (w < 0 || h < 0) {
      rc = svg_fail(p, f->line, "<rect%s%s> has a negative width or height", el.id ? " id=" : "",
                    el.id ? el.id : "");
      goto done;
    }
    if (!attr_get(at, "rx"))
      rx = ry;
    if (!attr_get(at, "ry"))
      ry = rx;
    rx = fmin(fabs(rx), 0.5 * w);
    ry = fmin(fabs(ry), 0.5 * h);
    if (w == 0 || h == 0)
      goto done;
    if (rx > 0 && ry > 0)
      snprintf(d, sizeof d,
               "M%.17g,%.17g H%.17g A%.17g,%.17g 0 0 1 %.17g,%.17g V%.17g "
               "A%.17g,%.17g 0 0 1 %.17g,%.17g H%.17g A%.17g,%.17g 0 0 1 %.17g,%.17g "
               "V%.17g A%.17g,%.17g 0 0 1 %.17g,%.17g Z",
               x + rx, y, x + w - rx, rx, ry, x + w, y + ry, y + h - ry, rx, ry, x + w - rx,
               y + h, x + rx, rx, ry, x, y + h - ry, y + ry, rx, ry, x + rx, y);
    else
      snprintf(d, sizeof d, "M%.17g,%.17g H%.17g V%.17g H%.17g Z", x, y, x + w, y + h, x);
    rc = draw_synthetic(&el, d, &b);
  } else if (!strcmp(local, "circle") || !strcmp(local, "ellipse")) {
    int circle = local[0] == 'c';
    R2I2_CALL_GOTO(rc, done, user_length(p, at, "cx", f->line, &x));
    R2I2_CALL_GOTO(rc, done, user_length(p, at, "cy", f->line, &y));
    R2I2_CALL_GOTO(rc, done, user_length(p, at, circle ? "r" : "rx", f->line, &rx));
    if (circle)
      ry = rx;
    else
      R2I2_CALL_GOTO(rc, done, user_length(p, at, "ry", f->line, &ry));
    if (rx < 0 || ry < 0) {
      rc = svg_fail(p, f->line, "<%s> has a negative radius", local);
      goto done;
    }
    if (rx == 0 || ry == 0)
      goto done;
    snprintf(d, sizeof d, "M%.17g,%.17g A%.17g,%.17g 0 0 1 %.17g,%.17g A%.17g,%.17g 0 0 1 "
             "%.17g,%.17g Z", x + rx, y, rx, ry, x - rx, y, rx, ry, x + rx, y);
    rc = draw_synthetic(&el, d, &b);
  } else if (!strcmp(local, "line")) {
    double x2 = 0, y2 = 0;
    R2I2_CALL_GOTO(rc, done, user_length(p, at, "x1", f->line, &x));
    R2I2_CALL_GOTO(rc, done, user_length(p, at, "y1", f->line, &y));
    R2I2_CALL_GOTO(rc, done, user_length(p, at, "x2", f->line, &x2));
    R2I2_CALL_GOTO(rc, done, user_length(p, at, "y2", f->line, &y2));
    snprintf(d, sizeof d, "M%.17g,%.17g L%.17g,%.17g", x, y, x2, y2);
    rc = draw_synthetic(&el, d, &b);
  } else { /* polygon, polyline: "M" + points (+ "Z") */
    const char *pts = attr_get(at, "points");
    int count = 0, line = attr_line(at, "points", f->line);
    if (!pts)
      goto done;
    if (!count_numbers(pts, &count) || count % 2) {
      rc = svg_fail(p, line, "<%s> points=\"%.40s\" must be pairs of numbers", local, pts);
      goto done;
    }
    if (count < 4)
      goto done;
    size_t n = strlen(pts) + 4;
    char *data = malloc(n);
    R2I2_CHECK_GOTO(rc, done, data, R2I2_MEMORY, "cannot copy the points of a <%s>", local);
    snprintf(data, n, "M%s%s", pts, local[4] == 'g' ? "Z" : "");
    el.line = line;
    rc = draw_synthetic(&el, data, &b);
    free(data);
  }
done:
  free(b.pts);
  return rc;
}

/* The root <svg>: user units to metres, y up (y_out = -y_doc). */
static int setup_root(svg_parser *p, const svg_attrs *at, int line, affine *m)
{
  const char *ws = attr_get(at, "width"), *hs = attr_get(at, "height");
  const char *vb = attr_get(at, "viewBox");
  double W = -1, H = -1; /* mm */
  if (ws)
    R2I2_CALL(parse_length(p, "width", ws, attr_line(at, "width", line), 0, &W));
  if (hs)
    R2I2_CALL(parse_length(p, "height", hs, attr_line(at, "height", line), 0, &H));
  affine v = {mm_per_px, 0, 0, mm_per_px, 0, 0}; /* no viewBox: user units are px */
  if (vb) {
    double box[4];
    const char *s = skip_space(vb);
    int vline = attr_line(at, "viewBox", line);
    for (int i = 0; i < 4; ++i) {
      if (i)
        s = skip_comma_space(s);
      if (!read_number(&s, &box[i]))
        return svg_fail(p, vline, "viewBox=\"%s\" must be four numbers", vb);
    }
    if (*skip_space(s) || box[2] <= 0 || box[3] <= 0)
      return svg_fail(p, vline, "viewBox=\"%s\" must be four numbers with positive width "
                      "and height", vb);
    if (W < 0 && H < 0) {
      W = box[2] * mm_per_px;
      H = box[3] * mm_per_px;
    } else if (W < 0) {
      W = H * box[2] / box[3];
    } else if (H < 0) {
      H = W * box[3] / box[2];
    }
    double sx = W / box[2], sy = H / box[3];
    double ax = 0.5, ay = 0.5;
    int slice = 0, none = 0;
    const char *par = attr_get(at, "preserveAspectRatio");
    if (par) {
      const char *s2 = skip_space(par);
      if (!strncmp(s2, "none", 4)) {
        none = 1;
      } else if (strlen(s2) >= 8 && s2[0] == 'x' && s2[4] == 'Y') {
        ax = !strncmp(s2 + 1, "Min", 3) ? 0 : (!strncmp(s2 + 1, "Max", 3) ? 1 : 0.5);
        ay = !strncmp(s2 + 5, "Min", 3) ? 0 : (!strncmp(s2 + 5, "Max", 3) ? 1 : 0.5);
        slice = strstr(s2, "slice") != NULL;
      }
    }
    if (!none)
      sx = sy = slice ? fmax(sx, sy) : fmin(sx, sy);
    v = (affine){sx, 0, 0, sy, ax * (W - box[2] * sx) - box[0] * sx,
                 ay * (H - box[3] * sy) - box[1] * sy};
  }
  *m = affine_mul((affine){1e-3, 0, 0, -1e-3, 0, 0}, v);
  return 0;
}

static int is_container(const char *local)
{
  return !strcmp(local, "g") || !strcmp(local, "a") || !strcmp(local, "switch") ||
         !strcmp(local, "svg");
}

static int is_shape(const char *local)
{
  static const char *names[] = {"path", "rect", "circle", "ellipse",
                                "polygon", "polyline", "line"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i)
    if (!strcmp(local, names[i]))
      return 1;
  return 0;
}

static int push_frame(svg_parser *p, const svg_frame *f)
{
  if (p->depth == p->stack_cap) {
    int cap = p->stack_cap ? 2 * p->stack_cap : 16;
    svg_frame *grown = realloc(p->stack, (size_t)cap * sizeof *grown);
    R2I2_CHECK(grown, R2I2_MEMORY, "cannot grow the element stack to %d", cap);
    p->stack = grown;
    p->stack_cap = cap;
  }
  p->stack[p->depth++] = *f;
  return 0;
}

static int start_element(svg_parser *p, const char *name, const svg_attrs *at, int line)
{
  svg_frame f;
  memset(&f, 0, sizeof f);
  snprintf(f.name, sizeof f.name, "%s", name);
  f.line = line;
  const char *local = !strncmp(name, "svg:", 4) ? name + 4 : name;
  if (p->depth == 0) {
    if (p->root_done)
      return svg_fail(p, line, "element <%s> after the end of the root <svg>", name);
    if (strcmp(local, "svg"))
      return svg_fail(p, line, "the root element is <%s>, expected <svg>", name);
    R2I2_CALL(setup_root(p, at, line, &f.ctm));
    f.skip = is_hidden(at);
    return push_frame(p, &f);
  }
  const svg_frame *parent = &p->stack[p->depth - 1];
  f.ctm = parent->ctm;
  f.skip = parent->skip;
  f.depth = parent->depth + 1;
  snprintf(f.layer, sizeof f.layer, "%s", parent->layer);
  if (!f.skip && strchr(local, ':'))
    f.skip = 1; /* sodipodi:namedview, inkscape:*, metadata of other vocabularies */
  if (!f.skip && is_hidden(at))
    f.skip = 1;
  if (!f.skip && (is_container(local) || is_shape(local))) {
    const char *t = attr_get(at, "transform");
    if (t)
      R2I2_CALL(parse_transform(p, t, attr_line(at, "transform", line), &f.ctm));
    if (f.depth == 1 && !strcmp(local, "g")) {
      const char *label = attr_get(at, "inkscape:label"), *id = attr_get(at, "id");
      snprintf(f.layer, sizeof f.layer, "%s", label ? label : (id ? id : ""));
    }
    if (is_shape(local)) {
      R2I2_CALL(draw_shape(p, local, at, &f));
      f.skip = 1; /* children of shapes (title, animate) draw nothing */
    }
  } else {
    f.skip = 1; /* defs, clipPath, text, use, ...: not part of the cut pattern */
  }
  return push_frame(p, &f);
}

static int end_element(svg_parser *p, const char *name, int line)
{
  if (p->depth == 0)
    return svg_fail(p, line, "closing tag </%s> without an open element", name);
  const svg_frame *f = &p->stack[p->depth - 1];
  if (strcmp(f->name, name))
    return svg_fail(p, line, "closing tag </%s> does not match <%s> opened on line %d", name,
                    f->name, f->line);
  if (--p->depth == 0)
    p->root_done = 1;
  return 0;
}

/* ---- the tokenizer ---- */

static void advance(svg_parser *p, size_t n)
{
  for (size_t i = 0; i < n && p->pos < p->len; ++i)
    if (p->s[p->pos++] == '\n')
      ++p->line;
}

static int looking_at(const svg_parser *p, const char *lit)
{
  size_t n = strlen(lit);
  return p->pos + n <= p->len && !memcmp(p->s + p->pos, lit, n);
}

/* Skip to just past the terminator; error when the file ends first. */
static int skip_past(svg_parser *p, const char *end, const char *what)
{
  int line = p->line;
  const char *hit = strstr(p->s + p->pos, end);
  if (!hit)
    return svg_fail(p, line, "unterminated %s (no \"%s\" before the end of the file)", what,
                    end);
  advance(p, (size_t)(hit - (p->s + p->pos)) + strlen(end));
  return 0;
}

/* <!DOCTYPE ...> with an optional [internal subset] and quoted strings. */
static int skip_doctype(svg_parser *p)
{
  int line = p->line, bracket = 0;
  char quote = 0;
  while (p->pos < p->len) {
    char c = p->s[p->pos];
    advance(p, 1);
    if (quote) {
      if (c == quote)
        quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[') {
      ++bracket;
    } else if (c == ']') {
      --bracket;
    } else if (c == '>' && bracket <= 0) {
      return 0;
    }
  }
  return svg_fail(p, line, "unterminated <!DOCTYPE declaration");
}

static int is_name_char(char c)
{
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || is_digit(c) || c == '_' ||
         c == ':' || c == '-' || c == '.' || (unsigned char)c >= 0x80;
}

static int read_name(svg_parser *p, char *name, int line, const char *what)
{
  size_t n = 0;
  while (p->pos < p->len && is_name_char(p->s[p->pos])) {
    if (n + 1 >= NAME_MAX_LEN)
      return svg_fail(p, line, "%s name is longer than %d characters", what, NAME_MAX_LEN - 1);
    name[n++] = p->s[p->pos];
    advance(p, 1);
  }
  name[n] = '\0';
  if (n == 0)
    return svg_fail(p, p->line, "expected a %s name at \"%.12s\"", what, p->s + p->pos);
  return 0;
}

/* Decode the five XML entities and character references; other entities (declared in
 * a DOCTYPE, as Illustrator does for namespace URIs) are kept verbatim. */
static char *decode_value(const char *v, size_t n)
{
  char *out = malloc(n + 1);
  if (!out)
    return NULL;
  size_t k = 0;
  static const struct {
    const char *ent;
    char c;
  } named[] = {{"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
  for (size_t i = 0; i < n;) {
    if (v[i] == '&') {
      int done = 0;
      for (size_t e = 0; e < 5 && !done; ++e) {
        size_t len = strlen(named[e].ent);
        if (i + len <= n && !strncmp(v + i, named[e].ent, len)) {
          out[k++] = named[e].c;
          i += len;
          done = 1;
        }
      }
      if (!done && i + 2 < n && v[i + 1] == '#') {
        char *end;
        int hex = v[i + 2] == 'x';
        unsigned long code = strtoul(v + i + 2 + hex, &end, hex ? 16 : 10);
        if (*end == ';' && (size_t)(end - v) < n) {
          out[k++] = code < 128 ? (char)code : '?'; /* only ASCII matters in geometry */
          i = (size_t)(end - v) + 1;
          done = 1;
        }
      }
      if (done)
        continue;
    }
    out[k++] = v[i++];
  }
  out[k] = '\0';
  return out;
}

static int add_attr(svg_parser *p, svg_attrs *at, const char *name, const char *v, size_t n,
                    int line)
{
  if (at->n == at->cap) {
    int cap = at->cap ? 2 * at->cap : 16;
    svg_attr *grown = realloc(at->a, (size_t)cap * sizeof *grown);
    R2I2_CHECK(grown, R2I2_MEMORY, "cannot grow the attribute list to %d", cap);
    at->a = grown;
    at->cap = cap;
  }
  char *nm = strdup(name), *val = decode_value(v, n);
  if (!nm || !val) {
    free(nm);
    free(val);
    R2I2_FAIL(R2I2_MEMORY, "cannot copy attribute %s", name);
  }
  at->a[at->n++] = (svg_attr){nm, val, line};
  return 0;
}

/* A start tag from just after '<'; sets *self_closing. */
static int read_start_tag(svg_parser *p, char *name, svg_attrs *at, int *self_closing)
{
  int line = p->line;
  R2I2_CALL(read_name(p, name, line, "element"));
  for (;;) {
    while (p->pos < p->len && is_space(p->s[p->pos]))
      advance(p, 1);
    if (p->pos >= p->len)
      return svg_fail(p, line, "unterminated tag <%s> (the file ends inside it)", name);
    if (looking_at(p, "/>")) {
      advance(p, 2);
      *self_closing = 1;
      return 0;
    }
    if (looking_at(p, ">")) {
      advance(p, 1);
      *self_closing = 0;
      return 0;
    }
    if (p->s[p->pos] == '<')
      return svg_fail(p, line, "unterminated tag <%s> (found '<' on line %d before '>')", name,
                      p->line);
    char an[NAME_MAX_LEN];
    int aline = p->line;
    R2I2_CALL(read_name(p, an, aline, "attribute"));
    while (p->pos < p->len && is_space(p->s[p->pos]))
      advance(p, 1);
    if (!looking_at(p, "="))
      return svg_fail(p, p->line, "attribute %s of <%s> has no value (expected =\"...\")", an,
                      name);
    advance(p, 1);
    while (p->pos < p->len && is_space(p->s[p->pos]))
      advance(p, 1);
    char q = p->pos < p->len ? p->s[p->pos] : 0;
    if (q != '"' && q != '\'')
      return svg_fail(p, p->line, "value of attribute %s of <%s> must be quoted", an, name);
    advance(p, 1);
    const char *v = p->s + p->pos, *end = memchr(v, q, p->len - p->pos);
    if (!end)
      return svg_fail(p, aline, "unterminated value of attribute %s of <%s>", an, name);
    if (memchr(v, '<', (size_t)(end - v)))
      return svg_fail(p, aline, "value of attribute %s of <%s> contains '<' (unterminated "
                      "quote?)", an, name);
    R2I2_CALL(add_attr(p, at, an, v, (size_t)(end - v), aline));
    advance(p, (size_t)(end - v) + 1);
  }
}

static int parse_document(svg_parser *p)
{
  svg_attrs at = {NULL, 0, 0};
  char name[NAME_MAX_LEN];
  int rc = 0;
  while (p->pos < p->len) {
    if (p->s[p->pos] != '<') {
      const char *next = memchr(p->s + p->pos, '<', p->len - p->pos);
      advance(p, next ? (size_t)(next - (p->s + p->pos)) : p->len - p->pos);
      continue;
    }
    if (looking_at(p, "<!--")) {
      R2I2_CALL_GOTO(rc, done, skip_past(p, "-->", "comment"));
    } else if (looking_at(p, "<![CDATA[")) {
      R2I2_CALL_GOTO(rc, done, skip_past(p, "]]>", "CDATA section"));
    } else if (looking_at(p, "<!")) {
      R2I2_CALL_GOTO(rc, done, skip_doctype(p));
    } else if (looking_at(p, "<?")) {
      R2I2_CALL_GOTO(rc, done, skip_past(p, "?>", "processing instruction"));
    } else if (looking_at(p, "</")) {
      int line = p->line;
      advance(p, 2);
      R2I2_CALL_GOTO(rc, done, read_name(p, name, line, "element"));
      while (p->pos < p->len && is_space(p->s[p->pos]))
        advance(p, 1);
      R2I2_CHECK_GOTO(rc, done, looking_at(p, ">"), R2I2_CASE,
                      "%s:%d: unterminated closing tag </%s>", p->file, line, name);
      advance(p, 1);
      R2I2_CALL_GOTO(rc, done, end_element(p, name, line));
    } else {
      int line = p->line, self_closing = 0;
      advance(p, 1);
      attrs_clear(&at);
      R2I2_CALL_GOTO(rc, done, read_start_tag(p, name, &at, &self_closing));
      R2I2_CALL_GOTO(rc, done, start_element(p, name, &at, line));
      if (self_closing)
        R2I2_CALL_GOTO(rc, done, end_element(p, name, line));
    }
  }
  if (p->depth > 0) {
    const svg_frame *f = &p->stack[p->depth - 1];
    rc = svg_fail(p, f->line, "element <%s> opened here is never closed", f->name);
  } else if (!p->root_done) {
    rc = svg_fail(p, p->line, "no <svg> element in the file");
  }
done:
  attrs_clear(&at);
  free(at.a);
  return rc;
}

/* Largest SVG file read: a laser-cut pattern is kilobytes; this stops /dev/zero or a
 * wrong file from filling memory. */
enum { SVG_MAX_BYTES = 64 << 20 };

static int read_file(const char *path, char **text, size_t *len)
{
  struct stat st; /* before opening: opening a FIFO would block */
  if (stat(path, &st) == 0 && !S_ISREG(st.st_mode))
    R2I2_FAIL(R2I2_CASE, "SVG file '%s' is not a regular file", path);
  FILE *f = fopen(path, "rb");
  if (!f) {
    int missing = errno == ENOENT;
    R2I2_FAIL(missing ? R2I2_MISSING : R2I2_IO, "cannot open SVG file '%s': %s", path,
              strerror(errno));
  }
  size_t cap = 1 << 16, n = 0;
  char *buf = malloc(cap + 1);
  while (buf) {
    n += fread(buf + n, 1, cap - n, f);
    if (n < cap || cap >= SVG_MAX_BYTES)
      break;
    char *grown = realloc(buf, 2 * cap + 1);
    if (!grown) {
      free(buf);
      buf = NULL;
      break;
    }
    buf = grown;
    cap *= 2;
  }
  int err = ferror(f);
  fclose(f);
  if (!buf)
    R2I2_FAIL(R2I2_MEMORY, "cannot read SVG file '%s' into memory", path);
  if (err) {
    free(buf);
    R2I2_FAIL(R2I2_IO, "cannot read SVG file '%s'", path);
  }
  if (n >= SVG_MAX_BYTES) {
    free(buf);
    R2I2_FAIL(R2I2_CASE, "SVG file '%s' is larger than %d MiB; is it the right file?", path,
              SVG_MAX_BYTES >> 20);
  }
  *text = buf;
  *len = n;
  return 0;
}

int r2i2_svg_parse(const char *text, size_t len, const char *name, double tol, r2i2_svg *out)
{
  memset(out, 0, sizeof *out);
  R2I2_CHECK(text && name, R2I2_USAGE, "no SVG text or name given");
  R2I2_CHECK(tol > 0 && isfinite(tol), R2I2_USAGE,
             "SVG chord tolerance %g m must be positive", tol);
  R2I2_CHECK(!memchr(text, '\0', len), R2I2_CASE,
             "SVG file '%s' contains a NUL byte (not a text file?)", name);
  char *copy = malloc(len + 1); /* the tokenizer relies on a terminating NUL */
  R2I2_CHECK(copy, R2I2_MEMORY, "cannot hold SVG file '%s' (%zu bytes) in memory", name, len);
  memcpy(copy, text, len);
  copy[len] = '\0';
  svg_parser p = {.file = name, .s = copy, .len = len, .line = 1, .tol = tol, .out = out};
  int rc = parse_document(&p);
  free(p.stack);
  free(copy);
  if (rc < 0) {
    r2i2_svg_free(out);
    R2I2_CALL(rc);
  }
  if (out->n > 0) {
    out->bbox_lo[0] = out->bbox_lo[1] = INFINITY;
    out->bbox_hi[0] = out->bbox_hi[1] = -INFINITY;
  }
  for (int i = 0; i < out->n; ++i)
    for (int k = 0; k < out->shapes[i].path.n; ++k) {
      r2i2_point q = out->shapes[i].path.pts[k];
      out->bbox_lo[0] = fmin(out->bbox_lo[0], q.x);
      out->bbox_lo[1] = fmin(out->bbox_lo[1], q.y);
      out->bbox_hi[0] = fmax(out->bbox_hi[0], q.x);
      out->bbox_hi[1] = fmax(out->bbox_hi[1], q.y);
    }
  return 0;
}

int r2i2_svg_load(const char *path, double tol, r2i2_svg *out)
{
  memset(out, 0, sizeof *out);
  R2I2_CHECK(path, R2I2_USAGE, "no SVG file name given");
  R2I2_CHECK(tol > 0 && isfinite(tol), R2I2_USAGE,
             "SVG chord tolerance %g m must be positive", tol);
  char *text = NULL;
  size_t len = 0;
  R2I2_CALL(read_file(path, &text, &len));
  int rc = r2i2_svg_parse(text, len, path, tol, out);
  free(text);
  R2I2_CALL(rc);
  return 0;
}

void r2i2_svg_free(r2i2_svg *svg)
{
  if (!svg)
    return;
  for (int i = 0; i < svg->n; ++i)
    r2i2_polyline_free(&svg->shapes[i].path);
  free(svg->shapes);
  memset(svg, 0, sizeof *svg);
}

int r2i2_svg_region(const r2i2_svg *svg, const char *name, r2i2_region *out)
{
  out->n = 0;
  out->polys = NULL;
  r2i2_region acc = {0, NULL};
  int found = 0, rc = 0;
  const r2i2_svg_shape *by_id = NULL; /* the first shape selected by its id */
  for (int i = 0; i < svg->n; ++i) {
    const r2i2_svg_shape *sh = &svg->shapes[i];
    if (!sh->closed || (strcmp(sh->id, name) && strcmp(sh->layer, name)))
      continue;
    /* an id names one element; two elements with one id (a copy-pasted shape) would be
     * merged into one region without a word */
    if (!strcmp(sh->id, name) && strcmp(sh->layer, name)) {
      if (!by_id)
        by_id = sh;
      R2I2_CHECK_GOTO(rc, done, sh->element == by_id->element, R2I2_CASE,
                      "SVG id '%s' is on two elements (lines %d and %d); an id must name one shape: "
                      "rename one, or select a layer",
                      name, by_id->line, sh->line);
    }
    ++found;
    if (sh->path.n < 3)
      continue;
    r2i2_polygon poly = {{sh->path.n, sh->path.pts}, 0, NULL};
    r2i2_region one = {1, &poly}, copy, next;
    R2I2_CALL_GOTO(rc, done, r2i2_region_copy(&one, &copy));
    r2i2_region_normalize(&copy);
    if (copy.polys[0].outer.n < 3 || r2i2_region_area(&copy) <= 0) {
      r2i2_region_free(&copy);
      continue; /* a closed path with no area (a line drawn back on itself) */
    }
    char why[256];
    int valid = r2i2_region_is_valid(&copy, why, sizeof why);
    if (valid != 1) {
      r2i2_region_free(&copy);
      R2I2_CALL_GOTO(rc, done, valid);
      R2I2_CHECK_GOTO(rc, done, 0, R2I2_GEOMETRY,
                      "SVG shape '%s' (layer '%s') is not a valid polygon: %s", sh->id,
                      sh->layer, why);
    }
    rc = r2i2_region_symdifference(&acc, &copy, &next);
    r2i2_region_free(&copy);
    R2I2_CALL_GOTO(rc, done, rc);
    r2i2_region_free(&acc);
    acc = next;
  }
  if (!found) {
    char names[512] = "";
    size_t k = 0;
    for (int i = 0; i < svg->n && k + 1 < sizeof names; ++i) {
      const char *nm = svg->shapes[i].id[0] ? svg->shapes[i].id : svg->shapes[i].layer;
      if (svg->shapes[i].closed && nm[0] && !strstr(names, nm))
        k += (size_t)snprintf(names + k, sizeof names - k, "%s'%s'", k ? ", " : "", nm);
    }
    R2I2_CHECK_GOTO(rc, done, 0, R2I2_CASE,
                    "no closed SVG shape has id or layer '%s' (closed shapes: %s)", name,
                    names[0] ? names : "none");
  }
  *out = acc;
  acc.n = 0;
  acc.polys = NULL;
done:
  r2i2_region_free(&acc);
  return rc;
}
