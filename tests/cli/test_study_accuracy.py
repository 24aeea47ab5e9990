#!/usr/bin/python3
"""`r2i2 study accuracy` on cases/heat-strip-30x4 (heating and cooling cut to 5 s each):
a mesh ladder size_min = 1, 0.5, 0.25 mm. The heater's final resistance and the stored
heat converge monotonically, so the error is Richardson's with the observed order: the
order is between 1 and 2.5 (P1 elements: 2 for smooth fields, lower near the trace's
corners), and the extrapolated value lies beyond the finest level on the side the
ladder moves to; the error estimates fall with refinement and the wall time grows.
The CSV has a row per level and quantity, the plot exists, and a two-level ladder falls
back to "vs finest". A ladder whose parameters have different numbers of levels is
refused."""
import csv
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, check, copy_case, finish  # noqa: E402

tmp, case = copy_case("heat-strip-30x4", "r2i2-acc-")
cut = ["--set", "stages[0].duration=5 s", "--set", "stages[1].duration=5 s"]
p = subprocess.run([R2I2, "study", "accuracy", case, "-q", *cut, "--param", "mesh.size_min=1 mm,0.5 mm,0.25 mm"],
                   capture_output=True, text=True, timeout=200)
check(p.returncode == 0, f"study exits 0 ({p.stderr.strip()[-300:]})")
rows = list(csv.DictReader(open(os.path.join(case, "study-accuracy", "accuracy.csv"))))
for key in ["electrothermal.heaters.strip.resistance_final", "electrothermal.energy.stored"]:
    r = [x for x in rows if x["quantity"] == key]
    check(len(r) == 3, f"{key}: a row per level")
    if len(r) != 3:
        continue
    v = [float(x["value"]) for x in r]
    e = [float(x["error"]) for x in r]
    order, ext = float(r[0]["observed_order"]), float(r[0]["extrapolated"])
    print(f"{key}: values {v}, errors {e}, order {order:.3f}, extrapolated {ext:.8g}")
    check(r[0]["method"] == "richardson", f"{key}: monotone, so Richardson")
    check(1.0 < order < 2.5, f"{key}: observed order {order:.2f} in (1, 2.5)")
    check((ext - v[2]) * (v[2] - v[1]) > 0, f"{key}: the extrapolation continues the ladder's direction")
    check(e[0] > e[1] > e[2] > 0, f"{key}: the error falls with refinement")
wall = [float(x["wall_time [s]"]) for x in rows[:3]]
check(wall[2] > wall[0], f"the finest level costs more wall time than the coarsest ({wall})")
check(os.path.isfile(os.path.join(case, "study-accuracy", "accuracy.png")), "the error-against-time plot")
check("observed order" in p.stdout, "the table on stdout")

p = subprocess.run([R2I2, "study", "accuracy", case, "-q", *cut, "--param", "mesh.size_min=1 mm,0.5 mm",
                    "--report", "electrothermal.energy.stored"], capture_output=True, text=True, timeout=200)
rows = list(csv.DictReader(open(os.path.join(case, "study-accuracy", "accuracy.csv"))))
check(p.returncode == 0 and len(rows) == 2 and rows[0]["method"] == "vs finest" and rows[1]["error"] == "nan",
      "two levels: the error against the finest, none for the finest itself")
check("2 level(s): 0 run, 2 done earlier" in p.stdout, "levels run before are reused")
p = subprocess.run([R2I2, "study", "accuracy", case, "--param", "mesh.size_min=1 mm,0.5 mm",
                    "--param", "mesh.size_max=4 mm"], capture_output=True, text=True, timeout=60)
check(p.returncode == 64 and "same number of levels" in p.stderr, "unequal ladders are refused")
finish(tmp)
