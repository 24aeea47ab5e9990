"""The quasi-static solver through the scene: `r2i2 run` on the long pillow
(tests/membrane/data/pillow, 100 x 20 mm, 10 kPa) with solver.membrane.method explicit
and quasistatic. Checks what the scene adds to test_membrane_newton: summary.json names
the method per stage and at the top, the quasi-static stage converged to a stable
minimum (lowest Hessian eigenvalue > 0) and its volume is the explicit one's within
0.5 % (the explicit rest state at residual_tol 1e-4 against Newton's 1e-8; test_newton
measures 0.002-0.03 % on its problems); the explicit rest state is certified too
(solver.membrane.certify); a vacuum stage asked of the quasi-static method is run by the
explicit solver and run.log says why."""
import json
import os
import shutil
import subprocess
import sys
import tempfile

src = os.environ["R2I2_SOURCE_DIR"]
exe = os.environ["R2I2_BINARY"]
fails = []


def check(cond, what):
    if not cond:
        fails.append(what)
        print("FAIL:", what, file=sys.stderr)


def run(tmp, name, *sets):
    case = os.path.join(tmp, name)
    shutil.copytree(os.path.join(src, "tests/membrane/data/pillow"), case)
    args = [exe, "-q", "run", case]
    for s in sets:
        args += ["--set", s]
    r = subprocess.run(args, capture_output=True, text=True)
    check(r.returncode == 0, f"{name}: r2i2 run exits 0: {r.stderr}")
    d = json.load(open(os.path.join(case, "results/summary.json")))
    return d, open(os.path.join(case, "results/run.log")).read()


with tempfile.TemporaryDirectory() as tmp:
    ex, _ = run(tmp, "explicit")
    qs, log = run(tmp, "quasistatic", "solver.membrane.method=quasistatic")
    me, mq = ex["membrane"], qs["membrane"]
    sq = qs["stages"]["inflate"]["membrane"]
    se = ex["stages"]["inflate"]["membrane"]
    check(me["method"] == "explicit" and mq["method"] == "quasistatic", "top-level method names")
    check(sq["method"] == "quasistatic", "stage method")
    check(mq["converged"] is True and sq["converged"] is True, "quasi-static converged")
    check(sq["stable"] is True and sq["lowest_eigenvalue"]["value"] > 0, f"stable minimum: {sq.get('lowest_eigenvalue')}")
    check(se["stable"] is True and se["lowest_eigenvalue"]["value"] > 0, "explicit rest state certified stable")
    ve, vq = me["volume"]["value"], mq["volume"]["value"]
    print("volume explicit %.7e m^3, quasi-static %.7e m^3 (%+.4f %%); lowest eigenvalues %.4g / %.4g N/m; %d load steps, "
          "%d Newton iterations" % (ve, vq, 100 * (vq - ve) / ve, se["lowest_eigenvalue"]["value"],
                                    sq["lowest_eigenvalue"]["value"], sq["load_steps"], sq["newton_iterations"]))
    check(abs(vq - ve) <= 0.005 * ve, "volumes agree within 0.5 %")
    check("stable minimum" in log, "run.log states the certificate")
    # a stage under vacuum: the quasi-static method hands it to the explicit solver, saying why
    vac, vlog = run(tmp, "vacuum", "solver.membrane.method=quasistatic", "stages[0].pressure=-20 kPa")
    check(vac["stages"]["inflate"]["membrane"]["method"] == "explicit", "vacuum stage run explicitly")
    check("is solved by the explicit solver although solver.membrane.method is quasistatic" in vlog,
          "run.log says why the explicit solver took the stage")
sys.exit(1 if fails else 0)
