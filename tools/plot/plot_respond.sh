#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tools/plot/plot_respond.sh OUTDIR - the responder figures of a vigil-sim run
# (tools/plot/plot_respond.gp); nothing to do for a run without responders.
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
