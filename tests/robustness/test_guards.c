/* Guards of the readers, each tripped by an input built to trip it: the refusal comes
 * with the documented code and a message naming the file; nothing leaks (run under ASan
 * in the sanitizer build). Inputs found by fuzzing are replayed in tests/fuzz. */
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include "case/case.h"
#include "geom/svg.h"
#include "tests/check.h"

static void svg_guards(void)
{
  r2i2_svg svg;
  /* a character device would be read forever, a FIFO would block */
  CHECK_FAILS(r2i2_svg_load("/dev/zero", 2e-5, &svg), R2I2_CASE, "'/dev/zero' is not a regular file");
  char fifo[] = "/tmp/r2i2-guard-fifo-XXXXXX";
  int fd = mkstemp(fifo);
  if (fd >= 0) {
    close(fd);
    unlink(fifo);
    if (mkfifo(fifo, 0600) == 0) {
      CHECK_FAILS(r2i2_svg_load(fifo, 2e-5, &svg), R2I2_CASE, "is not a regular file");
      unlink(fifo);
    }
  }
  CHECK_FAILS(r2i2_svg_load("/nonexistent/x.svg", 2e-5, &svg), R2I2_MISSING, "/nonexistent/x.svg");
  /* in memory: a NUL byte, and an arc whose flattening would not end */
  static const char nul[] = "<svg width=\"1mm\" height=\"1mm\">\0</svg>";
  CHECK_FAILS(r2i2_svg_parse(nul, sizeof nul - 1, "nul.svg", 2e-5, &svg), R2I2_CASE, "nul.svg");
  static const char arc[] = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"10mm\" height=\"10mm\" "
                            "viewBox=\"0 0 10 10\">\n<path id=\"huge\" d=\"M 0 0 A 1e300 1e300 0 0 1 1 0 Z\"/>\n</svg>\n";
  CHECK_FAILS(r2i2_svg_parse(arc, sizeof arc - 1, "arc.svg", 2e-5, &svg), R2I2_CASE,
              "arc.svg:2: path huge: an arc of radius");
  /* the same text parses from memory and from a file to the same shapes */
  static const char ok[] = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"10mm\" height=\"10mm\" "
                           "viewBox=\"0 0 10 10\"><rect id=\"r\" x=\"1\" y=\"2\" width=\"4\" height=\"3\"/></svg>";
  CHECK_OK(r2i2_svg_parse(ok, sizeof ok - 1, "ok.svg", 2e-5, &svg));
  CHECK(svg.n == 1);
  if (svg.n == 1) {
    CHECK_ABS(svg.bbox_lo[0], 1e-3, 1e-12);
    CHECK_ABS(svg.bbox_hi[0], 5e-3, 1e-12);
    CHECK_ABS(svg.bbox_lo[1], -5e-3, 1e-12); /* y up: y = -y_svg */
    CHECK_ABS(svg.bbox_hi[1], -2e-3, 1e-12);
  }
  r2i2_svg_free(&svg);
}

/* A case directory holding text as case.yaml; returns 0 when the load fails as wanted. */
static void case_guard(const char *text, int code, const char *needle)
{
  char dir[] = "/tmp/r2i2-guard-case-XXXXXX", file[64];
  if (!mkdtemp(dir)) {
    CHECK(0);
    return;
  }
  snprintf(file, sizeof file, "%s/case.yaml", dir);
  FILE *f = fopen(file, "w");
  CHECK(f != NULL);
  if (f) {
    fputs(text, f);
    fclose(f);
    r2i2_log *log = NULL;
    CHECK_OK(r2i2_log_create(R2I2_LOG_ERROR, &log));
    r2i2_case *c = NULL;
    CHECK_FAILS(r2i2_case_load(dir, 0, NULL, log, &c), code, needle);
    r2i2_error_clear();
    CHECK(c == NULL);
    r2i2_case_destroy(&c);
    r2i2_log_destroy(&log);
  }
  remove(file);
  rmdir(dir);
}

#define CASE_HEAD                                                                      \
  "schema: 1\nname: g\ngeometry:\n  units: mm\n  outline:\n    shape: rectangle\n"     \
  "    size: [60, 40]\n    seal_width: %s\n  heaters:\n    - name: h\n      side: top\n"

int main(void)
{
  svg_guards();
  char text[2048];
  /* a perimeter band wider than half the outline: the message names the case file */
  snprintf(text, sizeof text, CASE_HEAD "      shape: strip\n      from: [-10, 0]\n      to: [10, 0]\n"
           "      width: 2 mm\n      electrodes:\n        - {segment: [[-10, -1], [-10, 1]]}\n"
           "        - {segment: [[10, -1], [10, 1]]}\nstages:\n  - {name: s, duration: 1 s}\n", "25 mm");
  case_guard(text, R2I2_GEOMETRY, "case.yaml:8: key 'geometry.outline.seal_width': impossible geometry: perimeter width 25.00 mm leaves no inner area");
  /* a pad electrode with an unknown key (the pad was built, then leaked) */
  snprintf(text, sizeof text, CASE_HEAD "      shape: strip\n      from: [-10, 0]\n      to: [10, 0]\n"
           "      width: 2 mm\n      electrodes:\n        - {pad: {shape: disc, center: [-9, 0], radius: 0.5 mm}}\n"
           "        - {pad: {shape: disc, centre: [9, 0], radius: 0.5 mm}}\nstages:\n  - {name: s, duration: 1 s}\n",
           "4 mm");
  case_guard(text, R2I2_CASE, "unknown key 'geometry.heaters[0].electrodes[1].pad.centre'");
  /* a diamond without its width (the span was read, then leaked) */
  snprintf(text, sizeof text, CASE_HEAD "      shape: diamond\n      span: [20 mm, 20 mm]\n"
           "      electrodes:\n        - {segment: [[10, 0], [8, 0]]}\n        - {segment: [[-10, 0], [-8, 0]]}\n"
           "stages:\n  - {name: s, duration: 1 s}\n", "4 mm");
  case_guard(text, R2I2_CASE, "geometry.heaters[0].width");
  /* an SVG shape naming a device */
  snprintf(text, sizeof text, CASE_HEAD "      shape: svg\n      file: /dev/zero\n      id: x\n"
           "      electrodes:\n        - {segment: [[10, 0], [8, 0]]}\n        - {segment: [[-10, 0], [-8, 0]]}\n"
           "stages:\n  - {name: s, duration: 1 s}\n", "4 mm");
  case_guard(text, R2I2_CASE, "'/dev/zero' is not a regular file");
  return check_result("test_guards");
}
