#!/usr/bin/env bash
# bigha through a real bighad (its own DDS domain, loopback): the daemon's JSON Lines follow the same
# event schema as offline planning (docs/events.schema.json): status, solutions with their path, done
# (solved and rejected), daemon (bigha status) and error events, every line valid.
set -u
BIGHA=$1
BIGHAD=$2
SCHEMA=$3
VALIDATE="/usr/bin/python3 $(dirname "$0")/validate_events.py $SCHEMA"
TMP=$(mktemp -d)
"$BIGHAD" --name cli-test >"$TMP/daemon.log" 2>&1 &
DAEMON=$!
trap 'kill -TERM $DAEMON 2>/dev/null; wait $DAEMON 2>/dev/null; rm -rf "$TMP"' EXIT
failures=0
pass=0
check() {  # check NAME WANT_STATUS GOT_STATUS
  if [ "$2" -eq "$3" ]; then pass=$((pass + 1)); else echo "FAIL: $1: status $3 (want $2)"; failures=$((failures + 1)); fi
}

"$BIGHA" status --json --timeout 30 >"$TMP/ev_status"; check "status --json" 0 $?
"$BIGHA" plan --daemon --map-id city --max-expansions 3000 --json --json-path --timeout 60 >"$TMP/ev_plan"
check "plan --daemon --json --json-path" 0 $?
"$BIGHA" plan --daemon --map-id city --start 500,10,0 --goal 20,20,0 --json --timeout 60 >"$TMP/ev_rejected"
check "plan --daemon outside the map" 1 $?
"$BIGHA" plan --daemon --map-id city --json --timeout 1 --domain-id 0 --security "$TMP" >"$TMP/ev_error"
check "plan --daemon with a bad security folder" 4 $?
# Every planner option travels (issue 14): the daemon's answer equals the offline plan of the same
# problem, cost and expansions exactly (lockstep, the default schedule of both).
for words in "--planner backward" "--planner forward --variant hastar" "--levels 3" "--goal-samples 2 --seed 5" \
             "--hysteresis 20" "--max-total-expansions 1500"; do
  # shellcheck disable=SC2086
  "$BIGHA" plan --max-expansions 1200 $words --json >"$TMP/offline" 2>"$TMP/err"
  # shellcheck disable=SC2086
  "$BIGHA" plan --daemon --map-id city --max-expansions 1200 $words --json --timeout 60 >"$TMP/daemon" 2>>"$TMP/err"
  if /usr/bin/python3 - "$TMP/offline" "$TMP/daemon" <<'PY'
import json, sys
off, dae = ([json.loads(l) for l in open(f)][-1] for f in sys.argv[1:3])
keys = ("status", "best_cost", "solutions", "expansions_forward", "expansions_backward")
assert all(off[k] == dae[k] for k in keys), {k: (off[k], dae[k]) for k in keys}
PY
  then pass=$((pass + 1)); else echo "FAIL: plan --daemon $words differs from offline"; cat "$TMP/err"; failures=$((failures + 1)); fi
done
# Vehicle profiles (issue 27): the daemon's long_wheelbase_car by name plans as its file does offline;
# a name the daemon does not hold, or a profile of another model, is refused with its code.
VEHICLES=$(dirname "$0")/../../configs/vehicles
"$BIGHA" plan --max-expansions 3000 --vehicle "$VEHICLES/long_wheelbase_car.yaml" --json >"$TMP/offline" 2>"$TMP/err"
"$BIGHA" plan --daemon --map-id city --max-expansions 3000 --vehicle-name long_wheelbase_car --json --timeout 60 \
  >"$TMP/daemon" 2>>"$TMP/err"
if /usr/bin/python3 - "$TMP/offline" "$TMP/daemon" <<'PY'
import json, sys
off, dae = ([json.loads(l) for l in open(f)][-1] for f in sys.argv[1:3])
keys = ("status", "best_cost", "solutions", "expansions_forward", "expansions_backward")
assert all(off[k] == dae[k] for k in keys), {k: (off[k], dae[k]) for k in keys}
PY
then pass=$((pass + 1)); else echo "FAIL: plan --daemon --vehicle-name differs from --vehicle offline"; cat "$TMP/err"; failures=$((failures + 1)); fi
"$BIGHA" plan --daemon --map-id city --vehicle-name submarine --json --timeout 60 >"$TMP/ev_unknown_vehicle"
check "plan --daemon --vehicle-name submarine" 1 $?
"$BIGHA" plan --daemon --map-id city --vehicle-name hovercraft --model kinematic_car --json --timeout 60 >"$TMP/ev_wrong_vehicle"
check "plan --daemon --vehicle-name hovercraft --model kinematic_car" 1 $?
# --png through the daemon draws the search trees too: a sample of them comes with the final status.
"$BIGHA" plan --daemon --map-id city --max-expansions 2000 --png "$TMP/daemon.png" --timeout 60 >"$TMP/out" 2>&1
check "plan --daemon --png" 0 $?
[ -s "$TMP/daemon.png" ] && pass=$((pass + 1)) || { echo "FAIL: no $TMP/daemon.png"; failures=$((failures + 1)); }
# The threads schedule (not deterministic: only that the daemon runs it).
"$BIGHA" plan --daemon --map-id city --max-expansions 2000 --schedule threads --timeout 60 >"$TMP/out" 2>&1
check "plan --daemon --schedule threads" 0 $?
if $VALIDATE "$TMP/ev_status:daemon" "$TMP/ev_plan:status,solution,done" "$TMP/ev_rejected:done" "$TMP/ev_error:error" \
              "$TMP/ev_unknown_vehicle:done" "$TMP/ev_wrong_vehicle:done" \
   && /usr/bin/python3 - "$TMP/ev_plan" "$TMP/ev_rejected" "$TMP/ev_status" "$TMP/ev_unknown_vehicle" "$TMP/ev_wrong_vehicle" <<'PY'
import json, sys
plan = [json.loads(l) for l in open(sys.argv[1])]
assert plan[-1]["event"] == "done" and plan[-1]["status"] == "solved", plan[-1]
sol = [e for e in plan if e["event"] == "solution"]
assert abs(plan[-1]["best_cost"] - min(e["cost"] for e in sol)) < 1e-6
assert all(e["path"]["frame"] == "map" and e["daemon"] == plan[-1]["daemon"] for e in sol)
assert all("vertices_forward" not in e and "join_attempts" not in e for e in sol), "zeros for what the wire lacks"
rejected = [json.loads(l) for l in open(sys.argv[2])]
assert rejected[-1]["status"] == "rejected" and rejected[-1]["error"] == "START_OUTSIDE_MAP", rejected[-1]
assert rejected[-1]["best_cost"] is None
daemon = [json.loads(l) for l in open(sys.argv[3])][0]
vehicles = {v["name"]: v for v in daemon["vehicles"]}
assert set(vehicles) >= {"kinematic_car", "kinodynamic_car", "hovercraft", "long_wheelbase_car"}, vehicles
assert abs(vehicles["long_wheelbase_car"]["min_turning_radius_m"] - 2 * vehicles["kinematic_car"]["min_turning_radius_m"]) < 1e-9
assert vehicles["hovercraft"]["min_turning_radius_m"] == 0 and vehicles["long_wheelbase_car"]["footprint"]["length_m"] == 6.5
assert len(vehicles["tapered_nose_car"]["footprint"]["polygon_m"]) == 6, vehicles["tapered_nose_car"]
assert abs(vehicles["tapered_nose_car"]["footprint"]["length_m"] - 4.4) < 1e-9, vehicles["tapered_nose_car"]
unknown = [json.loads(l) for l in open(sys.argv[4])][-1]
assert unknown["status"] == "rejected" and unknown["error"] == "UNKNOWN_VEHICLE" and "long_wheelbase_car" in unknown["message"], unknown
wrong = [json.loads(l) for l in open(sys.argv[5])][-1]
assert wrong["status"] == "rejected" and wrong["error"] == "INVALID_VEHICLE", wrong
PY
then pass=$((pass + 1)); else echo "FAIL: daemon events against the schema"; failures=$((failures + 1)); fi
[ "$failures" -eq 0 ] || { for f in "$TMP"/ev_*; do echo "== $f"; cut -c1-400 "$f"; done; tail -20 "$TMP/daemon.log"; }
echo "cli-daemon: $pass passed, $failures failed"
[ "$failures" -eq 0 ]
