#!/usr/bin/python3
"""A released seal re-forms at the next vacuum stage (docs/scene.md, "Repeated
stages"): the default chain (form, cool, inflate, release while inflated, reinflate) run
twice with `repeat: 2`, on a 4 / 1.5 mm mesh. The second cycle's seal sets to the same
width (the same triangles set: the width is a whole-triangle measure on this mesh, so
equal to the last digit), the membrane of `inflate-2` starts flat because the vacuum of
the second form and cool stages pressed the sheets together (start `pressed`; the
deflation itself is not simulated, run.log says so) and so inflates to the first
cycle's shape to round-off, and the second release again ends on the seal's event and
carries the shape into `reinflate-2`."""
import json
import os
import re
import sys

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import check, copy_case, finish, run_r2i2  # noqa: E402

tmp, case = copy_case("bend-diamond-28x28", "r2i2-reform-")
path = os.path.join(case, "case.yaml")
with open(path) as f:
    text = f.read()
head, rest = text.split("stages:\n", 1)
body, tail = rest.split("outputs:", 1)
body = "".join("    " + line + "\n" if line.strip() else "\n" for line in body.splitlines())
with open(path, "w") as f:
    f.write(head + "stages:\n  - repeat: 2\n    stages:\n" + body + "outputs:" + tail)

code, out = run_r2i2("run", case, "-q", "--no-progress", "--set", "mesh.size_max=4 mm", "--set", "mesh.size_min=1.5 mm",
                     timeout=300)
check(code == 0, "the two cycles run" + ("" if code == 0 else ": " + out[-300:]))
with open(os.path.join(case, "results", "summary.json")) as f:
    s = json.load(f)
with open(os.path.join(case, "results", "run.log")) as f:
    log = f.read()


def val(d):
    return d["value"] if isinstance(d, dict) else d


w1 = {k: val(v) for k, v in s["seal_width"]["diamond"]["cool-1"]["set"].items()}
w2 = {k: val(v) for k, v in s["seal_width"]["diamond"]["cool-2"]["set"].items()}
print(f"set seal width: cycle 1 {1e3 * w1['mean']:.4f} mm, cycle 2 {1e3 * w2['mean']:.4f} mm")
check(w1["mean"] > 0.003 and w1 == w2, "the released seal re-forms to the same width in the second cycle")
check(all(val(s["seal_width"]["diamond"][f"release-{k}"]["set"]["mean"]) == 0 for k in (1, 2)),
      "both releases leave no set seal")
m1, m2 = s["stages"]["inflate-1"]["membrane"], s["stages"]["inflate-2"]["membrane"]
a1, a2 = val(m1["bend_angle"]["included"]), val(m2["bend_angle"]["included"])
v1, v2 = val(m1["volume"]), val(m2["volume"])
print(f"inflated: cycle 1 {a1:.6f} deg {1e6 * v1:.4f} cm^3 (start {m1['start']}), cycle 2 {a2:.6f} deg "
      f"{1e6 * v2:.4f} cm^3 (start {m2['start']})")
check(m2["start"] == "pressed", "inflate-2 starts flat after the vacuum stages (start 'pressed')")
check(re.search(r"stage 'inflate-2': the vacuum of stage 'cool-2' pressed the inflated sheets together; the "
                r"membrane does not simulate that deflation", log) is not None, "run.log says the deflation is not simulated")
# the same seals and the same flat start: the same equilibrium (1e-9 leaves room for the
# order of sums only)
check(abs(a2 - a1) < 1e-9 * 180 and abs(v2 / v1 - 1) < 1e-9, "the second cycle inflates to the first cycle's shape")
check(s["stages"]["reinflate-2"]["membrane"]["start"] == "carried", "the second release carries the shape")
check(re.search(r"stage 'release-2' ends at t = [0-9.]+ s on the event of seal", log) is not None,
      "the second release ends on the seal's event")
finish(tmp)
