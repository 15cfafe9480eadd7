#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tools/plot/plot_sim.sh OUTDIR - draw the figures of a vigil-sim run
# (gnuplot), in each format of FIG (png,pdf,svg by default; figlib.sh), and
# swarm.gif and the responder figures. Prints the files it wrote, each
# checked whole. The tracks are split per UAV first (gnuplot joins lines
# only within one series) into OUTDIR/plot/, with the events of the run
# (events.sh) and the buildings for the heatmap.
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
. "$here/figlib.sh"
fmts=$(fig_formats) || exit 2
for f in tracks.csv timeseries.csv obstacles.csv path.csv heatmap.csv; do
  [ -f "$d/$f" ] || { echo "plot_sim.sh: $d/$f: missing (a vigil-sim output directory?)" >&2; exit 1; }
done
fig_need_gnuplot plot_sim.sh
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
awk -F';' 'NR > 2 { print $1, $2, $3, $4 }' "$d/obstacles.csv" > "$p/buildings.dat"
"$here/events.sh" "$d" "$p/events.gp"
grid=0
grep -q '^grid_lmax' "$d/results.txt" 2>/dev/null && grid=1
val() { v=$(sed -n "s/^$1 = //p" "$d/results.txt" 2>/dev/null); echo "${v:-$2}"; }
warmup=$(val warmup 0)
eps=$(val converge_eps 0.05)
# polygon areas (poly): polygons.csv holds the area and obstacle polygons
npoly=-1
[ -f "$d/polygons.csv" ] && npoly=$(($(grep -c '^# polygon' "$d/polygons.csv") - 1))
if [ $grid -eq 1 ]; then figs="area_idleness info_flags map heatmap"
else figs="positions area_idleness segment_error info_flags map heatmap"; fi
for fmt in $fmts; do
  gst=0
  gnuplot -e "here='$here'; fmt='$fmt'; fig_dpi=$FIG_DPI; d='$d'; p='$p'; nu=$nu; grid=$grid; warmup=$warmup; eps=$eps; npoly=$npoly" \
    "$here/plot_sim.gp" > "$p/gnuplot_$fmt.log" 2>&1 || gst=$?
  grep -v 'No data\|empty\|warning: Skipping' "$p/gnuplot_$fmt.log" || true
  # gnuplot's status covers a figure it cannot open, not a write that
  # failed: each figure is checked whole (figlib.sh)
  [ "$gst" -eq 0 ] || { echo "plot_sim.sh: gnuplot failed (status $gst) drawing the $fmt figures of $d" >&2; exit 1; }
  list=
  for f in $figs; do
    fig_whole "$d/$f.$fmt" || { echo "plot_sim.sh: $d/$f.$fmt: missing or cut short (disk full?)" >&2; exit 1; }
    list="$list $d/$f.$fmt"
  done
  echo "figures:$list"
done
# swarm.gif: the run animated (tools/plot/plot_swarm.sh; off when the run's
# swarm.txt says gif = 0: [output] gif = 0 or vigil-sim --no-gif)
if [ -f "$d/swarm.txt" ]; then
  "$here/plot_swarm.sh" "$d"
fi
# responders: their tracks and the event time line
"$here/plot_respond.sh" "$d"
