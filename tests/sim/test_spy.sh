#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# lcm-spy decodes Vigil traffic (tools/scripts/spy.sh, make spy): a short urban6
# log replayed by lcm-logplayer over udpm inside a private namespace, into
# lcm-spy on a private Xvfb display; the screenshot of its channel table,
# read by OCR (tesseract), must show the channels with their decoded types.
# lcm-spy fills the Type column only for a message whose fingerprint
# matches a class on its class path, so "VIGIL_TX  frame_t" is the spy
# having decoded vigil_frame_t with the generated jar. The same replay with
# a jar lacking frame_t is the control: the channel is there, its type is
# not, so the check cannot pass on the channel name alone. Last, the spy
# on a distributed run (tests/fixtures/sim/udpm6.ini) decodes the clock and the
# deliveries.
. tests/support/lib.sh
JAR=${SPY_JAR:-$BUILD/spy/vigil-lcmtypes.jar}
LCM_JAR=${LCM_JAR:-/usr/share/java/lcm.jar}
missing=""
for c in java jar Xvfb xwininfo import tesseract lcm-logplayer; do
  command -v "$c" >/dev/null 2>&1 || missing="$missing $c"
done
for f in "$JAR" "$LCM_JAR" /usr/share/java/jchart2d.jar; do
  [ -f "$f" ] || missing="$missing $f"
done
if [ -n "$missing" ]; then
  if [ "${VIGIL_REQUIRE_NETNS:-0}" = 1 ]; then
    bad "missing:$missing (tools/scripts/bootstrap.sh spy installs them; make test-spy builds the jar)"
    finish
  fi
  echo "  SKIP: missing:$missing (tools/scripts/bootstrap.sh spy); the lcm-spy test did not run"
  exit 0
fi
if ! can_unshare; then
  echo "  SKIP: cannot create a network namespace (unshare -n); the lcm-spy test did not run"
  exit 0
fi
$SIM host_sim/scenarios/urban6.ini --out "$TMP" --quiet --no-baseline --no-gif --duration 300 ||
  bad "vigil-sim failed"
log=$TMP/urban6/vigil.lcmlog
# the table's first rows (the window is at 0,0 on a display without a
# window manager), grey, enlarged three times: what tesseract reads well
shot() { # shot JAR PNG
  SPY_IMPORT="-crop 910x120+0+0 -colorspace Gray -resize 300%" SPY_SCREENSHOT=$2 \
    tools/scripts/spy.sh "$1" log "$log" 50 2>"$TMP/spy.err" || { bad "spy.sh failed: $(cat "$TMP/spy.err")"; return 1; }
  tesseract "$2" "${2%.png}" --psm 6 >/dev/null 2>&1 || { bad "tesseract failed on $2"; return 1; }
  sed 's/^/    ocr: /' "${2%.png}.txt"
}
# ocr_rows FILE: the OCR lines without blanks, underscores and table rules,
# and with the "VI" of VIGIL restored where OCR read the row marker into it
# ("Ml GIL_CLOCK", "| VIGIL_RX_2")
ocr_rows() { tr -d ' _|' < "$1" | sed 's/^[^A-Za-z]*[A-Za-z]\{0,2\}GIL/VIGIL/'; }
# row CHANNEL TYPE FILE: a line of the table that starts with CHANNEL and
# TYPE (OCR reads frame_t as "frame t", "frame _t" or "fram et"; the
# numbers that follow do not count)
row() {
  want=$(printf '%s%s' "$1" "$2" | tr -d ' _')
  ocr_rows "$3" | grep -q "^$want"
}
if shot "$JAR" "$TMP/spy.png"; then
  row VIGIL_TX frame_t "$TMP/spy.txt" && ok "lcm-spy decoded VIGIL_TX as vigil.frame_t" ||
    bad "no 'VIGIL_TX frame_t' row in the screenshot"
  row VIGIL_POSE pose_t "$TMP/spy.txt" && ok "lcm-spy decoded VIGIL_POSE as vigil.pose_t" ||
    bad "no 'VIGIL_POSE pose_t' row in the screenshot"
  u=$(awk '$1 == "VIGIL_TX" { v = $NF; gsub(/[^0-9Oo]/, "", v); print v }' "$TMP/spy.txt")
  case $u in [0Oo]|[0Oo][0Oo]) ok "VIGIL_TX: 0 undecodable messages" ;; *) bad "VIGIL_TX: undecodable column reads '$u'" ;; esac
fi
# control: the same jar without frame_t
mkdir -p "$TMP/neg"
abs=$(cd "$(dirname "$JAR")" && pwd)/$(basename "$JAR")
(cd "$TMP/neg" && jar xf "$abs" && rm vigil/frame_t.class &&
  jar cf ../neg.jar vigil) || bad "control jar not made"
if shot "$TMP/neg.jar" "$TMP/neg.png"; then
  tr -d ' _' < "$TMP/neg.txt" | grep -q '^VIGILTX' && ok "control: VIGIL_TX is in the table" ||
    bad "control: no VIGIL_TX row (the OCR does not read the table)"
  row VIGIL_TX frame_t "$TMP/neg.txt" && bad "control: VIGIL_TX shown as frame_t without the type in the jar" ||
    ok "control: without frame_t in the jar, VIGIL_TX has no type"
  u=$(awk '$1 == "VIGIL_TX" { v = $NF; gsub(/[^0-9Oo]/, "", v); print v }' "$TMP/neg.txt")
  case $u in *[!0-9]*|'') bad "control: VIGIL_TX undecodable column reads '$u'" ;;
    *) check "$u > 100" "control: $u VIGIL_TX messages undecodable" ;; esac
  row VIGIL_POSE pose_t "$TMP/neg.txt" && ok "control: VIGIL_POSE still decoded as pose_t" ||
    bad "control: no 'VIGIL_POSE pose_t' row"
fi
# a distributed run (host_sim/scripts/netns.sh in the spy's namespace): the spy on
# the world -> nodes group sees the clock and the shards' frame batches
# (VIGIL_RX_<nonce> rows, rx_t: at least one must read, OCR can blur a
# digit of the 16)
SPY_IMPORT="-crop 910x200+0+0 -colorspace Gray -resize 300%" SPY_SCREENSHOT=$TMP/run.png \
  tools/scripts/spy.sh "$JAR" run "$BUILD/sim" tests/fixtures/sim/udpm6.ini "$TMP/run" 2>"$TMP/spy.err" ||
  bad "spy.sh run failed: $(cat "$TMP/spy.err")"
if tesseract "$TMP/run.png" "$TMP/run" --psm 6 >/dev/null 2>&1; then
  sed 's/^/    ocr: /' "$TMP/run.txt"
  # OCR may blur the channel's letters (read once as 'VIGI ie LOCK'): the
  # type column reading clock_t on a VIGI... row is what shows the decoding
  { row VIGIL_CLOCK clock_t "$TMP/run.txt" || ocr_rows "$TMP/run.txt" | grep -q '^VIGI.*clockt'; } &&
    ok "distributed run: VIGIL_CLOCK decoded as vigil.clock_t" ||
    bad "distributed run: no 'VIGIL_CLOCK clock_t' row"
  # the channel column cuts VIGIL_RX_<16 digits> short and OCR reads the
  # short type name poorly: a row of the channel with no undecodable message
  # (the zero alone in its cell, read as '0', 'O' or doubled as 'O0')
  n=$(awk '$1 ~ /^VIGIL_?RX/ { v = $NF; gsub(/[^0-9Oo]/, "", v); if (v ~ /^[0Oo][0Oo]?$/) k++ } END { print k + 0 }' "$TMP/run.txt")
  check "$n >= 1" "distributed run: $n VIGIL_RX_<nonce> channel(s) decoded (rx_t), none undecodable"
else
  bad "tesseract failed on the distributed run's screenshot"
fi
finish
