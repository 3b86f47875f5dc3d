#!/usr/bin/env bash
# N fresh Cyclone DDS clients, each writing K requests the moment it sees the daemon's status; sums
# lost replies (a request with no first status, or a counted solution that never arrived).
# Hand-run, inside a loopback-only network namespace (Cyclone binds 0.0.0.0), e.g.
#   unshare -n bash -c "ip link set lo up && tests/interop/measure_immediate.sh build/release 100 1"
set -uo pipefail
B=$1; N=${2:-100}; K=${3:-1}; DOMAIN=142
export CYCLONEDDS_URI='<CycloneDDS><Domain Id="any"><General><Interfaces><NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><Peers><Peer Address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>'
export SKIP_DEFAULT_XML_FILE=1
W=$(mktemp -d); trap 'kill "${D:-}" 2>/dev/null || true; rm -rf "$W"' EXIT
cat >"$W/bighad.pbtxt" <<CONFIG
name: "interop" pool: "default" slots: 2 queue_bound: 128
limits { max_map_cells: 4194304 max_maps: 8 max_path_states: 20000 max_expansions: 1000000 max_deadline_ms: 30000
         max_id_length: 64 max_requests_per_s_per_client: 200 max_request_burst_per_client: 200 max_queued_per_client: 200 }
defaults { max_expansions_per_direction: 20000 deadline_ms: 10000 }
builtin_maps { id: "city" generated: "city" resolution_m: 0.1 seed: 7 }
status_period_s: 0.5 log_level: "info"
CONFIG
"$B/service/bighad" --config "$W/bighad.pbtxt" --domain-id $DOMAIN >"$W/bighad.log" 2>&1 &
D=$!
read -r SX SY ST GX GY GT < <("$B/tests/interop/bigha_interop_city_problem")
lost=0; acc=0; plans=0; failed=0
for i in $(seq "$N"); do
  line=$("$B/tests/interop/bigha_cyclone_client" $DOMAIN interop $K $SX $SY $ST $GX $GY $GT 2>&1 | grep '^cyclone: plans')
  [ -n "$line" ] || { failed=$((failed+1)); continue; }
  l=$(sed -n 's/.*lost_replies=\([0-9]*\).*/\1/p' <<<"$line"); a=$(sed -n 's/.*accepted=\([0-9]*\).*/\1/p' <<<"$line")
  lost=$((lost+l)); acc=$((acc+a)); plans=$((plans+K))
  [ "$l" -gt 0 ] && echo "client $i: $line"
done
echo "FIGURE Cyclone: $N fresh clients x $K immediate plans = $plans plans: $acc saw ACCEPTED, $lost replies lost, $failed clients without a result line"
grep -c "no plan_status reader" "$W/bighad.log" | sed 's/^/unmatched cancels in the daemon log: /'
kill -TERM $D; wait $D || true
