#!/usr/bin/python3
"""Sweeps resume: a rerun does not redo points whose results are complete and whose
recorded parameters (point.yaml: the overrides, every --set, and a fingerprint of the
case as resolved and of the case folder's files) match; a changed --set, a changed
case.yaml, or an incomplete result is redone; --force redoes everything. Checked by the
counts on stdout and by the results' modification times (a reused point's summary.json
is the same file)."""
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, check, copy_case, finish  # noqa: E402

tmp, case = copy_case("heat-strip-30x4", "r2i2-resume-")
base = ["--set", "stages[0].duration=2 s", "--set", "stages[1].duration=1 s", "--set", "mesh.size_min=1 mm",
        "--param", "stages[0].heaters.strip=1 W,2 W", "--jobs", "2"]


def sweep(*extra):
    p = subprocess.run([R2I2, "sweep", case, *base, *extra], capture_output=True, text=True, timeout=120)
    return p.returncode, p.stdout, p.stderr


def mtime(k):
    return os.stat(os.path.join(case, "sweep", f"{k:03d}", "results", "summary.json")).st_mtime_ns


code, out, err = sweep()
check(code == 0 and "2 point(s): 2 run, 0 done earlier" in out, f"first sweep runs both points ({err[-200:]})")
point = open(os.path.join(case, "sweep", "000", "point.yaml")).read()
check("case_fingerprint:" in point and "stages[0].duration=2 s" in point and "strip=1 W" in point,
      "point.yaml records the fingerprint, every --set and the point's value")
m0, m1 = mtime(0), mtime(1)

code, out, err = sweep()
check(code == 0 and "2 point(s): 0 run, 2 done earlier" in out, f"an identical rerun redoes nothing ({out.strip()[-60:]})")
check(mtime(0) == m0 and mtime(1) == m1, "the results are the same files")

code, out, err = sweep("--set", "solver.electrothermal.rtol=1e-5")
check(code == 0 and "2 point(s): 2 run, 0 done earlier" in out, "a changed --set redoes every point")

code, out, err = sweep("--set", "solver.electrothermal.rtol=1e-5")
check("0 run, 2 done earlier" in out, "and then they are done")

yaml = os.path.join(case, "case.yaml")
text = open(yaml).read()
open(yaml, "w").write(text.replace("output_interval: 1 s", "output_interval: 0.5 s"))
code, out, err = sweep("--set", "solver.electrothermal.rtol=1e-5")
check(code == 0 and "2 run, 0 done earlier" in out, f"a changed case.yaml redoes every point ({out.strip()[-60:]}{err.strip()[-300:]})")

# a result that is not complete (as a run whose stage was not simulated) is redone
summ = os.path.join(case, "sweep", "001", "results", "summary.json")
text = open(summ).read()
check('"complete":\ttrue' in text or '"complete": true' in text, "the summary says complete")
open(summ, "w").write(text.replace('"complete":\ttrue', '"complete":\tfalse').replace('"complete": true', '"complete": false'))
code, out, err = sweep("--set", "solver.electrothermal.rtol=1e-5")
check("1 run, 1 done earlier" in out, f"an incomplete point is redone ({out.strip()[-60:]})")

m0 = mtime(0)
code, out, err = sweep("--set", "solver.electrothermal.rtol=1e-5", "--force")
check(code == 0 and "2 run, 0 done earlier" in out and mtime(0) != m0, "--force redoes done points")

p = subprocess.run([R2I2, "run", case, "--force"], capture_output=True, text=True, timeout=60)
check(p.returncode == 64, "--force belongs to sweep and study")
finish(tmp)
