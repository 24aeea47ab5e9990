#!/usr/bin/python3
"""The fused seal width on two cases, against the fields the run writes.

(1) seal-strip-30x4 on a 3 / 0.5 mm mesh, to the end of the cool stage; (2) the default
case, bend-diamond-28x28 on 3 / 0.75 mm, to the start of the inflation (cut to 0.5 ms:
this is about the seal pattern the membrane builds, not its shape).

In both, seal_width.HEATER.cool.fused.mean x the centreline length must equal the sealed
area: in (1) the triangles whose three nodes the written seal_set node field sets (the
rule of the cell field the membrane reads), in (2) the membrane's own membrane_sealed cell
field at the inflation, less the perimeter band. Both sides are sums over whole
triangles, so they agree unless a triangle is counted differently; the tolerance, half
the smallest sealed triangle, makes a single triangle fail. (On the strip the seal stops
short of the electrodes, so no sealed triangle lies past the trace's ends, which the
width leaves out; the test checks that too.)

At every station of seal_width_HEATER.csv the nodal set crossing reads wider than the
fused triangles by what the first ring of triangles outside them allows (per side at
least half their smallest altitude, at most their longest edge: see
test_seal_width_fused.c), with a marching step of slack."""
import csv
import json
import math
import os
import subprocess
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, check, copy_case, finish  # noqa: E402

v = lambda d: d["value"]  # noqa: E731


def run(name, args):
    tmp, case = copy_case(name, "r2i2-sealwc-")
    p = subprocess.run([R2I2, "run", case, "-q", "--no-progress"] + args, capture_output=True, text=True,
                       timeout=250)
    check(p.returncode == 0, f"{name} runs ({p.stderr.strip()[-300:]})")
    res = os.path.join(case, "results")
    return tmp, res, json.load(open(os.path.join(res, "summary.json")))


def mesh(h5):
    xy = h5["/mesh/coordinates"][:][:, :2]
    tri = h5["/mesh/topology"][:]
    e = xy[tri[:, [1, 2, 0]]] - xy[tri]
    area = 0.5 * np.abs(np.cross(e[:, 0], -e[:, 2]))
    return xy, tri, area, np.hypot(e[..., 0], e[..., 1])


def last_step_with(h5, where, name):
    steps = sorted(int(k) for k in h5["steps"])
    hits = [k for k in steps if name in h5[f"/steps/{k}/{where}"]]
    return h5[f"/steps/{hits[-1]}/{where}/{name}"][:].ravel()


def stations(res, heater, tri, node_set, area, edge, step):
    """Every station: set - fused within the first ring's bounds."""
    rows = list(csv.DictReader(open(os.path.join(res, f"seal_width_{heater}.csv"))))
    check(rows and set(rows[0]) == {"arc_length [m]", "bonded [m]", "set [m]", "fused [m]"},
          f"seal_width_{heater}.csv has arc length, bonded, set, fused ({list(rows[0]) if rows else []})")
    nset = (node_set[tri] > 0).sum(axis=1)
    ring = (nset > 0) & (nset < 3)
    emax = edge[ring].max(axis=1)
    a_min, e_max = (2 * area[ring] / emax).min(), emax.max()
    d = [float(r["set [m]"]) - float(r["fused [m]"]) for r in rows]
    print(f"{heater}: set - fused over {len(d)} stations {1e3*min(d):.4f} to {1e3*max(d):.4f} mm "
          f"(first ring: {1e3*a_min:.4f} to {2e3*e_max:.4f} mm)")
    check(all(a_min - step <= x <= 2 * e_max + step for x in d),
          "at every station the nodal set crossing reads wider than the fused triangles, within the first ring")


def strip():
    tmp, res, s = run("seal-strip-30x4", ["--set", "mesh.size_max=3 mm", "--set", "mesh.size_min=0.5 mm",
                                          "--set", "stop_after=cool"])
    fused = s["seal_width"]["strip"]["cool"]["fused"]
    with h5py.File(os.path.join(res, "fields.h5"), "r") as h5:
        xy, tri, area, edge = mesh(h5)
        node_set = last_step_with(h5, "node", "seal_set")
    sealed = (node_set[tri] > 0).all(axis=1)
    total, L = area[sealed].sum(), 30e-3
    tol = 0.5 * area[sealed].min()
    x_end = np.abs(xy[tri[sealed]][:, :, 0]).max()
    print(f"strip: fused {1e3*v(fused['mean']):.4f} mm x {1e3*L:.0f} mm = {1e6*v(fused['mean'])*L:.4f} mm^2; "
          f"sealed triangles {1e6*total:.4f} mm^2, reaching x = {1e3*x_end:.3f} mm; set "
          f"{1e3*v(s['seal_width']['strip']['cool']['set']['mean']):.4f} mm")
    check(x_end < 15e-3, "the seal stops short of the electrodes at x = +-15 mm: nothing lies past the ends")
    check(abs(v(fused["mean"]) * L - total) <= tol, "fused width x centreline length = the sealed triangles' area")
    check(abs(v(fused["area"]) - total) <= tol, "fused.area = the sealed triangles' area")
    stations(res, "strip", tri, node_set, area, edge, 0.25 * edge.min())
    return tmp


def diamond():
    tmp, res, s = run("bend-diamond-28x28", ["--set", "mesh.size_max=3 mm", "--set", "mesh.size_min=0.75 mm",
                                             "--set", "stages[2].duration=0.5 ms", "--set", "stop_after=inflate"])
    w = s["seal_width"]["diamond"]["cool"]
    with h5py.File(os.path.join(res, "fields.h5"), "r") as h5:
        xy, tri, area, edge = mesh(h5)
        region = h5["/steps/0/cell/region"][:].ravel()
        membrane = last_step_with(h5, "cell", "membrane_sealed")
        node_set = last_step_with(h5, "node", "seal_set")
    sealed = (membrane > 0.5) & ((region & 1) == 0)  # what the membrane fused, less the perimeter band
    total = area[sealed].sum()
    # the centreline: the rhombus of half-diagonals 14 mm inset by half the 3 mm trace (a square: each
    # side shortens by the trace width)
    L = 4 * (math.hypot(14e-3, 14e-3) - 3e-3)
    tol = 0.5 * area[sealed].min()
    print(f"diamond: fused {1e3*v(w['fused']['mean']):.4f} mm x {1e3*L:.3f} mm = "
          f"{1e6*v(w['fused']['mean'])*L:.4f} mm^2; the membrane's sealed triangles {1e6*total:.4f} mm^2; "
          f"set {1e3*v(w['set']['mean']):.4f} mm, bonded {1e3*v(w['bonded']['mean']):.4f} mm")
    check(abs(v(w["fused"]["mean"]) * L - total) <= tol,
          "fused width x centreline length = the area of the triangles the membrane fused")
    check(v(w["set"]["mean"]) * L - total > 0.25 * 0.75e-3 * L,
          "the nodal set width x length over-reads the sealed area by more than a quarter element")
    check("fused" in s["seal_width"]["meaning"] and "bonded" in s["seal_width"]["meaning"],
          "summary.json says what the measures mean")
    stations(res, "diamond", tri, node_set, area, edge, 0.25 * edge.min())
    return tmp


import shutil  # noqa: E402
shutil.rmtree(strip(), ignore_errors=True)
finish(diamond())
