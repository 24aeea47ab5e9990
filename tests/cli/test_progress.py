#!/usr/bin/python3
"""Live progress: on a terminal, one line per stage redrawn from inside the stage (the
simulated time before the stage's end, the wall time), each frame cleared before any
other text, so no log line runs into it; not on a terminal, no control characters and
one line per stage. Run on heat-strip-30x4 (two 30 s electrothermal stages) through a
pseudo-terminal: the frames show the hottest temperature; and on the membrane tests'
pillow, whose frames show the relaxation's residual."""
import os
import pty
import re
import subprocess
import sys

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, check, copy_case, finish  # noqa: E402

tmp, case = copy_case("heat-strip-30x4", "r2i2-progress-")
args = [R2I2, "run", case, "--set", "mesh.size_min=0.5 mm"]

def run_on_tty(argv):
    """Run argv with stderr on a pseudo-terminal: (exit status, what the terminal got)."""
    master, slave = pty.openpty()
    p = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=slave, stdin=subprocess.DEVNULL)
    os.close(slave)
    chunks = []
    while True:
        try:
            data = os.read(master, 65536)
        except OSError:  # EIO: the other end closed
            break
        if not data:
            break
        chunks.append(data)
    p.wait(timeout=120)
    os.close(master)
    return p.returncode, b"".join(chunks).decode(errors="replace")


rc, tty = run_on_tty(args)
check(rc == 0, f"the run on a terminal exits 0 ({rc})")
frames = re.findall(r"\r\x1b\[Kr2i2: stage (\d)/2 '(\w+)'  t ([0-9.e+-]+) / 30 s  wall [0-9.]+ s", tty)
check(any(float(t) < 30 for _, _, t in frames),
      f"a frame from inside a stage, before its end ({frames[:4]})")
check({name for _, name, _ in frames} == {"heat", "cool"}, f"frames for both stages ({sorted({n for _, n, _ in frames})})")
# a frame is never ended by a newline: whatever comes next starts after a clear
pieces = tty.split("\r")
check(not any("  wall " in s and "\n" in s.split("  wall ", 1)[1].split("s", 1)[1] for s in pieces
              if s.startswith("\x1b[Kr2i2: stage ") and "/2 '" in s),
      "no text runs into a live frame (each is cleared first)")
check(re.search(r"r2i2: stage 'heat': simulated \(simulated 30 s, wall", tty) is not None, "the stage's end line")
# the physics' own measure in the line: the hottest temperature of the electrothermal stages
tmax = [float(v) for v in re.findall(r"\r\x1b\[Kr2i2: stage \d/2 '\w+'[^\r]*  T_max ([0-9.]+) K", tty)]
check(len(tmax) > 0 and all(293 <= v < 1000 for v in tmax), f"frames show T_max in K ({tmax[:4]})")

# a membrane stage shows its residual (the pillow of the membrane tests)
pil = os.path.join(tmp, "pillow")
import shutil  # noqa: E402
shutil.copytree(os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests/membrane/data/pillow"), pil)
rc, tty = run_on_tty([R2I2, "run", pil, "--set", "solver.membrane.ramp_time=20 ms"])
res = re.findall(r"\r\x1b\[Kr2i2: stage 1/1 'inflate'[^\r]*  residual ([0-9.e+-]+)", tty)
check(rc == 0 and len(res) > 0, f"a membrane frame shows the residual ({res[:3]})")

# not a terminal: no control characters, one line per stage
q = subprocess.run(args, capture_output=True, text=True, timeout=120)
check(q.returncode == 0, f"the run without a terminal exits 0 ({q.returncode})")
check("\x1b" not in q.stderr and "\r" not in q.stderr, "no control characters without a terminal")
check(len(re.findall(r"^r2i2: stage '(heat|cool)': simulated", q.stderr, re.M)) == 2, "one line per stage")
finish(tmp)
