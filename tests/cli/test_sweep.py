#!/usr/bin/python3
"""`r2i2 sweep`: one folder per grid point with its own results; the table has one row per
point and the scalar results (a finer size_min gives more triangles); a rerun does not
redo finished points and runs only the new ones; a bad value is refused (exit 65) before
anything runs; a 2 x 2 grid gives 4 points."""
import csv
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, check, copy_case, finish  # noqa: E402


def sweep(case, *args):
    p = subprocess.run([R2I2, "sweep", case, "--set", "stages[0].heaters.diamond=off", *args],
                       capture_output=True, text=True, timeout=200)
    return p.returncode, p.stdout, p.stderr


tmp, case = copy_case("svg-diamond", "r2i2-sweep-")

code, out, err = sweep(case, "--param", "mesh.size_min=2 mm,1 mm", "--report", "mesh.triangles")
check(code == 0, f"sweep exits 0 ({err.strip()[-300:]})")
check("2 point(s): 2 run, 0 done earlier, 0 failed" in out, "two points run")
rows = list(csv.DictReader(open(os.path.join(case, "sweep", "sweep.csv"))))
check(len(rows) == 2, "the table has a row per point")
tri = [int(float(r["mesh.triangles"])) for r in rows]
check(tri[1] > tri[0], f"finer size_min, more triangles ({tri})")
check(os.path.isfile(os.path.join(case, "sweep", "001", "results", "summary.json")), "each point has its results")
check(os.path.isfile(os.path.join(case, "sweep", "sweep_mesh_triangles.png")), "a plot of the reported key")

code, out, err = sweep(case, "--param", "mesh.size_min=2 mm,1 mm,1.5 mm")
check(code == 0 and "3 point(s): 1 run, 2 done earlier" in out, f"a rerun runs only the new point ({out.strip()[-80:]})")

code, out, err = sweep(case, "--param", "mesh.size_min=2 mm,3 parsecs")
check(code == 65 and "sweep point 1" in err and "unknown unit" in err, f"a bad value is refused up front ({code})")
check(not os.path.exists(os.path.join(case, "sweep", "001", "results.partial")), "nothing was started for it")

code, out, err = sweep(case, "--param", "mesh.size_min=2 mm,1.5 mm", "--param", "mesh.size_max=4 mm,5 mm", "--jobs", "2")
check(code == 0 and "4 point(s)" in out, "a 2 x 2 grid has 4 points")

# another sweep never overwrites a point: folders are named by the point's values, NNN
# links to this sweep's points; a value given twice runs once
one_mm = os.path.join(case, "sweep", "points", "mesh.size_min=1mm", "results", "summary.json")
before = open(one_mm).read()
code, out, err = sweep(case, "--param", "mesh.size_min=1.5 mm,1.5 mm", "--report", "mesh.nodes")
check(code == 0, f"a sweep with a value twice exits 0 ({err.strip()[-200:]})")
check(open(one_mm).read() == before, "the earlier 1 mm point is untouched by a sweep whose point 001 is 1.5 mm")
check(os.path.realpath(os.path.join(case, "sweep", "001")).endswith("points/mesh.size_min=1.5mm"),
      "sweep/001 now names the 1.5 mm point")
check(not os.path.exists(os.path.join(case, "sweep", "002")), "no link 002 left from the longer sweep")
rows = list(csv.DictReader(open(os.path.join(case, "sweep", "sweep.csv"))))
check(len(rows) == 2 and rows[0]["mesh.nodes"] == rows[1]["mesh.nodes"], "both rows of the twice-given value")
check(not os.path.exists(os.path.join(case, "sweep", "sweep_mesh_triangles.png")),
      "the earlier sweep's plot is gone beside the new table")
check(os.path.isfile(os.path.join(case, "sweep", "sweep_mesh_nodes.png")), "this sweep's plot is there")

# an unknown --report key is refused with the key it likely meant
code, out, err = sweep(case, "--param", "mesh.size_min=2 mm", "--report", "mesh.triangels")
check(code == 64 and "--report 'mesh.triangels': no point's summary.json has this key (did you mean "
      "'mesh.triangles'?)" in err, f"an unknown report key is refused ({code}: {err.strip()[-200:]})")

code, out, err = sweep(case)
check(code == 64 and "--param" in err, "sweep without --param is a usage error")
finish(tmp)
