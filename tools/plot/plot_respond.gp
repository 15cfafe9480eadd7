# SPDX-License-Identifier: BSD-3-Clause
# tools/plot/plot_respond.gp - figures of a run with responders, in one format:
#   respond_map       the responders' tracks while away from the patrol
#                     (on the way: dots, at the event: crosses) on the map,
#                     with the events
#   respond_timeline  per UAV and event, when its table first showed the
#                     event seen, claimed and resolved
# Called by tools/plot/plot_respond.sh with here, fmt, d (output directory),
# p (its plot/ directory: per-responder tracks r<id>.csv, events.gp), ids
# (responder ids, space separated), tmax (end of the run, s) and nu (the
# largest UAV id of tracks.csv). Both axes have fixed ranges, so a run in
# which no UAV learnt of any event yet still draws an (empty) time line.
load here.'/terminal.gp'
load here.'/palette.gp'
load p.'/events.gp'
load here.'/events.gp'
set datafile separator ';'
set grid lc rgb '#dddddd'
set key outside below center horizontal
eval figure(d.'/respond_map', 3.9)
set xlabel 'x (m)'
set ylabel 'y (m)'
set size ratio -1
r(i) = sprintf('%s/r%s.csv', p, i)
plot d.'/obstacles.csv' every ::1::1 using (($1+$3)/2):(($2+$4)/2):(($3-$1)/2):(($4-$2)/2) with boxxyerror fs empty lc 'black' title 'area', \
     d.'/obstacles.csv' every ::2 using (($1+$3)/2):(($2+$4)/2):(($3-$1)/2):(($4-$2)/2) with boxxyerror fs solid 1 noborder lc rgb c_building title 'buildings', \
     d.'/path.csv' using 2:3 with lines lc rgb '#bbbbbb' lw 0.5 title 'coverage path', \
     for [i in ids] r(i) using ($5 == 1 ? $3 : 1/0):4 with points pt 7 ps 0.2 lc int(i) title sprintf('UAV %s', i), \
     for [i in ids] r(i) using ($5 == 2 ? $3 : 1/0):4 with points pt 2 ps 0.8 lw 1.5 lc int(i) notitle, \
     d.'/respond_events.csv' every ::1 using 2:3:(sprintf('%d', $1)) with labels point pt 5 ps 0.8 lc rgb 'black' offset 0.8, 0.8 font ',7' title 'event'

eval figure(d.'/respond_timeline', 2.9)
set size noratio
set xlabel 'time (s)'
set ylabel 'UAV'
set ytics 1
set xrange [0:tmax]
set yrange [0:nu + 1]
set offsets 0, 0, 0.5, 0.5
# column 2 intruder, 3 UAV, 5..7 times (empty: never, read as -1 through
# valid()); events side by side
# within a UAV's row, the UAV's colour (palette.gp) on all of them
off(k) = 0.15 * (k - 1)
t(c) = strcol(c) eq '' ? -1 : column(c)
eval events_on
plot d.'/respond.csv' every ::1 using (t(5) >= 0 && strcol(1) eq 'coop' ? t(5) : 1/0):($3 + off($2)):((t(7) >= 0 ? t(7) : tmax) - t(5)):(0):3 with vectors nohead lw 1 lc variable notitle, \
     '' every ::1 using (t(5) >= 0 && strcol(1) eq 'coop' ? t(5) : 1/0):($3 + off($2)):3 with points pt 7 ps 0.6 lc variable notitle, \
     '' every ::1 using (t(6) >= 0 && strcol(1) eq 'coop' ? t(6) : 1/0):($3 + off($2)):3 with points pt 9 ps 0.7 lc variable notitle, \
     '' every ::1 using (t(7) >= 0 && strcol(1) eq 'coop' ? t(7) : 1/0):($3 + off($2)):3 with points pt 5 ps 0.6 lc variable notitle, \
     1/0 with points pt 7 ps 0.6 lc rgb 'black' title 'seen', \
     1/0 with points pt 9 ps 0.7 lc rgb 'black' title 'claimed', \
     1/0 with points pt 5 ps 0.6 lc rgb 'black' title 'resolved'
eval events_off
unset output
