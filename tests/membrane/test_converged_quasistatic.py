"""The quasi-static solver on the converged 28x28 mesh: `r2i2 run
cases/bend-diamond-28x28-converged --set solver.membrane.coarse_levels=0` (the direct load
path on 1 / 0.35 mm, 58 533 unknowns; about 80 s on one core) must land on the explicit slow-loading answer
of the same mesh within the issue's 0.3 deg: 97.2450 deg included, 96.5662 deg on the arm
axis (test_membrane_converged_bend measures them on every run; docs/membrane.md, "The
bending actuator on the quasi-static path": 97.2466 / 96.5678 deg measured, 0.0016 deg
apart), converged at the stage pressure, a stable minimum (lowest Hessian eigenvalue > 0)
and with the symmetric design's small twist (< 2 deg; 0.73 deg). A wrong Hessian term, a
path that takes another branch or a certificate that says yes to a saddle fails it.

Then the case as it stands (nested iteration, `coarse_levels: 1`: the load path on a mesh
twice as coarse, Newton at 15 kPa on the case mesh; about 30 s): the same equilibrium
within 0.05 deg of the direct path's angles (one minimum found from two starting shapes:
97.2466 deg both, measured), converged, stable, one load step on the case mesh, its
summary naming the coarse level it used and its energy balance null (the nested work is
an estimate, not a check). A transfer that carries the wrong shape or a nesting that
lands on the twisted coarse-mesh branch fails it."""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, check, copy_case, finish  # noqa: E402

EXPLICIT_INCLUDED, EXPLICIT_AXIS = 97.2450, 96.5662  # deg, the same mesh's explicit slow-loading answer

tmp, case = copy_case("bend-diamond-28x28-converged")


def run(what, *sets):
    """The case run with --set sets: its membrane summary, the inflate stage's, the two angles."""
    r = subprocess.run([R2I2, "-q", "run", case] + [a for kv in sets for a in ("--set", kv)],
                       capture_output=True, text=True)
    check(r.returncode == 0, "r2i2 run (%s) exits 0 %s" % (what, r.stderr[-300:]))
    d = json.load(open(os.path.join(case, "results/summary.json")))
    m = d["membrane"]
    return m, d["stages"]["inflate"]["membrane"], m["bend_angle"]["included"]["value"], \
        m["bend_angle"]["axis_included"]["value"]


m, s, inc, axis = run("the direct path", "solver.membrane.coarse_levels=0")
print("quasi-static: included %.4f deg (explicit %.4f), arm axis %.4f deg (explicit %.4f); %d load steps, %d "
      "iterations, %d factorisations; lowest eigenvalue %.4g N/m"
      % (inc, EXPLICIT_INCLUDED, axis, EXPLICIT_AXIS, s["load_steps"], s["newton_iterations"],
         s["hessian"]["factorizations"], s["lowest_eigenvalue"]["value"]))
check(s["method"] == "quasistatic", "the stage ran the quasi-static solver")
check(m["converged"] is True, "converged at the stage pressure")
check(s["stable"] is True and s["lowest_eigenvalue"]["value"] > 0, "a stable minimum")
check(abs(inc - EXPLICIT_INCLUDED) < 0.3, "included angle within 0.3 deg of the explicit answer")
check(abs(axis - EXPLICIT_AXIS) < 0.3, "arm-axis angle within 0.3 deg of the explicit answer")
twist = m["twist_angle"]["value"] if isinstance(m["twist_angle"], dict) else m["twist_angle"]
check(abs(twist) < 2.0, "small twist of the symmetric design (%.3f deg)" % twist)

mn, sn, inc_n, axis_n = run("the case: coarse_levels 1")
print("nested (1 coarse level): included %.4f deg, arm axis %.4f deg; %d Newton iterations and %d factorisations on "
      "the case mesh, %d and %d on the coarse levels (%.1f s there)"
      % (inc_n, axis_n, sn["newton_iterations"], sn["hessian"]["factorizations"], sn["coarse"]["newton_iterations"],
         sn["coarse"]["factorizations"], sn["coarse"]["wall_time"]["value"]))
check(sn["coarse"]["levels"] == 1, "the nested run used its coarse level")
check(sn["energy_balance_error"]["value"] is None and "nested" in sn["energy_balance_note"],
      "the nested run's energy balance is not claimed")
check(sn["load_steps"] == 1, "the case mesh saw one load step (Newton at the stage pressure)")
check(mn["converged"] is True and sn["stable"] is True and sn["lowest_eigenvalue"]["value"] > 0,
      "nested: converged to a stable minimum")
check(abs(inc_n - inc) < 0.05 and abs(axis_n - axis) < 0.05, "nested: the direct path's equilibrium (within 0.05 deg)")
finish(tmp)
