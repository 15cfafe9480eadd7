#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tools/bench/bench_dist.sh BINDIR [SCENARIO] - wall time of one run in-process
# and distributed (one vigil-node per UAV over udpm, in a private network
# namespace: netns.sh), per tick, and whether the outputs are identical.
# Target: distributed urban6 in at most 5 s on a
# 2-core machine; exits 1 when over it or when the outputs differ.
set -eu
bin=${1:?usage: bench_dist.sh BINDIR [SCENARIO]}
sc=${2:-host_sim/scenarios/urban6.ini}
limit=${VIGIL_DIST_LIMIT_S:-5}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/vigil-bench.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM
now() { date +%s.%N; }
name=$(sed -n 's/^name *= *//p' "$sc" | head -1)
t0=$(now)
"$bin/vigil-sim" "$sc" --out "$tmp/mem" --quiet
t1=$(now)
host_sim/scripts/netns.sh "$bin" "$sc" "$tmp/dist" --quiet
t2=$(now)
ticks=$(awk -F';' 'END { print $1 * 10 }' "$tmp/mem/$name/timeseries.csv")
same=yes
for f in tracks.csv timeseries.csv idleness.csv info.csv vigil.lcmlog; do
  cmp -s "$tmp/mem/$name/$f" "$tmp/dist/$name/$f" || same="no ($f)"
done
load=$(cut -d' ' -f1 /proc/loadavg)
awk -v a="$t0" -v b="$t1" -v c="$t2" -v n="$ticks" -v s="$same" -v l="$limit" -v ld="$load" -v sc="$sc" 'BEGIN {
  printf "%s, %d ticks, load average %s (both runs include the in-process baseline)\n", sc, n, ld
  printf "%-12s %8s %12s\n", "mode", "wall s", "us / tick"
  printf "%-12s %8.2f %12.1f\n", "in-process", b - a, (b - a) / n * 1e6
  printf "%-12s %8.2f %12.1f\n", "distributed", c - b, (c - b) / n * 1e6
  printf "outputs identical: %s; target: distributed <= %s s: %s\n", s, l, (c - b <= l) ? "met" : "NOT met"
  exit !(c - b <= l && s == "yes") }'
