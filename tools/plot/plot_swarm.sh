#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tools/plot/plot_swarm.sh OUTDIR [--frame K FILE]
#
# OUTDIR/swarm.gif: a vigil-sim run animated with gnuplot (gif terminal,
# animate), one frame every frame_every s of simulated time as the run's
# swarm.txt says (host_sim/output.h: the smallest multiple of the sample
# period that keeps the frames at or under SIM_GIF_MAX_FRAMES; the summary
# prints it). With --frame K FILE only frame K (1-based) is drawn, to FILE
# (.png: as the GIF draws it; .pdf, .svg: at one column's width, figlib.sh),
# from the same data: the picture of one moment, to look at or to test.
#
# A patrol frame shows the buildings, the coverage path, each live UAV with
# its footprint (circle of radius c, swarm.txt) and its segment [a_i, b_i]
# of the path in its colour, failed UAVs, the radio links of that moment
# and the intruders (appeared, detected, known by all). A link is a pair of
# live UAVs within Rcomm (3-D distance) at the frame's sample: the disk of
# eq. (6), which is where the default radio can deliver (both ends boxed in
# red, as a link between UAVs 2 m apart is short); it is not a record
# of frames exchanged. A grid frame shows the arrivals per free cell up to
# that moment, reconstructed from tracks.csv: a UAV arrives in a cell when
# the cell under it changes between samples (the world counts the arrival
# at the cell's centre, so the last frame can differ from heatmap.csv by a
# UAV still on its way, at most one arrival per UAV).
#
# Inputs (host_sim/output.h): swarm.txt, tracks.csv, path.csv,
# obstacles.csv, intruders.csv. Work files go to OUTDIR/plot/swarm/.
# swarm.txt with gif = 0 ([output] gif = 0, --no-gif): nothing is drawn.
set -eu
CLI_NAME=plot_swarm.sh
CLI_USAGE="usage: plot_swarm.sh OUTDIR [--frame K FILE]
       plot_swarm.sh --help | --version
  OUTDIR          a vigil-sim output folder: OUTDIR/swarm.gif is drawn
  --frame K FILE  only frame K (1-based), as FILE (.png, .pdf or .svg)"
. "$(dirname "$0")/../../tools/scripts/cli.sh"
here=$(dirname "$0")
d=
frame=0
png=
while [ $# -gt 0 ]; do
  case $1 in
    --help|-h|--version) cli_common "$1" ;;
    --frame)
      [ $# -ge 3 ] || cli_bad "option '--frame' needs a frame number and a file"
      case $2 in ''|*[!0-9]*) cli_bad "--frame '$2': not a frame number" ;; esac
      case $3 in *.png|*.pdf|*.svg) ;; *) cli_bad "--frame $2 $3: the file must end in .png, .pdf or .svg" ;; esac
      frame=$2; png=$3; shift 3 ;;
    -*) cli_bad "unknown option '$1'" ;;
    *) [ -z "$d" ] || cli_bad "'$1': one output folder only (already given: $d)"; d=$1; shift ;;
  esac
done
[ -n "$d" ] || cli_bad "no output folder given"
[ -d "$d" ] || cli_bad "'$d': no such folder"
. "$here/figlib.sh"
fig_need_gnuplot plot_swarm
for f in swarm.txt tracks.csv path.csv obstacles.csv intruders.csv; do
  [ -f "$d/$f" ] || { echo "plot_swarm: $d/$f: missing (a vigil-sim output directory?)" >&2; exit 1; }
done
val() { sed -n "s/^$1 = //p" "$d/swarm.txt"; }
if [ "$(val gif)" = 0 ] && [ -z "$png" ]; then
  echo "animation: off (swarm.txt: gif = 0)"
  exit 0
fi
frames=$(val frames)
every=$(val frame_every)
case $frame in
  *[!0-9]*) echo "plot_swarm: --frame '$frame': not a frame number" >&2; exit 2 ;;
esac
if [ -n "$png" ] && { [ "$frame" -lt 1 ] || [ "$frame" -gt "$frames" ]; }; then
  echo "plot_swarm: --frame $frame: the run has frames 1..$frames" >&2
  exit 2
fi
w=$d/plot/swarm
rm -rf "$w" && mkdir -p "$w"

# One gnuplot data block per frame in each file (blocks apart by two blank
# lines, frame k = index k - 1); every block holds at least one point far
# outside the area, so that no block is empty.
awk -F';' -v w="$w" -v every="$every" -v nf="$frames" \
    -v rc="$(val rcomm)" -v grid="$(val grid)" -v gw="$(val grid_w)" -v gh="$(val grid_h)" \
    -v gc="$(val grid_cell)" -v area="$(val area)" '
function frame_of(t,   f) { f = t / every; return (f - int(f + 0.5) < 1e-6 && int(f + 0.5) - f < 1e-6) ? int(f + 0.5) : 0 }
function interp(s,   i, u) {
  for (i = 1; i < np && ps[i + 1] < s; i++) ;
  if (i >= np) { ix = px[np]; iy = py[np]; return }
  u = ps[i + 1] > ps[i] ? (s - ps[i]) / (ps[i + 1] - ps[i]) : 0
  if (u < 0) u = 0; if (u > 1) u = 1
  ix = px[i] + u * (px[i + 1] - px[i]); iy = py[i] + u * (py[i + 1] - py[i])
}
function far(f) { print "-1e6 -1e6 0 0 0" > f }
# the frame at time t: every file gets its block
function emit(t, k,   i, j, a, b, lo, hi, s, key, cx, cy, n, c, dx, dy, dz) {
  far(w "/uav.dat"); far(w "/dead.dat"); far(w "/seg.dat"); far(w "/link.dat")
  for (i = 1; i <= nu; i++) {
    if (!al[i]) { print ux[i], uy[i], uid[i] > (w "/dead.dat"); continue }
    print ux[i], uy[i], uid[i], kn[i] > (w "/uav.dat")
    if (grid) continue
    a = ua[i]; b = ub[i]; if (a > b) { s = a; a = b; b = s }
    print "" > (w "/seg.dat")
    interp(a); print ix, iy, uid[i] > (w "/seg.dat")
    for (j = 1; j <= np; j++) if (ps[j] > a && ps[j] < b) print px[j], py[j], uid[i] > (w "/seg.dat")
    interp(b); print ix, iy, uid[i] > (w "/seg.dat")
  }
  # links: live pairs within rcomm, neighbours from buckets of rcomm
  split("", bk)
  for (i = 1; i <= nu; i++) if (al[i]) {
    key = int((ux[i] - ax0) / rc) SUBSEP int((uy[i] - ay0) / rc)
    bk[key] = bk[key] " " i
  }
  for (i = 1; i <= nu; i++) if (al[i]) {
    cx = int((ux[i] - ax0) / rc); cy = int((uy[i] - ay0) / rc)
    for (a = cx - 1; a <= cx + 1; a++) for (b = cy - 1; b <= cy + 1; b++) {
      if (!((a SUBSEP b) in bk)) continue
      n = split(bk[a SUBSEP b], lst, " ")
      for (c = 1; c <= n; c++) {
        j = lst[c] + 0
        if (j <= i) continue
        dx = ux[j] - ux[i]; dy = uy[j] - uy[i]; dz = uz[j] - uz[i]
        if (dx * dx + dy * dy + dz * dz <= rc * rc) { print ux[i], uy[i], dx, dy > (w "/link.dat"); nlink++ }
      }
    }
  }
  if (grid) {
    far(w "/visits.dat")
    for (j = 0; j < gh; j++) for (i = 0; i < gw; i++) if (!(i SUBSEP j in blocked)) {
      print gx0 + (i + 0.5) * gc, gy0 + (j + 0.5) * gc, cnt[i SUBSEP j] + 0 > (w "/visits.dat")
      if (cnt[i SUBSEP j] + 0 > vmax) vmax = cnt[i SUBSEP j] + 0
      if (cnt[i SUBSEP j] + 0 >= D) ndone[k]++
      if (k == 1) nfree++
    }
    printf "\n\n" > (w "/visits.dat")
  }
  printf "\n\n" > (w "/uav.dat"); printf "\n\n" > (w "/dead.dat")
  printf "\n\n" > (w "/seg.dat"); printf "\n\n" > (w "/link.dat")
  ft[k] = t; done_frames++
}
BEGIN { split(area, ar, " "); ax0 = ar[1]; ay0 = ar[2]; gx0 = ax0; gy0 = ay0; vmax = 0 }
FILENAME ~ /path\.csv$/ { if (FNR > 1 && NF == 3 && !grid) { np++; ps[np] = $1; px[np] = $2; py[np] = $3 }; next }
FILENAME ~ /obstacles\.csv$/ {
  if (grid && FNR > 2) blocked[int((($1 + $3) / 2 - gx0) / gc) SUBSEP int((($2 + $4) / 2 - gy0) / gc)] = 1
  next
}
FILENAME ~ /swarm\.txt$/ { if ($0 ~ /^grid_d = /) { D = substr($0, 10) + 0 }; next }
FNR == 1 { next }
{
  t = $1 + 0
  if (t != tprev && tprev != "" && (k = frame_of(tprev)) >= 1 && k <= nf) emit(tprev, k)
  if (t != tprev) { nu = 0; tprev = t }
  nu++; uid[nu] = $2; al[nu] = $3 + 0; ux[nu] = $4; uy[nu] = $5; uz[nu] = $6
  ua[nu] = $8; ub[nu] = $9; kn[nu] = $11 + 0
  if (grid && al[nu]) {
    cx = int(($4 - gx0) / gc); cy = int(($5 - gy0) / gc)
    if (cx >= 0 && cy >= 0 && cx < gw && cy < gh && !((uid[nu] in last) && last[uid[nu]] == cx SUBSEP cy)) {
      cnt[cx SUBSEP cy]++; last[uid[nu]] = cx SUBSEP cy
    }
  }
}
END {
  if (tprev != "" && (k = frame_of(tprev)) >= 1 && k <= nf) emit(tprev, k)
  printf "" > (w "/frames.txt")
  for (k = 1; k <= nf; k++) print k, (k in ft ? ft[k] : -1), ndone[k] + 0 > (w "/frames.txt")
  printf "drawn = %d\nlinks = %d\nvmax = %d\nnfree = %d\n", done_frames, nlink, vmax, nfree > (w "/stats.txt")
  printf "array nd[%d]\nnfree = %d\n", nf, nfree > (w "/frames.gp")
  for (k = 1; k <= nf; k++) printf "nd[%d] = %d\n", k, ndone[k] + 0 > (w "/frames.gp")
  printf "ax0 = %s; ay0 = %s; ax1 = %s; ay1 = %s\n", ar[1], ar[2], ar[3], ar[4] > (w "/frames.gp")
}' "$d/swarm.txt" "$d/path.csv" "$d/obstacles.csv" "$d/tracks.csv"

drawn=$(sed -n 's/^drawn = //p' "$w/stats.txt")
if [ "$drawn" != "$frames" ]; then
  echo "plot_swarm: $d/tracks.csv has $drawn of the $frames frame times of swarm.txt (run cut short?)" >&2
  exit 1
fi
# the map in the separator of the rest: area first, then buildings or
# blocked cells; the path (patrol)
awk -F';' 'NR > 1 { print $1, $2, $3, $4 }' "$d/obstacles.csv" > "$w/obst.dat"
awk -F';' 'NR > 1 && NF == 3 { print $2, $3 }' "$d/path.csv" > "$w/path.dat"
# polygon areas (poly): polygons.csv holds the area polygon, then the
# obstacle polygons; one closed ring per block, blank-line separated
: > "$w/apoly.dat"; : > "$w/opoly.dat"; haspoly=0
if [ -f "$d/polygons.csv" ]; then
  awk -F';' -v a="$w/apoly.dat" -v o="$w/opoly.dat" '
    /^# polygon/ { k = $0; sub(/^# polygon /, "", k); k += 0; if (k > 1) print "" > o; next }
    NF == 2 { print $1, $2 > (k == 0 ? a : o) }' "$d/polygons.csv"
  haspoly=1
fi
# intruders: appear, detected, known by all (empty: never; -1 in the work
# file, which gnuplot's arrays need as a number)
awk -F';' 'NR > 1 { for (i = 5; i <= 7; i++) if ($i == "") $i = -1
    print $1, $2, $3, $4, $5, $6, $7 }' "$d/intruders.csv" > "$w/intruders.dat"
ni=$(wc -l < "$w/intruders.dat")
awk -v n="$ni" 'BEGIN { m = n > 0 ? n : 1
    printf "array iid[%d]; array ix[%d]; array iy[%d]; array iapp[%d]\n", m, m, m, m
    printf "array idet[%d]; array iby[%d]; array iall[%d]\n", m, m, m }
  { k = NR; printf "iid[%d] = %d; ix[%d] = %s; iy[%d] = %s; iapp[%d] = %s; idet[%d] = %s; iby[%d] = %d; iall[%d] = %s\n",
      k, $1, k, $2, k, $3, k, $4, k, $5, k, $6, k, $7 }' "$w/intruders.dat" > "$w/intruders.gp"
nu=$(awk -F';' 'NR > 1 && $2 > m { m = $2 } END { print m + 0 }' "$d/tracks.csv")
name=$(basename "$d")
gcell=$(val grid_cell)
gd=$(val grid_d)
gst=0
gnuplot -e "d='$d'; w='$w'; name='$name'; frames=$frames; every=$every; c=$(val c); \
  rcomm=$(val rcomm); grid=$(val grid); gc=${gcell:-1}; nu=$nu; ni=$ni; vmax=$(sed -n 's/^vmax = //p' "$w/stats.txt"); \
  D=${gd:-0}; haspoly=$haspoly; one=$frame; png='$png'; here='$here'" "$here/plot_swarm.gp" \
  > "$w/gnuplot.log" 2>&1 || gst=$?
grep -v 'warning: Skipping\|No data\|empty\|frames in animation sequence' "$w/gnuplot.log" >&2 || true
[ "$gst" -eq 0 ] || { echo "plot_swarm: gnuplot failed (status $gst)" >&2; exit 1; }
# whole files only (a full disk leaves a short one and gnuplot status 0):
# a PNG ends with its IEND chunk, a GIF with the trailer byte 0x3b
tail_hex() { tail -c "$1" "$2" | od -An -tx1 | tr -d ' \n'; }
if [ -n "$png" ]; then
  fig_whole "$png" ||
    { echo "plot_swarm: $png not written or cut short" >&2; exit 1; }
  echo "frame $frame of $frames (t = $(awk -v k="$frame" '$1 == k { print $2 }' "$w/frames.txt") s): $png"
else
  [ -s "$d/swarm.gif" ] && [ "$(tail_hex 1 "$d/swarm.gif")" = 3b ] ||
    { echo "plot_swarm: $d/swarm.gif not written or cut short" >&2; exit 1; }
  echo "animation: $d/swarm.gif, $frames frames, one every $every s of simulated time, $(wc -c < "$d/swarm.gif") bytes"
fi
