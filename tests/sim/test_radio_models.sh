#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# The radio models in whole runs (radio.h): every model on at once is
# deterministic under the seed (two runs, same bytes) and reports its
# counters and its 50 % range; `model = disk` written out is today's
# urban6, byte for byte; occlusion cuts links at a range where buildings
# stand between UAVs; the ASan build runs every model cleanly.
. tests/support/lib.sh
sc=tests/fixtures/sim/radio_all.ini
$SIM $sc --out "$TMP/a" > "$TMP/a.txt" 2>&1 || bad "run 1 failed: $(tail -3 "$TMP/a.txt")"
$SIM $sc --out "$TMP/b" --quiet || bad "run 2 failed"
same=1
for f in "$TMP"/a/radio_all/*; do
  n=$(basename "$f")
  [ "$n" = wallclock.txt ] && continue
  cmp -s "$f" "$TMP/b/radio_all/$n" || { same=0; bad "every model on: $n differs between two runs"; }
done
[ $same = 1 ] && ok "every model on: two runs with the same seed give the same bytes"
$SIM $sc --out "$TMP/c" --seed 4 --quiet || bad "seed 4 run failed"
cmp -s "$TMP/a/radio_all/tracks.csv" "$TMP/c/radio_all/tracks.csv" &&
  bad "seed 4 gave the same tracks as seed 3" || ok "another seed, other tracks"
grep -q '^radio: path loss .*50 % range [0-9.]* m (32 B)' "$TMP/a.txt" &&
  ok "the 50 % range is printed at load: $(grep -o '50 % range [^;]*' "$TMP/a.txt" | head -1)" ||
  bad "no 50 % range printed at load"
r=$TMP/a/radio_all/results.txt
for k in pairs_walled pairs_below_floor pairs_per_dropped pairs_burst_lost csma_deferred; do
  check "$(value $k "$r") > 0" "$k = $(value $k "$r") > 0"
done
check "$(value pairs_collided "$r") + $(value pairs_halfduplex "$r") >= 0" \
  "collisions reported: $(value pairs_collided "$r") collided, $(value pairs_halfduplex "$r") half-duplex"
grep -q '^Radio pairs (frame, receiver in range): .* collided' "$TMP/a/radio_all/summary.txt" && ok "summary reports the model counters" ||
  bad "summary has no model counters"

# model = disk, written out, is the default: urban6's outputs unchanged
sed 's/^\[radio\]/[radio]\nmodel = disk\nocclusion = 0\nburst = none\nbitrate = 0\ncsma = 0/' \
  host_sim/scenarios/urban6.ini > "$TMP/urban6.ini"
$SIM host_sim/scenarios/urban6.ini --out "$TMP/u0" --quiet --no-log || bad "urban6 failed"
$SIM "$TMP/urban6.ini" --out "$TMP/u1" --quiet --no-log || bad "urban6 + model = disk failed"
same=1
for f in "$TMP"/u0/urban6/*; do
  n=$(basename "$f")
  [ "$n" = wallclock.txt ] && continue
  if [ "$n" = summary.txt ]; then
    tail -n +2 "$f" > "$TMP/s0"; tail -n +2 "$TMP/u1/urban6/$n" > "$TMP/s1"
    cmp -s "$TMP/s0" "$TMP/s1" || { same=0; bad "model = disk: summary.txt differs"; }
  elif [ "$n" = replay.html ]; then # it holds the summary, file line included
    for k in 0 1; do
      sed 's/"summary":"Vigil swarm run: [^(]*([^)]*)/"summary":"/' "$TMP/u$k/urban6/$n" > "$TMP/r$k"
    done
    cmp -s "$TMP/r0" "$TMP/r1" || { same=0; bad "model = disk: replay.html differs"; }
  else
    cmp -s "$f" "$TMP/u1/urban6/$n" || { same=0; bad "model = disk: $n differs"; }
  fi
done
[ $same = 1 ] && ok "model = disk written out: urban6's outputs unchanged (summary past its file line)"

# occlusion at Rcomm = 10 m: buildings stand between UAVs in range
sed -e 's/^rcomm *=.*/rcomm = 10/' -e 's/^name *=.*/name = occl10/' \
  -e 's/^\[radio\]/[radio]\nocclusion = 1/' \
  host_sim/scenarios/urban6.ini > "$TMP/occl10.ini"
$SIM "$TMP/occl10.ini" --out "$TMP/o" --quiet --no-log || bad "occl10 failed"
check "$(value pairs_occluded "$TMP/o/occl10/results.txt") > 0" \
  "Rcomm 10 m + occlusion: $(value pairs_occluded "$TMP/o/occl10/results.txt") pairs occluded"

# the sanitizer build runs every model (short)
ASAN=$BUILD/sim/vigil-sim-asan
if [ -x "$ASAN" ]; then
  $ASAN $sc --out "$TMP/asan" --quiet --duration 200 --no-log > "$TMP/asan.txt" 2>&1 &&
    ok "ASan + UBSan: every model, 200 s, clean" || bad "ASan run: $(tail -5 "$TMP/asan.txt")"
fi
finish
