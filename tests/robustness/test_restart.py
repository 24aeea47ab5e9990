#!/usr/bin/python3
"""Checkpoint and restart (docs/robustness.md): a run stopped by SIGTERM inside an
explicit membrane stage, continued with `r2i2 run CASE --restart`, gives the answer of
the run that was never stopped. The case is the scene pillow of tests/membrane (100 x 20
mm, 10 kPa, 2 mm mesh: about 2500 explicit steps, 3 s), with a checkpoint every 200
steps; the signal is sent once the first checkpoint exists, and the test checks that the
run was still inside the membrane stage when it arrived. Every number of summary.json
(apart from wall and CPU times) must be bit-identical: the restart resumes the same
central-difference step with the same state, and the solver's sums do not depend on the
thread count. The same is then checked for a restart at a stage boundary: a two-stage
case (inflate to 5 kPa, then to 10 kPa) whose step budget (solver.membrane.max_steps,
one of the keys a restart may raise) is spent by the first stage, so that it fails at the
start of the second.

A case with heating stages (cases/seal-strip-30x4, coarse mesh: electrothermal and
seal, then the membrane) stopped by SIGTERM after its second stage continues at the
start of the third: summary.json and the streamed electrothermal.csv and seal.csv are
byte-identical to the run never stopped.

Also checked: a damaged checkpoint and one of another case or mesh are refused with
exit 65 and a message naming the checkpoint."""
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import summary_leaves  # noqa: E402
R2I2 = os.environ["R2I2_BINARY"]
SRC = os.environ["R2I2_SOURCE_DIR"]
failures = 0
TIMING = ("wall_time", "cpu_time", "triangle_steps_per_second", "triangle_steps_per_cpu_second")


def check(cond, what):
    global failures
    if not cond:
        failures += 1
        print("FAIL:", what, file=sys.stderr)
    return cond


def compare(a, b, what):
    la, lb = summary_leaves(a), summary_leaves(b)
    skip = lambda k: k.split(".")[-1] in TIMING or k.startswith("restart.")
    ka = sorted(k for k in la if not skip(k))
    kb = sorted(k for k in lb if not skip(k))
    check(ka == kb, f"{what}: summary keys differ: {set(ka) ^ set(kb)}")
    bad = [k for k in ka if k in lb and la[k] != lb[k]]
    check(not bad, f"{what}: values differ: " + "; ".join(f"{k}: {la[k]} vs {lb[k]}" for k in bad[:5]))
    n = sum(1 for k in ka if isinstance(la[k], dict) and isinstance(la[k].get("value"), float))
    print(f"{what}: {len(ka)} summary entries ({n} numbers) compared, {len(bad)} differ")


def run(case, *extra):
    return subprocess.run([R2I2, "run", case, "--no-progress", "-q", *extra], capture_output=True, text=True)


def make_case(tmp, name, stages=None):
    case = os.path.join(tmp, name)
    shutil.copytree(os.path.join(SRC, "tests/membrane/data/pillow"), case)
    path = os.path.join(case, "case.yaml")
    text = open(path).read()
    text = text.replace("solver:\n", "solver:\n  checkpoint_steps: 100\n")
    text = text.replace("size_max: 2 mm\n  size_min: 2 mm", "size_max: 3 mm\n  size_min: 3 mm")
    if stages:
        text = text[:text.index("stages:")] + stages + text[text.index("outputs:"):]
    open(path, "w").write(text)
    return case


def main():
    tmp = tempfile.mkdtemp(prefix="r2i2-restart-")
    try:
        # --- inside the membrane stage, by a signal
        ref = make_case(tmp, "ref")
        r = run(ref)
        check(r.returncode == 0, f"reference run: exit {r.returncode}: {r.stderr}")
        want = json.load(open(os.path.join(ref, "results/summary.json")))
        case = make_case(tmp, "cut")
        p = subprocess.Popen([R2I2, "run", case, "--no-progress", "-q"], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
        ck = os.path.join(case, "results.partial", "checkpoint.r2i2")
        t0 = time.monotonic()
        while p.poll() is None and time.monotonic() - t0 < 60:
            if os.path.exists(ck) and os.path.getsize(ck) > 0:
                log = open(os.path.join(case, "results.partial", "run.log")).read()
                if "membrane:" in log and "elements" in log:  # the solver is built: inside the stage
                    break
            time.sleep(0.005)
        running = p.poll() is None
        if running:
            p.send_signal(signal.SIGTERM)
        out, err = p.communicate(timeout=120)
        check(running, "the run ended before the signal")
        check(p.returncode == 130, f"SIGTERM: exit {p.returncode}, want 130: {err}")
        failed = os.path.join(case, "results.failed")
        check(os.path.exists(os.path.join(failed, "checkpoint.r2i2")), "results.failed/ holds a checkpoint")
        log = open(os.path.join(failed, "run.log")).read()
        check("interrupted by a signal in stage 'inflate'" in log, "stopped inside the membrane stage")
        r = run(case, "--restart")
        check(r.returncode == 0, f"restart: exit {r.returncode}: {r.stderr}")
        got = json.load(open(os.path.join(case, "results/summary.json")))
        rlog = open(os.path.join(case, "results/run.log")).read()
        check("restart: continuing inside stage 'inflate'" in rlog, "the restart continued inside the stage")
        check(got.get("restart", {}).get("wall_time_before", {}).get("value", 0) > 0, "restart.wall_time_before")
        check(not os.path.exists(os.path.join(failed, "checkpoint.r2i2")), "the spent checkpoint is removed")
        check(not os.path.exists(os.path.join(case, "results", "checkpoint.r2i2")), "no checkpoint in results/")
        compare(want, got, "mid-stage restart")
        print("steps %d, volume %.9g m^3 (reference %.9g)" % (got["membrane"]["steps"],
              got["membrane"]["volume"]["value"], want["membrane"]["volume"]["value"]))

        # --- refusals: no checkpoint, another case, a damaged file
        r = run(case, "--restart")
        check(r.returncode == 66 and "no checkpoint" in r.stderr, f"no checkpoint: {r.returncode} {r.stderr}")
        shutil.copytree(os.path.join(ref, "results"), failed, dirs_exist_ok=True)
        # (a checkpoint of this case, then altered: a step budget refused when the stage starts leaves
        # the checkpoint of the stage's start; a wall budget of 1 ms no longer does, it
        # stops gmsh before there is a mesh to checkpoint)
        p = subprocess.run([R2I2, "run", case, "--no-progress", "-q", "--set", "limits.max_explicit_steps=10"],
                           capture_output=True, text=True)
        ckf = os.path.join(failed, "checkpoint.r2i2")
        check(p.returncode == 75 and os.path.exists(ckf), f"step budget stop: exit {p.returncode}: {p.stderr}")
        r = run(case, "--restart", "--set", "stages[0].pressure=9 kPa")
        check(r.returncode == 65 and "another case" in r.stderr, f"other case: {r.returncode} {r.stderr}")
        r = run(case, "--restart", "--set", "mesh.size_max=3.5 mm")
        check(r.returncode == 65 and "another" in r.stderr, f"other mesh: {r.returncode} {r.stderr}")
        data = bytearray(open(ckf, "rb").read())
        data[len(data) // 2] ^= 0xFF
        open(ckf, "wb").write(bytes(data))
        r = run(case, "--restart")
        check(r.returncode == 65 and "damaged" in r.stderr, f"damaged: {r.returncode} {r.stderr}")
        print("refusals:", r.stderr.strip())

        # --- at a stage boundary, stopped by the wall-time budget
        two = ("stages:\n  - name: half\n    pressure: 5 kPa\n    until: converged\n    duration: 1 s\n"
               "  - name: full\n    pressure: 10 kPa\n    until: converged\n    duration: 1 s\n")
        ref2 = make_case(tmp, "ref2", two)
        r = run(ref2)
        check(r.returncode == 0, f"two-stage reference: exit {r.returncode}: {r.stderr}")
        want2 = json.load(open(os.path.join(ref2, "results/summary.json")))
        n1 = want2["stages"]["half"]["membrane"]["steps"]
        case2 = make_case(tmp, "cut2", two)
        # a step budget spent by the first stage: the run fails at the start of the
        # second, with the checkpoint of that stage boundary; the restart raises it
        r = run(case2, "--set", "solver.membrane.max_steps=%d" % n1)
        check(r.returncode == 1 and "max_steps" in r.stderr, f"step budget: exit {r.returncode}: {r.stderr}")
        r = run(case2, "--restart")
        check(r.returncode == 0, f"two-stage restart: exit {r.returncode}: {r.stderr}")
        got2 = json.load(open(os.path.join(case2, "results/summary.json")))
        rlog = open(os.path.join(case2, "results/run.log")).read()
        check("restart: continuing at the start of stage 'full'" in rlog, "restart at the stage boundary")
        compare(want2, got2, "stage-boundary restart")

        # --- a case with heating stages (electrothermal, seal, then membrane), stopped
        # by SIGTERM once its second stage has ended: it continues at the start of the
        # third with the state of every physics, and the streamed CSV files carry on
        seal = os.path.join(tmp, "seal")
        shutil.copytree(os.path.join(SRC, "cases", "seal-strip-30x4"), seal, ignore=shutil.ignore_patterns("results*"))
        coarse = ["--set", "mesh.size_min=0.5 mm", "--set", "mesh.size_max=4 mm"]
        r = run(seal, *coarse)
        check(r.returncode == 0, f"seal-strip reference: exit {r.returncode}: {r.stderr}")
        want3 = json.load(open(os.path.join(seal, "results/summary.json")))
        ref_csv = {n: open(os.path.join(seal, "results", n), "rb").read() for n in ("electrothermal.csv", "seal.csv")}
        p = subprocess.Popen([R2I2, "run", seal, "--no-progress", *coarse], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
        for line in p.stderr:  # one line per stage when stderr is not a terminal
            if "stage 'cool'" in line and "simulated" in line:
                p.send_signal(signal.SIGTERM)
                break
        p.communicate(timeout=120)
        check(p.returncode == 130, f"seal-strip SIGTERM after stage 'cool': exit {p.returncode}")
        r = run(seal, "--restart", *coarse)
        check(r.returncode == 0, f"seal-strip restart: exit {r.returncode}: {r.stderr}")
        rlog = open(os.path.join(seal, "results/run.log")).read()
        # 'inflate' needs no physics here (no shape output), so the stop may land at 'release'
        check("restart: continuing at the start of stage 'inflate'" in rlog or
              "restart: continuing at the start of stage 'release'" in rlog, "seal-strip restarted after 'cool'")
        compare(want3, json.load(open(os.path.join(seal, "results/summary.json"))), "seal-strip restart")
        for n, data in ref_csv.items():
            check(open(os.path.join(seal, "results", n), "rb").read() == data, f"{n} differs after the restart")

        # --- inside the membrane stage of a case whose earlier stages built the
        # electrothermal and seal physics (cases/bend-diamond-28x28, coarse mesh)
        bend = os.path.join(tmp, "bend")
        shutil.copytree(os.path.join(SRC, "cases", "bend-diamond-28x28"), bend, ignore=shutil.ignore_patterns("results*"))
        # the restart continues through the release and into the reinflation (cut to 0.5 ms:
        # the restart, not the released shape, is under test)
        coarse = ["--set", "mesh.size_min=1.5 mm", "--set", "mesh.size_max=6 mm", "--set", "solver.checkpoint_steps=200",
                  "--set", "stages[4].duration=0.5 ms", "--set", "solver.membrane.method=explicit"]
        r = run(bend, *coarse)
        check(r.returncode == 0, f"bend reference: exit {r.returncode}: {r.stderr}")
        want4 = json.load(open(os.path.join(bend, "results/summary.json")))
        hist = open(os.path.join(bend, "results/membrane_history.csv"), "rb").read()
        p = subprocess.Popen([R2I2, "run", bend, "--no-progress", *coarse], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
        for line in p.stderr:
            if "stage 'cool'" in line and "simulated" in line:
                break
        log = os.path.join(bend, "results.partial", "run.log")
        t0 = time.monotonic()
        while p.poll() is None and time.monotonic() - t0 < 60 and "membrane: at most" not in open(log).read():
            time.sleep(0.005)
        time.sleep(0.25)  # a few hundred steps into the relaxation (it takes about 1 s)
        running = p.poll() is None
        if running:
            p.send_signal(signal.SIGTERM)
        p.communicate(timeout=120)
        check(running and p.returncode == 130, f"bend SIGTERM inside 'inflate': exit {p.returncode}")
        r = run(bend, "--restart", *coarse)
        check(r.returncode == 0, f"bend restart: exit {r.returncode}: {r.stderr}")
        rlog = open(os.path.join(bend, "results/run.log")).read()
        check("restart: continuing inside stage 'inflate'" in rlog, "bend restarted inside 'inflate'")
        compare(want4, json.load(open(os.path.join(bend, "results/summary.json"))), "bend mid-membrane restart")
        check(open(os.path.join(bend, "results/membrane_history.csv"), "rb").read() == hist,
              "membrane_history.csv differs after the restart")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
