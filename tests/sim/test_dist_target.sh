#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# --distributed --target: the vigil-nodes run the selected UAVs of their
# shards as emulated flight images (the flight image on qemu-system-arm,
# one bridge per UAV in the node), the others as host agents, in a private
# network namespace. The compared outputs are byte-identical to the
# in-process run and to the in-process --target run:
#  - urban6 (patrol), 2 shards, UAV 1 emulated; then UAVs 1 and 4, one in
#    each shard; windows of more than one tick with the images;
#  - grid12 (grid search), 2 shards, UAVs 1 and 3 emulated (one a shard);
#  - the tampering medium (tamper.ini, 900 s, 2 shards, UAVs 1 and 3
#    emulated): the bridges fill the replays, the images' verdicts come
#    back in the DONE, the medium's counts are the in-process ones;
#  - responders (urban6-respond, 3300 s, 2 shards, the responder UAV 2
#    emulated): the image's record in the DONE, both intruders resolved
#    by it, the responder files byte for byte;
#  - an emulator killed at 50 s and started again at 250 s (target4): the
#    UAV fails silently and rejoins, as in-process, the same bytes; one
#    that hangs is lost after the bridge's timeout, its node is not;
#  - the comparison can fail: another seed gives other tracks.
# And a missing flight image stops the run (and a node started by hand,
# before it says HELLO) with a message naming it.
. tests/support/lib.sh
. tests/support/compare.sh
if ! can_unshare; then
  echo "  SKIP: cannot create a network namespace (unshare -n); not run"
  exit 0
fi
IMG=$BUILD/arm/uav.elf
[ -f "$IMG" ] || { bad "no flight image $IMG (make firmware)"; finish; }
files="tracks.csv timeseries.csv idleness.csv info.csv intruders.csv events.csv vigil.lcmlog"
# same NAME SCENARIO-NAME DIR-A DIR-B FILES: each file identical
same() {
  for f in $5; do
    if cmp -s "$3/$2/$f" "$4/$2/$f"; then ok "$1: $f identical"
    else bad "$1: $f differs"; fi
  done
}
# results.txt: the keys both runs write, identical
same_results() {
  grep -v '^n_lost\|^events_not_applied' "$3/$2/results.txt" > "$TMP/r1"
  grep -v '^n_lost\|^events_not_applied' "$4/$2/results.txt" > "$TMP/r2"
  cmp -s "$TMP/r1" "$TMP/r2" && ok "$1: results.txt identical" || bad "$1: results.txt differs"
}
# dist NAME SCENARIO DURATION TARGET [options]: distributed, 2 shards, into $TMP/NAME
dist() {
  n=$1 sc=$2 d=$3 t=$4
  shift 4
  host_sim/scripts/netns.sh "$BUILD/sim" "$sc" "$TMP/$n" --shards 2 --duration "$d" \
    --no-baseline --quiet --target "$t" --target-image "$IMG" "$@" 2>"$TMP/$n.err" ||
    bad "$n: the run failed: $(tail -1 "$TMP/$n.err")"
}
# inproc NAME SCENARIO DURATION [options]: in-process into $TMP/NAME
inproc() {
  n=$1 sc=$2 d=$3
  shift 3
  "$SIM" "$sc" --out "$TMP/$n" --duration "$d" --no-baseline --quiet "$@" \
    2>"$TMP/$n.err" || bad "$n: the in-process run failed: $(tail -1 "$TMP/$n.err")"
}
u=host_sim/scenarios/urban6.ini
echo "urban6, 300 s, 2 shards, UAV 1 emulated in its node"
inproc host $u 300
inproc tgt1 $u 300 --target 1 --target-image "$IMG"
dist d1 $u 300 1
same "dist + target 1 against in-process" urban6 "$TMP/host" "$TMP/d1" "$files"
same_results "dist + target 1 against in-process" urban6 "$TMP/host" "$TMP/d1"
same "dist + target 1 against in-process --target 1" urban6 "$TMP/tgt1" "$TMP/d1" "$files"
c=$TMP/d1/urban6/control.txt
check "$(grep -c '^\[uav' "$TMP/d1/urban6/target.txt") == 1" "one emulated UAV in target.txt"
check "$(value image_ticks "$TMP/d1/urban6/target.txt") == 3000" "its image ran each of the 3000 ticks"
check "$(value window_mean "$c") > 1" "windows with an image in the shard: mean K $(value window_mean "$c")"
check "$(value window_missed "$c") == 0" "nothing found inside a window"
check "$(value refused_total "$c") == 0" "nothing refused on the control channel"

echo "urban6, 300 s, 2 shards, UAVs 1 and 4 emulated (one in each shard)"
dist d14 $u 300 1,4
same "dist + target 1,4" urban6 "$TMP/host" "$TMP/d14" "$files"
check "$(grep -c '^\[uav' "$TMP/d14/urban6/target.txt") == 2" "two emulated UAVs, from two nodes"

g=host_sim/scenarios/grid12.ini
echo "grid12, 200 s, 2 shards, UAVs 1 and 3 emulated (one in each shard)"
inproc ghost $g 200
dist gd $g 200 1,3
same "grid dist + target 1,3" grid12 "$TMP/ghost" "$TMP/gd" "tracks.csv timeseries.csv heatmap.csv cells.csv vigil.lcmlog"
same_results "grid dist + target 1,3" grid12 "$TMP/ghost" "$TMP/gd"
check "$(value grid_lsum "$TMP/gd/grid12/results.txt") > 0" "the team flies the search: $(value grid_lsum "$TMP/gd/grid12/results.txt") moves"

tm=tests/fixtures/sim/tamper.ini
echo "tamper.ini, 900 s, 2 shards, UAVs 1 and 3 emulated (one in each shard)"
inproc tin $tm 900 --no-gif
dist td $tm 900 1,3 --no-gif
same_outputs "$TMP/tin/tamper" "$TMP/td/tamper"
r=$TMP/td/tamper/results.txt
# counts of the whole team: an image's verdict lost (or a replay not
# filled) makes them fall short of the in-process ones
for k in tamper_accepted_rewritten tamper_accepted_forged tamper_replayed tamper_rej_replay \
    tamper_rej_other rx_rejected rx_rej_replay; do
  check "$(value $k "$r") > 0 && $(value $k "$r") == $(value $k "$TMP/tin/tamper/results.txt")" \
    "$k = $(value $k "$r"), as in-process"
done
# an image's bridge sends the frames before a replay ahead ('R'), then
# fills it: its requests beyond its ticks, those sent again, its boot and
# the counters' request at the end
for id in 1 3; do
  q=$(awk -v u="[uav $id]" '$0 == u { p = 1; next } /^\[/ { p = 0 }
    p && $1 == "requests" { r = $3 } p && $1 == "image_ticks" { t = $3 }
    p && $1 == "resent" { s = $3 } END { print r - t - s - 2 }' "$TMP/td/tamper/target.txt")
  check "${q:-0} > 0" "UAV $id's image was sent replays: $q 'R' requests ahead of them"
done

rs=host_sim/scenarios/urban6-respond.ini
echo "urban6-respond, 3300 s, 2 shards, the responder (UAV 2) emulated"
inproc rin $rs 3300 --no-gif
dist rd $rs 3300 2 --no-gif
same_outputs "$TMP/rin/urban6-respond" "$TMP/rd/urban6-respond"
r=$TMP/rd/urban6-respond/results.txt
for e in 1 2; do
  n1=$(value respond_${e}_resolutions "$r") by=$(value respond_${e}_resolve_by "$r")
  check "${n1:-0} == 1 && ${by:-0} == 2" \
    "intruder $e claimed and resolved once, by the emulated responder (UAV $by, $(value respond_${e}_resolve "$r") s)"
done
# the image's life words: what UAV 2 knew of each intruder, and when
check "$(awk -F';' '$1 == "coop" && $3 == 2 && $4 == 1 && $7 != "" { n++ } END { print n + 0 }' \
  "$TMP/rd/urban6-respond/respond.csv") == 2" "respond.csv: UAV 2 saw both intruders resolved"

t4=tests/fixtures/sim/target4.ini
F="--no-log --target-fault kill:2@50 --target-fault restart:2@250"
echo "target4, 400 s, every UAV emulated: UAV 2's emulator killed at 50 s, a new one at 250 s"
# shellcheck disable=SC2086
inproc kin $t4 400 --target all --target-image "$IMG" $F
# shellcheck disable=SC2086
dist kd $t4 400 all $F
same "emulator killed and restarted" target4 "$TMP/kin" "$TMP/kd" "tracks.csv timeseries.csv idleness.csv info.csv events.csv"
same_results "emulator killed and restarted" target4 "$TMP/kin" "$TMP/kd"
grep -q "vigil-node: t = 50.0 s: emulated UAV 2: the emulator was killed (signal 9).*UAV 2 lost" \
  "$TMP/kd.err" && ok "the node reports the loss" || bad "no loss reported: $(cat "$TMP/kd.err")"
r=$TMP/kd/target4/results.txt
check "$(value n_lost "$r") == 1" "one UAV lost: $(value n_lost "$r")"
check "$(value lost_2_t "$r") == 50" "UAV 2 lost at t = $(value lost_2_t "$r") s"
check "$(value reboots "$r") == 1" "UAV 2 rejoined (reboots $(value reboots "$r"))"
check "$(awk '/^\[uav 2\]/ { u = 1; next } /^\[/ { u = 0 } u && /^boot = / { print $3 }' \
  "$TMP/kd/target4/target.txt") == 1" "its new emulator counted boot 1 (its PSRAM)"

echo "target4, 30 s, UAV 1 emulated: its emulator hangs (SIGSTOP) at 10 s"
dist st $t4 30 1 --target-fault stop:1@10
grep -q "vigil-node: t = 10.0 s: emulated UAV 1: the emulator did not answer in 2000 ms.*UAV 1 lost" \
  "$TMP/st.err" && ok "the node's bridge times out" || bad "no timeout reported: $(cat "$TMP/st.err")"
check "$(value lost_1_t "$TMP/st/target4/results.txt") == 10" \
  "UAV 1 lost at t = $(value lost_1_t "$TMP/st/target4/results.txt") s, its node not lost"
check "$(value n_lost "$TMP/st/target4/results.txt") == 1" "one UAV lost"

echo "the comparison can fail"
dist seed $u 100 1 --seed 2
inproc host100 $u 100
cmp -s "$TMP/seed/urban6/tracks.csv" "$TMP/host100/urban6/tracks.csv" &&
  bad "another seed gave identical tracks" || ok "another seed gives other tracks"

echo "a missing flight image"
if host_sim/scripts/netns.sh "$BUILD/sim" $u "$TMP/noimg" --shards 2 --duration 10 --quiet \
    --target 1 --target-image "$TMP/none.elf" 2>"$TMP/noimg.err"; then
  bad "the run without an image succeeded"
else
  grep -q "flight image $TMP/none.elf cannot be read" "$TMP/noimg.err" &&
    ok "vigil-sim: $(head -1 "$TMP/noimg.err" | cut -c1-90)" || bad "no clear message: $(cat "$TMP/noimg.err")"
fi
unshare -n "$BUILD/sim/vigil-node" $u --uavs 1-3 --lcm 'udpm://239.255.76.67:7667?ttl=0' --target 1 \
  --target-image "$TMP/none.elf" 2>"$TMP/node.err"
rc=$?
check "$rc == 1" "a node started by hand without the image exits 1"
grep -q "flight image $TMP/none.elf cannot be read" "$TMP/node.err" &&
  ok "vigil-node: $(head -1 "$TMP/node.err" | cut -c1-90)" || bad "no clear message: $(cat "$TMP/node.err")"
finish
