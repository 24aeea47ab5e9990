#!/usr/bin/python3
"""A stage filled through the inlet (`supply`, docs/membrane.md "Filling through the
inlet"): the default chain to its inflation on a 4 / 1.5 mm mesh, the chamber fed at
15 kPa through a 1 m tube. The fill time is reported (`stages.inflate.membrane.fill.*`),
the stage lasts exactly that long, a bore half as wide takes 16 times as long (the
Poiseuille conductance's d^4 on the same load path: exact), the shape is the supplied
pressure's equilibrium either way, a turbulent start is warned of, and a supply on a
stage under vacuum is refused naming the key."""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import check, copy_case, finish, run_r2i2  # noqa: E402

tmp, case = copy_case("bend-diamond-28x28", "r2i2-supply-")
BASE = ["-q", "--no-progress", "--set", "mesh.size_max=4 mm", "--set", "mesh.size_min=1.5 mm", "--set",
        "stop_after=inflate"]


def val(d):
    return d["value"] if isinstance(d, dict) else d


def run(bore):
    code, out = run_r2i2("run", case, *BASE, "--set", "stages[2].supply={tube_length: 1 m, tube_diameter: %s}" % bore,
                         timeout=300)
    check(code == 0, f"the run with a {bore} tube exits 0" + ("" if code == 0 else ": " + out[-300:]))
    with open(os.path.join(case, "results", "summary.json")) as f:
        s = json.load(f)
    return s, out


s1, out1 = run("1 mm")
m1 = s1["stages"]["inflate"]["membrane"]
t1 = val(m1["fill"]["time"])
dur = val(s1["stages"]["inflate"]["end"]) - val(s1["stages"]["inflate"]["start"])
print(f"1 mm bore: fill {t1:.4f} s, stage {dur:.4f} s, Reynolds {val(m1['fill']['reynolds_max']):.0f}, "
      f"angle {val(m1['bend_angle']['included']):.4f} deg")
check(1.0 < t1 < 60.0, "the fill takes seconds through a 1 mm bore")
check(abs(dur - t1) < 1e-9 * (1 + t1), "the stage lasts as long as the fill")
check(val(m1["fill"]["reynolds_max"]) < 2300 and "not laminar" not in out1, "the 1 mm bore's flow is laminar")
check(abs(val(m1["fill"]["pressure_end"]) - 0.99 * 15000) < 1e-6, "the fill ends at 0.99 of the supply's pressure")

tr = s1["transitions"]["formation_1"]
check("fill through the supply's tube" in tr["settling_criterion"] and
      abs(val(tr["settled_time"]) - val(s1["stages"]["inflate"]["end"])) < 1e-9,
      "the formation's shape settles when the fill ends, and its criterion says so")

s2, out2 = run("0.5 mm")
m2 = s2["stages"]["inflate"]["membrane"]
t2 = val(m2["fill"]["time"])
print(f"0.5 mm bore: fill {t2:.4f} s ({t2 / t1:.9f} x)")
check(abs(t2 / t1 - 16.0) < 1e-9, "half the bore: 16 times the fill time")
check(val(m2["bend_angle"]["included"]) == val(m1["bend_angle"]["included"]),
      "the shape is the supplied pressure's equilibrium, whatever the tube")

s3, out3 = run("3 mm")
check("not laminar" in out3, "a 3 mm bore's turbulent start is warned of")

code, out = run_r2i2("run", case, *BASE, "--set", "stages[0].supply={tube_length: 1 m, tube_diameter: 1 mm}",
                     timeout=60)
check(code == 65 and "stages[0].supply" in out and "must be positive" in out,
      f"a supply under vacuum is refused naming the key (exit {code}: {out.strip()[-200:]})")
finish(tmp)
