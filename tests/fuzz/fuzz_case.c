/* Fuzz the case reader end to end: YAML tree, schema checks, units, geometry (GEOS,
 * SVG import), material cards, stages, the planner and the resolved.yaml writer.
 *
 * The case reader takes a directory (it resolves material cards and SVG files against
 * it), so the input is written as case.yaml into a temporary directory of this process
 * that also holds the bundled SVG drawings. An input may carry a material card after a
 * line "#--- card": that part becomes materials/fuzz-card.yaml beside the case, which
 * the case names as one of its materials. The directory is made on the first input and
 * removed at exit: libFuzzer's interface leaves a harness no other place to keep it. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "case/case.h"
#include "scene/plan.h"
#include "tests/fuzz/fuzz.h"

static const char *const svg_fixtures[] = {
    "cases/svg-diamond/pattern.svg",    "tests/geom/data/curves.svg",
    "tests/geom/data/illustrator.svg", "tests/geom/data/inkscape_diamond.svg",
    "tests/geom/data/matrix.svg",      NULL};

static char case_dir[256];

static void path_in(char *buf, size_t n, const char *name)
{
  snprintf(buf, n, "%s/%s", case_dir, name);
}

static int write_file(const char *path, const void *data, size_t size)
{
  FILE *f = fopen(path, "wb");
  if (!f)
    return -1;
  size_t done = size ? fwrite(data, 1, size, f) : 0;
  return fclose(f) == 0 && done == size ? 0 : -1;
}

static void copy_fixture(const char *rel)
{
  char from[1024], to[512];
  snprintf(from, sizeof from, "%s/%s", R2I2_SOURCE_DIR, rel);
  const char *base = strrchr(rel, '/') + 1;
  path_in(to, sizeof to, base);
  FILE *f = fopen(from, "rb");
  if (!f) {
    fprintf(stderr, "fuzz_case: cannot read %s\n", from);
    abort();
  }
  char buf[1 << 16];
  size_t n = fread(buf, 1, sizeof buf, f);
  fclose(f);
  if (n == sizeof buf || write_file(to, buf, n) != 0)
    abort();
}

static void remove_dir(void)
{
  char p[512];
  for (int i = 0; svg_fixtures[i]; ++i) {
    path_in(p, sizeof p, strrchr(svg_fixtures[i], '/') + 1);
    remove(p);
  }
  path_in(p, sizeof p, "case.yaml");
  remove(p);
  path_in(p, sizeof p, "materials/fuzz-card.yaml");
  remove(p);
  path_in(p, sizeof p, "materials");
  rmdir(p);
  rmdir(case_dir);
}

static void make_dir(void)
{
  const char *tmp = getenv("TMPDIR");
  snprintf(case_dir, sizeof case_dir, "%s/r2i2-fuzz-case-XXXXXX", tmp && *tmp ? tmp : "/tmp");
  char p[512];
  if (!mkdtemp(case_dir))
    abort();
  path_in(p, sizeof p, "materials");
  if (mkdir(p, 0700) != 0)
    abort();
  for (int i = 0; svg_fixtures[i]; ++i)
    copy_fixture(svg_fixtures[i]);
  atexit(remove_dir);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (size > 1 << 16)
    return 0; /* a case file is a few kilobytes */
  if (!case_dir[0])
    make_dir();
  static const char marker[] = "\n#--- card\n";
  char *text = fuzz_string(data, size);
  char *card = strstr(text, marker);
  char p[512];
  if (card) {
    *card = '\0';
    card += sizeof marker - 1;
  }
  path_in(p, sizeof p, "materials/fuzz-card.yaml");
  if (card ? write_file(p, card, strlen(card)) != 0 : (remove(p), 0))
    abort();
  path_in(p, sizeof p, "case.yaml");
  if (write_file(p, text, strlen(text)) != 0)
    abort();
  free(text);

  r2i2_log *log = NULL;
  if (r2i2_log_create(R2I2_LOG_ERROR, &log) < 0)
    abort();
  r2i2_case *c = NULL;
  int rc = r2i2_case_load(case_dir, 0, NULL, log, &c);
  if ((rc == 0) != (c != NULL))
    abort();
  if (rc < 0 && !strstr(r2i2_error_message(), case_dir)) {
    fprintf(stderr, "fuzz_case: the message does not name the file: %s\n", r2i2_error_message());
    abort();
  }
  fuzz_expect(rc, "r2i2_case_load");
  if (c) {
    FILE *out = fopen("/dev/null", "w");
    if (!out)
      abort();
    fuzz_expect(r2i2_case_write_resolved(c, out), "r2i2_case_write_resolved");
    fclose(out);
    r2i2_plan plan;
    rc = r2i2_plan_make(c, &plan);
    fuzz_expect(rc, "r2i2_plan_make");
    if (rc == 0)
      r2i2_plan_free(&plan);
  }
  r2i2_case_destroy(&c);
  r2i2_log_destroy(&log);
  return 0;
}
