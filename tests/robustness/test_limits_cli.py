#!/usr/bin/python3
"""limits.max_triangles from the command line: a case whose mesh estimate exceeds the
limit is refused up front (exit 65, before meshing and before any results folder is
made) with the estimate and how to raise the limit; with the limit raised it is
accepted."""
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


def r2i2(*args):
    t0 = time.monotonic()
    p = subprocess.run([R2I2, *args, "--no-progress"], capture_output=True, text=True, timeout=120)
    return p.returncode, p.stdout + p.stderr, time.monotonic() - t0


tmp = tempfile.mkdtemp(prefix="r2i2-limits-")
try:
    case = os.path.join(tmp, "bend")
    shutil.copytree(os.path.join(SRC, "cases", "bend-diamond-28x28"), case,
                    ignore=shutil.ignore_patterns("results*"))
    fine = ["--set", "mesh.size_min=0.001 mm", "--set", "mesh.size_max=0.5 mm"]
    for cmd in ("check", "mesh", "run"):
        rc, out, dt = r2i2(cmd, case, *fine)
        print(f"{cmd}: exit {rc} in {dt:.2f} s: {out.strip()}")
        check(rc == 65, f"{cmd}: exit {rc}, want 65")
        m = re.search(r"about ([0-9.e+]+) triangles", out)
        check(m is not None and float(m.group(1)) > 2e6, f"{cmd}: no estimate above 2e6 in {out!r}")
        check("more than limits.max_triangles = 2e+06" in out, f"{cmd}: the limit is not named")
        check("--set limits.max_triangles=" in out, f"{cmd}: no hint how to raise the limit")
        check(dt < 10, f"{cmd}: took {dt:.1f} s; the refusal must come before meshing")
        check(not any(n.startswith(("results", "mesh")) for n in os.listdir(case)),
              f"{cmd}: a results folder was made for a refused case")
    rc, out, _ = r2i2("check", case, *fine, "--set", "limits.max_triangles=2e7")
    check(rc == 0, f"check with the limit raised: exit {rc}: {out[-400:]}")
    check(re.search(r"limits:\n  max_triangles: 2e\+07\n", out) is not None, "resolved.yaml does not echo the raised limit")
    # the limit also binds a small mesh: the default case on a 3 / 0.75 mm mesh (~3400
    # triangles) under 1000
    small = ["--set", "mesh.size_max=3 mm", "--set", "mesh.size_min=0.75 mm"]
    rc, out, _ = r2i2("mesh", case, *small, "--set", "limits.max_triangles=1000")
    check(rc == 65 and "more than limits.max_triangles = 1e+03" in out, f"limit 1000: exit {rc}: {out!r}")
    rc, out, _ = r2i2("mesh", case, *small, "--set", "limits.max_triangles=5000")
    check(rc == 0, f"limit 5000 on the 3 / 0.75 mm mesh: exit {rc}: {out[-400:]}")
finally:
    shutil.rmtree(tmp, ignore_errors=True)
print("test_limits_cli:", "all checks passed" if not failures else f"{failures} check(s) failed")
sys.exit(1 if failures else 0)
