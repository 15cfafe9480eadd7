#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Responders on the flight image (docs/harness.md): urban6-respond with
# its responder (UAV 2) and UAV 4 on emulated Cortex-M4s, for 3300 s (both
# intruders claimed and resolved by UAV 2), against the in-process run.
# The image boots with the responder's capability, dwell and lease, and
# its tick reply carries what the responders' record reads of the agent
# (response phase and event, claims, resolutions, yields, each intruder's
# life word): every compared output byte for byte, the responder files
# included.
. tests/support/lib.sh
. tests/support/compare.sh
IMG=$BUILD/arm/uav.elf
[ -f "$IMG" ] || { bad "no flight image $IMG (make firmware)"; finish; }
sc=host_sim/scenarios/urban6-respond.ini
D=3300
"$SIM" $sc --out "$TMP/in" --duration $D --no-baseline --no-gif --quiet 2>"$TMP/err" ||
  { bad "in-process run failed: $(tail -1 "$TMP/err")"; finish; }
"$SIM" $sc --out "$TMP/t" --duration $D --no-baseline --no-gif --quiet --target 2,4 \
  --target-image "$IMG" 2>"$TMP/err" || { bad "--target 2,4 run failed: $(tail -1 "$TMP/err")"; finish; }
echo "urban6-respond, $D s, --target 2,4, against in-process"
same_outputs "$TMP/in/urban6-respond" "$TMP/t/urban6-respond"
r=$TMP/t/urban6-respond/results.txt
for e in 1 2; do
  check "$(value respond_${e}_resolutions "$r") == 1 && $(value respond_${e}_resolve_by "$r") == 2" \
    "intruder $e resolved once, by the emulated responder (UAV $(value respond_${e}_resolve_by "$r"), $(value respond_${e}_resolve "$r") s)"
done
check "$(grep -c '^\[uav' "$TMP/t/urban6-respond/target.txt") == 2" "2 emulated UAVs in target.txt"
grep -q '^lost' "$TMP/t/urban6-respond/target.txt" && bad "an emulator was lost" || ok "no emulator lost"
finish
