"""Transition times (docs/scene.md, "Transition times"): the default chain
cases/bend-diamond-28x28 on a coarse mesh (1.5 / 4 mm, the explicit membrane), which seals
the diamond under vacuum, cools it until set, inflates, reheats it while inflated until it
releases and reinflates.

(a) summary.json holds one entry per transition, formation_1 and release_1, and nothing
    else; each is ordered command <= seal event <= settled, its times are the seal's own
    (the formation's command and event are seal.formation.power_on and .set, the
    release's seal.release.power_on and .released, and seal.formations.* /
    seal.releases.* list exactly those), settled is the end of the membrane stage that
    followed the event (inflate, reinflate), the durations are the differences, and the
    settling criterion names the membrane's tolerances and says that real-time settling
    is not simulated;
(b) results/timeline.png is a PNG of 1000 x 1100 pixels (five panels);
(c) with the inflation cut to 0.5 ms of pseudo-time (the membrane not at rest) the
    formation has no settled time and says why, the release still settles; and a case
    whose outputs do not include transition_times writes transitions but no timeline.
"""
import json
import os
import struct
import sys

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import check, copy_case, finish, run_r2i2  # noqa: E402

tmp, case = copy_case("bend-diamond-28x28", "r2i2-transitions-")
COARSE = ["--set", "mesh.size_max=4 mm", "--set", "mesh.size_min=1.5 mm", "--set", "solver.membrane.method=explicit"]


def run(*extra):
    code, out = run_r2i2("run", case, "-q", "--no-progress", *COARSE, *extra, timeout=600)
    check(code == 0, "r2i2 run %s exits 0 %s" % (" ".join(extra), "" if code == 0 else out[-300:]))
    with open(os.path.join(case, "results", "summary.json")) as f:
        return json.load(f)


def val(d):
    return d["value"] if isinstance(d, dict) and "value" in d else d


def png_size(path):
    """(width, height) from a PNG's signature and IHDR chunk, None when it is not a PNG."""
    with open(path, "rb") as f:
        head = f.read(24)
    if len(head) < 24 or head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", head[16:24])


# (a)
s = run()
tr, seal, st = s["transitions"], s["seal"], s["stages"]
check(list(tr) == ["formation_1", "release_1"], f"one entry per transition: {list(tr)}")
for name, t in tr.items():
    c, e, z = val(t["command_time"]), val(t["seal_event_time"]), val(t["settled_time"])
    print(f"{name}: command {c:.6g} s ({t['command']}), {t['seal_event']} {e:.6g} s, settled {z:.6g} s "
          f"in '{t['settled_stage']}'; command to seal event {val(t['command_to_seal_event']):.6g} s, "
          f"to settled {val(t['command_to_settled']):.6g} s")
    check(c <= e <= z, f"{name}: command <= seal event <= settled")
    check(val(t["command_to_seal_event"]) == e - c and val(t["command_to_settled"]) == z - c,
          f"{name}: the durations are the differences")
    crit = t["settling_criterion"]
    check("residual_tol = 1e-06" in crit and "energy_tol = 1e-08" in crit,
          f"{name}: the criterion names the membrane's tolerances")
    check("mechanical settling in real time is not simulated" in crit and "pseudo-time" in crit,
          f"{name}: the criterion says the settling is not simulated in real time")
f, r = tr["formation_1"], tr["release_1"]
check(f["kind"] == "formation" and f["seal_event"] == "set" and r["kind"] == "release" and r["seal_event"] == "released",
      "kinds and seal events")
check(val(f["command_time"]) == val(seal["formation"]["power_on"]) and val(f["seal_event_time"]) == val(
    seal["formation"]["set"]), "formation: command and seal event are seal.formation.power_on and .set")
check(val(r["command_time"]) == val(seal["release"]["power_on"]) and val(r["seal_event_time"]) == val(
    seal["release"]["released"]), "release: command and seal event are seal.release.power_on and .released")
check(val(seal["formations"]["set"]) == [val(seal["formation"]["set"])] and
      val(seal["releases"]["released"]) == [val(seal["release"]["released"])],
      "seal.formations / seal.releases list the one formation and release")
check(f["settled_stage"] == "inflate" and val(f["settled_time"]) == val(st["inflate"]["end"]),
      "formation: settled at the end of 'inflate'")
check(r["settled_stage"] == "reinflate" and val(r["settled_time"]) == val(st["reinflate"]["end"]),
      "release: settled at the end of 'reinflate'")
check(f["command_stage"] == "seal" and "under vacuum (-80 kPa)" in f["command"], f"formation command: {f['command']}")
check("pressure -80 kPa -> 15 kPa ('inflate')" in f["commands"] and "diamond off ('cool')" in f["commands"],
      f"formation commands: {f['commands']}")
check(r["command_stage"] == "release" and "while inflated (15 kPa)" in r["command"], f"release command: {r['command']}")

# (b)
png = os.path.join(case, "results", "timeline.png")
size = png_size(png) if os.path.isfile(png) else None
check(size == (1000, 1100), f"timeline.png is a 1000 x 1100 PNG ({size})")

# (c)
s = run("--set", "stages[2].duration=0.5 ms", "--set", "stages[2].until=duration",
        "--set", "outputs=[seal_map, seal_width, bend_angle]")
f, r = s["transitions"]["formation_1"], s["transitions"]["release_1"]
print(f"cut inflation: formation settled {val(f['settled_time'])} ({f.get('settled_note')}); "
      f"release settled {val(r['settled_time'])}")
check(not s["stages"]["inflate"]["membrane"]["converged"], "cut inflation: the membrane is not at rest")
check(val(f["settled_time"]) is None and val(f["command_to_settled"]) is None and
      "ended before the membrane came to rest" in f.get("settled_note", ""),
      "cut inflation: the formation has no settled time, and says why")
check(val(f["seal_event_time"]) <= val(r["command_time"]) <= val(r["seal_event_time"]) <= val(r["settled_time"]),
      "cut inflation: the release is still ordered and settles")
check(not os.path.exists(os.path.join(case, "results", "timeline.png")),
      "outputs without transition_times: no timeline.png")
finish(tmp)
