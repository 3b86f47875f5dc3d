#!/usr/bin/env bash
# Sets up the machine, builds bigha and runs every test stage; exits non-zero on the first failure:
#   1. Release: the whole CTest suite (core and service units, CLI, integration and fault tests over
#      loopback DDS, the 30 s soak, the experiment runner's smoke study).
#   2. ASan + UBSan (clang): core and service unit tests, then the service soak (bighad and its clients
#      instrumented) for BIGHA_SAN_SOAK_S seconds. The same build tree has the libFuzzer targets, so
#      stage 4 compiles nothing more.
#   3. ThreadSanitizer (clang): the concurrent search tests, the service unit tests and the service soak.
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
source "$ROOT/scripts/soak_env.sh"  # ASAN_ENV, TSAN_SOAK_ENV, san_soak
soak() {  # build dir, DDS domain
  clean_shm
  san_soak "$1" "$2" "$SAN_SOAK_S" "$SAN_CLIENTS"
  clean_shm
}
# Unity builds (CMake batches each library's sources into a few translation units): the headers are
# parsed once per batch, about a fifth less compile time here; test executables are one source each.
# The test executables reuse precompiled headers (tests/pch.cmake) and link with lld (CMakeLists.txt).
UNITY=(-DCMAKE_UNITY_BUILD=ON)
SAN_FLAGS=("${UNITY[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBIGHA_BUILD_BENCH=OFF -DBIGHA_BUILD_INTEGRATION_TESTS=OFF)
# The sanitizer trees carry line tables only (-gline-tables-only): every frame of a sanitizer report
# still has its function, file and line, inlined frames included, and the trees compile about a tenth
# faster than with full -g (variables for a debugger are what is left out).
# Stages 2 and 4 share one clang tree: ASan + UBSan everywhere, fuzzer coverage compiled in (libFuzzer
# itself is linked only into fuzz/), assertions on (-O2 without -DNDEBUG, as the fuzzers always had).
ASAN_FLAGS=("${SAN_FLAGS[@]}" -DCMAKE_CXX_COMPILER=clang++ -DBIGHA_SANITIZE=ON -DBIGHA_FUZZ=ON
            "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -gline-tables-only")
TSAN_FLAGS=("${SAN_FLAGS[@]}" -DCMAKE_CXX_COMPILER=clang++ -DBIGHA_TSAN=ON
            "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -gline-tables-only -DNDEBUG")
stage_times=()
t_stage=$(date +%s)
t_start=$t_stage
stage_done() {  # stage name, [build seconds]
  local now; now=$(date +%s)
  stage_times+=("$1 $((now - t_stage)) s${2:+ (build $2 s)}"); t_stage=$now
}
# Each stage's time, also when one fails (the failing stage is the last, unfinished, entry).
report_times() {
  local rc=$? now; now=$(date +%s)
  [ $rc -eq 0 ] || stage_times+=("(failed after $((now - t_stage)) s)")
  echo "== stage times: ${stage_times[*]:-none}; total $((now - t_start)) s"
}
trap report_times EXIT
timed_build() {  # cmake --build arguments (the build dir first); sets BUILD_S to its seconds
  local t0; t0=$(date +%s)
  cmake --build "$@"
  BUILD_S=$(( $(date +%s) - t0 ))
}

if want 1; then
echo "== 1. Release build and full test suite"
configure build/release "${UNITY[@]}" -DCMAKE_BUILD_TYPE=Release
timed_build build/release -j "$JOBS"
clean_shm
ctest --test-dir build/release -j "$JOBS" --output-on-failure --timeout 300
clean_shm
stage_done "release" "$BUILD_S"
fi

if want 2; then
echo "== 2. ASan + UBSan: core and service unit tests, service soak (${SAN_SOAK_S} s)"
configure build/asan "${ASAN_FLAGS[@]}"
timed_build build/asan -j "$JOBS"
export "${ASAN_ENV[@]}"
ctest --test-dir build/asan -j "$JOBS" -L "core|service" --output-on-failure --timeout 600
soak build/asan 192
unset ASAN_OPTIONS UBSAN_OPTIONS LSAN_OPTIONS
stage_done "asan+ubsan" "$BUILD_S"
fi

if want 3; then
echo "== 3. ThreadSanitizer: concurrent search, service units, service soak (${SAN_SOAK_S} s)"
configure build/tsan "${TSAN_FLAGS[@]}"
timed_build build/tsan -j "$JOBS" --target bigha_test_bi_igha bigha_service_tests bighad bigha-soak
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" "$ROOT/build/tsan/tests/bigha_test_bi_igha"
for t in "$ROOT"/build/tsan/tests/service/bigha_service_test_*; do
  [[ -f $t && -x $t ]] || continue  # not CTest's *_include.cmake files
  TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" "$t"
done
(export "${TSAN_SOAK_ENV[@]}"; soak build/tsan 191)
stage_done "tsan" "$BUILD_S"
fi

if want 4 && [ "$FUZZ_S" -gt 0 ]; then
  echo "== 4. libFuzzer: every target for ${FUZZ_S} s"
  configure build/asan "${ASAN_FLAGS[@]}"  # a no-op after stage 2
  BIGHA_FUZZ_BUILD=$ROOT/build/asan BIGHA_FUZZ_JOBS=${BIGHA_FUZZ_JOBS:-2} ./scripts/fuzz.sh "$FUZZ_S"
  stage_done "fuzz"
fi
echo "== all test stages passed: ${stage_times[*]}"
