#!/bin/sh
# tools/plot_sim.sh OUTDIR - draw the figures of a vigil-sim run (gnuplot).
# The tracks are split per UAV first (gnuplot joins lines only within one
# series) into OUTDIR/plot/.
set -eu
d=${1:?usage: plot_sim.sh OUTDIR}
here=$(dirname "$0")
p=$d/plot
rm -rf "$p" && mkdir -p "$p"
awk -F';' -v p="$p" 'NR > 1 { print > (p "/u" $2 ".csv") }' "$d/tracks.csv"
[ -f "$d/tracks_noncoop.csv" ] &&
  awk -F';' -v p="$p" 'NR > 1 { print > (p "/n" $2 ".csv") }' "$d/tracks_noncoop.csv"
nu=$(awk -F';' 'NR > 1 && $2 > m { m = $2 } END { print m + 0 }' "$d/tracks.csv")
for i in $(seq 1 "$nu"); do
  [ -f "$p/u$i.csv" ] || : > "$p/u$i.csv"
  [ -f "$p/n$i.csv" ] || : > "$p/n$i.csv"
done
grid=0
grep -q '^grid_lmax' "$d/results.txt" 2>/dev/null && grid=1
gnuplot -e "d='$d'; p='$p'; nu=$nu; grid=$grid" "$here/plot_sim.gp" 2>&1 | grep -v 'No data\|empty\|warning: Skipping' || true
if [ $grid -eq 1 ]; then
  echo "figures: $d/area_idleness.png info_flags.png map.png heatmap.png"
else
  echo "figures: $d/positions.png area_idleness.png segment_error.png info_flags.png map.png heatmap.png"
fi
