#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tools/bench/check-grid-table.sh GRID_TABLE - the short form of make
# grid-table (make check-grid-table, part of make test): the committed maps'
# SHA-256, then three small maps x M 1..16 x D 1, 2 x every chooser x 2 seeds
# run four ways that must give the same CSV byte for byte: in one call; in
# slices of 37 rows; killed (SIGKILL) mid-run, a half-written line appended,
# then continued; and again on the finished file (nothing to run). Then the
# summary's arithmetic recomputed from the CSV, the bound checked against
# every row and, on the open 8 x 8 map where BFS distance is Manhattan
# distance, recomputed from the starts; one row rerun by its own command.
set -u
T=${1:?usage: check-grid-table.sh GRID_TABLE}
fails=0
ok() { echo "  ok: $*"; }
bad() { echo "  FAIL: $*"; fails=$((fails + 1)); }
TMP=$(mktemp -d "${TMPDIR:-/tmp}/vigil-gtab.XXXXXX")
trap 'rm -rf "$TMP"' EXIT INT TERM

if (cd tools/bench/maps && sha256sum --quiet -c SHA256SUMS); then
  ok "tools/bench/maps: $(wc -l < tools/bench/maps/SHA256SUMS) maps match SHA256SUMS"
else
  bad "tools/bench/maps: a map differs from SHA256SUMS"
fi
n_maps=$(ls tools/bench/maps/*.map | wc -l)
[ "$n_maps" -eq "$(wc -l < tools/bench/maps/SHA256SUMS)" ] ||
  bad "tools/bench/maps: $n_maps maps but $(wc -l < tools/bench/maps/SHA256SUMS) checksums"

M=$TMP/maps
mkdir -p "$M"
cp tools/bench/maps/empty-8-8.map tools/bench/maps/empty-16-16.map tools/bench/maps/maze-32-32-2.map "$M/"
run() { "$T" table -s 2 "$@" >>"$TMP/log" 2>&1; }
run -j 2 "$M" "$TMP/a" || bad "one call failed: $(tail -3 "$TMP/log")"
A=$TMP/a/grid-table.csv
rows=$(($(wc -l < "$A") - 1))
nalg=$("$T" choosers | wc -l)
want=$((3 * 5 * 2 * nalg * 2))
[ "$rows" -eq "$want" ] && ok "one call: $rows rows (3 maps x 5 M x 2 D x $nalg choosers x 2 seeds)" ||
  bad "one call: $rows rows, expected $want"

: >"$TMP/log"
i=0
while [ $i -lt 40 ]; do
  run -j 2 -n 37 "$M" "$TMP/b" || { bad "a slice failed"; break; }
  grep -q "grid-table: complete" "$TMP/log" && break
  i=$((i + 1))
done
cmp -s "$A" "$TMP/b/grid-table.csv" && ok "in slices of 37 rows ($((i + 1)) calls): the same CSV" ||
  bad "in slices: the CSV differs"

: >"$TMP/log"
"$T" table -s 2 -j 1 "$M" "$TMP/c" >"$TMP/log" 2>&1 &
pid=$!
C=$TMP/c/grid-table.csv
k=0
while [ $k -lt 2000 ] && [ "$(cat "$C" 2>/dev/null | wc -l)" -lt 40 ]; do sleep 0.01; k=$((k + 1)); done
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
got=$(($(wc -l < "$C") - 1))
[ "$got" -lt "$rows" ] && ok "killed after $got of $rows rows" || bad "the run ended before the kill ($got rows)"
printf 'maze-32-32-2,32x32,666,4,1,N' >>"$C"
run -j 2 "$M" "$TMP/c" || bad "the continued run failed"
grep -q "dropped a half-written last line" "$TMP/log" && ok "the half-written line was found and dropped" ||
  bad "the half-written line went unnoticed"
cmp -s "$A" "$C" && ok "killed, cut and continued: the same CSV" || bad "killed and continued: the CSV differs"
cp "$A" "$TMP/a.csv"
: >"$TMP/log"
run -j 2 "$M" "$TMP/a"
grep -q "0 to run" "$TMP/log" && cmp -s "$A" "$TMP/a.csv" && ok "a finished table: nothing runs, the file unchanged" ||
  bad "a finished table was run again or changed"
sed '5s/,/;/' "$A" > "$TMP/bad.csv" && mkdir -p "$TMP/d" && cp "$TMP/bad.csv" "$TMP/d/grid-table.csv"
if run -j 1 "$M" "$TMP/d"; then bad "a broken line inside the CSV was accepted"; else
  grep -q "line 5 is not a row" "$TMP/log" && ok "a broken line inside the CSV: refused, named" || bad "no message for a broken line"; fi

# the summary from the CSV: n, mean and 95 % interval (t = 12.706, n = 2)
awk -F, 'NR == FNR { if (FNR > 1) { k = $1 FS $4 FS $5 FS $6; n[k]++; s[k] += $8; q[k] += $8 * $8
                     r = $8 / $10; rs[k] += r; rq[k] += r * r; c[k] += $13 == 1 }; next }
  FNR == 1 { next }
  { k = $1 FS $4 FS $5 FS $6; groups++
    if (!(k in n)) { print "no rows for " k; bad++; next }
    m = s[k] / n[k]; h = 12.706 * sqrt((q[k] - s[k] * s[k] / n[k]) / (n[k] - 1)) / sqrt(n[k])
    rm = rs[k] / n[k]; rv = (rq[k] - rs[k] * rs[k] / n[k]) / (n[k] - 1); rh = 12.706 * sqrt(rv > 0 ? rv : 0) / sqrt(n[k])
    if ($7 != n[k] || $8 != c[k] || (m - $11)^2 > 1e-4 || (h - $12)^2 > 1e-4 || (rm - $13)^2 > 1e-8 ||
        (rh - $14)^2 > 1e-8) { print "summary " k ": " $0 " vs n " n[k] " mean " m " ci " h " ratio " rm " ci " rh; bad++ } }
  END { print groups " groups checked"; exit bad > 0 }' "$A" "$TMP/a/grid-table-summary.csv" > "$TMP/sum.txt" &&
  ok "summary: $(tail -1 "$TMP/sum.txt"), n, mean and 95 % interval as recomputed" ||
  bad "summary arithmetic: $(head -3 "$TMP/sum.txt")"

# the bound: never above a covered row's max l_i, never below the count bound
awk -F, 'NR > 1 && $13 == 1 { n++; F = $3; need = F * $5 - $4; cb = int((need + $4 - 1) / $4)
  if ($10 > $8 || $10 < cb) { print "row " NR ": " $0; bad++ } }
  END { print n " rows"; exit bad > 0 }' "$A" > "$TMP/lb.txt" &&
  ok "LB <= max l_i and LB >= ceil((F D - M) / M) on $(tail -1 "$TMP/lb.txt")" || bad "bound: $(head -3 "$TMP/lb.txt")"

# on the open 8 x 8 map, the bound from the starts with Manhattan distances
lbok=0
for mdseed in "1 1 1" "4 2 2" "16 1 1" "16 2 2" "2 1 2"; do
  set -- $mdseed
  "$T" row "$M/empty-8-8.map" "$1" "$2" FRONT "$3" > "$TMP/row.out" 2> "$TMP/row.err" || { bad "row failed"; continue; }
  line=$(tail -1 "$TMP/row.out")
  grep -qxF "$line" "$A" || bad "row $mdseed: not the table's row: $line"
  lb=$(echo "$line" | cut -d, -f10)
  exp=$(sed -n 's/^starts (x,y)://p' "$TMP/row.err" | tr -d '()' | awk -v M="$1" -v D="$2" '
    { for (i = 1; i <= NF; i++) { split($i, p, ","); sx[i] = p[1]; sy[i] = p[2] } }
    END { for (x = 0; x < 8; x++) for (y = 0; y < 8; y++) { d = 99
            for (i = 1; i <= M; i++) { e = (x > sx[i] ? x - sx[i] : sx[i] - x) + (y > sy[i] ? y - sy[i] : sy[i] - y); d = e < d ? e : d }
            cnt[d]++; if (d > mx) mx = d }
          lb = int((64 * D - M + M - 1) / M); at = 0
          for (r = mx; r >= 1; r--) { at += cnt[r]; v = r - 1 + int((D * at + M - 1) / M); if (v > lb) lb = v }
          print lb }')
  [ "$lb" = "$exp" ] && lbok=$((lbok + 1)) || bad "row $mdseed: LB $lb, recomputed $exp"
done
ok "$lbok of 5 rows rerun alone match the table and the bound recomputed from their starts"
# the figure, where gnuplot is installed (make test-sim draws the others)
if command -v gnuplot >/dev/null 2>&1; then
  if FIG=png,pdf tools/plot/plot_grid_table.sh "$TMP/a" 2 > "$TMP/fig.txt" 2>&1 &&
     [ "$(grep -c '^figure:' "$TMP/fig.txt")" -eq 2 ]; then
    ok "figure: grid-table-d2.png and .pdf drawn, each complete"
  else
    bad "figure: $(cat "$TMP/fig.txt")"
  fi
fi
[ "$fails" -eq 0 ] || { echo "check-grid-table: $fails check(s) FAILED"; exit 1; }
echo "check-grid-table: passed"
