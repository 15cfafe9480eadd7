#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# [output] format = both / patrolling_sim (host_sim/output_psim.h,
# docs/outputs.md "patrolling_sim's files"): the file names and layout,
# the header lines, the report's blocks, and numbers that agree with
# Vigil's own outputs of the same run; the same seed gives the same bytes;
# format = patrolling_sim writes none of Vigil's CSV files; a grid mission
# refuses the key.
. tests/support/lib.sh
run() { # run OUT FORMAT
  $SIM host_sim/scenarios/urban6.ini --out "$1" --quiet --no-log --duration 4000 --seed 7 \
    --set "output.format=$2" > "$TMP/out.txt" 2> "$TMP/err.txt"
}
run "$TMP/a" both || bad "format = both: vigil-sim failed: $(head -c 300 "$TMP/err.txt")"
d=$TMP/a/urban6
r=$d/results.txt
stem=results/urban6_6/vigil/vigil-sim/00000000_000007
nstem=results/urban6_6/vigil_noncoop/vigil-sim/00000000_000007
printf '%s\n%s\n' "$stem" "$nstem" > "$TMP/want-exp.txt"
cmp -s "$TMP/want-exp.txt" "$d/experiments.txt" && ok "experiments.txt lists $stem and the baseline" ||
  bad "experiments.txt: $(cat "$d/experiments.txt")"
for s in "$stem" "$nstem"; do
  for f in idleness.csv timeresults.csv results.txt info.csv; do
    [ -s "$d/${s}_$f" ] && ok "${s}_$f written" || bad "${s}_$f missing"
  done
done
n=$(find "$d/results" -type f | wc -l)
check "$n == 8" "results/ holds the 8 files and nothing else ($n)"
p=$d/$stem
[ "$(head -1 "${p}_idleness.csv")" = "Time;Robot;Node;Idleness;Interferences" ] &&
  ok "_idleness.csv header" || bad "_idleness.csv header: $(head -1 "${p}_idleness.csv")"
[ "$(head -1 "${p}_timeresults.csv")" = "Time;Idleness min;Idleness avg;Idleness stddev;Idleness max;Interferences" ] &&
  ok "_timeresults.csv header" || bad "_timeresults.csv header: $(head -1 "${p}_timeresults.csv")"
grep -q "^patrolling_sim's files: $stem" "$d/summary.txt" && ok "the summary names the files" ||
  bad "the summary does not name $stem"

# _idleness.csv is Vigil's idleness.csv row for row; Robot is the UAV's
# index, the order of the [uav] blocks
awk '/^\[/ { u = ($0 ~ /^\[uav\]/) } u && $1 == "id" { print $3; u = 0 }' \
  host_sim/scenarios/urban6.ini > "$TMP/ids.txt"
check "$(wc -l < "$TMP/ids.txt") == 6" "six [uav] blocks"
awk -F';' 'FNR == NR { idx[$1] = FNR - 1; next }
  FNR > 1 { printf "%s;%s;%s;%s;%s\n", $1, idx[$2], $3, $4, $5 }' "$TMP/ids.txt" "$d/idleness.csv" > "$TMP/want-idl.txt"
tail -n +2 "${p}_idleness.csv" > "$TMP/got-idl.txt"
rows=$(wc -l < "$TMP/got-idl.txt")
check "$rows == $(value node_intervals "$r")" "one _idleness.csv row per interval ($rows)"
cmp -s "$TMP/want-idl.txt" "$TMP/got-idl.txt" && ok "_idleness.csv = idleness.csv with robot indices" ||
  bad "_idleness.csv differs from idleness.csv: $(diff "$TMP/want-idl.txt" "$TMP/got-idl.txt" | head -3)"
bad_f=$(awk -F';' 'NF != 5 || $4 !~ /^[0-9]+\.[0-9]$/' "$TMP/got-idl.txt" | wc -l)
check "$bad_f == 0" "every row has 5 fields and Idleness as %.1f"

# _timeresults.csv: a row after every 900 s, the global idleness so far
# recomputed from the intervals written up to that time
tr=${p}_timeresults.csv
check "$(($(wc -l < "$tr") - 1)) == 4" "4 rows in 4000 s (one per 900 s)"
awk -F';' 'NR > 1 { if ($1 - last <= 900 || $1 - last > 900.15) b++; last = $1 } END { exit b > 0 }' "$tr" &&
  ok "rows at the first tick more than 900 s after the previous" || bad "row times: $(cut -d';' -f1 "$tr" | tr '\n' ' ')"
tail -n +2 "$tr" | while IFS=';' read -r t mn avg sd mx itf; do
  set -- $(awk -F';' -v t="$t" 'NR > 1 && $1 <= t { n++; s += $4; q += $4 * $4; if (n == 1 || $4 < m) m = $4; if ($4 > x) x = $4; i = $5 }
    END { printf "%.3f %.3f %.3f %.3f %d", m, s / n, sqrt(q / n - (s / n) ^ 2), x, i }' "$d/idleness.csv")
  check "($1 - $mn) ^ 2 < 0.01 && ($2 - $avg) ^ 2 < 0.01 && ($3 - $sd) ^ 2 < 0.01 && ($4 - $mx) ^ 2 < 0.01 && $5 <= $itf" \
    "t = $t: min $mn, avg $avg, std $sd, max $mx as recomputed ($*)"
done
last=$(tail -1 "$tr" | cut -d';' -f6)
check "$last <= $(value interferences "$r")" "Interferences $last <= the run's $(value interferences "$r")"

# _results.txt: one block per complete patrol cycle, each with a row per node
rp=${p}_results.txt
cyc=$(value node_cycles "$r")
nb=$(grep -c '^Complete Patrol Cycles:	' "$rp")
check "$nb == $cyc && $cyc >= 2" "$nb report blocks, node_cycles = $cyc"
check "$(sed -n 's/^Complete Patrol Cycles:	//p' "$rp" | tail -1) == $cyc" "the last block is cycle $cyc"
nodes=$(value node_count "$r")
awk -v n="$nodes" -F'\t' '/^Vertex\tAvg Idl\tStdDev Idl\t#Visits$/ { in_t = 1; k = 0; next }
  in_t && NF == 4 { if ($1 != k) bad++; k++; next }
  in_t { if (k != n) bad++; in_t = 0 }
  END { exit bad > 0 }' "$rp" && ok "each block: $nodes vertices numbered 0.." || bad "a vertex table is not $nodes rows"
for l in 'Node idleness' '   worst_avg_idleness (graph) = ' '   median_idleness (graph) = ' 'Global idleness' \
    '   stddev = ' 'Interference rate	' 'Avg visits per node	' 'Time Elapsed	' 'Real Time Elapsed	' 'Comm delay: '; do
  c=$(grep -c "^$l" "$rp")
  check "$c == $nb" "'$l' in every block"
done
# every block against the intervals of _idleness.csv up to its time:
# per vertex its count, average and deviation; the worst and the global
# idleness; Visits = the sum of #Visits
awk -F'\t' -v idl="${p}_idleness.csv" '
  function blk(   k, n, s, q, m, x, a, w, sv) {
    n = 0; s = 0; q = 0; w = 0; sv = 0
    for (k = 0; k < nv; k++) { cnt[k] = 0; su[k] = 0; sq[k] = 0 }
    for (j = 1; j <= ni; j++) if (it[j] <= te) {
      cnt[in_[j]]++; su[in_[j]] += ih[j]; sq[in_[j]] += ih[j] ^ 2
      n++; s += ih[j]; q += ih[j] ^ 2; if (n == 1 || ih[j] < m) m = ih[j]; if (ih[j] > x) x = ih[j]
    }
    for (k = 0; k < nv; k++) {
      if (cnt[k] != vv[k]) bad++
      a = cnt[k] ? su[k] / cnt[k] : 0
      if ((a - va[k]) ^ 2 > 0.01 || (sqrt(cnt[k] ? sq[k] / cnt[k] - a * a : 0) - vs[k]) ^ 2 > 0.01) bad++
      if (a > w) w = a; sv += vv[k]
    }
    if ((w - worst) ^ 2 > 0.01 || (m - gmin) ^ 2 > 0.01 || (s / n - gavg) ^ 2 > 0.01 ||
        (sqrt(q / n - (s / n) ^ 2) - gsd) ^ 2 > 0.01 || (x - gmax) ^ 2 > 0.01 || sv != visits) bad++
    nb++
  }
  BEGIN { FS = ";"; getline < idl; while ((getline line < idl) > 0) { split(line, f, ";"); ni++
            it[ni] = f[1]; in_[ni] = f[3]; ih[ni] = f[4] } FS = "\t" }
  /^Vertex\t/ { nv = 0; next }
  NF == 4 && $1 ~ /^[0-9]+$/ { va[nv] = $2; vs[nv] = $3; vv[nv] = $4; nv++; next }
  /worst_avg_idleness/ { split($0, g, "= "); worst = g[2] }
  /^   min = / { split($0, g, "= "); gmin = g[2] }
  /^   avg = / { split($0, g, "= "); gavg = g[2] }
  /^   stddev = / { split($0, g, "= "); gsd = g[2] }
  /^   max = / { split($0, g, "= "); gmax = g[2] }
  $1 == "Visits" { visits = $2 }
  $1 == "Time Elapsed" { te = $2 + 0.001; blk() }
  END { printf "%d blocks, %d mismatches\n", nb, bad; exit bad > 0 || nb == 0 }' "$rp" > "$TMP/blk.txt" &&
  ok "every block agrees with _idleness.csv: $(cat "$TMP/blk.txt")" || bad "blocks against _idleness.csv: $(cat "$TMP/blk.txt")"
dash=$(awk 'length($0) == 160 && $0 ~ /^-+$/' "$rp" | wc -l)
check "$dash == $nb" "each block ends with a line of 160 '-'"

# _info.csv: the end of the run, against results.txt
IFS=';' read -r map tn ip gw cd nav alg ap host stamp el rel itf term mn avg sd mx rate vis vpn cc < "${p}_info.csv"
check "$(awk -F';' '{ print NF }' "${p}_info.csv") == 22" "_info.csv: 22 fields"
[ "$map;$tn;$alg;$host;$stamp;$term" = "urban6;6;vigil;vigil-sim;00000000_000007;TIMEOUT" ] &&
  ok "_info.csv names map, team, algorithm, host, stamp, TIMEOUT" || bad "_info.csv: $map;$tn;$alg;$host;$stamp;$term"
check "$el == 4000 && $itf == $(value interferences "$r") && $cc == $cyc" "_info.csv: 4000 s, $itf interferences, $cc cycles"
check "($mn - $(value node_gmin "$r")) ^ 2 < 0.003 && ($avg - $(value node_gavg "$r")) ^ 2 < 0.003 && ($sd - $(value node_gstd "$r")) ^ 2 < 0.003 && ($mx - $(value node_gmax "$r")) ^ 2 < 0.003" \
  "_info.csv global idleness = results.txt node_g* ($mn $avg $sd $mx)"
check "$vis == $(value node_visits "$r") - $nodes" "_info.csv visits $vis: every node's visits less its first"
nitf=$(cut -d';' -f13 "$d/${nstem}_info.csv")
check "$nitf == $(value nc_interferences "$r")" "baseline _info.csv: $nitf interferences = nc_interferences"

# the same seed: the same bytes
run "$TMP/b" both || bad "second run failed"
diff -r "$d/results" "$TMP/b/urban6/results" > /dev/null && ok "the same seed: results/ byte-identical" ||
  bad "the same seed gave other patrolling_sim files"

# format = patrolling_sim: the tree, the report, none of Vigil's CSV files
run "$TMP/c" patrolling_sim || bad "format = patrolling_sim: vigil-sim failed"
e=$TMP/c/urban6
cmp -s "$e/${stem}_idleness.csv" "${p}_idleness.csv" && ok "format = patrolling_sim: the same _idleness.csv" ||
  bad "format = patrolling_sim: another _idleness.csv"
csv=$(cd "$e" && ls *.csv 2> /dev/null | wc -l)
check "$csv == 0" "format = patrolling_sim: no Vigil CSV file in the run's folder ($csv)"
[ -s "$e/summary.txt" ] && [ -s "$e/results.txt" ] && ok "format = patrolling_sim: summary.txt and results.txt" ||
  bad "format = patrolling_sim: no summary.txt or results.txt"
grep -q '^Animation' "$e/summary.txt" && bad "format = patrolling_sim: the summary claims an animation" ||
  ok "format = patrolling_sim: no animation line"

# format = vigil (the default): no patrolling_sim file
$SIM host_sim/scenarios/urban6.ini --out "$TMP/v" --quiet --no-log --duration 100 > /dev/null 2>&1 ||
  bad "format = vigil: vigil-sim failed"
[ ! -e "$TMP/v/urban6/results" ] && [ ! -e "$TMP/v/urban6/experiments.txt" ] &&
  ok "format = vigil: no results/ nor experiments.txt" || bad "format = vigil wrote patrolling_sim files"

# a grid mission has no path nodes
if $SIM host_sim/scenarios/grid12.ini --out "$TMP/g" --quiet --no-log --set output.format=both > /dev/null 2> "$TMP/err.txt"; then
  bad "grid mission with format = both accepted"
else
  grep -q '\[output\] format: patrolling_sim' "$TMP/err.txt" && ok "grid mission refuses format = both: $(cat "$TMP/err.txt")" ||
    bad "grid mission: $(cat "$TMP/err.txt")"
fi
finish
