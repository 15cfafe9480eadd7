#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tools/plot/plot_respond.sh OUTDIR - the responder figures of a vigil-sim run
# (tools/plot/plot_respond.gp); nothing to do for a run without responders.
set -eu
d=${1:?usage: plot_respond.sh OUTDIR}
[ -f "$d/respond.csv" ] || exit 0
here=$(dirname "$0")
p=$d/plot
mkdir -p "$p"
ids=$(awk -F';' 'NR > 1 && $1 == "coop" && $4 == 1 { print $3 }' "$d/respond.csv" | sort -nu | tr '\n' ' ')
for i in $ids; do
  awk -F';' -v i="$i" 'NR > 1 && $2 == i' "$d/respond_track.csv" > "$p/r$i.csv"
done
tmax=$(awk -F';' 'NR > 1 { t = $1 } END { print t + 0 }' "$d/timeseries.csv")
umax=$(awk -F';' 'NR > 1 && $3 > m { m = $3 } END { print m + 0 }' "$d/respond.csv")
gst=0
gnuplot -e "d='$d'; p='$p'; ids='$ids'; tmax=$tmax; umax=$umax" "$here/plot_respond.gp" \
  > "$p/gnuplot_respond.log" 2>&1 || gst=$?
grep -v 'No data\|empty\|warning: Skipping' "$p/gnuplot_respond.log" || true
# as in plot_sim.sh: gnuplot's status, then each figure whole (PNG IEND)
[ "$gst" -eq 0 ] || { echo "plot_respond.sh: gnuplot failed (status $gst) drawing the responder figures of $d" >&2; exit 1; }
for f in respond_map respond_timeline; do
  [ -f "$d/$f.png" ] &&
    [ "$(tail -c 8 "$d/$f.png" | od -An -tx1 | tr -d ' \n')" = 49454e44ae426082 ] ||
    { echo "plot_respond.sh: $d/$f.png: missing or cut short" >&2; exit 1; }
done
echo "figures: $d/respond_map.png respond_timeline.png"
