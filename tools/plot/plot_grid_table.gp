# SPDX-License-Identifier: BSD-3-Clause
# tools/plot/plot_grid_table.gp - the grid cover-time table's figure in one
# format: per map a panel of mean max l_i / LB (log scale) against M (1 .. 16,
# log scale), one line per chooser in the palette's colours. Called by
# tools/plot/plot_grid_table.sh with here, fmt, d (output folder), p (its
# plot/ folder: gt_<map>.dat, one block per chooser), maps and algs (space
# separated), nu (the number of choosers) and dv (D).
load here.'/terminal.gp'
load here.'/palette.gp'
nmaps = words(maps)
cols = 3
rows = int((nmaps + 1 + cols - 1) / cols)
eval figure(d.sprintf('/grid-table-d%d', dv), 1.25 * rows + 0.3)
set multiplot layout rows, cols title sprintf('max l_i / LB against M, D = %d', dv) font ',8'
set logscale x 2
set logscale y
set xrange [0.8:20]
set xtics ('1' 1, '4' 4, '16' 16) font ',6' nomirror
set ytics font ',6' nomirror
set format y '%g'
set grid lc rgb '#dddddd'
set key off
set lmargin 4
set rmargin 1
set tmargin 1.2
set bmargin 1.5
do for [i = 1:nmaps] {
  m = word(maps, i)
  set title m font ',6' offset 0, -0.6
  plot for [a = 0:nu - 1] p.'/gt_'.m.'.dat' index a using 1:2 with linespoints lt (a + 1) pt 7 ps 0.25 lw 1 notitle
}
# the key in the next free panel
unset title
unset border
unset tics
unset grid
unset logscale
set xrange [0:1]
set yrange [0:1]
set key inside center center vertical font ',6' samplen 1.5
plot for [a = 1:nu] 1/0 with linespoints lt a pt 7 ps 0.25 lw 1 title word(algs, a)
unset multiplot
