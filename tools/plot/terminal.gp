# SPDX-License-Identifier: BSD-3-Clause
# tools/plot/terminal.gp - the one figure size and font of every figure,
# loaded by each tools/plot/*.gp. Before it: fmt ('png', 'pdf' or 'svg').
# eval figure(STEM, H) opens STEM.fmt, one column wide (3.5 in) and H in
# high, with fonts that read at that width: 8 pt text, 7 pt keys and
# event labels. PNG at fig_dpi pixels per inch (200).
fig_dpi = exists('fig_dpi') ? fig_dpi : 200
fig_w = 3.5
figure(stem, h) = (fmt eq 'png') ? \
  sprintf("set terminal pngcairo enhanced size %d,%d font 'sans,8' fontscale %.3f linewidth %.3f; set output '%s.png'", \
          int(fig_w * fig_dpi), int(h * fig_dpi), fig_dpi / 100.0, fig_dpi / 100.0, stem) : \
  (fmt eq 'pdf') ? \
  sprintf("set terminal pdfcairo enhanced size %.2fin,%.2fin font 'sans,8' linewidth 1; set output '%s.pdf'", \
          fig_w, h, stem) : \
  sprintf("set terminal svg enhanced size %d,%d dynamic font 'sans,8' linewidth 1; set output '%s.svg'", \
          int(fig_w * 72), int(h * 72), stem)
set key font ',7'
