#!/usr/bin/env bash
# The long fuzz run "for the record" (docs/robustness.md): build the libFuzzer targets
# with clang (-DR2I2_FUZZ=ON: ASan + UBSan + coverage) and run each for SECONDS from the
# seed corpus in tests/fuzz/corpus/, growing a working corpus in BUILD/fuzz-corpus/.
#
#   scripts/fuzz.sh [SECONDS [TARGET...]]     # default 300 s each; targets case svg units
#   R2I2_FUZZ_BUILD=/tmp/build-fuzz scripts/fuzz.sh 60 svg
#
# Prints, per target, the executions, the corpus size and the coverage reached; any
# crash, leak, timeout or out-of-memory input is kept in BUILD/fuzz-artifacts/ and makes
# the script exit 1. Reproduce one with BUILD/tests/fuzz/fuzz_TARGET FILE.
set -euo pipefail

top=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-300}
shift || true
targets=("$@")
((${#targets[@]})) || targets=(case svg units)
build=${R2I2_FUZZ_BUILD:-$top/build-fuzz}

command -v clang >/dev/null || { echo "fuzz.sh: clang is not installed (scripts/setup.sh test installs it)" >&2; exit 1; }
cmake -S "$top" -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DR2I2_FUZZ=ON -DR2I2_WERROR=OFF > "$build.log" 2>&1 || { tail -n 40 "$build.log" >&2; exit 1; }
cmake --build "$build" -j 2 $(printf -- '--target fuzz_%s ' "${targets[@]}") >> "$build.log" 2>&1 \
  || { tail -n 40 "$build.log" >&2; exit 1; }

mkdir -p "$build/fuzz-artifacts"
status=0
report="$build/fuzz-report.txt"
: > "$report"
for t in "${targets[@]}"; do
  work="$build/fuzz-corpus/$t"
  mkdir -p "$work"
  log="$build/fuzz-$t.log"
  echo "fuzz.sh: fuzz_$t for $seconds s (log $log)"
  set +e
  "$build/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$build/fuzz-artifacts/$t-" \
      "$work" "$top/tests/fuzz/corpus/$t" > "$log" 2>&1
  rc=$?
  set -e
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -n 1 || true)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -n 1 || true)
  files=$(find "$work" -type f | wc -l)
  arts=$(find "$build/fuzz-artifacts" -name "$t-*" -type f | wc -l)
  line="fuzz_$t: ${seconds} s, ${execs:-?} executions, corpus $files files, $cov, $ft, exit $rc, $arts artifact(s)"
  echo "$line" | tee -a "$report"
  if [ "$rc" -ne 0 ] || [ "$arts" -ne 0 ]; then
    status=1
    grep -E "ERROR|SUMMARY|Test unit written|fuzz:" "$log" | head -n 20 >&2 || true
  fi
done
echo "fuzz.sh: report in $report"
exit $status
