#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Say what is known: a value that does not exist is said in words in the
# summary and left out of results.txt (docs/outputs.md), never printed as a
# sentinel (-1, 0 of nothing, node -1, inf). A run shorter than a second
# reports its real length. What cannot be meant is refused before the run:
# --target with an image that does not exist, a --duration that ends before
# the warm-up.
. tests/support/lib.sh
OUT=$TMP/out
FAST="--no-log --no-gif --no-replay"
# sentinels FILE: the results.txt lines whose value is a sentinel
sentinels() { grep -E ' = (-1(\.0+)?|-?inf|-?nan)$' "$1" || true; }

# 0.5 s of urban6: nothing is detected, no node is visited twice, the
# idleness window (from the warm-up on) holds no sample
st=0
"$SIM" host_sim/scenarios/urban6.ini --out "$OUT" --duration 0.5 $FAST > "$TMP/sum" 2>&1 || st=$?
r=$OUT/urban6/results.txt
check "$st == 0" "a 0.5 s run succeeds ($st)"
grep -q '0\.5 s of simulated time' "$TMP/sum" && ok "it reports 0.5 s of simulated time" ||
  bad "length not reported: $(head -1 "$TMP/sum")"
[ -z "$(sentinels "$r")" ] && ok "results.txt holds no sentinel value" ||
  bad "sentinels in results.txt: $(sentinels "$r" | head -5 | tr '\n' ' ')"
if grep -qE 'at -1\.0 s|node -1\)|= inf s|worst avg 0\.0 s' "$TMP/sum"; then
  bad "the summary prints a sentinel: $(grep -E 'at -1\.0 s|node -1\)|= inf s|worst avg 0\.0 s' "$TMP/sum" | head -2)"
else
  ok "the summary prints no sentinel"
fi
grep -q 'never detected' "$TMP/sum" && ok "the intruder: never detected" || bad "no 'never detected'"
grep -q 'non-cooperative: never detected' "$TMP/sum" && ok "the baseline: never detected" ||
  bad "the baseline's detection not said in words"
grep -q 'per node: no interval' "$TMP/sum" && ok "node idleness: no interval" ||
  bad "node idleness without an interval not said in words"
for k in intruder_1_detect intruder_1_all node_worst node_worst_avg node_gavg coop_hmax_peak \
         ratio_hmax_peak coop_iv_avg conv_0; do
  grep -q "^$k = " "$r" && bad "$k is written though it does not exist: $(value "$k" "$r")"
done
for k in intruder_1_bound node_count node_intervals coop_idle_no_sample conv_0_t n_conv; do
  grep -q "^$k = " "$r" || bad "$k (which exists) is missing"
done
check "$(value node_intervals "$r") == 0" "node_intervals = 0 is a count, written"

# responders, none of whose events happens in 0.5 s
"$SIM" host_sim/scenarios/urban6-respond.ini --out "$OUT" --duration 0.5 --quiet $FAST \
  2> "$TMP/err" || bad "urban6-respond, 0.5 s: failed: $(head -c 200 "$TMP/err")"
rr=$OUT/urban6-respond/results.txt
[ -s "$rr" ] && [ -z "$(sentinels "$rr")" ] && ok "urban6-respond, 0.5 s: no sentinel value" ||
  bad "urban6-respond, 0.5 s: sentinels: $(sentinels "$rr" | head -5 | tr '\n' ' ')"
grep -q '^respond_1_bound = ' "$rr" && ! grep -q '^respond_1_resolve' "$rr" &&
  ok "urban6-respond, 0.5 s: respond_1_resolve left out, respond_1_bound written" ||
  bad "urban6-respond, 0.5 s: respond_1 keys wrong"

# the same run long enough: the values exist and are written
"$SIM" host_sim/scenarios/urban6.ini --out "$OUT" --duration 3000 --quiet $FAST 2> "$TMP/err" ||
  bad "a 3000 s run failed: $(head -c 200 "$TMP/err")"
[ -z "$(sentinels "$r")" ] && ok "3000 s: results.txt holds no sentinel value" ||
  bad "3000 s: sentinels: $(sentinels "$r" | head -5 | tr '\n' ' ')"
for k in node_worst node_gavg coop_hmax_peak ratio_hmax_peak conv_0; do
  grep -q "^$k = " "$r" || bad "3000 s: $k missing"
done
check "$(value node_worst_avg "$r") > 0" "3000 s: node_worst_avg = $(value node_worst_avg "$r")"

# refused before the run: --target with no image, --duration before the warm-up
mkdir -p "$OUT/urban6" && echo keep > "$OUT/urban6/keep"
for img in /nonexistent.elf "$TMP/sum"; do
  st=0
  "$SIM" host_sim/scenarios/urban6.ini --out "$OUT" --target all --target-image "$img" \
    --duration 60 $FAST > /dev/null 2> "$TMP/err" || st=$?
  if [ "$st" -ne 0 ] && grep -q "flight image $img" "$TMP/err" && grep -q 'make sim-target' "$TMP/err"; then
    ok "--target-image $img: exit $st, $(head -c 120 "$TMP/err")"
  else
    bad "--target-image $img: exit $st, $(head -c 300 "$TMP/err")"
  fi
done
st=0
"$SIM" host_sim/scenarios/urban6.ini --out "$OUT" --target all --qemu /nonexistent-qemu \
  --target-image "$(command -v sh)" $FAST > /dev/null 2> "$TMP/err" || st=$?
check "$st != 0" "--qemu that does not exist is refused ($st)"
w=$TMP/warm.ini
sed 's/^\[metrics\]$/[metrics]\nwarmup = 60/' tests/fixtures/scenarios/bad/warmup_after_end.ini |
  grep -v '^warmup = 150' > "$w"
grep -q '^warmup = 60' "$w" || bad "the warm-up fixture was not rewritten"
st=0
"$SIM" "$w" --out "$OUT" --duration 50 $FAST > /dev/null 2> "$TMP/err" || st=$?
if [ "$st" -ne 0 ] && grep -q 'not after \[metrics\] warmup' "$TMP/err"; then
  ok "--duration 50 before warmup = 60: refused ($(head -c 100 "$TMP/err"))"
else
  bad "--duration 50 before warmup = 60: exit $st, $(head -c 200 "$TMP/err")"
fi
[ -f "$OUT/urban6/keep" ] && ok "the refused runs left the previous outputs" || bad "outputs changed"
finish
