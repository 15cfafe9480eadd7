#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# The radio's two identities (radio.h) in whole runs, for every radio model
# and the tampering medium: per frame, frames_sent = frames_heard +
# frames_unheard; per (frame, receiver in range) pair, pairs = the sum of
# the pairs_* outcomes. The summary prints both, with the same numbers;
# each outcome the model can produce is non-zero; frames handed out =
# delivered + corrupted + duplicates, less those still in flight at the end
# (at most the last tick's); the same seed gives the same counters.
. tests/support/lib.sh
base=tests/fixtures/sim/radio_all.ini
# the same swarm with a plain disk radio, each model then switched on alone
disk=$TMP/radio_disk.ini
sed '/^\(model\|tx_power\|occlusion\|wall_loss\|burst\|bitrate\|csma\|loss\|corrupt\) *=/d' \
  $base > "$disk"
# a burst needs its four numbers, which --set cannot split: a file of its own
sed 's/^\[radio\]/[radio]\nburst = 0.05 0.2 0 0.9/' "$disk" > "$TMP/radio_burst.ini"
# name | scenario | options | outcomes that must be non-zero
cat > "$TMP/runs" <<EOF
disk|$disk|--set radio.rcomm=6|pairs_delivered
faults|tests/fixtures/sim/faults.ini||pairs_delivered pairs_corrupted pairs_lost copies_duplicated copies_reordered
occlusion|$disk|--set radio.rcomm=10 --set radio.occlusion=1|pairs_delivered pairs_occluded
pathloss|$disk|--set radio.model=pathloss --set radio.tx_power=-30|pairs_delivered pairs_per_dropped
pathloss_walls|$disk|--set radio.model=pathloss --set radio.tx_power=-30 --set radio.occlusion=1|pairs_delivered pairs_per_dropped pairs_below_floor
pathloss_tau0|$disk|--set radio.model=pathloss --set radio.tx_power=-30 --set radio.occlusion=1 --set radio.shadow_tau=0|pairs_delivered pairs_per_dropped pairs_below_floor
burst|$TMP/radio_burst.ini|--set radio.rcomm=6|pairs_delivered pairs_burst_lost
aloha|$disk|--set radio.rcomm=20 --set radio.bitrate=21000|pairs_delivered pairs_collided pairs_halfduplex
csma|$disk|--set radio.rcomm=20 --set radio.bitrate=21000 --set radio.csma=1|pairs_delivered pairs_collided pairs_unsent
all|$base||pairs_delivered pairs_corrupted pairs_below_floor pairs_per_dropped pairs_burst_lost pairs_lost pairs_unsent
tamper|tests/fixtures/sim/tamper.ini|--duration 1000|pairs_delivered
EOF
while IFS='|' read -r name sc opts nonzero; do
  # shellcheck disable=SC2086
  if ! $SIM "$sc" --out "$TMP/$name" --quiet --no-log --no-gif --duration 600 $opts \
      > "$TMP/$name.txt" 2>&1; then
    bad "$name: vigil-sim failed: $(tail -3 "$TMP/$name.txt")"
    continue
  fi
  d=$(find "$TMP/$name" -name results.txt | head -1)
  s=$(dirname "$d")/summary.txt
  sent=$(value frames_sent "$d"); heard=$(value frames_heard "$d"); none=$(value frames_unheard "$d")
  check "$sent > 0 && $sent == $heard + $none" "$name: frames: $sent sent = $heard heard + $none heard by none"
  p=$(value pairs "$d")
  sum=0
  for k in delivered corrupted occluded below_floor per_dropped burst_lost lost collided \
      halfduplex unsent refused; do
    sum=$((sum + $(value "pairs_$k" "$d")))
  done
  check "$p > 0 && $p == $sum" "$name: pairs: $p in range = $sum, the sum of the outcomes"
  for k in $nonzero; do
    check "$(value "$k" "$d") > 0" "$name: $k = $(value "$k" "$d")"
  done
  out=$(($(value pairs_delivered "$d") + $(value pairs_corrupted "$d") + $(value copies_duplicated "$d")))
  got=$(value frames_delivered "$d")
  check "$got <= $out && $got + 6 * 4 >= $out" "$name: $got copies handed out of $out queued"
  grep -q "^Radio frames: $sent sent = $heard heard by at least one receiver + $none heard by none$" "$s" &&
    grep -q "^Radio pairs (frame, receiver in range): $p = $(value pairs_delivered "$d") delivered " "$s" &&
    ok "$name: the summary prints both identities" || bad "$name: the summary lacks the identities"
done < "$TMP/runs"

# deterministic: the same seed, the same counters
$SIM $base --out "$TMP/again" --quiet --no-log --no-gif --duration 600 > /dev/null 2>&1
grep -E '^(frames|pairs|copies)_' "$TMP/all/radio_all/results.txt" > "$TMP/c1"
grep -E '^(frames|pairs|copies)_' "$TMP/again/radio_all/results.txt" > "$TMP/c2"
cmp -s "$TMP/c1" "$TMP/c2" && ok "every model: the same seed gives the same counters" ||
  bad "every model: the counters differ between two runs with the same seed"
finish
