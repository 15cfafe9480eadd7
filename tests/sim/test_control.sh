#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# The distributed mode's control channel against a second process on the
# run's channels (tests/support/lcm_forge.c), in a private network
# namespace: urban6 with its failure of UAV 3 at 3000 s and its intruder,
# on two shards started by hand (vigil-node --uavs 1-3 and 4-6).
#  - no key: stranger's and wrong-hash quits and clocks, repeated and
#    replayed clocks, HELLOs for live UAVs and for the one the scenario
#    failed, DONEs with impossible setpoints, a DONE of one shard for a UAV
#    of the other, frame batches stamped far ahead or with another run id,
#    messages whose counts claim more than they hold: the compared outputs
#    equal the in-process run's, the run exits 0, and the refusals are
#    counted by kind in control.txt;
#  - --control-key: the same, and copies of the run's own messages with
#    fields changed; every one is refused for its tag, the outputs equal the
#    in-process run's.
. tests/support/lib.sh
if ! can_unshare; then
  echo "  SKIP: cannot create a network namespace (unshare -n); not run"
  exit 0
fi
export SIM_BIN="$BUILD/sim" TMP
URL='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
export URL
sc=host_sim/scenarios/urban6.ini
dur=3600
$SIM $sc --out "$TMP/mem" --duration $dur --no-baseline --quiet || bad "in-process run failed"
# run_forged NAME KEYFILE|"" FORGE_OPTS
run_forged() {
  NAME=$1 KEY=$2 FOPTS=$3 DUR=$dur SC=$sc unshare -n sh -c \
    'ip link set lo up && ip route add 224.0.0.0/4 dev lo && exec sh -c "$0"' '
    kopt=""; [ -n "$KEY" ] && kopt="--control-key $KEY"
    "$SIM_BIN/lcm-forge" --lcm "$URL" $FOPTS > "$TMP/$NAME.forge" 2>&1 &
    forge=$!
    for r in 1-3 4-6; do
      "$SIM_BIN/vigil-node" $SC --uavs $r --lcm "$URL" $kopt 2>>"$TMP/$NAME.nodes" &
    done
    "$SIM_BIN/vigil-sim" $SC --out "$TMP/$NAME" --lcm "$URL" --distributed --shards 0 $kopt \
      --no-baseline --duration $DUR --quiet 2>"$TMP/$NAME.err"
    echo $? > "$TMP/$NAME.rc"
    wait
  '
}
compare() {
  for f in tracks.csv timeseries.csv idleness.csv info.csv intruders.csv vigil.lcmlog; do
    if cmp -s "$TMP/$1/urban6/$f" "$TMP/mem/urban6/$f"; then ok "$1: $f identical to the in-process run"
    else bad "$1: $f differs from the in-process run"; fi
  done
  check "$(value n_live_end "$TMP/$1/urban6/results.txt") == $(value n_live_end "$TMP/mem/urban6/results.txt")" \
    "$1: $(value n_live_end "$TMP/$1/urban6/results.txt") live UAVs at the end, as in-process"
  check "$(value n_lost "$TMP/$1/urban6/results.txt") == 0" "$1: no node lost"
}
# kind K of control.txt line L: its count (0 if absent)
kind() { sed -n "s/^$1 = //p" "$3" | tr ' ' '\n' | sed -n "s/^$2=//p" | awk '{ s += $1 } END { print s + 0 }'; }
sumkind() { n=0; for u in 1 2 3 4 5 6; do
  n=$((n + $(kind "uav_${u}_$1" "$2" "$3"))); done; echo $n; }
# kind K summed over the node processes (shard_N_node_refused lines)
nodekind() { n=0; for s in $(sed -n 's/^shard_\([0-9]*\)_uavs = .*/\1/p' "$2"); do
  n=$((n + $(kind "shard_${s}_node_refused" "$1" "$2"))); done; echo $n; }

echo "no key: a second process tries to steer the run"
run_forged keyless "" ""
check "$(cat "$TMP/keyless.rc") == 0" "the run completed (exit $(cat "$TMP/keyless.rc")): $(tail -1 "$TMP/keyless.err")"
sed 's/^/    /' "$TMP/keyless.forge"
c=$TMP/keyless/urban6/control.txt
[ -s "$c" ] || bad "no control.txt"
compare keyless
check "$(value shards "$c") == 2" "two shards: $(sed -n 's/^shard_[0-9]*_uavs = //p' "$c" | tr '\n' ' ')"
for k in quit run hash stale window malformed; do
  n=$(nodekind $k "$c")
  check "$n > 0" "the nodes refused $n message(s) of kind $k"
done
for k in implausible hello_live hello_down; do
  n=$(sumkind world_refused $k "$c")
  check "$n > 0" "the world refused $n message(s) of kind $k"
done
check "$(kind uav_2_world_refused implausible "$c") > 100" "DONEs flying UAV 2 to (1995, 2002) refused: $(kind uav_2_world_refused implausible "$c")"
check "$(kind uav_3_world_refused hello_down "$c") > 0" "HELLOs for UAV 3 after the scenario failed it refused: $(kind uav_3_world_refused hello_down "$c")"
check "$(nodekind window "$c") >= 5000" "frame batches for tick 2^31 - 1 refused by UAV 2's node: $(nodekind window "$c")"
check "$(kind uav_2_world_refused slot "$c") > 0" "DONEs of the other shard for UAV 2 refused: $(kind uav_2_world_refused slot "$c")"
check "$(kind refused_unnamed malformed "$c") > 0" "DONEs whose counts claim more than they hold refused: $(kind refused_unnamed malformed "$c")"
grep -q "control channel (no key)" "$TMP/keyless/urban6/summary.txt" && ok "summary names control.txt" ||
  bad "summary has no control line"

echo "--control-key: a process without the key changes nothing"
printf '%s\n' 3f1c0a9b5e7d2468ace0135792468ace > "$TMP/key"
run_forged keyed "$TMP/key" --keyed
check "$(cat "$TMP/keyed.rc") == 0" "the keyed run completed (exit $(cat "$TMP/keyed.rc"))"
sed 's/^/    /' "$TMP/keyed.forge"
c=$TMP/keyed/urban6/control.txt
compare keyed
grep -q '^key = on' "$c" && ok "control.txt: key = on" || bad "control.txt does not say the key is on"
tag=$(( $(nodekind tag "$c") + $(sumkind world_refused tag "$c") + $(kind refused_unnamed tag "$c") ))
check "$tag > 1000" "$tag message(s) refused for their tag"
other=$(sed -n 's/^\(uav_[0-9]*_world_refused\|shard_[0-9]*_node_refused\|refused_unnamed\) = //p' "$c" | tr ' ' '\n' |
  grep -v '^none$' | grep -Ev '^(tag|slot|stale|duplicate)=' | tr '\n' ' ')
[ -z "$other" ] && ok "nothing refused but for its tag, or as an exact copy of a message of the run (stale, duplicate)" ||
  bad "refused for other reasons: $other"

echo "a node with another key never joins"
printf '%s\n' 00000000000000000000000000000001 > "$TMP/key2"
NAME=wrongkey unshare -n sh -c 'ip link set lo up && ip route add 224.0.0.0/4 dev lo && exec sh -c "$0"' '
  for id in 1 2 3 4 5; do
    "$SIM_BIN/vigil-node" tests/fixtures/sim/udpm6.ini --id $id --lcm "$URL" --control-key "$TMP/key" 2>/dev/null &
  done
  "$SIM_BIN/vigil-node" tests/fixtures/sim/udpm6.ini --id 6 --lcm "$URL" --control-key "$TMP/key2" 2>/dev/null &
  n6=$!
  "$SIM_BIN/vigil-sim" tests/fixtures/sim/udpm6.ini --out "$TMP/wk" --lcm "$URL" --distributed \
    --shards 0 --control-key "$TMP/key" --no-baseline --no-log --quiet 2>"$TMP/wk.err"
  echo $? > "$TMP/wk.rc"
  kill $n6 2>/dev/null
  wait
'
check "$(cat "$TMP/wk.rc") == 1" "the world refuses to start: $(tail -1 "$TMP/wk.err")"
grep -q "vigil-node 6 did not start" "$TMP/wk.err" && ok "it names node 6" || bad "message: $(cat "$TMP/wk.err")"
finish
