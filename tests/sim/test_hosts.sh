#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# The distributed mode across emulated hosts (host_sim/scripts/netns-hosts.sh):
# the world and three node hosts in network namespaces on one bridge, LCM
# multicast with ttl = 1 between them. Without a fault the outputs are the
# in-process run's; with node host 2's link down for 7 s its UAVs become
# silent failures, the run goes on, and when the link is back they rejoin.
. tests/support/lib.sh
if ! ip netns add vigil-probe-$$ 2>/dev/null; then
  if [ "${VIGIL_REQUIRE_NETNS:-0}" = 1 ]; then bad "cannot create network namespaces (ip netns)"
  else echo "  SKIP: cannot create network namespaces (ip netns); not run"; fi
  finish
fi
ip netns del vigil-probe-$$
sc=host_sim/scenarios/urban6.ini
echo "urban6 on three node hosts and the world's"
host_sim/scripts/netns-hosts.sh "$BUILD/sim" $sc "$TMP/h" --quiet > "$TMP/h.txt" 2>&1 ||
  bad "netns-hosts.sh failed: $(tail -3 "$TMP/h.txt")"
$SIM $sc --out "$TMP/mem" --no-baseline --quiet 2>/dev/null
for f in tracks.csv timeseries.csv idleness.csv info.csv vigil.lcmlog; do
  cmp -s "$TMP/mem/urban6/$f" "$TMP/h/urban6/$f" && ok "$f byte-identical to the in-process run" ||
    bad "$f differs from the in-process run"
done
for k in 1 2 3; do
  pk=$(sed -n "s/^netns-hosts: node host $k, v0: \([0-9]*\) packets in, \([0-9]*\) out/\1 \2/p" "$TMP/h.txt")
  check "$(echo "$pk" | awk '{ print ($1 > 0 && $2 > 0) }') == 1" "node host $k's link carried frames both ways ($pk packets in, out)"
done
echo "node host 2's link down 7 s, then up (UAVs 3 and 4; UAV 3 fails by the scenario at 3000 s)"
host_sim/scripts/netns-hosts.sh "$BUILD/sim" $sc "$TMP/c" --quiet --duration 100000 \
  --cut 2:1.5:7 > "$TMP/c.txt" 2>&1 || bad "netns-hosts.sh with a cut failed: $(tail -3 "$TMP/c.txt")"
s=$TMP/c/urban6/summary.txt
grep -q "node host 2's link down" "$TMP/c.txt" && ok "the link went down mid-run" ||
  bad "the run ended before the cut"
# the cut lands at a wall time: on a quiet machine after UAV 3's failure
# at 3000 s (UAV 4 lost alone, 5 flying at the end), on a loaded one before
# it (UAVs 3 and 4 lost together, named by the first; the failure aimed at
# a lost UAV is not applied, counted, and both rejoin: 6 flying)
lt=$(sed -n 's/^  UAV [34] lost at t = \([0-9]*\).*/\1/p' "$s" | head -1)
if [ -z "$lt" ]; then bad "no UAV of host 2 was lost"; finish; fi
ok "host 2's UAVs lost: $(grep -Eo 'UAV [34] lost at t = [0-9.]* s' "$s")"
grep -q "UAV 4 booted 1 time(s) more (rejoined)" "$s" && ok "UAV 4 rejoined when the link came back" ||
  bad "UAV 4 did not rejoin"
grep -Eq "UAV [1256] lost at" "$s" && bad "a UAV of another host was lost" ||
  ok "the other hosts' UAVs flew on"
grep -q "starting again to rejoin" "$TMP/c.txt" && ok "host 2's node started again to rejoin" ||
  bad "host 2's node did not start again"
r=$TMP/c/urban6/results.txt
if [ "$lt" -lt 3000 ]; then
  check "$(value events_not_applied "$r") == 1" "cut at $lt s, before UAV 3's failure: that event not applied ($(value events_not_applied "$r"))"
  check "$(value n_live_end "$r") == 6" "6 UAVs flying at the end (UAV 3 rejoined with UAV 4)"
else
  check "$(value events_not_applied "$r") == 0" "cut at $lt s, after UAV 3's failure: every event applied"
  check "$(value n_live_end "$r") == 5" "5 UAVs flying at the end (UAV 3 failed by the scenario)"
fi
finish
