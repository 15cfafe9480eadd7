#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tools/bench/check-grid-compact.sh FULL COMPACT OUTDIR TAG MAP... - run
# grid_trace built in the full and in the compact grid layout on the same
# maps (make grid-compact-check; TEAMS, DS and SEEDS pass through), run for
# run. A run must make the same moves in both unless the chooser reads u
# beyond the compact layout's saturation: only Node Count does, and only
# once a cell had 255 visits (grid.md, "Storage"). Prints per chooser the
# runs, how many differ, the largest true visit count seen, the largest
# max l_i in each layout and, over the runs that differ, the geometric
# mean of max l_i compact / full.
set -eu
full=$1 compact=$2 out=$3 tag=$4
shift 4
mkdir -p "$out"
"$full" "$@" >"$out/trace-$tag-full.txt" || { echo "grid-compact-check: full-layout runs failed"; exit 1; }
"$compact" "$@" >"$out/trace-$tag-compact.txt" || { echo "grid-compact-check: compact-layout runs failed"; exit 1; }
paste -d ' ' "$out/trace-$tag-full.txt" "$out/trace-$tag-compact.txt" | awk -v umax=255 -v tag="$tag" '
$2 != $11 || $3 != $12 || $4 != $13 || $5 != $14 || $6 != $15 {
    print "grid-compact-check: the two runs are not the same rows: " $0; bad = 1; exit 1 }
{
    a = $3; runs[a]++; if (!(a in order)) { order[a] = ++na; name[na] = a }
    if (!($2 in maps)) { maps[$2] = 1; nmaps++ }
    if ($9 > maxu[a]) maxu[a] = $9
    if ($7 > lf[a]) lf[a] = $7
    if ($16 > lc[a]) lc[a] = $16
    if ($8 != $17) {
        diff[a]++
        if (a != "NC" || $9 < umax) {
            print "grid-compact-check: " $2 " " a " M=" $4 " D=" $5 " seed " $6 \
                  ": moves differ where saturation cannot matter (max u " $9 ")"; bad = 1
        }
        lr[a] += log($16 / $7)
    }
}
END {
    if (bad) exit 1
    printf "grid-compact-check (%s): %d maps, M = %s, D = %s, seeds 1..%s\n", tag, nmaps,
        ENVIRON["TEAMS"], ENVIRON["DS"], ENVIRON["SEEDS"]
    printf "  %-5s %6s %8s %10s %12s %15s %16s\n", "alg", "runs", "differ", "max true u",
        "max l_i full", "max l_i compact", "compact/full"
    for (i = 1; i <= na; i++) { a = name[i]
        r = diff[a] ? sprintf("%.3f", exp(lr[a] / diff[a])) : "-"
        printf "  %-5s %6d %8d %10d %12d %15d %16s\n", a, runs[a], diff[a] + 0, maxu[a], lf[a], lc[a], r }
    print "grid-compact-check (" tag "): every run the same in both layouts where the saturation cannot matter"
}'
