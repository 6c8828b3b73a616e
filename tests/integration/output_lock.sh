#!/usr/bin/env bash
# The output-directory lock between real processes: a second run into the
# directory of a live run is refused (exit 3) before it changes anything, with
# the directory and the holder's PID; a run killed with SIGKILL leaves its lock
# file behind, and that file does not block the next run.
set -u
bin="$1"; src="$2"
tmp=$(mktemp -d)
bg=""
trap '[ -n "$bg" ] && kill -KILL "$bg" 2>/dev/null; rm -rf "$tmp"' EXIT
fail=0
say_fail() { echo "FAIL: $*"; fail=1; }
# A channel of 160 particles that runs far longer than the test (one snapshot at t = 0).
long=(--set particles.spacing=1e-4 --set time.end=1e6 --set output.every=1e5 --quiet)
short=(--set particles.spacing=1e-4 --set time.end=0.01 --set output.every=0.005 --quiet)
case_file="$src/cases/poiseuille.yaml"

# Starts a long run into $1 in the background (PID in $bg) and waits for its first snapshot.
start_long_run() {
  "$bin" "$case_file" --output "$1" "${long[@]}" >"$tmp/bg.out" 2>&1 &
  bg=$!
  for _ in $(seq 200); do
    [ -f "$1/run.log" ] && [ -f "$1/snapshots/snapshot_000000.h5" ] && return 0
    kill -0 "$bg" 2>/dev/null || break
    sleep 0.05
  done
  say_fail "the background run into $1 did not start:"; cat "$tmp/bg.out"; exit 1
}

# (a) A live run's directory: refused with --overwrite, --restart latest or neither.
dir="$tmp/live"
start_long_run "$dir"
head -n 3 "$dir/run.log" >"$tmp/log_head"
for flags in "--overwrite" "--restart latest" ""; do
  # shellcheck disable=SC2086  # flags is a word list on purpose
  out=$("$bin" "$case_file" --output "$dir" "${long[@]}" $flags 2>&1); rc=$?
  if [ "$rc" != 3 ] || ! grep -qF -- "$dir" <<<"$out" || ! grep -qF -- "PID $bg" <<<"$out"; then
    say_fail "second run ($flags) into a live run's directory -> exit $rc (want 3 naming $dir and PID $bg): $out"
  else
    echo "ok: second run ($flags) refused: $out"
  fi
done
head -n 3 "$dir/run.log" | cmp -s - "$tmp/log_head" || say_fail "the live run's run.log changed"
[ -f "$dir/snapshots/snapshot_000000.h5" ] || say_fail "the live run's first snapshot is gone"
kill -0 "$bg" 2>/dev/null || say_fail "the live run died"
kill -TERM "$bg"; wait "$bg"; rc=$?; bg=""
[ "$rc" = 4 ] && echo "ok: the live run, stopped by SIGTERM -> 4" || say_fail "SIGTERM of the live run -> exit $rc (want 4)"

# (b) A run killed with SIGKILL: its lock file stays and blocks nothing.
for next in "--overwrite" "--restart latest"; do
  dir="$tmp/killed_${next// /_}"
  start_long_run "$dir"
  kill -KILL "$bg"; wait "$bg" 2>/dev/null; bg=""
  [ -f "$dir/.coralsph.lock" ] || say_fail "no lock file left by the killed run"
  # shellcheck disable=SC2086
  out=$("$bin" "$case_file" --output "$dir" "${short[@]}" $next 2>&1); rc=$?
  [ "$rc" = 0 ] && echo "ok: run ($next) after a SIGKILLed run -> 0" ||
    say_fail "run ($next) into a SIGKILLed run's directory -> exit $rc (want 0): $out"
done
exit $fail
