#!/usr/bin/python3
"""`r2i2 inverse` on a tiny case (40 x 16 mm, 2 mm mesh, about 1 s a membrane run): the
output folder has every file; the equality constraints put the leads at +-a/2 exactly in
the designed case; the designed case reruns to the reported angle; a rerun replays the
search from the cache without one membrane run and writes the same history; bad inverse
sections are refused (exit 65) naming file, key, value and what was expected."""
import csv
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, SRC, check, finish  # noqa: E402

tmp = tempfile.mkdtemp(prefix="r2i2-inverse-")
case = os.path.join(tmp, "tiny")
shutil.copytree(os.path.join(SRC, "tests", "opt", "data", "tiny"), case)


def run(*args, d=case):
    p = subprocess.run([R2I2, *args], capture_output=True, text=True, timeout=280)  # an ASan build on a loaded machine
    return p.returncode, p.stdout, p.stderr


code, out, err = run("inverse", case)
check(code == 0, f"inverse exits 0 ({err.strip()[-400:]})")
inv = os.path.join(case, "inverse")
for f in ["designs.csv", "history.csv", "history.png", "pattern.svg", "cache/evaluations.csv",
          "designs/bent/case.yaml"]:
    check(os.path.isfile(os.path.join(inv, f)), f"inverse/{f} written")
check(not os.path.exists(os.path.join(case, "inverse.partial")), "the partial folder was renamed")
left = [f for f in os.listdir(os.path.join(inv, "runs")) if f.startswith(("claim-", "slot-"))]
check(not left, f"no claim or slot file is left ({left})")
rows = list(csv.DictReader(open(os.path.join(inv, "designs.csv"))))
check(len(rows) == 1 and rows[0]["target"] == "bent", "one row per target")
a = float(rows[0]["a [mm]"])
angle = float(rows[0]["membrane.bend_angle.included [deg]"])
check(8 <= a <= 24, f"the design respects its bounds (a = {a} mm)")
check(abs(a / 0.5 - round(a / 0.5)) < 1e-9, f"the design is on the 0.5 mm resolution grid ({a})")
check(int(rows[0]["designs_evaluated"]) <= 4, "the budget of 4 designs holds")
hist = list(csv.DictReader(open(os.path.join(inv, "history.csv"))))
best = min(float(r["objective [deg^2]"]) for r in hist)
check(abs(best - (angle - 170) ** 2) < 1e-3 * max(1, best), "designs.csv reports the best design of the history")
check(all(8 <= float(r["a [mm]"]) <= 24 for r in hist), "every design asked for is inside the bounds")

# the ties: east lead at [a/2, 0] -> [a/2 - 1.5, 0], west mirrored
text = open(os.path.join(inv, "designs", "bent", "case.yaml")).read()
check("inverse:" not in text, "the designed case has no inverse section")
m = re.search(r"- name: east\s+segment:\s+- - ([-0-9.e]+) mm\s+- 0\s+- - ([-0-9.e]+) mm", text)
w = re.search(r"- name: west\s+segment:\s+- - ([-0-9.e]+) mm\s+- 0\s+- - ([-0-9.e]+) mm", text)
check(m is not None and w is not None, "the leads are in the designed case")
if m and w:
    e0, e1, w0, w1 = float(m.group(1)), float(m.group(2)), float(w.group(1)), float(w.group(2))
    check(abs(e0 - a / 2) < 1e-9 and abs(e1 - (a / 2 - 1.5)) < 1e-9, f"east lead tied to a/2 ({e0}, {e1}; a = {a})")
    check(abs(w0 + a / 2) < 1e-9 and abs(w1 + a / 2 - 1.5) < 1e-9, f"west lead tied to -a/2 ({w0}, {w1})")

# the designed case reruns to the reported angle (the same runs, deterministic)
design = os.path.join(inv, "designs", "bent")
code, out, err = run("-q", "run", design)
check(code == 0, f"the designed case runs ({err.strip()[-200:]})")
log = open(os.path.join(design, "results", "run.log")).read()
g = re.search(r"bend angle ([0-9.]+) deg included", log)
check(g is not None and abs(float(g.group(1)) - angle) < 0.01,
      f"it bends to the reported angle ({g.group(1) if g else None} vs {angle:.2f} deg)")

# a rerun: every design from the cache, the same history
h1 = open(os.path.join(inv, "history.csv")).read()
code, out, err = run("inverse", case)
check(code == 0, "a rerun exits 0")
check("start simplex vertex" not in err and "computed 0" in err, "the rerun computes nothing")
check(not os.path.isdir(os.path.join(case, "inverse", "runs")) or
      not [f for f in os.listdir(os.path.join(case, "inverse", "runs")) if not f.endswith(".json")],
      "and starts no run")
h2 = open(os.path.join(case, "inverse", "history.csv")).read()
strip = lambda h: [",".join(l.split(",")[:4] + l.split(",")[5:]) for l in h.splitlines()]  # noqa: E731
check(strip(h1) == strip(h2), "the rerun's history is the first one's (designs and angles, call by call)")

# bad input: file, key, value, expectation; nothing run
yaml = open(os.path.join(case, "case.yaml")).read()
bad = [
    ("lower: 8 mm, upper: 24 mm", "lower: 8 mm, upper: 6 mm", "inverse.variables[0].upper", "greater than lower"),
    ("key: \"geometry.heaters[0].span[0]\"", "key: \"geometry.heaters[0].spam[0]\"", "inverse.variables[0].key",
     "not a value of the case"),
    ("equals: a, scale: 0.5}", "equals: b, scale: 0.5}", "inverse.variables[1].equals", "'b' is not a variable"),
    ("angle: 170 deg", "angle: 170 mm", "inverse.targets[0].angle", "angle"),
    ("budget: 4,", "budget: -2,", "inverse.optimizer.budget", "-2"),
    ("seed: 3,", "seeds: 3,", "inverse.optimizer", "seeds"),
    ("lower: 8 mm, upper: 24 mm", "lower: 2 mm, upper: 24 mm", "corner of the bounds (a = 2 mm)",
     "inner hole vanishes"),
]
for old, new, key, needle in bad:
    d = os.path.join(tmp, "bad")
    shutil.rmtree(d, ignore_errors=True)
    shutil.copytree(case, d, ignore=shutil.ignore_patterns("inverse*"))
    with open(os.path.join(d, "case.yaml"), "w") as f:
        f.write(yaml.replace(old, new, 1))
    code, out, err = run("inverse", d)
    check(code == 65 and key in err and needle in err and "case.yaml" in err,
          f"'{new}' refused with exit 65 naming {key} ({code}: {err.strip()[-200:]})")
    check(not os.path.exists(os.path.join(d, "inverse.partial")), "  and nothing was run")
d = os.path.join(tmp, "none")
shutil.copytree(os.path.join(SRC, "cases", "bend-diamond-14x28"), d)
code, out, err = run("inverse", d)
check(code == 65 and "inverse" in err and "missing" in err, f"a case without an inverse section ({err.strip()})")
finish(tmp)
