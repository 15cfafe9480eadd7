# SPDX-License-Identifier: BSD-3-Clause
# tools/plot/figlib.sh - sourced by the plot scripts. FIG (environment or
# the make variable of the same name) is the comma-separated list of
# formats to draw, of png, pdf and svg (default all three; gnuplot's
# pngcairo, pdfcairo and svg terminals). fig_formats prints them space
# separated or fails naming the one it does not know; fig_need_gnuplot
# stops with a plain message when gnuplot is not on PATH; fig_whole FILE
# says whether a written figure is complete (a full disk leaves a short file
# and gnuplot's status 0). FIG_DPI: pixels per inch of a PNG (200; the
# PDF and SVG do not depend on it), given to gnuplot as fig_dpi.
FIG=${FIG:-png,pdf,svg}
FIG_DPI=${FIG_DPI:-200}
case $FIG_DPI in
  ''|*[!0-9]*) echo "FIG_DPI='$FIG_DPI': not a whole number of pixels per inch" >&2; exit 2 ;;
esac
[ "$FIG_DPI" -ge 50 ] && [ "$FIG_DPI" -le 1200 ] ||
  { echo "FIG_DPI=$FIG_DPI: outside 50 .. 1200" >&2; exit 2; }
fig_formats() {
  _ff=$(echo "$FIG" | tr ',' ' ')
  [ -n "$(echo "$_ff" | tr -d ' ')" ] || { echo "FIG='$FIG': no format (give png, pdf, svg, comma separated)" >&2; return 2; }
  for _f in $_ff; do
    case $_f in
      png|pdf|svg) ;;
      *) echo "FIG='$FIG': unknown format '$_f' (png, pdf, svg)" >&2; return 2 ;;
    esac
  done
  echo "$_ff"
}
fig_need_gnuplot() {
  command -v gnuplot >/dev/null 2>&1 && return 0
  echo "$1: gnuplot is not on PATH: no figures drawn (tools/scripts/bootstrap.sh sim installs gnuplot-nox)" >&2
  exit 1
}
# a PNG ends with its IEND chunk, a PDF with %%EOF, an SVG with </svg>
fig_whole() {
  [ -s "$1" ] || return 1
  case $1 in
    *.png) [ "$(tail -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = 49454e44ae426082 ] ;;
    *.pdf) tail -c 16 "$1" | grep -q '%%EOF' ;;
    *.svg) tail -c 32 "$1" | grep -q '</svg>' ;;
    *) return 1 ;;
  esac
}
