#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Parameter sweeps (host_sim/apps/vigil-sweep) and vigil-sim --set / [team]:
# a tiny sweep (2 team sizes x 3 seeds, 1500 s runs): the CSVs' rows and
# columns; --dry-run lists every run and runs nothing; the confidence-interval arithmetic on hand-checked values (a
# stand-in simulator that reports known numbers); resuming does no work;
# a sweep killed midway and resumed gives the same CSVs as one run
# straight through; a failed run is reported and counted; bad sweep files
# and bad overrides get messages naming the file, the line and the field.
. tests/support/lib.sh
SWEEP="sh host_sim/apps/vigil-sweep"
cat > "$TMP/tiny.ini" <<'EOF'
[sweep]
name = tiny
scenario = host_sim/sweeps/team_base.ini
seeds = 3
set = world.duration=1500
set = world.baseline=0
derive = eq15 = 2 * L / (team.n * 0.375)
[grid]
team.n = 2 3
[figure]
name = fig
x = team.n
y = path_hmax_end
line = eq15
EOF

echo "vigil-sim --set and [team]"
msg=$($SIM host_sim/scenarios/urban6.ini --out "$TMP/o" --quiet --no-log --set radio.loss=1.5 2>&1)
[ "$msg" = "vigil-sim: host_sim/scenarios/urban6.ini: --set radio.loss=1.5: [radio] loss: 1.5 outside [0, 1]" ] &&
  ok "a bad override is refused like a bad line: $msg" || bad "message: $msg"
msg=$($SIM host_sim/scenarios/urban6.ini --out "$TMP/o" --quiet --no-log --set radio.loss 2>&1)
echo "$msg" | grep -q -- "--set radio.loss: expected section.key=value" && ok "malformed override named" || bad "message: $msg"
msg=$($SIM host_sim/scenarios/urban6.ini --out "$TMP/o" --quiet --no-log --set team.n=4 2>&1)
echo "$msg" | grep -q -- "--set team.n=4: \[team\] n: \[team\] and \[uav\] blocks exclude each other" &&
  ok "[team] with [uav] blocks refused" || bad "message: $msg"
$SIM host_sim/scenarios/urban6.ini --out "$TMP/o1" --quiet --no-log --duration 300 || bad "urban6 failed"
# every section the file takes, [output] included, goes through the same key parser
msg=$($SIM host_sim/scenarios/urban6.ini --out "$TMP/o" --quiet --no-log --set output.gif=2 2>&1)
[ "$msg" = "vigil-sim: host_sim/scenarios/urban6.ini: --set output.gif=2: [output] gif: 2 outside [0, 1]" ] &&
    ok "--set reaches [output]" || bad "message: $msg"
$SIM host_sim/scenarios/urban6.ini --out "$TMP/o2" --quiet --no-log --duration 300 --set radio.loss=0 --set uav.3.vmax=0.35 ||
  bad "urban6 with overrides failed"
cmp -s "$TMP/o1/urban6/results.txt" "$TMP/o2/urban6/results.txt" && ok "overrides equal to the file change nothing" ||
  bad "overrides equal to the file changed the results"
$SIM host_sim/scenarios/urban6.ini --out "$TMP/o2" --quiet --no-log --duration 300 --set uav.3.vmax=0.2 || bad "override run failed"
cmp -s "$TMP/o1/urban6/results.txt" "$TMP/o2/urban6/results.txt" && bad "uav.3.vmax=0.2 changed nothing" ||
  ok "an override reaches the run (uav.3.vmax)"
$SIM host_sim/sweeps/team_base.ini --out "$TMP/t" --quiet --no-log --duration 300 --set team.n=9 || bad "team run failed"
check "$(value n_uav "$TMP/t/team/results.txt") == 9" "[team] n = 9 flies 9 UAVs"
cp "$TMP/t/team/tracks.csv" "$TMP/tracks.a"
$SIM host_sim/sweeps/team_base.ini --out "$TMP/t" --quiet --no-log --duration 300 --set team.n=9 --seed 2 || bad "team run failed"
cmp -s "$TMP/tracks.a" "$TMP/t/team/tracks.csv" && bad "another seed, same team" || ok "another seed spreads the team otherwise"
rm -rf "$TMP/o" "$TMP/o1" "$TMP/o2" "$TMP/t"

echo "a tiny sweep: rows, columns, resume"
$SWEEP "$TMP/tiny.ini" --out "$TMP/a" --sim "$SIM" > "$TMP/a.log" 2>&1 || { bad "sweep failed"; cat "$TMP/a.log"; }
r=$TMP/a/tiny
check "$(wc -l < "$r/runs.csv") == 7" "runs.csv: a header and 6 runs"
hdr=$(head -n 1 "$r/runs.csv")
case $hdr in config,seed,team.n,status,error,L,*) ok "runs.csv starts config,seed,team.n,status,error,L" ;; *) bad "header: $hdr" ;; esac
for k in path_hmax_end seg_err_end node_gavg eq15; do
  echo "$hdr" | tr , '\n' | grep -qx "$k" && ok "runs.csv has column $k" || bad "runs.csv lacks $k"
done
check "$(awk -F, '{ print NF }' "$r/runs.csv" | sort -u | wc -l) == 1" "every row has as many fields as the header"
check "$(grep -c ',ok,' "$r/runs.csv") == 6" "6 runs ok"
order=$(tail -n +2 "$r/runs.csv" | cut -d, -f1-3 | tr '\n' ' ')
[ "$order" = "1,1,2 1,2,2 1,3,2 2,1,3 2,2,3 2,3,3 " ] && ok "rows in configuration and seed order" || bad "row order: $order"
nm=$(echo "$hdr" | tr , '\n' | tail -n +6 | wc -l)
check "$(wc -l < "$r/summary.csv") == 1 + 2 * $nm" "summary.csv: one row per configuration and metric (2 x $nm)"
# L is the planned path's, the same in every run: the first run's
L=$(awk -F, 'NR == 2 { print $6 }' "$r/runs.csv")
check "$(awk -F, -v L="$L" '$3 == "L" && $4 == 3 && $7 == L && $8 == 0 { n++ } END { print n + 0 }' "$r/summary.csv") == 2" \
  "L: n = 3, mean $L (the plan's), sd 0 in both configurations"
check "$(awk -F, -v L="$L" '$3 == "eq15" && $2 == 2 { e = 2 * L / (0.375 * 2); print ($7 > e - 0.1 && $7 < e + 0.1) }' "$r/summary.csv") == 1" \
  "eq15 derived: 2 L / (0.375 N) at N = 2"
[ -s "$r/fig.png" ] && ok "figure drawn" || bad "no fig.png"
grep -q 'yerrorlines' "$r/fig.gp" && ok "figure has error bars" || bad "no error bars in fig.gp"
touch "$TMP/stamp"
sleep 1
$SWEEP "$TMP/tiny.ini" --out "$TMP/a" --sim "$SIM" > "$TMP/a2.log" 2>&1 || bad "resume failed"
grep -q "all 6 runs already finished; nothing to do" "$TMP/a2.log" && ok "resume: $(cat "$TMP/a2.log")" || bad "resume said: $(cat "$TMP/a2.log")"
check "$(find "$r" -newer "$TMP/stamp" -type f | wc -l) == 0" "resume wrote nothing"

echo "killed midway, resumed: the same CSVs as straight through"
setsid $SWEEP "$TMP/tiny.ini" --out "$TMP/b" --sim "$SIM" --jobs 1 > "$TMP/b.log" 2>&1 &
pid=$!
k=0
while [ $k -lt 600 ]; do
  n=$(cat "$TMP/b/tiny/progress.txt" 2>/dev/null | wc -l)
  [ "$n" -ge 2 ] && break
  sleep 0.05; k=$((k + 1))
done
kill -KILL -"$pid" 2>/dev/null
wait "$pid" 2>/dev/null
n=$(ls "$TMP"/b/tiny/runs/*/*/done 2>/dev/null | wc -l)
check "$n >= 2 && $n < 6" "killed with $n of 6 runs finished"
$SWEEP "$TMP/tiny.ini" --out "$TMP/b" --sim "$SIM" > "$TMP/b2.log" 2>&1 || bad "resume after kill failed"
grep -q "$((6 - n)) of 6 runs to do ($n finished before)" "$TMP/b2.log" && ok "resume did only the $((6 - n)) unfinished runs" ||
  bad "resume said: $(head -n 1 "$TMP/b2.log")"
cmp -s "$TMP/a/tiny/runs.csv" "$TMP/b/tiny/runs.csv" && ok "runs.csv identical" || bad "runs.csv differs"
cmp -s "$TMP/a/tiny/summary.csv" "$TMP/b/tiny/summary.csv" && ok "summary.csv identical" || bad "summary.csv differs"

echo "confidence intervals on hand-checked values"
# a stand-in simulator: x = seed, y = seed but -1 for seed 3 (censored),
# so x over seeds 1..3: n 3, mean 2, sd 1, half-width t(0.975, 2) / sqrt(3)
# = 4.302653 / 1.732051 = 2.484138; y: n 2 (1 missing), mean 1.5,
# sd 0.7071068, half-width 12.706205 * 0.7071068 / 1.414214 = 6.353103;
# ok(y) = 1, 1, 0: mean 2/3, sd sqrt(1/3) = 0.57735, half-width
# 4.302653 * 0.57735 / 1.732051 = 1.434218
cat > "$TMP/fakesim" <<'EOF'
#!/bin/sh
while [ $# -gt 0 ]; do
  case $1 in --out) out=$2; shift ;; --seed) seed=$2; shift ;; esac; shift
done
mkdir -p "$out/fake"
y=$seed; [ "$seed" = 3 ] && y=-1
printf 'x = %s\ny = %s\n' "$seed" "$y" > "$out/fake/results.txt"
echo fake > "$out/fake/summary.txt"
EOF
chmod +x "$TMP/fakesim"
cat > "$TMP/ci.ini" <<'EOF'
[sweep]
name = ci
scenario = host_sim/sweeps/team_base.ini
seeds = 3
censor = y
derive = z = x / (y - 1)
derive = have_y = ok(y)
[grid]
radio.loss = 0
EOF
$SWEEP "$TMP/ci.ini" --out "$TMP/c" --sim "$TMP/fakesim" --no-plot > "$TMP/c.log" 2>&1 || bad "ci sweep failed: $(cat "$TMP/c.log")"
s=$TMP/c/ci/summary.csv
row() { awk -F, -v m="$1" '$3 == m { print $4, $5, $6, $7, $8, $9, $10, $11 }' "$s"; }
[ "$(row x)" = "3 0 0 2 1 2.48414 -0.484138 4.48414" ] && ok "x: n 3, mean 2, sd 1, 95 % t interval 2 +- 2.48414" || bad "x: $(row x)"
[ "$(row y)" = "2 1 0 1.5 0.707107 6.3531 -4.8531 7.8531" ] && ok "y: censored -1 not averaged: n 2, 1 missing, 1.5 +- 6.3531" ||
  bad "y: $(row y)"
[ "$(row z)" = "1 2 0 2    " ] && ok "z = x / (y - 1): missing where y - 1 = 0 or y censored (1 value: 2)" || bad "z: $(row z)"
[ "$(row have_y)" = "3 0 0 0.666667 0.57735 1.43422 -0.767551 2.10088" ] && ok "ok(y): fraction 2/3" || bad "have_y: $(row have_y)"

echo "failed runs are reported and counted"
sed 's/^team.n = 2 3/radio.loss = 0 2/; s/^name = tiny/name = fails/; s/^seeds = 3/seeds = 2/; s/world.duration=1500/world.duration=100/' \
  "$TMP/tiny.ini" | sed '/^\[figure\]/,$d' > "$TMP/fails.ini"
$SWEEP "$TMP/fails.ini" --out "$TMP/d" --sim "$SIM" > "$TMP/d.log" 2>&1 && bad "a sweep with failed runs exited 0" || ok "exit status non-zero"
grep -q "2 run(s) FAILED" "$TMP/d.log" && ok "2 failures counted" || bad "log: $(cat "$TMP/d.log")"
grep -q 'run failed: .*radio.loss=2/s1: vigil-sim: host_sim/sweeps/team_base.ini: --set radio.loss=2: \[radio\] loss: 2 outside \[0, 1\]' "$TMP/d.log" &&
  ok "each failure with its message" || bad "log: $(cat "$TMP/d.log")"
check "$(grep -c ',failed,"vigil-sim: ' "$TMP/d/fails/runs.csv") == 2" "failed runs are rows of runs.csv with status and message"

echo "--dry-run: every run listed, nothing run or written"
cat > "$TMP/dry.ini" <<'EOF'
[sweep]
name = dry
scenario = host_sim/sweeps/team_base.ini
seeds = 4
seed0 = 7
set = world.duration=100
[grid]
team.n = 2:4:1
radio.loss = 0 0.1
EOF
# a simulator that leaves a mark if it is ever started
printf '#!/bin/sh\ntouch "%s/sim-ran"\n' "$TMP" > "$TMP/marksim"
chmod +x "$TMP/marksim"
$SWEEP "$TMP/dry.ini" --out "$TMP/dry" --sim "$TMP/marksim" --dry-run > "$TMP/dry.log" 2>&1; rc=$?
check "$rc == 0" "--dry-run exits 0"
[ ! -e "$TMP/sim-ran" ] && ok "no simulator started" || bad "the simulator ran"
[ ! -e "$TMP/dry" ] && ok "no output folder created" || bad "$TMP/dry was created"
n=$(grep -c '^run [0-9]*: ' "$TMP/dry.log")
check "$n == 3 * 2 * 4" "$n runs listed = 3 team sizes x 2 losses x 4 seeds"
grep -q "^vigil-sweep: dry: 24 runs$" "$TMP/dry.log" && ok "the total is printed" || bad "no total: $(tail -n 1 "$TMP/dry.log")"
grep -q "^run 1: --seed 7 --set team.n=2 --set radio.loss=0 -> $TMP/dry/dry/runs/team.n=2,radio.loss=0/s7$" "$TMP/dry.log" &&
  ok "a run: its seed, parameters and folder" || bad "first run: $(grep '^run 1:' "$TMP/dry.log")"
check "$(sed -n 's/^run [0-9]*: .* -> //p' "$TMP/dry.log" | sort -u | wc -l) == 24" "24 distinct output folders"
grep -q -- "--set world.duration=100" "$TMP/dry.log" && ok "the fixed overrides are shown" || bad "no fixed set shown"
msg=$($SWEEP "$TMP/dry.ini" --out "$TMP/dry" --jobs 0 2>&1 >/dev/null); rc=$?
check "$rc == 2" "--jobs 0: exit 2"
[ "$(echo "$msg" | head -n 1)" = "vigil-sweep: --jobs '0': expected a positive integer" ] &&
  ok "--jobs 0 named: $(echo "$msg" | head -n 1)" || bad "--jobs 0: $msg"

echo "bad sweep files"
n=0
while IFS='|' read -r edit want; do
  n=$((n + 1))
  sed "$edit" "$TMP/tiny.ini" > "$TMP/bad$n.ini"
  msg=$($SWEEP "$TMP/bad$n.ini" --out "$TMP/e" --sim "$SIM" 2>&1); rc=$?
  case $msg in
    "vigil-sweep: $TMP/bad$n.ini:$want") [ $rc -ne 0 ] && ok "$want" || bad "exit 0 for: $want" ;;
    *) bad "expected '$want', got '$msg'" ;;
  esac
done <<'EOF'
s/^seeds = 3/seeds = three/|4: [sweep] seeds: "three": expected 1 .. 100000
s/^seeds = 3/colour = red/|4: [sweep] colour: unknown key
s/^scenario = .*/scenario = no\/such.ini/|3: [sweep] scenario: cannot read "no/such.ini"
s/^team.n = 2 3/team.n = 2 3\n[grid]\nradio.loss = 0/|8: [grid] radio.loss: missing in this block (every [grid] block names the same parameters)
s/^derive = .*/derive = eq15 = 2 * L \/ (team.n * )/|7: [sweep] derive: unexpected ")"
s/^derive = .*/derive = eq15 = 2 ^ L/|7: [sweep] derive: unexpected "^" in the expression
s/^x = team.n/x = radio.loss/|12: [figure] x: "radio.loss" is not a parameter of the [grid] blocks
s/^team.n = 2 3/team.n = 5:1:1/|9: [grid] team.n: range "5:1:1": expected a:b:step with a <= b, step > 0
s/^\[grid\]/[grids]/|8: unknown section [grids] (sweep, grid, figure)
s/^seeds = 3/seeds = 3\nseed0 = 2147483646/|5: [sweep] seed0: 2147483646 with 3 seeds goes up to 2147483648, above 2147483647 (the largest seed a sweep runs)
EOF
rm -rf "$TMP/e"
finish
