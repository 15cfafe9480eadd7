#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Acceptance of `make sim` (host_sim/scenarios/urban6.ini): cooperative max
# area idleness below the non-cooperative one; convergence after the join
# and after the silent failure; intruder info reaching every live UAV within
# the eq. (18) bound; nobody stuck on the path.
. tests/support/lib.sh
$SIM host_sim/scenarios/urban6.ini --out "$TMP" --quiet --no-log || bad "vigil-sim failed"
r=$TMP/urban6/results.txt
check "$(value ratio_hmax_peak "$r") < 1" "max area idleness coop / non-coop = $(value ratio_hmax_peak "$r")"
check "$(value conv_1_kind "$r") == 1 && $(value conv_1 "$r") >= 0" "converged $(value conv_1 "$r") s after the join"
check "$(value conv_2_kind "$r") == 2 && $(value conv_2 "$r") >= 0" "converged $(value conv_2 "$r") s after the failure"
check "$(value intruder_1_all "$r") > 0" "intruder known by every live UAV at $(value intruder_1_all "$r") s"
check "$(value intruder_1_all "$r") - $(value intruder_1_detect "$r") <= $(value intruder_1_bound "$r")" "info latency within N L / sum v = $(value intruder_1_bound "$r") s"
check "$(value stalls "$r") == 0" "no UAV stuck on the path"
finish
