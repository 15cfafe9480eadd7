#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# The LCM event log of a run replays with lcm-logplayer into a second
# process (vigil-logcheck) that decodes every message with the generated
# types. udpm, so inside a private network namespace.
. tests/support/lib.sh
if ! can_unshare; then
  echo "  SKIP: cannot create a network namespace (unshare -n needs root or"
  echo "        user namespaces); the log replay test did not run"
  exit 0
fi
$SIM tests/fixtures/sim/udpm6.ini --out "$TMP" --duration 300 --quiet || bad "run failed"
log=$TMP/udpm6/vigil.lcmlog
n=$("$BUILD/sim/vigil-logcheck" --count "$log")
check "$n > 1000" "log holds $n events"
url='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
unshare -n sh -c '
  ip link set lo up && ip route add 224.0.0.0/4 dev lo || exit 1
  "$0" --lcm "$1" --expect "$2" --idle 10 > "$3/check.out" &
  pid=$!
  for i in 1 2 3 4 5 6 7 8 9 10; do grep -q ready "$3/check.out" && break; sleep 0.2; done
  lcm-logplayer -s 50 -l "$1" "$4" >/dev/null 2>&1
  wait $pid' "$BUILD/sim/vigil-logcheck" "$url" "$n" "$TMP" "$log"
rc=$?
cat "$TMP/check.out" | sed 's/^/    /'
if [ $rc -eq 0 ]; then ok "lcm-logplayer replay: all $n messages decoded by a second process"
else bad "replay incomplete or undecodable"; fi
finish
