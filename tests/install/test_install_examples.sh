#!/usr/bin/env bash
# The installable package as another project meets it: `cmake --install` of this (already built) tree
# into a fresh prefix, examples/ configured and built as a separate CMake project with find_package(bigha),
# then both programs run: in-process, and through the installed bighad (loopback, $BIGHA_DOMAIN_ID).
# Nothing of the project is rebuilt; the times of each step are printed.
set -u
CMAKE=$1
BUILD_DIR=$2
SOURCE_DIR=$3
TMP=$(mktemp -d)
DAEMON=
cleanup() {
  if [ -n "$DAEMON" ]; then kill -TERM "$DAEMON" 2>/dev/null; wait "$DAEMON" 2>/dev/null; fi
  rm -rf "$TMP"
}
trap cleanup EXIT
now() { date +%s.%N; }
step() {  # step NAME command...: runs it, prints its time, stops the test when it fails
  local name=$1 t0 t1
  shift
  t0=$(now)
  if ! "$@" >"$TMP/step.log" 2>&1; then echo "FAIL: $name"; cat "$TMP/step.log"; exit 1; fi
  t1=$(now)
  printf 'install-test: %-28s %6.2f s\n' "$name" "$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')"
}
PREFIX=$TMP/prefix
step "cmake --install" "$CMAKE" --install "$BUILD_DIR" --prefix "$PREFIX"
for f in include/bigha/core/planner.hpp include/bigha/client/client.hpp lib/cmake/bigha/bighaConfig.cmake bin/bighad bin/bigha; do
  [ -e "$PREFIX/$f" ] || { echo "FAIL: $f is not installed"; exit 1; }
done
step "configure examples/" "$CMAKE" -G Ninja -S "$SOURCE_DIR/examples" -B "$TMP/examples" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$PREFIX"
step "build examples/" "$CMAKE" --build "$TMP/examples" -j2
step "run plan_in_process" "$TMP/examples/plan_in_process"
grep -q "^best cost" "$TMP/step.log" || { echo "FAIL: plan_in_process printed no best cost"; cat "$TMP/step.log"; exit 1; }
if [ -x "$TMP/examples/plan_through_daemon" ]; then
  "$PREFIX/bin/bighad" --name install-test >"$TMP/daemon.log" 2>&1 &
  DAEMON=$!
  step "run plan_through_daemon" "$TMP/examples/plan_through_daemon"
  grep -q "^SUCCEEDED" "$TMP/step.log" || { echo "FAIL: plan_through_daemon"; cat "$TMP/step.log" "$TMP/daemon.log"; exit 1; }
fi
echo "install-test: 1 passed, 0 failed"
