#!/usr/bin/env bash
# The memory guard from the command line: `check` of a 1.2e9-particle case
# prints its estimate within a second without building the particles, and a
# run of it is refused with exit code 2 before it allocates or writes anything.
set -u
bin="$1"; src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
huge=("$src/cases/coral_B.yaml" --set particles.spacing=1.5e-4)  # 40 000 x 30 000 fluid particles, ~0.7 TB
now() { date +%s%N; }
# run_timed OUTFILE ARGS...: sets rc, ms and max_kb (peak RSS, when /usr/bin/time is there).
run_timed() {
  local out="$1"; shift
  local t0; t0=$(now)
  if [ -x /usr/bin/time ]; then
    timeout 5 /usr/bin/time -f "%M" -o "$tmp/rss" "$bin" "$@" >"$out" 2>&1; rc=$?
    max_kb=$(tail -n 1 "$tmp/rss")
  else
    timeout 5 "$bin" "$@" >"$out" 2>&1; rc=$?
    max_kb=0
  fi
  ms=$(( ($(now) - t0) / 1000000 ))
}

run_timed "$tmp/check.out" check "${huge[@]}"
echo "check: exit $rc in $ms ms, peak RSS $max_kb kB"; cat "$tmp/check.out"
[ "$rc" = 2 ] || { echo "FAIL: check of the huge case -> exit $rc (want 2)"; fail=1; }
[ "$ms" -lt 1000 ] || { echo "FAIL: check took $ms ms (want < 1000)"; fail=1; }
grep -q "estimate       1200240000 particles" "$tmp/check.out" || { echo "FAIL: no estimate printed"; fail=1; }
grep -q "\-\-ignore-memory-limit" "$tmp/check.out" || { echo "FAIL: the override is not named"; fail=1; }
[ "$max_kb" -lt 300000 ] || { echo "FAIL: check used $max_kb kB: it built particles"; fail=1; }

run_timed "$tmp/run.out" "${huge[@]}" --output "$tmp/huge" --quiet
echo "run: exit $rc in $ms ms, peak RSS $max_kb kB"; cat "$tmp/run.out"
[ "$rc" = 2 ] || { echo "FAIL: run of the huge case -> exit $rc (want 2)"; fail=1; }
[ "$ms" -lt 1000 ] || { echo "FAIL: the refusal took $ms ms (want < 1000)"; fail=1; }
grep -q "available" "$tmp/run.out" && grep -q "\-\-ignore-memory-limit" "$tmp/run.out" ||
  { echo "FAIL: the refusal gives no estimate, available memory or override"; fail=1; }
[ "$max_kb" -lt 300000 ] || { echo "FAIL: the refused run used $max_kb kB"; fail=1; }
[ -e "$tmp/huge" ] && { echo "FAIL: the refused run created its output directory"; fail=1; }

# A case that fits: check prints the estimate and the built count, the same number.
out=$("$bin" check "$src/cases/couette.yaml"); rc=$?
est=$(sed -n 's/^  estimate *\([0-9]*\) particles.*/\1/p' <<<"$out")
built=$(sed -n 's/^  particles *\([0-9]*\) (.*/\1/p' <<<"$out")
if [ "$rc" != 0 ] || [ -z "$est" ] || [ "$est" != "$built" ]; then
  echo "FAIL: check couette -> exit $rc, estimate '$est', built '$built'"; fail=1
else
  echo "ok: check couette: estimate $est = built $built"
fi
exit $fail
