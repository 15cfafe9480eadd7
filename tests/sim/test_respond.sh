#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Responders: the two-responder and the responder-fails variants
# of urban6-respond resolve every event exactly once and leave none open;
# in the failure variant the second responder takes the lapsed claim over;
# the run is deterministic and clean under the sanitizers; a bad responder
# key names its file and line, and responders refuse the modes that cannot
# read their state.
. tests/support/lib.sh
for name in urban6-respond2 urban6-respond-fail; do
  sc=host_sim/scenarios/$name.ini
  if ! $SIM "$sc" --out "$TMP/a" --quiet; then bad "$name: run failed"; continue; fi
  r=$TMP/a/$name/results.txt
  check "$(value respond_open "$r") == 0" "$name: no event open at the end"
  check "$(value respond_not_once "$r") == 0" "$name: every event resolved exactly once"
  for e in 1 2; do
    check "$(value respond_${e}_resolutions "$r") == 1" "$name: event $e: one resolution"
    check "$(value respond_${e}_resolve "$r") > $(value respond_${e}_appear "$r")" \
      "$name: event $e resolved after it appeared"
    check "$(value respond_${e}_know_delay "$r") >= 0 && $(value respond_${e}_know_delay "$r") <= $(value respond_${e}_bound "$r")" \
      "$name: event $e: first responder knew within the eq. (18) bound"
  done
  check "$(value respond_rejoin_conv "$r") >= 0" "$name: the patrol converged after the last rejoin"
  for f in respond.csv respond_track.csv respond_events.csv; do
    [ -s "$TMP/a/$name/$f" ] && ok "$name: $f written" || bad "$name: $f missing"
  done
  case $name in
    urban6-respond2)
      for e in 1 2; do
        by=$(value respond_${e}_resolve_by "$r")
        check "$by == 2 || $by == 5" "$name: event $e resolved by a responder (UAV $by)"
      done ;;
    urban6-respond-fail)
      check "$(value respond_1_claim_by "$r") == 2 && $(value respond_1_resolve_by "$r") == 5" \
        "$name: UAV 2's lapsed claim was taken over and resolved by UAV 5"
      check "$(value respond_1_claims "$r") == 2" "$name: event 1 claimed twice (the takeover)"
      check "$(value respond_1_resolve "$r") - $(value respond_1_claim "$r") >= 2400" \
        "$name: not before the lease (2400 s) ran out" ;;
  esac
  rm -rf "$TMP/a"
done
# determinism, as tests/sim/test_determinism.sh
sc=host_sim/scenarios/urban6-respond.ini
$SIM "$sc" --out "$TMP/a" --duration 3500 --quiet || bad "urban6-respond: run 1 failed"
$SIM "$sc" --out "$TMP/b" --duration 3500 --quiet || bad "urban6-respond: run 2 failed"
n=0; diff=0
for f in "$TMP/a/urban6-respond"/*; do
  b=$(basename "$f"); [ "$b" = wallclock.txt ] && continue
  n=$((n + 1))
  cmp -s "$f" "$TMP/b/urban6-respond/$b" || { diff=1; echo "    differs: $b"; }
done
if [ $diff -eq 0 ] && [ $n -ge 10 ]; then ok "urban6-respond: $n files byte-identical"; else bad "urban6-respond: outputs differ"; fi
# the responder harness and core under ASan + UBSan, through a takeover
A=$BUILD/sim/vigil-sim-asan
if ASAN_OPTIONS=detect_leaks=1 "$A" host_sim/scenarios/urban6-respond-fail.ini --out "$TMP/s" \
    --duration 3000 --quiet > "$TMP/log" 2>&1; then
  ok "urban6-respond-fail under ASan + UBSan: clean"
else
  bad "urban6-respond-fail: sanitizer report"; head -20 "$TMP/log"
fi
# refusals
sed 's/^respond = 1$/respond = 2/' "$sc" > "$TMP/bad.ini"
line=$(grep -n '^respond = 2$' "$TMP/bad.ini" | head -1 | cut -d: -f1)
msg=$($SIM "$TMP/bad.ini" --out "$TMP/c" --quiet 2>&1) && bad "respond = 2 accepted"
case $msg in *"bad.ini:$line:"*respond*) ok "respond = 2 refused naming file, line and field" ;;
  *) bad "respond = 2: message '$msg'" ;; esac
finish
