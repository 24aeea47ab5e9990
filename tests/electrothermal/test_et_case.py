"""`r2i2 run` on a copy of cases/heat-strip-30x4 (coarser mesh, so it takes a second):
the electrothermal physics runs both stages and writes what docs/electrothermal.md
promises. Asserted numbers: the strip's resistance is R_s L / w = 0.05 * 30 / 4 ohm
(linear potential, exact on any mesh), the energy input is P t = 1.5 W * 30 s, the energy
balance closes within 0.5 %, fields.h5 holds temperature and joule_heat at the stage ends,
and the Joule heat integrates to the power (sum q A = P within 1e-9). Then with
`convection: natural`: the echo in run.log and resolved.yaml, and the balance."""
import json
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

SRC = os.environ["R2I2_SOURCE_DIR"]
R2I2 = os.environ["R2I2_BINARY"]
tmp = tempfile.mkdtemp(prefix="r2i2-et-case-")
failures = 0


def check(cond, what):
    global failures
    if not cond:
        print("FAILED:", what)
        failures += 1


try:
    case = os.path.join(tmp, "strip")
    os.makedirs(case)
    shutil.copy(os.path.join(SRC, "cases", "heat-strip-30x4", "case.yaml"), case)
    r = subprocess.run([R2I2, "-q", "run", case, "--set", "mesh.size_min=0.6 mm"], capture_output=True, text=True)
    check(r.returncode == 0, "r2i2 run exit status %d: %s" % (r.returncode, r.stderr))
    res = os.path.join(case, "results")
    d = json.load(open(os.path.join(res, "summary.json")))
    et = d["electrothermal"]
    R = et["heaters"]["strip"]["resistance"]["value"]
    print("R = %.12g ohm (want 0.375)" % R)
    check(abs(R - 0.375) < 1e-9, "resistance")
    e = et["energy"]
    print("energy in %.9g J, balance error %.3g" % (e["input"]["value"], e["balance_error"]["value"]))
    check(abs(e["input"]["value"] - 45.0) < 1e-6, "energy input")
    check(abs(e["balance_error"]["value"]) < 5e-3, "energy balance")
    st = d["stages"]
    check(st["heat"]["status"] == "simulated" and st["cool"]["status"] == "simulated", "both stages simulated")
    heat = st["heat"]["electrothermal"]
    for key in ("trace_centre_temperature", "trace_edge_temperature", "width_above_flow_onset"):
        check(heat["strip"][key]["value"] is not None, key)
    check(heat["strip"]["trace_centre_temperature"]["value"] > heat["strip"]["trace_edge_temperature"]["value"],
          "the trace centre is hotter than its edge")
    check(heat["heat_up_time"]["value"] > 0 and st["cool"]["electrothermal"]["cool_down_time"]["value"] > 0,
          "heat-up and cool-down times")
    for f in ("electrothermal.csv", "temperature_max.png", "fields.h5"):
        check(os.path.exists(os.path.join(res, f)), f)
    csv = np.genfromtxt(os.path.join(res, "electrothermal.csv"), delimiter=",", skip_header=1)
    check(csv.shape[0] > 100 and np.all(np.diff(csv[:, 0]) > 0), "CSV rows in time order")
    with h5py.File(os.path.join(res, "fields.h5"), "r") as h:
        names = []
        h.visit(names.append)
        temps = [n for n in names if n.endswith("/temperature")]
        joules = sorted(n for n in names if n.endswith("/joule_heat"))
        check(len(temps) >= 2 and len(joules) >= 2, "temperature and joule_heat at the stage ends: %s" % temps)
        # the Joule heat of the first output after heating began integrates to P
        xy = None
        for n in names:
            if n.endswith("geometry") or n.endswith("coordinates") or n.endswith("points"):
                xy = np.array(h[n])
            if n.endswith("topology") or n.endswith("triangles") or n.endswith("cells"):
                tri = np.array(h[n])
        if xy is not None:
            p = xy[tri]
            area = 0.5 * np.abs((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
                                - (p[:, 2, 0] - p[:, 0, 0]) * (p[:, 1, 1] - p[:, 0, 1]))
            powers = [float(np.sum(np.array(h[n]).ravel() * area)) for n in joules]
            print("integral of joule_heat per output:", ["%.9g" % v for v in powers])
            check(any(abs(v - 1.5) < 1.5e-9 for v in powers), "sum q A = P at the end of heating")
            # width_above_flow_onset against the P1 field of fields.h5 at the end of heating,
            # crossed here independently (bisection on the line x = 0 through the strip):
            # it must agree to 1e-9 m, i.e. not be a multiple of a sampling step
            step = min(h["steps"].values(), key=lambda g: abs(g.attrs["time"] - 30.0))
            T = np.array(step["node"]["temperature"])
            tflow = 165.0 + 273.15

            def p1(y):
                a, b, c = p[:, 0, :2], p[:, 1, :2], p[:, 2, :2]
                d = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1])
                l1 = ((0 - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (y - a[:, 1])) / d
                l2 = ((b[:, 0] - a[:, 0]) * (y - a[:, 1]) - (0 - a[:, 0]) * (b[:, 1] - a[:, 1])) / d
                k = np.nonzero((l1 >= -1e-9) & (l2 >= -1e-9) & (l1 + l2 <= 1 + 1e-9))[0][0]
                v = tri[k]
                return (1 - l1[k] - l2[k]) * T[v[0]] + l1[k] * T[v[1]] + l2[k] * T[v[2]]

            width = 0.0
            for sgn in (1, -1):
                lo, hi = 0.0, 0.02
                for _ in range(60):
                    mid = 0.5 * (lo + hi)
                    lo, hi = (mid, hi) if p1(sgn * mid) >= tflow else (lo, mid)
                width += 0.5 * (lo + hi)
            got = heat["strip"]["width_above_flow_onset"]["value"]
            print("width above the flow onset: summary %.9g m, P1 field crossed here %.9g m" % (got, width))
            check(abs(got - width) < 1e-9, "width_above_flow_onset is the P1 field's crossing")
    # heat-up and cool-down times come from root finding, not from the samples: the same
    # with 3 s and 0.1 s output intervals
    times = []
    for oi in ("3 s", "0.1 s"):
        r = subprocess.run([R2I2, "-q", "run", case, "--set", "mesh.size_min=0.6 mm", "--set",
                            "solver.output_interval=" + oi], capture_output=True, text=True)
        check(r.returncode == 0, "output_interval %s: exit status %d: %s" % (oi, r.returncode, r.stderr))
        e = json.load(open(os.path.join(res, "summary.json")))
        times.append((e["stages"]["heat"]["electrothermal"]["heat_up_time"]["value"],
                      e["stages"]["cool"]["electrothermal"]["cool_down_time"]["value"]))
        steps = [e["stages"][n]["electrothermal"]["steps"] for n in ("heat", "cool")]
        check(sum(steps) == e["electrothermal"]["solver"]["steps"], "steps per stage add up to the total")
    print("heat-up, cool-down with 3 s / 0.1 s samples:", times)
    check(abs(times[0][0] - times[1][0]) < 1e-6 and abs(times[0][1] - times[1][1]) < 1e-6,
          "crossing times do not depend on the sampling")

    # P2 heat elements through the whole run (fields, CSV, trace profile, summary): the
    # input is still P t, the balance closes, the peak is within 1 K of the P1 run at 0.6 mm
    p1_peak = d["stages"]["heat"]["electrothermal"]["peak_temperature"]["value"]
    r = subprocess.run([R2I2, "-q", "run", case, "--set", "mesh.size_min=1 mm", "--set",
                        "solver.electrothermal.order=2"], capture_output=True, text=True)
    check(r.returncode == 0, "order 2: exit status %d: %s" % (r.returncode, r.stderr))
    e2 = json.load(open(os.path.join(res, "summary.json")))
    en = e2["electrothermal"]["energy"]
    p2_peak = e2["stages"]["heat"]["electrothermal"]["peak_temperature"]["value"]
    print("order 2: energy in %.9g J, balance %.3g, peak %.3f K (P1 at 0.6 mm %.3f K)" % (
        en["input"]["value"], en["balance_error"]["value"], p2_peak, p1_peak))
    check(abs(en["input"]["value"] - 45.0) < 1e-6 and abs(en["balance_error"]["value"]) < 5e-3, "order 2: energy")
    check(abs(p2_peak - p1_peak) < 1.0, "order 2: the peak agrees with P1")
    r = subprocess.run([R2I2, "-q", "run", case, "--set", "solver.electrothermal.order=2", "--set",
                        "solver.electrothermal.fidelity=layered"], capture_output=True, text=True)
    check(r.returncode != 0 and "'sheet' fidelity only" in r.stderr, "order 2 with layered is refused")

    # natural convection on both faces: the resolved correlation is echoed in run.log
    # (L = A/P = 3600 mm^2 / 240 mm = 15 mm), the air tables in resolved.yaml, and the
    # energy balance still closes
    r = subprocess.run([R2I2, "-q", "run", case, "--set", "mesh.size_min=0.6 mm", "--set",
                        "solver.electrothermal.convection=natural"], capture_output=True, text=True)
    check(r.returncode == 0, "natural: r2i2 run exit status %d: %s" % (r.returncode, r.stderr))
    d = json.load(open(os.path.join(res, "summary.json")))
    bal = d["electrothermal"]["energy"]["balance_error"]["value"]
    print("natural convection: balance error %.3g" % bal)
    check(abs(bal) < 5e-3, "natural: energy balance")
    log = open(os.path.join(res, "run.log")).read()
    for face, c in (("top", "0.54"), ("bottom", "0.27")):
        check("%s face: natural convection, Nu = %s Ra^(1/4)" % (face, c) in log, "natural: %s face echoed" % face)
    check("L = A/P = 15 mm" in log, "natural: characteristic length echoed")
    check("air_conductivity" in open(os.path.join(res, "resolved.yaml")).read(), "natural: air tables resolved")
finally:
    shutil.rmtree(tmp, ignore_errors=True)
print("test_et_case:", "all checks passed" if failures == 0 else "%d check(s) failed" % failures)
sys.exit(1 if failures else 0)
