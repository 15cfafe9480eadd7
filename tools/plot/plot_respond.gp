# SPDX-License-Identifier: BSD-3-Clause
# tools/plot/plot_respond.gp - figures of a run with responders:
#   respond_map.png       the responders' tracks while away from the patrol
#                         (on the way: dots, at the event: crosses) on the
#                         map, with the events
#   respond_timeline.png  per UAV and event, when its table first showed the
#                         event seen, claimed and resolved
# Called by tools/plot/plot_respond.sh with d (output directory), p (its plot/
# directory with the per-responder track files r<id>.csv), ids (responder
# ids, space separated), tmax (end of the run, s) and umax (the largest
# UAV id in respond.csv). Both axes have fixed ranges, so a run in which no
# UAV learnt of any event yet still draws an (empty) time line.
set datafile separator ';'
set terminal pngcairo size 1000,900 font ',11'
set key outside right top
set grid
set output d.'/respond_map.png'
set title 'Responders away from the patrol (cooperative): on the way (dots), at the event (crosses)'
set xlabel 'x (m)'
set ylabel 'y (m)'
set size ratio -1
r(i) = sprintf('%s/r%s.csv', p, i)
plot d.'/obstacles.csv' every ::1::1 using (($1+$3)/2):(($2+$4)/2):(($3-$1)/2):(($4-$2)/2) with boxxyerror fs empty lc 'black' title 'area', \
     d.'/obstacles.csv' every ::2 using (($1+$3)/2):(($2+$4)/2):(($3-$1)/2):(($4-$2)/2) with boxxyerror fs solid 0.6 lc 'gray40' title 'buildings', \
     d.'/path.csv' using 2:3 with lines lc 'gray60' lw 1 title 'coverage path', \
     for [i in ids] r(i) using ($5 == 1 ? $3 : 1/0):4 with points pt 7 ps 0.4 title sprintf('UAV %s on its way', i), \
     for [i in ids] r(i) using ($5 == 2 ? $3 : 1/0):4 with points pt 2 ps 1.5 lw 2 title sprintf('UAV %s at the event', i), \
     d.'/respond_events.csv' every ::1 using 2:3:(sprintf('event %d', $1)) with labels point pt 5 ps 1.5 lc 'red' offset 1.5, 1 title 'events'

set output d.'/respond_timeline.png'
set terminal pngcairo size 1200,600 font ',11'
set size noratio
set title 'Event time line (cooperative), one colour per event: each UAV learnt it (circle), the claim (triangle), the resolution (square)'
set xlabel 'time (s)'
set ylabel 'UAV'
set ytics 1
set xrange [0:tmax]
set yrange [0:umax + 1]
set offsets 0, 0, 0.5, 0.5
# column 2 intruder, 3 UAV, 5..7 times (< 0: never); events drawn side by side
plot d.'/respond.csv' every ::1 using ($5 >= 0 && strcol(1) eq 'coop' ? $5 : 1/0):($3 + 0.15 * ($2 - 1)):($2) with points pt 7 ps 1.2 lc variable title 'seen', \
     '' every ::1 using ($6 >= 0 && strcol(1) eq 'coop' ? $6 : 1/0):($3 + 0.15 * ($2 - 1)):($2) with points pt 9 ps 1.4 lc variable title 'claimed', \
     '' every ::1 using ($7 >= 0 && strcol(1) eq 'coop' ? $7 : 1/0):($3 + 0.15 * ($2 - 1)):($2) with points pt 5 ps 1.2 lc variable title 'resolved', \
     '' every ::1 using ($5 >= 0 && strcol(1) eq 'coop' ? $5 : 1/0):($3 + 0.15 * ($2 - 1)):(($7 >= 0 ? $7 : tmax) - $5):(0):($2) with vectors nohead lw 1 lc variable notitle
