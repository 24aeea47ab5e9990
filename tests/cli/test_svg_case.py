#!/usr/bin/python3
"""cases/svg-diamond: an Inkscape drawing becomes the outline and the heater. The meshed
areas equal the drawn ones (the triangulation tiles straight-edged regions exactly, so
the tolerance is round-off: 1e-9 relative), and the log prints the drawing's bounding
box in mm."""
import os
import subprocess
import sys

import meshio
import numpy as np

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, check, copy_case, finish  # noqa: E402
tmp, case = copy_case("svg-diamond", "r2i2-svg-")
p = subprocess.run([R2I2, "mesh", case], capture_output=True, text=True, timeout=120)


check(p.returncode == 0, f"mesh exits 0 ({p.stderr.strip()[-200:]})")
check("bounding box x 0.00 to 120.00 mm, y -60.00 to 0.00 mm" in p.stderr, "bounding box printed in mm")
with meshio.xdmf.TimeSeriesReader(os.path.join(case, "mesh", "fields.xdmf")) as r:
    points, cells = r.read_points_cells()
    _, _, cd = r.read_data(0)
tri = cells[0].data
xy = points[:, :2]
area = 0.5 * np.abs(np.cross(xy[tri[:, 1]] - xy[tri[:, 0]], xy[tri[:, 2]] - xy[tri[:, 0]]))
region = cd["region"][0].ravel()
A = 0.014
inner = 0.0097573593
want_heater = 2 * A * A - 2 * inner * inner
want_perim = 0.12 * 0.06 - 0.11 * 0.05
got_heater = area[(region & 4) != 0].sum()
got_perim = area[(region & 1) != 0].sum()
check(abs(area.sum() - 0.0072) < 1e-9 * 0.0072, f"total area {area.sum():.12g} m^2")
check(abs(got_heater - want_heater) < 1e-9 * want_heater, f"heater area {got_heater:.12g} = {want_heater:.12g} m^2")
check(abs(got_perim - want_perim) < 1e-9 * want_perim, f"perimeter area {got_perim:.12g} = {want_perim:.12g} m^2")
hx = xy[np.unique(tri[(region & 4) != 0])]
check(abs(hx[:, 0].mean() - 0.060) < 2e-3 and abs(hx[:, 1].mean() + 0.030) < 2e-3,
      f"heater centred at (60, -30) mm (mean node {1e3 * hx[:, 0].mean():.2f}, {1e3 * hx[:, 1].mean():.2f})")
finish(tmp)
