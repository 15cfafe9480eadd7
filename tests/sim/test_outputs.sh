#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Outputs in patrolling_sim's terms (host_sim/metrics.h "Node idleness"):
# idleness.csv writes both path ends (node 0 at s = 0 included), its
# Interferences column is a cumulative count (never goes down, unlike a
# count of the UAVs in range), and results.txt holds the metric set
# (global min/avg/std/max, per node worst/avg/median/std, visits, complete
# patrol cycles), consistent with the CSV.
. tests/support/lib.sh
$SIM host_sim/scenarios/urban6.ini --out "$TMP" --quiet --no-log --duration 1500 ||
  bad "vigil-sim failed"
d=$TMP/urban6
r=$d/results.txt
last=$(($(value node_count "$r") - 1))
n0=$(awk -F';' 'NR > 1 && $3 == 0' "$d/idleness.csv" | wc -l)
nl=$(awk -F';' -v k="$last" 'NR > 1 && $3 == k' "$d/idleness.csv" | wc -l)
check "$n0 > 0" "node 0 (s = 0) written $n0 times"
check "$nl > 0" "node $last (s = L) written $nl times"
down=$(awk -F';' 'NR > 1 { if ($5 < m) d++; m = $5 } END { print d + 0 }' "$d/idleness.csv")
check "$down == 0" "Interferences never decreases (cumulative)"
lastint=$(tail -1 "$d/idleness.csv" | cut -d';' -f5)
check "$lastint <= $(value interferences "$r")" "last Interferences $lastint <= run total $(value interferences "$r")"
rows=$(($(wc -l < "$d/idleness.csv") - 1))
check "$rows == $(value node_intervals "$r")" "one idleness.csv row per interval ($rows)"
# global stats recomputed from the CSV
set -- $(awk -F';' 'NR > 1 { n++; s += $4; q += $4 * $4; if (n == 1 || $4 < mn) mn = $4; if ($4 > mx) mx = $4 }
  END { printf "%.3f %.3f %.3f %.3f", mn, s / n, sqrt(q / n - (s / n) ^ 2), mx }' "$d/idleness.csv")
check "$1 - $(value node_gmin "$r") < 0.051 && $(value node_gmin "$r") - $1 < 0.051" "global min $1"
check "$2 - $(value node_gavg "$r") < 0.051 && $(value node_gavg "$r") - $2 < 0.051" "global avg $2"
check "$3 - $(value node_gstd "$r") < 0.051 && $(value node_gstd "$r") - $3 < 0.051" "global std $3"
check "$4 - $(value node_gmax "$r") < 0.051 && $(value node_gmax "$r") - $4 < 0.051" "global max $4"
check "$(value node_worst_avg "$r") >= $(value node_median_avg "$r")" "worst node average >= median"
check "$(value node_visits "$r") >= $(value node_intervals "$r") + $(value node_count "$r") - $(value node_no_interval "$r")" "visits = intervals + first visits"
check "$(value node_cycles "$r") >= 1" "$(value node_cycles "$r") complete patrol cycles"
grep -q '^Node idleness' "$d/summary.txt" && ok "summary has the node idleness section" ||
  bad "summary has no node idleness section"
finish
