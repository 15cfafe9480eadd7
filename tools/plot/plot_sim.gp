# SPDX-License-Identifier: BSD-3-Clause
# tools/plot/plot_sim.gp - figures of a vigil-sim run in one format. Called by
# tools/plot/plot_sim.sh once per format of FIG, after it split the tracks
# per UAV, with d (the run's directory), p (its plot/ directory: u<id>.csv,
# n<id>.csv for the baseline, events.gp), fmt, nu (the largest UAV id),
# grid, warmup, eps and npoly. Inputs: the CSV files of host_sim/output.h.
here = exists('here') ? here : 'tools/plot'
load here.'/terminal.gp'
load here.'/palette.gp'
load p.'/events.gp'
load here.'/events.gp'
set datafile separator ';'
set grid lc rgb '#dddddd'
set key outside below center horizontal
u(i) = sprintf('%s/u%d.csv', p, i)
n(i) = sprintf('%s/n%d.csv', p, i)
set xlabel 'time (s)'

if (!grid) {
# Fig. 11 of Acevedo et al.: positions along the path over time, with segments
eval figure(d.'/positions', 2.9)
set ylabel 'position on the path s (m)'
eval events_on
plot for [i=1:nu] u(i) using 1:($3==1 ? $7 : 1/0) with lines lw 1 lc i title sprintf('UAV %d', i), \
     for [i=1:nu] u(i) using 1:($3==1 && int($1)%10==0 ? $8 : 1/0) with points pt 7 ps 0.1 lc i notitle, \
     for [i=1:nu] u(i) using 1:($3==1 && int($1)%10==0 ? $9 : 1/0) with points pt 7 ps 0.1 lc i notitle
eval events_off
}

# Figs. 13 and 14: max and mean area idleness, cooperative vs non-cooperative
eval figure(d.'/area_idleness', 2.9)
set ylabel 'area idleness (s)'
# the warm-up the summary leaves out of its averages (results.txt: warmup)
if (warmup > 0) {
  set object 1 rect from 0, graph 0 to warmup, graph 1 fc rgb '#eeeeee' fs solid 1 noborder behind
  set label 1 'warm-up' at warmup / 2, graph 0.03 center font ',6' tc rgb c_event
}
eval events_on
plot d.'/timeseries.csv' using 1:2 with lines lw 1.5 lc rgb 'black' title 'max, coop.', \
     '' using 1:3 with lines lw 1.5 lc rgb '#888888' title 'mean, coop.', \
     '' using 1:4 with lines lw 1 dt 2 lc rgb 'black' title 'max, non-coop.', \
     '' using 1:5 with lines lw 1 dt 2 lc rgb '#888888' title 'mean, non-coop.'
eval events_off
unset object 1
unset label 1

if (!grid) {
eval figure(d.'/segment_error', 2.9)
set ylabel 'error (fraction of L)'
set logscale y
set format y '10^{%L}'
eval events_on
plot d.'/timeseries.csv' using 1:($7 > 0 ? $7 : 1/0) with lines lw 1 lc rgb 'black' title 'segment error', \
     '' using 1:($8 > 0 ? $8 : 1/0) with lines lw 1 lc rgb '#888888' title 'partition error', \
     '' using 1:($9 > 0 ? eps / $9 : 1/0) with steps dt 2 lw 1 lc rgb 'black' title sprintf('threshold %.3g / live UAVs', eps)
eval events_off
unset logscale y
set format y '% h'
}

# Figs. 12 and 15: info flags per UAV (intruder known) over time
eval figure(d.'/info_flags', 2.9)
set ylabel 'UAV (raised: knows an intruder)'
set yrange [0:nu+1]
set ytics 1
# a UAV's line ends where it stops being live (failure, leave): column 3
eval events_on
plot for [i=1:nu] u(i) using 1:($3 == 1 ? i + 0.6*(int($11) != 0) : 1/0) with steps lw 1.5 lc i title sprintf('UAV %d', i), \
     for [i=1:nu] n(i) using 1:($3 == 1 ? i + 0.3*(int($11) != 0) : 1/0) with steps lw 1 dt 2 lc i notitle, \
     1/0 with lines lw 1 dt 2 lc rgb 'black' title 'non-coop.'
eval events_off
unset yrange
set ytics autofreq

# Area map: obstacles, coverage path, tracks
eval figure(d.'/map', 3.9)
set xlabel 'x (m)'
set ylabel 'y (m)'
set size ratio -1
if (npoly < 0) {
plot \
     d.'/obstacles.csv' every ::1::1 using (($1+$3)/2):(($2+$4)/2):(($3-$1)/2):(($4-$2)/2) with boxxyerror fs empty lc 'black' title 'area', \
     d.'/obstacles.csv' every ::2 using (($1+$3)/2):(($2+$4)/2):(($3-$1)/2):(($4-$2)/2) with boxxyerror fs solid 1 noborder lc rgb c_building title (grid ? 'blocked' : 'buildings'), \
     d.'/path.csv' using 2:3 with linespoints pt 7 ps (grid ? 0.3 : 0) lc rgb '#999999' lw 0.5 title (grid ? 'grid cells' : 'coverage path'), \
     for [i=1:nu] u(i) every 3 using ($3==1 ? $4 : 1/0):5 with points pt 7 ps 0.1 lc i notitle, \
     for [i=1:nu] 1/0 with lines lw 2 lc i title sprintf('UAV %d', i)
} else {
# polygon areas (poly): polygons.csv (area first, then the obstacle
# polygons) and the rect obstacles of obstacles.csv
plot \
     d.'/polygons.csv' index 0 using 1:2 with lines lw 1 lc 'black' title 'area', \
     for [k=1:npoly] d.'/polygons.csv' index k using 1:2 with filledcurves closed fs solid 1 fc rgb c_building title (k == 1 ? 'buildings' : ''), \
     d.'/obstacles.csv' every ::2 using (($1+$3)/2):(($2+$4)/2):(($3-$1)/2):(($4-$2)/2) with boxxyerror fs solid 1 noborder lc rgb c_building notitle, \
     d.'/path.csv' using 2:3 with linespoints pt 7 ps (grid ? 0.3 : 0) lc rgb '#999999' lw 0.5 title (grid ? 'grid cells' : 'coverage path'), \
     for [i=1:nu] u(i) every 3 using ($3==1 ? $4 : 1/0):5 with points pt 7 ps 0.1 lc i notitle, \
     for [i=1:nu] 1/0 with lines lw 2 lc i title sprintf('UAV %d', i)
}

# Visit heatmap: visits per cell (viridis, palette.gp), blocked cells
# white, the buildings drawn over it
eval figure(d.'/heatmap', 3.0)
set key off
set cbrange [0:*]
set cblabel (grid ? 'arrivals per cell (count)' : 'footprint visits per cell (count)') offset 1.5, 0
set colorbox vertical user origin graph 1.03, graph 0 size character 1.2, graph 1
set rmargin 12
set datafile separator whitespace
heat = d.'/heatmap.csv'
bldg = p.'/buildings.dat'
box = 'using (($1+$3)/2):(($2+$4)/2):(($3-$1)/2):(($4-$2)/2) with boxxyerror fs solid 1 border lc rgb "black" fc rgb c_building notitle'
if (npoly > 0) {
plot heat using 1:2:($3 < 0 ? 1/0 : $3) with image notitle, bldg @box, \
     for [k=1:npoly] d.'/polygons.csv' index k using 1:2 with filledcurves closed fs solid 1 border lc rgb 'black' fc rgb c_building notitle
} else {
plot heat using 1:2:($3 < 0 ? 1/0 : $3) with image notitle, bldg @box
}
unset output
