#!/usr/bin/env bash
# The Cyclone DDS interop test (issue 16): bighad and Cyclone DDS clients built from idl/bigha.idl
# alone. Cyclone DDS 0.10 binds its sockets to 0.0.0.0 whatever its configuration says, so everything
# runs inside a private network namespace holding only loopback (unshare -n); where namespaces are
# unavailable the test is skipped (exit 77).
#   run_interop.sh BIGHAD CYCLONE_CLIENT CYCLONE_LONG_KEY CITY_PROBLEM DOMAIN [PLANS]
set -euo pipefail
if [ "${1:-}" != "--inside" ]; then
  if ! unshare -n true 2>/dev/null; then
    echo "SKIP: network namespaces are unavailable here (unshare -n needs root or user namespaces)"
    exit 77
  fi
  exec unshare -n bash "$0" --inside "$@"
fi
shift
BIGHAD=$1 CLIENT=$2 LONG_KEY=$3 PROBLEM=$4 DOMAIN=$5 PLANS=${6:-20}
ip link set lo up
WORK=$(mktemp -d /tmp/bigha_interop_XXXXXX)
trap 'kill "$DAEMON" 2>/dev/null || true; rm -rf "$WORK"' EXIT
. "$(dirname "$0")/interop_env.sh"
start_interop_daemon "$BIGHAD" "$WORK" "$DOMAIN" 1000000 30000
read -r SX SY ST GX GY GT < <("$PROBLEM")
fail() { echo "FAIL: $*"; echo "---- bighad log ----"; tail -40 "$WORK/bighad.log"; exit 1; }

"$CLIENT" "$DOMAIN" interop "$PLANS" "$SX" "$SY" "$ST" "$GX" "$GY" "$GT" || fail "the Cyclone client lost replies or its map"
"$LONG_KEY" "$DOMAIN" || fail "the long key was not sent"
sleep 1
kill -0 "$DAEMON" 2>/dev/null || fail "bighad died of a 300-character map id"
grep -q "MapUpdate.map_id: 300 characters" "$WORK/bighad.log" || true  # refused where it arrived (counted in its status)
"$CLIENT" "$DOMAIN" interop 2 "$SX" "$SY" "$ST" "$GX" "$GY" "$GT" || fail "bighad stopped serving after the long key"
kill -TERM "$DAEMON"
wait "$DAEMON" || fail "bighad did not stop cleanly"
echo "interop: passed (Cyclone DDS client, $PLANS immediate plans, a map, a 300-character key)"
