#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Grid search through the harness (Nattero et al., Algorithm 1): a Moving AI map,
# D = 2, four UAVs; every free cell reached D times, everyone home; l_i
# consistent with the arrivals. Then 30% loss: still covered and home.
. tests/support/lib.sh
sc=host_sim/scenarios/grid12.ini
$SIM "$sc" --out "$TMP" --quiet || bad "vigil-sim failed"
r=$TMP/grid12/results.txt
check "$(value grid_cover "$r") > 0" "every free cell reached twice at $(value grid_cover "$r") s"
check "$(value grid_all_done "$r") == 1" "all UAVs home and done at $(value grid_done "$r") s"
check "$(value grid_tsum "$r") + 4 >= 2 * $(value grid_free "$r")" "edges flown $(value grid_tsum "$r") >= D x free cells - start"
check "$(value grid_lmax "$r") <= $(value grid_lsum "$r")" "l_i max <= sum"
sed 's/^\[radio\]/[radio]\nloss = 0.3\ncorrupt = 0.1/; s/^name = grid12/name = grid12lossy/' "$sc" > "$TMP/lossy.ini"
mkdir -p "$TMP/maps" && cp host_sim/scenarios/maps/yard12.map "$TMP/maps/"
$SIM "$TMP/lossy.ini" --out "$TMP" --quiet || bad "vigil-sim failed (lossy)"
r=$TMP/grid12lossy/results.txt
check "$(value grid_cover "$r") > 0" "30% loss: covered at $(value grid_cover "$r") s"
check "$(value grid_all_done "$r") == 1" "30% loss: all home"
check "$(value rx_corrupt_ok "$r") == 0" "30% loss: corrupted frames accepted: $(value rx_corrupt_ok "$r") of $(value rx_corrupt "$r")"
finish
