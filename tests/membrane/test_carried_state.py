"""The state carried across a change of seal pattern (docs/membrane.md, "Time in a
quasi-static stage"): the default chain on a coarse mesh (1.5 / 4 mm), where the diamond
seal is released while inflated and the `reinflate` stage goes on from the bent shape.

Explicit: the stage starts `carried`, the released actuator inflates nearly straight
(included angle above 170°; from flat it is 179.65°), and the run's work balance holds
across the rebuild (within 1 %: what the released laminate lets go counts as dissipated;
measured 3e-4 on the case mesh). Quasi-static: the stage is a transition the explicit
solver carries (run.log says why), starting `carried`; its end state is certified a stable
minimum. Handed to Newton near rest (solver.membrane.handoff_tol) it ends on the same
state, with the same work balance."""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import check, copy_case, finish, run_r2i2  # noqa: E402

tmp, case = copy_case("bend-diamond-28x28", "r2i2-carried-")
COARSE = ["--set", "mesh.size_min=1.5 mm", "--set", "mesh.size_max=4 mm"]


def run(*extra):
    code, out = run_r2i2("run", case, "-q", "--no-progress", *COARSE, *extra, timeout=300)
    check(code == 0, "r2i2 run %s exits 0 %s" % (" ".join(extra), "" if code == 0 else out[-300:]))
    with open(os.path.join(case, "results", "summary.json")) as f:
        s = json.load(f)
    with open(os.path.join(case, "results", "run.log")) as f:
        return s, f.read()


def val(d):
    return d["value"] if isinstance(d, dict) else d


s, log = run("--set", "solver.membrane.method=explicit")
re = s["stages"]["reinflate"]["membrane"]
angle = val(re["bend_angle"]["included"])
print(f"explicit: reinflate {angle:.2f} deg, {1e6 * val(re['volume']):.2f} cm^3, start {re['start']}, "
      f"balance {val(s['membrane']['energy']['balance_error']):+.2e}")
check(re["start"] == "carried" and val(re["rebuilds"]) == 1, "explicit: the reinflation starts from the carried state")
check("the sheets go on from their present shape" in log, "explicit: run.log says the sheets go on")
check(angle > 170.0, "explicit: the released actuator inflates nearly straight (above 170 deg)")
check(abs(val(s["membrane"]["energy"]["balance_error"])) < 0.01, "explicit: work balance within 1 % across the rebuild")

# quasi-static, the transition explicit to its own tolerances (handoff_tol 0), then
# handed to Newton near rest (handoff_tol 1e-4): one state, the work balance the same
QS = ["--set", "solver.membrane.method=quasistatic", "--set", "solver.membrane.coarse_levels=0"]
s, log = run(*QS, "--set", "solver.membrane.handoff_tol=0")
re = s["stages"]["reinflate"]["membrane"]
a0, v0, b0 = val(re["bend_angle"]["included"]), val(re["volume"]), val(re["energy_balance_error"])
print(f"quasi-static, explicit transition: reinflate {a0:.3f} deg, {1e6 * v0:.3f} cm^3, start {re['start']}, "
      f"stable {re.get('stable')}, stage balance {b0:+.3e}")
check(re["start"] == "carried", "quasi-static: the reinflation starts from the carried state")
check("solved by the explicit solver although solver.membrane.method is quasistatic: the seal pattern changed "
      "while inflated" in log, "quasi-static: the transition runs on the explicit solver, and run.log says why")
check(re["method"] == "explicit", "quasi-static, handoff_tol 0: summary.json names the explicit method")
check(re.get("stable") is True, "quasi-static: the transition's end state is certified a stable minimum")

s, log = run(*QS, "--set", "solver.membrane.handoff_tol=1e-4")
re = s["stages"]["reinflate"]["membrane"]
a1, v1, b1 = val(re["bend_angle"]["included"]), val(re["volume"]), val(re["energy_balance_error"])
print(f"quasi-static, handed to Newton: reinflate {a1:.3f} deg, {1e6 * v1:.3f} cm^3, method {re['method']}, "
      f"after {val(re['transition']['steps'])} explicit steps, residual {val(re['residual']):.1e}, "
      f"stage balance {b1:+.3e}")
check(re["method"] == "explicit_then_quasistatic" and "Newton finishes from there" in log,
      "handoff_tol 1e-4: the transition is handed to Newton, and summary.json and run.log say so")
check(re.get("stable") is True and val(re["residual"]) < 1e-6, "handed to Newton: a certified stable minimum")
# the explicit solver stops at residual 1e-6 of p A: its angle and volume carry that
# error (about 1e-3 deg, 1e-5 relative on this mesh); 0.05 deg and 1e-4 leave room
check(abs(a1 - a0) < 0.05 and abs(v1 / v0 - 1) < 1e-4,
      f"handed to Newton: the explicit transition's state (angle {a1:.4f} vs {a0:.4f} deg, volume {v1:.6g} vs {v0:.6g})")
# what Newton's descent and the zeroed velocities let go counts as dissipated: the same
# balance as the explicit relaxation's damping gives
check(abs(b1 - b0) < 1e-3, f"handed to Newton: the work balance as explicit's ({b1:+.2e} vs {b0:+.2e})")
finish(tmp)
