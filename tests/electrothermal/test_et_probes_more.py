#!/usr/bin/python3
"""Named probes with quadratic elements and across a restart, through `r2i2 run`.

1. order 2: the fin of test_et_fin (a 2 mm heater strip across a 20 x 4 mm sheet, 0.0137 W,
   tcr 0, h 10 + 10 W/m^2K, no radiation, insulated edges; G = 2 k h) at steady state
   (`until: steady`) on a uniform 0.4 mm mesh. Probes between the nodes read the model's
   quadratic field, so they must match the exact fin solution
     inside  theta = q/H + A cosh(m x),  outside theta = B cosh(m (X - |x|)),  m = sqrt(H/G)
   to the P2 error (test_et_fin: 8.2e-6 of the peak at the nodes at 0.4 mm; limit 4e-5
   of the peak between them). With order 1 the same probes interpolate linearly: the
   error is h^2 theta'' / 8 ~ 5e-3 of the peak, which must be at least 20x larger (the
   check that the probes do read the quadratic field).
2. Restart, order 1 and 2: a three-stage heat-strip case with probes (heat 3 s, cool 2 s, heat 20 s)
   stopped by SIGTERM once its second stage has ended continues with --restart at the
   start of the third: probes.csv is byte-identical and every probe number of summary.json
   bit-identical to the run never stopped (the checkpoint carries the probes' stage ends
   and maxima and the CSV offset)."""
import csv
import json
import math
import os
import shutil
import signal
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from r2i2test import R2I2, check, copy_case, finish, write_case  # noqa: E402
import tempfile  # noqa: E402

FIN = """\
schema: 1
name: fin-probes
geometry:
  units: mm
  outline: {shape: rectangle, size: [20, 4], seal_width: 0.5 mm}
  heaters:
    - name: strip
      side: top
      shape: strip
      from: [0, -2]
      to: [0, 2]
      width: 2 mm
      electrodes:
        - {name: s, segment: [[-1, -2], [1, -2]]}
        - {name: n, segment: [[-1, 2], [1, 2]]}
materials:
  overrides:
    heater: {tcr: 0 1/K, sheet_conductance: 0 W/K, emissivity: 0}
    sheet: {emissivity: 0}
    environment: {convection_edge: 0 W/m^2/K}
mesh: {size_max: 0.4 mm, size_min: 0.4 mm}
probes: {a: [0.13, 0.31], b: [0.87, -0.52], c: [1.63, 0.07], d: [3.21, 1.17], e: [6.45, -0.93]}
stages:
  - {name: steady, pressure: -80 kPa, heaters: {strip: 0.0137 W}, until: steady, duration: 1 s}
outputs: [temperature]
"""


def fin_exact(x_mm):
    """theta(x) of the finite-width fin, K (test_et_fin's formula, cards' values)."""
    k, h, H = 0.25, 0.15e-3, 10.0 + 10.0
    G = 2 * k * h
    w, X, q = 2e-3, 10e-3, 0.0137 / (4e-3 * 2e-3)
    m, a = math.sqrt(H / G), w / 2
    c1, s1, c2, s2 = math.cosh(m * a), G * m * math.sinh(m * a), math.cosh(m * (X - a)), G * m * math.sinh(m * (X - a))
    A = -(q / H) / (c1 + s1 * c2 / s2)
    B = -A * s1 / s2
    x = abs(x_mm) * 1e-3
    return (q / H + A * math.cosh(m * x) if x < a else B * math.cosh(m * (X - x))), q / H + A


def fin_errors(tmp, order):
    case = write_case(tmp, "fin%d" % order, FIN)
    r = subprocess.run([R2I2, "-q", "run", case, "--no-progress", "--set", "solver.electrothermal.order=%d" % order],
                       capture_output=True, text=True, timeout=300)
    check(r.returncode == 0, "fin, order %d: exit %d %s" % (order, r.returncode, r.stderr.strip()))
    d = json.load(open(os.path.join(case, "results", "summary.json")))
    pr = d["stages"]["steady"]["electrothermal"]["probes"]
    ta = 296.15
    worst, peak = 0.0, fin_exact(0)[1]
    for name, (x, y) in {"a": (0.13, 0.31), "b": (0.87, -0.52), "c": (1.63, 0.07), "d": (3.21, 1.17),
                         "e": (6.45, -0.93)}.items():
        got = pr[name]["temperature"]["value"] - ta
        want = fin_exact(x)[0]
        worst = max(worst, abs(got - want) / peak)
        print("order %d, probe %s at x = %5.2f mm: %.6f K, exact %.6f K, error %.2e of the peak" % (
            order, name, x, got, want, (got - want) / peak))
    return worst


tmp = tempfile.mkdtemp(prefix="r2i2-et-probes-more-")
extra = []  # the copied cases' folders
try:
    # ---- 1. order 2 ----
    e2, e1 = fin_errors(tmp, 2), fin_errors(tmp, 1)
    print("worst probe error: P2 %.2e, P1 %.2e of the peak (ratio %.0f)" % (e2, e1, e1 / e2))
    check(e2 < 4e-5, "order-2 probes follow the fin solution between the nodes")
    check(e1 > 20 * e2, "order-1 probes interpolate linearly (at least 20x the P2 error)")

    # ---- 2. restart with probes, P1 and P2 (whose checkpoint holds the quadratic Joule weights) ----
    for order in (1, 2):
        ctmp, case = copy_case("heat-strip-30x4", "r2i2-et-probes-restart-")
        extra.append(ctmp)
        sets = ["--set", "mesh.size_min=0.6 mm", "--set", "probes={centre: [0, 0], edge: [2 mm, 0], far: [-20, 20]}",
                "--set", "stages=[{name: heat, pressure: -80 kPa, heaters: {strip: 1.5 W}, duration: 3 s},"
                         " {name: cool, pressure: -80 kPa, duration: 2 s},"
                         " {name: again, pressure: -80 kPa, heaters: {strip: 1.5 W}, duration: 20 s}]",
                "--set", "solver.output_interval=0.05 s", "--set", "solver.electrothermal.order=%d" % order]
        r = subprocess.run([R2I2, "-q", "run", case, "--no-progress", *sets], capture_output=True, text=True, timeout=300)
        check(r.returncode == 0, "P%d restart reference: exit %d %s" % (order, r.returncode, r.stderr.strip()))
        res = os.path.join(case, "results")
        want = json.load(open(os.path.join(res, "summary.json")))
        want_csv = open(os.path.join(res, "probes.csv"), "rb").read()
        p = subprocess.Popen([R2I2, "run", case, "--no-progress", *sets], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True)
        for line in p.stderr:  # one line per stage when stderr is not a terminal
            if "stage 'cool'" in line and "simulated" in line:
                p.send_signal(signal.SIGTERM)
                break
        p.communicate(timeout=120)
        check(p.returncode == 130, "SIGTERM after stage 'cool': exit %d" % p.returncode)
        r = subprocess.run([R2I2, "-q", "run", case, "--no-progress", "--restart", *sets], capture_output=True, text=True,
                           timeout=300)
        check(r.returncode == 0, "restart: exit %d %s" % (r.returncode, r.stderr.strip()))
        log = open(os.path.join(res, "run.log")).read()
        check("restart: continuing at the start of stage 'again'" in log, "restarted at the start of the third stage")
        got = json.load(open(os.path.join(res, "summary.json")))
        n = 0
        for st in ("heat", "cool", "again"):
            for name in ("centre", "edge", "far"):
                for key in ("temperature", "temperature_max"):
                    a = want["stages"][st]["electrothermal"]["probes"][name][key]["value"]
                    b = got["stages"][st]["electrothermal"]["probes"][name][key]["value"]
                    n += 1
                    check(a == b, "P%d %s %s %s: %.17g after the restart, %.17g uninterrupted" % (order, st, name, key, b, a))
        got_csv = open(os.path.join(res, "probes.csv"), "rb").read()
        rows = list(csv.reader(open(os.path.join(res, "probes.csv"))))
        print("P%d restart: %d probe numbers compared; probes.csv %d rows, %d bytes" % (order, n, len(rows), len(got_csv)))
        check(got_csv == want_csv, "P%d: probes.csv is byte-identical after the restart" % order)
except Exception as e:  # a failure to read the results is a failure, not a silent exit
    import traceback
    traceback.print_exc()
    check(False, "the test ran to its end: %r" % e)
finally:
    for d in extra:
        shutil.rmtree(d, ignore_errors=True)
    finish(tmp)
