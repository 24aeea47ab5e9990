#!/usr/bin/python3
"""`r2i2 study accuracy --compare` on cases/heat-strip-30x4 (heating and cooling cut to
5 s each): the mesh ladder size_min = 1, 0.5, 0.25 mm run for the sheet and the layered
electrothermal fidelity. The CSV has a row per compared value, level and quantity; each
value's own error (Richardson on its own ladder) falls with refinement; the common
reference is the value listed last (layered), its extrapolated value, so the layered rows'
error against it is their own error and every row's is |value - reference|; the sheet
model's difference from layered (through-thickness conduction, about 1 %) dominates its
own mesh error at 0.25 mm (about 0.02 %), which only the common reference shows; layered
costs more wall time. A rerun reuses all six runs. A two-level ladder reuses its four
runs from the three-level one (runs are numbered level by level) and has no
extrapolation, so the reference is layered's finest level and that row has no error
against it. Bad --compare input is refused with a message naming the option and value,
exit 64 (65 for a value the case rejects), and the study's earlier table left as it was."""
import csv
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, check, copy_case, finish  # noqa: E402

tmp, case = copy_case("heat-strip-30x4", "r2i2-acc-cmp-")
cut = ["--set", "stages[0].duration=5 s", "--set", "stages[1].duration=5 s"]
KEY = "solver.electrothermal.fidelity"
QUANTITIES = ["electrothermal.heaters.strip.resistance_final", "electrothermal.energy.stored"]
table = os.path.join(case, "study-accuracy", "accuracy.csv")


def study(ladder, *extra, timeout=200):
    return subprocess.run([R2I2, "study", "accuracy", case, "-q", *cut, "--param", ladder, *extra],
                          capture_output=True, text=True, timeout=timeout)


def close(a, b, rel=1e-5):
    return abs(a - b) <= rel * max(abs(a), abs(b)) + 1e-12


p = study("mesh.size_min=1 mm,0.5 mm,0.25 mm", "--compare", f"{KEY}=sheet,layered")
check(p.returncode == 0, f"study exits 0 ({p.stderr.strip()[-300:]})")
rows = list(csv.DictReader(open(table)))
check(len(rows) == 2 * 3 * len(QUANTITIES), f"a row per compared value, level and quantity ({len(rows)})")
walls = {}
for q in QUANTITIES:
    ref = [float(x["reference_value"]) for x in rows if x["quantity"] == q]
    check(len(set(ref)) == 1, f"{q}: one reference value for every row")
    for value in ["sheet", "layered"]:
        r = [x for x in rows if x["quantity"] == q and x["compared"] == f"{KEY}={value}"]
        check([x["level"] for x in r] == ["0", "1", "2"], f"{q}, {value}: rows for levels 0, 1, 2")
        if len(r) != 3:
            continue
        walls[value] = sum(float(x["wall_time [s]"]) for x in r)
        v = [float(x["value"]) for x in r]
        e = [float(x["error"]) for x in r]
        eref = [float(x["error_vs_reference"]) for x in r]
        print(f"{q}, {value}: values {v}, own errors {e}, against the reference {eref}")
        check(r[0]["method"] == "richardson", f"{q}, {value}: its own ladder converges monotonically: Richardson")
        check(e[0] > e[1] > e[2] > 0, f"{q}, {value}: its own error falls with refinement")
        check(all(x["reference"] == f"{KEY}=layered" and x["reference_method"] == "extrapolated" for x in r),
              f"{q}, {value}: the reference named is layered, extrapolated")
        check(all(close(eref[i], abs(v[i] - ref[0])) for i in range(3)),
              f"{q}, {value}: error_vs_reference = |value - reference_value|")
        if value == "layered":
            check(close(ref[0], float(r[0]["extrapolated"])), f"{q}: the reference is layered's extrapolated value")
            check(all(close(eref[i], e[i]) for i in range(3)),
                  f"{q}: layered's error against the reference is its own error")
        else:
            check(eref[2] > 5 * e[2],
                  f"{q}: sheet's difference from layered ({eref[2]:.3g}) dominates its own mesh error ({e[2]:.3g})")
check(walls.get("layered", 0) > walls.get("sheet", math.inf),
      f"the layered ladder costs more wall time than the sheet ladder ({walls})")
check(os.path.isfile(os.path.join(case, "study-accuracy", "accuracy.png")), "the error-against-time plot")
check(f"common reference: {KEY}=layered" in p.stdout and f"\n{KEY}=sheet\n" in p.stdout
      and f"\n{KEY}=layered\n" in p.stdout, "the table on stdout names the reference and groups by compared value")

p = study("mesh.size_min=1 mm,0.5 mm,0.25 mm", "--compare", f"{KEY}=sheet,layered")
check("6 runs (3 levels x 2 values): 0 run, 6 done earlier" in p.stdout, "a rerun reuses every run")

# bad input: refused before anything runs, the table above kept
before = open(table, "rb").read()
link = os.readlink(os.path.join(case, "study-accuracy", "000"))
bad = [
    ([f"{KEY}"], 64, f"--compare '{KEY}': expected KEY=A,B"),
    ([f"{KEY}=sheet"], 64, "a comparison needs at least 2"),
    (["solver.electrothermal.fidelty=sheet,layered"], 64, "unknown key 'solver.electrothermal.fidelty'"),
    ([f"{KEY}=sheet,shet"], 65, "value 'shet'"),
    (["mesh.size_min=1 mm,2 mm"], 64, "mesh.size_min is also the ladder's --param"),
    ([f"{KEY}=sheet,sheet"], 64, "the value 'sheet' is listed twice"),
    ([f"{KEY}=sheet,layered", "--compare", "solver.electrothermal.rtol=1e-3,1e-5"], 64, "one --compare only"),
]
for args, code, message in bad:
    p = study("mesh.size_min=1 mm,0.5 mm,0.25 mm", "--compare", *args, timeout=60)
    check(p.returncode == code and message in p.stderr and "--compare" in p.stderr,
          f"--compare {' '.join(args)}: exit {code}, '{message}' ({p.returncode}: {p.stderr.strip()[-200:]})")
p = subprocess.run([R2I2, "study", "accuracy", case, "--compare", "mesh.size_min=1 mm,2 mm"],
                   capture_output=True, text=True, timeout=60)
check(p.returncode == 64 and "the default ladder's key" in p.stderr, "the default ladder's key cannot be compared")
p = subprocess.run([R2I2, "sweep", case, "--param", "mesh.size_min=1 mm", "--compare", f"{KEY}=sheet,layered"],
                   capture_output=True, text=True, timeout=60)
check(p.returncode == 64 and "belongs to 'study accuracy'" in p.stderr, "--compare belongs to study accuracy")
check(open(table, "rb").read() == before and os.readlink(os.path.join(case, "study-accuracy", "000")) == link,
      "bad input leaves the earlier table and runs as they were")

p = study("mesh.size_min=1 mm,0.5 mm", "--compare", f"{KEY}=sheet,layered",
          "--report", "electrothermal.energy.stored")
rows = list(csv.DictReader(open(table)))
check(p.returncode == 0 and "4 runs (2 levels x 2 values): 0 run, 4 done earlier" in p.stdout,
      f"two levels: the runs done above are reused ({p.stdout.strip()[-120:]})")
if check(len(rows) == 4, "two levels: a row per compared value and level"):
    lay, sheet = rows[2:], rows[:2]
    ref = float(lay[1]["value"])
    check(all(x["reference_method"] == "finest level" and close(float(x["reference_value"]), ref) for x in rows),
          "no extrapolation: the reference is layered's finest level")
    check(lay[1]["error_vs_reference"] == "nan" and lay[1]["error"] == "nan",
          "the reference row has no error against itself")
    check(all(close(float(x["error_vs_reference"]), abs(float(x["value"]) - ref)) for x in sheet + lay[:1]),
          "the other rows: |value - layered's finest|")
finish(tmp)
