#!/usr/bin/python3
"""A scene stopped at any stage boundary and restarted goes on with every physics' state
(docs/robustness.md): the default chain (cases/bend-diamond-28x28, form, cool, inflate,
release while inflated, reinflate from the carried shape) on a 4 / 1.5 mm mesh, run once
in one go and then once per boundary, stopped by SIGTERM as the stage before it ends and
continued with `r2i2 run CASE --restart`. Every number of summary.json but wall and CPU
times must be identical to the run in one go: the temperatures and bonds, the membrane's
carried state (the stop before `reinflate` restarts ahead of the seal-pattern change, so
the released shape is carried from the restored sheets), the energy accounts of every
physics (the electrothermal's stored heat reads the stage's laminate coefficients,
which the checkpoint's stage restores) and the transition times."""
import json
import os
import shutil
import signal
import subprocess
import sys

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, check, copy_case, finish, summary_leaves  # noqa: E402

COARSE = ["--set", "mesh.size_max=4 mm", "--set", "mesh.size_min=1.5 mm"]
TIMING = ("wall_time", "cpu_time", "triangle_steps_per_second", "triangle_steps_per_cpu_second", "wall")


def numbers(case):
    with open(os.path.join(case, "results", "summary.json")) as f:
        la = summary_leaves(json.load(f))
    return {k: v for k, v in la.items() if k.split(".")[-1] not in TIMING and not k.startswith("restart.")}


tmp, ref = copy_case("bend-diamond-28x28", "r2i2-restart-stages-")
p = subprocess.run([R2I2, "run", ref, "-q", "--no-progress", *COARSE], capture_output=True, text=True, timeout=300)
check(p.returncode == 0, f"the run in one go exits 0 ({p.stderr[-300:]})")
want = numbers(ref)
others = []
for before, after in (("seal", "cool"), ("cool", "inflate"), ("inflate", "release"), ("release", "reinflate")):
    tmp2, case = copy_case("bend-diamond-28x28", "r2i2-restart-stages-" + after + "-")
    others.append(tmp2)
    run = subprocess.Popen([R2I2, "run", case, "--no-progress", *COARSE], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True)
    for line in run.stderr:  # one line per stage when stderr is not a terminal
        if f"stage '{before}': simulated" in line:
            run.send_signal(signal.SIGTERM)
            break
    run.communicate(timeout=300)
    check(run.returncode == 130, f"SIGTERM as stage '{before}' ends: exit {run.returncode}")
    r = subprocess.run([R2I2, "run", case, "-q", "--no-progress", "--restart", *COARSE], capture_output=True,
                       text=True, timeout=300)
    check(r.returncode == 0, f"restart after '{before}': exit {r.returncode} ({r.stderr[-300:]})")
    if r.returncode != 0:
        continue
    with open(os.path.join(case, "results", "run.log")) as f:
        log = f.read()
    check(f"restart: continuing at the start of stage '{after}'" in log, f"the restart continues at '{after}'")
    got = numbers(case)
    bad = sorted(k for k in set(want) | set(got) if want.get(k) != got.get(k))
    print(f"stopped after '{before}': {len(want)} summary entries compared, {len(bad)} differ")
    check(not bad, f"restart at '{after}': the summary differs from the run in one go: " +
          "; ".join(f"{k}: {want.get(k)} vs {got.get(k)}" for k in bad[:6]))
for t in others:
    shutil.rmtree(t, ignore_errors=True)
finish(tmp)
