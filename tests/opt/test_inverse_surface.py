#!/usr/bin/python3
"""`r2i2 inverse` with the surface objective (cases/inverse-surface-recover): the target
is the inflated mid-surface of a run at a = 14 mm; started at a = 22 mm the search must
recover a = 14 mm, the design whose run is the target run (misfit 0 up to rounding), and
the misfit of the designs it asked for must grow with |a - 14 mm| on either side (a
single basin on this case). Per-target warm starts: each target's first design is its
own start. Bad surface sections are refused naming file and key."""
import csv
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, SRC, check, finish  # noqa: E402

tmp = tempfile.mkdtemp(prefix="r2i2-inverse-surface-")
case = os.path.join(tmp, "recover")
shutil.copytree(os.path.join(SRC, "cases", "inverse-surface-recover"), case)


def run(*args):
    p = subprocess.run([R2I2, *args], capture_output=True, text=True, timeout=380)  # ASan on a loaded machine
    return p.returncode, p.stdout, p.stderr


code, out, err = run("-q", "run", os.path.join(case, "target"))
check(code == 0, f"the target case runs ({err.strip()[-300:]})")
code, out, err = run("inverse", case)
check(code == 0, f"inverse exits 0 ({err.strip()[-400:]})")
rows = list(csv.DictReader(open(os.path.join(case, "inverse", "designs.csv"))))
check(len(rows) == 1, "one design")
if rows:
    r = rows[0]
    a, rms = float(r["a [mm]"]), float(r["rms_normal_angle [deg]"])
    # the target run is the run at a = 14 mm: the same mesh and path, so the misfit is 0
    # up to rounding (measured 3.6e-14 deg RMS); the tolerance is 0.001 deg
    check(a == 14.0, f"a = 14 mm recovered from a start at 22 mm (got {a} mm)")
    check(rms < 1e-6 and r["stop"] == "tolerance" and r["within_tolerance"] == "1",
          f"RMS normal angle {rms:.3g} deg, stopped by the tolerance ({r['stop']})")
    check(int(r["designs_evaluated"]) <= 14, f"within the budget ({r['designs_evaluated']} designs)")
hist = list(csv.DictReader(open(os.path.join(case, "inverse", "history.csv"))))
m = {}
for h in hist:
    m[float(h["a [mm]"])] = float(h["surface.normal_misfit [deg^2]"])
left = sorted((a, e) for a, e in m.items() if a < 14)
right = sorted((a, e) for a, e in m.items() if a > 14)
check(all(left[i][1] > left[i + 1][1] for i in range(len(left) - 1)) and
      all(right[i][1] < right[i + 1][1] for i in range(len(right) - 1)) and len(left) + len(right) >= 4,
      f"the misfit grows with |a - 14 mm| on both sides ({sorted(m.items())})")

# per-target warm starts (the angle objective on the same tiny case): every target's
# first design is its own start, before any shared simplex
ws = os.path.join(tmp, "warm")
shutil.copytree(os.path.join(SRC, "tests", "opt", "data", "tiny"), ws)
y = open(os.path.join(ws, "case.yaml")).read()
y = y.replace("- {name: bent, angle: 170 deg}",
              "- {name: bent, angle: 170 deg, start: {a: 18 mm}}\n"
              "    - {name: other, angle: 175 deg, start: {a: 12.5 mm}}").replace("budget: 4", "budget: 2")
open(os.path.join(ws, "case.yaml"), "w").write(y)
code, out, err = run("inverse", ws)
check(code == 0 and "start simplex" not in err, f"warm-started targets run without the shared simplex ({code})")
hist = list(csv.DictReader(open(os.path.join(ws, "inverse", "history.csv"))))
first = {}
for h in hist:
    first.setdefault(h["target"], float(h["a [mm]"]))
check(first == {"bent": 18.0, "other": 12.5}, f"each target starts at its own start ({first})")

yaml = open(os.path.join(case, "case.yaml")).read()
bad = [
    ("- {name: recover, surface: {fields: target/results/fields.h5}}",
     "- {name: recover, surface: {fields: target/results/fields.h5}}\n    - {name: two, surface: {cylinder: 80 mm}}",
     65, "inverse.targets", "one target"),
    ("surface: {fields: target/results/fields.h5}}", "angle: 90 deg, surface: {fields: target/results/fields.h5}}",
     65, "inverse.targets[0]", "angle"),
    ("surface: {fields: target/results/fields.h5}}", "surface: {fields: t.h5, cylinder: 80 mm}}",
     65, "inverse.targets[0].surface", "exactly one of"),
    ("surface: {fields: target/results/fields.h5}}", "surface: {cylinder: 0 mm}}",
     65, "inverse.targets[0].surface.cylinder", "must not be 0"),
    ("objective: surface", "objective: surface\n  measure: membrane.bend_angle.included", 65, "inverse.measure",
     "normal misfit"),
    ("objective: surface", "objective: shape", 65, "inverse.objective", "shape"),
    ("grid: [20, 8]", "grid: [1, 8]", 65, "inverse.surface.grid", "two integers"),
    ("start: 22 mm, resolution", "start: 22 mm, resolution", 65, "inverse.targets[0].start.a", "between the bounds"),
    ("fields: target/results/fields.h5", "fields: nowhere/fields.h5", 66, "inverse.targets[0].surface.fields",
     "no such file"),
]
for old, new, want, key, needle in bad:
    d = os.path.join(tmp, "bad")
    shutil.rmtree(d, ignore_errors=True)
    shutil.copytree(case, d, ignore=shutil.ignore_patterns("inverse*"))
    text = yaml.replace(old, new, 1)
    if key == "inverse.targets[0].start.a":
        text = text.replace("surface: {fields:", "start: {a: 30 mm}, surface: {fields:", 1)
    with open(os.path.join(d, "case.yaml"), "w") as f:
        f.write(text)
    code, out, err = run("inverse", d)
    check(code == want and key in err and needle in err, f"'{new[:60]}' refused with exit {want} naming {key} "
          f"({code}: {err.strip()[-220:]})")
    check(not os.path.exists(os.path.join(d, "inverse.partial")), "  and nothing was run")
finish(tmp)
