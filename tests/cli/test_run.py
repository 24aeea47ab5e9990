#!/usr/bin/python3
"""`r2i2 run` and `r2i2 mesh` on a copy of the default case: exit 0, every results file
present, summary.json consistent with the mesh in fields.h5 (read back through meshio),
region areas equal to the layout's polygon areas, the plan recorded, and a second run
replacing the first. `--version` names every library."""
import json
import math
import os
import re
import subprocess
import sys

import meshio
import numpy as np

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, check, copy_case, finish  # noqa: E402


def run(args):
    p = subprocess.run([R2I2] + args, capture_output=True, text=True, timeout=250)
    return p.returncode, p.stdout, p.stderr


tmp, case = copy_case("bend-diamond-28x28", "r2i2-run-")

code, out, err = run(["--version"])
check(code == 0 and all(k in out for k in ["SUNDIALS", "KLU", "CHOLMOD", "GSL", "HDF5", "gmsh", "GEOS",
                                           "libyaml", "cJSON", "cairo"]), "--version names every library")

# on a 3 / 0.75 mm mesh, both inflations cut to 0.5 ms of pseudo-time (the explicit
# ones: a few hundred steps): this test is about the run and its files, not the
# membrane's converged shape (tests/membrane)
code, out, err = run(["run", case, "--no-progress", "--set", "mesh.size_max=3 mm", "--set", "mesh.size_min=0.75 mm",
                      "--set", "stages[2].duration=0.0005 s", "--set", "stages[4].duration=0.0005 s"])
check(code == 0, f"run exits 0 (got {code}: {err.strip()[-300:]})")
res = os.path.join(case, "results")
head = open(os.path.join(res, "run.log")).read().splitlines()[:2]
check(len(head) == 2 and re.match(r"started: \d{4}-\d\d-\d\d \d\d:\d\d:\d\d [+-]\d{4}$", head[0]) is not None
      and head[1].startswith("command: ") and "run " + case in head[1] and "'stages[2].duration=0.0005 s'" in head[1],
      f"run.log starts with the date and the command line ({head})")
for f in ["run.log", "resolved.yaml", "summary.json", "fields.h5", "fields.xdmf", "mesh.png"]:
    check(os.path.isfile(os.path.join(res, f)), f"results/{f} exists")
check(not os.path.exists(os.path.join(case, "results.partial")), "no partial folder left behind")

s = json.load(open(os.path.join(res, "summary.json")))
log = open(os.path.join(res, "run.log")).read()
check("SUNDIALS" in log and "resolved parameters" in log and "plan" in log, "run.log has versions, parameters, plan")
check(s["stages"]["seal"]["physics"]["electrothermal"]["run"]["value"] if isinstance(
    s["stages"]["seal"]["physics"]["electrothermal"]["run"], dict) else s["stages"]["seal"]["physics"]["electrothermal"]["run"],
    "plan: the seal stage runs electrothermal")
inflate = s["stages"]["inflate"]["physics"]
check(not inflate["electrothermal"]["run"], "plan: inflation after cooling does not run electrothermal")
check(inflate["membrane"]["run"], "plan: inflation runs the membrane")
check(not s["stages"]["seal"]["physics"]["membrane"]["run"], "plan: sealing under vacuum does not run the membrane")

# the default case is the whole chain: form, set, inflate, release while inflated, reinflate
check(list(s["stages"]) == ["seal", "cool", "inflate", "release", "reinflate"], f"five stages ({list(s['stages'])})")
check(s["complete"] and s["stages_simulated"] == 5, "all five stages simulated")
rel = s["stages"]["release"]["physics"]
check(rel["electrothermal"]["run"] and rel["seal"]["run"] and not rel["membrane"]["run"],
      "plan: the fused release reheats (electrothermal + seal) and leaves the shape to the next inflation")
form, release = s["seal"]["formation"], s["seal"]["release"]
t_inflate = s["stages"]["inflate"]["start"]["value"]
check(form["power_on"]["value"] == 0 and form["power_off"]["value"] == 30 and
      30 < form["set"]["value"] <= t_inflate + 1e-9, f"formation: power on 0, off 30 s, set {form['set']['value']:.4g} s "
      "before the inflation")
check(release["power_on"]["value"] >= t_inflate and release["released"]["value"] > release["power_on"]["value"]
      and abs(release["total"]["value"] - (release["released"]["value"] - release["power_on"]["value"])) < 1e-9,
      f"release: power on {release['power_on']['value']:.4g} s, released {release['released']['value']:.4g} s")
check(s["stages"]["release"]["end"]["value"] == release["released"]["value"], "the release stage ends when released")
check(release["decided_by"] == "seal (peel-load rule)", f"fused seals: the peel-load rule decides ({release['decided_by']})")
sw = s["seal_width"]["diamond"]
check(sw["cool"]["set"]["mean"]["value"] > 0 and sw["release"]["set"]["mean"]["value"] == 0,
      "the diamond is set after cooling and open after the release")

# the fields round-trip through meshio, and match the summary
with meshio.xdmf.TimeSeriesReader(os.path.join(res, "fields.xdmf")) as r:
    points, cells = r.read_points_cells()
    nsteps = r.num_steps
    later = [r.read_data(k) for k in range(1, nsteps)]
    t, pd, cd = r.read_data(0)
# the region tags hold at every step, so they can be shown beside the temperature
hot = [(tk, cdk) for tk, pdk, cdk in later if "temperature" in pdk]
check(len(hot) > 0 and all("region" in cdk and np.array_equal(cdk["region"][0], cd["region"][0])
                           for _, cdk in [(tk, cdk) for tk, pdk, cdk in later]),
      f"every later step has the region tags, {len(hot)} of them beside the temperature")
# every field carries its unit: an HDF5 attribute of its dataset and the XDMF attribute's Unit
import h5py  # noqa: E402
with h5py.File(os.path.join(res, "fields.h5"), "r") as h5:
    def unit(path):
        u = h5[path].attrs.get("unit")
        return u.decode() if isinstance(u, bytes) else u
    check(unit("/mesh/coordinates") == "m", "coordinates in m")
    hot_steps = [k for k in range(nsteps) if "temperature" in h5[f"/steps/{k}/node"]]
    check(hot_steps and unit(f"/steps/{hot_steps[-1]}/node/temperature") == "K", "temperature in K")
    check(h5["/steps/1"].attrs.get("time_unit") in ("s", b"s"), "step times in s")
    units = {f"{c}/{n}": unit(f"/steps/{k}/{c}/{n}") for k in range(nsteps) for c in ("node", "cell")
             for n in h5[f"/steps/{k}/{c}"]}
    check(all(u and u != "unknown" for u in units.values()), f"every field of every step has a unit: {units}")
xdmf = open(os.path.join(res, "fields.xdmf")).read()
check('Name="temperature" AttributeType="Scalar" Center="Node" Unit="K"' in xdmf, "the XDMF names the temperature's unit")
tri = cells[0].data
check(len(points) == s["mesh"]["nodes"], f"meshio reads {len(points)} nodes = summary")
check(len(tri) == s["mesh"]["triangles"], f"meshio reads {len(tri)} triangles = summary")
p = points[:, :2]
area = 0.5 * np.abs(np.cross(p[tri[:, 1]] - p[tri[:, 0]], p[tri[:, 2]] - p[tri[:, 0]]))
region = cd["region"][0].ravel()
total = area.sum()
check(abs(total - 0.120 * 0.060) < 1e-12, f"total mesh area {total:.12g} m^2 = 120 x 60 mm")
perim = area[(region & 1) != 0].sum()
want_perim = 0.120 * 0.060 - 0.110 * 0.050
check(abs(perim - want_perim) < 1e-12, f"perimeter band area {perim:.12g} = {want_perim:.12g} m^2")
# diamond band: rhombus half-diagonals A = B = 14 mm, width 3 mm, inradius r = AB/sqrt(A^2+B^2)
A = B = 0.014
r_in = A * B / math.hypot(A, B)
want_heater = 2 * A * B * (1 - (1 - 0.003 / r_in) ** 2)
heater = area[(region & 4) != 0].sum()
check(abs(heater - want_heater) < 1e-12 * 1e3, f"heater area {heater:.12g} = {want_heater:.12g} m^2")
check(abs(s["mesh"]["area"]["heater_top"]["value"] - want_heater) < 1e-11, "summary heater area matches")

# h5dump reads the file cleanly
h5 = subprocess.run(["h5dump", "-H", os.path.join(res, "fields.h5")], capture_output=True)
check(h5.returncode == 0, "h5dump -H fields.h5 exits 0")

# a mesh-only run writes CASE/mesh/ and leaves the run's results/ byte for byte as they were
first_nodes = s["mesh"]["nodes"]
before = {n: open(os.path.join(res, n), "rb").read() for n in sorted(os.listdir(res))}
check(any(n.endswith(".csv") for n in before) and "fields.h5" in before, "the run wrote fields and CSVs")
code, out, err = run(["mesh", case, "--set", "mesh.size_max=4 mm", "--set", "mesh.size_min=1.5 mm", "-q"])
check(code == 0, "mesh with --set exits 0")
after = {n: open(os.path.join(res, n), "rb").read() for n in sorted(os.listdir(res))}
check(after == before, f"r2i2 mesh left results/ as the run wrote it ({len(before)} files)")
res = os.path.join(case, "mesh")
check(os.path.exists(os.path.join(res, "mesh.png")), "r2i2 mesh wrote CASE/mesh/mesh.png")
s2 = json.load(open(os.path.join(res, "summary.json")))
check(s2["mesh"]["nodes"] < first_nodes, f"coarser size_min gives fewer nodes ({s2['mesh']['nodes']} < {first_nodes})")
check("size_min: \"0.0015 m\"" in open(os.path.join(res, "resolved.yaml")).read()
      or "size_min: 0.0015 m" in open(os.path.join(res, "resolved.yaml")).read(), "resolved.yaml echoes the override in SI")
check(not os.path.exists(os.path.join(case, "results.previous")), "previous results removed after commit")
check(not os.path.exists(os.path.join(case, "mesh.partial")), "no mesh.partial left after the mesh")

finish(tmp)
