"""The converged 28x28 bend angle on the explicit solver: `r2i2 run
cases/bend-diamond-28x28-converged --set solver.membrane.method=explicit` (1 / 0.35 mm, one
50 ms ramp, 2 threads; about 55 s; the case itself runs the quasi-static solver, which
test_membrane_converged_quasistatic checks against this answer) must land within the issue's 0.5 deg of the
finest mesh run, 0.5 / 0.25 mm with an 80 ms ramp: 97.4589 deg included, 96.8398 deg on the
arm axis (docs/membrane.md, "The cheapest converged mesh"; that run takes 10 min
of CPU, so its numbers are the reference here, not rerun). The case's own mesh error is
0.21 deg (0.27 deg on the arm axis), so a change that lowers its answer by more than about
0.23 deg (or raises it by more than about 0.7 deg) fails. Also: the relaxation converged, pressure work = strain + bending + kinetic +
dissipated within 1 %, and the twist of this symmetric design stays small (< 2 deg; 0.73
deg measured, 0.7-1.0 deg on every ramp and seal width run)."""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, check, copy_case, finish  # noqa: E402

FINEST_INCLUDED, FINEST_AXIS = 97.4589, 96.8398  # deg, 0.5 / 0.25 mm (docs/membrane.md)

tmp, case = copy_case("bend-diamond-28x28-converged")
env = dict(os.environ, OMP_WAIT_POLICY="passive")
r = subprocess.run([R2I2, "-q", "run", case, "--set", "solver.membrane.method=explicit"], capture_output=True,
                   text=True, env=env)
check(r.returncode == 0, "r2i2 run exits 0 " + r.stderr[-300:])
m = json.load(open(os.path.join(case, "results/summary.json")))["membrane"]
inc = m["bend_angle"]["included"]["value"]
axis = m["bend_angle"]["axis_included"]["value"]
print("included %.4f deg (finest %.4f), arm axis %.4f deg (finest %.4f), %d steps, balance %.3g"
      % (inc, FINEST_INCLUDED, axis, FINEST_AXIS, m["steps"], m["energy"]["balance_error"]["value"]))
check(m["converged"] is True, "the relaxation converged")
check(abs(inc - FINEST_INCLUDED) < 0.5, "included angle within 0.5 deg of the finest mesh")
check(abs(axis - FINEST_AXIS) < 0.5, "arm-axis angle within 0.5 deg of the finest mesh")
check(abs(m["energy"]["balance_error"]["value"]) < 0.01, "energy balance within 1 %")
twist = m["twist_angle"]["value"] if isinstance(m["twist_angle"], dict) else m["twist_angle"]
check(abs(twist) < 2.0, "small twist of the symmetric design (%.3f deg)" % twist)
finish(tmp)
