#!/usr/bin/env bash
# bighad's command line without DDS: --help and --version on stdout with exit 0, --check-config builds
# the built-in maps (a map that cannot be built, or is over the limits, fails with status 2 naming it),
# mistakes give one line naming the flag.
set -u
BIGHAD=$1
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
failures=0
pass=0
# matches PATTERN FILE: "" takes anything, EMPTY wants an empty file, else a line matching PATTERN.
matches() {
  if [ -z "$1" ]; then return 0; elif [ "$1" = EMPTY ]; then [ ! -s "$2" ]; else grep -qE -e "$1" "$2"; fi
}
# run WANT_STATUS STDOUT_PATTERN STDERR_PATTERN -- command...
run() {
  local want=$1 out_pattern=$2 err_pattern=$3
  shift 4
  "$@" >"$TMP/out" 2>"$TMP/err"
  local got=$?
  if [ "$got" -ne "$want" ] || ! matches "$out_pattern" "$TMP/out" || ! matches "$err_pattern" "$TMP/err"; then
    echo "FAIL: $* -> status $got (want $want)"; echo "stdout:"; cat "$TMP/out"; echo "stderr:"; cat "$TMP/err"
    failures=$((failures + 1))
  else
    pass=$((pass + 1))
  fi
}
run 0 "Exit status: 0" EMPTY -- "$BIGHAD" --help
run 0 "^bighad [0-9]+\.[0-9]+\.[0-9]+ \(git [0-9a-f]{7,}" EMPTY -- "$BIGHAD" --version
run 0 "configuration OK; 2 built-in map\(s\) built: city \(600 x 600 cells\) terrain" "" -- "$BIGHAD" --check-config
run 0 "5 vehicle profile\(s\): hovercraft \(hovercraft\) kinematic_car \(kinematic_car\) kinodynamic_car \(kinodynamic_car\) long_wheelbase_car \(kinematic_car\) tapered_nose_car" "" -- "$BIGHAD" --check-config
run 2 EMPTY "--log-level: 'loud' is not one of" -- "$BIGHAD" --log-level loud
run 2 EMPTY "--domain-id: '300' is not a DDS domain id" -- "$BIGHAD" --domain-id 300
run 2 EMPTY "not expected: --frobnicate" -- "$BIGHAD" --frobnicate
# An option given twice takes its last value, as tests and scripts that append overrides expect.
run 0 "configuration OK" "" -- "$BIGHAD" --domain-id 3 --domain-id 5 --check-config

# A configuration whose built-in map file is missing: validate_config alone accepts it, the maps do not.
"$BIGHAD" --print-default-config | grep -v '^builtin_maps' >"$TMP/base.pbtxt"
{ cat "$TMP/base.pbtxt"; echo 'builtin_maps { id: "gone" path: "no_such_map.map" resolution_m: 0.1 }'; } >"$TMP/missing.pbtxt"
run 2 EMPTY "gone.*no_such_map.map" -- "$BIGHAD" --config "$TMP/missing.pbtxt" --check-config
# A generated map larger than limits.max_map_cells.
{ sed 's/max_map_cells: [0-9]*/max_map_cells: 1000/' "$TMP/base.pbtxt";
  echo 'builtin_maps { id: "big" generated: "city" resolution_m: 0.1 seed: 7 }'; } >"$TMP/big.pbtxt"
run 2 EMPTY "big.*max_map_cells" -- "$BIGHAD" --config "$TMP/big.pbtxt" --check-config
# Vehicle profiles (issue 27): each bad one stops --check-config and the daemon itself with status 2,
# naming the configuration's field and the profile's key.
"$BIGHAD" --print-default-config | grep -v '^vehicles' >"$TMP/novehicles.pbtxt"
printf 'model: kinematic_car\nwheelbase_m: -2\n' >"$TMP/negative.yaml"
printf 'model: kinematic_car\nsteering_deg: [-90, 0, 90]\n' >"$TMP/steer90.yaml"
printf 'model: kinematic_car\nsteering_deg: []\n' >"$TMP/nocontrols.yaml"
printf 'model: kinodynamic_car\nmax_speed_mps: .nan\n' >"$TMP/nan.yaml"
printf 'model: kinematic_car\nwheel_base_m: 3\n' >"$TMP/unknown.yaml"
printf 'model: kinodynamic_car\naccelerations_mps2: [-1, 0, 1]\nmax_speed_mps: 0.2\ndt_s: 0.05\nsteps_per_edge: 10\n' >"$TMP/slow.yaml"
for bad in negative:wheelbase_m steer90:steering_deg nocontrols:steering_deg nan:max_speed_mps unknown:wheel_base_m \
           slow:max_speed_mps; do
  name=${bad%%:*} key=${bad#*:}
  { cat "$TMP/novehicles.pbtxt"; echo "vehicles { path: \"$name.yaml\" }"; } >"$TMP/$name.pbtxt"
  run 2 EMPTY "field 'vehicles\[0\]\.path'.*$key" -- "$BIGHAD" --config "$TMP/$name.pbtxt" --check-config
done
{ cat "$TMP/novehicles.pbtxt"; echo 'vehicles { path: "negative.yaml" }'; } >"$TMP/daemon_bad.pbtxt"
run 2 "vehicles\[0\]\.path.*wheelbase_m" "" -- "$BIGHAD" --config "$TMP/daemon_bad.pbtxt" --domain-id 199
{ cat "$TMP/novehicles.pbtxt"; echo 'vehicles { builtin: "submarine" }'; } >"$TMP/nobuiltin.pbtxt"
run 2 EMPTY "vehicles\[0\]\.builtin.*no shipped profile 'submarine'" -- "$BIGHAD" --config "$TMP/nobuiltin.pbtxt" --check-config
echo "bighad-cli: $pass passed, $failures failed"
[ "$failures" -eq 0 ]
