#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# swarm.gif (tools/plot/plot_swarm.sh, host_sim/output.h): sampled as the
# summary says, a GIF whose every frame decodes (build/rel/gifcheck), one
# frame renders as a PNG; links and segments of a hand-made run are the
# ones computed by hand; grid runs animate the arrivals; [output] gif = 0
# and --no-gif switch it off, and a bad [output] value is an error.
. tests/support/lib.sh
GIFCHECK=$BUILD/rel/gifcheck
[ -x "$GIFCHECK" ] || { bad "$GIFCHECK not built (make test-sim builds it)"; finish; }
sw() { sed -n "s/^$1 = //p" "$2/swarm.txt"; }

# urban6 for 900 s: 900 / 120 frames = 7.5 s, so one frame every 8 samples
# of 1 s, floor(900 / 8) = 112 frames
$SIM host_sim/scenarios/urban6.ini --out "$TMP" --quiet --no-log --no-baseline --duration 900 ||
  bad "vigil-sim failed"
d=$TMP/urban6
check "$(sw gif "$d") == 1" "swarm.txt: gif = 1 by default"
check "$(sw frame_every "$d") == 8 && $(sw frames "$d") == 112" \
  "900 s at most 120 frames: one every $(sw frame_every "$d") s, $(sw frames "$d") frames (by hand: 8 s, 112)"
grep -q '^Animation (for tools/plot/plot_swarm.sh): 112 frames, one every 8.0 s of simulated time' "$d/summary.txt" &&
  ok "the summary says how the animation is sampled" || bad "summary: no 'Animation (...): 112 frames' line"
out=$(tools/plot/plot_sim.sh "$d" 2>&1) || bad "plot_sim.sh failed: $out"
echo "$out" | grep -q '^animation: .*swarm.gif, 112 frames' && ok "plot_sim.sh draws the animation" ||
  bad "plot_sim.sh did not report swarm.gif: $out"
if g=$($GIFCHECK "$d/swarm.gif"); then
  n=$(echo "$g" | sed 's/.*, \([0-9]*\) frames/\1/')
  check "$n == 112" "swarm.gif is a well-formed GIF, every frame decodes: $g"
else
  bad "swarm.gif is not a well-formed GIF"
fi
size=$(wc -c < "$d/swarm.gif")
check "$size < 4000000" "swarm.gif of 112 frames: $size bytes"
tools/plot/plot_swarm.sh "$d" --frame 56 "$TMP/f56.png" >/dev/null || bad "--frame 56 failed"
[ "$(od -An -c -N4 "$TMP/f56.png" | tr -d ' ')" = '211PNG' ] && ok "frame 56 renders as a PNG" ||
  bad "frame 56 is not a PNG"
for k in 0 113 x; do
  if tools/plot/plot_swarm.sh "$d" --frame $k "$TMP/bad.png" 2>"$TMP/err"; then
    bad "--frame $k accepted"
  else
    ok "--frame $k refused: $(cat "$TMP/err")"
  fi
done

# switched off: --no-gif, and [output] gif = 0
rm -rf "$d"
$SIM host_sim/scenarios/urban6.ini --out "$TMP" --quiet --no-log --no-baseline --duration 100 --no-gif ||
  bad "vigil-sim --no-gif failed"
check "$(sw gif "$d") == 0" "--no-gif: swarm.txt gif = 0"
grep -q '^Animation: off' "$d/summary.txt" && ok "--no-gif: the summary says the animation is off" ||
  bad "--no-gif: summary does not say off"
tools/plot/plot_sim.sh "$d" >/dev/null 2>&1 || bad "plot_sim.sh failed with gif = 0"
[ ! -e "$d/swarm.gif" ] && ok "--no-gif: no swarm.gif" || bad "--no-gif: swarm.gif written"
rm -rf "$d"
{ cat host_sim/scenarios/urban6.ini; printf '[output]\ngif = 0\n'; } > "$TMP/off.ini"
$SIM "$TMP/off.ini" --out "$TMP" --quiet --no-log --no-baseline --duration 100 || bad "[output] gif = 0 failed"
check "$(sw gif "$d") == 0" "[output] gif = 0: swarm.txt gif = 0"
tools/plot/plot_sim.sh "$d" >/dev/null 2>&1 || bad "plot_sim.sh failed with [output] gif = 0"
[ ! -e "$d/swarm.gif" ] && ok "[output] gif = 0: no swarm.gif" || bad "[output] gif = 0: swarm.gif written"
for v in "gif = 2" "gif = yes" "colour = 1"; do
  printf '[area]\nrect = 0 0 10 10\n[uav]\nid = 1\nvmax = 0.3\n[output]\n%s\n' "$v" > "$TMP/bad.ini"
  k=${v%% *}
  if err=$($SIM "$TMP/bad.ini" --out "$TMP/o" --quiet 2>&1); then
    bad "[output] $v accepted"
  elif echo "$err" | grep -qF "$TMP/bad.ini:7: [output] $k:"; then
    ok "[output] $v refused: $(echo "$err" | sed "s|$TMP/||")"
  else
    bad "[output] $v: wrong message: $err"
  fi
done

# a hand-made run: Rcomm 2 m; at t = 1 UAVs 1 and 2 are 1.70 m apart
# (1.2, 1.2, 0: linked), UAV 3 is 7.07 m from UAV 1; at
# t = 2 UAV 2 is 2.5 m above UAV 1 (no link: 3-D distance) and UAV 3 has
# failed. UAV 2's segment [5, 15] on the path (0,0)-(10,0)-(10,10) runs
# (5,0), (10,0), (10,5); UAV 1's [0, 5] runs (0,0), (5,0).
h=$TMP/hand
mkdir -p "$h"
printf 'gif = 1\nframes = 2\nframe_every = 1.000\nrcomm = 2.0000\nc = 1.0000\nz = 5\ngrid = 0\narea = 0 0 10 10\n' > "$h/swarm.txt"
printf 's;x;y\n0;0;0\n10;10;0\n20;10;10\n' > "$h/path.csv"
printf 'x0;y0;x1;y1\n0;0;10;10\n6;6;8;8\n' > "$h/obstacles.csv"
printf 'id;x;y;t_appear;t_detect;by;t_all\n1;3;3;1.0;2.0;1;\n' > "$h/intruders.csv"
{ echo 't;id;alive;x;y;z;s;a;b;dir;known'
  echo '1.0;1;1;1;1;5;2;0;5;1;0'
  echo '1.0;2;1;2.2;2.2;5;7;5;15;1;0'
  echo '1.0;3;1;8;2;5;17;15;20;1;0'
  echo '2.0;1;1;1;1;5;2;0;5;1;1'
  echo '2.0;2;1;1;1;7.5;7;5;15;1;0'
  echo '2.0;3;0;8;2;5;17;15;20;1;0'; } > "$h/tracks.csv"
tools/plot/plot_swarm.sh "$h" >/dev/null 2>"$TMP/err" || bad "hand-made run: plot_swarm.sh failed: $(cat "$TMP/err")"
w=$h/plot/swarm
blk() { awk -v k="$2" 'BEGIN { RS = "\n\n\n" } NR == k' "$w/$1" | awk 'NF && $1 > -1e5'; }
check "$(blk link.dat 1 | wc -l) == 1" "t = 1: one link"
[ "$(blk link.dat 1)" = "1 1 1.2 1.2" ] && ok "t = 1: the link is UAV 1 -> UAV 2 (dx 1.2, dy 1.2)" ||
  bad "t = 1: link '$(blk link.dat 1)'"
check "$(blk link.dat 2 | wc -l) == 0" "t = 2: no link (2.5 m apart in z)"
[ "$(blk seg.dat 1 | awk '$3 == 2 { printf "%s,%s ", $1, $2 }')" = "5,0 10,0 10,5 " ] &&
  ok "UAV 2's segment [5, 15] follows the path" || bad "UAV 2's segment: $(blk seg.dat 1 | awk '$3 == 2')"
[ "$(blk seg.dat 1 | awk '$3 == 1 { printf "%s,%s ", $1, $2 }')" = "0,0 5,0 " ] &&
  ok "UAV 1's segment [0, 5]" || bad "UAV 1's segment: $(blk seg.dat 1 | awk '$3 == 1')"
[ "$(blk dead.dat 2 | awk '{ print $3 }')" = 3 ] && ok "t = 2: UAV 3 drawn as failed" || bad "failed UAV not drawn"
check "$(blk uav.dat 2 | wc -l) == 2" "t = 2: two live UAVs"
"$GIFCHECK" "$h/swarm.gif" >/dev/null && ok "hand-made run: a GIF of 2 frames" || bad "hand-made run: bad GIF"

# grid12 for 600 s: arrivals per cell animated; the last frame's counts are
# heatmap.csv's, short of at most one arrival per UAV still on its way
$SIM host_sim/scenarios/grid12.ini --out "$TMP" --quiet --no-log --duration 600 || bad "vigil-sim grid12 failed"
g=$TMP/grid12
tools/plot/plot_sim.sh "$g" >/dev/null 2>&1 || bad "plot_sim.sh failed (grid12)"
"$GIFCHECK" "$g/swarm.gif" >/dev/null && ok "grid12: $($GIFCHECK "$g/swarm.gif")" || bad "grid12: bad GIF"
nf=$(sw frames "$g")
last=$(awk -v k="$nf" 'BEGIN { RS = "\n\n\n" } NR == k' "$g/plot/swarm/visits.dat" |
  awk 'NF == 3 && $1 > -1e5 { s += $3 } END { print s + 0 }')
hm=$(awk 'NF == 3 && $3 >= 0 { s += $3 } END { print s + 0 }' "$g/heatmap.csv")
check "$last >= $hm && $last - $hm <= 4" "grid12: last frame counts $last arrivals, heatmap.csv $hm (at most one more per UAV)"
first=$(awk 'BEGIN { RS = "\n\n\n" } NR == 1' "$g/plot/swarm/visits.dat" |
  awk 'NF == 3 && $1 > -1e5 { s += $3 } END { print s + 0 }')
check "$first < $last" "grid12: the counts grow ($first in frame 1)"
finish
