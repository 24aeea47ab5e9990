"""The wrinkle-dominated 3 x 3 grid (cases/grid-3x3) on the quasi-static solver through
`r2i2 run`, on test_membrane_grid_stability's coarse mesh (10 / 3.5 mm; about 11 s): each
of the three seal patterns is taken from flat to 15 kPa by the load path, every stage ends
converged at the stage pressure and certified a stable minimum (lowest Hessian eigenvalue
> 0), volumes finite and positive, no NaN (a NaN is an error exit). The x-sealed grid
buckles on the way (its symmetric path meets unstable equilibria and leaves along the
critical mode: at least one bifurcation, run.log naming the pressure; 4 measured, the
first at 5.94 kPa). The energy balance (pressure work = stored energy + the energy the
snaps release) within 5 %: the work is the load levels' integral of p dV (cubic Hermite
over ratios up to 8 in pressure), measured 0.7-3.1 % on these paths; a missing energy
term is tens of percent."""
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, check, copy_case, finish  # noqa: E402

import json  # noqa: E402

tmp, case = copy_case("grid-3x3")
r = subprocess.run([R2I2, "-q", "run", case, "--no-progress", "--set", "mesh.size_max=10 mm",
                    "--set", "mesh.size_min=3.5 mm", "--set", "mesh.grading=3 mm",
                    "--set", "solver.membrane.method=quasistatic"], capture_output=True, text=True)
check(r.returncode == 0, "r2i2 run exits 0 (no NaN) " + r.stderr[-400:])
d = json.load(open(os.path.join(case, "results/summary.json")))
for name in ["seal-x", "seal-y", "seal-diagonal"]:
    m = d["stages"][name]["membrane"]
    bal = m["energy_balance_error"]["value"]
    vol = m["volume"]["value"]
    lam = m["lowest_eigenvalue"]["value"]
    print("%s: %s, converged %s, stable %s (lowest eigenvalue %.4g N/m), %d load steps, %d bifurcations, volume %.4g "
          "m^3, balance %.2e, included %.2f deg"
          % (name, m["method"], m["converged"], m["stable"], lam, m["load_steps"], m["bifurcations"], vol, bal,
             m["bend_angle"]["included"]["value"]))
    check(m["method"] == "quasistatic", name + " ran the quasi-static solver")
    check(m["converged"] is True, name + " converged at the stage pressure")
    check(m["stable"] is True and lam > 0, name + " a stable minimum")
    check(vol > 0 and math.isfinite(vol), name + " finite volume")
    check(abs(bal) < 0.05, name + " energy balance within 5 %")
check(d["stages"]["seal-x"]["membrane"]["bifurcations"] >= 1, "the x-sealed grid buckles on the load path")
log = open(os.path.join(case, "results/run.log")).read()
check("the equilibrium on the path is unstable" in log, "run.log says where the path buckled")
finish(tmp)
