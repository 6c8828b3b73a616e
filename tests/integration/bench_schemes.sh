#!/usr/bin/env bash
# coralsph_bench runs each scheme, says which it ran (banner and JSON) with
# shifting as the scheme's cases use it unless --shifting says otherwise, and
# refuses a bad --shifting with exit code 2; the JSON records the pair lanes.
set -u
bin="$1"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
run() {  # run PATTERN JSON-PATTERN -- ARGS...
  local pattern="$1" json="$2"; shift 3
  local out rc
  out=$("$bin" --smoke --json "$tmp/r.json" "$@" 2>&1); rc=$?
  if [ "$rc" != 0 ] || ! grep -q -- "$pattern" <<<"$out" || ! grep -q -- "$json" "$tmp/r.json"; then
    echo "FAIL: coralsph_bench --smoke $* -> exit $rc, output:"; echo "$out" | head -3; fail=1
  else
    echo "ok: coralsph_bench --smoke $*"
  fi
}
run "paper's scheme, shifting on" '"scheme": "paper", "shifting": true' --
run "transport-velocity scheme, shifting off" '"scheme": "transport", "shifting": false' -- --scheme transport
run "transport-velocity scheme, shifting on" '"scheme": "transport", "shifting": true' -- --scheme transport --shifting on
run "paper's scheme, shifting off" '"scheme": "paper", "shifting": false' -- --shifting off
# The lane count of the mixed-precision loop (a build setting) is in the
# JSON, here the last run's.
if ! grep -q -E '"pair_lanes": (8|16),' "$tmp/r.json"; then
  echo "FAIL: coralsph_bench --json has no pair_lanes"; fail=1
else
  echo "ok: coralsph_bench --json records pair_lanes"
fi
out=$("$bin" --smoke --shifting maybe 2>&1); rc=$?
if [ "$rc" != 2 ] || ! grep -q -- "--shifting: expected on or off, got 'maybe'" <<<"$out"; then
  echo "FAIL: coralsph_bench --shifting maybe -> exit $rc: $out"; fail=1
else
  echo "ok: coralsph_bench --shifting maybe -> 2"
fi
exit $fail
