#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tools/plot/plot_sim.sh OUTDIR - draw the figures of a vigil-sim run (gnuplot).
# The tracks are split per UAV first (gnuplot joins lines only within one
# series) into OUTDIR/plot/.
set -eu
CLI_NAME=plot_sim.sh
CLI_USAGE="usage: plot_sim.sh OUTDIR
       plot_sim.sh --help | --version
  OUTDIR  a vigil-sim output folder (out/<world name>): its figures are drawn into it"
. "$(dirname "$0")/../../tools/scripts/cli.sh"
d=
for a in "$@"; do
  case $a in
    --help|-h|--version) cli_common "$a" ;;
    -*) cli_bad "unknown option '$a'" ;;
    *) [ -z "$d" ] || cli_bad "'$a': one output folder only (already given: $d)"; d=$a ;;
  esac
done
[ -n "$d" ] || cli_bad "no output folder given"
[ -d "$d" ] || cli_bad "'$d': no such folder"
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
val() { v=$(sed -n "s/^$1 = //p" "$d/results.txt" 2>/dev/null); echo "${v:-$2}"; }
warmup=$(val warmup 0)
eps=$(val converge_eps 0.05)
# disturbances after the start (conv_<k>_kind: 1 join, 2 failure, 3 leave,
# 4 speed change) as dotted vertical lines on segment_error.png
n=$(val n_conv 0)
k=1
: > "$p/events.gp"
while [ "$k" -lt "$n" ]; do
  t=$(val "conv_${k}_t" 0)
  case $(val "conv_${k}_kind" 0) in
    1) what=join ;; 2) what=failure ;; 3) what=leave ;; 4) what=speed ;; *) what=event ;;
  esac
  echo "set arrow from $t, graph 0 to $t, graph 1 nohead dt 3 lw 1.5 lc 'gray30'" >> "$p/events.gp"
  echo "set label '$what' at $t, graph 0.05 rotate by 90 offset -0.8, 0 font ',9' tc 'gray30'" >> "$p/events.gp"
  k=$((k + 1))
done
# polygon areas (poly): polygons.csv holds the area and obstacle polygons
npoly=-1
[ -f "$d/polygons.csv" ] && npoly=$(($(grep -c '^# polygon' "$d/polygons.csv") - 1))
gst=0
gnuplot -e "d='$d'; p='$p'; nu=$nu; grid=$grid; warmup=$warmup; eps=$eps; npoly=$npoly" "$here/plot_sim.gp" \
  > "$p/gnuplot.log" 2>&1 || gst=$?
grep -v 'No data\|empty\|warning: Skipping' "$p/gnuplot.log" || true
if [ $grid -eq 1 ]; then figs="area_idleness info_flags map heatmap"
else figs="positions area_idleness segment_error info_flags map heatmap"; fi
# gnuplot's status covers a figure it cannot open, not a write that failed
# (a full disk leaves a short PNG and status 0): each figure must end with
# the PNG IEND chunk (49 45 4e 44 ae 42 60 82)
[ "$gst" -eq 0 ] || { echo "plot_sim.sh: gnuplot failed (status $gst) drawing the figures of $d" >&2; exit 1; }
for f in $figs; do
  [ -f "$d/$f.png" ] &&
    [ "$(tail -c 8 "$d/$f.png" | od -An -tx1 | tr -d ' \n')" = 49454e44ae426082 ] ||
    { echo "plot_sim.sh: $d/$f.png: missing or cut short (disk full?)" >&2; exit 1; }
done
# swarm.gif: the run animated (tools/plot/plot_swarm.sh; off when the run's
# swarm.txt says gif = 0: [output] gif = 0 or vigil-sim --no-gif)
if [ -f "$d/swarm.txt" ]; then
  "$here/plot_swarm.sh" "$d"
fi
echo "figures: $d/$(echo "$figs" | sed 's/ /.png /g').png"
# responders: their tracks and the event time line
"$here/plot_respond.sh" "$d"
