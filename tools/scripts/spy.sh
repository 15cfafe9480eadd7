#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tools/scripts/spy.sh JAR log LOGFILE [SPEED]
# tools/scripts/spy.sh JAR run BINDIR SCENARIO OUTDIR
#
# lcm-spy with the Vigil types (JAR: lcm-gen -j of host_sim/lcmtypes, built
# by make spy) on multicast traffic inside a private network namespace
# (loopback only, as host_sim/scripts/netns.sh: udpm never reaches a real
# interface):
#   log   lcm-logplayer replays LOGFILE (a run's vigil.lcmlog) at SPEED
#         times real time (default 1): VIGIL_TX (frame_t), VIGIL_POSE,
#         VIGIL_EVENT
#   run   a distributed run (host_sim/scripts/netns.sh: vigil-node shards);
#         the spy listens on the world -> nodes group: VIGIL_CLOCK
#         (clock_t), VIGIL_RX_<nonce> (rx_t, a shard's frames of a tick)
# The spy needs an X display: $DISPLAY, a local one (its Unix socket
# is reachable from the namespace; a display forwarded over
# TCP is not). It runs until its window is closed.
#
# Headless (SPY_SCREENSHOT=FILE.png): a private Xvfb display, the replay or
# run, then a screenshot of the whole screen in FILE.png, and the spy is
# stopped (SPY_IMPORT: more options of ImageMagick's import).
# Not root: the namespace comes with a user namespace (unshare -rn).
set -eu
jar=${1:?usage: spy.sh JAR log LOGFILE [SPEED] | spy.sh JAR run BINDIR SCENARIO OUTDIR}
mode=${2:?mode: log or run}
shift 2
url=${VIGIL_LCM_URL:-udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304}
LCM_JAR=${LCM_JAR:-/usr/share/java/lcm.jar}
JCHART_JAR=${JCHART_JAR:-/usr/share/java/jchart2d.jar}
for f in "$jar" "$LCM_JAR" "$JCHART_JAR"; do
  [ -f "$f" ] || { echo "spy.sh: $f: missing (make spy builds the types; tools/scripts/bootstrap.sh spy installs the rest)" >&2; exit 1; }
done
case $mode in
  log) [ -f "${1:-}" ] || { echo "spy.sh: log file '${1:-}' not found (make sim writes out/<scenario>/vigil.lcmlog)" >&2; exit 1; } ;;
  run) [ $# -eq 3 ] || { echo "usage: spy.sh JAR run BINDIR SCENARIO OUTDIR" >&2; exit 2; } ;;
  *) echo "spy.sh: unknown mode '$mode' (log, run)" >&2; exit 2 ;;
esac
if [ "${VIGIL_IN_NETNS:-}" != 1 ]; then
  how=-n
  [ "$(id -u)" -eq 0 ] || how=-rn
  exec unshare $how env VIGIL_IN_NETNS=1 sh -c \
    'ip link set lo up && ip route add 224.0.0.0/4 dev lo && exec "$0" "$@"' \
    "$0" "$jar" "$mode" "$@"
fi

xvfb=
spy=
jlog=
# Stopped and waited for: an Xvfb still exiting when the next one starts
# removes the new one's lock and socket files on its way out.
cleanup() {
  set +e
  [ -n "$jlog" ] && rm -f "$jlog"
  if [ -n "$spy" ]; then kill "$spy" 2>/dev/null; wait "$spy" 2>/dev/null; fi
  if [ -n "$xvfb" ]; then kill "$xvfb" 2>/dev/null; wait "$xvfb" 2>/dev/null; fi
}
trap cleanup EXIT INT TERM
shot=${SPY_SCREENSHOT:-}
if [ -n "$shot" ]; then
  # a display nobody uses: Xvfb picks it and writes its number on fd 3
  dfile=$(mktemp "${TMPDIR:-/tmp}/vigil-spy-display.XXXXXX")
  Xvfb -displayfd 3 -screen 0 1280x720x24 -nolisten tcp 3>"$dfile" 2>/dev/null &
  xvfb=$!
  i=0
  while [ ! -s "$dfile" ]; do
    i=$((i + 1))
    [ $i -le 100 ] || { echo "spy.sh: Xvfb did not start" >&2; rm -f "$dfile"; exit 1; }
    sleep 0.1
  done
  DISPLAY=:$(cat "$dfile")
  rm -f "$dfile"
  export DISPLAY
fi
[ -n "${DISPLAY:-}" ] || { echo "spy.sh: no X display (DISPLAY unset); SPY_SCREENSHOT=FILE.png runs headless" >&2; exit 1; }
# Debian's lcm-spy script passes -Xincgc, which Java 17 refuses: start the
# same class directly, with the Vigil types on the class path (the spy
# finds every LCM type there by its fingerprint).
jlog=$(mktemp "${TMPDIR:-/tmp}/vigil-spy-java.XXXXXX")
java -Djava.net.preferIPv4Stack=true -Xmx256m -cp "$LCM_JAR:$JCHART_JAR:$jar" \
  lcm.spy.Spy -l "$url" >"$jlog" 2>&1 &
spy=$!
# the spy listens once its window is up
i=0
until timeout 5 xwininfo -root -tree 2>/dev/null | grep -q '"LCM Spy'; do
  i=$((i + 1))
  if ! kill -0 "$spy" 2>/dev/null; then
    echo "spy.sh: lcm-spy exited (display $DISPLAY):" >&2
    tail -5 "$jlog" >&2
    exit 1
  fi
  [ $i -le 300 ] || { echo "spy.sh: no lcm-spy window after 30 s" >&2; exit 1; }
  sleep 0.1
done
rc=0
if [ "$mode" = log ]; then
  lcm-logplayer -s "${2:-1}" -l "$url" "$1" >/dev/null 2>&1 || rc=$?
else
  "$(dirname "$0")/../../host_sim/scripts/netns.sh" "$1" "$2" "$3" --quiet || rc=$?
fi
if [ -n "$shot" ]; then
  sleep 1.5 # the spy's table refreshes about every second
  # SPY_IMPORT: more ImageMagick import options (the test crops, greys and
  # enlarges the table for OCR)
  # shellcheck disable=SC2086
  import -window root ${SPY_IMPORT:-} "$shot" || rc=1
  exit $rc
fi
[ $rc -eq 0 ] || echo "spy.sh: the $mode ended with status $rc; the spy stays open" >&2
wait "$spy" || true
spy=
exit $rc
