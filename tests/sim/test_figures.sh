#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# The figures of a run (tools/plot/plot_sim.sh, plot_respond.sh,
# plot_swarm.sh): each in PNG, PDF and SVG, valid (magic bytes, whole, the
# SVG parses as XML and holds its legend); FIG picks the formats and an
# unknown one is refused by name; UAV i has the same colour in every figure,
# the palette's (Okabe-Ito for up to 8 UAVs, viridis beyond, distinct);
# every time axis carries the run's events; the heatmap has its colour bar
# label with the unit.
. tests/support/lib.sh
command -v xmllint >/dev/null 2>&1 || { bad "xmllint missing (tools/scripts/bootstrap.sh sim installs libxml2-utils)"; finish; }
# urban6 for 3200 s: the join at 1200 s, the intruder at 2000 s (found at
# 2258.8 s), the failure at 3000 s
$SIM host_sim/scenarios/urban6.ini --out "$TMP" --quiet --no-log --duration 3200 || bad "vigil-sim failed"
d=$TMP/urban6
sh tools/plot/plot_sim.sh "$d" > "$TMP/plot.txt" 2>&1 || bad "plot_sim.sh failed: $(cat "$TMP/plot.txt")"
figs="positions area_idleness segment_error info_flags map heatmap"
magic() { od -An -tx1 -N"$2" "$1" | tr -d ' \n'; }
nok=0
for f in $figs; do
  for e in png pdf svg; do
    p=$d/$f.$e
    case $e in
      png) [ "$(magic "$p" 8)" = 89504e470d0a1a0a ] && [ "$(tail -c 8 "$p" | od -An -tx1 | tr -d ' \n')" = 49454e44ae426082 ] ;;
      pdf) [ "$(head -c 5 "$p")" = %PDF- ] && tail -c 16 "$p" | grep -q '%%EOF' ;;
      svg) xmllint --noout "$p" 2>"$TMP/xml.err" && grep -q '<svg' "$p" ;;
    esac && nok=$((nok + 1)) || bad "$f.$e: not a whole $e file $(head -c 200 "$TMP/xml.err" 2>/dev/null)"
  done
done
check "$nok == 18" "6 figures x PNG (signature, IEND), PDF (%PDF-, %%EOF), SVG (xmllint parses it): $nok valid"
# every file the script names exists, and it names the 18
n=0
for p in $(grep -o '[^ ]*\.\(png\|pdf\|svg\|gif\)' "$TMP/plot.txt"); do
  [ -f "$p" ] && n=$((n + 1)) || bad "plot_sim.sh names $p, which does not exist"
done
check "$n == 19" "plot_sim.sh names $n files (18 figures and swarm.gif), each exists"
# the PNG is one column (3.5 in) at 200 px per inch: 700 px wide
w=$(od -An -tu1 -j16 -N4 "$d/map.png" | awk '{ print $1 * 16777216 + $2 * 65536 + $3 * 256 + $4 }')
check "$w == 700" "map.png is $w px wide (3.5 in at 200 px/in)"
grep -aq 'MediaBox \[ *0 0 252 ' "$d/map.pdf" &&
  ok "map.pdf is 252 pt (3.5 in) wide" || bad "map.pdf: no 252 pt MediaBox: $(grep -ao 'MediaBox[^]]*]' "$d/map.pdf" | head -1)"

# UAV i's colour: the first colour of a drawn element (gnuplot quotes
# those in single quotes) after its legend entry in the SVG
uav_hex() {
  awk -v t="<title>UAV $2</title>" -v q="'" 'index($0, t) { on = 1 }
    on && match($0, /rgb\( *[0-9]+, *[0-9]+, *[0-9]+\)/) && substr($0, RSTART - 2, 2) == "=" q {
      s = substr($0, RSTART + 4, RLENGTH - 5); gsub(/ /, "", s); split(s, c, ",")
      printf "%02x%02x%02x\n", c[1], c[2], c[3]; exit }' "$1"
}
want="0072b2 d55e00 009e73 cc79a7 56b4e9 e69f00"
i=0; same=0
for h in $want; do
  i=$((i + 1))
  a=$(uav_hex "$d/map.svg" $i); b=$(uav_hex "$d/info_flags.svg" $i); c=$(uav_hex "$d/positions.svg" $i)
  if [ "$a" = "$h" ] && [ "$b" = "$h" ] && [ "$c" = "$h" ]; then same=$((same + 1))
  else bad "UAV $i: map #$a, info_flags #$b, positions #$c, Okabe-Ito #$h"; fi
done
check "$same == 6" "UAVs 1..6 have their Okabe-Ito colour in map, info_flags and positions ($want)"
for f in map info_flags positions; do
  grep -q '<title>UAV 6</title>' "$d/$f.svg" || bad "$f.svg: no legend entry 'UAV 6'"
done
ok "the SVGs hold the legend entries"

# the events on every time axis
for f in positions area_idleness segment_error info_flags; do
  m=0
  for l in join failure 'intruder 1 appears' 'intruder 1 found'; do
    grep -q ">$l<" "$d/$f.svg" && m=$((m + 1))
  done
  check "$m == 4" "$f.svg marks the 4 events (join, intruder 1 appears and found, failure): $m"
done
grep -q '>footprint visits per cell (count)<' "$d/heatmap.svg" && ok "heatmap.svg: colour bar labelled with its unit" ||
  bad "heatmap.svg: no colour bar label"

# FIG: one format only, and a format it does not know
rm -f "$d"/*.png "$d"/*.pdf "$d"/*.svg
FIG=pdf sh tools/plot/plot_sim.sh "$d" > /dev/null 2>&1 || bad "FIG=pdf failed"
[ -f "$d/map.pdf" ] && [ ! -e "$d/map.png" ] && [ ! -e "$d/map.svg" ] && ok "FIG=pdf: PDFs only" ||
  bad "FIG=pdf: $(ls "$d" | grep -c '\.png$') PNGs, $(ls "$d" | grep -c '\.svg$') SVGs"
for v in jpg png,eps ,; do
  if FIG=$v sh tools/plot/plot_sim.sh "$d" > /dev/null 2> "$TMP/err"; then bad "FIG=$v accepted"
  elif grep -q "FIG='$v'" "$TMP/err"; then ok "FIG=$v refused: $(cat "$TMP/err")"
  else bad "FIG=$v: $(cat "$TMP/err")"; fi
done

# a frame of the animation in each format
for e in png pdf svg; do
  sh tools/plot/plot_swarm.sh "$d" --frame 10 "$TMP/f.$e" > /dev/null 2>&1 || bad "frame 10 to .$e failed"
done
[ "$(magic "$TMP/f.png" 4)" = 89504e47 ] && [ "$(head -c 5 "$TMP/f.pdf")" = %PDF- ] && xmllint --noout "$TMP/f.svg" &&
  ok "--frame 10 as PNG, PDF and SVG" || bad "--frame 10: a format is not valid"

# responders: both figures in the three formats, the UAVs in their colours
$SIM host_sim/scenarios/urban6-respond.ini --out "$TMP" --quiet --no-log --no-baseline --duration 3200 ||
  bad "vigil-sim urban6-respond failed"
r=$TMP/urban6-respond
sh tools/plot/plot_respond.sh "$r" > "$TMP/resp.txt" 2>&1 || bad "plot_respond.sh failed: $(cat "$TMP/resp.txt")"
k=0
for f in respond_map respond_timeline; do
  [ "$(magic "$r/$f.png" 4)" = 89504e47 ] && [ "$(head -c 5 "$r/$f.pdf")" = %PDF- ] && xmllint --noout "$r/$f.svg" &&
    k=$((k + 1))
done
check "$k == 2" "respond_map and respond_timeline in PNG, PDF and SVG"
u=$(awk -F';' 'NR > 1 && $4 == 1 { print $3; exit }' "$r/respond.csv")
h=$(uav_hex "$r/respond_map.svg" "$u")
[ "$h" = "$(echo "$want" | cut -d' ' -f"$u")" ] && ok "respond_map: responder UAV $u in its colour #$h" ||
  bad "respond_map: UAV $u drawn #$h"

# the plan figures: plot_plan's and bench_poly's scripts, each format
PP=$BUILD/rel/plot_plan; PB=$BUILD/rel/bench_poly
if [ -x "$PP" ] && [ -x "$PB" ]; then
  mkdir -p "$TMP/plan"
  $PP "$TMP/plan" urban urban6 merged > /dev/null && sh tools/plot/draw_gp.sh "$TMP/plan" urban > "$TMP/pp.txt" 2>&1 ||
    bad "plot_plan + draw_gp.sh failed: $(cat "$TMP/pp.txt")"
  $PB plot star "$TMP/plan" > /dev/null && sh tools/plot/draw_gp.sh "$TMP/plan" star >> "$TMP/pp.txt" 2>&1 ||
    bad "bench_poly plot + draw_gp.sh failed: $(cat "$TMP/pp.txt")"
  k=0
  for f in urban star; do
    [ "$(magic "$TMP/plan/$f.png" 8)" = 89504e470d0a1a0a ] && [ "$(head -c 5 "$TMP/plan/$f.pdf")" = %PDF- ] &&
      xmllint --noout "$TMP/plan/$f.svg" && k=$((k + 1))
  done
  check "$k == 2" "plan figures (urban, star) in PNG, PDF and SVG"
  check "$(grep -o '[^ ]*\.\(png\|pdf\|svg\)' "$TMP/pp.txt" | while read -r p; do [ -f "$p" ] && echo "$p"; done | wc -l) == 6" \
    "draw_gp.sh names the 6 files it wrote"
else
  bad "$PP or $PB not built (make test-sim builds them)"
fi

# more than 8 UAVs: viridis samples, one per UAV, all distinct
gnuplot -e "nu = 12; load 'tools/plot/palette.gp'; do for [i = 1:12] { print sprintf('%06x', uavc(i)) }" \
  > "$TMP/v.txt" 2>&1
check "$(sort -u "$TMP/v.txt" | wc -l) == 12" "12 UAVs: 12 distinct colours from viridis"
[ "$(head -1 "$TMP/v.txt")" = 440154 ] && ok "12 UAVs: UAV 1 is viridis' dark end #440154" ||
  bad "12 UAVs: UAV 1 is #$(head -1 "$TMP/v.txt")"
finish
