#!/usr/bin/env bash
# Sets up the machine, builds bigha and runs every test stage; exits non-zero on the first failure:
#   1. Release: the whole CTest suite (core and service units, CLI, integration and fault tests over
#      loopback DDS, the 30 s soak, the experiment runner's smoke study).
#   2. ASan + UBSan: core and service unit tests, then the service soak (bighad and its clients
#      instrumented) for BIGHA_SAN_SOAK_S seconds.
#   3. ThreadSanitizer: the concurrent search tests, the service unit tests and the service soak.
#   4. libFuzzer: every fuzz target for BIGHA_FUZZ_S seconds (default 60) over its seed corpus.
# Environment: BIGHA_JOBS (2) build jobs; BIGHA_SAN_SOAK_S (20); BIGHA_SAN_CLIENTS (4);
# BIGHA_FUZZ_S (60; 0 skips stage 4); BIGHA_FUZZ_JOBS (2) targets fuzzed at once;
# BIGHA_TEST_STAGES ("1 2 3 4") the stages to run.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
JOBS=${BIGHA_JOBS:-2}
SAN_SOAK_S=${BIGHA_SAN_SOAK_S:-20}
SAN_CLIENTS=${BIGHA_SAN_CLIENTS:-4}
FUZZ_S=${BIGHA_FUZZ_S:-60}
STAGES=" ${BIGHA_TEST_STAGES:-1 2 3 4} "
want() { [[ $STAGES == *" $1 "* ]]; }
export SKIP_DEFAULT_XML_FILE=1
./scripts/setup.sh

clean_shm() { command -v fastdds >/dev/null && fastdds shm clean >/dev/null 2>&1 || true; }
configure() {  # build dir, cmake flags...
  local dir=$1; shift
  mkdir -p build
  cmake -G Ninja -S . -B "$dir" "$@" > "$dir.configure.log" 2>&1 || { cat "$dir.configure.log"; exit 1; }
  rm -f "$dir.configure.log"
}
# The service soak against one sanitizer build's bighad (the soak client is instrumented too). A
# sanitizer report fails it: the soak scans the daemon's log and checks its exit status.
soak() {  # build dir, DDS domain
  clean_shm
  BIGHA_DOMAIN_ID=$2 "$ROOT/$1/tests/soak/bigha-soak" --duration "$SAN_SOAK_S" --clients "$SAN_CLIENTS" \
    --warmup "$((SAN_SOAK_S / 2))" --max-rss-growth 1000
  clean_shm
}
SAN_FLAGS=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DBIGHA_BUILD_BENCH=OFF -DBIGHA_BUILD_INTEGRATION_TESTS=OFF)
stage_times=()
t_stage=$(date +%s)
stage_done() { local now; now=$(date +%s); stage_times+=("$1 $((now - t_stage)) s"); t_stage=$now; }

if want 1; then
echo "== 1. Release build and full test suite"
configure build/release -DCMAKE_BUILD_TYPE=Release
cmake --build build/release -j "$JOBS"
clean_shm
ctest --test-dir build/release -j "$JOBS" --output-on-failure --timeout 300
clean_shm
stage_done "release"
fi

if want 2; then
echo "== 2. ASan + UBSan: core and service unit tests, service soak (${SAN_SOAK_S} s)"
configure build/asan "${SAN_FLAGS[@]}" -DBIGHA_SANITIZE=ON
cmake --build build/asan -j "$JOBS"
# fontconfig (cairo's text) keeps its caches until exit: tests/lsan.supp matches only its allocations.
export ASAN_OPTIONS=detect_leaks=1:new_delete_type_mismatch=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$ROOT/tests/lsan.supp:print_suppressions=0
ctest --test-dir build/asan -j "$JOBS" -L "core|service" --output-on-failure --timeout 600
soak build/asan 192
unset ASAN_OPTIONS UBSAN_OPTIONS LSAN_OPTIONS
stage_done "asan+ubsan"
fi

if want 3; then
echo "== 3. ThreadSanitizer: concurrent search, service units, service soak (${SAN_SOAK_S} s)"
configure build/tsan "${SAN_FLAGS[@]}" -DBIGHA_TSAN=ON
cmake --build build/tsan -j "$JOBS" --target bigha_test_bi_igha bigha_service_tests bighad bigha-soak
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" "$ROOT/build/tsan/tests/bigha_test_bi_igha"
for t in "$ROOT"/build/tsan/tests/service/bigha_service_test_*; do
  [[ -f $t && -x $t ]] || continue  # not CTest's *_include.cmake files
  TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" "$t"
done
TSAN_OPTIONS="suppressions=$ROOT/tests/soak/tsan.supp halt_on_error=0 second_deadlock_stack=1 report_signal_unsafe=0" \
  soak build/tsan 191
stage_done "tsan"
fi

if want 4 && [ "$FUZZ_S" -gt 0 ]; then
  echo "== 4. libFuzzer: every target for ${FUZZ_S} s"
  BIGHA_FUZZ_JOBS=${BIGHA_FUZZ_JOBS:-2} ./scripts/fuzz.sh "$FUZZ_S"
  stage_done "fuzz"
fi
echo "== all test stages passed: ${stage_times[*]}"
