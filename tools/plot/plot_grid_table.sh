#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tools/plot/plot_grid_table.sh OUTDIR [D] - the figure of the grid cover-time
# table (make grid-table, docs/grid-benchmark.md): mean max l_i / LB against
# M, one panel per map, one line per chooser, for D (default 1), from
# OUTDIR/grid-table-summary.csv, drawn by tools/plot/plot_grid_table.gp into
# OUTDIR/grid-table-d<D>.<fmt> for each format of FIG (figlib.sh). Prints the
# files it wrote.
set -eu
CLI_NAME=plot_grid_table.sh
CLI_USAGE="usage: plot_grid_table.sh OUTDIR [D]
       plot_grid_table.sh --help | --version
  OUTDIR  the folder make grid-table wrote (grid-table-summary.csv)
  D       visits per cell to draw (default 1)"
. "$(dirname "$0")/../../tools/scripts/cli.sh"
d= dv=
for a in "$@"; do
  case $a in
    --help|-h|--version) cli_common "$a" ;;
    -*) cli_bad "unknown option '$a'" ;;
    *) if [ -z "$d" ]; then d=$a; elif [ -z "$dv" ]; then cli_uint D "$a"; dv=$a;
       else cli_bad "'$a': one folder and one D only"; fi ;;
  esac
done
[ -n "$d" ] || cli_bad "no output folder given"
dv=${dv:-1}
s=$d/grid-table-summary.csv
[ -f "$s" ] || { echo "plot_grid_table.sh: no $s: run make grid-table first" >&2; exit 1; }
here=$(dirname "$0")
. "$here/figlib.sh"
fmts=$(fig_formats) || exit 2
fig_need_gnuplot plot_grid_table.sh
p=$d/plot
mkdir -p "$p"
# one file per map, one block per chooser (M, mean ratio), in the summary's order
maps=$(awk -F, -v D="$dv" 'NR > 1 && $5 == D && !seen[$1]++ { print $1 }' "$s")
[ -n "$maps" ] || { echo "plot_grid_table.sh: $s has no row with D = $dv" >&2; exit 1; }
algs=$(awk -F, -v D="$dv" 'NR > 1 && $5 == D && !seen[$6]++ { print $6 }' "$s" | tr '\n' ' ')
for m in $maps; do
  awk -F, -v D="$dv" -v map="$m" -v algs="$algs" '
    NR > 1 && $1 == map && $5 == D && $7 > 0 { row[$6] = row[$6] $4 " " $13 "\n" }
    END { n = split(algs, a, " "); for (i = 1; i <= n; i++) printf "%s\n\n", row[a[i]] }' \
    "$s" > "$p/gt_$m.dat"
done
maps=$(echo "$maps" | tr '\n' ' ')
nu=$(echo "$algs" | wc -w)
for fmt in $fmts; do
  gst=0
  gnuplot -e "here='$here'; fmt='$fmt'; fig_dpi=$FIG_DPI; d='$d'; p='$p'; maps='$maps'; algs='$algs'; nu=$nu; dv=$dv" \
    "$here/plot_grid_table.gp" > "$p/gnuplot_grid_table_$fmt.log" 2>&1 || gst=$?
  grep -v 'No data\|empty\|warning: Skipping' "$p/gnuplot_grid_table_$fmt.log" || true
  [ "$gst" -eq 0 ] || { echo "plot_grid_table.sh: gnuplot failed (status $gst) drawing $d/grid-table-d$dv.$fmt" >&2; exit 1; }
  fig_whole "$d/grid-table-d$dv.$fmt" || { echo "plot_grid_table.sh: $d/grid-table-d$dv.$fmt: missing or cut short" >&2; exit 1; }
  echo "figure: $d/grid-table-d$dv.$fmt"
done
