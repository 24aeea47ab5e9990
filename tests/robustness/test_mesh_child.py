#!/usr/bin/python3
"""The meshing child process (gmsh runs in a fork so that a signal can stop it):
- when gmsh ends that process (it aborts on some layouts), the run says so, as the
  library error it is, exit 70 (not "a damaged checkpoint", exit 65);
- when the parent is killed outright (SIGKILL), the child dies with it;
- neither touches a run's results/.
The mesh is fine enough (~75k triangles, a few seconds) to be caught while meshing."""
import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, check, copy_case, finish  # noqa: E402

FINE = ["--set", "mesh.size_min=0.15 mm", "--set", "mesh.size_max=0.6 mm", "--no-progress"]


def children(pid):
    try:
        with open(f"/proc/{pid}/task/{pid}/children") as f:
            return [int(c) for c in f.read().split()]
    except OSError:
        return []


def alive(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split(")")[-1].split()[0] != "Z"
    except OSError:
        return False


def start_mesh(case):
    """r2i2 mesh on the fine mesh, and its meshing child once it exists (None if not seen)."""
    p = subprocess.Popen([R2I2, "mesh", case] + FINE, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    t0 = time.time()
    while time.time() - t0 < 20 and p.poll() is None:
        kids = children(p.pid)
        if kids:
            time.sleep(0.3)  # inside gmsh by now
            return p, kids[0]
        time.sleep(0.01)
    return p, None


tmp, case = copy_case("bend-diamond-28x28", "r2i2-meshchild-")
results = os.path.join(case, "results")
os.makedirs(results)
with open(os.path.join(results, "summary.json"), "w") as f:
    f.write('{"complete": true}\n')

def next_child(p, old, timeout=20):
    """The meshing child started after `old` died (the retry), or None."""
    t0 = time.time()
    while time.time() - t0 < timeout and p.poll() is None:
        kids = [k for k in children(p.pid) if k != old]
        if kids:
            time.sleep(0.3)
            return kids[0]
        time.sleep(0.01)
    return None


# gmsh dies in the child with Frontal-Delaunay: the run tries Delaunay in a new child,
# which meshes
p, kid = start_mesh(case)
check(kid is not None, "the meshing child was seen")
if kid:
    os.kill(kid, signal.SIGABRT)
out, err = p.communicate(timeout=60)
check(p.returncode == 0, f"after the first mesher died, the Delaunay retry meshed ({p.returncode}: {err[-300:]})")
check("gmsh failed to mesh the layout with Frontal-Delaunay: the meshing process was killed by signal 6" in err
      and "trying gmsh's Delaunay algorithm" in err, "the warning says what failed and what is tried")
check("Delaunay, size" in open(os.path.join(case, "mesh", "run.log")).read(), "run.log says Delaunay meshed")

# both die: a mesher failure, exit 70, with what happened
p, kid = start_mesh(case)
check(kid is not None, "the meshing child was seen")
if kid:
    os.kill(kid, signal.SIGABRT)
    kid2 = next_child(p, kid)
    check(kid2 is not None, "the retry's child was seen")
    if kid2:
        os.kill(kid2, signal.SIGABRT)
out, err = p.communicate(timeout=60)
check(p.returncode == 70, f"a dead mesher exits 70 ({p.returncode})")
check("gmsh failed to mesh the layout with Delaunay: the meshing process was killed by signal 6" in err,
      f"the message says gmsh failed: {err.strip()[-300:]}")
check("checkpoint" not in err and "damaged" not in err, "no word of a damaged checkpoint")
check(open(os.path.join(results, "summary.json")).read() == '{"complete": true}\n', "results/ untouched")
check(os.path.exists(os.path.join(case, "mesh.failed", "INCOMPLETE")), "the failed mesh kept in mesh.failed/")

# the parent killed outright: the child follows within a second (meshing on would take ~2.5 s more)
p, kid = start_mesh(case)
check(kid is not None, "the meshing child was seen again")
if kid:
    os.kill(p.pid, signal.SIGKILL)
    p.wait(timeout=10)
    t0 = time.time()
    while alive(kid) and time.time() - t0 < 1:
        time.sleep(0.02)
    check(not alive(kid), f"the meshing child died with its parent ({time.time() - t0:.2f} s)")
    if alive(kid):
        os.kill(kid, signal.SIGKILL)
p.communicate()
check(open(os.path.join(results, "summary.json")).read() == '{"complete": true}\n', "results/ still untouched")

# limits.max_wall_time binds meshing too: gmsh is stopped at the limit, exit 75, and the
# message says what to change (the schedule is one stage of nothing, so no up-front
# estimate of explicit steps refuses the run first)
path = os.path.join(case, "case.yaml")
text = open(path).read()
open(path, "w").write(text[:text.index("\nstages:")] + "\nstages:\n  - name: rest\n    duration: 1 s\n")
t0 = time.time()
q = subprocess.run([R2I2, "run", case, *FINE, "--set", "limits.max_wall_time=0.5 s"], capture_output=True,
                   text=True, timeout=60)
dt = time.time() - t0
check(q.returncode == 75, f"meshing past limits.max_wall_time exits 75 ({q.returncode}: {q.stderr.strip()[-300:]})")
check("meshing was stopped after" in q.stderr and "limits.max_wall_time = 0.5 s" in q.stderr,
      "the message names the limit")
check(dt < 2.0, f"stopped at the limit ({dt:.2f} s; the mesh alone takes ~2.5 s)")
check(open(os.path.join(results, "summary.json")).read() == '{"complete": true}\n', "results/ untouched by it")
finish(tmp)
