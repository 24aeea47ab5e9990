#!/usr/bin/python3
"""The run budgets of explicit stages (docs/robustness.md, "Budgets"), on the scene
pillow of tests/membrane (1980 membrane elements, 10 kPa):

- limits.max_explicit_steps: refused before the first step (exit 75) when the stages may
  take more steps than it allows; the estimate is ceil(duration / step), checked against
  the step the reference run reports (membrane.step).
- limits.max_wall_time, up front: the estimate steps x elements x
  limits.triangle_step_cost is named in the refusal and checked against that product.
- limits.max_wall_time, during the run: with a cost that makes the estimate pass, the
  run stops once it has used more wall time than allowed (exit 75) at the first check
  past the limit,
  keeps results.failed/ with a checkpoint, and `--restart` with the limit raised finishes
  it."""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

R2I2 = os.environ["R2I2_BINARY"]
SRC = os.environ["R2I2_SOURCE_DIR"]
failures = 0


def check(cond, what):
    global failures
    if not cond:
        failures += 1
        print("FAIL:", what, file=sys.stderr)


def run(case, *sets):
    args = [R2I2, "run", case, "--no-progress", "-q"]
    for s in sets:
        args += ["--set", s]
    t0 = time.monotonic()
    p = subprocess.run(args, capture_output=True, text=True, timeout=120)
    return p.returncode, p.stderr, time.monotonic() - t0


tmp = tempfile.mkdtemp(prefix="r2i2-budgets-")
try:
    case = os.path.join(tmp, "pillow")
    shutil.copytree(os.path.join(SRC, "tests/membrane/data/pillow"), case)
    path = os.path.join(case, "case.yaml")
    text = open(path).read().replace("size_max: 2 mm\n  size_min: 2 mm", "size_max: 3 mm\n  size_min: 3 mm")
    # ten load increments: the relaxation takes several times longer than the start-up
    # and meshing, so a wall limit at a quarter of the reference run always falls in it
    text = text.replace("    ramp_time: 1 ms\n", "    ramp_time: 1 ms\n    increments: 10\n")
    assert "increments: 10" in text
    open(path, "w").write(text)
    rc, err, wall = run(case)
    check(rc == 0, f"reference: exit {rc}: {err}")
    d = json.load(open(os.path.join(case, "results/summary.json")))
    dt, ne = d["membrane"]["step"]["value"], d["membrane"]["elements"]
    print(f"reference: step {dt:.6g} s, {ne} elements, {d['membrane']['steps']} steps, {wall:.2f} s")
    # step budget
    want = -(-1.0 // dt)  # ceil(1 s / dt)
    rc, err, _ = run(case, "limits.max_explicit_steps=1000")
    m = re.search(r"may take ([0-9.e+]+) explicit steps", err)
    check(rc == 75 and m is not None, f"max_explicit_steps: exit {rc}: {err}")
    if m:
        check(abs(float(m.group(1)) - want) <= 1e-4 * want, f"estimate {m.group(1)} steps, want {want:.0f}")
    check("--set limits.max_explicit_steps=" in err, "no hint how to raise the step limit")
    print("step budget:", err.strip().splitlines()[-1])
    # wall-time estimate
    rc, err, _ = run(case, "limits.max_wall_time=10 s", "limits.triangle_step_cost=1e-6 s")
    m = re.search(r"estimated at ([0-9.e+]+) s of wall time", err)
    check(rc == 75 and m is not None, f"max_wall_time estimate: exit {rc}: {err}")
    if m:
        est = want * ne * 1e-6
        check(abs(float(m.group(1)) - est) <= 2e-3 * est, f"estimate {m.group(1)} s, want {est:.4g} s")
    check("--set limits.max_wall_time=" in err, "no hint how to raise the wall-time limit")
    print("wall budget:", err.strip().splitlines()[-1])
    # within both: accepted
    rc, err, _ = run(case, "stages[0].duration=3 ms", "limits.max_wall_time=600 s",
                     f"limits.max_explicit_steps={int(3e-3 / dt) + 1}")
    check(rc == 0, f"within the budgets: exit {rc}: {err}")
    # exceeded during the run
    # a limit well inside the reference run's own wall time, so the run is always cut
    # short however fast the machine (the reference took `wall`, meshing included)
    lim = round(min(0.5, 0.25 * wall), 3)
    rc, err, took = run(case, f"limits.max_wall_time={lim} s", "limits.triangle_step_cost=1e-12 s")
    check(rc == 75 and "more than limits.max_wall_time" in err, f"stop in the run: exit {rc}: {err}")
    # stopped at the first check past the limit: at the stage start if meshing already
    # used it up (slow builds), otherwise within 16 explicit steps (well under 0.5 s)
    m = re.search(r"used ([0-9.e+-]+) s of wall time (before|in) stage", err)
    check(m is not None and (m.group(2) == "before" or float(m.group(1)) < lim + 0.5),
          f"the stop came late: {err!r}")
    check(os.path.exists(os.path.join(case, "results.failed", "checkpoint.r2i2")), "checkpoint kept")
    print(f"stopped after {took:.2f} s: {err.strip().splitlines()[-1]}")
    r = subprocess.run([R2I2, "run", case, "--no-progress", "-q", "--restart", "--set", "limits.max_wall_time=600 s",
                        "--set", "limits.triangle_step_cost=1e-12 s"], capture_output=True, text=True, timeout=120)
    check(r.returncode == 0, f"restart with the limit raised: exit {r.returncode}: {r.stderr}")
    e = json.load(open(os.path.join(case, "results/summary.json")))
    check(e["membrane"]["steps"] == d["membrane"]["steps"] and e["membrane"]["volume"] == d["membrane"]["volume"],
          "the restarted run has the reference's steps and volume")
    r = subprocess.run([R2I2, "run", case, "--no-progress", "-q", "--restart"], capture_output=True, text=True)
    check(r.returncode == 66 and "no checkpoint" in r.stderr, "a finished restart leaves no checkpoint behind")
finally:
    shutil.rmtree(tmp, ignore_errors=True)
print("test_budgets:", "all checks passed" if not failures else f"{failures} check(s) failed")
sys.exit(1 if failures else 0)
