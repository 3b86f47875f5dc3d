#!/usr/bin/env bash
# The main job: set up the machine, build, start the planning daemon (bighad) on its embedded
# default configuration, plan through it on the embedded generated city map and, where
# ../shared/data is present, on the real Berlin street map and the race-2 off-road map, streaming
# every anytime solution and writing a PNG of each plan; then stop the daemon.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
JOBS=${BIGHA_JOBS:-2}
DATA=${BIGHA_DATA_DIR:-$ROOT/../shared/data}
OUT=${BIGHA_OUT:-$ROOT/out}
export BIGHA_DOMAIN_ID=${BIGHA_DOMAIN_ID:-42}
./scripts/setup.sh

echo "== building (Release)"
cmake -G Ninja -S . -B build/release -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build/release -j "$JOBS" --target bighad bigha
BIGHAD=build/release/service/bighad
BIGHA=build/release/client/bigha
mkdir -p "$OUT"
fastdds shm clean > /dev/null 2>&1 || true

echo "== starting bighad (embedded default configuration, DDS domain $BIGHA_DOMAIN_ID, loopback only)"
"$BIGHAD" --domain-id "$BIGHA_DOMAIN_ID" > "$OUT/bighad.log" 2>&1 &
DAEMON=$!
stop_daemon() {
  if kill -0 "$DAEMON" 2>/dev/null; then
    kill -TERM "$DAEMON" 2>/dev/null || true
    wait "$DAEMON" 2>/dev/null || true
  fi
  fastdds shm clean > /dev/null 2>&1 || true
}
trap stop_daemon EXIT
"$BIGHA" status --timeout 10

echo
echo "== plan on the embedded generated city map (kinematic car, Bi-IGHA*)"
"$BIGHA" plan --daemon --map-id city --png "$OUT/city.png"

if [ -d "$DATA/maps" ]; then
  echo
  echo "== publish the Berlin street map (Moving AI street maps, N. Sturtevant, ODC-By) and plan on it"
  "$BIGHA" map publish "$DATA/maps/street/Berlin_0_1024.map" --id berlin --resolution 0.1
  # --map gives the client its own copy of the map, to draw the PNG.
  "$BIGHA" plan --daemon --map-id berlin --map "$DATA/maps/street/Berlin_0_1024.map" \
    --start 94.5,82.9,-2.828 --goal 38.7,20.8,-0.632 --png "$OUT/berlin.png"
  echo
  echo "== publish the race-2 off-road map with elevation (IGHAStar repository, BSD-3) and plan a kinodynamic car"
  "$BIGHA" map publish "$DATA/maps/offroad/race-2.npy" --id race-2 --resolution 0.1
  "$BIGHA" plan --daemon --map-id race-2 --map "$DATA/maps/offroad/race-2.npy" --model kinodynamic_car \
    --start 5.6,42.3,-1.584,4.94 --goal 21.1,5.1,-0.608,4.52 --png "$OUT/race-2.png"
else
  echo "(no $DATA/maps: skipping the real maps)"
fi
echo
"$BIGHA" status --timeout 5
stop_daemon
trap - EXIT
echo "== done: pictures $(cd "$OUT" && ls *.png | tr '\n' ' ')in $OUT, daemon log $OUT/bighad.log"
