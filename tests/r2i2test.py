"""Shared helpers of r2i2's scripted tests (run with Debian's /usr/bin/python3): the
paths ctest passes in, a check that counts failures, and the closing line and status."""
import os
import shutil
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


def finish(tmp=None):
    """Remove the temporary folder, print 'N failed' and exit non-zero on failures."""
    if tmp:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"{_failures[0]} failed")
    sys.exit(1 if _failures[0] else 0)
