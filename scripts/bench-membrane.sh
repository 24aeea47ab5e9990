#!/bin/sh
# Membrane benchmark and studies (long runs: not part of ctest).
#
#   scripts/bench-membrane.sh [BUILD_DIR] [bench|converge|continuation|meshstudy|pathstudy|designs|sweep|walltime|quasistatic|all]
#
# bench:    triangle-steps per second, 1 and 2 threads, the 28x28 actuator on the case
#           mesh (3000 steps) and meshed uniformly at 1 mm and 0.5 mm (1000 steps each,
#           no convergence needed); BENCH_REPEAT runs each (default 3), medians;
#           BENCH_BASE=OTHER_BUILD_DIR runs that build's r2i2 interleaved (comparisons)
#           BENCH_THREADS: the thread counts (default "1 2"); BENCH_MESHES: the meshes
#           (default "case 1 0.5", sizes in mm)
# converge: the converged 28x28 bend angle (case settings) at five meshes: the band
#           size (size_min) refined at size_max 3 mm, then both sizes
# designs:  bend angles of the three designs (14x28, 28x28, 42x28)
# continuation: the 28x28 bend angle with and without load continuation
#           (solver.membrane.increments 1 / 10) at three meshes, then the imperfection
#           and mass scaling with continuation
# meshstudy: the 28x28 bend-angle convergence study of docs/membrane.md ("Mesh convergence
#           with load continuation"): increments 5 and 20 against 10, mass scaling off, the finest mesh
#           1/0.5 mm, uniform meshes, and the alternative bend measures of each final state
#           (scripts/bend-measures.py; several CPU hours in all)
# pathstudy: why the 28x28 angle depends on the increments (docs/membrane.md, "Convergence:
#           tolerance, increments and ramp time"): tighter tolerances at N = 10, N = 40, and the ramp time per
#           increment at N = 1, 5, 10, 20 on four meshes; prints the potential energy
#           U + U_b - p V of each final state (about an hour of CPU in all)
# walltime: wall time to the converged 28x28 bend angle: the cheapest setting within 0.5 deg
#           of the finest mesh (cases/bend-diamond-28x28-converged: 1 / 0.35 mm, one 50 ms
#           ramp, 2 threads), BENCH_REPEAT runs
#           (default 3), the whole `r2i2 run` timed; medians. BENCH_REFERENCE=1 also runs
#           the checks behind it (about 25 min of CPU): the same mesh with a 160 ms ramp
#           (the path is settled) and the finest mesh, 0.5 / 0.25 mm with 80 ms, and prints
#           the differences (docs/performance.md, "The explicit solver's force pass")
# sweep:    28x28 bend angle against seal thickness t = 1..5 mm (the trace width) on the
#           converged setting, with `r2i2 sweep` (CSV and PNG copied to the current folder;
#           about 4 min on two cores; SWEEP_RAMPS="50 ms,80 ms" also runs the slower ramp)
# quasistatic: the quasi-static solver (solver.membrane.method: quasistatic) against the
#           explicit one on the same meshes: the 28x28 actuator on the default case's mesh
#           (3 / 0.75 mm), the sealed case's (3 / 1 mm) and the converged setting (1 / 0.35
#           mm; about 4 min), with the cost split of each quasi-static run (assembly,
#           factorisation, solves, eigenvalue) and its load steps and factorisations
#
# The 28x28 prescribed-seal actuator is cases/bend-diamond-28x28-sealed (leads 0.4 mm
# long, on the band for any t >= 1 mm; cases/bend-diamond-28x28 itself runs the whole
# seal/cool/inflate chain). Results go to a temporary folder; a table on stdout.
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
what=${2:-all}
r2i2=$build/r2i2
py=/usr/bin/python3
[ -x "$r2i2" ] || { echo "bench-membrane: no r2i2 binary in $build" >&2; exit 66; }
# OpenMP threads sleep at barriers instead of spinning (this machine is shared; spinning
# made 2 threads 17x slower in wall time, docs/performance.md)
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
work=$(mktemp -d /tmp/r2i2-bench-membrane.XXXXXX)
trap 'rm -rf "$work"' EXIT

make_case() { # name design (14x28, 28x28-sealed, 42x28)
  mkdir -p "$work/$1"
  sed -e "s/^name: .*/name: $1/" "$here/cases/bend-diamond-$2/case.yaml" > "$work/$1/case.yaml"
}

value() { # case key
  $py -c "import json,sys; d=json.load(open('$work/$1/results/summary.json')); v=d
for k in '$2'.split('.'): v=v[k]
print(v['value'] if isinstance(v, dict) else v)"
}

run() { # case [--set ...]
  c=$1; shift
  rm -rf "$work/$c/results"
  "$r2i2" -q run "$work/$c" "$@" > "$work/$c.log" 2>&1 || { echo "run $c failed:" >&2; tail -5 "$work/$c.log" >&2; return 1; }
}

bench() {
  # BENCH_REPEAT runs (default 3) of every configuration; BENCH_BASE=DIR: the r2i2 of that
  # build is run too, interleaved run by run with this one (both see the same load);
  # medians. Wall time is what the machine gave; CPU time (process, all threads) is the
  # measure of cost on a shared machine.
  rep=${BENCH_REPEAT:-3}
  base=${BENCH_BASE:-}
  bins="$r2i2"
  [ -n "$base" ] && { [ -x "$base/r2i2" ] || { echo "bench-membrane: no r2i2 in BENCH_BASE=$base" >&2; exit 66; }; bins="$base/r2i2 $r2i2"; }
  make_case b28 28x28-sealed
  raw=$work/bench.txt
  : > "$raw"
  echo "## triangle-steps per second (28x28: case mesh 3000 steps, uniform 1 mm and 0.5 mm 1000 steps; medians of $rep)"
  echo "load average at the start: $(cut -d' ' -f1-3 /proc/loadavg)"
  for h in ${BENCH_MESHES:-case 1 0.5}; do
    if [ "$h" = case ]; then set -- --set solver.membrane.max_steps=3000
    else set -- --set "mesh.size_max=$h mm" --set "mesh.size_min=$h mm" --set solver.membrane.max_steps=1000; fi
    for th in ${BENCH_THREADS:-1 2}; do
      i=0
      while [ $i -lt "$rep" ]; do
        for b in $bins; do
          self=$r2i2
          r2i2=$b
          run b28 "$@" --set solver.membrane.threads=$th
          r2i2=$self
          echo "$h $th $b $(cut -d' ' -f1 /proc/loadavg) $(value b28 membrane.elements) $(value b28 membrane.hinges) $(value b28 membrane.wall_time) $(value b28 membrane.cpu_time) $(value b28 membrane.triangle_steps_per_second) $(value b28 membrane.triangle_steps_per_cpu_second) $(value b28 membrane.bend_angle.included)" >> "$raw"
        done
        i=$((i + 1))
      done
    done
  done
  echo "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
  $py - "$raw" <<'PY'
import statistics, sys
rows = {}
for line in open(sys.argv[1]):
    h, th, b, load, ne, nh, wall, cpu, rw, rc, ang = line.split()
    rows.setdefault((h, th, b), []).append((int(ne), int(nh), float(wall), float(cpu), float(rw), float(rc), ang, float(load)))
print("| mesh | elements | hinges | threads | binary | runs | load (1 min) | wall s | CPU s | triangle-steps / wall s | / CPU s | runs / CPU s | included deg |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for (h, th, b), r in rows.items():
    med = lambda k: statistics.median(x[k] for x in r)
    angs = sorted(set(x[6] for x in r))
    loads = [x[7] for x in r]
    each = ' '.join(f"{x[5]:.3g}" for x in r)
    print(f"| {h if h == 'case' else h + ' mm'} | {r[0][0]} | {r[0][1]} | {th} | {b} | {len(r)} | {min(loads):.2f}-{max(loads):.2f} "
          f"| {med(2):.3g} | {med(3):.3g} | {med(4):.3g} | {med(5):.3g} | {each} | {' / '.join(angs)} |")
PY
}

converge() {
  make_case c28 28x28-sealed
  echo "## converged 28x28 bend angle against mesh size (1 thread, case settings)"
  echo "| size_max / size_min | elements | steps | added mass | membrane CPU s | membrane wall s | included deg | deflection deg | twist deg |"
  echo "|---|---|---|---|---|---|---|---|---|"
  for s in "3 1" "3 0.75" "3 0.5" "2 0.75" "1.5 0.5"; do
    set -- $s
    run c28 --set "mesh.size_max=$1 mm" --set "mesh.size_min=$2 mm"
    echo "| $1 / $2 mm | $(value c28 membrane.elements) | $(value c28 membrane.steps) | $(value c28 membrane.added_mass) | $(value c28 membrane.cpu_time) | $(value c28 membrane.wall_time) | $(value c28 membrane.bend_angle.included) | $(value c28 membrane.bend_angle.deflection) | $(value c28 membrane.twist_angle) |"
  done
}

continuation() {
  make_case k28 28x28-sealed
  echo "## 28x28 bend angle with load continuation (1 thread, case settings otherwise)"
  echo "| size_max / size_min | increments | imperfection | mass scaling | elements | steps | membrane CPU s | converged | included deg | twist deg | volume m3 | energy balance |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
  # (10 increments on 1.5/0.5 mm take 207 000 steps: max_steps raised for all)
  for s in "3 1 1 0.2 1" "3 1 10 0.2 1" "3 1 10 1 1" "2 0.75 1 0.2 1" "2 0.75 10 0.2 1" "1.5 0.5 1 0.2 1" \
           "1.5 0.5 10 0.2 1"; do
    set -- $s
    run k28 --set "mesh.size_max=$1 mm" --set "mesh.size_min=$2 mm" --set solver.membrane.increments=$3 \
        --set "solver.membrane.imperfection=$4 mm" --set "solver.membrane.mass_scaling=$5 us" --set solver.membrane.max_steps=400000 || continue
    echo "| $1 / $2 mm | $3 | $4 mm | $5 us | $(value k28 membrane.elements) | $(value k28 membrane.steps) | $(value k28 membrane.cpu_time) | $(value k28 stages.inflate.membrane.converged) | $(value k28 membrane.bend_angle.included) | $(value k28 membrane.twist_angle) | $(value k28 membrane.volume) | $(value k28 membrane.energy.balance_error) |"
  done
}

meshstudy() {
  make_case v28 28x28-sealed
  echo "## 28x28 bend-angle convergence with load continuation (1 thread; continuation N = 10 unless N says)"
  echo "| size_max / size_min | N | mass scaling | elements | steps | added mass | membrane CPU s | converged | included deg | deflection deg | twist deg | volume m3 | energy balance | arm-axis included deg |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  for s in "3 1 10 1" "3 1 5 1" "3 1 20 1" "3 1 10 0" "2 0.75 10 1" "2 0.75 20 1" "1.5 0.5 10 1" "1 0.5 10 1" \
           "1.5 1.5 10 1" "2 0.75 40 1" "1.5 0.5 20 1" "2 2 10 1"; do
    set -- $s
    run v28 --set "mesh.size_max=$1 mm" --set "mesh.size_min=$2 mm" --set solver.membrane.increments=$3 \
        --set "solver.membrane.mass_scaling=$4 us" --set solver.membrane.max_steps=1000000 \
        --set solver.membrane.threads=1 || continue
    axis=$($py "$here/scripts/bend-measures.py" "$work/v28" | sed 's/^[^{]*//' | \
           $py -c "import json,sys; print(json.load(sys.stdin)['axis_regression_area'])")
    echo "| $1 / $2 mm | $3 | $4 us | $(value v28 membrane.elements) | $(value v28 membrane.steps) | $(value v28 membrane.added_mass) | $(value v28 membrane.cpu_time) | $(value v28 stages.inflate.membrane.converged) | $(value v28 membrane.bend_angle.included) | $(value v28 membrane.bend_angle.deflection) | $(value v28 membrane.twist_angle) | $(value v28 membrane.volume) | $(value v28 membrane.energy.balance_error) | $axis |"
  done
}

pathstudy() {
  make_case w28 28x28-sealed
  echo "## 28x28 bend angle: tolerance, increments and ramp time (1 thread)"
  echo "| size_max / size_min | N | residual_tol / energy_tol | ramp_time | steps | membrane CPU s | converged | included deg | arm-axis included deg | twist deg | volume m3 | U J | U_b J | U + U_b - p V J |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  # mesh S / s, N, residual_tol, energy_tol, ramp_time (ms); the potential uses p = 15 kPa
  for s in "3 1 10 1e-7 1e-9 2" "3 1 10 1e-6 1e-8 16" "3 1 10 1e-6 1e-8 32" "3 1 5 1e-6 1e-8 32" \
           "3 1 20 1e-6 1e-8 16" "2 0.75 10 1e-8 1e-10 2" "2 0.75 40 1e-6 1e-8 2" "2 0.75 10 1e-6 1e-8 8" \
           "2 0.75 10 1e-6 1e-8 16" "2 0.75 5 1e-6 1e-8 32" "2 0.75 1 1e-6 1e-8 80" \
           "2 0.75 1 1e-6 1e-8 160" \
           "1.5 0.5 10 1e-6 1e-8 16" "1.5 0.5 5 1e-6 1e-8 32" "1.5 0.5 1 1e-6 1e-8 40" \
           "1.5 0.5 1 1e-6 1e-8 80" "1.5 0.5 1 1e-6 1e-8 160" "1 0.5 5 1e-6 1e-8 32" "1 0.5 1 1e-6 1e-8 80" \
           "1 0.5 1 1e-6 1e-8 160" "1 0.5 1 1e-6 1e-8 40" "1 0.5 1 1e-6 1e-8 20" "1 0.5 1 1e-6 1e-8 10" \
           "1 0.5 1 1e-6 1e-8 2"; do
    set -- $s
    run w28 --set "mesh.size_max=$1 mm" --set "mesh.size_min=$2 mm" --set solver.membrane.increments=$3 \
        --set solver.membrane.residual_tol=$4 --set solver.membrane.energy_tol=$5 \
        --set "solver.membrane.ramp_time=$6 ms" --set solver.membrane.max_steps=2000000 \
        --set solver.membrane.threads=1 || continue
    pot=$($py -c "import json; d=json.load(open('$work/w28/results/summary.json'))
v=lambda k: d['membrane'][k]['value'] if isinstance(d['membrane'][k], dict) else d['membrane'][k]
e=d['membrane']['energy']; g=lambda k: e[k]['value'] if isinstance(e[k], dict) else e[k]
print('%.6e | %.6e | %.7e' % (g('strain'), g('bending'), g('strain') + g('bending') - 15e3 * v('volume')))")
    echo "| $1 / $2 mm | $3 | $4 / $5 | $6 ms | $(value w28 membrane.steps) | $(value w28 membrane.cpu_time) | $(value w28 stages.inflate.membrane.converged) | $(value w28 membrane.bend_angle.included) | $(value w28 membrane.bend_angle.axis_included) | $(value w28 membrane.twist_angle) | $(value w28 membrane.volume) | $pot |"
  done
}

walltime() {
  make_case t28 28x28-sealed
  rep=${BENCH_REPEAT:-3}
  conv() { # size_max size_min ramp_ms threads
    run t28 --set "mesh.size_max=$1 mm" --set "mesh.size_min=$2 mm" --set solver.membrane.increments=1 \
        --set "solver.membrane.ramp_time=$3 ms" --set solver.membrane.max_steps=2000000 \
        --set solver.membrane.threads=$4
  }
  row() { # case label wall
    echo "| $2 | $(value $1 membrane.elements) | $(value $1 membrane.steps) | $(value $1 stages.inflate.membrane.converged) | $(value $1 membrane.bend_angle.included) | $(value $1 membrane.bend_angle.axis_included) | $(value $1 membrane.wall_time) | $(value $1 membrane.cpu_time) | $3 | $(cut -d' ' -f1 /proc/loadavg) |"
  }
  echo "## wall time to the converged 28x28 bend angle ($(nproc) cores, OMP_WAIT_POLICY=$OMP_WAIT_POLICY)"
  echo "| setting | elements | steps | converged | included deg | arm-axis included deg | membrane wall s | CPU s | whole run wall s | load (1 min, end) |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  walls=$work/walls.txt
  : > "$walls"
  make_case c28 28x28-converged
  i=0
  while [ $i -lt "$rep" ]; do # the bundled case as it is (1 / 0.35 mm, 50 ms, 2 threads)
    t0=$(date +%s.%N)
    run c28
    t1=$(date +%s.%N)
    w=$($py -c "print('%.1f' % ($t1 - $t0))")
    echo "$w" >> "$walls"
    row c28 "1 / 0.35 mm, the case's settings ($(value c28 membrane.method))" "$w"
    i=$((i + 1))
  done
  last=$(value c28 membrane.bend_angle.included)
  echo "median whole-run wall time of $rep: $($py -c "import statistics; print('%.1f s' % statistics.median(float(l) for l in open('$walls')))")"
  if [ "${BENCH_REFERENCE:-0}" = 1 ]; then
    conv 1 0.35 160 2
    row t28 "1 / 0.35 mm, 160 ms ramp (slow-loading limit), 2 threads" "-"
    slow=$(value t28 membrane.bend_angle.included)
    conv 0.5 0.25 80 2
    row t28 "0.5 / 0.25 mm, 80 ms ramp (the finest mesh), 2 threads" "-"
    fine=$(value t28 membrane.bend_angle.included)
    $py -c "print('1 / 0.35 mm with 50 ms: %+.3f deg from its 160 ms ramp, %+.3f deg from the finest mesh (goal: within 0.5)' % ($last - $slow, $last - $fine))"
  fi
}

designs() {
  echo "## the three designs (case settings)"
  echo "| design | a x b | converged | steps | CPU s | included deg | deflection deg | twist deg |"
  echo "|---|---|---|---|---|---|---|---|"
  n=1
  for d in 14x28 28x28-sealed 42x28; do
    make_case d$n $d
    run d$n
    echo "| $n | $d | $(value d$n membrane.converged) | $(value d$n membrane.steps) | $(value d$n membrane.cpu_time) | $(value d$n membrane.bend_angle.included) | $(value d$n membrane.bend_angle.deflection) | $(value d$n membrane.twist_angle) |"
    n=$((n + 1))
  done
}

sweep() {
  # the converged setting (cases/bend-diamond-28x28-converged), two points at a time on
  # one thread each; SWEEP_RAMPS="50 ms,80 ms" adds the path check of docs/membrane.md
  make_case s28 28x28-converged
  echo "## 28x28: bend angle against seal thickness t (r2i2 sweep, converged setting)"
  set -- --param 'geometry.heaters[0].width=1 mm,2 mm,3 mm,4 mm,5 mm'
  [ -n "${SWEEP_RAMPS:-}" ] && set -- --param "solver.membrane.ramp_time=$SWEEP_RAMPS" "$@"
  "$r2i2" sweep "$work/s28" --jobs 2 --set solver.membrane.threads=1 --set solver.membrane.method=explicit "$@" \
      --report membrane.bend_angle.included --report membrane.bend_angle.axis_included \
      --report membrane.bend_angle.deflection --report membrane.twist_angle --report membrane.steps \
      --report membrane.converged --report membrane.cpu_time
  cp "$work/s28/sweep/sweep.csv" ./sweep-seal-width.csv
  for f in "$work"/s28/sweep/*.png; do [ -e "$f" ] && cp "$f" .; done
  echo "(sweep.csv and the plots copied to $(pwd))"
}

quasistatic() {
  echo "## quasi-static against explicit, 28x28 ($(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg) at the start)"
  echo "| mesh | method (coarse levels) | unknowns or elements | included deg | twist deg | stable | lowest eigenvalue N/m | load steps | Newton its | factorisations | L entries | membrane wall s | assembly s | factor s | solves s | eigen s |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  for d in 28x28-sealed 28x28-converged; do
    make_case q$d $d
    for meth in explicit quasistatic quasistatic-nested; do
      case $meth in
        explicit) run q$d --set solver.membrane.method=explicit ;;
        quasistatic) run q$d --set solver.membrane.method=quasistatic --set solver.membrane.coarse_levels=0 ;;
        *) run q$d --set solver.membrane.method=quasistatic --set solver.membrane.coarse_levels=1 ;;
      esac
      k=stages.inflate.membrane
      if [ $meth != explicit ]; then
        echo "| $d | $meth ($(value q$d $k.coarse.levels)) | $(value q$d membrane.elements) | $(value q$d membrane.bend_angle.included) | $(value q$d membrane.twist_angle) | $(value q$d $k.stable) | $(value q$d $k.lowest_eigenvalue) | $(value q$d $k.load_steps) | $(value q$d $k.newton_iterations) | $(value q$d $k.hessian.factorizations) | $(value q$d $k.hessian.factor_entries) | $(value q$d membrane.wall_time) | $(value q$d $k.hessian.assembly.wall_time) | $(value q$d $k.hessian.factorization.wall_time) | $(value q$d $k.hessian.solves.wall_time) | $(value q$d $k.hessian.eigenvalue.wall_time) |"
      else
        echo "| $d | $meth | $(value q$d membrane.elements) | $(value q$d membrane.bend_angle.included) | $(value q$d membrane.twist_angle) | $(value q$d $k.stable) | $(value q$d $k.lowest_eigenvalue) | - | - | $(value q$d $k.hessian.factorizations) | - | $(value q$d membrane.wall_time) | - | - | - | - |"
      fi
    done
  done
}

case $what in
  quasistatic) quasistatic ;;
  bench) bench ;;
  converge) converge ;;
  continuation) continuation ;;
  designs) designs ;;
  meshstudy) meshstudy ;;
  pathstudy) pathstudy ;;
  sweep) sweep ;;
  walltime) walltime ;;
  all) bench; converge; designs; sweep ;;
  *) echo "usage: $0 [BUILD_DIR] [bench|converge|continuation|meshstudy|pathstudy|designs|sweep|walltime|quasistatic|all]" >&2; exit 64 ;;
esac
