#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tools/plot/plot_respond.sh OUTDIR - the responder figures of a vigil-sim run
# (tools/plot/plot_respond.gp) in each format of FIG (figlib.sh); nothing to
# do for a run without responders. Prints the files it wrote.
set -eu
CLI_NAME=plot_respond.sh
CLI_USAGE="usage: plot_respond.sh OUTDIR
       plot_respond.sh --help | --version
  OUTDIR  a vigil-sim output folder: the responder figures are drawn into it"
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
[ -f "$d/respond.csv" ] || exit 0
here=$(dirname "$0")
. "$here/figlib.sh"
fmts=$(fig_formats) || exit 2
fig_need_gnuplot plot_respond.sh
p=$d/plot
mkdir -p "$p"
ids=$(awk -F';' 'NR > 1 && $1 == "coop" && $4 == 1 { print $3 }' "$d/respond.csv" | sort -nu | tr '\n' ' ')
for i in $ids; do
  awk -F';' -v i="$i" 'NR > 1 && $2 == i' "$d/respond_track.csv" > "$p/r$i.csv"
done
"$here/events.sh" "$d" "$p/events.gp"
tmax=$(awk -F';' 'NR > 1 { t = $1 } END { print t + 0 }' "$d/timeseries.csv")
# the palette's size: the largest UAV id of the run, as plot_sim.sh
nu=$(awk -F';' 'NR > 1 && $2 > m { m = $2 } END { print m + 0 }' "$d/tracks.csv")
for fmt in $fmts; do
  gst=0
  gnuplot -e "here='$here'; fmt='$fmt'; fig_dpi=$FIG_DPI; d='$d'; p='$p'; ids='$ids'; tmax=$tmax; nu=$nu" "$here/plot_respond.gp" \
    > "$p/gnuplot_respond_$fmt.log" 2>&1 || gst=$?
  grep -v 'No data\|empty\|warning: Skipping' "$p/gnuplot_respond_$fmt.log" || true
  # as in plot_sim.sh: gnuplot's status, then each figure whole
  [ "$gst" -eq 0 ] || { echo "plot_respond.sh: gnuplot failed (status $gst) drawing the $fmt responder figures of $d" >&2; exit 1; }
  for f in respond_map respond_timeline; do
    fig_whole "$d/$f.$fmt" || { echo "plot_respond.sh: $d/$f.$fmt: missing or cut short" >&2; exit 1; }
  done
  echo "figures: $d/respond_map.$fmt $d/respond_timeline.$fmt"
done
