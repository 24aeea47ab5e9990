#!/usr/bin/env bash
# r2i2 — what accuracy costs in the electrothermal physics: heat-strip-30x4 (30 s heat +
# 30 s cool) at three mesh sizes near the heater, for each fidelity (sheet, layered, lumped), N runs each;
# prints a Markdown table with the quantities of interest and the median wall times.
#
#   scripts/bench-electrothermal.sh [BUILD_DIR] [RUNS]     (defaults: build, 5)
#
# Runs on a copy of the case in a temporary folder; uses Debian's /usr/bin/python3 only
# to read summary.json.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$top/build}
runs=${2:-5}
r2i2=$build/r2i2
[ -x "$r2i2" ] || { echo "bench: no r2i2 binary in $build (build first)" >&2; exit 1; }
tmp=$(mktemp -d /tmp/r2i2-bench-XXXXXX)
trap 'rm -rf "$tmp"' EXIT
cp "$top/cases/heat-strip-30x4/case.yaml" "$tmp/case.yaml"

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), one run at a time"
echo
echo "| fidelity | size_min | nodes | T_peak [K] | T_centre [K] | T_edge [K] | width > onset [mm] | heat-up [s] | cool-down [s] | steps | wall total [s] | wall electrothermal [s] |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
for fid in sheet layered lumped; do
  for h in 1 0.5 0.25; do
    rm -f "$tmp/walls"
    for ((k = 0; k < runs; ++k)); do
      "$r2i2" -q run "$tmp" --set "solver.electrothermal.fidelity=$fid" --set "mesh.size_min=$h mm" \
        --set "solver.output_interval=0 s" > /dev/null
      /usr/bin/python3 - "$tmp/results/summary.json" >> "$tmp/walls" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
total = d["wall_time"]["value"]
print(total, total - d["mesh"]["wall_time"]["value"])
PY
    done
    /usr/bin/python3 - "$tmp/results/summary.json" "$tmp/walls" "$fid" "$h" <<'PY'
import json, statistics, sys
d = json.load(open(sys.argv[1]))
walls = [list(map(float, l.split())) for l in open(sys.argv[2])]
def g(*path):
    x = d
    for p in path:
        x = x.get(p, {}) if isinstance(x, dict) else {}
    return x.get("value") if isinstance(x, dict) else x
f = lambda x, fmt: (fmt % x) if isinstance(x, (int, float)) else "-"
heat = g("stages", "heat", "electrothermal", "strip", "trace_centre_temperature")
print("| %s | %s mm | %s | %s | %s | %s | %s | %s | %s | %s | %.3f | %.3f |" % (
    sys.argv[3], sys.argv[4], d["mesh"]["nodes"] if not isinstance(d["mesh"]["nodes"], dict) else d["mesh"]["nodes"]["value"],
    f(g("stages", "heat", "electrothermal", "peak_temperature"), "%.1f"), f(heat, "%.1f"),
    f(g("stages", "heat", "electrothermal", "strip", "trace_edge_temperature"), "%.1f"),
    f((g("stages", "heat", "electrothermal", "strip", "width_above_flow_onset") or 0) * 1e3, "%.2f"),
    f(g("stages", "heat", "electrothermal", "heat_up_time"), "%.2f"),
    f(g("stages", "cool", "electrothermal", "cool_down_time"), "%.2f"),
    g("electrothermal", "solver", "steps"),
    statistics.median(w[0] for w in walls), statistics.median(w[1] for w in walls)))
PY
  done
done
