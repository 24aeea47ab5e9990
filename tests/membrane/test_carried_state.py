"""The state carried across a change of seal pattern (docs/membrane.md, "Time in a
quasi-static stage"): the default chain on a coarse mesh (1.5 / 4 mm), where the diamond
seal is released while inflated and the `reinflate` stage goes on from the bent shape.

Explicit: the stage starts `carried`, the released actuator inflates nearly straight
(included angle above 170°; from flat it is 179.65°), and the run's work balance holds
across the rebuild (within 1 %: what the released laminate lets go counts as dissipated;
measured 3e-4 on the case mesh). Quasi-static: the stage is solved by the explicit solver
as a transition (run.log says why), starts `carried`, and its end state is certified a
stable minimum."""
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


s, log = run()
re = s["stages"]["reinflate"]["membrane"]
angle = val(re["bend_angle"]["included"])
print(f"explicit: reinflate {angle:.2f} deg, {1e6 * val(re['volume']):.2f} cm^3, start {re['start']}, "
      f"balance {val(s['membrane']['energy']['balance_error']):+.2e}")
check(re["start"] == "carried" and val(re["rebuilds"]) == 1, "explicit: the reinflation starts from the carried state")
check("the sheets go on from their present shape" in log, "explicit: run.log says the sheets go on")
check(angle > 170.0, "explicit: the released actuator inflates nearly straight (above 170 deg)")
check(abs(val(s["membrane"]["energy"]["balance_error"])) < 0.01, "explicit: work balance within 1 % across the rebuild")

s, log = run("--set", "solver.membrane.method=quasistatic")
re = s["stages"]["reinflate"]["membrane"]
print(f"quasi-static: reinflate {val(re['bend_angle']['included']):.2f} deg, {1e6 * val(re['volume']):.2f} cm^3, "
      f"start {re['start']}, stable {re.get('stable')}")
check(re["start"] == "carried", "quasi-static: the reinflation starts from the carried state")
check("solved by the explicit solver although solver.membrane.method is quasistatic: the seal pattern changed "
      "while inflated" in log, "quasi-static: the transition runs on the explicit solver, and run.log says why")
check(re.get("stable") is True, "quasi-static: the transition's end state is certified a stable minimum")
finish(tmp)
