#!/usr/bin/python3
"""Every class of bad input: the exit status and the message (file, line, key, value,
what was expected). Each case starts from a valid case.yaml and breaks one thing."""
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from r2i2test import R2I2, SRC, strip_case  # noqa: E402

GOOD = strip_case()  # the shared small strip case (tests/r2i2test.py)

failures = 0


def run(args, cwd=None):
    p = subprocess.run([R2I2] + args, capture_output=True, text=True, cwd=cwd, timeout=120)
    return p.returncode, p.stdout + p.stderr


def case_dir(text, files=None):
    d = tempfile.mkdtemp(prefix="r2i2-bad-")
    with open(os.path.join(d, "case.yaml"), "w") as f:
        f.write(text)
    for name, body in (files or {}).items():
        os.makedirs(os.path.dirname(os.path.join(d, name)) or d, exist_ok=True)
        with open(os.path.join(d, name), "w") as f:
            f.write(body)
    return d


def expect(label, args, status, needles, d=None):
    global failures
    code, out = run(args)
    ok = code == status and all(re.search(n, out) for n in needles)
    if not ok:
        failures += 1
        print(f"FAIL {label}: exit {code} (want {status})\n  wanted {needles}\n  got: {out.strip()}")
    else:
        print(f"ok   {label}: exit {code}: {out.strip().splitlines()[-1][:150]}")
    if d:
        shutil.rmtree(d, ignore_errors=True)


def bad(label, old, new, status, needles, count=1, files=None):
    """Replace old by new in the good case, run `check`, expect status and needles."""
    assert GOOD.count(old) >= 1, (label, old)
    text = GOOD.replace(old, new, count)
    d = case_dir(text, files)
    expect(label, ["check", d], status, [n.replace("CASE", re.escape(d)) for n in needles], d)


# the good case is good
d = case_dir(GOOD)
expect("good case", ["check", d], 0, [r"case 't'.*is valid", r"0\.004 m", r"-80000 Pa"], d)

# usage (64)
expect("no command", [], 64, [r"no command given"])
expect("unknown command", ["frobnicate", "x"], 64, [r"unknown command 'frobnicate'"])
expect("unknown option", ["--frob", "check", "x"], 64, [r"unknown option '--frob'"])
expect("no case dir", ["run"], 64, [r"'run' needs a case directory"])
expect("--set without =", ["check", "x", "--set", "mesh.size_max"], 64, [r"expected KEY=VALUE"])

# missing input (66)
expect("missing case dir", ["check", "/nonexistent/case"], 66, [r"'/nonexistent/case' does not exist"])
d = tempfile.mkdtemp()
expect("no case.yaml", ["check", d], 66, [r"case\.yaml: no case file"], d)
bad("missing material card", "stages:", "materials: {sheet: no-such-fabric}\nstages:", 66,
    [r"CASE/case\.yaml:\d+: key 'materials\.sheet': material card 'no-such-fabric' not found"])
bad("missing svg file", "      shape: strip\n      from: [-15, 0]\n      to: [15, 0]\n      width: 4 mm\n",
    "      shape: svg\n      file: nothere.svg\n      id: heater\n", 66, [r"nothere\.svg"])

# syntax (65)
bad("yaml syntax", "  outline:\n", "  outline: [\n", 65, [r"CASE/case\.yaml:\d+:\d+: "])
bad("duplicate key", "mesh:\n", "mesh:\n  size_max: 3 mm\n", 65, [r"duplicate key 'size_max'"])
# unknown keys (65)
bad("unknown top key", "mesh:", "meshh: {}\nmesh:", 65, [r"case\.yaml:\d+: unknown key 'meshh'", r"allowed here: .*mesh"])
bad("unknown nested key", "  size_min: 1 mm", "  size_mni: 1 mm", 65, [r"case\.yaml:21: unknown key 'mesh\.size_mni'"])
bad("unknown shape key", "      width: 4 mm\n      electrodes", "      widht: 4 mm\n      electrodes", 65,
    [r"case\.yaml:15: unknown key 'geometry\.heaters\[0\]\.widht' \(did you mean 'width'\?\); "
     r"the required key 'geometry\.heaters\[0\]\.width' is missing"])
bad("misspelt required key", "    duration: 30 s\n", "    duraton: 30 s\n", 65,
    [r"case\.yaml:26: unknown key 'stages\[0\]\.duraton' \(did you mean 'duration'\?\)"])
bad("misspelt optional key", "  size_min: 1 mm", "  size_mni: 1 mm", 65,
    [r"unknown key 'mesh\.size_mni' \(did you mean 'size_min'\?\); allowed here"])
bad("far from any key", "mesh:", "frobnicate: {}\nmesh:", 65, [r"unknown key 'frobnicate'; allowed here"])
# wrong types (65)
bad("map for scalar", "duration: 30 s", "duration: {a: 1}", 65, [r"key 'stages\[0\]\.duration': is a map of keys"])
bad("scalar for list", "stages:\n  - name: heat\n    pressure: -80 kPa\n    heaters: {strip: 2 W}\n    duration: 30 s\n",
    "stages: heat\n", 65, [r"key 'stages': is a single value, expected a list"])
bad("bad enum", "side: top", "side: up", 65, [r"key 'geometry\.heaters\[0\]\.side': value \"up\" is not one of: top, bottom"])
# units (65)
bad("missing unit", "duration: 30 s", "duration: 30", 65, [r"case\.yaml:26: key 'stages\[0\]\.duration': .*\"30\".*no unit"])
# a bare number is advised the unit it is plausible in (SI first), never "-80000 kPa"
bad("bare pressure", "pressure: -80 kPa", "pressure: -80000", 65,
    [r"key 'stages\[0\]\.pressure': \"-80000\" has no unit; expected a pressure such as \"-80000 Pa\""])
bad("bare small pressure", "pressure: -80 kPa", "pressure: -80", 65, [r"such as \"-80 kPa\""])
bad("unknown unit", "duration: 30 s", "duration: 30 fortnights", 65, [r"key 'stages\[0\]\.duration'.*unknown unit"])
bad("wrong dimension", "duration: 30 s", "duration: 30 mm", 65, [r"key 'stages\[0\]\.duration'.*length.*expected a time"])
bad("bad drive unit", "{strip: 2 W}", "{strip: 2 kg}", 65, [r"key 'stages\[0\]\.heaters\.strip': \"2 kg\" is not a power, voltage or current"])
bad("bad geometry units", "units: mm", "units: kg", 65, [r"key 'geometry\.units': \"kg\" is not a length unit"])
# ranges (65)
bad("vacuum beyond absolute zero pressure", "-80 kPa", "-150 kPa", 65, [r"key 'stages\[0\]\.pressure': value \"-150 kPa\".*out of range"])
bad("negative width", "      width: 4 mm\n", "      width: -4 mm\n", 65, [r"key 'geometry\.heaters\[0\]\.width': value \"-4 mm\".*out of range; expected > 0 m"])
bad("size_min above size_max", "size_min: 1 mm", "size_min: 9 mm", 65, [r"size_min .* exceeds size_max"])
bad("schema version", "schema: 1", "schema: 2", 65, [r"key 'schema': value 2 is out of range; expected 1 to 1"])
# required (65)
bad("no stages", "stages:\n  - name: heat\n    pressure: -80 kPa\n    heaters: {strip: 2 W}\n    duration: 30 s\n",
    "", 65, [r"key 'stages': missing"])
bad("no duration", "    duration: 30 s\n", "", 65, [r"stages\[0\]\.duration': missing"])
# references (65)
bad("stop_after names no stage", "stages:", "stop_after: heta\nstages:", 65,
    [r"case\.yaml:\d+: key 'stop_after': no stage is named 'heta'; expected one of the schedule's stages: 'heat'"])
bad("unknown heater in stage", "{strip: 2 W}", "{strap: 2 W}", 65, [r"no heater named 'strap'; heaters are: strip"])
bad("unknown output", "stages:", "outputs: [temprature]\nstages:", 65, [r"\"temprature\" is not an output"])
bad("unknown override property", "stages:", "materials:\n  overrides:\n    sheet: {youngs: 1 GPa}\nstages:", 65,
    [r"key 'materials\.overrides\.sheet\.youngs': no such property for a sheet card"])
# impossible geometry (65)
bad("self-intersecting outline",
    "    shape: rectangle\n    size: [60, 40]\n",
    "    shape: polygon\n    points: [[-30, -20], [30, 20], [30, -20], [-30, 20]]\n", 65,
    [r"case\.yaml:\d+: key 'geometry\.outline': .*(self-intersect|Self-intersect|not a valid)"])
bad("heater outside outline", "to: [15, 0]", "to: [45, 0]", 65, [r"case\.yaml:10: key 'geometry\.heaters\[0\]': impossible geometry: heater 'strip' extends 15\.00 mm outside the outline"])
bad("electrode not on heater", "[[15, -2], [15, 2]]", "[[25, -2], [25, 2]]", 65,
    [r"case\.yaml:18: key 'geometry\.heaters\[0\]\.electrodes\[1\]': impossible geometry: electrode 'b'.*not on"])
bad("overlapping heaters on one side", "mesh:",
    "    - name: other\n      side: top\n      shape: rectangle\n      size: [6, 6]\n"
    "      electrodes:\n        - {segment: [[-3, -3], [-3, 3]]}\n        - {segment: [[3, -3], [3, 3]]}\nmesh:", 65,
    [r"case\.yaml:19: key 'geometry\.heaters\[1\]': impossible geometry: heaters 'strip' and 'other'.*overlap"])
bad("inlet off the band", "  heaters:\n", "  inlet: {at: [0, 0]}\n  heaters:\n", 65,
    [r"case\.yaml:9: key 'geometry\.inlet': impossible geometry: inlet at \(0\.00, 0\.00\) mm is not on the perimeter band"])
# a heater wholly inside the perimeter band is legal but warned about, with where it is
d = case_dir(GOOD.replace("from: [-15, 0]", "from: [-15, -18]").replace("to: [15, 0]", "to: [15, -18]")
             .replace("[[-15, -2], [-15, 2]]", "[[-15, -19], [-15, -17]]").replace("[[15, -2], [15, 2]]", "[[15, -19], [15, -17]]")
             .replace("      width: 4 mm\n      electrodes", "      width: 2 mm\n      electrodes"))
expect("heater inside the band", ["check", d], 0,
       [r"warning: .*case\.yaml:10: key 'geometry\.heaters\[0\]': heater 'strip' lies wholly inside the perimeter band"], d)
d = case_dir(GOOD)
code, out = run(["check", d])
ok = code == 0 and "perimeter band" not in out
failures += 0 if ok else 1
print(("ok  " if ok else "FAIL") + " a heater inside the band-free area: no warning")
shutil.rmtree(d, ignore_errors=True)
bad("one electrode", "        - {name: b, segment: [[15, -2], [15, 2]]}\n", "", 65, [r"has 1 electrode\(s\)"])
# --set (64 for syntax, 65 for a bad value)
d = case_dir(GOOD)
expect("--set bad path", ["check", d, "--set", "stages[7].duration=3 s"], 64, [r"stages\[7\]"])
expect("--set bad value", ["check", d, "--set", "mesh.size_max=3 parsecs"], 65, [r"--set.*key 'mesh\.size_max'.*unknown unit"])
expect("--set unknown key", ["check", d, "--set", "mesh.size_mni=5 mm"], 64,
       [r"usage error\): --set: unknown key 'mesh\.size_mni' \(did you mean 'size_min'\?\)"])
expect("--set good value", ["check", d, "--set", "mesh.size_max=5 mm"], 0, [r"size_max: \"?0\.005 m"], d)

# help: per command, and every exit status in --help
expect("help run", ["help", "run"], 0, [r"usage: r2i2 run CASE_DIR", r"--restart"])
expect("run --help", ["run", "--help"], 0, [r"usage: r2i2 run CASE_DIR"])
expect("mesh --help", ["mesh", "--help"], 0, [r"CASE_DIR/mesh/"])
expect("help of no command", ["help", "frob"], 64, [r"no command 'frob'"])
expect("--help lists every exit status", ["--help"], 0, [r"\b%d\b" % c for c in (0, 1, 64, 65, 66, 70, 71, 74, 75, 130)]
       + [r"r2i2 help COMMAND"])

# -v: gmsh's chatter is a log (stderr); stdout holds only r2i2's two result lines
d = case_dir(GOOD)
p = subprocess.run([R2I2, "-v", "mesh", d], capture_output=True, text=True, timeout=120)
out_lines = p.stdout.splitlines()
ok = (p.returncode == 0 and len(out_lines) == 2 and out_lines[0].startswith("t: ")
      and out_lines[1].startswith("mesh preview: ") and "Info" in p.stderr)
failures += 0 if ok else 1
print(("ok  " if ok else "FAIL") + f" -v mesh: stdout {out_lines[:3]}, gmsh's Info lines on stderr")
shutil.rmtree(d, ignore_errors=True)

# a FIFO where case.yaml goes is refused at once (opening it would wait for a writer)
d = tempfile.mkdtemp(prefix="r2i2-bad-")
os.mkfifo(os.path.join(d, "case.yaml"))
try:
    p = subprocess.run([R2I2, "check", d], capture_output=True, text=True, timeout=10)
    code, out = p.returncode, p.stdout + p.stderr
except subprocess.TimeoutExpired:
    code, out = None, "timed out: it waits on the FIFO"
ok = code == 65 and "is not a regular file (a FIFO)" in out
failures += 0 if ok else 1
print(("ok  " if ok else "FAIL") + f" FIFO case.yaml: exit {code}: {out.strip()[-150:]}")
shutil.rmtree(d, ignore_errors=True)

# a file named results is the user's: refused (74), never deleted
d = case_dir(GOOD)
with open(os.path.join(d, "results"), "w") as f:
    f.write("my notes\n")
expect("results is a file", ["run", d], 74, [r"results' is not a folder"])
ok = open(os.path.join(d, "results")).read() == "my notes\n" and not os.path.exists(os.path.join(d, "results.partial"))
failures += 0 if ok else 1
print(("ok  " if ok else "FAIL") + " the file named results is as it was")
shutil.rmtree(d, ignore_errors=True)

# a bad material card next to the case
card_ok = open(os.path.join(SRC, "materials", "nylon-200d-tpu.yaml")).read()
bad("card: value without source", "stages:", "materials: {sheet: mine}\nstages:", 65,
    [r"mine\.yaml:\d+: key 'properties\.density': has no source"],
    files={"materials/mine.yaml": card_ok.replace("\n    source: assumed (nylon 6,6 1140 kg/m^3, TPU 1100-1200 kg/m^3)", "")})
bad("card: unknown property", "stages:", "materials: {sheet: mine}\nstages:", 65,
    [r"mine\.yaml:\d+: unknown property 'stiffness' for a sheet card"],
    files={"materials/mine.yaml": card_ok + "  stiffness: {value: 1 Pa, source: x}\n"})
taffeta = open(os.path.join(SRC, "materials", "copper-taffeta.yaml")).read()
i = taffeta.index("  youngs_modulus:")
j = taffeta.index("  emissivity:")
bad("heater laminate without the heater's modulus", "stages:",
    "materials: {heater: mytaffeta}\nsolver:\n  membrane: {heater_laminate: on}\nstages:", 65,
    [r"case\.yaml:\d+: key 'solver\.membrane\.heater_laminate': 'on' needs the heater card's youngs_modulus, which "
     r"card 'mytaffeta' \(.*mytaffeta\.yaml\) does not give"],
    files={"materials/mytaffeta.yaml": (taffeta[:i] + taffeta[j:]).replace("name: copper-taffeta", "name: mytaffeta")})
bad("card: wrong kind", "stages:", "materials: {heater: nylon-200d-tpu}\nstages:", 65,
    [r"is of kind 'sheet', but it is used as a heater card"])

# a failed check never touches earlier results
d = case_dir(GOOD.replace("30 s", "30"))
os.makedirs(os.path.join(d, "results"))
with open(os.path.join(d, "results", "summary.json"), "w") as f:
    f.write("{\"earlier\": true}\n")
expect("bad run keeps results", ["run", d], 65, [r"no unit"])
with open(os.path.join(d, "results", "summary.json")) as f:
    if f.read() != "{\"earlier\": true}\n":
        failures += 1
        print("FAIL bad run keeps results: results/summary.json changed")
shutil.rmtree(d, ignore_errors=True)

print(f"{failures} failed")
sys.exit(1 if failures else 0)
