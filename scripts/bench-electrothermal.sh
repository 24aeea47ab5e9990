#!/usr/bin/env bash
# r2i2 — what accuracy costs in the electrothermal physics (docs/performance.md,
# "Electrothermal").
#
#   scripts/bench-electrothermal.sh [BUILD_DIR] [RUNS]          (defaults: build, 5)
#   OLD=/path/to/old/r2i2 scripts/bench-electrothermal.sh ...   also time an older binary
#                                                               on the cases it can run
#   REF=0 ...                                                   skip the reference runs
#
# 1. The heat-strip schedule of issue 21 (60 mm square, 30 x 4 mm strip, R_s 0.05 ohm/sq,
#    h = 10 W/m^2K per face, no radiation, insulated outline; stages: steady at 1.5 W,
#    cool to 60 degC, heat until 170 degC, a 10 s pulse, cool to 60 degC), with constant R
#    (tcr 0) and with R(T), on a ladder of meshes with P1 and P2 heat elements
#    (solver.electrothermal.order): T at the strip centre in the steady
#    stage (probe), the width above the flow onset there, the event times, T at the centre
#    after the pulse, integrator steps, median wall time of RUNS runs (whole `r2i2 run`,
#    mesh included). Errors against the reference: uniform 0.25 mm (67 k nodes), rtol
#    1e-8, atol 1e-6 K (one run each, about a minute).
# 2. cases/heat-strip-30x4 as shipped (30 s at 1.5 W, 30 s cool): median wall time, and
#    with OLD set the same for the older binary.
#
# Runs on copies in a temporary folder; uses Debian's /usr/bin/python3 to read summary.json.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$top/build}
runs=${2:-5}
r2i2=$build/r2i2
[ -x "$r2i2" ] || { echo "bench: no r2i2 binary in $build (build first)" >&2; exit 1; }
tmp=$(mktemp -d /tmp/r2i2-bench-XXXXXX)
trap 'rm -rf "$tmp"' EXIT
py=/usr/bin/python3

mkdir -p "$tmp/sched"
cat > "$tmp/sched/case.yaml" <<'EOF'
schema: 1
name: heat-strip-schedule
geometry:
  units: mm
  outline: {shape: rectangle, center: [0, 0], size: [60, 60], seal_width: 5 mm}
  heaters:
    - name: strip
      side: top
      shape: strip
      from: [-15, 0]
      to: [15, 0]
      width: 4 mm
      electrodes:
        - {name: west, segment: [[-15, -2], [-15, 2]]}
        - {name: east, segment: [[15, -2], [15, 2]]}
materials:
  sheet: nylon-200d-tpu
  heater: copper-taffeta
  bond: tpu-bond
  environment: still-air
  overrides:
    heater: {emissivity: 0}
    sheet: {emissivity: 0}
    environment: {convection_edge: 0 W/m^2/K}
mesh: {size_max: 3 mm, size_min: 0.25 mm, grading: 6 mm}
stages:
  - {name: steady, pressure: -80 kPa, heaters: {strip: 1.5 W}, until: steady, duration: 10 s}
  - {name: cool1, pressure: -80 kPa, until: cooled, until_temperature: 60 degC, duration: 300 s}
  - {name: hot, pressure: -80 kPa, heaters: {strip: 1.5 W}, until: hot, until_temperature: 170 degC, duration: 100 s}
  - {name: pulse, pressure: -80 kPa, heaters: {strip: 1.5 W}, duration: 10 s}
  - {name: cool2, pressure: -80 kPa, until: cooled, until_temperature: 60 degC, duration: 300 s}
outputs: [temperature, heater_report]
solver:
  output_interval: 0 s
  electrothermal: {fidelity: sheet}
EOF

# one run of DIR with BIN and --set values; appends "wall numbers..." to DIR/rows
run_one() {
  local dir=$1 bin=$2; shift 2
  local args=()
  for s in "$@"; do args+=(--set "$s"); done
  "$bin" -q run "$dir" "${args[@]}" > /dev/null
  $py - "$dir/results/summary.json" >> "$dir/rows" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
S = d["stages"]
def v(*path):
    x = S
    for p in path:
        x = x.get(p, {}) if isinstance(x, dict) else {}
    return x.get("value", float("nan")) if isinstance(x, dict) else float(x)
print(d["wall_time"]["value"], d["mesh"]["nodes"], v("steady", "electrothermal", "strip", "trace_centre_temperature"),
      1e3 * v("steady", "electrothermal", "strip", "width_above_flow_onset"), v("cool1", "electrothermal", "event_time"),
      v("hot", "electrothermal", "event_time"), v("pulse", "electrothermal", "strip", "trace_centre_temperature"),
      v("cool2", "electrothermal", "event_time"), d["electrothermal"]["solver"]["steps"])
PY
}

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), one run at a time"
for tcr in "0 1/K" "0.0039 1/K"; do
  label=$([ "$tcr" = "0 1/K" ] && echo "constant R (tcr 0)" || echo "R(T) (tcr 0.0039 /K)")
  ref=""
  if [ "${REF:-1}" = 1 ]; then
    rm -f "$tmp/sched/rows"
    run_one "$tmp/sched" "$r2i2" "materials.overrides.heater.tcr=$tcr" "mesh.size_min=0.25 mm" "mesh.size_max=0.25 mm" \
      "solver.electrothermal.rtol=1e-8" "solver.electrothermal.atol=1e-6 K"
    ref=$(cat "$tmp/sched/rows")
  fi
  echo
  echo "heat-strip schedule, $label; reference: ${ref:-none}"
  echo
  echo "| mesh (size_min / size_max / grading) | rtol | nodes | T centre steady [K] | width > onset [mm] | cool1 [s] | hot 170 [s] | T centre pulse [K] | cool2 [s] | steps | max error [K, s, mm] | wall median [s] |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
  # order:mesh:rtol; P2 (solver.electrothermal.order 2) needs no tighter rtol than 1e-5
  for row in 1:0.25/3/6:1e-6 1:0.25/3/6:1e-5 1:0.35/1.5/3:1e-6 1:0.35/1.5/3:1e-5 1:0.5/1/3:1e-6 1:0.5/1/3:1e-5 \
             1:0.25/1/4:1e-6 1:0.25/1/4:1e-5 2:1.5/3/6:1e-5 2:1/3/6:1e-5 2:0.7/3/6:1e-5 2:0.7/2/4:1e-5; do
    IFS=: read -r order m rt <<< "$row"
    IFS=/ read -r hmin hmax grad <<< "$m"
    rm -f "$tmp/sched/rows"
    for ((k = 0; k < runs; ++k)); do
      run_one "$tmp/sched" "$r2i2" "materials.overrides.heater.tcr=$tcr" "mesh.size_min=$hmin mm" \
        "mesh.size_max=$hmax mm" "mesh.grading=$grad mm" "solver.electrothermal.rtol=$rt" \
        "solver.electrothermal.order=$order"
    done
    $py - "$tmp/sched/rows" "P$order $m" "$rt" "$ref" <<'PY'
import statistics, sys
rows = [list(map(float, l.split())) for l in open(sys.argv[1])]
r = rows[-1]
ref = list(map(float, sys.argv[4].split())) if sys.argv[4] else None
err = max(abs(a - b) for a, b in zip(r[2:8], ref[2:8])) if ref else float("nan")
print("| %s mm | %s | %d | %.3f | %.4f | %.3f | %.3f | %.3f | %.3f | %d | %.3f | %.3f |" % (
    sys.argv[2], sys.argv[3], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8], err,
    statistics.median(x[0] for x in rows)))
PY
  done
done

echo
echo "cases/heat-strip-30x4 as shipped (median of $runs runs, whole r2i2 run)"
echo
echo "| binary | nodes | T_peak heat [K] | heat-up [s] | cool-down [s] | steps | wall median [s] |"
echo "|---|---|---|---|---|---|---|"
mkdir -p "$tmp/strip"
cp "$top/cases/heat-strip-30x4/case.yaml" "$tmp/strip/case.yaml"
for bin in "$r2i2" ${OLD:+"$OLD"}; do
  rm -f "$tmp/strip/walls"
  for ((k = 0; k < runs; ++k)); do
    "$bin" -q run "$tmp/strip" > /dev/null
    $py - "$tmp/strip/results/summary.json" >> "$tmp/strip/walls" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
h, c = d["stages"]["heat"]["electrothermal"], d["stages"]["cool"]["electrothermal"]
print(d["wall_time"]["value"], d["mesh"]["nodes"], h["peak_temperature"]["value"], h["heat_up_time"]["value"],
      c["cool_down_time"]["value"], d["electrothermal"]["solver"]["steps"])
PY
  done
  $py - "$tmp/strip/walls" "$bin" <<'PY'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1])]
r = rows[-1]
print("| %s | %s | %.2f | %.3f | %.3f | %s | %.3f |" % (sys.argv[2], r[1], float(r[2]), float(r[3]), float(r[4]), r[5],
      statistics.median(float(x[0]) for x in rows)))
PY
done
