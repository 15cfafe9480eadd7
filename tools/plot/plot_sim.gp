# SPDX-License-Identifier: BSD-3-Clause
# tools/plot/plot_sim.gp - figures of a vigil-sim run. Call with
#   gnuplot -e "d='out/urban6'" tools/plot/plot_sim.gp
# (tools/plot/plot_sim.sh does, after splitting the tracks per UAV). Inputs: the CSV files of host_sim/output.h.
set datafile separator ';'
set terminal pngcairo size 1200,700 font ',11'
set key outside right top
set grid

# p is the directory of per-UAV files made by plot_sim.sh (u<id>.csv,
# n<id>.csv for the baseline); nu the largest UAV id
u(i) = sprintf('%s/u%d.csv', p, i)
n(i) = sprintf('%s/n%d.csv', p, i)

if (!grid) {
# Fig. 11 of Acevedo et al.: positions along the path over time, with segments
set output d.'/positions.png'
set title 'Positions along the path s_i(t) (lines) and segments [a_i, b_i] (dots), cooperative'
set xlabel 'time (s)'
set ylabel 's (m)'
plot for [i=1:nu] u(i) using 1:($3==1 ? $7 : 1/0) with lines lw 1.5 lc i title sprintf('UAV %d', i), \
     for [i=1:nu] u(i) using 1:($3==1 && int($1)%10==0 ? $8 : 1/0) with points pt 7 ps 0.25 lc i notitle, \
     for [i=1:nu] u(i) using 1:($3==1 && int($1)%10==0 ? $9 : 1/0) with points pt 7 ps 0.25 lc i notitle

}

# Figs. 13 and 14: max and mean area idleness, cooperative vs non-cooperative
set output d.'/area_idleness.png'
set title 'Area idleness h(r,t) over the free cells'
set ylabel 'idleness (s)'
# the warm-up the summary leaves out of its averages (results.txt: warmup)
if (warmup > 0) {
  set object 1 rect from 0, graph 0 to warmup, graph 1 fc rgb 'gray88' fs solid 0.5 noborder behind
  set label 1 sprintf('warm-up (%.0f s): left out of the summary', warmup) at graph 0.01, graph 0.97 left font ',9'
}
plot d.'/timeseries.csv' using 1:2 with lines lw 2 title 'max, cooperative', \
     '' using 1:3 with lines lw 2 title 'mean, cooperative', \
     '' using 1:4 with lines lw 1.5 dt 2 title 'max, non-cooperative', \
     '' using 1:5 with lines lw 1.5 dt 2 title 'mean, non-cooperative'

if (!grid) {
unset object 1
unset label 1
set output d.'/segment_error.png'
set title 'Segment error max_i |L_i - L v_i / sum v| / L and partition error (exact 0 not drawn: log scale)'
set ylabel 'fraction of L'
set logscale y
# disturbances (join, failure, leave, speed change) as dotted verticals:
# made by plot_sim.sh from results.txt
load p.'/events.gp'
plot d.'/timeseries.csv' using 1:($7 > 0 ? $7 : 1/0) with lines title 'segment error', \
     '' using 1:($8 > 0 ? $8 : 1/0) with lines title 'partition error', \
     '' using 1:($9 > 0 ? eps / $9 : 1/0) with steps dt 2 lw 1.5 lc 'black' title sprintf('convergence threshold %.3g / live UAVs', eps)
unset logscale y
unset arrow
unset label

}

# Figs. 12 and 15: info flags per UAV (intruder 1 known) over time
set output d.'/info_flags.png'
set title 'Intruder info in each UAV''s info vector (cooperative: solid, non-cooperative: dashed)'
set ylabel 'UAV (flag raised = knows)'
set yrange [0:nu+1]
# a UAV's line ends where it stops being live (failure, leave): column 3
plot for [i=1:nu] u(i) using 1:($3 == 1 ? i + 0.6*(int($11) != 0) : 1/0) with steps lw 2 lc i title sprintf('UAV %d', i), \
     for [i=1:nu] n(i) using 1:($3 == 1 ? i + 0.3*(int($11) != 0) : 1/0) with steps lw 1 dt 2 lc i notitle
unset yrange

# Area map: obstacles, coverage path, tracks
set terminal pngcairo size 900,900 font ',11'
set output d.'/map.png'
set title (grid ? 'Grid, blocked cells and UAV tracks' : 'Area, buildings, coverage path and UAV tracks (cooperative)')
set xlabel 'x (m)'
set ylabel 'y (m)'
set size ratio -1
if (!exists('npoly')) npoly = -1
if (npoly < 0) {
plot d.'/obstacles.csv' every ::1::1 using (($1+$3)/2):(($2+$4)/2):(($3-$1)/2):(($4-$2)/2) with boxxyerror fs empty lc 'black' title 'area', \
     d.'/obstacles.csv' every ::2 using (($1+$3)/2):(($2+$4)/2):(($3-$1)/2):(($4-$2)/2) with boxxyerror fs solid 0.6 lc 'gray40' title 'buildings', \
     d.'/path.csv' using 2:3 with linespoints pt 7 ps (grid ? 0.6 : 0) lc 'black' lw 1 title (grid ? 'grid cells' : 'coverage path'), \
     for [i=1:nu] u(i) using ($3==1 ? $4 : 1/0):5 with points pt 7 ps 0.15 lc i title sprintf('UAV %d', i)
} else {
# polygon areas (poly): polygons.csv (area first, then the obstacle
# polygons) and the rect obstacles of obstacles.csv
plot d.'/polygons.csv' index 0 using 1:2 with lines lw 2 lc 'black' title 'area', \
     for [k=1:npoly] d.'/polygons.csv' index k using 1:2 with filledcurves closed fs solid 0.6 fc 'gray40' title (k == 1 ? 'buildings' : ''), \
     d.'/obstacles.csv' every ::2 using (($1+$3)/2):(($2+$4)/2):(($3-$1)/2):(($4-$2)/2) with boxxyerror fs solid 0.6 lc 'gray40' notitle, \
     d.'/path.csv' using 2:3 with linespoints pt 7 ps (grid ? 0.6 : 0) lc 'black' lw 1 title (grid ? 'grid cells' : 'coverage path'), \
     for [i=1:nu] u(i) using ($3==1 ? $4 : 1/0):5 with points pt 7 ps 0.15 lc i title sprintf('UAV %d', i)
}

# Visit heatmap (footprint visits per cell; blocked cells white)
set output d.'/heatmap.png'
set title (grid ? 'Arrivals per grid cell (all UAVs)' : 'Footprint visits per cell (cooperative)')
set datafile separator whitespace
set view map
set palette rgb 33,13,10
set cbrange [0:*]
plot d.'/heatmap.csv' using 1:2:($3 < 0 ? 1/0 : $3) with image notitle
