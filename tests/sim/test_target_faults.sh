#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Faults with emulated UAVs (the flight image on qemu-system-arm):
#  - an emulator killed mid-run is that UAV's silent failure: the run
#    completes, the summary reports the loss and the team's convergence;
#  - reboots in a keyed team: the board is reset, its boot count in .noinit
#    RAM goes into its first sequence number and its teammates accept it
#    again; results byte-identical to the host run;
#  - bits flipped on the UART link: the image's framing refuses the frame,
#    the bridge sends it again; a reply flipped on its way back is refused
#    by the bridge, which asks again, and the image answers from its stored
#    reply without running the tick twice; the results do not change.
. tests/support/lib.sh
IMG=$BUILD/arm/uav.elf
[ -f "$IMG" ] || { bad "no flight image $IMG (make firmware)"; finish; }
T="--target-image $IMG"

echo "SIGKILL of UAV 2's emulator at 50 s, a new one at 250 s (tests/fixtures/sim/target4.ini, all emulated)"
"$SIM" tests/fixtures/sim/target4.ini --out "$TMP/kill" --duration 520 --no-log --quiet --target all \
  $T --target-fault kill:2@50 --target-fault restart:2@250 2>"$TMP/kill.err"
rc=$?
r=$TMP/kill/target4/results.txt
check "$rc == 0" "the run completed (exit $rc)"
[ -f "$r" ] || { bad "no results"; cat "$TMP/kill.err"; finish; }
grep -q "emulated UAV 2: the emulator was killed (signal 9).*UAV 2 lost" "$TMP/kill.err" &&
  ok "stderr: $(grep 'UAV 2 lost' "$TMP/kill.err" | cut -c1-100)" || bad "loss not reported on stderr"
check "$(value n_lost "$r") == 1" "one emulator lost: $(value n_lost "$r")"
check "$(value lost_2_t "$r") == 50" "UAV 2 lost at t = $(value lost_2_t "$r") s"
check "$(value lost_2_conv "$r") >= 0" "the team converged $(value lost_2_conv "$r") s after the loss"
grep -q "UAV 2 lost at t = 50.0 s: the team converged" "$TMP/kill/target4/summary.txt" &&
  ok "summary: $(grep 'UAV 2 lost' "$TMP/kill/target4/summary.txt" | sed 's/^ *//')" ||
  bad "summary does not report the loss and the convergence"
# the new emulator: a new process, the same PSRAM file, so boot count 1,
# seq0 = 1 << 20, and the keyed team takes its frames
check "$(value reboots "$r") == 1" "UAV 2 rejoined (reboots $(value reboots "$r"))"
check "$(awk '/^\[uav 2\]/ { u = 1; next } /^\[/ { u = 0 } u && /^boot = / { print $3 }' \
  "$TMP/kill/target4/target.txt") == 1" "the new emulator's image counted boot 1 (from its PSRAM)"
check "$(value rx_rej_replay "$r") == 0" "no frame refused as a replay: $(value rx_rej_replay "$r")"
check "$(value n_live_end "$r") == 4" "4 live UAVs at the end: $(value n_live_end "$r")"
grep -q "t = *250 s  join of UAV 2: converged after" "$TMP/kill/target4/summary.txt" &&
  ok "summary: $(grep 'join of UAV 2' "$TMP/kill/target4/summary.txt" | sed 's/^ *//')" ||
  bad "the team did not converge after UAV 2 rejoined"

echo "UAV 1's emulator hangs (SIGSTOP) at 10 s: lost after the timeout"
"$SIM" tests/fixtures/sim/target4.ini --out "$TMP/stop" --duration 30 --no-log --quiet --target 1 \
  $T --target-fault stop:1@10 2>"$TMP/stop.err"
check "$? == 0" "the run completed"
grep -q "emulated UAV 1: the emulator did not answer in 2000 ms.*UAV 1 lost" "$TMP/stop.err" &&
  ok "stderr: the emulator did not answer in 2000 ms" || bad "no timeout reported: $(cat "$TMP/stop.err")"
check "$(value lost_1_t "$TMP/stop/target4/results.txt") == 10" \
  "UAV 1 lost at t = $(value lost_1_t "$TMP/stop/target4/results.txt") s"

echo "reboots in a keyed team (tests/fixtures/sim/target4r.ini, UAVs 2 and 3 emulated)"
"$SIM" tests/fixtures/sim/target4r.ini --out "$TMP/rh" --quiet 2>"$TMP/rh.err" || bad "host run failed"
"$SIM" tests/fixtures/sim/target4r.ini --out "$TMP/rt" --quiet --target 2,3 $T 2>"$TMP/rt.err" ||
  bad "emulated run failed: $(cat "$TMP/rt.err")"
for f in tracks.csv timeseries.csv idleness.csv summary.txt results.txt vigil.lcmlog; do
  cmp -s "$TMP/rh/target4r/$f" "$TMP/rt/target4r/$f" && ok "$f byte-identical" ||
    bad "$f differs from the host run"
done
tt=$TMP/rt/target4r/target.txt
check "$(grep -c '^boot = 1' "$tt") == 2" "both emulated UAVs report boot count 1 after their reset"
r=$TMP/rt/target4r/results.txt
check "$(value reboots "$r") == 2" "two reboots: $(value reboots "$r")"
check "$(value rx_rej_replay "$r") == 0" "no frame refused as a replay: $(value rx_rej_replay "$r")"
check "$(value rx_rejected "$r") == 0" "no frame refused at all: $(value rx_rejected "$r")"
check "$(value n_live_end "$r") == 4" "4 live UAVs at the end: $(value n_live_end "$r")"
# the rebooted UAVs' frames after their rejoin: sent and accepted by teammates
after=$(awk -F';' '$1 >= 200 && ($2 == 2 || $2 == 3) && $3 == 1 { n++ } END { print n + 0 }' \
  "$TMP/rt/target4r/tracks.csv")
check "$after > 100" "UAVs 2 and 3 fly after their rejoin ($after track rows from 200 s)"

echo "bits flipped on the UART link (tests/fixtures/sim/target4.ini, 60 s, UAVs 1 and 3 emulated)"
"$SIM" tests/fixtures/sim/target4.ini --out "$TMP/fh" --duration 60 --quiet 2>/dev/null
"$SIM" tests/fixtures/sim/target4.ini --out "$TMP/ft" --duration 60 --quiet --target 1,3 $T \
  --target-fault flip:1@10 --target-fault flip:3@20 --target-fault flip:3@30 \
  --target-fault flipin:1@15 --target-fault flipin:3@25 2>"$TMP/ft.err" ||
  bad "run with flips failed: $(cat "$TMP/ft.err")"
for f in tracks.csv timeseries.csv idleness.csv summary.txt results.txt; do
  cmp -s "$TMP/fh/target4/$f" "$TMP/ft/target4/$f" && ok "$f byte-identical" ||
    bad "$f differs from the host run"
done
tt=$TMP/ft/target4/target.txt
u1=$(awk '/^\[uav 1\]/ { u = 1 } /^\[uav 3\]/ { u = 3 } /^link_refused_by_image/ { print u, $3 }' "$tt")
check "$(echo "$u1" | awk '$1 == 1 { print $2 }') == 1" "UAV 1's image refused 1 frame"
check "$(echo "$u1" | awk '$1 == 3 { print $2 }') == 2" "UAV 3's image refused 2 frames"
check "$(awk '/^bad_frames_from_image/ { s += $3 } END { print s }' "$tt") == 2" \
  "the bridge refused 2 replies"
check "$(awk '/^resent/ { s += $3 } END { print s }' "$tt") == 5" "the bridge sent 5 requests again"
check "$(grep -c '^image_ticks = 600$' "$tt") == 2" "each image ran each of the 600 ticks once"
finish
