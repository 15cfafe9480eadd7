#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# The harness and the core under ASan + UBSan (vigil-sim-asan): faults,
# join/failure, leave/speed, rejoins, tampering, grid search, the urban
# scenario and its run behind the autopilot model run clean.
. tests/support/lib.sh
A=$BUILD/sim/vigil-sim-asan
for sc in tests/fixtures/sim/faults.ini tests/fixtures/sim/joinfail.ini tests/fixtures/sim/leavespeed.ini \
          tests/fixtures/sim/rejoin.ini tests/fixtures/sim/tamper.ini tests/fixtures/sim/sametick.ini \
          host_sim/scenarios/grid12.ini host_sim/scenarios/urban6.ini \
          host_sim/scenarios/urban6-px4.ini; do
  if ASAN_OPTIONS=detect_leaks=1 "$A" "$sc" --out "$TMP" --duration 1500 --quiet > "$TMP/log" 2>&1; then
    ok "$sc: clean"
  else
    bad "$sc: sanitizer report"; head -20 "$TMP/log"
  fi
done
finish
