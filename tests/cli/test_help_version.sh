#!/usr/bin/env bash
# Every program of the project: --help prints usage with the exit statuses on stdout and exits 0;
# --version prints "<name> <version> (git <commit>)" and exits 0; neither writes to stderr.
set -u
failures=0
pass=0
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
for program in "$@"; do
  name=$(basename "$program")
  if "$program" --help >"$TMP/out" 2>"$TMP/err" && [ ! -s "$TMP/err" ] && grep -q "Exit status: 0" "$TMP/out"; then
    pass=$((pass + 1))
  else
    echo "FAIL: $name --help (status, stderr or no exit statuses)"; cat "$TMP/out" "$TMP/err"; failures=$((failures + 1))
  fi
  if "$program" --version >"$TMP/out" 2>"$TMP/err" && [ ! -s "$TMP/err" ] \
     && grep -qE "^$name [0-9]+\.[0-9]+\.[0-9]+ \(git [0-9a-f]{7,}" "$TMP/out"; then
    pass=$((pass + 1))
  else
    echo "FAIL: $name --version"; cat "$TMP/out" "$TMP/err"; failures=$((failures + 1))
  fi
done
echo "help-version: $pass passed, $failures failed"
[ "$failures" -eq 0 ] && [ "$pass" -gt 0 ]
