#!/usr/bin/python3
"""`r2i2 inverse` with a variable shared by every target (a joint search): on the tiny
case, two targets (170 and 175 deg) each with their own span a and one shared height b.
Every call's objective must be the sum over the targets of (angle - target)^2 of that
call's designs, every call must give both targets the same b, the designed cases must
carry the shared b and their own a, the budget counts joint designs. Bad joint sections
are refused naming file and key."""
import csv
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, SRC, check, finish  # noqa: E402

tmp = tempfile.mkdtemp(prefix="r2i2-inverse-joint-")
case = os.path.join(tmp, "joint")
shutil.copytree(os.path.join(SRC, "tests", "opt", "data", "tiny"), case)
y = open(os.path.join(case, "case.yaml")).read()
y = y.replace("""  targets:
    - {name: bent, angle: 170 deg}""", """    - {name: b, key: "geometry.heaters[0].span[1]", lower: 8 mm, upper: 12 mm, start: 10 mm, resolution: 0.5 mm,
       shared: true}
  targets:
    - {name: bent, angle: 170 deg, start: {a: 18 mm}}
    - {name: less, angle: 175 deg, start: {a: 13 mm}}""").replace("budget: 4", "budget: 5")
open(os.path.join(case, "case.yaml"), "w").write(y)


def run(*args):
    p = subprocess.run([R2I2, *args], capture_output=True, text=True, timeout=380)  # ASan on a loaded machine
    return p.returncode, p.stdout, p.stderr


code, out, err = run("inverse", case)
check(code == 0, f"the joint search exits 0 ({err.strip()[-400:]})")
inv = os.path.join(case, "inverse")
hist = list(csv.DictReader(open(os.path.join(inv, "history.csv"))))
calls = {}
for h in hist:
    calls.setdefault(int(h["call"]), {})[h["target"]] = h
check(len(calls) >= 3 and all(set(c) == {"bent", "less"} for c in calls.values()),
      f"every call has a row per target ({len(calls)} calls)")
want = {"bent": 170.0, "less": 175.0}
ok_sum, ok_b = True, True
for c in calls.values():
    s = sum((float(c[t]["membrane.bend_angle.included [deg]"]) - want[t]) ** 2 for t in c)
    f = float(c["bent"]["objective [deg^2]"])
    # angles are printed to 1e-6 deg, the objective to 6 digits
    ok_sum &= abs(s - f) <= 1e-5 * max(1.0, f) and c["less"]["objective [deg^2]"] == c["bent"]["objective [deg^2]"]
    ok_b &= c["bent"]["b [mm]"] == c["less"]["b [mm]"]
check(ok_sum, "each call's objective is the sum of the targets' squared angle errors")
check(ok_b, "each call gives both targets the same b")
check(len({(c["bent"]["a [mm]"], c["bent"]["b [mm]"]) for c in calls.values()} |
          {(c["less"]["a [mm]"], c["less"]["b [mm]"]) for c in calls.values()}) >= 3, "the search moves")
check(max(int(c["bent"]["design"]) for c in calls.values()) <= 5, "the budget of 5 joint designs holds")
check(calls[1]["bent"]["a [mm]"] == "18" and calls[1]["less"]["a [mm]"] == "13" and calls[1]["bent"]["b [mm]"] == "10",
      "the first call is the targets' own starts and the shared start")
rows = {r["target"]: r for r in csv.DictReader(open(os.path.join(inv, "designs.csv")))}
check(set(rows) == {"bent", "less"} and rows["bent"]["b [mm]"] == rows["less"]["b [mm]"],
      "the designs share b")
best = min(calls.values(), key=lambda c: float(c["bent"]["objective [deg^2]"]))
check(all(rows[t]["a [mm]"] == best[t]["a [mm]"] for t in rows), "designs.csv is the best joint call")
for t in rows:
    text = open(os.path.join(inv, "designs", t, "case.yaml")).read()
    m = re.search(r"span:\s+- ([0-9.]+) mm\s+- ([0-9.]+) mm", text)
    check(m is not None and float(m.group(1)) == float(rows[t]["a [mm]"]) and
          float(m.group(2)) == float(rows[t]["b [mm]"]), f"the designed case of {t} has its a and the shared b")

bad = [
    ("start: {a: 13 mm}", "start: {a: 13 mm, b: 9 mm}", "inverse.targets[1].start.b", "shared by every target"),
    ("shared: true}", "shared: maybe}", "inverse.variables[5].shared", "maybe"),
]
for old, new, key, needle in bad:
    d = os.path.join(tmp, "bad")
    shutil.rmtree(d, ignore_errors=True)
    shutil.copytree(case, d, ignore=shutil.ignore_patterns("inverse*"))
    open(os.path.join(d, "case.yaml"), "w").write(y.replace(old, new, 1))
    code, out, err = run("inverse", d)
    check(code == 65 and key in err and needle in err, f"'{new}' refused naming {key} ({code}: {err.strip()[-200:]})")
finish(tmp)
