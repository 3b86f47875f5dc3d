# Sourced by the interop scripts (run_interop.sh, measure_*.sh): Cyclone DDS on loopback only, finding
# the Fast DDS participants by unicast (loopback has no multicast), and one bighad for the clients.
export CYCLONEDDS_URI='<CycloneDDS><Domain Id="any"><General><Interfaces><NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><Peers><Peer Address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>'
export SKIP_DEFAULT_XML_FILE=1

# start_interop_daemon BIGHAD WORKDIR DOMAIN MAX_EXPANSIONS MAX_DEADLINE_MS: starts bighad "interop"
# (the generated city map, generous per-client rates) with its log in WORKDIR/bighad.log; sets DAEMON.
start_interop_daemon() {
  local bighad=$1 work=$2 domain=$3 max_expansions=$4 max_deadline_ms=$5
  cat >"$work/bighad.pbtxt" <<CONFIG
name: "interop" pool: "default" slots: 2 queue_bound: 128
limits { max_map_cells: 4194304 max_maps: 8 max_path_states: 20000 max_expansions: $max_expansions max_deadline_ms: $max_deadline_ms
         max_id_length: 64 max_requests_per_s_per_client: 200 max_request_burst_per_client: 200 max_queued_per_client: 200 }
defaults { max_expansions_per_direction: 20000 deadline_ms: 10000 }
builtin_maps { id: "city" generated: "city" resolution_m: 0.1 seed: 7 }
status_period_s: 0.5 log_level: "info"
CONFIG
  "$bighad" --config "$work/bighad.pbtxt" --domain-id "$domain" >"$work/bighad.log" 2>&1 &
  DAEMON=$!
}
