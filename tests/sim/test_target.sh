#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Emulated UAVs give the host run's results, bit for bit: urban6 with all
# six UAVs running the flight image on emulated Cortex-M4s (qemu-system-arm,
# mps2-an386), then a mixed team (UAVs 1, 3 and 5 emulated), against the
# in-process run. The run is cut to TARGET_DURATION s (400 by default) to
# keep make test-sim short; make sim-target compares the full 6000 s.
. tests/support/lib.sh
D=${TARGET_DURATION:-400}
IMG=$BUILD/arm/uav.elf
[ -f "$IMG" ] || { bad "no flight image $IMG (make firmware)"; finish; }
sc=host_sim/scenarios/urban6.ini
"$SIM" $sc --out "$TMP/host" --duration "$D" --no-baseline --quiet 2>"$TMP/host.err" ||
  { bad "host run failed: $(cat "$TMP/host.err")"; finish; }
for t in all 1,3,5; do
  echo "urban6, $D s, --target $t"
  start=$(date +%s)
  if ! "$SIM" $sc --out "$TMP/t$t" --duration "$D" --no-baseline --quiet --target "$t" \
      --target-image "$IMG" 2>"$TMP/t.err"; then
    bad "--target $t run failed: $(cat "$TMP/t.err")"; continue
  fi
  ok "ran in $(( $(date +%s) - start )) s wall"
  for f in tracks.csv timeseries.csv idleness.csv summary.txt results.txt info.csv vigil.lcmlog; do
    if cmp -s "$TMP/host/urban6/$f" "$TMP/t$t/urban6/$f"; then ok "$f byte-identical"
    else bad "$f differs from the host run"; fi
  done
  n=$(grep -c '^\[uav' "$TMP/t$t/urban6/target.txt")
  check "$n == $([ "$t" = all ] && echo 6 || echo 3)" "$n emulated UAV(s) reported in target.txt"
  want=$([ "$t" = all ] && echo 5 || echo 3) # UAV 6 joins at 1200 s
  [ "$D" -gt 1200 ] && [ "$t" = all ] && want=6
  check "$(grep -c '^boot = 0' "$TMP/t$t/urban6/target.txt") == $want" "$want booted once (boot count 0)"
  grep -q '^lost' "$TMP/t$t/urban6/target.txt" && bad "an emulator was lost" || ok "no emulator lost"
done
# a grid mission on the image: every UAV emulated, the same bytes as the host run
g=host_sim/scenarios/grid12.ini
echo "grid12, 300 s, --target all"
"$SIM" $g --out "$TMP/gh" --duration 300 --no-baseline --quiet 2>/dev/null
if "$SIM" $g --out "$TMP/gt" --duration 300 --no-baseline --quiet --target all \
    --target-image "$IMG" 2>"$TMP/g.err"; then
  for f in tracks.csv timeseries.csv summary.txt results.txt vigil.lcmlog; do
    cmp -s "$TMP/gh/grid12/$f" "$TMP/gt/grid12/$f" && ok "grid: $f byte-identical" ||
      bad "grid: $f differs from the host run"
  done
  check "$(value grid_lsum "$TMP/gt/grid12/results.txt") > 0" "the emulated team flies the search: $(value grid_lsum "$TMP/gt/grid12/results.txt") moves"
else
  bad "grid --target all failed: $(cat "$TMP/g.err")"
fi
# the UART image: the same run over UART0 instead of semihosting
UART_IMG=$BUILD/arm/uav-uart.elf
if [ -f "$UART_IMG" ]; then
  echo "urban6, 100 s, --target 1,3,5 with the UART image"
  "$SIM" $sc --out "$TMP/host100u" --duration 100 --no-baseline --quiet 2>/dev/null
  if "$SIM" $sc --out "$TMP/uart" --duration 100 --no-baseline --quiet --target 1,3,5 \
      --target-image "$UART_IMG" 2>"$TMP/u.err"; then
    for f in tracks.csv timeseries.csv results.txt vigil.lcmlog; do
      cmp -s "$TMP/host100u/urban6/$f" "$TMP/uart/urban6/$f" && ok "UART image: $f byte-identical" ||
        bad "UART image: $f differs from the host run"
    done
    check "$(grep -c '^link = uart' "$TMP/uart/urban6/target.txt") == 3" "the three images talk over UART0"
  else
    bad "UART image run failed: $(cat "$TMP/u.err")"
  fi
else
  bad "no UART image $UART_IMG (make firmware)"
fi
check "$(grep -c '^link = semihosting' "$TMP/t1,3,5/urban6/target.txt") == 3" \
  "uav.elf talks over semihosting"
# the check above must be able to fail: a different seed is not identical
"$SIM" $sc --out "$TMP/seed" --duration 100 --no-baseline --quiet --seed 2 --target 1 \
  --target-image "$IMG" 2>/dev/null
"$SIM" $sc --out "$TMP/host100" --duration 100 --no-baseline --quiet 2>/dev/null
cmp -s "$TMP/seed/urban6/tracks.csv" "$TMP/host100/urban6/tracks.csv" &&
  bad "another seed gave identical tracks: the comparison sees nothing" ||
  ok "another seed gives other tracks (the comparison can fail)"
finish
