#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Faults through the harness: 30% loss + duplication + reordering + bit-flip
# corruption; a join and a silent failure; an announced leave and a speed
# change. Asserts the outcomes.
. tests/support/lib.sh
echo "faults: 30% loss, 20% duplication, 20% reordering, 20% corruption"
$SIM tests/fixtures/sim/faults.ini --out "$TMP" --quiet || bad "vigil-sim crashed or failed"
r=$TMP/faults/results.txt
[ -f "$r" ] || { bad "no results"; finish; }
check "$(value frames_corrupted "$r") > 100" "corrupted deliveries injected: $(value frames_corrupted "$r")"
check "$(value rx_corrupt "$r") == $(value frames_corrupted "$r")" "every corrupted delivery reached an agent"
check "$(value rx_corrupt_ok "$r") == 0" "corrupted frames accepted: $(value rx_corrupt_ok "$r") (all rejected)"
check "$(value part_err_end "$r") < 0.05" "partition of [0, L] restored: error $(value part_err_end "$r")"
check "$(value seg_err_end "$r") < 0.05" "segments proportional to speed: error $(value seg_err_end "$r")"
check "$(value conv_0 "$r") >= 0" "converged from the start after $(value conv_0 "$r") s"
check "$(value intruder_1_all "$r") > 0" "no info lost: intruder known by every UAV at $(value intruder_1_all "$r") s"
check "$(value stalls "$r") == 0" "no UAV stuck on the path"

echo "the same with a team key (SipHash tags, replay filter): duplicates are replays"
sed 's/^delay = 1/delay = 1\nkey = 00112233445566778899aabbccddeeff/; s/^name = faults/name = faultskey/' \
  tests/fixtures/sim/faults.ini > "$TMP/faultskey.ini"
$SIM "$TMP/faultskey.ini" --out "$TMP" --quiet || bad "vigil-sim failed (keyed)"
r=$TMP/faultskey/results.txt
check "$(value rx_rej_replay "$r") > 100" "duplicated or replayed frames rejected: $(value rx_rej_replay "$r")"
check "$(value rx_corrupt_ok "$r") == 0" "corrupted frames accepted: 0 of $(value rx_corrupt "$r")"
check "$(value part_err_end "$r") < 0.05" "partition restored: error $(value part_err_end "$r")"
check "$(value intruder_1_all "$r") > 0" "no info lost (keyed)"

echo "join at 600 s and silent failure at 1500 s"
$SIM tests/fixtures/sim/joinfail.ini --out "$TMP" --quiet || bad "vigil-sim failed"
r=$TMP/joinfail/results.txt
check "$(value conv_1_kind "$r") == 1 && $(value conv_1 "$r") >= 0" "team recovers after the join: $(value conv_1 "$r") s"
check "$(value conv_2_kind "$r") == 2 && $(value conv_2 "$r") >= 0" "team recovers after the silent failure: $(value conv_2 "$r") s"
check "$(value n_live_end "$r") == 4" "4 live UAVs at the end"
check "$(value part_err_end "$r") < 0.05" "partition restored: error $(value part_err_end "$r")"
check "$(value intruder_2_all "$r") > 0" "intruder 2 known by every live UAV"

echo "announced leave at 1500 s and speed change at 2200 s"
$SIM tests/fixtures/sim/leavespeed.ini --out "$TMP" --quiet || bad "vigil-sim failed"
r=$TMP/leavespeed/results.txt
check "$(value conv_2_kind "$r") == 3 && $(value conv_2 "$r") >= 0" "team recovers after the leave: $(value conv_2 "$r") s"
check "$(value conv_3_kind "$r") == 4 && $(value conv_3 "$r") >= 0" "segments follow the speed change: $(value conv_3 "$r") s"
check "$(value n_live_end "$r") == 4" "4 UAVs left in the mission"
finish
