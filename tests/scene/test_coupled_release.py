"""The coupled release (docs/scene.md, "The coupled release"): cases/release-strip, a
30 x 14 mm pillow whose 6 x 3 mm heater strip is sealed under vacuum, set, inflated to
7 kPa and reheated while inflated with solver.seal.mode cohesive. The membrane's
cohesive damage, with G_c(T) and sigma_max(T) of every macro-step, decides the release.

(a) the seal releases: the stage ends on the membrane's event before its 20 s limit,
    every cohesive triangle is open, no bonded point is left (seal.csv), and the
    summary says the membrane decided;
(b) the re-converged shape is the plain pillow's: the volume equals the same case's
    inflation with no heater stages within 0.5 % (both runs relax the same mesh to the
    same residual_tol 1e-4 / energy_tol 1e-6, from different starting shapes; measured
    -0.05 %, while the pinched shape before the release has 40 % of that volume, so the
    check cannot pass without the release);
(c) the membrane is never rebuilt from flat in the release stage (counter and log);
(d) power_on < released <= converged, and released is not before the first macro-step
    in which a bonded point's G_c(T) fell below the peel-load estimate 2 p R (set_area
    of seal.csv drops): the cohesive pairs open by strength at the element scale, later
    than the energy criterion (docs/membrane.md, "Cohesive seals": 1.4 to 1.9 p_c in the
    solver tests), and load_radius = 3 mm is the chamber's W/pi;
(e) the membrane's energy balance (pressure work = strain + bending + contact + kinetic
    + dissipated + cohesive + cohesive dissipated) within 1 %, over the run and at the
    end of the release stage;
(f) fused mode (the same case, solver.seal.mode fused, and an inflation stage after the
    release): the seal's peel-load rule releases, the planner does not run the membrane
    in the release stage (each partial release would restart it from flat), no
    seal.release.converged; the later inflation relaxes the released shape, whose volume
    is the plain pillow's within 0.5 % (as (b)).
"""
import csv
import json
import os
import re
import subprocess
import sys

import h5py

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, check, copy_case, finish  # noqa: E402

tmp, case = copy_case("release-strip")
text = open(os.path.join(case, "case.yaml")).read()


def run(path):
    r = subprocess.run([R2I2, "-q", "run", path], capture_output=True, text=True)
    check(r.returncode == 0, f"r2i2 run {os.path.basename(path)} exits 0 {r.stderr[-400:]}")
    res = os.path.join(path, "results")
    return json.load(open(os.path.join(res, "summary.json"))), open(os.path.join(res, "run.log")).read(), res


def val(d, key):
    for k in key.split("."):
        d = d[k]
    return d["value"] if isinstance(d, dict) and "value" in d else d


# the reference: the same pillow inflated with no heater stages (no seal ever forms)
ref = os.path.join(tmp, "ref")
os.makedirs(ref)
i, j = text.index("stages:"), text.index("outputs:")
open(os.path.join(ref, "case.yaml"), "w").write(
    text[:i] + "stages:\n  - name: inflate\n    pressure: 7 kPa\n    until: converged\n    duration: 0.1 s\n" + text[j:])
# fused mode
fused = os.path.join(tmp, "fused")
os.makedirs(fused)
ftext = text.replace("mode: cohesive", "mode: fused")
k = ftext.index("outputs:")
open(os.path.join(fused, "case.yaml"), "w").write(
    ftext[:k] + "  - name: reinflate\n    pressure: 7 kPa\n    until: converged\n    duration: 0.1 s\n" + ftext[k:])

s, log, res = run(case)
r_s, _, _ = run(ref)

# (a)
start, end = val(s, "stages.release.start"), val(s, "stages.release.end")
m = re.search(r"membrane: (\d+) cohesive heater-seal triangles", log)
ncoh = int(m.group(1)) if m else -1
print(f"release stage {start:.4g} -> {end:.4g} s; {ncoh} cohesive triangles, "
      f"{val(s, 'membrane.cohesive.open_triangles')} open")
check(ncoh > 0, "the seal entered the membrane as cohesive triangles")
check(end < start + 20 - 1e-9, "the release stage ended on its event, before its 20 s limit")
check(f"stage 'release' ends at t = {end:.6g} s on the event of membrane" in log, "the event was the membrane's")
check(val(s, "membrane.cohesive.open_triangles") == ncoh, "every cohesive triangle is open")
rows = list(csv.reader(open(os.path.join(res, "seal.csv"))))[1:]
f = h5py.File(os.path.join(res, "fields.h5"), "r")
last = max((k for k in f["steps"] if "bond_degree" in f["steps"][k]["node"]), key=int)
check(f["steps"][last].attrs["time"] == end and f["steps"][last]["node/bond_degree"][:].max() < 0.5,
      "no bonded point left at the stage's end (fields.h5 bond_degree)")
f.close()
check("membrane" in val(s, "seal.release.decided_by"), f"decided by {val(s, 'seal.release.decided_by')}")
check("decided by the membrane (cohesive pair damage)" in log, "run.log says which physics decided")

# (b)
v, v_ref, v_pinched = val(s, "membrane.volume"), val(r_s, "membrane.volume"), val(s, "stages.inflate.membrane.volume")
print(f"volume released {v:.6e}, plain pillow {v_ref:.6e} ({100 * (v / v_ref - 1):+.3f} %), pinched {v_pinched:.4e} m^3")
check(abs(v / v_ref - 1) < 0.005, "released shape = the plain pillow's volume within 0.5 %")
check(v_pinched < 0.9 * v_ref, "the sealed pillow's volume differs (the check discriminates)")

# (c)
check(val(s, "stages.release.membrane.rebuilds") == 0, "no rebuild in the release stage")
check(val(s, "membrane.rebuilds") == 0, "no rebuild in the run")
check("restart from flat" not in log, "no 'restart from flat' in run.log")

# (d)
on, rel, conv = (val(s, "seal.release." + k) for k in ("power_on", "released", "converged"))
set0 = next(float(r[2]) for r in rows if abs(float(r[0]) - on) < 1e-9)
weak = next(float(r[0]) for r in rows if float(r[0]) > on + 1e-9 and float(r[2]) < set0)
print(f"power on {on:.4g} s, first G_c(T) < 2pR {weak:.4g} s, released {rel:.4g} s, converged {conv:.4g} s, "
      f"total {val(s, 'seal.release.total'):.4g} s")
check(on < rel <= conv, "power_on < released <= converged")
check(abs(conv - end) < 1e-9, "converged = the stage's end")
check(abs(val(s, "seal.release.total") - (conv - on)) < 1e-9, "total = converged - power_on")
check(rel >= weak - 1e-9, "released not before G_c(T) first fell below the peel-load estimate")

# (e)
b, bs = val(s, "membrane.energy.balance_error"), val(s, "stages.release.membrane.energy_balance_error")
print(f"energy balance {100 * b:+.3f} % (release stage end {100 * bs:+.3f} %)")
check(abs(b) < 0.01 and abs(bs) < 0.01, "membrane energy balance within 1 %")

# (f)
f_s, f_log, _ = run(fused)
print(f"fused: released {val(f_s, 'seal.release.released'):.4g} s, volume {val(f_s, 'membrane.volume'):.6e} m^3")
check("converged" not in f_s["seal"]["release"], "fused: no seal.release.converged")
check(not val(f_s, "stages.release.physics.membrane.run"), "fused: the membrane does not run in the release stage")
check("the seal pattern changed in stage 'reinflate'; the sheets go on from their present shape" in f_log,
      "fused: the reinflation rebuilds the membrane on the released pattern from the inflated shape")
check(val(f_s, "stages.reinflate.membrane.rebuilds") == 1 and val(f_s, "stages.reinflate.membrane.start") == "carried",
      "fused: one rebuild, in the reinflation, from the carried state")
check("on the event of seal" in f_log, "fused: the seal's peel-load rule ends the release stage")
# the work balance across the rebuild: what the released laminate lets go is dissipated
fb = val(f_s, "membrane.energy.balance_error")
print(f"fused: energy balance {100 * fb:+.3f} % over the run (the carried rebuild inside it)")
check(abs(fb) < 0.01, "fused: membrane energy balance within 1 % across the carried rebuild")
fv = val(f_s, "stages.reinflate.membrane.volume")
print(f"fused: reinflated volume {fv:.6e} m^3 ({100 * (fv / v_ref - 1):+.3f} % of the plain pillow)")
check(abs(fv / v_ref - 1) < 0.005, "fused: the reinflated released shape = the plain pillow's volume within 0.5 %")
finish(tmp)
