#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Responders under a forger (docs/security.md R1, R3, R7) on urban6-respond.
# Keyless: forged INFO claims and resolutions of the two real events (their
# sightings copied from the air, any generation and holder) may delay an
# event, by at most one lease plus one trip along the path (L / slowest
# vmax) and the dwell per forged INFO frame, and never block it: both
# events are resolved, each once. Keyed: every forged and replayed frame
# is refused and the run is the clean keyed run, byte for byte (rewritten
# frames are left out here: a rewrite replaces a delivery, so a keyed run
# loses it, and test_tamper.sh covers them).
. tests/support/lib.sh
base=host_sim/scenarios/urban6-respond.ini
mk() { # name, then the [radio] lines that replace "key = none", '@' between them
  name=$1; shift
  awk -v n="$name" -v r="$*" '/^name = urban6-respond/ { print "name = " n; next }
    /^key = none/ { gsub("@", "\n", r); print r; next } { print }' "$base" > "$TMP/$name.ini"
}
run() { $SIM "$TMP/$1.ini" --out "$TMP" --quiet --no-log || bad "$1: vigil-sim failed"; }
key=key=00112233445566778899aabbccddeeff
mk clean "key = none"
mk keyless "key = none@forge = 0.01@forge_max = 4@forge_from = 2100"
mk keyclean "$key"
mk keyed "$key@forge = 0.01@replay = 0.05@forge_from = 2100"
for n in clean keyless keyclean keyed; do run $n; done
c=$TMP/clean/results.txt r=$TMP/keyless/results.txt
lease=$(awk -F'[= ;]+' '/^lease/ { print $2; exit }' "$base")
dwell=$(awk -F'[= ;]+' '/^dwell/ { print $2; exit }' "$base")
vmin=$(awk -F'[= ;]+' '/^vmax/ { print $2 }' "$base" | sort -g | head -1)
L=$(value L "$r")
k=$(value tamper_forged_info "$r")
check "$k > 0 && $(value tamper_rej_layout_forged "$r") == 0" \
  "keyless: $k forged INFO claims or resolutions, none refused for its layout"
check "$(value respond_open "$r") == 0 && $(value respond_not_once "$r") == 0" \
  "keyless: every event resolved, exactly once"
bound=$(awk -v k="$k" -v l="$lease" -v L="$L" -v v="$vmin" -v d="$dwell" 'BEGIN { print k * (l + L / v + d) }')
for e in 1 2; do
  d=$(awk -v a="$(value respond_${e}_resolve "$r")" -v b="$(value respond_${e}_resolve "$c")" 'BEGIN { print a - b }')
  check "$bound > 0 && $d <= $bound" "keyless: event $e resolved $d s later than without the forger (bound $bound s)"
done
r=$TMP/keyed/results.txt
check "$(value tamper_forged "$r") > 0 && $(value tamper_forged_info "$r") > 0 && $(value tamper_accepted "$r") == 0" \
  "keyed: $(value tamper_made "$r") forged ($(value tamper_forged_info "$r") INFO) and replayed frames, none accepted"
check "$(value respond_open "$r") == 0 && $(value respond_not_once "$r") == 0" "keyed: every event resolved, exactly once"
for f in tracks.csv respond.csv respond_events.csv timeseries.csv info.csv; do
  cmp -s "$TMP/keyed/$f" "$TMP/keyclean/$f" && ok "keyed: $f as in the clean keyed run" ||
    bad "keyed: $f differs from the clean keyed run"
done
finish
