#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Determinism: two runs of the same scenario and seed give byte-identical
# outputs (every file except wallclock.txt); a different seed differs.
. tests/support/lib.sh
for sc in host_sim/scenarios/urban6.ini tests/fixtures/sim/faults.ini; do
  name=$(sed -n 's/^name *= *//p' "$sc" | head -1)
  $SIM "$sc" --out "$TMP/a" --duration 1500 --quiet || bad "$sc: run 1 failed"
  $SIM "$sc" --out "$TMP/b" --duration 1500 --quiet || bad "$sc: run 2 failed"
  n=0; diff=0
  for f in "$TMP/a/$name"/*; do
    b=$(basename "$f"); [ "$b" = wallclock.txt ] && continue
    n=$((n + 1))
    cmp -s "$f" "$TMP/b/$name/$b" || { diff=1; echo "    differs: $b"; }
  done
  if [ $diff -eq 0 ] && [ $n -ge 8 ]; then ok "$sc: $n files byte-identical"; else bad "$sc: outputs differ"; fi
  $SIM "$sc" --out "$TMP/c" --duration 1500 --seed 12345 --quiet || bad "$sc: run 3 failed"
  if cmp -s "$TMP/a/$name/tracks.csv" "$TMP/c/$name/tracks.csv"; then
    bad "$sc: another seed gives the same tracks"
  else
    ok "$sc: another seed gives other tracks"
  fi
  rm -rf "$TMP/a" "$TMP/b" "$TMP/c"
done
finish
