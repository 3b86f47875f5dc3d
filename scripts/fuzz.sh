#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ (clang, -fsanitize=fuzzer,address,undefined) in build/fuzz and
# runs each for SECONDS (default 60) over a copy of its seed corpus fuzz/corpus/<target>/,
# BIGHA_FUZZ_JOBS targets at a time (default 1). Prints executions per second per target (libFuzzer's
# final stats) and exits non-zero if any target crashed, hung (-timeout=10), ran out of memory
# (-rss_limit_mb=2048) or broke a contract; the crashing inputs are kept in build/fuzz/artifacts/
# (reproduce: build/fuzz/fuzz/<target> <file>).
#   scripts/fuzz.sh [seconds_per_target]      BIGHA_FUZZ_TARGETS="fuzz_png fuzz_npy" to run a subset
# BIGHA_FUZZ_BUILD=DIR uses a build tree already configured with -DBIGHA_FUZZ=ON instead (scripts/test.sh
# passes its ASan + UBSan stage's tree, which it configures that way, so the sources compile once).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
SECONDS_PER_TARGET=${1:-60}
JOBS=${BIGHA_JOBS:-2}
BUILD=${BIGHA_FUZZ_BUILD:-$ROOT/build/fuzz}

# clang 14 and its runtime (libFuzzer lives in libclang-rt-14-dev); scripts/setup.sh lists them too.
if ! command -v clang++ >/dev/null || ! dpkg-query -W -f='${Status}' libclang-rt-14-dev 2>/dev/null | grep -q "install ok installed"; then
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y --no-install-recommends clang libclang-rt-14-dev
fi

echo "== fuzz build (clang, ASan + UBSan + libFuzzer) in ${BUILD#$ROOT/}"
if [ -n "${BIGHA_FUZZ_BUILD:-}" ]; then
  grep -q '^BIGHA_FUZZ:BOOL=ON' "$BUILD/CMakeCache.txt" 2>/dev/null \
    || { echo "fuzz: BIGHA_FUZZ_BUILD=$BUILD is not a build tree configured with -DBIGHA_FUZZ=ON"; exit 1; }
else
  # RelWithDebInfo without -DNDEBUG: assertions stay on.
  cmake -G Ninja -S . -B "$BUILD" -DCMAKE_CXX_COMPILER=clang++ -DBIGHA_FUZZ=ON -DBIGHA_BUILD_BENCH=OFF \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g" > "$BUILD.configure.log" 2>&1 \
    || { cat "$BUILD.configure.log"; exit 1; }
  rm -f "$BUILD.configure.log"
fi
cmake --build "$BUILD" -j "$JOBS" --target bigha_fuzz_all

TARGETS=${BIGHA_FUZZ_TARGETS:-"fuzz_movingai fuzz_png fuzz_npy fuzz_ros_map fuzz_config fuzz_request fuzz_map_update fuzz_wire_guard"}
WORK=$BUILD/run
ARTIFACTS=$BUILD/artifacts
rm -rf "$WORK"
mkdir -p "$WORK/tmp" "$ARTIFACTS"
export TMPDIR=$WORK/tmp  # the loaders' scratch files (fuzz_support.hpp)
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:new_delete_type_mismatch=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# One target: its log, summary line and exit status go to $WORK/<target>.{log,summary,rc}.
run_target() {
  local t=$1 bin=$BUILD/fuzz/$1 rc=0
  if [ ! -x "$bin" ]; then
    echo "fuzz: $bin was not built"
    echo 1 > "$WORK/$t.rc"
    printf '%-16s not built\n' "$t" > "$WORK/$t.summary"
    return
  fi
  cp -r "fuzz/corpus/$t" "$WORK/$t.corpus"
  echo "== $t: ${SECONDS_PER_TARGET} s over $(ls "$WORK/$t.corpus" | wc -l) seeds"
  "$bin" "$WORK/$t.corpus" -max_total_time="$SECONDS_PER_TARGET" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$ARTIFACTS/$t-" > "$WORK/$t.log" 2>&1 || rc=$?
  local runs rate rss
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$WORK/$t.log")
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$WORK/$t.log")
  rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$WORK/$t.log")
  if [ "$rc" -ne 0 ]; then
    echo "fuzz: $t FAILED (exit $rc); the end of its log ($WORK/$t.log):"
    tail -40 "$WORK/$t.log"
    ls "$ARTIFACTS"/"$t"-* 2>/dev/null || true
  fi
  printf '%-16s %10s exec/s %10s runs %6s MB peak RSS  %s\n' "$t" "${rate:-?}" "${runs:-?}" "${rss:-?}" \
    "$([ "$rc" -eq 0 ] && echo ok || echo FAILED)" > "$WORK/$t.summary"
  echo "$rc" > "$WORK/$t.rc"
}

# BIGHA_FUZZ_JOBS targets at a time (default 1: exec/s figures are per core).
PARALLEL=${BIGHA_FUZZ_JOBS:-1}
for t in $TARGETS; do
  while [ "$(jobs -rp | wc -l)" -ge "$PARALLEL" ]; do wait -n || true; done
  run_target "$t" &
done
wait
failed=()
summary=()
for t in $TARGETS; do
  summary+=("$(cat "$WORK/$t.summary" 2>/dev/null || printf '%-16s no result' "$t")")
  [ "$(cat "$WORK/$t.rc" 2>/dev/null || echo 1)" -eq 0 ] || failed+=("$t")
done
echo "== fuzz summary (${SECONDS_PER_TARGET} s per target)"
printf '%s\n' "${summary[@]}"
if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz: failures in ${failed[*]}"
  exit 1
fi
echo "fuzz: no crashes"
