#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tools/plot/draw_gp.sh DIR NAME - run DIR/NAME.gp (a figure script written by
# plot_plan or bench_poly, which loads terminal.gp) in DIR once per format of
# FIG (figlib.sh), check each DIR/NAME.<format> whole and print them.
set -eu
dir=${1:?usage: draw_gp.sh DIR NAME}
name=${2:?usage: draw_gp.sh DIR NAME}
here=$(cd "$(dirname "$0")" && pwd)
. "$here/figlib.sh"
fmts=$(fig_formats) || exit 2
fig_need_gnuplot draw_gp.sh
[ -f "$dir/$name.gp" ] || { echo "draw_gp.sh: $dir/$name.gp: missing" >&2; exit 1; }
list=
for fmt in $fmts; do
  (cd "$dir" && gnuplot -e "fmt='$fmt'; here='$here'; fig_dpi=$FIG_DPI" "$name.gp") ||
    { echo "draw_gp.sh: gnuplot failed drawing $dir/$name.$fmt" >&2; exit 1; }
  fig_whole "$dir/$name.$fmt" || { echo "draw_gp.sh: $dir/$name.$fmt: missing or cut short" >&2; exit 1; }
  list="$list $dir/$name.$fmt"
done
echo "figures:$list"
