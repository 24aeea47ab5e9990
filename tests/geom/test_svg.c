/* SVG import: fixtures written the way Inkscape and Illustrator write them, with the
 * bounding boxes and areas worked out by hand (stated next to each check), unit
 * conversion, transforms, path syntax, and malformed files. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "geom/layout.h"
#include "geom/svg.h"

static const double pi = 3.14159265358979323846;
static const double tol = 1e-6; /* chord tolerance, m */

static const char *data(const char *name)
{
  static char path[1024]; /* test-only scratch */
  snprintf(path, sizeof path, "%s/%s", GEOM_TEST_DATA, name);
  return path;
}

static const r2i2_svg_shape *find(const r2i2_svg *s, const char *id, int k)
{
  for (int i = 0; i < s->n; ++i)
    if (!strcmp(s->shapes[i].id, id) && k-- == 0)
      return &s->shapes[i];
  fprintf(stderr, "no shape '%s'\n", id);
  return NULL;
}

/* Bounding box in mm must equal the hand values to rel (an absolute 1e-9 mm floor). */
static void check_bbox(const r2i2_svg *s, double x0, double y0, double x1, double y1)
{
  CHECK_ABS(1e3 * s->bbox_lo[0], x0, 1e-9 + 1e-12 * fabs(x0));
  CHECK_ABS(1e3 * s->bbox_lo[1], y0, 1e-9 + 1e-12 * fabs(y0));
  CHECK_ABS(1e3 * s->bbox_hi[0], x1, 1e-9 + 1e-12 * fabs(x1));
  CHECK_ABS(1e3 * s->bbox_hi[1], y1, 1e-9 + 1e-12 * fabs(y1));
}

/* Inkscape: 120 x 60 mm page, viewBox 1:1 mm. Outline rect x 10..110, y 5..55; the
 * diamond, translated by (30, 10), spans x 30..70, y 10..50. y_out = -y_doc, so the
 * bbox is x 10..110 mm, y -55..-5 mm. */
static void inkscape(void)
{
  r2i2_svg s;
  CHECK_OK(r2i2_svg_load(data("inkscape_diamond.svg"), tol, &s));
  CHECK(s.n == 3); /* defs, the commented path and the CDATA text draw nothing */
  check_bbox(&s, 10, -55, 110, -5);
  const r2i2_svg_shape *o = find(&s, "rect_outline", 0), *d = find(&s, "diamond", 1);
  CHECK(o && !strcmp(o->layer, "outline") && o->closed && o->path.n == 4);
  CHECK(d && !strcmp(d->layer, "heaters") && d->closed && d->path.n == 4);
  /* the band: A = B = 20 mm, trace 3 mm, r_in = 20/sqrt(2) mm, scale s = 1 - 3/r_in */
  double A = 0.02, rin = A / sqrt(2.0), sc = 1 - 0.003 / rin;
  r2i2_region heater, outline;
  CHECK_OK(r2i2_svg_region(&s, "heaters", &heater));
  CHECK(heater.n == 1 && heater.polys[0].nholes == 1);
  CHECK_REL(r2i2_region_area(&heater), 2 * A * A * (1 - sc * sc), 1e-10); /* 12 digits in file */
  CHECK_OK(r2i2_svg_region(&s, "outline", &outline));
  CHECK_REL(r2i2_region_area(&outline), 0.1 * 0.05, 1e-12);
  printf("inkscape: diamond band %.6f mm^2\n", 1e6 * r2i2_region_area(&heater));

  /* straight into a layout, which must pass its checks */
  r2i2_layout L;
  r2i2_layout_init(&L);
  L.outline = outline;
  L.perimeter_width = 0.004;
  L.nheaters = 1;
  r2i2_heater h = {.name = "diamond", .side = R2I2_SIDE_TOP, .shape = heater};
  L.heaters = &h;
  CHECK_OK(r2i2_layout_check(&L));
  L.heaters = NULL;
  L.nheaters = 0;
  r2i2_region_free(&h.shape);
  r2i2_layout_free(&L);

  r2i2_region none;
  CHECK_FAILS(r2i2_svg_region(&s, "nope", &none), R2I2_CASE,
              "no closed SVG shape has id or layer 'nope' (closed shapes: 'rect_outline', "
              "'diamond')");
  r2i2_svg_free(&s);
  CHECK(s.n == 0 && s.shapes == NULL);
  r2i2_svg_free(NULL);
}

/* Illustrator: width 216pt with viewBox 0 0 216 144, so 1 user unit = 1 pt = 25.4/72 mm.
 * polygon x 36..108 y 36..72; rect x 120..156 y 36..54; the open S path from (36,90) to
 * (108,90) with y extremes 81 and 99 at the mid-parameters of its two cubics (vertices
 * of the subdivision); circle x 162..198, y 42..78 with (198, 60) a vertex.
 * bbox: x 36..198 pt, y_doc 36..99 pt -> y_out -99..-36 pt. */
static void illustrator(void)
{
  const double pt = 25.4 / 72;
  r2i2_svg s;
  CHECK_OK(r2i2_svg_load(data("illustrator.svg"), tol, &s));
  CHECK(s.n == 4);
  check_bbox(&s, 36 * pt, -99 * pt, 198 * pt, -36 * pt);
  const r2i2_svg_shape *c = &s.shapes[3], *path = &s.shapes[2];
  CHECK(!strcmp(s.shapes[0].layer, "heater_x5F_top"));
  CHECK(path->closed == 0 && c->closed == 1);
  CHECK_ABS(1e3 * path->path.pts[path->path.n - 1].x, 108 * pt, 1e-12);
  int n = c->path.n;
  double r = 18 * pt * 1e-3;
  CHECK(r * (1 - cos(pi / n)) <= tol); /* flattened within the chord tolerance */
  CHECK(r * (1 - cos(pi / (n - 2))) > tol); /* with no more points than needed */
  for (int i = 0; i < n; ++i)
    CHECK_ABS(hypot(c->path.pts[i].x - 180 * pt * 1e-3, c->path.pts[i].y + 60 * pt * 1e-3), r,
              1e-15);
  r2i2_region reg;
  CHECK_OK(r2i2_svg_region(&s, "heater_x5F_top", &reg));
  CHECK(reg.n == 3);
  double circle = 0.5 * n * r * r * sin(2 * pi / n);
  CHECK_REL(r2i2_region_area(&reg), (72 * 36 + 36 * 18) * pt * pt * 1e-6 + circle, 1e-12);
  /* the circle's polygon area is within the flattening bound of pi r^2 */
  CHECK(pi * r * r - circle > 0 && pi * r * r - circle <= 2 * pi * r * tol);
  printf("illustrator: circle as %d-gon, pi r^2 - A = %.3g m^2\n", n, pi * r * r - circle);
  r2i2_region_free(&reg);
  r2i2_svg_free(&s);
}

static void check_on_circle(const r2i2_svg_shape *sh, double cx, double cy, double r,
                            double ymax)
{
  for (int i = 0; sh && i < sh->path.n; ++i) {
    double x = 1e3 * sh->path.pts[i].x, y = -1e3 * sh->path.pts[i].y; /* doc mm */
    CHECK_ABS(hypot(x - cx, y - cy), r, 1e-11);
    CHECK(y <= ymax + 1e-12);
  }
}

/* Arcs and quadratics in a 1:1 mm viewBox. arc: (10,50) to (50,50), r 20, sweep 1 goes
 * through y_doc = 30; arcflags "a10 10 0 0120 0": (60,50) to (80,50); quad: Q/T from
 * (10,90) to (90,90), y_doc 80..100; "small": radius 1 scaled up to 10 (F.6.6), from
 * (10,10) to (30,10) with sweep 0 through y_doc = 20. bbox x 10..90, y_out -100..-10. */
static void curves(void)
{
  r2i2_svg s;
  CHECK_OK(r2i2_svg_load(data("curves.svg"), tol, &s));
  CHECK(s.n == 5);
  check_bbox(&s, 10, -100, 90, -10);
  const r2i2_svg_shape *arc = find(&s, "arc", 0), *fl = find(&s, "arcflags", 0);
  const r2i2_svg_shape *q = find(&s, "quad", 0), *sm = find(&s, "small", 0);
  const r2i2_svg_shape *el = find(&s, "ell", 0);
  if (!arc || !fl || !q || !sm || !el) {
    ++check_failures;
    r2i2_svg_free(&s);
    return;
  }
  CHECK(arc->path.pts[arc->path.n - 1].x == 0.05 && arc->path.pts[arc->path.n - 1].y == -0.05);
  check_on_circle(arc, 30, 50, 20, 50);
  CHECK(fl->path.pts[fl->path.n - 1].x == 0.08 && fl->path.pts[fl->path.n - 1].y == -0.05);
  check_on_circle(fl, 70, 50, 10, 50);
  check_on_circle(sm, 20, 10, 10, 20);
  CHECK(-1e3 * sm->path.pts[sm->path.n / 2].y > 10); /* sweep 0: below y_doc = 10 */
  double ylo = INFINITY, yhi = -INFINITY;
  for (int i = 0; i < q->path.n; ++i) {
    ylo = fmin(ylo, q->path.pts[i].y);
    yhi = fmax(yhi, q->path.pts[i].y);
  }
  CHECK_ABS(1e3 * ylo, -100, 1e-11);
  CHECK_ABS(1e3 * yhi, -80, 1e-11);
  CHECK_ABS(1e3 * q->path.pts[q->path.n - 1].x, 90, 1e-12);
  /* ellipse rx 15, ry 5 mm: the image of a regular n-gon, area n/2 rx ry sin(2 pi/n) */
  r2i2_region e;
  CHECK_OK(r2i2_svg_region(&s, "ell", &e));
  int n = el->path.n;
  CHECK_REL(r2i2_region_area(&e), 0.5 * n * 0.015 * 0.005 * sin(2 * pi / n), 1e-12);
  CHECK(0.015 * (1 - cos(pi / n)) <= tol);
  r2i2_region_free(&e);
  r2i2_svg_free(&s);
}

/* Nested transforms, 4in x 2in page with viewBox 384 x 192: 1 user unit = 1 px =
 * 25.4/96 mm. Rect r (0,0,10,4) under rotate(90 5 5) becomes x 6..10, y 0..10, then
 * matrix(2,0,0,2,10,20) makes it x 22..30, y 20..40 px; its first corner (0,0) lands at
 * (30, 20) px. Rect s (0,10,10,10) under translate(200 0) skewX(45) scale(1 2) is the
 * parallelogram (220,20) (230,20) (250,40) (240,40), area 200 px^2. Hidden and defs
 * rects draw nothing. bbox x 22..250 px, y_doc 20..40 px. */
static void transforms(void)
{
  const double px = 25.4 / 96;
  r2i2_svg s;
  CHECK_OK(r2i2_svg_load(data("matrix.svg"), tol, &s));
  CHECK(s.n == 2);
  check_bbox(&s, 22 * px, -40 * px, 250 * px, -20 * px);
  const r2i2_svg_shape *r = find(&s, "r", 0);
  CHECK(r && !strcmp(r->layer, "outer"));
  if (r) {
    CHECK_ABS(1e3 * r->path.pts[0].x, 30 * px, 1e-12);
    CHECK_ABS(1e3 * r->path.pts[0].y, -20 * px, 1e-12);
  }
  r2i2_region sk;
  CHECK_OK(r2i2_svg_region(&s, "skew", &sk));
  CHECK_REL(r2i2_region_area(&sk), 200 * px * px * 1e-6, 1e-12);
  r2i2_region_free(&sk);
  r2i2_svg_free(&s);
}

static int write_file(const char *name, const char *text)
{
  FILE *f = fopen(name, "w");
  if (!f)
    return -1;
  fputs(text, f);
  fclose(f);
  return 0;
}

/* Page 2 x 1 <unit> with viewBox 0 0 2 1 and a rect filling it: bbox width 2 units. */
static void units(void)
{
  static const struct {
    const char *unit;
    double mm;
  } u[] = {{"mm", 1}, {"cm", 10}, {"in", 25.4}, {"pt", 25.4 / 72},
           {"pc", 25.4 / 6}, {"px", 25.4 / 96}, {"", 25.4 / 96}};
  for (size_t i = 0; i < sizeof u / sizeof u[0]; ++i) {
    char text[512];
    snprintf(text, sizeof text,
             "<svg xmlns='http://www.w3.org/2000/svg' width='2%s' height='1%s' "
             "viewBox='0 0 2 1'><rect width='2' height='1'/></svg>",
             u[i].unit, u[i].unit);
    CHECK(write_file("units.svg", text) == 0);
    r2i2_svg s;
    CHECK_OK(r2i2_svg_load("units.svg", tol, &s));
    CHECK_REL(s.bbox_hi[0] - s.bbox_lo[0], 2e-3 * u[i].mm, 1e-14);
    CHECK_REL(s.bbox_hi[1] - s.bbox_lo[1], 1e-3 * u[i].mm, 1e-14);
    r2i2_svg_free(&s);
  }
  /* no viewBox: user units are px whatever the page size: 96 units = 25.4 mm */
  CHECK(write_file("units.svg", "<svg width='50mm' height='50mm'><rect width='96' height='48'/>"
                                "</svg>") == 0);
  r2i2_svg s;
  CHECK_OK(r2i2_svg_load("units.svg", tol, &s));
  CHECK_REL(s.bbox_hi[0] - s.bbox_lo[0], 25.4e-3, 1e-14);
  r2i2_svg_free(&s);
  /* xMidYMid meet: 100 x 50 mm page, viewBox 10 x 10: scale 5, centred, x 25..75 mm */
  CHECK(write_file("units.svg", "<svg width='100mm' height='50mm' viewBox='0 0 10 10'>"
                                "<rect width='10' height='10'/></svg>") == 0);
  CHECK_OK(r2i2_svg_load("units.svg", tol, &s));
  check_bbox(&s, 25, -50, 75, 0);
  r2i2_svg_free(&s);
}

/* "1.5.5" is 1.5 then .5, "-.5", "1e1", "1e-3-2" is 1e-3 then -2; repeated pairs after
 * M are line-tos; Z then l starts from the subpath start. */
static void path_syntax(void)
{
  CHECK(write_file("syntax.svg",
                   "<svg width='10mm' height='10mm' viewBox='0 0 10 10'>\n"
                   "<path id='n' d='M1.5.5L-.5 1e1l1e-3-2z'/>\n"
                   "<path id='imp' d='M 0,0 4,0 4,3 z l 2 1 0 -0.5 z'/></svg>") == 0);
  r2i2_svg s;
  CHECK_OK(r2i2_svg_load("syntax.svg", tol, &s));
  CHECK(s.n == 3);
  const r2i2_svg_shape *n = find(&s, "n", 0), *t = find(&s, "imp", 1);
  CHECK(n && n->path.n == 3 && n->closed);
  if (n && n->path.n == 3) {
    CHECK_ABS(1e3 * n->path.pts[0].x, 1.5, 1e-13);
    CHECK_ABS(1e3 * n->path.pts[0].y, -0.5, 1e-13);
    CHECK_ABS(1e3 * n->path.pts[1].x, -0.5, 1e-13);
    CHECK_ABS(1e3 * n->path.pts[1].y, -10, 1e-13);
    CHECK_ABS(1e3 * n->path.pts[2].x, -0.499, 1e-13);
    CHECK_ABS(1e3 * n->path.pts[2].y, -8, 1e-13);
  }
  CHECK(t && t->path.n == 3);
  if (t && t->path.n == 3) { /* (0,0) (2,1) (2,0.5) */
    CHECK_ABS(1e3 * t->path.pts[1].x, 2, 1e-13);
    CHECK_ABS(1e3 * t->path.pts[1].y, -1, 1e-13);
  }
  r2i2_region r;
  CHECK_OK(r2i2_svg_region(&s, "imp", &r)); /* 6 mm^2 triangle with a 0.5 mm^2 one inside */
  CHECK_REL(r2i2_region_area(&r), 6e-6 - 0.5e-6, 1e-12); /* even-odd: the small one is a hole */
  r2i2_region_free(&r);
  r2i2_svg_free(&s);
}

static void malformed(void)
{
  r2i2_svg s;
  CHECK_FAILS(r2i2_svg_load(data("bad_unterminated.svg"), tol, &s), R2I2_CASE,
              "bad_unterminated.svg:3: unterminated tag <path>");
  CHECK_FAILS(r2i2_svg_load(data("bad_path.svg"), tol, &s), R2I2_CASE,
              "bad_path.svg:3: bad path data \"M 10 L 20 20\" in 'p': expected a number at \"L");
  CHECK_FAILS(r2i2_svg_load(data("bad_unit.svg"), tol, &s), R2I2_CASE,
              "bad_unit.svg:3: width=\"10furlongs\": unknown unit 'furlongs'");
  CHECK_FAILS(r2i2_svg_load(data("bad_unclosed.svg"), tol, &s), R2I2_CASE,
              "bad_unclosed.svg:4: closing tag </svg> does not match <g> opened on line 2");
  CHECK_FAILS(r2i2_svg_load(data("no_such_file.svg"), tol, &s), R2I2_MISSING,
              "no_such_file.svg");
  CHECK(write_file("bad_transform.svg", "<svg width='1mm' height='1mm'>\n\n<g transform="
                                        "'rotate(1,2)'/></svg>") == 0);
  CHECK_FAILS(r2i2_svg_load("bad_transform.svg", tol, &s), R2I2_CASE,
              "bad_transform.svg:3: transform=\"rotate(1,2)\": rotate takes 1 or 3 numbers");
  CHECK(write_file("bad_comment.svg", "<svg>\n<!-- never ends </svg>") == 0);
  CHECK_FAILS(r2i2_svg_load("bad_comment.svg", tol, &s), R2I2_CASE,
              "bad_comment.svg:2: unterminated comment");
}

/* An id names one element: two elements that share it (a copy-pasted shape) are refused,
 * not merged into one region; the subpaths of one element (a path with a hole) are one. */
static void duplicate_ids(void)
{
  static const char text[] = "<svg width='10mm' height='10mm' viewBox='0 0 10 10'>\n"
                             "<path id='h' d='M 1 1 L 4 1 L 4 4 Z M 2 2 L 3 2 L 3 3 Z'/>\n"
                             "<g id='layer'>\n"
                             "  <rect id='h' x='6' y='6' width='2' height='2'/>\n"
                             "  <rect id='r' x='6' y='1' width='2' height='2'/>\n"
                             "</g></svg>\n";
  r2i2_svg s;
  r2i2_region r;
  CHECK_OK(r2i2_svg_parse(text, sizeof text - 1, "dup.svg", tol, &s));
  CHECK_FAILS(r2i2_svg_region(&s, "h", &r), R2I2_CASE,
              "SVG id 'h' is on two elements (lines 2 and 4); an id must name one shape");
  CHECK_OK(r2i2_svg_region(&s, "layer", &r)); /* a layer selects all its elements */
  CHECK_REL(r2i2_region_area(&r), 8e-6, 1e-12);
  r2i2_region_free(&r);
  r2i2_svg_free(&s);
  static const char one[] = "<svg width='10mm' height='10mm' viewBox='0 0 10 10'>\n"
                            "<path id='h' d='M 1 1 L 4 1 L 4 4 Z M 2 2 L 3 2 L 3 3 Z'/></svg>\n";
  CHECK_OK(r2i2_svg_parse(one, sizeof one - 1, "one.svg", tol, &s));
  CHECK_OK(r2i2_svg_region(&s, "h", &r)); /* 4.5 mm^2 triangle less the 0.5 mm^2 inside */
  CHECK_REL(r2i2_region_area(&r), 4e-6, 1e-12);
  r2i2_region_free(&r);
  r2i2_svg_free(&s);
}

int main(void)
{
  duplicate_ids();
  inkscape();
  illustrator();
  curves();
  transforms();
  units();
  path_syntax();
  malformed();
  return check_result("test_geom_svg");
}
