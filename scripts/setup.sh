#!/usr/bin/env bash
# r2i2 set-up on Debian 12: install what is missing, configure, build, then either
# run the bundled default case (`run`) or the whole test suite through ctest (`test`).
#
#   scripts/setup.sh run     # build and run cases/bend-diamond-28x28
#   scripts/setup.sh test    # build and run every test (ctest), also under ASan+UBSan,
#                            # then run the fuzzers for seconds each (clang, libFuzzer);
#                            # Release and Debug are built too; warnings are errors here
#
# As root, missing Debian packages are installed with apt-get; otherwise the script
# prints the apt-get line to run and exits with status 1.
set -euo pipefail

mode=${1:-run}
case "$mode" in
  run|test) ;;
  *) echo "usage: scripts/setup.sh run|test" >&2; exit 64 ;;
esac

top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"

packages=(gcc make cmake pkg-config
          libsundials-dev libsuitesparse-dev libgsl-dev libhdf5-dev hdf5-tools
          libgmsh-dev libgeos-dev libyaml-dev libcjson-dev libcairo2-dev
          python3 python3-meshio python3-h5py
          libopenblas0-pthread   # the BLAS behind CHOLMOD's supernodal factor (the membrane's Newton solver)
          libopenmpi-dev openmpi-bin)   # optional for the build: sweeps across MPI ranks
# test mode also fuzzes (clang's libFuzzer) and runs valgrind memcheck
if [ "$mode" = test ]; then
  packages+=(clang libclang-rt-14-dev libomp-dev valgrind)   # libomp-dev: OpenMP for clang
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]})); then
  if [ "$(id -u)" -eq 0 ]; then
    echo "r2i2 setup: installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -q
    apt-get install -y -q --no-install-recommends "${missing[@]}"
  else
    echo "r2i2 setup: these Debian packages are missing; install them with" >&2
    echo "  sudo apt-get update && sudo apt-get install -y --no-install-recommends ${missing[*]}" >&2
    exit 1
  fi
fi

jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DR2I2_WERROR=ON > build.log 2>&1 \
  || { cat build.log >&2; exit 1; }
cmake --build build -j "$jobs" >> build.log 2>&1 || { tail -n 60 build.log >&2; exit 1; }

# test: every build type must compile without a warning (gcc warns differently at -O0,
# -O2 and -O3: a Release-only format-truncation once broke a user's build), so Release and
# Debug trees are built too, warnings as errors; built only, the suite runs once below.
if [ "$mode" = test ]; then
  for type in Release Debug; do
    dir=build-$(echo "$type" | tr '[:upper:]' '[:lower:]')
    cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE="$type" -DR2I2_WERROR=ON >> build.log 2>&1 \
      || { tail -n 60 build.log >&2; exit 1; }
    cmake --build "$dir" -j "$jobs" >> build.log 2>&1 \
      || { echo "r2i2 setup: the $type build failed:" >&2; tail -n 60 build.log >&2; exit 1; }
  done
fi

if [ "$mode" = run ]; then
  # the explicit stages' two OpenMP threads wait passively at their barriers: faster alone
  # (docs/performance.md) and far faster beside other jobs
  OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}" ./build/r2i2 run cases/bend-diamond-28x28
  echo "r2i2 setup: results are in cases/bend-diamond-28x28/results/ (open fields.xdmf in ParaView;"
  echo "            summary.json, run.log, resolved.yaml and mesh.png beside it)"
  exit 0
fi

# The whole suite, then again under AddressSanitizer + UndefinedBehaviorSanitizer. The
# sanitized tree is a Debug build (asserts on) at -O1, as ASan's documentation suggests:
# the explicit membrane tests at -O0 took most of the suite's time (docs/robustness.md).
ctest --test-dir build --output-on-failure -j "$jobs"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_FLAGS_DEBUG="-g -O1" \
      -DR2I2_WERROR=ON -DR2I2_SANITIZE=ON >> build.log 2>&1 \
  || { tail -n 60 build.log >&2; exit 1; }
cmake --build build-asan -j "$jobs" >> build.log 2>&1 || { tail -n 60 build.log >&2; exit 1; }
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j "$jobs"

# The membrane kernels' array fallbacks (what a compiler without GCC 12's or clang's vector
# extensions builds) against the scalar kernels and across threads: the same tests on a
# tree built with -DR2I2_NO_VECTOR_EXT, warnings as errors.
cmake -S . -B build-novec -DCMAKE_BUILD_TYPE=RelWithDebInfo -DR2I2_WERROR=ON \
      -DCMAKE_C_FLAGS="-DR2I2_NO_VECTOR_EXT" >> build.log 2>&1 || { tail -n 60 build.log >&2; exit 1; }
cmake --build build-novec -j "$jobs" --target test_membrane_kernels test_membrane_lanes test_membrane_threads \
      >> build.log 2>&1 || { echo "r2i2 setup: the build without vector extensions failed:" >&2; tail -n 60 build.log >&2; exit 1; }
ctest --test-dir build-novec --output-on-failure -R "test_membrane_(kernels|lanes|threads)$"

# The fuzzers (tests/fuzz) built with clang + libFuzzer, ASan and UBSan, each run for a
# few seconds from its seed corpus (scripts/fuzz.sh is the long run). Warnings are
# enforced by the gcc builds above; clang warns differently.
cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=RelWithDebInfo -DR2I2_FUZZ=ON \
      -DR2I2_WERROR=OFF -DR2I2_FUZZ_SECONDS=10 >> build.log 2>&1 || { tail -n 60 build.log >&2; exit 1; }
cmake --build build-fuzz -j "$jobs" --target fuzz_case fuzz_svg fuzz_units test_fuzz_replay_case \
      test_fuzz_replay_svg test_fuzz_replay_units >> build.log 2>&1 || { tail -n 60 build.log >&2; exit 1; }
ctest --test-dir build-fuzz --output-on-failure -L fuzz
