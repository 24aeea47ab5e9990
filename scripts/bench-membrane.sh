#!/bin/sh
# Membrane benchmark and studies (long runs: not part of ctest).
#
#   scripts/bench-membrane.sh [BUILD_DIR] [bench|converge|designs|sweep|all]
#
# bench:    triangle-steps per second, 1 and 2 threads, the 28x28 actuator meshed
#           uniformly at 1 mm and 0.5 mm (1000 steps each, no convergence needed)
# converge: wall time to a converged 28x28 bend angle with the case's settings, at
#           two mesh sizes
# designs:  bend angles of the three designs (14x28, 28x28, 42x28)
# sweep:    28x28 bend angle against seal thickness t = 1..5 mm (the trace width;
#           the leads are moved with it so that they stay on the band)
#
# The 28x28 prescribed-seal actuator is cases/bend-diamond-14x28 with the span and the
# electrodes moved to a = 28 mm (cases/bend-diamond-28x28 itself runs the
# whole seal/cool/inflate chain). Results go to a temporary folder; a table on stdout.
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
what=${2:-all}
r2i2=$build/r2i2
py=/usr/bin/python3
[ -x "$r2i2" ] || { echo "bench-membrane: no r2i2 binary in $build" >&2; exit 66; }
work=$(mktemp -d /tmp/r2i2-bench-membrane.XXXXXX)
trap 'rm -rf "$work"' EXIT

make_case() { # name span_a [trace width t, mm]
  mkdir -p "$work/$1"
  t=${3:-3}
  # the leads run from each junction 0.5 t inward (on the band for any t)
  half=$($py -c "print($2/2)"); inner=$($py -c "print($2/2-0.5*$t)"); ninner=$($py -c "print(14-0.5*$t)")
  sed -e "s/span: \[14 mm, 28 mm\]/span: [$2 mm, 28 mm]/" \
      -e "s/width: 3 mm/width: $t mm/" \
      -e "s/\[\[7.0, 0\], \[4.5, 0\]\]/[[$half, 0], [$inner, 0]]/" \
      -e "s/\[\[-7.0, 0\], \[-4.5, 0\]\]/[[-$half, 0], [-$inner, 0]]/" \
      -e "s/\[\[0, 14\], \[0, 11.5\]\]/[[0, 14], [0, $ninner]]/" \
      -e "s/\[\[0, -14\], \[0, -11.5\]\]/[[0, -14], [0, -$ninner]]/" \
      -e "s/^name: .*/name: $1/" \
      "$here/cases/bend-diamond-14x28/case.yaml" > "$work/$1/case.yaml"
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
  make_case b28 28
  echo "## triangle-steps per second (28x28, 1000 steps)"
  echo "| mesh size | elements | hinges | threads | wall s | CPU s | triangle-steps per wall s | per CPU s |"
  echo "|---|---|---|---|---|---|---|---|"
  for h in 1 0.5; do
    for th in 1 2; do
      run b28 --set "mesh.size_max=$h mm" --set "mesh.size_min=$h mm" --set solver.membrane.max_steps=1000 \
          --set solver.membrane.threads=$th
      echo "| $h mm | $(value b28 membrane.elements) | $(value b28 membrane.hinges) | $th | $(value b28 membrane.wall_time) | $(value b28 membrane.cpu_time) | $(value b28 membrane.triangle_steps_per_second) | $(value b28 membrane.triangle_steps_per_cpu_second) |"
    done
  done
}

converge() {
  make_case c28 28
  echo "## converged 28x28 bend angle against mesh size (1 thread)"
  echo "| size_max / size_min | elements | steps | membrane wall s | membrane CPU s | run wall s | included deg | deflection deg |"
  echo "|---|---|---|---|---|---|---|---|"
  for s in "3 1" "2 0.75"; do
    set -- $s
    run c28 --set "mesh.size_max=$1 mm" --set "mesh.size_min=$2 mm"
    echo "| $1 / $2 mm | $(value c28 membrane.elements) | $(value c28 membrane.steps) | $(value c28 membrane.wall_time) | $(value c28 membrane.cpu_time) | $(value c28 wall_time) | $(value c28 membrane.bend_angle.included) | $(value c28 membrane.bend_angle.deflection) |"
  done
}

designs() {
  echo "## the three designs (case settings)"
  echo "| design | a x b | converged | steps | CPU s | included deg | deflection deg | twist deg |"
  echo "|---|---|---|---|---|---|---|---|"
  n=1
  for a in 14 28 42; do
    if [ $a = 28 ]; then
      make_case d$a $a
    else
      mkdir -p "$work/d$a" && cp "$here/cases/bend-diamond-${a}x28/case.yaml" "$work/d$a/"
    fi
    run d$a
    echo "| $n | $a x 28 | $(value d$a membrane.converged) | $(value d$a membrane.steps) | $(value d$a membrane.cpu_time) | $(value d$a membrane.bend_angle.included) | $(value d$a membrane.bend_angle.deflection) | $(value d$a membrane.twist_angle) |"
    n=$((n + 1))
  done
}

sweep() {
  echo "## 28x28: bend angle against seal thickness t"
  echo "| t mm | converged | steps | included deg | deflection deg |"
  echo "|---|---|---|---|---|"
  for t in 1 2 3 4 5; do
    make_case s28 28 $t
    run s28
    echo "| $t | $(value s28 membrane.converged) | $(value s28 membrane.steps) | $(value s28 membrane.bend_angle.included) | $(value s28 membrane.bend_angle.deflection) |"
  done
}

case $what in
  bench) bench ;;
  converge) converge ;;
  designs) designs ;;
  sweep) sweep ;;
  all) bench; converge; designs; sweep ;;
  *) echo "usage: $0 [BUILD_DIR] [bench|converge|designs|sweep|all]" >&2; exit 64 ;;
esac
