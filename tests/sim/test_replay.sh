#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# replay.html (docs/replay.md) in a real headless Chromium with no network:
# the page of a short urban6 run draws (the map of a screenshot at the end
# differs from the one at t = 0 and holds each flying UAV's palette
# colour; the heatmap layer changes the map), its slider spans the run,
# it lists the summary's UAVs and events, an event's click goes to its
# time, no script error reaches the console (and an error would: a broken
# page is caught); a 50-UAV, 1-hour page stays at or under 20 MB and loads
# and draws within 5 s. vigil-replay rebuilds the same page from the
# folder; [output] replay = 0 and --no-replay write none.
# Chromium comes from tools/scripts/bootstrap.sh browser; when it cannot be
# installed the test skips, saying so, unless VIGIL_REQUIRE_BROWSER=1.
. tests/support/lib.sh
REPLAY=$BUILD/sim/vigil-replay
PNGSTAT=$BUILD/rel/pngstat
SHOT=$BUILD/replay/urban6_end.png # kept for the docs

if ! command -v chromium >/dev/null 2>&1; then
  tools/scripts/bootstrap.sh browser >/dev/null 2>&1 || true
fi
if ! command -v chromium >/dev/null 2>&1; then
  if [ "${VIGIL_REQUIRE_BROWSER:-0}" = 1 ]; then
    echo "  FAIL: VIGIL_REQUIRE_BROWSER=1 but Chromium is not installed and tools/scripts/bootstrap.sh browser could not install it"
    exit 1
  fi
  echo "  SKIP: Chromium is not installed and tools/scripts/bootstrap.sh browser could not install it; replay.html was not tested in a browser"
  exit 0
fi
for b in "$REPLAY" "$PNGSTAT"; do
  [ -x "$b" ] || { bad "$b not built (make test-replay builds it)"; finish; }
done

# No network for the browser: a private network namespace when one can be
# made, and in any case a proxy that leads nowhere, file:// URLs only.
ns=""
if unshare -n true 2>/dev/null; then ns="unshare -n"
elif unshare -rn true 2>/dev/null; then ns="unshare -rn"; fi
W=1280 H=800
# chrome OUTPUT-FLAG URL: one headless Chromium; its stderr (with the
# page's console) in $TMP/console.log
chrome() {
  $ns chromium --headless --no-sandbox --disable-gpu --no-first-run --no-default-browser-check \
    --disable-extensions --disable-background-networking --disable-component-update \
    --disable-sync --proxy-server=127.0.0.1:9 --user-data-dir="$TMP/profile" \
    --window-size=$W,$H --force-device-scale-factor=1 --hide-scrollbars \
    --enable-logging=stderr --v=0 "$@" 2>>"$TMP/console.log"
}
# body attribute NAME of a dumped page
attr() { sed -n "s/.*<body[^>]* data-$1=\"\([^\"]*\)\".*/\1/p" "$2" | head -1; }
# console messages of the page: log records (a record starts with "[pid:",
# a message may span lines) from a file:// source; Chromium's own
# chrome:// pages log too and are not counted
records() {
  awk '/^\[[0-9]+:[0-9]+:/ { if (r != "") print r; r = "" } { r = r (r == "" ? "" : " ") $0 }
    END { if (r != "") print r }' "$TMP/console.log" | grep ':CONSOLE' | grep 'source: file://'
}
consoled() { records | wc -l; }
[ -n "$ns" ] && ok "Chromium runs in a private network namespace ($ns)" ||
  ok "no network namespace: Chromium runs with a dead proxy on file:// URLs only"

# ---- a short run: urban6 to 3100 s (a join, an intruder, two detections,
# a failure)
$SIM host_sim/scenarios/urban6.ini --out "$TMP" --quiet --no-log --no-baseline --duration 3100 ||
  bad "vigil-sim failed"
d=$TMP/urban6
page=$d/replay.html
[ -s "$page" ] && ok "vigil-sim writes replay.html by default ($(wc -c < "$page") bytes)" ||
  { bad "no replay.html"; finish; }
n=$(grep -Eic '(src|href) *=|https?://|url\(|@import' "$page" || true)
check "$n == 0" "the page names no URL, script, style sheet or font to load ($n found)"
url="file://$(cd "$d" && pwd)/replay.html"

dur=$(sed -n 's/^Vigil swarm run: .*, \([0-9.]*\) s of simulated time.*/\1/p' "$d/summary.txt")
nuav=$(sed -n 's/.*; \([0-9]*\) UAVs$/\1/p' "$d/summary.txt" | head -1)
nev=$(sed -n 's/^Events: \([0-9]*\) (events.csv).*/\1/p' "$d/summary.txt")
rows=$(($(wc -l < "$d/events.csv") - 1))
check "$nev == $rows && $nev >= 5" "the summary counts $nev events, events.csv holds $rows"

: > "$TMP/console.log"
chrome --dump-dom "$url#t=end" > "$TMP/end.html"
check "$(attr ready "$TMP/end.html") == 1" "the page loads and draws (data-ready)"
check "$(attr slider-min "$TMP/end.html") == 0 && $(attr slider-max "$TMP/end.html") == $dur" \
  "the slider spans [$(attr slider-min "$TMP/end.html"), $(attr slider-max "$TMP/end.html")] s: the run's $dur s"
check "$(attr t "$TMP/end.html") == $dur" "#t=end shows t = $(attr t "$TMP/end.html") s"
li_u=$(grep -o '<li data-id="[0-9]*"' "$TMP/end.html" | wc -l)
li_e=$(grep -o '<li data-t="[0-9.e+-]*"' "$TMP/end.html" | wc -l)
check "$li_u == $nuav && $(attr uavs "$TMP/end.html") == $nuav" "the page lists $li_u UAVs, the summary $nuav"
check "$li_e == $nev && $(attr events "$TMP/end.html") == $nev" "the page lists $li_e events, the summary $nev"
# the failure is the 5th event: a click on it (#ev=5) goes to its time
tf=$(awk -F';' 'NR == 6 { print $1 }' "$d/events.csv")
chrome --dump-dom "$url#t=0&ev=5" > "$TMP/ev.html"
check "$(attr t "$TMP/ev.html") == $tf" "a click on event 5 ($(awk -F';' 'NR == 6 { print $2 }' "$d/events.csv")) goes to t = $(attr t "$TMP/ev.html") s ($tf in events.csv)"

chrome --screenshot="$TMP/t0.png" "$url#t=0" >/dev/null
chrome --screenshot="$TMP/end.png" "$url#t=end" >/dev/null
chrome --screenshot="$TMP/heat.png" "$url#t=end&heat=1" >/dev/null
rect=$(attr map-rect "$TMP/end.html" | tr ',' ' ')
set -- $rect
if [ $# -eq 4 ] && [ "$($PNGSTAT size "$TMP/end.png")" = "$W $H" ]; then
  area=$(($3 * $4))
  diff0=$($PNGSTAT diff "$TMP/t0.png" "$TMP/end.png" $rect)
  check "$diff0 > $area / 100" "the map ($3 x $4 px at $1, $2) at the end differs from t = 0 in $diff0 pixels"
  dheat=$($PNGSTAT diff "$TMP/end.png" "$TMP/heat.png" $rect)
  check "$dheat > $area / 5" "the heatmap layer changes $dheat of the map's $area pixels"
  # the UAVs flying at the end, each in its palette colour (ascending id)
  pal="E69F00 56B4E9 009E73 F0E442 0072B2 D55E00 CC79A7 000000"
  last=$(tail -1 "$d/tracks.csv" | cut -d';' -f1)
  fly=$(awk -F';' -v t="$last" '$1 == t && $3 == 1 { print $2 }' "$d/tracks.csv" | sort -n | tr '\n' ' ')
  ids=$(awk -F';' 'NR > 1 { print $2 }' "$d/tracks.csv" | sort -nu | tr '\n' ' ')
  k=0
  for id in $ids; do
    k=$((k + 1))
    c=$(echo $pal | cut -d' ' -f$k)
    case " $fly" in *" $id "*) ;; *) continue ;; esac
    px=$($PNGSTAT count "$TMP/end.png" $rect "$c")
    check "$px >= 40" "UAV $id (flying at the end) drawn in #$c: $px pixels"
  done
  mkdir -p "$(dirname "$SHOT")" && cp "$TMP/end.png" "$SHOT" && ok "screenshot kept: $SHOT"
else
  bad "screenshot not $W x $H or no map rectangle ('$rect')"
fi
check "$(attr errors "$TMP/end.html") == 0" "no script error in the page (data-errors)"
nc=$(consoled)
check "$nc == 0" "no console message from the page on Chromium's stderr ($nc)"
if [ "$nc" != 0 ]; then records | cut -c1-200 | head -5; fi

# a broken page is caught both ways: its JSON cut short
sed 's/^{"name"/{"name":/' "$page" > "$TMP/broken.html"
: > "$TMP/console.log"
chrome --dump-dom "file://$TMP/broken.html" > "$TMP/broken.dom"
check "$(attr errors "$TMP/broken.dom") >= 1 && $(consoled) >= 1" \
  "a broken page is caught: data-errors $(attr errors "$TMP/broken.dom"), $(consoled) console line(s)"

# ---- vigil-replay rebuilds the same page; [output] replay = 0, --no-replay
out=$($REPLAY "$d" --out "$TMP/again.html") || bad "vigil-replay failed"
cmp -s "$page" "$TMP/again.html" && ok "vigil-replay writes the same page: $out" ||
  bad "vigil-replay's page differs from vigil-sim's"
cp -r "$d" "$TMP/cut" && rm "$TMP/cut/tracks.csv" && cp "$page" "$TMP/cut/replay.html"
if err=$($REPLAY "$TMP/cut" 2>&1); then
  bad "vigil-replay accepted a folder without tracks.csv"
else
  echo "$err" | grep -q "cannot read $TMP/cut/tracks.csv" && ok "no tracks.csv: refused ($(echo "$err" | sed "s|$TMP/||g"))" ||
    bad "no tracks.csv: wrong message: $err"
  cmp -s "$page" "$TMP/cut/replay.html" && ok "the refused folder's replay.html is left as it was" ||
    bad "a refused rebuild changed replay.html"
fi
rm -rf "$d"
$SIM host_sim/scenarios/urban6.ini --out "$TMP" --quiet --no-log --no-baseline --duration 100 --no-replay ||
  bad "vigil-sim --no-replay failed"
[ -d "$d" ] && [ ! -e "$page" ] && ok "--no-replay: no replay.html" || bad "--no-replay: replay.html written"
rm -rf "$d"
{ cat host_sim/scenarios/urban6.ini; printf '[output]\nreplay = 0\n'; } > "$TMP/off.ini"
$SIM "$TMP/off.ini" --out "$TMP" --quiet --no-log --no-baseline --duration 100 || bad "[output] replay = 0 failed"
[ -d "$d" ] && [ ! -e "$page" ] && ok "[output] replay = 0: no replay.html" || bad "[output] replay = 0: replay.html written"

# ---- 50 UAVs, one hour: at most 20 MB, loaded and drawn within 5 s
$SIM tests/fixtures/sim/team50.ini --out "$TMP" --quiet --no-log || bad "vigil-sim team50 failed"
p50=$TMP/team50/replay.html
size=$(wc -c < "$p50")
check "$size <= 20000000" "50 UAVs for 1 h: replay.html is $size bytes (at most 20 MB)"
rows=$(($(wc -l < "$TMP/team50/events.csv") - 1))
echo '<!DOCTYPE html><html><body>empty</body></html>' > "$TMP/empty.html"
: > "$TMP/console.log"
t0=$(date +%s.%N)
chrome --dump-dom "file://$TMP/empty.html" > /dev/null
t1=$(date +%s.%N)
chrome --dump-dom "file://$p50#t=end" > "$TMP/p50.html"
t2=$(date +%s.%N)
ms=$(attr load-ms "$TMP/p50.html")
wall=$(awk -v a="$t0" -v b="$t1" -v c="$t2" 'BEGIN { printf "%.2f %.2f", b - a, c - b }')
set -- $wall
check "$(attr ready "$TMP/p50.html") == 1 && $ms <= 5000" \
  "the 50-UAV page is loaded and drawn $ms ms after the navigation started (at most 5000)"
check "$2 - $1 <= 5" "Chromium's wall time: $2 s for the page, $1 s for an empty page (at most 5 s more)"
check "$(attr uavs "$TMP/p50.html") == 50 && $(attr events "$TMP/p50.html") == $rows" \
  "the 50-UAV page lists $(attr uavs "$TMP/p50.html") UAVs and $(attr events "$TMP/p50.html") events ($rows in events.csv)"
fr=$(attr frames "$TMP/p50.html")
check "$fr < 7200 && $fr >= 3600" "tracks decimated for drawing: $fr of 7200 samples kept"
check "$(attr errors "$TMP/p50.html") == 0 && $(consoled) == 0" "the 50-UAV page: no script error"
finish
