#!/bin/sh
# valgrind memcheck on the default case: `r2i2 check` and `r2i2 mesh` of a copy of
# cases/bend-diamond-28x28 must report no memory error and no leak of r2i2's (exit 3 is
# valgrind's error status here). Library caches are named in tests/valgrind.supp. The
# mesh is coarsened (same code paths, a third of the triangles) to keep the test near
# 30 s; docs/robustness.md gives the command for the case as it is.
set -eu
valgrind=$1
supp="$R2I2_SOURCE_DIR/tests/valgrind.supp"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/r2i2-memcheck-XXXXXX")
trap 'rm -rf "$tmp"' EXIT
cp -r "$R2I2_SOURCE_DIR/cases/bend-diamond-28x28" "$tmp/case"
rm -rf "$tmp/case"/results*
for cmd in check mesh; do
  if ! "$valgrind" -q --leak-check=full --errors-for-leak-kinds=definite,indirect,possible \
       --error-exitcode=3 --suppressions="$supp" \
       "$R2I2_BINARY" "$cmd" "$tmp/case" --no-progress -q \
       --set "mesh.size_min=1.5 mm" --set "mesh.size_max=6 mm" > "$tmp/$cmd.out" 2> "$tmp/$cmd.err"; then
    echo "test_memcheck: valgrind r2i2 $cmd failed:" >&2
    cat "$tmp/$cmd.err" >&2
    exit 1
  fi
  grep -v "^r2i2: warning" "$tmp/$cmd.err" >&2 || true
  echo "test_memcheck: r2i2 $cmd: no memory error, no leak"
done
