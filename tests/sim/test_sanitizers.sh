#!/bin/sh
# The harness and the core under ASan + UBSan (vigil-sim-asan): faults,
# join/failure, leave/speed, rejoins, tampering, grid search and the urban
# scenario run clean.
. tests/sim/lib.sh
A=$BUILD/sim/vigil-sim-asan
for sc in tests/sim/faults.ini tests/sim/joinfail.ini tests/sim/leavespeed.ini \
          tests/sim/rejoin.ini tests/sim/tamper.ini tests/sim/sametick.ini \
          host_sim/scenarios/grid12.ini host_sim/scenarios/urban6.ini; do
  if ASAN_OPTIONS=detect_leaks=1 "$A" "$sc" --out "$TMP" --duration 1500 --quiet > "$TMP/log" 2>&1; then
    ok "$sc: clean"
  else
    bad "$sc: sanitizer report"; head -20 "$TMP/log"
  fi
done
finish
