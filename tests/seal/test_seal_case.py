#!/usr/bin/python3
"""cases/seal-strip-30x4, the paper's form / cool / inflate / release cycle, end to end:
the plan builds no membrane (fused seals), the seal forms under vacuum, sets after power
off, holds the 7 kPa inflation and releases on reheating; the bonded width never exceeds
the width the interface spent above the flow onset (bonding needs it, up to one element
h = 0.25 mm of interpolation); the energy balance of the electrothermal closes; and the
times match the reference of this model version within one coupling step (0.1 s):
set 2.8 s after power off, released 1.7 s after the reheat starts (regression)."""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, check, copy_case, finish  # noqa: E402


tmp, case = copy_case("seal-strip-30x4", "r2i2-seal-")
p = subprocess.run([R2I2, "run", case], capture_output=True, text=True, timeout=250)
check(p.returncode == 0, f"run exits 0 ({p.stderr.strip()[-300:]})")
s = json.load(open(os.path.join(case, "results", "summary.json")))
v = lambda d: d["value"]
st = s["stages"]
check(not any(st[k]["physics"]["membrane"]["run"] for k in st), "no stage builds the membrane")
check(st["inflate"]["status"] == "nothing to simulate", "the inflation with set fused seals needs no physics")
seal = s["seal"]
set_after = v(seal["formation"]["set_after_power_off"])
released = v(seal["release"]["total"])
check(abs(set_after - 2.8) <= 0.1 + 1e-9, f"set {set_after:.3f} s after power off (reference 2.8 s)")
check(abs(released - 1.7) <= 0.1 + 1e-9, f"released {released:.3f} s after the reheat (reference 1.7 s)")
check(st["cool"]["end"]["value"] < 80.0, "the cool stage ended on the set event, before its 60 s")
w = s["seal_width"]["strip"]
bonded = v(w["form"]["bonded"]["mean"])
above = v(st["form"]["electrothermal"]["strip"]["width_above_flow_onset"])
check(bonded <= above + 0.25e-3, f"bonded width {1e3*bonded:.3f} mm <= width above onset {1e3*above:.3f} mm + h")
check(v(w["cool"]["set"]["mean"]) > 0.9 * 4e-3, "the set seal is at least 0.9 of the 4 mm trace")
check(v(w["release"]["bonded"]["max"]) == 0.0, "nothing is left bonded after the release")
check(abs(v(s["electrothermal"]["energy"]["balance_error"])) < 5e-3, "electrothermal energy balance within 0.5 %")
for f in ["seal.csv", "seal_width_strip.csv", "seal_width_strip.png", "electrothermal.csv"]:
    check(os.path.isfile(os.path.join(case, "results", f)), f"results/{f}")
finish(tmp)
