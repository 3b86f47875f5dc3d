#!/usr/bin/env bash
# The bigha command line as a user meets it: the embedded default plans with no files; real maps
# plan; --json prints one valid JSON object per line; every bad input gives one line on stderr and
# a non-zero exit status.
set -u
BIGHA=$1
DATA=$2
SCHEMA=${3:-$(dirname "$0")/../../docs/events.schema.json}
VALIDATE="/usr/bin/python3 $(dirname "$0")/validate_events.py $SCHEMA"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
failures=0
pass=0

# expect STATUS PATTERN -- command...: exit status and a stderr line matching PATTERN.
expect() {
  local want=$1 pattern=$2
  shift 3
  "$@" >"$TMP/out" 2>"$TMP/err"
  local got=$?
  local lines
  lines=$(wc -l <"$TMP/err")
  if [ "$got" -ne "$want" ] || ! grep -qE -e "$pattern" "$TMP/err" || [ "$want" -ne 0 -a "$lines" -ne 1 ]; then
    echo "FAIL: $* -> status $got (want $want), stderr:"; cat "$TMP/err"
    failures=$((failures + 1))
  else
    pass=$((pass + 1))
  fi
}

# The embedded default: no files at all, a solution, a PNG.
if "$BIGHA" plan --max-expansions 3000 --png "$TMP/demo.png" >"$TMP/out" 2>&1 && grep -q '^solution 1:' "$TMP/out" \
   && [ -s "$TMP/demo.png" ]; then pass=$((pass + 1)); else echo "FAIL: embedded default plan"; cat "$TMP/out"; failures=$((failures + 1)); fi
if "$BIGHA" plan --builtin terrain --max-expansions 3000 >"$TMP/out" 2>&1 && grep -q 'kinodynamic_car' "$TMP/out"; then
  pass=$((pass + 1)); else echo "FAIL: builtin terrain"; cat "$TMP/out"; failures=$((failures + 1)); fi

# JSON: every line parses; solutions then exactly one done event.
"$BIGHA" plan --map "$DATA/maps/street/Berlin_0_1024.map" --start 94.5,82.9,-2.828 --goal 38.7,20.8,-0.632 \
  --max-expansions 4000 --json >"$TMP/json" 2>"$TMP/err"
if python3 - "$TMP/json" <<'PY'
import json, sys
events = [json.loads(l) for l in open(sys.argv[1])]
assert events and events[-1]["event"] == "done", events[-1:]
sol = [e for e in events if e["event"] == "solution"]
assert sol, "no solution events"
costs = [e["cost"] for e in sol]
assert all(b < a for a, b in zip(costs, costs[1:])), costs
assert events[-1]["status"] == "solved" and abs(events[-1]["best_cost"] - costs[-1]) < 1e-6
for e in sol:
    for k in ("cost", "expansions", "level", "elapsed_ms", "source", "expansions_forward", "expansions_backward"):
        assert k in e, k
PY
then pass=$((pass + 1)); else echo "FAIL: --json output"; cat "$TMP/json"; failures=$((failures + 1)); fi

# --heuristic obstacle plans the same problem (the obstacle-aware bound is admissible: a solution).
if "$BIGHA" plan --map "$DATA/maps/street/Berlin_0_1024.map" --start 94.5,82.9,-2.828 --goal 38.7,20.8,-0.632 \
     --max-expansions 4000 --heuristic obstacle >"$TMP/out" 2>&1 && grep -q '^solution 1:' "$TMP/out"; then
  pass=$((pass + 1)); else echo "FAIL: --heuristic obstacle plan"; cat "$TMP/out"; failures=$((failures + 1)); fi

# A map.yaml in block style (ROS map_server semantics): 80 x 60 px at 0.1 m, origin (-2, -1); an
# obstacle in the image's top-left corner (x -2..1, y 3..5) and a band of unknown grey (205) over
# x 4..5. A start in the obstacle is refused, one below it plans; the unknown band is an obstacle
# unless --allow-unknown.
python3 - "$TMP" <<'PY'
import sys
w, h = 80, 60
px = bytearray([254] * (w * h))
for r in range(h):
    for c in range(w):
        if r < 20 and c < 30: px[r * w + c] = 0
        elif 60 <= c < 70: px[r * w + c] = 205
open(sys.argv[1] + "/room.pgm", "wb").write(b"P5\n%d %d\n255\n" % (w, h) + bytes(px))
open(sys.argv[1] + "/room.yaml", "w").write("image: room.pgm\nresolution: 0.1\norigin:\n  - -2.0\n  - -1.0\n  - 0.0\n"
                                             "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
PY
expect 1 "in collision" -- "$BIGHA" plan --map "$TMP/room.yaml" --start -0.5,4.0,0 --goal 1.5,1.0,0
if "$BIGHA" plan --map "$TMP/room.yaml" --start -0.5,1.0,0 --goal 2.0,1.0,0 --tolerance 0.5,0.5,0.3 >"$TMP/out" 2>&1; then
  pass=$((pass + 1)); else echo "FAIL: map.yaml plan below the obstacle"; cat "$TMP/out"; failures=$((failures + 1)); fi
expect 1 "in collision" -- "$BIGHA" plan --map "$TMP/room.yaml" --start 4.5,1.0,1.5708 --goal 4.5,3.5,1.5708
if "$BIGHA" plan --map "$TMP/room.yaml" --allow-unknown --start 4.5,1.0,1.5708 --goal 4.5,3.5,1.5708 \
     --tolerance 0.5,0.5,0.3 >"$TMP/out" 2>&1; then
  pass=$((pass + 1)); else echo "FAIL: --allow-unknown plan in the unknown band"; cat "$TMP/out"; failures=$((failures + 1)); fi

# --path-out: the best path as JSON with the model's own state keys, starting at the exact start;
# paper mode says when a path holds a bridge.
"$BIGHA" plan --map "$DATA/maps/offroad/race-2.npy" --model kinodynamic_car --start 5.6,42.3,-1.584,4.94 \
  --goal 21.1,5.1,-0.608,4.52 --tolerance 2,2,0.2,1 --max-expansions 3000 --path-out "$TMP/path.json" >"$TMP/out" 2>"$TMP/err"
"$BIGHA" plan --map "$DATA/maps/street/Berlin_0_1024.map" --start 94.5,82.9,-2.828 --goal 38.7,20.8,-0.632 \
  --max-expansions 1000 --near-meet paper --json >"$TMP/paper" 2>>"$TMP/err"
if python3 - "$TMP/path.json" "$TMP/paper" <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
assert doc["model"] == "kinodynamic_car" and doc["cost_unit"] == "s" and doc["executable"] is True, doc.keys()
states = doc["states"]
assert len(states) > 2
assert all(set(s) == {"t", "x", "y", "theta", "v"} for s in states), states[0]
assert states[0] == {"t": 0.0, "x": 5.6, "y": 42.3, "theta": -1.584, "v": 4.94}, states[0]
assert all(b["t"] > a["t"] for a, b in zip(states, states[1:]))
paper = [json.loads(l) for l in open(sys.argv[2])]
sol = [e for e in paper if e["event"] == "solution"]
assert sol and any(e["executable"] is False for e in sol), "paper mode reported no bridged solution"
assert all((e["source"] == "near-meet") or e["executable"] for e in sol)
PY
then pass=$((pass + 1)); else echo "FAIL: --path-out / --near-meet paper"; cat "$TMP/err" "$TMP/path.json"; failures=$((failures + 1)); fi

# Bad input: one line, non-zero status.
printf 'type octile\nheight 2\nwidth 3\nmap\n...\n.\n' >"$TMP/broken.map"
expect 1 "broken.map.*row" -- "$BIGHA" plan --map "$TMP/broken.map" --start 0.1,0.1,0 --goal 0.2,0.1,0
expect 1 "missing.map" -- "$BIGHA" plan --map "$TMP/missing.map" --start 1,1,0 --goal 2,2,0
echo "not a png" >"$TMP/fake.png"
expect 1 "fake.png" -- "$BIGHA" plan --map "$TMP/fake.png" --start 1,1,0 --goal 2,2,0
expect 2 "folder .*/no/such/dir does not exist" -- "$BIGHA" plan --path-out "$TMP/no/such/dir/p.json"
expect 2 "is a folder" -- "$BIGHA" plan --png "$TMP"
expect 2 "not a finite number" -- "$BIGHA" plan --start nan,1,0
expect 2 "not a finite number" -- "$BIGHA" plan --goal 1,inf,0
expect 2 "not a number" -- "$BIGHA" plan --start 1,abc,0
expect 1 "outside the map" -- "$BIGHA" plan --map "$DATA/maps/street/Berlin_0_1024.map" --start 500,82.9,0 --goal 38.7,20.8,-0.632
expect 1 "in collision" -- "$BIGHA" plan --map "$DATA/maps/street/Berlin_0_1024.map" --start 0.5,101.9,0 --goal 38.7,20.8,-0.632
expect 1 "needs 3 values" -- "$BIGHA" plan --map "$DATA/maps/street/Berlin_0_1024.map" --start 94.5,82.9 --goal 38.7,20.8,-0.632
expect 1 "start theta = 1e\+300 rad is outside -1000..1000 rad" -- "$BIGHA" plan --map "$DATA/maps/street/Berlin_0_1024.map" --start 94.5,82.9,1e300 --goal 38.7,20.8,-0.632
expect 2 "--model: .submarine. is not one of" -- "$BIGHA" plan --model submarine
expect 2 "not expected: --frobnicate" -- "$BIGHA" plan --frobnicate
expect 2 "required with --map" -- "$BIGHA" plan --map "$DATA/maps/street/Berlin_0_1024.map"
expect 2 "--max-expansions: '-5'" -- "$BIGHA" plan --max-expansions -5
expect 2 "--security: applies only with --daemon" -- "$BIGHA" plan --security "$TMP"
expect 2 "--near-meet: 'bridges' is not one of exact\|paper" -- "$BIGHA" plan --near-meet bridges
expect 2 "--heuristic: 'euclid' is not one of model\|obstacle" -- "$BIGHA" plan --heuristic euclid
expect 2 "--start-tolerance: values must be >= 0" -- "$BIGHA" plan --start-tolerance 1,1,-0.1
expect 2 "--start-tolerance: takes 3 to 4" -- "$BIGHA" plan --start-tolerance 1,1
# Every error names the unit or the valid words.
expect 2 "--resolution: '0.1x' is not a positive number of metres per cell" -- "$BIGHA" plan --resolution 0.1x
expect 2 "--model: 'car' is not one of point2d\|kinematic_car\|kinodynamic_car\|hovercraft" -- "$BIGHA" plan --model car
expect 2 "--deadline-ms: '-1' is not a number of milliseconds >= 0" -- "$BIGHA" plan --deadline-ms -1
expect 2 "--json-path: applies only with --json" -- "$BIGHA" plan --json-path

# Vehicle profiles (docs/VEHICLES.md): a bad profile exits 1 naming the file, the line and the key;
# --model must agree with the profile's; the shipped default profile plans exactly as no profile.
VEHICLES=$(dirname "$0")/../../configs/vehicles
printf 'wheelbase_m: 2.6\nwheelbse_m: 3\n' >"$TMP/typo.yaml"
expect 1 "typo.yaml: line 2: wheelbse_m: unknown key for model kinematic_car" -- "$BIGHA" plan --vehicle "$TMP/typo.yaml"
printf 'steering_deg: [-95, 0, 95]\n' >"$TMP/steer.yaml"
expect 1 "steer.yaml: line 1: steering_deg: \|-95\| degrees is not below 89 degrees" -- "$BIGHA" plan --vehicle "$TMP/steer.yaml"
expect 1 "vehicle profile kinematic_car is for model kinematic_car, the plan's model is hovercraft" -- \
  "$BIGHA" plan --vehicle "$VEHICLES/kinematic_car.yaml" --model hovercraft
expect 1 "missing.yaml" -- "$BIGHA" plan --vehicle "$TMP/missing.yaml"
expect 2 "--vehicle FILE: applies offline; with --daemon name one of the daemon's profiles with --vehicle-name" -- \
  "$BIGHA" plan --daemon --vehicle "$VEHICLES/kinematic_car.yaml"
expect 2 "--vehicle-name: names one of a daemon's profiles and needs --daemon" -- "$BIGHA" plan --vehicle-name kinematic_car
"$BIGHA" plan --max-expansions 3000 --json >"$TMP/plain" 2>"$TMP/err"
"$BIGHA" plan --max-expansions 3000 --json --vehicle "$VEHICLES/kinematic_car.yaml" >"$TMP/profiled" 2>>"$TMP/err"
"$BIGHA" plan --max-expansions 3000 --vehicle "$VEHICLES/kinematic_car.yaml" >"$TMP/profiled.txt" 2>>"$TMP/err"
"$BIGHA" plan --max-expansions 3000 --json --vehicle "$VEHICLES/long_wheelbase_car.yaml" >"$TMP/longer" 2>>"$TMP/err"
"$BIGHA" plan --max-expansions 3000 --json --vehicle "$VEHICLES/long_wheelbase_car.yaml" --footprint 2.6,1.6 \
  >"$TMP/longer_fp" 2>>"$TMP/err"
"$BIGHA" plan --builtin terrain --max-expansions 3000 --json --vehicle "$VEHICLES/kinodynamic_car.yaml" >"$TMP/terrain" 2>>"$TMP/err"
if [ ! -s "$TMP/err" ] && grep -q '^planning kinematic_car (vehicle kinematic_car) on' "$TMP/profiled.txt" \
   && /usr/bin/python3 - "$TMP/plain" "$TMP/profiled" "$TMP/longer" "$TMP/longer_fp" "$TMP/terrain" <<'PY'
import json, sys
done = [[json.loads(l) for l in open(f)][-1] for f in sys.argv[1:]]
plain, profiled, longer, longer_fp, terrain = done
assert plain["status"] == "solved" and profiled["status"] == "solved", done
assert plain["best_cost"] == profiled["best_cost"], (plain, profiled)  # the defaults written out change nothing
assert longer_fp["status"] == "solved" and longer_fp["best_cost"] > plain["best_cost"], longer_fp  # twice the radius: longer turns
assert longer_fp["best_cost"] != longer["best_cost"], longer            # --footprint overrides the profile's
assert terrain["status"] == "solved", terrain                           # the profile's model on the terrain map
PY
then pass=$((pass + 1)); else echo "FAIL: --vehicle plans"; cat "$TMP/err" "$TMP/profiled.txt" "$TMP/longer" "$TMP/longer_fp"; failures=$((failures + 1)); fi

# --help and --version of every command: stdout, exit status 0; the help names the exit statuses.
for words in "" "plan" "map" "map publish" "status"; do
  # shellcheck disable=SC2086
  if "$BIGHA" $words --help >"$TMP/out" 2>"$TMP/err" && [ ! -s "$TMP/err" ] && grep -q "Exit status: 0" "$TMP/out" \
     && grep -q "4 no daemon" "$TMP/out"; then pass=$((pass + 1)); else
    if [ -n "$words" ] && [ "${words%% *}" != plan ] && grep -q "not expected" "$TMP/err"; then pass=$((pass + 1)); continue; fi  # no DDS client
    echo "FAIL: bigha $words --help"; cat "$TMP/out" "$TMP/err"; failures=$((failures + 1)); fi
done
if "$BIGHA" --version >"$TMP/out" 2>"$TMP/err" && grep -qE "^bigha [0-9]+\.[0-9]+\.[0-9]+ \(git [0-9a-f]{7,}" "$TMP/out"; then
  pass=$((pass + 1)); else echo "FAIL: bigha --version"; cat "$TMP/out" "$TMP/err"; failures=$((failures + 1)); fi

# One event schema (docs/events.schema.json): solutions with their path, done, and errors as events
# on stdout (usage, input, no path), each line valid; nothing on stderr.
"$BIGHA" plan --max-expansions 3000 --json --json-path >"$TMP/ev_solved" 2>"$TMP/err"
"$BIGHA" plan --start 1,abc,0 --json >"$TMP/ev_usage" 2>>"$TMP/err"; usage_rc=$?
"$BIGHA" plan --map "$TMP/missing.map" --start 1,1,0 --goal 2,2,0 --json >"$TMP/ev_input" 2>>"$TMP/err"; input_rc=$?
"$BIGHA" plan --max-expansions 3 --json >"$TMP/ev_nopath" 2>>"$TMP/err"; nopath_rc=$?
if [ "$usage_rc" -eq 2 ] && [ "$input_rc" -eq 1 ] && [ "$nopath_rc" -eq 3 ] && [ ! -s "$TMP/err" ] \
   && $VALIDATE "$TMP/ev_solved:solution,done" "$TMP/ev_usage:error" "$TMP/ev_input:error" "$TMP/ev_nopath:done" \
   && /usr/bin/python3 - "$TMP/ev_solved" "$TMP/ev_nopath" <<'PY'
import json, sys
events = [json.loads(l) for l in open(sys.argv[1])]
sol = [e for e in events if e["event"] == "solution"]
for e in sol:
    p = e["path"]
    assert p["frame"] == "map" and len(p["states"]) == e["path_states"], e
    assert abs(p["cost"] - e["cost"]) < 1e-9
    assert p["states"][0]["t"] == 0.0 and all(b["t"] > a["t"] for a, b in zip(p["states"], p["states"][1:]))
nopath = [json.loads(l) for l in open(sys.argv[2])]
assert nopath[-1]["status"] == "no_path_in_budget" and nopath[-1]["best_cost"] is None, nopath[-1]
PY
then pass=$((pass + 1)); else echo "FAIL: event schema (offline) rc $usage_rc $input_rc $nopath_rc"; cat "$TMP/err"; failures=$((failures + 1)); fi
# Strings are escaped: a file name that is not UTF-8 comes back as valid JSON with U+FFFD for the bad byte.
"$BIGHA" plan --map "$TMP/$(printf 'bad\377name').map" --start 1,1,0 --goal 2,2,0 --json >"$TMP/ev_bytes" 2>"$TMP/err"
if [ $? -eq 1 ] && [ ! -s "$TMP/err" ] && $VALIDATE "$TMP/ev_bytes:error" \
   && /usr/bin/python3 -c 'import json,sys; e=json.loads(open(sys.argv[1], encoding="utf-8").read()); assert "bad\ufffdname" in e["message"], e' "$TMP/ev_bytes"
then pass=$((pass + 1)); else echo "FAIL: non-UTF-8 text in an error event"; cat "$TMP/ev_bytes" "$TMP/err"; failures=$((failures + 1)); fi
# --warm-start: the best path of one plan, given back, is solution 0 ("previous", no expansion yet) of
# the next, and the plan never ends above it; a file of another model or a broken one exits 1 naming
# the file and the field.
"$BIGHA" plan --max-expansions 3000 --path-out "$TMP/warm.json" >"$TMP/out" 2>"$TMP/err"
"$BIGHA" plan --max-expansions 3000 --warm-start "$TMP/warm.json" --json --json-path >"$TMP/ev_warm" 2>>"$TMP/err"
if [ $? -eq 0 ] && $VALIDATE "$TMP/ev_warm:solution,done" && python3 - "$TMP/ev_warm" "$TMP/warm.json" <<'PY'
import json, sys
events = [json.loads(l) for l in open(sys.argv[1])]
prev = json.load(open(sys.argv[2]))
sol = [e for e in events if e["event"] == "solution"]
done = events[-1]
assert sol[0]["source"] == "previous" and sol[0]["sequence"] == 0 and sol[0]["expansions"] == 0, sol[0]
assert abs(sol[0]["cost"] - prev["cost"]) <= 1e-6 * prev["cost"], (sol[0]["cost"], prev["cost"])
got, want = sol[0]["path"]["states"], prev["states"]
assert len(got) == len(want) and all(abs(a[k] - b[k]) <= 1e-6 for a, b in zip(got, want) for k in ("x", "y", "theta"))
assert all(e["source"] != "previous" and e["cost"] < 0.95 * sol[0]["cost"] for e in sol[1:]), sol
assert done["status"] == "solved" and done["best_cost"] <= sol[0]["cost"], done
assert done["warm_start_emitted"] is True and done["warm_start"].startswith("emitted as solution 0"), done
assert done["best_source"] == ("previous" if len(sol) == 1 else sol[-1]["source"]), done
PY
then pass=$((pass + 1)); else echo "FAIL: --warm-start"; cat "$TMP/err" "$TMP/ev_warm"; failures=$((failures + 1)); fi
"$BIGHA" plan --max-expansions 3000 --warm-start "$TMP/warm.json" >"$TMP/out" 2>"$TMP/err"
if grep -q '^solution 1: .* via previous' "$TMP/out" && grep -q '^warm start: emitted as solution 0' "$TMP/out"; then
  pass=$((pass + 1)); else echo "FAIL: --warm-start (text)"; cat "$TMP/out" "$TMP/err"; failures=$((failures + 1)); fi
expect 1 "warm.json: model: kinematic_car, the plan's model is point2d" -- "$BIGHA" plan --model point2d --warm-start "$TMP/warm.json"
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); del d["states"][2]["theta"]; json.dump(d, open(sys.argv[2], "w"))' \
  "$TMP/warm.json" "$TMP/warm_broken.json"
expect 1 "warm_broken.json: states\[2\].theta: missing" -- "$BIGHA" plan --warm-start "$TMP/warm_broken.json"
echo '{"model": "kinematic_car", "states": [' >"$TMP/warm_trunc.json"
expect 1 "warm_trunc.json: not a JSON document" -- "$BIGHA" plan --warm-start "$TMP/warm_trunc.json"
expect 1 "warm_missing.json: cannot read" -- "$BIGHA" plan --warm-start "$TMP/warm_missing.json"
"$BIGHA" plan --model point2d --warm-start "$TMP/warm.json" --json >"$TMP/ev_warm_err" 2>"$TMP/err"
if [ $? -eq 1 ] && [ ! -s "$TMP/err" ] && $VALIDATE "$TMP/ev_warm_err:error"; then pass=$((pass + 1));
else echo "FAIL: --warm-start error event"; cat "$TMP/ev_warm_err" "$TMP/err"; failures=$((failures + 1)); fi
expect 2 "--warm-start: offline only" -- "$BIGHA" plan --daemon --map-id city --warm-start "$TMP/warm.json"
expect 2 "--warm-start-margin: a fraction" -- "$BIGHA" plan --warm-start "$TMP/warm.json" --warm-start-margin 1

# --partial-path: a plan without a solution (3 expansions per direction) reports, as its own event
# before done, a path from the exact start that ends at rest short of the goal (never a solution: exit
# status 3, no solution event); --path-out writes it marked partial; without the flag there is none.
"$BIGHA" plan --model kinodynamic_car --max-expansions 3 --partial-path --json --json-path \
  --path-out "$TMP/partial.json" --png "$TMP/partial.png" >"$TMP/ev_partial" 2>"$TMP/err"; partial_rc=$?
if [ "$partial_rc" -eq 3 ] && [ ! -s "$TMP/err" ] && [ -s "$TMP/partial.png" ] && $VALIDATE "$TMP/ev_partial:partial,done" \
   && /usr/bin/python3 - "$TMP/ev_partial" "$TMP/partial.json" "$TMP/ev_nopath" <<'PY'
import json, sys
events = [json.loads(l) for l in open(sys.argv[1])]
assert [e["event"] for e in events] == ["partial", "done"], events
p, done = events
assert p["source"] == "partial" and p["reaches_goal"] is False and p["heuristic_to_goal"] < p["heuristic_start"], p
assert done["status"] == "no_path_in_budget" and done["solutions"] == 0 and done["best_cost"] is None, done
doc = json.load(open(sys.argv[2]))
assert doc["partial"] is True and doc["reaches_goal"] is False and doc["source"] == "partial", doc.keys()
assert doc == p["path"] and len(doc["states"]) == p["path_states"] and abs(doc["cost"] - p["cost"]) < 1e-9
assert doc["states"][0]["t"] == 0.0 and doc["states"][-1]["v"] == 0.0, doc["states"][-1]
assert not any(e["event"] == "partial" or "partial_reason" in e for e in map(json.loads, open(sys.argv[3])))
PY
then pass=$((pass + 1)); else echo "FAIL: --partial-path rc $partial_rc"; cat "$TMP/err" "$TMP/ev_partial"; failures=$((failures + 1)); fi
"$BIGHA" plan --planner backward --max-expansions 3 --partial-path >"$TMP/out" 2>"$TMP/err"
if [ $? -eq 3 ] && grep -q "^no partial path: the backward planner has no tree rooted at the start" "$TMP/out"; then
  pass=$((pass + 1)); else echo "FAIL: --partial-path (backward)"; cat "$TMP/out" "$TMP/err"; failures=$((failures + 1)); fi

# Secure mode with an incomplete folder fails before joining any DDS domain (builds with the client).
if ! "$BIGHA" status --help 2>&1 | grep -q "no DDS client"; then
  expect 4 "identity_ca.pem is missing" -- "$BIGHA" status --security "$TMP" --domain-id 232 --timeout 1
fi

echo "cli: $pass passed, $failures failed"
[ "$failures" -eq 0 ]
