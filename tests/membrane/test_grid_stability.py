"""Stability of the wrinkle-dominated 3 x 3 grid (cases/grid-3x3) through `r2i2 run`, on a
coarse mesh (10 / 3.5 mm) so that the three configurations run in well under a minute:
every stage either converges or stops cleanly (exit 0 with a status; a NaN is an error
exit naming the step, so exit 0 means no NaN), every stage's energy balance (pressure work
= strain + bending + contact + kinetic + dissipated) holds within 1 %, the volumes and
curvatures in summary.json are finite, and fields.h5 holds a finite `gaussian_curvature`
node field and a `chamber` cell field with one chamber (the strips close no cell off) and
-1 exactly on the sealed triangles.

Arguments: the stages to run (default all three). A sanitizer build (about ten times
slower) runs only seal-x; the case file's stage list is cut to those stages."""
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, check, copy_case, finish  # noqa: E402

import h5py  # noqa: E402
import json  # noqa: E402
import numpy as np  # noqa: E402

STAGES = sys.argv[1:] or ["seal-x", "seal-y", "seal-diagonal"]
tmp, case = copy_case("grid-3x3")
yml = os.path.join(case, "case.yaml")
text = open(yml).read()
head, rest = text.split("\nstages:\n", 1)
body, tail = rest.split("\noutputs:", 1)
blocks = ["  - name:" + b for b in body.split("  - name:")[1:]]
keep = [b for b in blocks if b.split()[2] in STAGES]
check(len(keep) == len(STAGES), "stages %s found in the case" % STAGES)
open(yml, "w").write(head + "\nstages:\n" + "".join(keep).rstrip("\n") + "\noutputs:" + tail)
r = subprocess.run([R2I2, "-q", "run", case, "--no-progress", "--set", "mesh.size_max=10 mm",
                    "--set", "mesh.size_min=3.5 mm", "--set", "mesh.grading=3 mm"],
                   capture_output=True, text=True)
check(r.returncode == 0, "r2i2 run exits 0 (no NaN) " + r.stderr[-400:])
d = json.load(open(os.path.join(case, "results/summary.json")))
for name in STAGES:
    m = d["stages"][name]["membrane"]
    bal = m["energy_balance_error"]["value"]
    vol = m["volume"]["value"]
    k = m["gaussian_curvature"]["mean_abs"]["value"]
    print("%s: converged %s, %d steps, volume %.4g m^3, mean |K| %.4g 1/m^2, balance %.2e, included %.2f deg"
          % (name, m["converged"], m["steps"], vol, k, bal, m["bend_angle"]["included"]["value"]))
    check(m["converged"] is True, name + " converged")
    check(abs(bal) < 0.01, name + " energy balance within 1 %")
    check(vol > 0 and math.isfinite(vol) and math.isfinite(k), name + " finite volume and curvature")
check(d["membrane"]["chambers"]["count"] == 1, "one chamber")
f = h5py.File(os.path.join(case, "results/fields.h5"), "r")
last = f["steps/%d" % (len(f["steps"]) - 1)]
kn = last["node/gaussian_curvature"][:]
ch = np.asarray(last["cell/chamber"][:]).ravel()
sealed = np.asarray(last["cell/membrane_sealed"][:]).ravel()
check(np.all(np.isfinite(kn)), "finite gaussian_curvature field")
check(np.array_equal(ch < 0, sealed > 0.5) and set(np.unique(ch[ch >= 0])) == {0}, "chamber field")
finish(tmp)
