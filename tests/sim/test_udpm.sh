#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# The udpm multi-process run (the world and its vigil-node shards, inside a
# private network namespace) gives the same metrics as the in-process run:
# tracks, time series, idleness and info files byte-identical.
. tests/support/lib.sh
if ! can_unshare; then
  echo "  SKIP: cannot create a network namespace (unshare -n needs root or"
  echo "        user namespaces); the udpm test did not run"
  exit 0
fi
sc=tests/fixtures/sim/udpm6.ini
host_sim/scripts/netns.sh "$BUILD/sim" "$sc" "$TMP/udpm" --quiet || bad "distributed run failed"
$SIM "$sc" --out "$TMP/mem" --quiet || bad "in-process run failed"
for f in tracks.csv timeseries.csv idleness.csv info.csv vigil.lcmlog; do
  if cmp -s "$TMP/udpm/udpm6/$f" "$TMP/mem/udpm6/$f"; then ok "$f identical (udpm vs memq)"
  else bad "$f differs between udpm and memq"; fi
done
# every value but those only the in-process world can see (which frames
# an agent accepted after corruption, rejection reasons) and the
# distributed run's own (nodes lost)
drop='^(rx_(corrupt_ok|rej_)|n_lost|events_not_applied|node_refused)'
grep -Ev "$drop" "$TMP/udpm/udpm6/results.txt" > "$TMP/r1"
grep -Ev "$drop" "$TMP/mem/udpm6/results.txt" > "$TMP/r2"
if cmp -s "$TMP/r1" "$TMP/r2"; then ok "metrics identical: $(grep -c . "$TMP/r1") values"
else bad "metrics differ"; diff "$TMP/r1" "$TMP/r2" | head; fi
echo "in-process agents, frames over udpm (--lcm)"
unshare -n sh -c 'ip link set lo up && ip route add 224.0.0.0/4 dev lo && exec "$0" "$@"' \
  "$SIM" "$sc" --out "$TMP/lcm" --quiet --lcm 'udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304' ||
  bad "--lcm udpm run failed"
if cmp -s "$TMP/lcm/udpm6/tracks.csv" "$TMP/mem/udpm6/tracks.csv"; then ok "--lcm udpm: tracks identical to memq"
else bad "--lcm udpm: tracks differ"; fi
echo "grid search over udpm (vigil-node shards)"
host_sim/scripts/netns.sh "$BUILD/sim" host_sim/scenarios/grid12.ini "$TMP/gudpm" --duration 700 --quiet ||
  bad "distributed grid run failed"
$SIM host_sim/scenarios/grid12.ini --out "$TMP/gmem" --duration 700 --quiet || bad "grid run failed"
for f in tracks.csv timeseries.csv heatmap.csv; do
  if cmp -s "$TMP/gudpm/grid12/$f" "$TMP/gmem/grid12/$f"; then ok "grid $f identical (udpm vs memq)"
  else bad "grid $f differs between udpm and memq"; fi
done
finish
