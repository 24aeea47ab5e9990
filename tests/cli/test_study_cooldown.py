#!/usr/bin/python3
"""`r2i2 study cooldown` on cases/seal-strip-30x4 at 1.5, 2 and 3 W (heating stage
shortened to 12 s): a row per power in cooldown.csv and a plot; the heat-up time to the
flow onset falls as the power rises (the heater's temperature rise grows with the power
at every instant, so the onset is reached sooner: strictly decreasing); the steady peak
temperature and seal width rise with it, the steady power is the drive; the seal sets
after power off in every point; the points stop after the cool-down (no membrane); a bad
power list is refused. Then 1.5 and 7 W: 7 W burns the laminate (above the sheet's
max_temperature), so the study exits non-zero, after writing a table whose 7 W row is
marked failed with that reason, and the 1.5 W row is whole."""
import csv
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, check, copy_case, finish  # noqa: E402


tmp, case = copy_case("seal-strip-30x4", "r2i2-cool-")
p = subprocess.run([R2I2, "study", "cooldown", case, "--power", "1.5,2,3 W", "--set", "stages[0].duration=12 s",
                    "--set", "mesh.size_min=0.5 mm"], capture_output=True, text=True, timeout=250)
check(p.returncode == 0, f"study exits 0 ({p.stderr.strip()[-300:]})")
rows = list(csv.DictReader(open(os.path.join(case, "study-cooldown", "cooldown.csv"))))
check(len(rows) == 3, "a row per power")
heat = [float(r["heat_up [s]"]) for r in rows]
check(heat[0] > heat[1] > heat[2] > 0, f"heat-up falls with power ({heat})")
peak = [float(r["steady_peak [K]"]) for r in rows]
width = [float(r["steady_width_above_flow_onset [m]"]) for r in rows]
check(peak[0] < peak[1] < peak[2] and width[0] < width[1] < width[2], f"steady peak and width rise ({peak}, {width})")
check(all(abs(float(r["steady_power [W]"]) - w) < 1e-9 for r, w in zip(rows, (1.5, 2, 3))), "steady power = drive")
check(all(r["status"] == "ok" for r in rows), "every point ok")
setaf = [r["set_after_power_off [s]"] for r in rows]
check(all(v != "" and float(v) > 0 for v in setaf), f"the seal sets after power off at every power ({setaf})")
check(os.path.isfile(os.path.join(case, "study-cooldown", "cooldown.png")), "the figure")
check(not os.path.exists(os.path.join(case, "sweep")), "the study has its own folder: no sweep/ beside it")
# the case goes on to inflate and release; the points stop after the cool-down under
# vacuum (stop_after), so no point builds the membrane
import json  # noqa: E402
for k in range(3):
    s = json.load(open(os.path.join(case, "study-cooldown", f"{k:03d}", "results", "summary.json")))
    check(s["complete"] and s["stages_total"] == 2 and list(s["stages"]) == ["form", "cool"],
          f"point {k} runs form and cool only ({list(s['stages'])}, {s['stages_total']} stages)")
    check(not s["physics"]["membrane"]["built"], f"point {k} never builds the membrane")
check("every point runs with stop_after=cool" in p.stderr, "the study says why the points stop early")
check("heat-up [s]" in p.stdout, "the table on stdout")
q = subprocess.run([R2I2, "study", "cooldown", case, "--power", "1,2,3"], capture_output=True, text=True, timeout=60)
check(q.returncode == 65 and "no unit" in q.stderr, f"powers without a unit are refused ({q.returncode})")
q = subprocess.run([R2I2, "study", "cooldown", case, "--power", "1.5,7 W", "--set", "stages[0].duration=12 s",
                    "--set", "mesh.size_min=0.5 mm"], capture_output=True, text=True, timeout=250)
rows = list(csv.DictReader(open(os.path.join(case, "study-cooldown", "cooldown.csv"))))
check(q.returncode != 0 and "1 of 2 drive values failed" in q.stderr, f"a failed point fails the study ({q.returncode})")
check(len(rows) == 2 and rows[0]["status"] == "ok" and rows[0]["heat_up [s]"] != "", "the 1.5 W row is whole")
check(rows[1]["status"] == "failed" and "max_temperature" in rows[1]["note"], f"7 W marked with its reason ({rows[1]})")
check("FAILED" in q.stdout, "FAILED on stdout")
q = subprocess.run([R2I2, "study", "warmup", case, "--power", "1 W"], capture_output=True, text=True, timeout=60)
check(q.returncode == 64, "an unknown study is a usage error")
finish(tmp)
