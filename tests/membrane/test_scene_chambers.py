"""Chambers through `r2i2 run` (tests/membrane/data/twin-pillow): two pillows split by a
pre-patterned seal band, `solver.membrane.chambers: inlet`, the inlet at the left end.
Checks what the scene adds to test_membrane_chambers: summary.json has two chambers; the
one fed (at 10 kPa) is the left one (all its cells at x < 0 in the `chamber` field) and
its volume, recomputed from fields.h5 (sum of x0.(x1 x x2)/6 over its triangles of both
sheets, bottom reversed), equals the summary's to 1e-9; the other is an empty pocket
(volume 0, pressure -p_atm, its sheets' displacements equal at every node to 1e-15); the
chamber volumes add up to membrane.volume; the energy balance holds within 1 %."""
import json
import os
import subprocess
import sys
import tempfile
import shutil

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, SRC, check, finish  # noqa: E402

import h5py  # noqa: E402
import numpy as np  # noqa: E402

tmp = tempfile.mkdtemp(prefix="r2i2-test-")
case = os.path.join(tmp, "twin-pillow")
shutil.copytree(os.path.join(SRC, "tests/membrane/data/twin-pillow"), case)
r = subprocess.run([R2I2, "-q", "run", case, "--no-progress"], capture_output=True, text=True)
check(r.returncode == 0, "r2i2 run exits 0 " + r.stderr[-300:])
m = json.load(open(os.path.join(case, "results/summary.json")))["membrane"]
ch = m["chambers"]
vol = ch["volume"]["value"]
pres = ch["pressure"]["value"]
iso = ch["isolated"]["value"]
check(ch["count"] == 2 and sorted(iso) == [0, 1], "two chambers, one isolated")
fed, pocket = iso.index(0), iso.index(1)
f = h5py.File(os.path.join(case, "results/fields.h5"), "r")
X = f["mesh/coordinates"][:]
T = f["mesh/topology"][:].astype(int)
last = f["steps/%d" % (len(f["steps"]) - 1)]
cell = np.asarray(last["cell/chamber"][:]).ravel().astype(int)
top = X[:, :3] if X.shape[1] == 3 else np.column_stack([X[:, 0], X[:, 1], np.zeros(len(X))])
ref = top.copy()
top = ref + last["node/displacement_top"][:]
bot = ref + last["node/displacement_bottom"][:]
cx = ref[T].mean(axis=1)[:, 0]
check(np.all(cx[cell == fed] < 0) and np.all(cx[cell == pocket] > 0), "the inlet feeds the left pillow")
t = T[cell == fed]
v = (np.einsum("ij,ij->i", top[t[:, 0]], np.cross(top[t[:, 1]], top[t[:, 2]])) +
     np.einsum("ij,ij->i", bot[t[:, 0]], np.cross(bot[t[:, 2]], bot[t[:, 1]]))).sum() / 6
print("fed chamber: %.6g Pa, V %.10e m^3 (from fields %.10e); pocket: %.6g Pa, V %g; balance %.3g"
      % (pres[fed], vol[fed], v, pres[pocket], vol[pocket], m["energy"]["balance_error"]["value"]))
check(abs(pres[fed] - 10000) < 1e-9 and vol[fed] > 0, "fed chamber at 10 kPa, inflated")
check(abs(v / vol[fed] - 1) < 1e-9, "fed chamber volume = chamber sum on the written sheets")
check(vol[pocket] == 0 and abs(pres[pocket] + 101325) < 1e-9, "pocket: volume 0 at -p_atm")
nodes = np.unique(T[cell == pocket])
gap = np.abs(last["node/displacement_top"][:][nodes] - last["node/displacement_bottom"][:][nodes]).max()
check(gap < 1e-15, "pocket sheets together (max difference %.3g m)" % gap)
check(abs(sum(vol) - m["volume"]["value"]) <= 1e-12 * m["volume"]["value"], "chamber volumes add up")
check(abs(m["energy"]["balance_error"]["value"]) < 0.01, "energy balance within 1 %")
finish(tmp)
