#!/usr/bin/python3
"""`repeat:` in a case's stages: cases/cycle-50 with `--set stages[0].repeat=3` (mesh
1 mm) runs 3 x 5 stages named form-1 ... rest-3, each cycle forms, sets, holds and
releases its seal, the first cycle is exactly the one-cycle case seal-strip-30x4
(same stages, same mesh): the same power-on-to-set time, release time and set width,
and with the rest stage (until the laminate is below 30 degC) the cycles do not drift:
cycles 2 and 3 start from the same cooled state and give the same times and width. `r2i2 check` lists the expanded schedule; a bad repeat is refused (65)."""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, check, copy_case, finish  # noqa: E402

tmp, case = copy_case("cycle-50", "r2i2-repeat-")
cut = ["--set", "stages[0].repeat=3", "--set", "mesh.size_min=1 mm"]
p = subprocess.run([R2I2, "check", case, *cut], capture_output=True, text=True, timeout=60)
check(p.returncode == 0 and "stage 15 'rest-3'" in p.stdout and "stage 16" not in p.stdout,
      "check: 15 stages, the last named rest-3")
p = subprocess.run([R2I2, "run", case, "-q", "--no-progress", *cut], capture_output=True, text=True, timeout=200)
check(p.returncode == 0, f"run exits 0 ({p.stderr.strip()[-300:]})")
s = json.load(open(os.path.join(case, "results", "summary.json")))
st = s["stages"]
v = lambda name, key: st[name][key]["value"]  # noqa: E731
form = [v(f"cool-{k}", "end") - v(f"form-{k}", "start") for k in (1, 2, 3)]
rel = [v(f"release-{k}", "end") - v(f"release-{k}", "start") for k in (1, 2, 3)]
width = [s["seal_width"]["strip"][f"cool-{k}"]["set"]["mean"]["value"] for k in (1, 2, 3)]
print("power on to set [s]:", [round(x, 3) for x in form], " release [s]:", [round(x, 3) for x in rel],
      " set width [mm]:", [round(w * 1e3, 3) for w in width])
check(all(f < 80 for f in form), "every cycle's seal sets before the cool stage's 60 s limit")
check(all(r < 60 for r in rel), "every cycle's seal releases before the 60 s limit")
check(all(w > 0 for w in width), "every cycle forms a seal")
tmp1, one = copy_case("seal-strip-30x4", "r2i2-repeat-")
p = subprocess.run([R2I2, "run", one, "-q", "--no-progress", "--set", "mesh.size_min=1 mm"], capture_output=True,
                   text=True, timeout=100)
check(p.returncode == 0, "the one-cycle case runs")
o = json.load(open(os.path.join(one, "results", "summary.json")))
ref = (o["seal"]["formation"]["total"]["value"], o["seal"]["release"]["total"]["value"],
       o["seal_width"]["strip"]["cool"]["set"]["mean"]["value"])
# same stages, mesh and solver settings: the first cycle is the same computation
check(abs(form[0] - ref[0]) < 1e-9 and abs(rel[0] - ref[1]) < 1e-9 and abs(width[0] - ref[2]) < 1e-12,
      f"cycle 1 = seal-strip-30x4: {form[0]:.4g}/{ref[0]:.4g} s to set, {rel[0]:.4g}/{ref[1]:.4g} s to release, "
      f"{width[0] * 1e3:.4g}/{ref[2] * 1e3:.4g} mm")
# no drift: cycles 2 and 3 both start when the rest event finds the laminate below 30 degC
# everywhere; the event is located by CVODE's root finder, so the states they start from
# agree to the integrator's tolerances (rtol 1e-6): 1e-4 relative is far above that and far
# below the 5-50 % drift the schedule had without a rest (4.46 -> 6.70 mm over 50 cycles)
for name, x in (("power on to set", form), ("release", rel), ("set width", width)):
    check(abs(x[2] - x[1]) <= 1e-4 * abs(x[1]), f"no drift in {name}: cycle 2 {x[1]:.6g}, cycle 3 {x[2]:.6g}")
import shutil  # noqa: E402
shutil.rmtree(tmp1, ignore_errors=True)
for bad, what in [("stages[0].repeat=0", "at least 1"), ("stages[0].repeat=2.5", "whole number")]:
    p = subprocess.run([R2I2, "check", case, "--set", bad], capture_output=True, text=True, timeout=60)
    check(p.returncode == 65, f"repeat {bad.split('=')[1]} is refused ({p.stderr.strip()[-120:]})")
finish(tmp)
