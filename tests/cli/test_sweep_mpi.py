#!/usr/bin/python3
"""Sweeps and studies across MPI ranks: `mpirun -np 2 r2i2 sweep` on heat-strip-30x4
(3 powers, cut to 2 s + 1 s) deals the points round-robin to the two ranks (both ranks
start points), rank 0 alone writes sweep.csv and prints, and the table equals the serial
run's in every column except the wall and CPU times (same inputs, same deterministic
solvers: bit-identical numbers as text). The cool-down study gives the same
cooldown.csv under two ranks as serially."""
import csv
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, check, copy_case, finish  # noqa: E402

MPIRUN = os.environ.get("R2I2_MPIRUN", "mpirun")
tmp, ser = copy_case("heat-strip-30x4", "r2i2-mpi-")
par = os.path.join(tmp, "par")
shutil.copytree(ser, par)
args = ["--set", "stages[0].duration=2 s", "--set", "stages[1].duration=1 s", "--set", "mesh.size_min=1 mm",
        "--param", "stages[0].heaters.strip=1 W,1.5 W,2 W"]


def table(case, name="sweep.csv"):
    rows = list(csv.reader(open(os.path.join(case, "sweep", name))))
    keep = [i for i, h in enumerate(rows[0]) if not any(w in h for w in ("wall_time", "cpu", "per_second",
                                                                          "per_cpu_second"))]
    return [[r[i] for i in keep] for r in rows], len(rows[0]) - len(keep)


p = subprocess.run([R2I2, "sweep", ser, *args], capture_output=True, text=True, timeout=120)
check(p.returncode == 0, "the serial sweep runs")
mpi = [MPIRUN, "--allow-run-as-root", "--oversubscribe", "-np", "2"]
q = subprocess.run(mpi + [R2I2, "sweep", par, *args], capture_output=True, text=True, timeout=120)
check(q.returncode == 0, f"the sweep under mpirun -np 2 exits 0 ({q.stderr.strip()[-300:]})")
check("on rank 0 of 2" in q.stderr and "on rank 1 of 2" in q.stderr, "both ranks run points")
check(q.stdout.count("3 point(s): 3 run") == 1, "one rank prints the summary")
a, dropped = table(ser)
b, _ = table(par)
check(len(a) == 4 and a == b, f"the tables are identical ({len(a[0])} columns compared, {dropped} timing columns left out)")

c = subprocess.run([R2I2, "study", "cooldown", ser, "--power", "1.5,2 W", "--set", "stages[0].duration=8 s",
                    "--set", "mesh.size_min=1 mm"], capture_output=True, text=True, timeout=120)
d = subprocess.run(mpi + [R2I2, "study", "cooldown", par, "--power", "1.5,2 W", "--set", "stages[0].duration=8 s",
                          "--set", "mesh.size_min=1 mm"], capture_output=True, text=True, timeout=120)
check(c.returncode == 0 and d.returncode == 0, f"the cool-down study runs serially and on 2 ranks ({d.stderr[-200:]})")
check(open(os.path.join(ser, "study-cooldown", "cooldown.csv")).read() == open(os.path.join(par, "study-cooldown", "cooldown.csv")).read(),
      "and gives the same cooldown.csv")
finish(tmp)
