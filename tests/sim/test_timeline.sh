#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Event timelines: any sequence of join, leave, fail and rejoin per UAV;
# impossible sequences refused naming their line; disturbances of one tick
# merged; the convergence threshold relative to the expected segment L / N.
# So a join stays an event (UAV 2 absent from 0 to 1600 s), events aimed
# at a UAV not flying are kept, two disturbances of one tick are one and it
# converges, and one failure among 30 UAVs is not "converged after 0 s".
. tests/support/lib.sh
tr() { awk -F';' -v t="$2" -v id="$3" '$1 == t && $2 == id { print $3 }' "$1"; }

echo "leave then rejoin, fail then rejoin (keyed team)"
$SIM tests/fixtures/sim/rejoin.ini --out "$TMP" --quiet --no-log || bad "vigil-sim failed"
r=$TMP/rejoin/results.txt
t=$TMP/rejoin/tracks.csv
check "$(tr "$t" 400.0 2) == 1" "UAV 2 flies before its leave (t = 400 s)"
check "$(tr "$t" 1000.0 2) == 0 && $(tr "$t" 1400.0 3) == 0" "UAV 2 away after its leave, UAV 3 down after its failure"
check "$(tr "$t" 1800.0 2) == 1 && $(tr "$t" 2200.0 3) == 1" "both fly again after their joins"
check "$(value reboots "$r") == 2" "two reboots (boot count persisted): $(value reboots "$r")"
check "$(value conv_3_kind "$r") == 1 && $(value conv_3 "$r") >= 0" "team recovers after the rejoin of UAV 2: $(value conv_3 "$r") s"
check "$(value conv_4_kind "$r") == 1 && $(value conv_4 "$r") >= 0" "team recovers after the rejoin of UAV 3: $(value conv_4 "$r") s"
check "$(value rx_rej_replay "$r") == 0" "rebooted UAVs' frames accepted by keyed peers (seq0 = boot << 20): $(value rx_rej_replay "$r") replay rejections"
check "$(value n_live_end "$r") == 4" "4 live UAVs at the end"

echo "two disturbances in one tick"
$SIM tests/fixtures/sim/sametick.ini --out "$TMP" --quiet --no-log || bad "vigil-sim failed"
r=$TMP/sametick/results.txt
check "$(value n_conv "$r") == 2" "one disturbance for the failure and the leave of the same tick"
check "$(value conv_1 "$r") >= 0" "it converged: $(value conv_1 "$r") s"
grep -q "silent failure of UAV 2 + 1 more: converged" "$TMP/sametick/summary.txt" &&
  ok "summary names it" || bad "summary line missing"

echo "30 UAVs, one silent failure: the gap of one segment is seen"
$SIM tests/fixtures/sim/fail30.ini --out "$TMP" --quiet --no-log || bad "vigil-sim failed"
r=$TMP/fail30/results.txt
check "$(value conv_1_kind "$r") == 2 && $(value conv_1 "$r") > 60" "not converged at once after the failure: $(value conv_1 "$r") s"

echo "impossible timelines are refused, naming the line"
base='[world]
name = tl
duration = 100
[area]
rect = 0 0 30 20
path = perimeter
[uav]
id = 1
vmax = 0.3
[uav]
id = 2
vmax = 0.3
s = 40'
expect() { # expect NAME MESSAGE: $TMP/NAME.ini is refused with MESSAGE
  msg=$($SIM "$TMP/$1.ini" --out "$TMP/o" --quiet --no-log 2>&1) && { bad "$1: accepted"; return; }
  if [ "$msg" = "vigil-sim: $TMP/$1.ini:$2" ]; then ok "$1: $2"; else bad "$1: got '$msg'"; fi
}
printf '%s\njoin = 30\n[event]\nat = 10\nkind = fail\nuav = 2\n' "$base" > "$TMP/failfirst.ini"
expect failfirst "15: [event] kind: fail of UAV 2 at 10 s: it is not flying (it has not joined yet, line 10)"
printf '%s\n[event]\nat = 10\nkind = join\nuav = 1\n[event]\nat = 20\nkind = join\nuav = 1\n' "$base" > "$TMP/twojoins.ini"
expect twojoins "18: [event] kind: join of UAV 1 at 20 s: it is already flying (since line 14)"
printf '%s\n[event]\nat = 10\nkind = fail\nuav = 1\n[event]\nat = 20\nkind = leave\nuav = 1\n' "$base" > "$TMP/leavefailed.ini"
expect leavefailed "18: [event] kind: leave of UAV 1 at 20 s: it is not flying (it failed, line 14)"
printf '%s\n[event]\nat = 50\nkind = speed\nspeed = 1\nuav = 1\n[event]\nat = 20\nkind = leave\nuav = 1\n' "$base" > "$TMP/speedleft.ini"
expect speedleft "14: [event] kind: speed of UAV 1 at 50 s: it is not flying (it left, line 19)"
printf '%s\n[event]\nat = 10\nkind = fail\nuav = 1\n[event]\nat = 10.04\nkind = fail\nuav = 1\n' "$base" > "$TMP/twofails.ini"
expect twofails "18: [event] kind: fail of UAV 1 at 10.04 s: it is not flying (it failed, line 14)"
printf '%s\njoin = 30\n[event]\nat = 10\nkind = join\nuav = 2\n' "$base" > "$TMP/joinbefore.ini"
expect joinbefore "15: [event] kind: join of UAV 2 at 10 s: before its first join (join = 30 at line 10)"

echo "a join while the UAV is still landing after its leave reboots it"
printf '%s\n[event]\nat = 20\nkind = leave\nuav = 1\n[event]\nat = 20.1\nkind = join\nuav = 1\n' "$base" > "$TMP/landing.ini"
$SIM "$TMP/landing.ini" --out "$TMP" --quiet --no-log || bad "vigil-sim failed (join while landing)"
check "$(value reboots "$TMP/tl/results.txt") == 1 && $(value n_live_end "$TMP/tl/results.txt") == 2" \
  "rebooted once, both flying at the end"
finish
