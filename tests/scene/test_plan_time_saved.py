#!/usr/bin/python3
"""The planner's time saved, measured. (1) A cool-down run (cases/heat-strip-30x4: heat
and cool under vacuum, outputs temperatures) never builds the membrane or the seal; the
same run with --all-physics (every physics in every stage) builds them, gives the same
temperatures, and takes longer: the difference is printed. (2) An inflation whose seal is
prescribed (bend-diamond-28x28 with one stage `sealed: [diamond]`) never builds the
electrothermal; with --all-physics it does, and the membrane's result is identical (the
electrothermal and seal add nothing to a stage without heating). Settings are cut so
that each run takes seconds: the membrane under vacuum uses mass scaling to a 10 us step
and a 0.2 ms ramp (with the defaults its first macro-step alone took 227 s), the
inflation is 0.5 ms of pseudo-time."""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, check, copy_case, finish  # noqa: E402


def run(case, *args):
    p = subprocess.run([R2I2, "run", case, "--no-progress", "-q", *args], capture_output=True, text=True, timeout=200)
    s = json.load(open(os.path.join(case, "results", "summary.json"))) if p.returncode == 0 else {}
    return p.returncode, s, p.stderr


def built(s, name):
    return s["physics"][name]["built"]


def wall(s, name=None):
    return (s["physics"][name] if name else s)["wall_time"]["value"]


def thermal(s):
    """Scalars of the thermal result: final heater resistance (its mean temperature), heat
    stored in the laminate and convected away."""
    e = s["electrothermal"]
    return {"resistance_final [ohm]": e["heaters"]["strip"]["resistance_final"]["value"],
            "energy stored [J]": e["energy"]["stored"]["value"],
            "energy convected [J]": e["energy"]["convection"]["value"]}


# (1) cool-down: planned against all physics
tmp, case = copy_case("heat-strip-30x4", "r2i2-plan-")
cut = ["--set", "stages[0].duration=5 s", "--set", "stages[1].duration=5 s", "--set", "mesh.size_min=0.5 mm",
       "--set", "solver.coupling_step=0.5 s", "--set", "solver.membrane.mass_scaling=10 us",
       "--set", "solver.membrane.ramp_time=0.2 ms",
       # the forced membrane lies flat under vacuum on penalty contact; at the cases' default
       # tolerances (1e-6, 1e-8) it relaxes for 30x longer without changing what this test
       # measures (which physics are built, the thermal results, that forcing costs time)
       "--set", "solver.membrane.residual_tol=1e-3", "--set", "solver.membrane.energy_tol=1e-4"]
code, planned, err = run(case, *cut)
check(code == 0, f"the cool-down run exits 0 ({err.strip()[-200:]})")
check(built(planned, "electrothermal") and not built(planned, "membrane") and not built(planned, "seal"),
      "the cool-down run builds the electrothermal only (no membrane solver, no seal)")
code, forced, err = run(case, "--all-physics", *cut)
check(code == 0, f"the --all-physics run exits 0 ({err.strip()[-200:]})")
check(all(built(forced, n) for n in ("electrothermal", "seal", "membrane")), "--all-physics builds all three")
tp, tf = thermal(planned), thermal(forced)
# the electrothermal reads nothing from the seal or membrane; with all physics it advances in
# 0.5 s macro-steps instead of one call per stage, so CVODE (rtol 1e-6) restarts 20 times:
# the temperatures agree to ~1e-5 relative, far from any physical change
for k in tp:
    rel = abs(tp[k] - tf[k]) / abs(tp[k])
    check(rel < 1e-4, f"{k}: {tp[k]:.7g} planned, {tf[k]:.7g} with all physics (relative {rel:.1e})")
saved = wall(forced) - wall(planned)
print(f"cool-down: planned {wall(planned):.2f} s, all physics {wall(forced):.2f} s (membrane "
      f"{wall(forced, 'membrane'):.2f} s, seal {wall(forced, 'seal'):.3f} s): the planner saves {saved:.2f} s")
# the cost is measured by the skipped physics' own timers (the two runs' totals differ by
# about 0.1 s, within the noise of a loaded machine, so their difference is printed only)
check(wall(forced, "membrane") > 0, "the skipped physics cost time when forced")

# (2) inflation with a prescribed seal: planned against all physics
tmp2, case2 = copy_case("bend-diamond-28x28", "r2i2-plan-")
infl = ["--set", "mesh.size_min=1.5 mm", "--set", "mesh.size_max=4 mm", "--set",
        "stages=[{name: inflate, pressure: 15 kPa, sealed: [diamond], duration: 0.5 ms}]"]
code, planned, err = run(case2, *infl)
check(code == 0, f"the prescribed-seal inflation exits 0 ({err.strip()[-200:]})")
check(built(planned, "membrane") and not built(planned, "electrothermal") and not built(planned, "seal"),
      "an inflation with prescribed seals builds the membrane only (no electrothermal)")
code, forced, err = run(case2, "--all-physics", *infl)
check(code == 0, f"the --all-physics inflation exits 0 ({err.strip()[-200:]})")
check(built(forced, "electrothermal"), "--all-physics builds the electrothermal")
vp, vf = planned["membrane"]["volume"]["value"], forced["membrane"]["volume"]["value"]
check(vp > 0 and vp == vf, f"the same inflated volume: {vp:.9g} and {vf:.9g} m^3 (bit for bit)")
# the whole-run wall times differ by more than this on a shared machine: the saving is the
# skipped physics' own setup and advance time
saved = wall(forced, "electrothermal") + wall(forced, "seal")
print(f"inflation: planned {wall(planned):.2f} s, all physics {wall(forced):.2f} s: the planner saves the "
      f"electrothermal's {wall(forced, 'electrothermal'):.3f} s and the seal's {wall(forced, 'seal'):.3f} s = {saved:.3f} s")
check(wall(forced, "electrothermal") > 0, "the electrothermal costs time when forced")
import shutil  # noqa: E402
shutil.rmtree(tmp2, ignore_errors=True)
finish(tmp)
