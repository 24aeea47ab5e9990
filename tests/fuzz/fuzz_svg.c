/* Fuzz the SVG importer from memory: parse the input as a drawing (r2i2_svg_parse),
 * then build a region (GEOS) from the first few ids and layers it names, as a case's
 * `shape: svg` would. Every shape must be finite and inside the reported bounding box. */
#include <math.h>
#include <string.h>

#include "geom/svg.h"
#include "tests/fuzz/fuzz.h"

enum { MAX_REGIONS = 4 };

static void check_shapes(const r2i2_svg *svg)
{
  for (int i = 0; i < svg->n; ++i) {
    const r2i2_polyline *p = &svg->shapes[i].path;
    if (p->n < 0 || (p->n > 0 && !p->pts))
      abort();
    for (int k = 0; k < p->n; ++k) {
      double x = p->pts[k].x, y = p->pts[k].y;
      if (!isfinite(x) || !isfinite(y) || x < svg->bbox_lo[0] || x > svg->bbox_hi[0] ||
          y < svg->bbox_lo[1] || y > svg->bbox_hi[1]) {
        fprintf(stderr, "fuzz: shape %d point %d (%g, %g) is not finite or outside the bbox\n",
                i, k, x, y);
        abort();
      }
    }
    if (memchr(svg->shapes[i].id, '\0', sizeof svg->shapes[i].id) == NULL ||
        memchr(svg->shapes[i].layer, '\0', sizeof svg->shapes[i].layer) == NULL)
      abort();
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (size > 1 << 16)
    return 0; /* laser-cut patterns are kilobytes; bigger inputs only slow the search */
  r2i2_svg svg;
  int rc = r2i2_svg_parse((const char *)data, size, "fuzz.svg", 0.02e-3, &svg);
  if (rc < 0 && !strstr(r2i2_error_message(), "fuzz.svg")) {
    fprintf(stderr, "fuzz_svg: the message does not name the file: %s\n", r2i2_error_message());
    abort();
  }
  fuzz_expect(rc, "r2i2_svg_parse");
  if (rc < 0)
    return 0;
  check_shapes(&svg);
  int tried = 0;
  for (int i = 0; i < svg.n && tried < MAX_REGIONS; ++i) {
    const r2i2_svg_shape *sh = &svg.shapes[i];
    const char *name = sh->id[0] ? sh->id : sh->layer;
    if (!sh->closed || !name[0])
      continue;
    ++tried;
    r2i2_region region;
    rc = r2i2_svg_region(&svg, name, &region);
    fuzz_expect(rc, "r2i2_svg_region");
    if (rc == 0) {
      double area = r2i2_region_area(&region);
      if (!(area >= 0) || !isfinite(area))
        abort();
      r2i2_region_free(&region);
    }
  }
  r2i2_region missing;
  rc = r2i2_svg_region(&svg, "no such id", &missing);
  if (rc == 0)
    r2i2_region_free(&missing); /* an element may be called that */
  fuzz_expect(rc, "r2i2_svg_region");
  r2i2_svg_free(&svg);
  return 0;
}
