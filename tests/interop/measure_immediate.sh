#!/usr/bin/env bash
# N fresh Cyclone DDS clients, each writing K requests the moment it sees the daemon's status; sums
# lost replies (a request with no first status, or a counted solution that never arrived).
# Hand-run, inside a loopback-only network namespace (Cyclone binds 0.0.0.0), e.g.
#   unshare -n bash -c "ip link set lo up && tests/interop/measure_immediate.sh build/release 100 1"
set -uo pipefail
B=$1; N=${2:-100}; K=${3:-1}; DOMAIN=142
. "$(dirname "$0")/interop_env.sh"
W=$(mktemp -d); trap 'kill "${DAEMON:-}" 2>/dev/null || true; rm -rf "$W"' EXIT
start_interop_daemon "$B/service/bighad" "$W" $DOMAIN 1000000 30000
D=$DAEMON
read -r SX SY ST GX GY GT < <("$B/tests/interop/bigha_interop_city_problem")
lost=0; acc=0; plans=0; failed=0; delays=()
for i in $(seq "$N"); do
  line=$("$B/tests/interop/bigha_cyclone_client" $DOMAIN interop $K $SX $SY $ST $GX $GY $GT 2>&1 | grep '^cyclone: plans')
  [ -n "$line" ] || { failed=$((failed+1)); continue; }
  l=$(sed -n 's/.*lost_replies=\([0-9]*\).*/\1/p' <<<"$line"); a=$(sed -n 's/.*accepted=\([0-9]*\).*/\1/p' <<<"$line")
  lost=$((lost+l)); acc=$((acc+a)); plans=$((plans+K))
  d=$(sed -n 's/.*solution0_delay_ms=\([-0-9.]*\).*/\1/p' <<<"$line"); [ -n "$d" ] && delays+=("$d")
  [ "$l" -gt 0 ] && echo "client $i: $line"
done
echo "FIGURE Cyclone: $N fresh clients x $K immediate plans = $plans plans: $acc saw ACCEPTED, $lost replies lost, $failed clients without a result line"
printf '%s\n' "${delays[@]}" | sort -g | awk '
  function at(p,  k) { k = int(NR * p) + 1; if (k > NR) k = NR; return d[k] }
  { d[NR] = $1; if ($1 >= 0 && $1 <= 5) w++ }
  END { if (NR) printf "FIGURE Cyclone solution 0 delay (ms, per client the largest of its plans; -1: none): p50 %.1f p90 %.1f p99 %.1f max %.1f, within 5 ms %d of %d\n", at(0.5), at(0.9), at(0.99), d[NR], w, NR }'
grep -c "no plan_status reader" "$W/bighad.log" | sed 's/^/unmatched cancels in the daemon log: /'
kill -TERM $D; wait $D || true
