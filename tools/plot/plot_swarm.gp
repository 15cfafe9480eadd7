# SPDX-License-Identifier: BSD-3-Clause
# tools/plot/plot_swarm.gp - swarm.gif of a vigil-sim run, or one frame of it as
# a PNG. Called by tools/plot/plot_swarm.sh, which prepares the per-frame data
# in w (uav.dat, dead.dat, seg.dat, link.dat, visits.dat: one block per
# frame) and defines: d (run directory), name, frames, every (s between
# frames), c (footprint radius), rcomm, grid, gc (grid cell), nu, ni, vmax,
# D, one (0: the whole GIF; k: frame k only, to the file png, .png, .pdf
# or .svg), here (tools/plot/).
# GIF and PNG use libgd's terminals, so the PNG looks like the GIF's frame;
# a frame to .pdf or .svg uses the terminals of every figure.
# A frame to a .pdf or .svg file: the cairo and svg terminals at the one
# column width of every figure (terminal.gp), for a paper.
fext = (one > 0) ? png[strlen(png) - 2:strlen(png)] : 'gif'
if (fext eq 'pdf' || fext eq 'svg') {
  fmt = fext
  load here.'/terminal.gp'
  eval figure(png[1:strlen(png) - 4], 4.15)
} else { if (one > 0) {
  set terminal png size 640,760 font ',10'
  set output png
} else {
  set terminal gif animate delay 12 loop 0 size 640,760 font ',10'
  set output d.'/swarm.gif'
} }
load here.'/palette.gp'
# fonts: the GIF's at 640 px, smaller at one column's 3.5 in
vec = (fext eq 'pdf' || fext eq 'svg')
kf = vec ? ',5' : ',10'
tf = vec ? ',6' : ',9'
load w.'/intruders.gp'
load w.'/frames.gp'
set datafile separator whitespace
set size ratio -1
set xlabel 'x (m)'
set ylabel 'y (m)'
set key outside below center horizontal maxrows 3 box opaque font kf width -2
set xrange [ax0 - c:ax1 + c]
set yrange [ay0 - c:ay1 + c]
# UAV colours: palette.gp (lc variable: the UAV id picks its linetype)
if (grid) {
  set cbrange [0:(vmax > 0 ? vmax : 1)]
  set cblabel 'arrivals per cell'
  set cbtics 1
}
ob = w.'/obst.dat'
first = (one > 0 ? one : 1)
last = (one > 0 ? one : frames)
do for [k = first:last] {
  t = k * every
  # intruder lines under the plot: appeared, detected by, known by all
  msg = ''
  do for [i = 1:ni] {
    if (t >= iapp[i]) {
      s = sprintf('intruder %d (%.0f, %.0f) from %.0f s: ', iid[i], ix[i], iy[i], iapp[i])
      if (idet[i] >= 0 && t >= idet[i]) {
        s = s.sprintf('seen by UAV %d at %.0f s', iby[i], idet[i])
        if (iall[i] >= 0 && t >= iall[i]) { s = s.sprintf(', known by all at %.0f s', iall[i]) }
      } else { s = s.'not detected yet' }
      msg = msg.(strlen(msg) > 0 ? "\n" : '').s
    }
  }
  if (grid) {
    set title sprintf("%s   t = %.0f s   (frame %d of %d, one every %g s)\narrivals per cell so far: %d of %d free cells reached D = %d times\n%s", \
      name, t, k, frames, every, nd[k], nfree, D, msg) font tf
  } else {
    set title sprintf("%s   t = %.0f s   (frame %d of %d, one every %g s of simulated time)\n%s", \
      name, t, k, frames, every, msg) font tf
  }
  b = k - 1
  if (grid) {
    plot w.'/visits.dat' index b using 1:2:(gc / 2):(gc / 2):3 with boxxyerror fs solid 1.0 noborder fc palette notitle, \
         ob every ::1 using (($1+$3)/2):(($2+$4)/2):(($3-$1)/2):(($4-$2)/2) with boxxyerror fs solid 1.0 noborder lc rgb 'gray35' title 'blocked cell', \
         w.'/uav.dat' index b using 1:2:(c):3 with circles lw 1.5 lc variable fs empty title sprintf('footprint, r = c = %.2f m', c), \
         w.'/uav.dat' index b using 1:2:3 with points pt 7 ps 1.2 lc variable title 'UAV (colour = id)', \
         w.'/link.dat' index b using 1:2:3:4 with vectors nohead lw 4 lc rgb '#ff0000' title sprintf('link: within Rcomm = %g m', rcomm), \
         w.'/link.dat' index b using 1:2 with points pt 4 ps 2.4 lw 2 lc rgb '#ff0000' title 'UAV with a link', \
         w.'/link.dat' index b using ($1 + $3):($2 + $4) with points pt 4 ps 2.4 lw 2 lc rgb '#ff0000' notitle, \
         w.'/uav.dat' index b using 1:2:(sprintf('%d', $3)) with labels offset 1.2, 1.0 font kf notitle, \
         w.'/dead.dat' index b using 1:2 with points pt 2 ps 1.8 lw 2 lc rgb 'black' title 'UAV down (failed or left)'
  } else {
    plot ob every ::0::0 using (($1+$3)/2):(($2+$4)/2):(($3-$1)/2):(($4-$2)/2) with boxxyerror fs empty lc rgb 'black' notitle, \
         ob every ::1 using (($1+$3)/2):(($2+$4)/2):(($3-$1)/2):(($4-$2)/2) with boxxyerror fs solid 1.0 noborder lc rgb 'gray55' title 'building', \
         for [q = 1:haspoly] w.'/opoly.dat' using 1:2 with filledcurves closed fs solid 1.0 noborder fc rgb 'gray55' title 'building (polygon)', \
         for [q = 1:haspoly] w.'/apoly.dat' using 1:2 with lines lw 2 lc rgb 'black' title 'area (polygon)', \
         w.'/path.dat' using 1:2 with lines lw 1 lc rgb 'gray70' title 'coverage path', \
         w.'/seg.dat' index b using 1:2:3 with lines lw 4 lc variable title 'segment [a_i, b_i]', \
         w.'/uav.dat' index b using 1:2:(c):3 with circles lw 1.5 lc variable fs empty title sprintf('footprint, r = c = %.2f m', c), \
         w.'/uav.dat' index b using 1:2:3 with points pt 7 ps 1.2 lc variable title 'UAV (colour = id)', \
         w.'/uav.dat' index b using ($4 != 0 ? $1 : 1/0):2 with points pt 6 ps 1.7 lw 2 lc rgb 'black' title 'knows an intruder', \
         w.'/link.dat' index b using 1:2:3:4 with vectors nohead lw 4 lc rgb '#ff0000' title sprintf('link: within Rcomm = %g m', rcomm), \
         w.'/link.dat' index b using 1:2 with points pt 4 ps 2.4 lw 2 lc rgb '#ff0000' title 'UAV with a link', \
         w.'/link.dat' index b using ($1 + $3):($2 + $4) with points pt 4 ps 2.4 lw 2 lc rgb '#ff0000' notitle, \
         w.'/uav.dat' index b using 1:2:(sprintf('%d', $3)) with labels offset 1.2, 1.0 font kf notitle, \
         w.'/dead.dat' index b using 1:2 with points pt 2 ps 1.8 lw 2 lc rgb 'black' title 'UAV down (failed or left)', \
         w.'/intruders.dat' using (t >= $4 ? $2 : 1/0):3 with points pt 3 ps 3 lw 2 lc rgb '#b00000' title 'intruder'
  }
}
unset output
