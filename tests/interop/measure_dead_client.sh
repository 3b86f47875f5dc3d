#!/usr/bin/env bash
# Dead-client detection with default QoS: a Cyclone DDS client (default participant QoS) runs a long
# request; it is SIGKILLed once EXECUTING; time until bighad logs "its client is gone".
# Hand-run, inside a loopback-only network namespace (Cyclone binds 0.0.0.0), e.g.
#   unshare -n bash -c "ip link set lo up && tests/interop/measure_dead_client.sh build/release 3"
set -euo pipefail
B=$1; RUNS=${2:-3}; DOMAIN=141
. "$(dirname "$0")/interop_env.sh"
W=$(mktemp -d); trap 'kill "${DAEMON:-}" 2>/dev/null || true; rm -rf "$W"' EXIT
start_interop_daemon "$B/service/bighad" "$W" $DOMAIN 5000000 60000
D=$DAEMON
read -r SX SY ST GX GY GT < <("$B/tests/interop/bigha_interop_city_problem")
for r in $(seq "$RUNS"); do
  before=$(grep -c "its client is gone" "$W/bighad.log" || true)
  "$B/tests/interop/bigha_cyclone_client" $DOMAIN interop 0 $SX $SY $ST $GX $GY $GT >"$W/c.out" 2>&1 &
  C=$!
  until grep -q executing "$W/c.out"; do sleep 0.01; done
  t0=$(date +%s.%N); kill -9 $C; wait $C 2>/dev/null || true
  until [ "$(grep -c "its client is gone" "$W/bighad.log" || true)" -gt "$before" ]; do sleep 0.01; done
  t1=$(date +%s.%N)
  echo "run $r: Cyclone client SIGKILL -> daemon ends its request: $(echo "$t1 - $t0" | bc) s"
done
grep "its client is gone" "$W/bighad.log" | tail -n "$RUNS"
kill -TERM $D; wait $D || true
