"""The mesh cache of sweeps and studies (scene/meshcache.h): points of one layout and mesh
options mesh it once, and their results are the same bits as runs that meshed for
themselves; a damaged cache file is a miss (the point meshes again), never a wrong mesh or
a crash; other mesh options get their own file."""
import glob
import json
import os
import sys

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import check, copy_case, finish, run_r2i2  # noqa: E402

tmp, case = copy_case("heat-strip-30x4", "r2i2-meshcache-")
cache = os.path.join(case, "sweep", "mesh-cache")
POWERS = "stages[0].heaters.strip=1 W,2 W"


def numbers(d, prefix=""):
    """Every number of a summary, by its key, without the wall and CPU times."""
    out = {}
    for k, v in d.items():
        key = prefix + k
        if isinstance(v, dict) and "value" in v:
            if isinstance(v["value"], (int, float)) and "wall" not in key and "cpu" not in key:
                out[key] = v["value"]
        elif isinstance(v, (int, float)) and not isinstance(v, bool):
            out[key] = v
        elif isinstance(v, dict):
            out.update(numbers(v, key + "."))
    return out


def point(k):
    with open(os.path.join(case, "sweep", "%03d" % k, "results", "summary.json")) as f:
        s = json.load(f)
    with open(os.path.join(case, "sweep", "%03d" % k, "results", "run.log")) as f:
        return s, f.read()


# 1. two points of one layout: the first meshes and keeps the mesh, the second takes it
code, out = run_r2i2("sweep", case, "--param", POWERS, "--jobs", "1", timeout=300)
check(code == 0, "sweep exits 0 " + ("" if code == 0 else out[-400:]))
files = glob.glob(os.path.join(cache, "mesh-*.r2m"))
check(len(files) == 1, "one mesh in the cache for one layout (%d)" % len(files))
(s0, log0), (s1, log1) = point(0), point(1)
check("from the mesh cache" not in log0, "the first point meshes")
check("from the mesh cache" in log1, "the second point takes the cached mesh")
check(s0["mesh"]["nodes"] == s1["mesh"]["nodes"] and s0["mesh"]["triangles"] == s1["mesh"]["triangles"],
      "the same mesh in both points")

# 2. the cached point's results are the bits of a run that meshed for itself
code, out = run_r2i2("run", case, "-q", "--set", "stages[0].heaters.strip=2 W")
check(code == 0, "the plain run exits 0")
with open(os.path.join(case, "results", "summary.json")) as f:
    plain = numbers(json.load(f))
cached = numbers(s1)
same = [k for k in plain if k in cached and plain[k] == cached[k]]
check(len(plain) > 20 and len(same) == len(plain),
      "every number of the cached point equals the plain run's (%d of %d)" % (len(same), len(plain)))

# 3. a damaged file is a miss: truncated, then with indices overwritten
size = os.path.getsize(files[0])
for how in ("truncated", "overwritten"):
    with open(files[0], "r+b") as f:
        if how == "truncated":
            f.truncate(size // 2)
        else:
            f.seek(size - 64)
            f.write(b"\xff" * 64)
    code, out = run_r2i2("sweep", case, "--param", POWERS, "--jobs", "1", "--force", timeout=300)
    s0b, log0b = point(0)
    check(code == 0 and "from the mesh cache" not in log0b,
          "a %s cache file: the point meshes again and runs (exit %d)" % (how, code))
    check(numbers(s0b) == numbers(s0), "a %s cache file: the same results" % how)
    check(os.path.getsize(files[0]) == size, "a %s cache file: replaced by the good one" % how)

# 4. other mesh options: another file
code, out = run_r2i2("sweep", case, "--param", "mesh.size_min=1 mm", "--jobs", "1", timeout=300)
check(code == 0, "a sweep with another size_min exits 0")
check(len(glob.glob(os.path.join(cache, "mesh-*.r2m"))) == 2, "another mesh option: a second cache file")

finish(tmp)
