#!/bin/sh
# tools/plot_respond.sh OUTDIR - the responder figures of a vigil-sim run
# (tools/plot_respond.gp); nothing to do for a run without responders.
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
gnuplot -e "d='$d'; p='$p'; ids='$ids'; tmax=$tmax" "$here/plot_respond.gp" 2>&1 | grep -v 'No data\|empty\|warning: Skipping' || true
echo "figures: $d/respond_map.png respond_timeline.png"
