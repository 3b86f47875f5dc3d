#!/usr/bin/env bash
# Dead-client detection with default QoS: a Cyclone DDS client (default participant QoS) runs a long
# request; it is SIGKILLed once EXECUTING; time until bighad logs "its client is gone".
# Hand-run, inside a loopback-only network namespace (Cyclone binds 0.0.0.0), e.g.
#   unshare -n bash -c "ip link set lo up && tests/interop/measure_dead_client.sh build/release 3"
set -euo pipefail
B=$1; RUNS=${2:-3}; DOMAIN=141
export CYCLONEDDS_URI='<CycloneDDS><Domain Id="any"><General><Interfaces><NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><Peers><Peer Address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>'
export SKIP_DEFAULT_XML_FILE=1
W=$(mktemp -d); trap 'kill "${D:-}" 2>/dev/null || true; rm -rf "$W"' EXIT
cat >"$W/bighad.pbtxt" <<CONFIG
name: "interop" pool: "default" slots: 2 queue_bound: 128
limits { max_map_cells: 4194304 max_maps: 8 max_path_states: 20000 max_expansions: 5000000 max_deadline_ms: 60000
         max_id_length: 64 max_requests_per_s_per_client: 200 max_request_burst_per_client: 200 max_queued_per_client: 200 }
defaults { max_expansions_per_direction: 20000 deadline_ms: 10000 }
builtin_maps { id: "city" generated: "city" resolution_m: 0.1 seed: 7 }
status_period_s: 0.5 log_level: "info"
CONFIG
"$B/service/bighad" --config "$W/bighad.pbtxt" --domain-id $DOMAIN >"$W/bighad.log" 2>&1 &
D=$!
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
