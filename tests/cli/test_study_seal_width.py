#!/usr/bin/python3
"""`r2i2 study seal-width`. (1) seal-strip-30x4 at 1.5 and 3 W, heated 12 and 20 s (mesh
0.5 mm): a row per (power, time) in seal_width.csv and a plot; the set width grows with
the energy put in: it never falls with power at a fixed time or with time at a fixed
power (the interface temperature rises with both at every instant, and the healing
integral with it), and the strongest point is strictly wider than the weakest. (2)
bend-diamond-28x28 at its own 3 W, 30 s (mesh 1.5 mm, inflation cut to 0.5 ms of
pseudo-time: this checks the mechanism, not a converged angle): the predicted-seal point
runs the electrothermal and the nominal one does not (its seal is prescribed), and both
give a bend angle."""
import csv
import json
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, check, copy_case, finish  # noqa: E402

tmp, case = copy_case("seal-strip-30x4", "r2i2-sealw-")
p = subprocess.run([R2I2, "study", "seal-width", case, "--power", "1.5,3 W", "--time", "12,20 s",
                    "--set", "mesh.size_min=0.5 mm"], capture_output=True, text=True, timeout=200)
check(p.returncode == 0, f"study exits 0 ({p.stderr.strip()[-300:]})")
rows = list(csv.DictReader(open(os.path.join(case, "study-seal-width", "seal_width.csv"))))
check(len(rows) == 4, "a row per (power, time)")
w = {(float(r["power [W]"]), float(r["heating_time [s]"])): float(r["seal_width_set_mean [m]"]) for r in rows}
print("set width [mm]:", {k: round(v * 1e3, 3) for k, v in w.items()})
check(all(v > 0 for v in w.values()), "a seal forms at every point")
check(w[(3, 12)] >= w[(1.5, 12)] and w[(3, 20)] >= w[(1.5, 20)], "no narrower with more power")
check(w[(1.5, 20)] >= w[(1.5, 12)] and w[(3, 20)] >= w[(3, 12)], "no narrower with more time")
check(w[(3, 20)] > w[(1.5, 12)], "the most energy gives a wider seal than the least")
nominal = float(rows[0]["nominal_width [m]"])
check(abs(nominal - 4e-3) < 1e-12, f"the nominal width is the 4 mm trace ({nominal})")
check(os.path.isfile(os.path.join(case, "study-seal-width", "seal_width.png")), "the figure")
check("width [mm]" in p.stdout, "the table on stdout")

tmp2, case2 = copy_case("bend-diamond-28x28", "r2i2-sealw-")
p = subprocess.run([R2I2, "study", "seal-width", case2, "-q", "--set", "mesh.size_min=1.5 mm", "--set",
                    "mesh.size_max=4 mm", "--set", "stages[2].duration=0.5 ms", "--set", "stages[2].until=duration"],
                   capture_output=True, text=True, timeout=200)
check(p.returncode == 0, f"bend study exits 0 ({p.stderr.strip()[-300:]})")
rows = list(csv.DictReader(open(os.path.join(case2, "study-seal-width", "seal_width.csv"))))
b, bn = float(rows[0]["bend_angle_predicted_seal [deg]"]), float(rows[0]["bend_angle_nominal_seal [deg]"])
print(f"bend: {b:.4g} deg with the formed seal, {bn:.4g} deg with the nominal one")
check(math.isfinite(b) and math.isfinite(bn), "both bend angles are there")
s0 = json.load(open(os.path.join(case2, "study-seal-width", "000", "results", "summary.json")))
s1 = json.load(open(os.path.join(case2, "study-seal-width", "001", "results", "summary.json")))
check(s0["physics"]["electrothermal"]["built"] and s0["physics"]["seal"]["built"], "the formed seal is simulated")
check(not s1["physics"]["electrothermal"]["built"] and not s1["physics"]["seal"]["built"],
      "the nominal seal is prescribed (no electrothermal, no seal physics)")
check(os.path.isfile(os.path.join(case2, "study-seal-width", "bend_angle.png")), "the bend figure")
import shutil  # noqa: E402
shutil.rmtree(tmp2, ignore_errors=True)
finish(tmp)
