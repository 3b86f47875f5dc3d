#!/usr/bin/env bash
# Repeats the suite's checks to find flaky verdicts, by hand (not part of scripts/test.sh):
#   scripts/flake_hunt.sh release N [--load]     ctest --repeat until-fail:N over the Release suite
#   scripts/flake_hunt.sh asan-soak N [--load]   the ASan + UBSan service soak N times
#   scripts/flake_hunt.sh tsan-soak N [--load]   the ThreadSanitizer service soak N times
# --load runs a CPU-bound process beside it (one busy core: a loaded CI machine). Builds nothing: run
# scripts/test.sh (or the stage you need) first. Every run appends one line to build/flake_hunt.log
# (mode, load, verdict, the soak's last line or ctest's summary), and a repeated call resumes: it counts
# the runs of that mode and load already logged and runs only the rest. A failing run's whole output is
# kept in build/flake_hunt/<mode>-<load>-<n>.log.
# Environment: BIGHA_SAN_SOAK_S (20) and BIGHA_SAN_CLIENTS (4), as scripts/test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
MODE=${1:?usage: scripts/flake_hunt.sh release|asan-soak|tsan-soak N [--load]}
N=${2:?usage: scripts/flake_hunt.sh release|asan-soak|tsan-soak N [--load]}
LOAD=idle
[ "${3:-}" = "--load" ] && LOAD=loaded
SAN_SOAK_S=${BIGHA_SAN_SOAK_S:-20}
SAN_CLIENTS=${BIGHA_SAN_CLIENTS:-4}
LOG=$ROOT/build/flake_hunt.log
KEEP=$ROOT/build/flake_hunt
mkdir -p "$KEEP"
touch "$LOG"
export SKIP_DEFAULT_XML_FILE=1

hog_pid=""
stop_hog() { [ -z "$hog_pid" ] || kill "$hog_pid" 2>/dev/null || true; }
trap stop_hog EXIT
if [ "$LOAD" = loaded ]; then
  bash -c 'while :; do :; done' &
  hog_pid=$!
fi

clean_shm() { fastdds shm clean >/dev/null 2>&1 || true; }
source "$ROOT/scripts/soak_env.sh"  # ASAN_ENV, TSAN_SOAK_ENV, san_soak (as scripts/test.sh runs them)
one_run() {  # output file; runs one repetition, returns its exit status
  local out=$1
  case $MODE in
    release)
      clean_shm
      ctest --test-dir build/release -j 2 --timeout 300 --repeat until-fail:"$N" --output-on-failure > "$out" 2>&1 ;;
    asan-soak)
      clean_shm
      (export "${ASAN_ENV[@]}"; san_soak build/asan 192 "$SAN_SOAK_S" "$SAN_CLIENTS") > "$out" 2>&1 ;;
    tsan-soak)
      clean_shm
      (export "${TSAN_SOAK_ENV[@]}"; san_soak build/tsan 191 "$SAN_SOAK_S" "$SAN_CLIENTS") > "$out" 2>&1 ;;
    *) echo "flake_hunt: unknown mode '$MODE'" >&2; exit 2 ;;
  esac
}

# ctest repeats each test itself: one logged run. A soak: one logged line per run.
total=$N
[ "$MODE" = release ] && total=1
done_runs=$(grep -c "^$MODE $LOAD " "$LOG" || true)
for ((i = done_runs + 1; i <= total; i++)); do
  out=$KEEP/$MODE-$LOAD-$i.log
  t0=$(date +%s)
  rc=0
  one_run "$out" || rc=$?
  secs=$(( $(date +%s) - t0 ))
  if [ "$MODE" = release ]; then
    summary=$(grep -E "tests passed|tests failed" "$out" | tail -1)
  else
    summary=$(grep "^soak: requests=" "$out" | tail -1)
  fi
  verdict=$([ $rc -eq 0 ] && echo pass || echo "FAIL($rc)")
  echo "$MODE $LOAD $i/$total $verdict ${secs}s ${summary:-no summary}" | tee -a "$LOG"
  [ $rc -ne 0 ] || rm -f "$out"
done
clean_shm
echo "flake_hunt: $MODE $LOAD: $(grep -c "^$MODE $LOAD .* pass " "$LOG" || true) passed, $(grep -c "^$MODE $LOAD .* FAIL" "$LOG" || true) failed"
