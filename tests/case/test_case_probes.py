#!/usr/bin/python3
"""`probes` and `initial_temperature` in case.yaml (`r2i2 check`): the resolved SI echo in
resolved.yaml (bare numbers in geometry.units, values with their own unit), and every bad
input with its exit status 65 and a message naming the file and line, the key, the value as
written and what was expected."""
import os
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from r2i2test import check, finish, run_r2i2, strip_case, write_case  # noqa: E402

GOOD = strip_case()

tmp = tempfile.mkdtemp(prefix="r2i2-case-probes-")


def check_case(tail, name):
    d = write_case(tmp, name, GOOD + tail)
    rc, out = run_r2i2("-q", "check", d)
    return rc, out, d


rc, out, d = check_case("initial_temperature: 40 degC\nprobes: {centre: [0, 0], edge: [14 mm, 0.5 cm], corner: [30, 20]}\n", "good")
check(rc == 0, "a good case is accepted (exit %d%s)" % (rc, "" if rc == 0 else ": " + out.strip()[-300:]))
res = out  # `check` prints the resolved case
check("initial_temperature: 313.15 K" in res, "initial_temperature echoed in SI")
check("edge:\n  - 0.014 m\n  - 0.005 m" in res and "corner:\n  - 0.03 m\n  - 0.02 m" in res,
      "probe points echoed in SI (bare numbers in geometry.units, a unit of its own wins)")

n = GOOD.count("\n")  # the first added line is line n + 1
BAD = [
    ("outside", "probes: {centre: [0, 0], off: [31, 0]}\n", n + 1,
     ["key 'probes.off'", "[31, 0]", "(31, 0) mm lies outside the device outline", "expected a point on the device"]),
    ("scalar", "probes: {centre: 5 mm}\n", n + 1,
     ["key 'probes.centre'", 'value "5 mm" is not a point', "expected [x, y], two lengths", "mm"]),
    ("three", "probes: {centre: [0, 0, 1]}\n", n + 1,
     ["key 'probes.centre'", "value [0, 0, 1] is not a point", "expected [x, y]"]),
    ("map", "probes: {centre: {x: 0, y: 0}}\n", n + 1, ["key 'probes.centre'", "value a map is not a point"]),
    ("list", "probes: [[0, 0]]\n", n + 1, ["key 'probes'", "expected a map"]),
    ("name", "probes: {'a b': [0, 0]}\n", n + 1, ["key 'probes.a b'", "probe name 'a b' is not one word"]),
    ("reused", "probes:\n  centre: [0, 0]\n  centre: [1, 0]\n", n + 3, ["duplicate key 'centre' (first at line %d)" % (n + 2)]),
    ("unit", "probes: {centre: [0 s, 0]}\n", n + 1, ["key 'probes.centre[0]'", '"0 s" is a time, expected a length']),
    ("hot", "initial_temperature: 500 degC\n", n + 1,
     ["key 'initial_temperature'", 'value "500 degC" (773.15 K)', "max_temperature 723.15 K", "nylon-200d-tpu"]),
    ("cold", "initial_temperature: -300 degC\n", n + 1,
     ["key 'initial_temperature'", '"-300 degC" (-26.85 K) is out of range', "expected in (0"]),
    ("bare", "initial_temperature: 40\n", n + 1, ["key 'initial_temperature'", '"40" has no unit', "degC"]),
]
for name, tail, line, parts in BAD:
    rc, out, d = check_case(tail, name)
    where = "%s:%d:" % (os.path.join(d, "case.yaml"), line)
    ok = rc == 65 and where in out and all(p in out for p in parts)
    print("  %s: exit %d: %s" % (name, rc, out.strip().splitlines()[-1] if out.strip() else ""))
    check(ok, "%s: exit 65, names %s and %s" % (name, where, parts))

# probes in a run where no stage runs the electrothermal physics (the heater off): a
# warning says they record nothing, and the run goes on (exit 0)
d = write_case(tmp, "unheated", GOOD + "probes: {centre: [0, 0]}\n")
rc, out = run_r2i2("run", d, "--no-progress", "--set", "stages[0].heaters.strip=off")
check(rc == 0, "probes with no electrothermal stage: the run exits 0 (%d)" % rc)
check("warning: probes: 1 probe ('centre') but no stage runs the electrothermal physics" in out,
      "probes with no electrothermal stage: a warning on stderr names the probe")
check(not os.path.exists(os.path.join(d, "results", "probes.csv")), "probes with no electrothermal stage: no probes.csv")
finish(tmp)
