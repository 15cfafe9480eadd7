#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Shards: vigil-sim --distributed --shards K starts K vigil-nodes, each
# hosting a contiguous range of the UAVs, in a private network namespace;
# the compared outputs (tracks, time series, idleness, info, intruders, the
# LCM log of the frames) are byte-identical to the in-process run for
#  - urban6 with K = 1, 2 (through the failure of UAV 3 at 3000 s) and 6
#    (one node per UAV);
#  - the grid search grid12 with K = 1, 2 and 4 (one node per UAV; its
#    heat map too);
#  - team50, 50 UAVs in 2 shards: clocks and DONEs over one datagram, so
#    fragmented by udpm (UAV 7 fails at 600 s);
#  - the responders of urban6-respond (K = 2; respond.csv,
#    respond_events.csv, respond_track.csv too);
#  - nodes started by hand with lists that are not ranges (--shards 0,
#    vigil-node --uavs 1,3,5 and 2,4,6).
# And the command lines that cannot make a run are refused before any.
. tests/support/lib.sh
if ! can_unshare; then
  echo "  SKIP: cannot create a network namespace (unshare -n); not run"
  exit 0
fi
URL='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
export SIM_BIN="$BUILD/sim" TMP URL
files="tracks.csv timeseries.csv idleness.csv info.csv intruders.csv vigil.lcmlog"
# same NAME SCENARIO-NAME DIR-A DIR-B FILES: each file identical
same() {
  for f in $5; do
    if cmp -s "$3/$2/$f" "$4/$2/$f"; then ok "$1: $f identical to the in-process run"
    else bad "$1: $f differs from the in-process run"; fi
  done
}
# shards SCENARIO NAME K DURATION: distributed run into $TMP/NAME-K
shards() {
  host_sim/scripts/netns.sh "$BUILD/sim" "$1" "$TMP/$2-$3" --shards "$3" --duration "$4" \
    --no-baseline --quiet 2>"$TMP/$2-$3.err" || bad "$2, $3 shard(s): the run failed: $(tail -1 "$TMP/$2-$3.err")"
  c=$TMP/$2-$3/$2/control.txt
  check "$(value shards "$c") == $3" "$2: $(value shards "$c") shard(s): $(sed -n 's/^shard_[0-9]*_uavs = //p' "$c" | tr '\n' ' ')"
  check "$(value refused_total "$c") == 0" "$2: nothing refused"
}

echo "urban6, K = 1, 2, 6"
$SIM host_sim/scenarios/urban6.ini --out "$TMP/m1" --duration 1000 --no-baseline --quiet || bad "in-process run failed"
$SIM host_sim/scenarios/urban6.ini --out "$TMP/m2" --duration 3200 --no-baseline --quiet || bad "in-process run failed"
shards host_sim/scenarios/urban6.ini urban6 1 1000
same "urban6, 1 shard" urban6 "$TMP/m1" "$TMP/urban6-1" "$files"
shards host_sim/scenarios/urban6.ini urban6 2 3200
same "urban6, 2 shards" urban6 "$TMP/m2" "$TMP/urban6-2" "$files"
check "$(value n_live_end "$TMP/urban6-2/urban6/results.txt") == 5" "urban6, 2 shards: UAV 3 failed at 3000 s, 5 flying at the end"
shards host_sim/scenarios/urban6.ini urban6 6 1000
same "urban6, 6 shards" urban6 "$TMP/m1" "$TMP/urban6-6" "$files"

echo "grid12 (grid search), K = 1, 2, 4"
$SIM host_sim/scenarios/grid12.ini --out "$TMP/g" --duration 700 --no-baseline --quiet || bad "in-process grid run failed"
for k in 1 2 4; do
  shards host_sim/scenarios/grid12.ini grid12 $k 700
  same "grid12, $k shard(s)" grid12 "$TMP/g" "$TMP/grid12-$k" "$files heatmap.csv"
done

echo "team50 (50 UAVs: messages in fragments), K = 2"
$SIM tests/fixtures/sim/team50.ini --out "$TMP/t50" --duration 700 --quiet || bad "in-process team50 run failed"
shards tests/fixtures/sim/team50.ini team50 2 700
same "team50, 2 shards" team50 "$TMP/t50" "$TMP/team50-2" "$files"

echo "urban6-respond (responders), K = 2"
sc=host_sim/scenarios/urban6-respond.ini
$SIM $sc --out "$TMP/r" --duration 3400 --quiet || bad "in-process responders run failed"
host_sim/scripts/netns.sh "$BUILD/sim" $sc "$TMP/rd" --shards 2 --duration 3400 --quiet \
  2>"$TMP/rd.err" || bad "distributed responders run failed: $(tail -1 "$TMP/rd.err")"
same "urban6-respond" urban6-respond "$TMP/r" "$TMP/rd" \
  "$files respond.csv respond_events.csv respond_track.csv"
for k in respond_1_resolve respond_2_resolve respond_not_once respond_idle_max_twin; do
  a=$(value $k "$TMP/r/urban6-respond/results.txt") b=$(value $k "$TMP/rd/urban6-respond/results.txt")
  [ -n "$a" ] && [ "$a" = "$b" ] && ok "urban6-respond: $k = $b, as in-process" ||
    bad "urban6-respond: $k = '$b', in-process '$a'"
done

echo "nodes by hand: --shards 0, vigil-node --uavs 1,3,5 and 2,4,6"
unshare -n sh -c 'ip link set lo up && ip route add 224.0.0.0/4 dev lo && exec sh -c "$0"' '
  for l in 1,3,5 2,4,6; do
    "$SIM_BIN/vigil-node" host_sim/scenarios/urban6.ini --uavs $l --lcm "$URL" 2>>"$TMP/hand.nodes" &
  done
  "$SIM_BIN/vigil-sim" host_sim/scenarios/urban6.ini --out "$TMP/hand" --lcm "$URL" --distributed \
    --shards 0 --duration 1000 --no-baseline --quiet 2>"$TMP/hand.err"
  echo $? > "$TMP/hand.rc"
  wait
'
check "$(cat "$TMP/hand.rc") == 0" "the run completed (exit $(cat "$TMP/hand.rc"))"
same "by hand" urban6 "$TMP/m1" "$TMP/hand" "$files"
grep -q '^shard_[0-9]*_uavs = 1,3,5$' "$TMP/hand/urban6/control.txt" &&
  grep -q '^shard_[0-9]*_uavs = 2,4,6$' "$TMP/hand/urban6/control.txt" &&
  ok "control.txt names the two shards 1,3,5 and 2,4,6" || bad "control.txt: $(grep shard_ "$TMP/hand/urban6/control.txt")"

echo "refused command lines"
msg=$($SIM host_sim/scenarios/urban6.ini --out "$TMP/x" --shards 2 2>&1) && bad "--shards without --distributed accepted"
case $msg in *"--shards splits"*) ok "--shards without --distributed: $msg" ;; *) bad "message: $msg" ;; esac
msg=$($SIM host_sim/scenarios/urban6.ini --out "$TMP/x" --distributed --shards 2x 2>&1) && bad "--shards 2x accepted"
case $msg in *"--shards '2x'"*) ok "--shards 2x refused" ;; *) bad "message: $msg" ;; esac
msg=$(unshare -n sh -c 'ip link set lo up && ip route add 224.0.0.0/4 dev lo && exec "$0" "$@"' \
  "$SIM" host_sim/scenarios/urban6.ini --out "$TMP/x" --lcm "$URL" --distributed --shards 7 2>&1) &&
  bad "7 shards of 6 UAVs accepted"
case $msg in *"more shards than the 6 UAVs"*) ok "--shards 7 of 6 UAVs refused" ;; *) bad "message: $msg" ;; esac
for l in 0 5-3 1,,2 7-x; do
  "$BUILD/sim/vigil-node" host_sim/scenarios/urban6.ini --uavs "$l" --lcm "$URL" 2>"$TMP/n.err"
  rc=$?
  check "$rc == 2" "vigil-node --uavs '$l': exit $rc, $(head -1 "$TMP/n.err")"
done
"$BUILD/sim/vigil-node" host_sim/scenarios/urban6.ini --uavs 5-9 --lcm "$URL" 2>"$TMP/n.err"
rc=$?
check "$rc == 1" "vigil-node --uavs 5-9 of urban6: exit $rc, $(head -1 "$TMP/n.err")"
[ ! -e "$TMP/x" ] || [ -z "$(ls -A "$TMP/x" 2>/dev/null)" ] && ok "nothing written by the refused runs" ||
  bad "the refused runs wrote $TMP/x"
finish
