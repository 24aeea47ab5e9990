#!/usr/bin/python3
"""SIGINT and SIGTERM mid-run stop cleanly: exit status 130, the previous results/
byte for byte as they were, this run's partial results in results.failed/ with an
INCOMPLETE note that says it was interrupted, and nothing left in results.partial/.

The case is the default one with its schedule replaced by a stage that needs no
physics. The run is made long by a fine mesh (size_min 0.05 mm: gmsh meshes for a few seconds);
the signal is sent once the run has started writing (results.partial/run.log exists) and
the test checks that the run was still going when it arrived, so it cannot pass by the
run finishing first. The signal arrives during meshing, which runs in a child process
the run kills, so the run must stop within 1 s of it."""
import json
import os
import shutil
import signal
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
    return cond


def run_and_signal(case, sig, delay):
    cmd = [R2I2, "run", case, "--no-progress", "-q", "--set", "mesh.size_min=0.05 mm"]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    log = os.path.join(case, "results.partial", "run.log")
    t0 = time.monotonic()
    while not os.path.exists(log) and p.poll() is None and time.monotonic() - t0 < 30:
        time.sleep(0.01)
    time.sleep(delay)  # into the meshing
    running = p.poll() is None
    t_sig = time.monotonic()
    if running:
        p.send_signal(sig)
    out, err = p.communicate(timeout=120)
    return running, p.returncode, err, time.monotonic() - t_sig


def main():
    tmp = tempfile.mkdtemp(prefix="r2i2-interrupt-")
    try:
        case = os.path.join(tmp, "bend")
        shutil.copytree(os.path.join(SRC, "cases", "bend-diamond-28x28"), case,
                        ignore=shutil.ignore_patterns("results*"))
        # keep the geometry and mesh, replace the schedule by one stage that needs no
        # physics, so the run costs its meshing only (the physics have their own tests)
        path = os.path.join(case, "case.yaml")
        text = open(path).read()
        text = text[:text.index("\nstages:")] + "\nstages:\n  - name: rest\n    duration: 1 s\n"
        open(path, "w").write(text)
        first = subprocess.run([R2I2, "run", case, "--no-progress", "-q"], capture_output=True, text=True)
        check(first.returncode == 0, f"first run exit {first.returncode}: {first.stderr}")
        summary = os.path.join(case, "results", "summary.json")
        before = open(summary, "rb").read()
        before_files = sorted(os.listdir(os.path.join(case, "results")))

        for sig in (signal.SIGINT, signal.SIGTERM):
            name = signal.Signals(sig).name
            shutil.rmtree(os.path.join(case, "results.failed"), ignore_errors=True)
            running, rc, err, latency = run_and_signal(case, sig, 0.5)
            if not check(running, f"{name}: the run finished before the signal; make the mesh finer"):
                continue
            print(f"{name}: exit {rc}, stopped {latency:.2f} s after the signal; stderr: {err.strip()}")
            check(rc == 130, f"{name}: exit status {rc}, want 130")
            # meshing runs in a child process that is killed: the stop is prompt (the
            # fine mesh alone takes several seconds)
            check(latency < 1.0, f"{name}: stopped {latency:.2f} s after the signal, want < 1 s")
            check("during meshing" in err, f"{name}: stderr does not say it stopped during meshing: {err!r}")
            check("interrupted" in err, f"{name}: stderr does not say interrupted: {err!r}")
            check(open(summary, "rb").read() == before, f"{name}: results/summary.json changed")
            check(sorted(os.listdir(os.path.join(case, "results"))) == before_files,
                  f"{name}: the files in results/ changed")
            failed = os.path.join(case, "results.failed")
            inc = os.path.join(failed, "INCOMPLETE")
            if check(os.path.exists(inc), f"{name}: no results.failed/INCOMPLETE"):
                note = open(inc).read()
                print(f"{name}: INCOMPLETE says: {note.strip()}")
                check("interrupted" in note, f"{name}: INCOMPLETE does not say interrupted: {note!r}")
            fs = os.path.join(failed, "summary.json")
            if check(os.path.exists(fs), f"{name}: no results.failed/summary.json"):
                s = json.load(open(fs))
                check(s.get("complete") is False, f"{name}: results.failed/summary.json complete = {s.get('complete')}")
                check("interrupted" in str(s.get("failure", "")), f"{name}: failure = {s.get('failure')!r}")
            check(os.path.exists(os.path.join(failed, "run.log")), f"{name}: no results.failed/run.log")
            check(not os.path.exists(os.path.join(case, "results.partial")), f"{name}: results.partial/ left behind")

        # a second signal quits at once (killed by the signal, not 130), yet what the run
        # wrote goes to results.failed/ with its note, not to a results.partial/ left behind
        shutil.rmtree(os.path.join(case, "results.failed"), ignore_errors=True)
        cmd = [R2I2, "run", case, "--no-progress", "-q", "--set", "mesh.size_min=0.05 mm"]
        p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        log = os.path.join(case, "results.partial", "run.log")
        t0 = time.monotonic()
        while not os.path.exists(log) and p.poll() is None and time.monotonic() - t0 < 30:
            time.sleep(0.01)
        time.sleep(0.3)
        if check(p.poll() is None, "double signal: the run finished before the signals"):
            # two different signals back to back (one handler): both arrive before the run
            # can stop on the first, and they cannot merge into one pending signal
            p.send_signal(signal.SIGINT)
            p.send_signal(signal.SIGTERM)
        p.communicate(timeout=60)
        check(p.returncode in (-signal.SIGINT, -signal.SIGTERM), f"double signal: ended by a signal ({p.returncode})")
        check(not os.path.exists(os.path.join(case, "results.partial")), "double SIGINT: results.partial/ left behind")
        inc = os.path.join(case, "results.failed", "INCOMPLETE")
        check(os.path.exists(inc) and "second signal" in open(inc).read(),
              "double SIGINT: results.failed/INCOMPLETE says a second signal quit")
        check(os.path.exists(os.path.join(case, "results.failed", "run.log")), "double SIGINT: its run.log kept")
        check(open(summary, "rb").read() == before, "double SIGINT: results/summary.json changed")
        # the next successful run leaves no stale results.failed/ beside its results
        again = subprocess.run([R2I2, "run", case, "--no-progress", "-q"], capture_output=True, text=True)
        check(again.returncode == 0, f"run after the interruptions: exit {again.returncode}")
        check(not os.path.exists(os.path.join(case, "results.failed")), "a success removes the stale results.failed/")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("test_interrupt:", "all checks passed" if not failures else f"{failures} check(s) failed")
    return 1 if failures else 0


sys.exit(main())
