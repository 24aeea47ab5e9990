#!/usr/bin/env python3
"""Reachability scan of cases/inverse-tri-diamond: the bend angle against the span a,
every other value of the case as written (load continuation, leads tied to +-a/2 as in
the case's inverse section), 2 runs at once, one thread each.

    cases/inverse-tri-diamond/scan.py BUILD_DIR OUT_DIR A_MM [A_MM ...]

Writes OUT_DIR/scan.csv and prints it: a (mm), included and deflection angle (deg),
membrane steps, membrane CPU s, run wall s."""
import concurrent.futures as cf
import json
import os
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def run(build, out, a):
    d = os.path.join(out, "a%g" % a)
    os.makedirs(d, exist_ok=True)
    shutil.copy(os.path.join(HERE, "case.yaml"), d)
    h = a / 2
    sets = {"geometry.heaters[0].span[0]": a,
            "geometry.heaters[0].electrodes[0].segment[0][0]": h,
            "geometry.heaters[0].electrodes[0].segment[1][0]": h - 0.4,
            "geometry.heaters[0].electrodes[2].segment[0][0]": -h,
            "geometry.heaters[0].electrodes[2].segment[1][0]": -h + 0.4}
    cmd = [os.path.join(build, "r2i2"), "-q", "--no-progress", "run", d]
    for k, v in sets.items():
        cmd += ["--set", "%s=%.10g mm" % (k, v)]
    env = dict(os.environ, OMP_NUM_THREADS="1", OMP_WAIT_POLICY="passive")
    t0 = time.time()
    with open(os.path.join(d, "log.txt"), "w") as log:
        rc = subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT, env=env)
    wall = time.time() - t0
    row = {"a_mm": a, "rc": rc, "wall_s": wall}
    try:
        s = json.load(open(os.path.join(d, "results", "summary.json")))
        m = s["membrane"]
        row["included"] = m["bend_angle"]["included"]["value"]
        row["deflection"] = m["bend_angle"]["deflection"]["value"]
        row["twist"] = m["twist_angle"]["value"]
        row["steps"] = m["steps"]
        row["converged"] = m["converged"]
        row["cpu_s"] = m["cpu_time"]["value"]
    except Exception as e:  # a failed run: keep its log
        row["error"] = str(e)
    return row


def main():
    build, out = sys.argv[1], sys.argv[2]
    avals = [float(x) for x in sys.argv[3:]]
    os.makedirs(out, exist_ok=True)
    rows = []
    with cf.ThreadPoolExecutor(2) as ex:
        for row in ex.map(lambda a: run(build, out, a), avals):
            print(json.dumps(row), flush=True)
            rows.append(row)
    with open(os.path.join(out, "scan.jsonl"), "w") as f:
        for r in rows:
            f.write(json.dumps(r) + "\n")


if __name__ == "__main__":
    main()
