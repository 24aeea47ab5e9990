#!/usr/bin/python3
"""docs/tutorial.md is a tested document: every `$ r2i2 ...` and `$ python3 -c ...` command
in it is run as written (on a copy of cases/, with build/r2i2 for r2i2), and every output
line it quotes must be in what the command prints now. Wall times are the only numbers
not compared (`wall 0.14 s`, `7.49 s wall`); a line that is `[...]` or starts with `[...`
marks a cut. So a change of behaviour that makes the tutorial wrong fails here.

usage: test_tutorial.py [TUTORIAL.md]"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, SRC, check, finish  # noqa: E402

PY = "/usr/bin/python3"
WALL = [(re.compile(r"wall [0-9.]+ s"), "wall T s"), (re.compile(r"[0-9.]+ s wall"), "T s wall")]


def normal(line):
    line = line.rstrip()
    for pat, rep in WALL:
        line = pat.sub(rep, line)
    return line


def commands(text):
    """(command, [quoted output lines]) for every `$ ` line of the indented blocks."""
    out, cmd, quoted = [], None, []
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        if line.startswith("    $ "):
            if cmd:
                out.append((cmd, quoted))
            cmd, quoted = line[6:], []
            while cmd.endswith("\\"):
                i += 1
                cmd = cmd[:-1] + " " + lines[i].strip()
        elif cmd and line.startswith("    "):
            quoted.append(line[4:])
        elif cmd and line.strip():
            out.append((cmd, quoted))
            cmd, quoted = None, []
        i += 1
    if cmd:
        out.append((cmd, quoted))
    return out


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(SRC, "docs", "tutorial.md")
    text = open(path).read()
    tmp = tempfile.mkdtemp(prefix="r2i2-tutorial-")
    shutil.copytree(os.path.join(SRC, "cases"), os.path.join(tmp, "cases"),
                    ignore=shutil.ignore_patterns("results*", "sweep", "study-*", "mesh", "mesh.*", "inverse"))
    cmds = commands(text)
    check(len(cmds) >= 6, f"{len(cmds)} commands found in {path}")
    for cmd, quoted in cmds:
        if cmd.startswith("r2i2 "):
            argv = ["sh", "-c", R2I2 + cmd[4:]]
        elif cmd.startswith("python3 "):
            argv = ["sh", "-c", PY + cmd[7:]]
        else:
            check(False, f"a command the test cannot run: {cmd}")
            continue
        p = subprocess.run(argv, cwd=tmp, capture_output=True, text=True, timeout=600)
        check(p.returncode == 0, f"`{cmd[:70]}` exits 0 ({p.returncode}: {p.stderr.strip()[-300:]})")
        have = {normal(x) for x in (p.stdout + p.stderr).splitlines()}
        for q in quoted:
            if not q.strip() or q.lstrip().startswith("[..."):
                continue
            check(normal(q) in have, f"`{cmd[:40]}...` prints: {q.strip()[:150]}")
    shutil.rmtree(tmp, ignore_errors=True)
    finish()


main()
