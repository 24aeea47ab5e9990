#!/usr/bin/python3
"""`mesh.refine` in case.yaml: boxes meshed at a size of their own. `r2i2 check` echoes the
corners and size in SI; `r2i2 mesh` with a 0.5 mm box around the strip's east end makes
more triangles than without it, about the box's area over a 0.5 mm triangle's more (the
count is gmsh's: 0.6-1.6 times that); every bad input exits 65 with a message naming the
file and line, the key, the value and what was expected."""
import os
import re
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from r2i2test import check, finish, run_r2i2, strip_case, write_case  # noqa: E402


tmp = tempfile.mkdtemp(prefix="r2i2-case-refine-")


def write(refine, name):
    return write_case(tmp, name, strip_case("  grading: 3 mm\n" + (refine + "\n" if refine else "")))


def run(cmd, d):
    return run_r2i2(*cmd, d)


def triangles(out):
    m = re.search(r"mesh: (\d+) triangles", out)
    return int(m.group(1)) if m else -1


BOX = "  refine:\n    - {box: [[10, -6], [20 mm, 0.6 cm]], size: 0.5 mm}"
d = write(BOX, "good")
rc, out = run(["-q", "check"], d)
check(rc == 0, "a case with a refinement box is accepted (exit %d%s)" % (rc, "" if rc == 0 else ": " + out[-300:]))
check("box:\n    - - 0.01 m\n      - -0.006 m\n    - - 0.02 m\n      - 0.006 m" in out and "size: 0.0005 m" in out,
      "the box's corners and size echoed in SI")
rc, out_boxed = run(["mesh"], d)
rc0, out_plain = run(["mesh"], write("", "plain"))
nb, n0 = triangles(out_boxed), triangles(out_plain)
want = 10e-3 * 12e-3 / (3 ** 0.5 / 4 * 0.5e-3 ** 2)
print("triangles: %d with the box, %d without (the box at 0.5 mm: about %.0f equilateral triangles)" % (nb, n0, want))
check(rc == 0 and rc0 == 0 and nb > 0 and n0 > 0, "both mesh")
check(0.6 * want < nb - n0 < 1.6 * want, "the box adds about its area's worth of 0.5 mm triangles")

BAD = [
    ("  refine: {box: [[0, 0], [1, 1]], size: 1 mm}", "mesh.refine", "expected a list"),
    ("  refine:\n    - {box: [[0, 0]], size: 1 mm}", "mesh.refine[0].box", "at least 2"),
    ("  refine:\n    - {box: [[0, 0], [10, 0]], size: 1 mm}", "mesh.refine[0].box", "span no area"),
    ("  refine:\n    - {box: [[100, 100], [120, 120]], size: 1 mm}", "mesh.refine[0].box", "lies outside the device"),
    ("  refine:\n    - {box: [[0, 0], [10, 10]]}", "mesh.refine[0].size", "required"),
    ("  refine:\n    - {box: [[0, 0], [10, 10]], size: 1 kg}", "mesh.refine[0].size", "length"),
    ("  refine:\n    - {box: [[0, 0], [10, 10]], size: 1 mm, sise: 2 mm}", "mesh.refine[0]", "sise"),
    ("  refine:\n" + "".join("    - {box: [[0, 0], [10, 10]], size: 1 mm}\n" for _ in range(17)).rstrip("\n"),
     "mesh.refine", "at most 16"),
]
for i, (text, key, what) in enumerate(BAD):
    rc, out = run(["-q", "check"], write(text, "bad%d" % i))
    msg = out.strip().splitlines()[-1] if out.strip() else ""
    print("bad %d: exit %d: %s" % (i, rc, msg))
    check(rc == 65, "bad input %d exits 65" % i)
    check("case.yaml:" in out and key in out and what.lower() in out.lower(),
          "bad input %d names the file, the key %s and says %r" % (i, key, what))
finish(None)
