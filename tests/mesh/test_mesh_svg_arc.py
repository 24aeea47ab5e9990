#!/usr/bin/python3
"""An SVG outline built of arcs and a heater whose electrodes start on its arcs' first
vertices (tests/mesh/svg-arc): the electrode ends, given in mm in case.yaml, and the SVG's
vertices are one point written two ways, 3.5e-18 m apart. Unwelded, that pair is a
sliver edge (gmsh made 0.0-degree triangles, edges of 3.5e-15 mm; on other drawings it
aborted with "Unable to recover the edge"). Welded (src/geom/geos.c), the mesh is sound
at every size the issue tried: smallest angle over 20 degrees, shortest edge over a
tenth of size_min."""
import json
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, SRC, check, finish  # noqa: E402

tmp = tempfile.mkdtemp(prefix="r2i2-svgarc-")
case = os.path.join(tmp, "svg-arc")
shutil.copytree(os.path.join(SRC, "tests", "mesh", "svg-arc"), case)
for size in (1.0, 0.75, 0.5):
    p = subprocess.run([R2I2, "mesh", case, "--set", f"mesh.size_min={size} mm", "-q"], capture_output=True,
                       text=True, timeout=120)
    check(p.returncode == 0, f"size_min {size} mm: mesh exits 0 ({p.stderr.strip()[-300:]})")
    if p.returncode:
        continue
    m = json.load(open(os.path.join(case, "mesh", "summary.json")))["mesh"]
    angle, edge = m["min_angle"]["value"], m["edge_min"]["value"]
    check(angle > 20, f"size_min {size} mm: smallest angle {angle:.1f} deg > 20")
    check(edge > 1e-4 * size, f"size_min {size} mm: shortest edge {edge * 1e3:.3g} mm > {size / 10} mm")
# the outline's curves count in the up-front estimate: flattened at 1e-7 m the circle is
# 1400 segments of 0.18 mm, each a mesh node, and gmsh makes 4.7 times the triangles of
# the 1e-5 m drawing (the estimate from the area alone stayed at 2460, a fifth)
import re  # noqa: E402
fine = ["--set", "geometry.tolerance=1e-7 m"]
p = subprocess.run([R2I2, "mesh", case, *fine, "-q"], capture_output=True, text=True, timeout=120)
check(p.returncode == 0, f"tolerance 1e-7 m: mesh exits 0 ({p.stderr.strip()[-200:]})")
got = json.load(open(os.path.join(case, "mesh", "summary.json")))["mesh"]["triangles"]
q = subprocess.run([R2I2, "check", case, *fine, "--set", "limits.max_triangles=1"], capture_output=True, text=True)
m = re.search(r"about ([0-9.e+]+) triangles", q.stderr)
est = float(m.group(1)) if m else 0
check(0.8 < est / got < 1.5, f"tolerance 1e-7 m: estimate {est:.0f} for {got} triangles (ratio {est / got:.2f})")
finish(tmp)
