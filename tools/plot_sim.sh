#!/bin/sh
# tools/plot_sim.sh OUTDIR - draw the figures of a vigil-sim run (gnuplot).
set -eu
d=${1:?usage: plot_sim.sh OUTDIR}
here=$(dirname "$0")
gnuplot -e "d='$d'" "$here/plot_sim.gp"
echo "figures: $d/positions.png area_idleness.png segment_error.png info_flags.png map.png heatmap.png"
