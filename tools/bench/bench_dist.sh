#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tools/bench/bench_dist.sh BINDIR [SCENARIO] - wall time of one run
# in-process and distributed (vigil-node shards over udpm, in a private
# network namespace: netns.sh) with one shard per UAV, 2 shards and 1, per
# lockstep tick, and whether the outputs are identical to the in-process
# run's. Target: distributed urban6 with the default shards (one per CPU
# but the world's) in at most 5 s on a 2-core machine; exits 1 when over it or when any
# layout's outputs differ.
set -eu
bin=${1:?usage: bench_dist.sh BINDIR [SCENARIO]}
sc=${2:-host_sim/scenarios/urban6.ini}
limit=${VIGIL_DIST_LIMIT_S:-5}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/vigil-bench.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM
now() { date +%s.%N; }
name=$(sed -n 's/^name *= *//p' "$sc" | head -1)
n=$(awk '/^\[/{s=$0} s=="[uav]" && $1=="id"{k++} END { print k + 0 }' "$sc")
cpus=$(getconf _NPROCESSORS_ONLN)
def=$(( cpus > 1 ? cpus - 1 : 1 ))
def=$(( def < n ? def : n ))
load0=$(cut -d' ' -f1 /proc/loadavg)
t0=$(now)
"$bin/vigil-sim" "$sc" --out "$tmp/mem" --no-baseline --quiet
t1=$(now)
ticks=$(awk -F';' 'END { print $1 * 10 }' "$tmp/mem/$name/timeseries.csv")
rows=""
bad=0
layouts="$n 2 1"
case " $layouts " in *" $def "*) ;; *) layouts="$layouts $def" ;; esac
for kk in $layouts; do
  k=$kk
  a=$(now)
  host_sim/scripts/netns.sh "$bin" "$sc" "$tmp/d$k" --shards "$kk" --no-baseline --quiet
  b=$(now)
  same=yes
  for f in tracks.csv timeseries.csv idleness.csv info.csv intruders.csv vigil.lcmlog; do
    cmp -s "$tmp/mem/$name/$f" "$tmp/d$k/$name/$f" || same="no ($f)"
  done
  [ "$same" = yes ] || bad=1
  label="$kk shard(s)"; [ "$k" = "$n" ] && label="$kk (1 a UAV)"
  [ "$k" = "$def" ] && label="$label, default"
  rows="$rows$label;$a;$b;$same
"
  [ "$k" = "$def" ] && tdef=$(awk -v a="$a" -v b="$b" 'BEGIN { print b - a }')
done
load1=$(cut -d' ' -f1 /proc/loadavg)
printf '%s' "$rows" | awk -F';' -v a="$t0" -v b="$t1" -v n="$ticks" -v l="$limit" \
  -v l0="$load0" -v l1="$load1" -v sc="$sc" -v td="$tdef" -v bad="$bad" -v cpus="$cpus" '
  BEGIN {
    printf "%s, %d ticks, %d CPUs, load average %s before, %s after (no baseline runs)\n", sc, n, cpus, l0, l1
    printf "%-34s %8s %12s  %s\n", "mode", "wall s", "us / tick", "outputs identical"
    printf "%-34s %8.2f %12.1f  %s\n", "in-process", b - a, (b - a) / n * 1e6, "-"
  }
  { printf "%-34s %8.2f %12.1f  %s\n", "distributed " $1, $3 - $2, ($3 - $2) / n * 1e6, $4 }
  END {
    printf "target: distributed with the default shards <= %s s: %s\n", l, (td <= l) ? "met" : "NOT met"
    exit !(td <= l && bad == 0)
  }'
