#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Acceptance of `make sim SIM_SCENARIO=host_sim/scenarios/urban6-poly.ini`:
# the patrol mission on the polygon planner's path converges after the join
# and after the silent failure, visits every node of the path, and nobody
# stalls on it (an out-and-back fold in the path would stall every UAV).
. tests/support/lib.sh
$SIM host_sim/scenarios/urban6-poly.ini --out "$TMP" --quiet --no-log || bad "vigil-sim failed"
r=$TMP/urban6-poly/results.txt
check "$(value conv_1_kind "$r") == 1 && $(value conv_1 "$r") >= 0" "converged $(value conv_1 "$r") s after the join"
check "$(value conv_2_kind "$r") == 2 && $(value conv_2 "$r") >= 0" "converged $(value conv_2 "$r") s after the failure"
check "$(value stalls "$r") == 0" "no UAV stuck on the path"
check "$(value node_no_interval "$r") == 0" "every path node revisited ($(value node_count "$r") nodes)"
check "$(value path_hmax_end "$r") < $(value conv_2_t "$r")" "path idleness at the end $(value path_hmax_end "$r") s"
finish
