#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Acceptance of `make sim SIM_SCENARIO=host_sim/scenarios/urban6-px4.ini`:
# every UAV reads the fence before take-off, enters OFFBOARD; the UAV the
# pilot takes over leaves the patrol while its neighbours cover its segment,
# and rejoins once the pilot gives OFFBOARD back; the summary compares
# coverage, idleness and convergence with the ideal run. The same seed gives
# the same bytes, another seed other bytes (the noise is drawn). The
# [autopilot] keys and events are refused with a clear error when they
# cannot be meant.
. tests/support/lib.sh
SC=host_sim/scenarios/urban6-px4.ini
FAST="--no-log --no-gif --no-replay --no-baseline --quiet"
$SIM $SC --out "$TMP/a" $FAST > /dev/null || bad "vigil-sim failed"
$SIM $SC --out "$TMP/b" $FAST > /dev/null || bad "vigil-sim failed (second run)"
d=$TMP/a/urban6-px4
r=$d/results.txt
n=$(value n_uav "$r")
check "$(value ap_kind "$r") == 2" "kind = px4"
check "$(value ap_fence_ok "$r") == $n && $(value ap_fence_items "$r") == 28" \
  "the fence (4 + 6 x 4 items) read by all $n UAVs"
# each UAV enters OFFBOARD once at the start, UAV 2 once more after the takeover
check "$(value ap_entries "$r") == $n + 1" "$(value ap_entries "$r") OFFBOARD entries"
check "$(value ap_rx_refused "$r") == 0" "no frame refused on either side of a link"
t=$(value ap_out_2_0_t "$r"); back=$(value ap_out_2_0_back "$r"); full=$(value ap_out_2_0_full "$r")
check "${t:-0} >= 2500 && ${t:-0} < 2502" "UAV 2 left when the pilot took it (t = $t s)"
check "${back:-0} >= 3400 && ${back:-0} < 3402" "UAV 2 rejoined when OFFBOARD came back (t = $back s)"
check "${full:-0} > $t && ${full:-0} < $back" "its neighbours covered its segment from t = $full s"
grep -q "UAV 2: its autopilot took control at t = $t s" "$d/summary.txt" || bad "the summary names the takeover"
grep -q "covered its segment from t = $full s" "$d/summary.txt" || bad "the summary names who covered"
# the leave and the rejoin are disturbances of the team, and it converged after the leave
k=$(grep -c "^conv_[0-9]*_kind = 6$" "$r")
check "$k == 1" "one disturbance is the takeover's leave"
i=$(sed -n 's/^conv_\([0-9]*\)_kind = 6$/\1/p' "$r")
check "$(value conv_${i}_t "$r") == $t && $(value conv_${i} "$r") >= 0" \
  "the team converged $(value conv_${i} "$r") s after the leave"
grep -q "^Against the ideal run" "$d/summary.txt" || bad "the summary compares with the ideal run"
for key in ap_coverage ideal_coverage ideal_hmax_peak ideal_hmax_avg ideal_conv_0; do
  [ -n "$(value $key "$r")" ] || bad "results.txt has $key"
done
check "$(value ap_coverage "$r") > 0.99" "coverage $(value ap_coverage "$r") of the free cells"
# the dynamics change the flight: not the ideal run's idleness
check "$(value coop_hmax_avg "$r") != $(value ideal_hmax_avg "$r")" \
  "idleness $(value coop_hmax_avg "$r") s against the ideal's $(value ideal_hmax_avg "$r") s"
for f in summary.txt results.txt tracks.csv events.csv idleness.csv; do
  cmp -s "$d/$f" "$TMP/b/urban6-px4/$f" || bad "$f differs between two runs of the same seed"
done
$SIM $SC --out "$TMP/c" $FAST --seed 2 --duration 300 > /dev/null || bad "vigil-sim --seed 2 failed"
$SIM $SC --out "$TMP/e" $FAST --seed 3 --duration 300 > /dev/null || bad "vigil-sim --seed 3 failed"
cmp -s "$TMP/c/urban6-px4/tracks.csv" "$TMP/e/urban6-px4/tracks.csv" &&
  bad "two seeds flew the same tracks (the noise is not drawn from the seed)"
ok "same seed, same bytes; another seed, other tracks"

# an autopilot reboot: silent 10 s; the companion loses its heartbeat after
# 3 s (the agent leaves), asks for the streams again when it hears it, and
# the agent rejoins once OFFBOARD is back
sed 's/^name = urban6-px4/name = reboot/' $SC > "$TMP/reboot.ini"
printf '[event]\nat = 500\nkind = autopilot_reboot\nuav = 4\nfor = 10\n' >> "$TMP/reboot.ini"
$SIM "$TMP/reboot.ini" --out "$TMP/r" $FAST --duration 900 > /dev/null || bad "the reboot run failed"
r=$TMP/r/reboot/results.txt
t=$(value ap_out_4_0_t "$r"); back=$(value ap_out_4_0_back "$r")
check "${t:-0} >= 502 && ${t:-0} <= 503.1" "UAV 4 left 3 s after its autopilot's last heartbeat (t = $t s)"
check "${back:-0} >= 511 && ${back:-0} <= 514" "and rejoined after the reboot (t = $back s)"
check "$(value ap_stale_steps "$r") > 0 && $(value ap_held "$r") > 0" \
  "$(value ap_stale_steps "$r") steps on a stale position, $(value ap_held "$r") setpoints held"
check "$(value ap_entries "$r") == 6" "OFFBOARD entered again after the reboot (5 UAVs fly by 900 s)"
grep -q "1 autopilot reboots, 1 heartbeat losses" "$TMP/r/reboot/summary.txt" ||
  bad "the summary counts the reboot and the heartbeat loss"

# a UAV out of the patrol can still fail; it is not back then
sed 's/^name = urban6-px4/name = failout/' $SC > "$TMP/failout.ini"
printf '[event]\nat = 2700\nkind = fail\nuav = 2\n' >> "$TMP/failout.ini"
$SIM "$TMP/failout.ini" --out "$TMP/fo" $FAST --duration 3600 > /dev/null || bad "a fail while out failed the run"
r=$TMP/fo/failout/results.txt
check "$(value ap_out_2_0_t "$r") == 2500 && $(grep -c '^ap_out_2_0_back' "$r") == 0" \
  "UAV 2 failed while out: not back by the end"

# ardupilot: GUIDED at once, no stream rule (UAV 6's too, on the ground
# before its take-off)
$SIM $SC --out "$TMP/ap" $FAST --duration 300 --set autopilot.kind=ardupilot > /dev/null ||
  bad "kind = ardupilot failed"
r=$TMP/ap/urban6-px4/results.txt
check "$(value ap_kind "$r") == 3 && $(value ap_entries "$r") == 6 && $(value ap_leaves "$r") == 0" \
  "ardupilot: 6 GUIDED entries, no leave in 300 s"

# ideal: no comparison with itself; every UAV in OFFBOARD before take-off
sed -n '1,/^\[event\]/p' host_sim/scenarios/urban6.ini | sed '$d' > "$TMP/ideal.ini"
printf '[autopilot]\nkind = ideal\n' >> "$TMP/ideal.ini"
$SIM "$TMP/ideal.ini" --out "$TMP/id" $FAST --duration 300 > /dev/null || bad "kind = ideal failed"
r=$TMP/id/urban6/results.txt
check "$(value ap_kind "$r") == 1 && $(value ap_entries "$r") == 6 && $(value ap_stale_steps "$r") == 0" \
  "ideal: 6 OFFBOARD entries, never a stale position"
grep -q "^Against the ideal run" "$TMP/id/urban6/summary.txt" && bad "ideal compared with itself"
[ -z "$(value ideal_coverage "$r")" ] || bad "ideal has no ideal_* keys"

# kind = ideal refuses the dynamics keys (the scenario's first is accel)
$SIM $SC --out "$TMP/i" $FAST --set autopilot.kind=ideal --set autopilot.gps_sigma=0 \
  > "$TMP/ideal.err" 2>&1 && bad "kind = ideal with a dynamics key accepted"
grep -q "\[autopilot\] accel: kind = ideal has no dynamics" "$TMP/ideal.err" ||
  bad "kind = ideal with gps_sigma: $(cat "$TMP/ideal.err")"

# errors: file, line, section, key
err() { # err NAME EXPECTED: the scenario $TMP/NAME.ini is refused with EXPECTED
  if $SIM "$TMP/$1.ini" --out "$TMP/x" $FAST > "$TMP/$1.out" 2>&1; then
    bad "$1: accepted"
  elif grep -qF "$2" "$TMP/$1.out"; then ok "$1: $2"
  else bad "$1: $(cat "$TMP/$1.out") (wanted: $2)"; fi
}
base() { sed -n '1,/^\[event\]/p' host_sim/scenarios/urban6.ini | sed '$d'; }
base > "$TMP/nokind.ini"; printf '[autopilot]\ngust = 0.1\n' >> "$TMP/nokind.ini"
err nokind "[autopilot] kind: missing"
base > "$TMP/badkind.ini"; printf '[autopilot]\nkind = betaflight\n' >> "$TMP/badkind.ini"
err badkind "[autopilot] kind:"
base > "$TMP/noap.ini"; printf '[event]\nat = 10\nkind = takeover\nuav = 2\nfor = 5\n' >> "$TMP/noap.ini"
err noap "[event] kind: takeover needs an [autopilot] section"
base > "$TMP/nofor.ini"; printf '[autopilot]\nkind = px4\n[event]\nat = 10\nkind = takeover\nuav = 2\n' >> "$TMP/nofor.ini"
err nofor "[event] for: missing"
base > "$TMP/forleave.ini"; printf '[event]\nat = 10\nkind = leave\nuav = 2\nfor = 5\n' >> "$TMP/forleave.ini"
err forleave "[event] for: only for takeover and autopilot_reboot"
base | sed 's/^path = plan/path = perimeter/; s/^s = .*/s = 10/' > "$TMP/perim.ini"; printf '[autopilot]\nkind = ideal\n' >> "$TMP/perim.ini"
err perim "needs [area] path = plan"
base > "$TMP/wind.ini"; printf '[autopilot]\nkind = px4\nwind = 1\n' >> "$TMP/wind.ini"
err wind "[autopilot] wind: expected 2 numbers"
finish
