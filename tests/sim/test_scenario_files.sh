#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Every tests/fixtures/scenarios/bad/*.ini is refused by vigil-sim, within 20 s, with
# exactly the message on its "; expect: " line: none crashes, hangs or
# runs. Command-line numbers are strict. A run that fails or is killed
# leaves the previous outputs as they were.
. tests/support/lib.sh
n=0
for f in tests/fixtures/scenarios/bad/*.ini; do
  want=$(sed -n 's/^; expect: //p' "$f" | head -1)
  got=$(timeout 20 $SIM "$f" --out "$TMP/o" --quiet 2>&1); rc=$?
  n=$((n + 1))
  if [ $rc -eq 124 ]; then bad "$f: hung (timeout 20 s)"
  elif [ $rc -ne 1 ]; then bad "$f: exit status $rc (expected 1): $got"
  elif [ "$got" != "vigil-sim: $want" ]; then bad "$f: got '$got', want 'vigil-sim: $want'"
  fi
done
[ "$fails" -eq 0 ] && ok "$n bad scenario files refused with their exact message"
for f in tests/fixtures/scenarios/good/*.ini; do
  $SIM "$f" --out "$TMP/o" --quiet --no-log || bad "$f: refused"
done
[ "$fails" -eq 0 ] && ok "good scenario files (BOM, long comment, CRLF, map file) run"

# strict numbers on the command line (--seed abc is not seed 0)
sc=tests/fixtures/sim/faults.ini
for a in "--seed abc" "--seed -1" "--seed 12x" "--seed 99999999999999999999" \
         "--duration ten" "--duration 5s" "--duration nan" "--duration 0"; do
  # shellcheck disable=SC2086
  if out=$($SIM $sc --out "$TMP/o" --quiet $a 2>&1); then
    bad "accepted '$a'"
  elif echo "$out" | grep -q "^vigil-sim: ${a%% *} '"; then
    ok "refused '$a': $out"
  else
    bad "'$a': wrong message: $out"
  fi
done
out=$(timeout 30 $SIM $sc --out "$TMP/o" --duration 1e7 --quiet 2>&1) && bad "accepted a 58 GB run"
echo "$out" | grep -q "the run would hold about .* GB of samples .* pass --no-log" &&
  ok "output estimate refused: $(echo "$out" | cut -c1-100)..." || bad "estimate: $out"

# a run killed midway keeps the previous outputs (no fresh, truncated CSVs
# next to the old summary.txt)
$SIM $sc --out "$TMP/k" --duration 50 --quiet || bad "short run failed"
d=$TMP/k/faults
before=$(cat "$d"/*.csv "$d"/summary.txt | cksum)
$SIM $sc --out "$TMP/k" --duration 2000000 --no-log --quiet & pid=$!
sleep 2
kill -KILL $pid 2>/dev/null && wait $pid 2>/dev/null
after=$(cat "$d"/*.csv "$d"/summary.txt | cksum)
[ "$before" = "$after" ] && ok "killed run: previous outputs unchanged" ||
  bad "killed run changed the previous outputs"
# a run that completes replaces them, and leaves no temporary directory
$SIM $sc --out "$TMP/k" --duration 60 --quiet || bad "second run failed"
grep -q ", 60 s of simulated time" "$d/summary.txt" && ok "a completed run replaces the outputs" ||
  bad "the completed run did not replace the outputs"
left=$(ls -A "$TMP/k" | grep -c '^\.faults\.old' || true)
[ "$left" -eq 0 ] && ok "no old directory left behind" || bad "old directory left behind"
finish
