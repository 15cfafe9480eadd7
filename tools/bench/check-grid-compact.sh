#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tools/bench/check-grid-compact.sh FULL COMPACT OUTDIR TAG MAP... - run
# grid_trace built in the full and in the compact grid layout on the same
# maps (make grid-compact-check; TEAMS, DS and SEEDS pass through), run for
# run. A run must make the same moves in both unless the chooser reads u
# beyond the compact layout's saturation: only Node Count does, and only
# once a cell had 255 visits (grid.md, "Storage"); while no cell had 255
# visits both layouts must also send byte-identical payloads. Prints per
# chooser the runs, how many differ, how many sent the same bytes, the
# largest true visit count seen, the largest max l_i in each layout and,
# over the runs that differ, the geometric mean of max l_i compact / full.
set -eu
full=$1 compact=$2 out=$3 tag=$4
shift 4
mkdir -p "$out"
"$full" "$@" >"$out/trace-$tag-full.txt" || { echo "grid-compact-check: full-layout runs failed"; exit 1; }
"$compact" "$@" >"$out/trace-$tag-compact.txt" || { echo "grid-compact-check: compact-layout runs failed"; exit 1; }
paste -d ' ' "$out/trace-$tag-full.txt" "$out/trace-$tag-compact.txt" | awk -v umax=255 -v tag="$tag" '
$2 != $12 || $3 != $13 || $4 != $14 || $5 != $15 || $6 != $16 || NF != 20 {
    print "grid-compact-check: the two runs are not the same rows: " $0; bad = 1; exit 1 }
{
    a = $3; runs[a]++; if (!(a in order)) { order[a] = ++na; name[na] = a }
    if (!($2 in maps)) { maps[$2] = 1; nmaps++ }
    if ($9 > maxu[a]) maxu[a] = $9
    if ($7 > lf[a]) lf[a] = $7
    if ($17 > lc[a]) lc[a] = $17
    if ($10 == $20) same[a]++
    else if ($9 < umax && $19 < umax) {
        print "grid-compact-check: " $2 " " a " M=" $4 " D=" $5 " seed " $6 \
              ": payloads differ though no count reached " umax; bad = 1
    }
    if ($8 != $18) {
        diff[a]++
        if (a != "NC" || $9 < umax) {
            print "grid-compact-check: " $2 " " a " M=" $4 " D=" $5 " seed " $6 \
                  ": moves differ where saturation cannot matter (max u " $9 ")"; bad = 1
        }
        lr[a] += log($17 / $7)
    }
}
END {
    if (bad) exit 1
    printf "grid-compact-check (%s): %d maps, M = %s, D = %s, seeds 1..%s\n", tag, nmaps,
        ENVIRON["TEAMS"], ENVIRON["DS"], ENVIRON["SEEDS"]
    printf "  %-5s %6s %8s %10s %10s %12s %15s %13s\n", "alg", "runs", "differ", "same bytes",
        "max true u", "max l_i full", "max l_i compact", "compact/full"
    for (i = 1; i <= na; i++) { a = name[i]
        r = diff[a] ? sprintf("%.3f", exp(lr[a] / diff[a])) : "-"
        printf "  %-5s %6d %8d %10d %10d %12d %15d %13s\n", a, runs[a], diff[a] + 0, same[a] + 0,
            maxu[a], lf[a], lc[a], r }
    print "grid-compact-check (" tag "): every run the same in both layouts where the saturation cannot matter"
}'
