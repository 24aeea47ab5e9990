#!/usr/bin/python3
"""Named temperature probes and the case's initial_temperature, through `r2i2 run` on
cases/heat-strip-30x4 cut to a few seconds (0.6 mm at the heater edges: about a second).

1. Heat 3 s at 1.5 W, cool 2 s. Each probe's stage-end value in summary.json equals the
   P1 field of fields.h5 at that time interpolated linearly on the triangle holding the
   point, computed here independently (to 1e-9 K: round-off, the values are ~350 K); the
   stage maximum of a heat-up is its end value and that of the cool-down its start; the
   first probes.csv row is the ambient temperature (the default start); during the
   constant-power heat-up every probe's history is monotone (non-decreasing).
2. initial_temperature 40 degC and a stage with no drive, radiation and edge loss off: the
   first sample is 313.15 K to 1e-9 K, and a probe 18 mm from the heater and 10 mm from
   the (then insulated) outline follows the lumped relaxation theta0 exp(-t/tau),
   tau = 2 rho c_p h / (h_top + h_bottom) = 28.05 s (a uniform sheet with uniform losses
   stays uniform under the consistent matrices; the heater's extra capacity is 18 mm away,
   a diffusion length sqrt(k t / rho c) = 1.2 mm in 10 s). Tolerance 2e-4 K: twice the
   integrator's atol set to 1e-4 K. The probe on the strip relaxes monotonically."""
import csv
import json
import math
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from r2i2test import R2I2, check, copy_case, finish  # noqa: E402
import subprocess  # noqa: E402

PROBES = {"centre": (0.0, 0.0), "edge": (2e-3, 0.0), "between": (3.3e-3, 1.1e-3), "far": (-20e-3, 20e-3)}
PROBE_SET = "probes={centre: [0, 0], edge: [2 mm, 0], between: [3.3, 1.1], far: [-20 mm, 2 cm]}"


def run(case, *sets):
    args = [R2I2, "-q", "run", case, "--set", "mesh.size_min=0.6 mm", "--set", PROBE_SET]
    for s in sets:
        args += ["--set", s]
    r = subprocess.run(args, capture_output=True, text=True, timeout=300)
    check(r.returncode == 0, "r2i2 run exit status %d %s" % (r.returncode, r.stderr.strip()))
    res = os.path.join(case, "results")
    rows = list(csv.reader(open(os.path.join(res, "probes.csv"))))
    return json.load(open(os.path.join(res, "summary.json"))), rows, res


def p1_at(xy, tri, T, x, y):
    """The P1 field T at (x, y): linear on the triangle holding the point."""
    p = xy[tri][:, :, :2]
    a, b, c = p[:, 0], p[:, 1], p[:, 2]
    d = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1])
    l1 = ((x - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (y - a[:, 1])) / d
    l2 = ((b[:, 0] - a[:, 0]) * (y - a[:, 1]) - (x - a[:, 0]) * (b[:, 1] - a[:, 1])) / d
    k = np.nonzero((l1 >= -1e-12) & (l2 >= -1e-12) & (l1 + l2 <= 1 + 1e-12))[0][0]
    v = tri[k]
    return (1 - l1[k] - l2[k]) * T[v[0]] + l1[k] * T[v[1]] + l2[k] * T[v[2]]


tmp, case = copy_case("heat-strip-30x4", "r2i2-et-probes-")
try:
    # ---- 1. heat-up and cool-down ----
    d, rows, res = run(case, "stages[0].duration=3 s", "stages[1].duration=2 s", "solver.output_interval=0.5 s")
    names = list(PROBES)
    check(rows[0] == ["time [s]", "stage"] + ["%s [K]" % n for n in names], "probes.csv header: %s" % rows[0])
    data = rows[1:]
    t = np.array([float(r[0]) for r in data])
    stage = [r[1] for r in data]
    vals = np.array([[float(v) for v in r[2:]] for r in data])
    ambient = 296.15
    print("first row:", data[0])
    check(np.all(np.abs(vals[0] - ambient) < 1e-9), "the first sample is the ambient temperature (default start)")
    check(set(stage) == {"heat", "cool"} and np.all(np.diff(t) >= 0), "rows in time order, stages named")
    heat = np.array([s == "heat" for s in stage])
    # the far probe is left out: ahead of the front the consistent capacity matrix lets a
    # node dip by ~1e-7 K (no discrete maximum principle, docs/electrothermal.md)
    heated = [names.index(n) for n in ("centre", "edge", "between")]
    dv = np.diff(vals[heat][:, heated], axis=0)
    far = vals[heat][:, names.index("far")]
    print("heat-up: %d samples, smallest step of a heated probe %.3g K; far probe within %.2g K of ambient" % (
        heat.sum(), dv.min(), np.max(np.abs(far - ambient))))
    check(np.all(dv >= 0), "the probes on the strip are monotone during the constant-power heat-up")
    check(np.max(np.abs(far - ambient)) < 1e-5, "the far probe has not been reached in 3 s")
    with h5py.File(os.path.join(res, "fields.h5"), "r") as h:
        xy = np.array(h["mesh/coordinates"])
        tri = np.array(h["mesh/topology"])
        steps = list(h["steps"].values())
        for st, tend in (("heat", 3.0), ("cool", 5.0)):
            g = min(steps, key=lambda g: abs(g.attrs["time"] - tend))
            check(abs(g.attrs["time"] - tend) < 1e-9 and "temperature" in g["node"], "fields.h5 has t = %g s" % tend)
            T = np.array(g["node"]["temperature"])
            pr = d["stages"][st]["electrothermal"]["probes"]
            for n, (x, y) in PROBES.items():
                want = p1_at(xy, tri, T, x, y)
                got = pr[n]["temperature"]["value"]
                print("%s end, %-7s summary %.12f K, fields.h5 interpolated %.12f K, diff %.2e" % (st, n, got, want,
                                                                                               got - want))
                check(abs(got - want) < 1e-9 and pr[n]["temperature"]["unit"] == "K", "%s: %s equals fields.h5" % (st, n))
    last_heat = np.nonzero(heat)[0][-1]
    for j in heated:
        n = names[j]
        ph, pc = d["stages"]["heat"]["electrothermal"]["probes"][n], d["stages"]["cool"]["electrothermal"]["probes"][n]
        check(abs(ph["temperature_max"]["value"] - ph["temperature"]["value"]) < 1e-9 * 400,
              "%s: the heat-up's maximum is its end" % n)
        check(abs(vals[last_heat, j] - ph["temperature"]["value"]) < 1e-9 * 400, "%s: the CSV's stage end is the summary's" % n)
        check(abs(pc["temperature_max"]["value"] - max(ph["temperature"]["value"], vals[~heat, j].max())) < 1e-9 * 400,
              "%s: the cool-down's maximum is its start or a later sample" % n)
    centre = d["stages"]["heat"]["electrothermal"]["probes"]["centre"]["temperature"]["value"]
    trace = d["stages"]["heat"]["electrothermal"]["strip"]["trace_centre_temperature"]["value"]
    print("centre probe (linear) %.4f K, trace_centre_temperature (patch fit) %.4f K" % (centre, trace))

    # ---- 2. initial temperature, no drive: relaxation ----
    d, rows, res = run(case, "initial_temperature=40 degC", "stages[0].heaters.strip=off", "stages[0].duration=10 s",
                       "stop_after=heat", "solver.output_interval=0 s",
                       "solver.electrothermal.atol=1e-4 K",
                       "materials.overrides.sheet.emissivity=0", "materials.overrides.heater.emissivity=0",
                       "materials.overrides.environment.convection_edge=0 W/m^2/K")
    data = rows[1:]
    t = np.array([float(r[0]) for r in data])
    vals = np.array([[float(v) for v in r[2:]] for r in data])
    print("first row:", data[0])
    check(np.all(np.abs(vals[0] - 313.15) < 1e-9), "the first sample is initial_temperature (313.15 K)")
    resolved = open(os.path.join(res, "resolved.yaml")).read()
    check("initial_temperature: 313.15 K" in resolved, "resolved.yaml echoes initial_temperature in SI")
    tau = 2 * 1100 * 1700 * 0.15e-3 / (10 + 10)
    far = vals[:, names.index("far")]
    exact = ambient + (313.15 - ambient) * np.exp(-t / tau)
    err = np.max(np.abs(far - exact))
    print("relaxation, tau %.4f s: far probe at 10 s %.6f K (exact %.6f K), worst |error| %.2e K over %d samples" % (
        tau, far[-1], exact[-1], err, len(t)))
    check(err < 2e-4, "the far probe relaxes as theta0 exp(-t/tau)")
    dc = np.diff(vals[:, names.index("centre")])
    check(np.all(dc <= 1e-9) and vals[-1, 0] < vals[0, 0] - 1, "the probe on the strip relaxes monotonically")
    print("centre at 10 s %.6f K (the heater's extra capacity keeps it above the far probe's %.6f K)" % (vals[-1, 0],
                                                                                                          far[-1]))
except Exception as e:  # a failure to read the results is a failure, not a silent exit
    import traceback
    traceback.print_exc()
    check(False, "the test ran to its end: %r" % e)
finally:
    finish(tmp)
