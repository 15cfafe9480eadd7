#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Distributed mode under process faults, inside a private network namespace:
#  - a vigil-node killed with SIGKILL mid-run is that UAV's silent failure:
#    the run completes and the summary shows when it was lost and the
#    convergence after it; the node started again rejoins (fresh agent,
#    boot count 1);
#  - nodes exit non-zero with a message when the world is killed;
#  - a distributed --seed run gives the metrics of the in-process one
#    (nodes take the seed of the command line, not the file's).
. tests/support/lib.sh
if ! can_unshare; then
  echo "  SKIP: cannot create a network namespace (unshare -n); not run"
  exit 0
fi
export SIM_BIN="$BUILD/sim" TMP
run_ns() { unshare -n sh -c 'ip link set lo up && ip route add 224.0.0.0/4 dev lo && exec sh -c "$0"' "$1"; }
URL='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
export URL

echo "SIGKILL of vigil-node 3 mid-run, then a new vigil-node 3"
run_ns '
  sc=host_sim/scenarios/urban6.ini
  for id in 1 2 3 4 5 6; do
    "$SIM_BIN/vigil-node" $sc --id $id --lcm "$URL" 2>>"$TMP/nodes.err" &
    eval "p$id=\$!"
  done
  "$SIM_BIN/vigil-sim" $sc --out "$TMP/kill" --lcm "$URL" --distributed --shards 0 --no-baseline \
    --no-log --duration 16000 >/dev/null 2>"$TMP/world.err" &
  world=$!
  # follow the simulated time on the world'"'"'s progress lines (one per wall
  # second), not wall-clock sleeps: a loaded machine only slows the run
  simt() { sed -n "s/^vigil-sim: urban6: t = \([0-9]*\) .*/\1/p" "$TMP/world.err" | tail -1; }
  until_t() { k=0; while [ "$(simt)" -lt "$1" ] 2>/dev/null || [ -z "$(simt)" ]; do
    sleep 0.1; k=$((k + 1)); [ $k -lt 3000 ] || break; done; }
  # after the join of UAV 6 at 1200 s, so that the loss has its own window
  until_t 1500; kill -9 $p3
  # restart once the world has declared it lost and the team has had
  # 3000 s of simulated time to converge without it
  k=0
  while ! grep -q "UAV 3 lost" "$TMP/world.err" && [ $k -lt 600 ]; do sleep 0.1; k=$((k + 1)); done
  lost=$(sed -n "s/^vigil-sim: t = \([0-9]*\).*UAV 3 lost.*/\1/p" "$TMP/world.err")
  until_t $(( ${lost:-1000} + 3000 ))
  "$SIM_BIN/vigil-node" $sc --id 3 --lcm "$URL" 2>>"$TMP/nodes.err" &
  wait $world; echo $? > "$TMP/world.rc"
  wait
'
r=$TMP/kill/urban6/results.txt
check "$(cat "$TMP/world.rc") == 0" "the world completed the run (exit $(cat "$TMP/world.rc"))"
[ -f "$r" ] || { bad "no results"; cat "$TMP/world.err"; finish; }
check "$(value n_lost "$r") == 1" "one node lost: $(value n_lost "$r")"
check "$(value lost_3_t "$r") > 0" "UAV 3 lost at t = $(value lost_3_t "$r") s"
check "$(value lost_3_conv "$r") >= 0" "the team converged $(value lost_3_conv "$r") s after the loss"
grep -q "UAV 3 lost at t = .* converged" "$TMP/kill/urban6/summary.txt" &&
  ok "summary: $(grep 'UAV 3 lost' "$TMP/kill/urban6/summary.txt" | sed 's/^ *//')" ||
  bad "summary does not report the loss"
check "$(value reboots "$r") == 1" "the restarted node rejoined (reboots $(value reboots "$r"))"
check "$(value n_live_end "$r") == 6" "6 live UAVs at the end: $(value n_live_end "$r")"

echo "SIGKILL of the world: nodes exit 1 with a message"
run_ns '
  sc=tests/fixtures/sim/udpm6.ini
  pids=""
  for id in 1 2 3 4 5 6; do
    "$SIM_BIN/vigil-node" $sc --id $id --lcm "$URL" 2>>"$TMP/orphans.err" &
    pids="$pids $!"
  done
  "$SIM_BIN/vigil-sim" $sc --out "$TMP/wkill" --lcm "$URL" --distributed --shards 0 --no-baseline \
    --no-log --duration 100000 --quiet 2>/dev/null &
  world=$!
  sleep 1.5; kill -9 $world
  for p in $pids; do wait $p; echo $? >> "$TMP/orphans.rc"; done
'
nmsg=$(grep -c "no clock from the world for 10 s" "$TMP/orphans.err")
check "$nmsg == 6" "6 nodes said: $(head -1 "$TMP/orphans.err")"
check "$(grep -c '^1$' "$TMP/orphans.rc") == 6" "6 nodes exited 1"

echo "a node with another scenario file is refused before tick 0"
cp tests/fixtures/sim/udpm6.ini "$TMP/other.ini"
echo "; another file" >> "$TMP/other.ini"
run_ns '
  for id in 1 2 3 4 5; do
    "$SIM_BIN/vigil-node" tests/fixtures/sim/udpm6.ini --id $id --lcm "$URL" 2>/dev/null &
  done
  "$SIM_BIN/vigil-node" "$TMP/other.ini" --id 6 --lcm "$URL" 2>/dev/null &
  "$SIM_BIN/vigil-sim" tests/fixtures/sim/udpm6.ini --out "$TMP/bad" --lcm "$URL" --distributed --shards 0 \
    --no-baseline --no-log --quiet 2>"$TMP/bad.err"
  echo $? > "$TMP/bad.rc"
  wait
'
check "$(cat "$TMP/bad.rc") == 1" "the world refuses it: $(cat "$TMP/bad.err")"

echo "--seed reaches the nodes"
host_sim/scripts/netns.sh "$BUILD/sim" tests/fixtures/sim/udpm6.ini "$TMP/sd" --seed 7 --no-log --quiet ||
  bad "distributed --seed run failed"
$SIM tests/fixtures/sim/udpm6.ini --out "$TMP/sm" --seed 7 --no-log --quiet || bad "in-process --seed run failed"
$SIM tests/fixtures/sim/udpm6.ini --out "$TMP/s0" --no-log --quiet || bad "in-process run failed"
if cmp -s "$TMP/sd/udpm6/tracks.csv" "$TMP/sm/udpm6/tracks.csv"; then ok "tracks identical (--seed 7)"
else bad "tracks differ between distributed and in-process with --seed 7"; fi
if cmp -s "$TMP/s0/udpm6/tracks.csv" "$TMP/sm/udpm6/tracks.csv"; then bad "--seed 7 changed nothing"
else ok "--seed 7 gives another run than the file's seed"; fi
drop='^(rx_(corrupt_ok|rej_)|n_lost|events_not_applied|node_refused)'
grep -Ev "$drop" "$TMP/sd/udpm6/results.txt" > "$TMP/r1"
grep -Ev "$drop" "$TMP/sm/udpm6/results.txt" > "$TMP/r2"
if cmp -s "$TMP/r1" "$TMP/r2"; then ok "metrics identical: $(grep -c . "$TMP/r1") values"
else bad "metrics differ"; diff "$TMP/r1" "$TMP/r2" | head; fi
echo "scenario leave / fail / rejoin over udpm: nodes reboot on the world's boot count"
host_sim/scripts/netns.sh "$BUILD/sim" tests/fixtures/sim/rejoin.ini "$TMP/rjd" --no-log --quiet ||
  bad "distributed rejoin run failed"
$SIM tests/fixtures/sim/rejoin.ini --out "$TMP/rjm" --no-log --quiet || bad "in-process rejoin run failed"
for f in tracks.csv timeseries.csv; do
  if cmp -s "$TMP/rjd/rejoin/$f" "$TMP/rjm/rejoin/$f"; then ok "rejoin $f identical"
  else bad "rejoin $f differs between udpm and memq"; fi
done
check "$(value reboots "$TMP/rjd/rejoin/results.txt") == 2 && $(value rx_rej_replay "$TMP/rjd/rejoin/results.txt") == 0" \
  "2 reboots, no replay rejections (nodes' own counts)"
finish
