/* r2i2 — import of laser-cut patterns drawn in Inkscape or Illustrator.
 *
 * Reads <path>, <rect>, <circle>, <ellipse>, <polygon>, <polyline>, <line> inside
 * nested <g> with transforms (matrix, translate, scale, rotate, skewX, skewY), applies
 * viewBox scaling against width/height in mm, cm, in, pt, pc or px (96 px per inch),
 * flattens cubic and quadratic Béziers and elliptical arcs to a chord tolerance, and
 * returns each closed shape in metres with y pointing up (SVG y points down).
 *
 * Coordinates: y_out = -y_doc, x_out = x_doc, with the document in metres after the
 * viewBox mapping (no shift by the page height), so the drawing keeps its numbers and
 * a page drawn from its top-left corner lies at y <= 0. Without a viewBox, user units
 * are CSS px (96 per inch) whatever width/height say; preserveAspectRatio is honoured
 * (default xMidYMid meet). A subpath is closed only when it ends in Z/z; each subpath
 * is one r2i2_svg_shape carrying its element's id. Elements with display:none (as an
 * attribute or in style), everything inside defs, symbol, clipPath, mask, marker,
 * pattern, text, use, image, and all prefixed elements (sodipodi:*, inkscape:*) draw
 * nothing; nested <svg> elements act as groups (their own viewport is ignored). */
#ifndef R2I2_GEOM_SVG_H
#define R2I2_GEOM_SVG_H

#include "geom/geom.h"

typedef struct {
  char id[64];          /* element id, "" if none */
  char layer[64];       /* label (inkscape:label) or id of the enclosing top-level <g> */
  int closed;           /* 1 for closed subpaths (regions), 0 for open (lines) */
  int element;          /* which drawing element it came from (0, 1, ... in file order) */
  int line;             /* the line that element starts on */
  r2i2_polyline path;   /* flattened, in metres, y up */
} r2i2_svg_shape;

typedef struct {
  int n;
  r2i2_svg_shape *shapes;
  double bbox_lo[2], bbox_hi[2]; /* of all shapes, metres */
} r2i2_svg;

/* tol: chord tolerance in metres for curve flattening. Errors: R2I2_MISSING (no file),
 * R2I2_CASE with "FILE:LINE: ..." for malformed XML, path data, transforms or units. */
int r2i2_svg_load(const char *path, double tol, r2i2_svg *out);
/* The same from memory: len bytes of SVG text (no NUL needed); name stands for the file
 * in messages. Errors as r2i2_svg_load, less R2I2_MISSING. */
int r2i2_svg_parse(const char *text, size_t len, const char *name, double tol, r2i2_svg *out);
void r2i2_svg_free(r2i2_svg *svg);

/* Build a region from every closed shape whose id or layer equals name (even-odd
 * nesting: a shape inside another becomes a hole). R2I2_CASE if none matches. */
int r2i2_svg_region(const r2i2_svg *svg, const char *name, r2i2_region *out);

#endif
