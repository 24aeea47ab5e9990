"""The membrane through the scene: `r2i2 run` on a long pillow (100 x 20 mm, 3 mm
perimeter seal, 10 kPa). Checks what the scene adds to the solver tests: the run
converges, summary.json carries the energy balance (pressure work = strain + bending +
kinetic + dissipated, within 1 %), fields.h5 holds the mid-surface displacement equal to
the mean of the two sheets, the top and bottom sheets are mirror images (symmetric
problem, to 1 % of the thickness) and the centre thickness lies between flat (0) and the
unconstrained tube's 2 W / pi (W = 14 mm inside the band; the flat band constrains it)."""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

src = os.environ["R2I2_SOURCE_DIR"]
exe = os.environ["R2I2_BINARY"]
fails = []


def check(cond, what):
    if not cond:
        fails.append(what)
        print("FAIL:", what, file=sys.stderr)


with tempfile.TemporaryDirectory() as tmp:
    case = os.path.join(tmp, "pillow")
    shutil.copytree(os.path.join(src, "tests/membrane/data/pillow"), case)
    r = subprocess.run([exe, "-q", "run", case], capture_output=True, text=True)
    check(r.returncode == 0, "r2i2 run exits 0: " + r.stderr)
    d = json.load(open(os.path.join(case, "results/summary.json")))
    m = d["membrane"]
    check(m["converged"] is True, "membrane converged")
    check(abs(m["energy"]["balance_error"]["value"]) < 0.01, "energy balance %r" % m["energy"]["balance_error"])
    check(m["volume"]["value"] > 0, "positive volume")
    f = h5py.File(os.path.join(case, "results/fields.h5"), "r")
    x = f["mesh/coordinates"][:]
    last = f["steps/%d" % (len(f["steps"]) - 1)]
    top = last["node/displacement_top"][:]
    bot = last["node/displacement_bottom"][:]
    mid = last["node/displacement"][:]
    check(mid.shape == (x.shape[0], 3), "displacement is a 3-vector per node")
    check(np.max(np.abs(mid - 0.5 * (top + bot))) < 1e-12, "displacement is the mid-surface")
    i = int(np.argmin(np.hypot(x[:, 0], x[:, 1])))
    thick = top[i, 2] - bot[i, 2]
    tube = 2 * 14e-3 / math.pi
    print("centre thickness %.4g m (tube %.4g m), |z_mid| %.3g m, volume %.4g m^3, balance %.3g"
          % (thick, tube, abs(mid[i, 2]), m["volume"]["value"], m["energy"]["balance_error"]["value"]))
    check(abs(mid[i, 2]) < 0.01 * thick, "mirror symmetry of the two sheets")
    check(0.3 * tube < thick < 1.01 * tube, "centre thickness between flat and the free tube")
    check(len(open(os.path.join(case, "results/membrane_history.csv")).readlines()) > 10, "history written")
sys.exit(1 if fails else 0)
