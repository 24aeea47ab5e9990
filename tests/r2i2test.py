"""Shared helpers of r2i2's scripted tests (run with Debian's /usr/bin/python3): the
paths ctest passes in, a check that counts failures, a small valid case to break one key
at a time, and the closing line and status."""
import os
import shutil
import subprocess
import sys
import tempfile

R2I2 = os.environ["R2I2_BINARY"]
SRC = os.environ["R2I2_SOURCE_DIR"]
_failures = [0]


def check(cond, what):
    """Print ok/FAIL and the description; count a failure."""
    print("ok  " if cond else "FAIL", what)
    _failures[0] += 0 if cond else 1
    return cond


def copy_case(name, prefix="r2i2-test-"):
    """A fresh copy of cases/NAME (its inputs) in a temporary folder: (folder, case directory)."""
    tmp = tempfile.mkdtemp(prefix=prefix)
    case = os.path.join(tmp, name)
    # without what runs left in the source tree (a developer's results/ or mesh/)
    shutil.copytree(os.path.join(SRC, "cases", name), case,
                    ignore=shutil.ignore_patterns("results", "results.*", "mesh"))
    return tmp, case


def summary_leaves(d, prefix=""):
    """summary.json flattened: dotted key -> its leaf (a {value, unit} pair, a string, a bool, a list)."""
    out = {}
    for k, v in d.items():
        p = prefix + k
        if isinstance(v, dict) and not ("value" in v and "unit" in v):
            out.update(summary_leaves(v, p + "."))
        else:
            out[p] = v
    return out


_STRIP_CASE = """\
schema: 1
name: t
geometry:
  units: mm
  outline:
    shape: rectangle
    size: [60, 40]
    seal_width: 4 mm
  heaters:
    - name: strip
      side: top
      shape: strip
      from: [-15, 0]
      to: [15, 0]
      width: 4 mm
      electrodes:
        - {name: a, segment: [[-15, -2], [-15, 2]]}
        - {name: b, segment: [[15, -2], [15, 2]]}
mesh:
  size_max: 4 mm
  size_min: 1 mm
%sstages:
  - name: heat
    pressure: -80 kPa
    heaters: {strip: 2 W}
    duration: 30 s
"""


def strip_case(mesh_extra=""):
    """A small valid case.yaml: a 60 x 40 mm device, one 30 x 4 mm strip heater at 2 W
    under vacuum for 30 s, a 4 / 1 mm mesh; mesh_extra: more lines of its mesh map."""
    return _STRIP_CASE % mesh_extra


def write_case(tmp, name, text):
    """tmp/name/case.yaml holding text: the case directory."""
    d = os.path.join(tmp, name)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "case.yaml"), "w") as f:
        f.write(text)
    return d


def run_r2i2(*args, timeout=120):
    """r2i2 with args: (exit status, stdout and stderr together)."""
    p = subprocess.run([R2I2, *args], capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout + p.stderr


def finish(tmp=None):
    """Remove the temporary folder, print 'N failed' and exit non-zero on failures."""
    if tmp:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"{_failures[0]} failed")
    sys.exit(1 if _failures[0] else 0)
