#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# The output directory is the scenario's [world] name, whatever the file is
# called: vigil-sim --print-dir, make sim SIM_SCENARIO= with a file named
# otherwise, make sim-frame after it. The run writes what it says: every
# file a line of vigil-sim or make sim names exists, with gnuplot on PATH
# and without it (then vigil-sim and plot_sim.sh say so and no figure is
# claimed or written).
. tests/support/lib.sh

# every file named in the text of $1 (a path, or a bare name inside $2)
named_files_exist() {
  n=0; miss=
  for f in $(grep -o '[A-Za-z0-9_./-]*\.\(png\|pdf\|svg\|gif\|txt\|csv\|lcmlog\|html\)' "$1" | sort -u); do
    case $f in /*|*/*) p=$f ;; *) p=$2/$f ;; esac
    n=$((n + 1))
    [ -f "$p" ] || miss="$miss $p"
  done
  echo "$n"
  [ -z "$miss" ] || { echo "missing:$miss" >&2; return 1; }
}

sed -e 's/^name = urban6$/name = renamed-world/' -e 's/^duration = .*/duration = 3200/' \
  host_sim/scenarios/urban6.ini > "$TMP/my-file.ini"
grep -q '^name = renamed-world$' "$TMP/my-file.ini" || bad "test scenario: no [world] name line to change"

d=$($SIM "$TMP/my-file.ini" --out "$TMP/o" --print-dir) || bad "--print-dir failed"
[ "$d" = "$TMP/o/renamed-world" ] && ok "--print-dir: the [world] name, not the file's: $(echo "$d" | sed "s|$TMP/||")" ||
  bad "--print-dir printed '$d'"
[ ! -e "$TMP/o" ] && ok "--print-dir runs nothing (no directory made)" || bad "--print-dir created $TMP/o"
d=$($SIM "$TMP/my-file.ini" --out "$TMP/o" --set world.name=other --print-dir)
[ "$d" = "$TMP/o/other" ] && ok "--print-dir follows --set world.name" || bad "--print-dir with --set: '$d'"
d=$(cd "$TMP" && "$OLDPWD/$SIM" my-file.ini --print-dir)
[ "$d" = out/renamed-world ] && ok "no --out: out/renamed-world" || bad "no --out: '$d'"

# make sim with that file: outputs and figures in SIM_OUT/renamed-world/
if make --no-print-directory sim BUILD="$BUILD" SIM_SCENARIO="$TMP/my-file.ini" SIM_OUT="$TMP/out" \
    FIG=png,svg > "$TMP/make.txt" 2>&1; then
  ok "make sim SIM_SCENARIO=my-file.ini ([world] name = renamed-world)"
else
  bad "make sim SIM_SCENARIO=my-file.ini failed: $(tail -5 "$TMP/make.txt")"
fi
w=$TMP/out/renamed-world
[ -f "$w/map.png" ] && [ -f "$w/map.svg" ] && [ ! -e "$w/map.pdf" ] && [ -f "$w/swarm.gif" ] &&
  ok "make sim FIG=png,svg: map.png, map.svg, swarm.gif in renamed-world/, no PDF" ||
  bad "make sim: figures missing or a PDF drawn: $(ls "$w" 2>&1 | tr '\n' ' ')"
[ ! -e "$TMP/out/my-file" ] && ok "nothing named after the file" || bad "$TMP/out/my-file written"
if n=$(named_files_exist "$TMP/make.txt" "$w"); then
  check "$n >= 12" "make sim: each of the $n files its output names exists"
else
  bad "make sim names files that do not exist"
fi
grep -q "^Figures: not drawn by vigil-sim; to draw them: .*tools/plot/plot_sim.sh $w\$" "$TMP/make.txt" &&
  ok "vigil-sim names the command that draws the figures" || bad "no 'Figures: ... plot_sim.sh' line"
if make --no-print-directory sim-frame BUILD="$BUILD" SIM_SCENARIO="$TMP/my-file.ini" SIM_OUT="$TMP/out" \
    FIG=png,pdf FRAME=3 > "$TMP/frame.txt" 2>&1 && [ -f "$w/swarm_3.png" ] && [ -f "$w/swarm_3.pdf" ]; then
  ok "make sim-frame FRAME=3 with that file: swarm_3.png, swarm_3.pdf"
else
  bad "make sim-frame: $(tail -3 "$TMP/frame.txt")"
fi

# gnuplot hidden from PATH: every other program of /usr/bin and /bin stays
nog=$TMP/nognuplot
mkdir -p "$nog"
for f in /usr/bin/* /bin/*; do
  b=${f##*/}
  case $b in gnuplot*) continue ;; esac
  [ -e "$nog/$b" ] || ln -s "$f" "$nog/$b"
done
PATH=$nog $SIM "$TMP/my-file.ini" --out "$TMP/h" --no-log --no-baseline > "$TMP/nog.txt" 2>&1 ||
  bad "vigil-sim without gnuplot failed"
grep -q '^Figures: not drawn: gnuplot is not on PATH' "$TMP/nog.txt" &&
  ok "vigil-sim without gnuplot says no figure is drawn" || bad "vigil-sim without gnuplot: $(tail -2 "$TMP/nog.txt")"
if n=$(named_files_exist "$TMP/nog.txt" "$TMP/h/renamed-world"); then
  ok "without gnuplot: each of the $n files vigil-sim names exists"
else
  bad "without gnuplot: vigil-sim names files that do not exist"
fi
st=0
PATH=$nog sh tools/plot/plot_sim.sh "$TMP/h/renamed-world" > "$TMP/nogp.txt" 2>&1 || st=$?
if [ "$st" -ne 0 ] && grep -q 'gnuplot is not on PATH: no figures drawn' "$TMP/nogp.txt" &&
   [ -z "$(ls "$TMP/h/renamed-world" | grep '\.\(png\|pdf\|svg\|gif\)$')" ]; then
  ok "plot_sim.sh without gnuplot: exit $st, '$(cat "$TMP/nogp.txt")', no figure"
else
  bad "plot_sim.sh without gnuplot: exit $st, $(cat "$TMP/nogp.txt")"
fi
finish
