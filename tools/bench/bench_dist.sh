#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tools/bench/bench_dist.sh BINDIR [SCENARIO] - wall time of one run
# in-process and distributed (vigil-node shards over udpm, in a private
# network namespace: netns.sh) with one shard per UAV, 2 shards, 4, 1 and the
# default, each with windows (a clock grants K ticks, docs/design/
# distributed.md "Windows") and without (--no-windows: one tick a clock):
# wall time, us per tick, mean K granted, the load average while it ran,
# and whether the outputs are identical to the in-process run's. Target:
# distributed with windows and the default shards (one per CPU but the
# world's) in at most VIGIL_DIST_RATIO (3) times the in-process wall time;
# exits 1 when over it or when any run's outputs differ.
set -eu
bin=${1:?usage: bench_dist.sh BINDIR [SCENARIO]}
sc=${2:-host_sim/scenarios/urban6.ini}
ratio=${VIGIL_DIST_RATIO:-3}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/vigil-bench.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM
now() { date +%s.%N; }
load() { cut -d' ' -f1 /proc/loadavg; }
name=$(sed -n 's/^name *= *//p' "$sc" | head -1)
n=$(awk '/^\[/{s=$0} s=="[uav]" && $1=="id"{k++} END { print k + 0 }' "$sc")
cpus=$(getconf _NPROCESSORS_ONLN)
def=$(( cpus > 1 ? cpus - 1 : 1 ))
def=$(( def < n ? def : n ))
l0=$(load)
t0=$(now)
"$bin/vigil-sim" "$sc" --out "$tmp/mem" --no-baseline --quiet >/dev/null
t1=$(now)
rows="in-process;-;$t0;$t1;-;$l0;-;-
"
ticks=$(awk -F';' 'END { print $1 * 10 }' "$tmp/mem/$name/timeseries.csv")
bad=0
layouts="$n 2 4 1"
case " $layouts " in *" $def "*) ;; *) layouts="$layouts $def" ;; esac
for k in $layouts; do
  for w in on off; do
    opt=""; [ $w = off ] && opt=--no-windows
    d=$tmp/d$k$w
    l=$(load)
    a=$(now)
    host_sim/scripts/netns.sh "$bin" "$sc" "$d" --shards "$k" --no-baseline --quiet $opt
    b=$(now)
    same=yes
    for f in tracks.csv timeseries.csv idleness.csv info.csv intruders.csv vigil.lcmlog; do
      cmp -s "$tmp/mem/$name/$f" "$d/$name/$f" || same="no ($f)"
    done
    [ "$same" = yes ] || bad=1
    c=$d/$name/control.txt
    mk=$(sed -n 's/^window_mean = //p' "$c")
    nw=$(sed -n 's/^windows = //p' "$c")
    label="$k shard(s)"; [ "$k" = "$n" ] && label="$k (1 a UAV)"
    [ "$k" = "$def" ] && label="$label, default"
    rows="$rows$label;$w;$a;$b;$mk;$l;$same;$nw
"
  done
done
printf '%s' "$rows" | awk -F';' -v n="$ticks" -v r="$ratio" -v sc="$sc" -v bad="$bad" \
  -v cpus="$cpus" -v l1="$(load)" -v def="$def" '
  BEGIN {
    printf "%s, %d ticks, %d CPUs, load average (1 min) at each start and %s at the end; no baseline runs\n", sc, n, cpus, l1
    printf "%-34s %7s %8s %10s %7s %6s  %s\n", "mode", "windows", "wall s", "us / tick", "mean K", "load", "outputs identical"
  }
  {
    wall = $4 - $3
    if ($1 == "in-process") mem = wall
    printf "%-34s %7s %8.2f %10.1f %7s %6s  %s\n", ($1 == "in-process" ? $1 : "distributed " $1), $2, wall, wall / n * 1e6, $5, $6, $7
    if ($2 == "on" && $1 ~ /default/) { ton = wall; won = $8 }
    if ($2 == "off" && $1 ~ /default/) { toff = wall; woff = $8 }
  }
  END {
    printf "default shards (%d): windows on %.2f s = in-process %.2f s + %d exchanges x %.0f us; off %.2f s = %d exchanges x %.0f us over in-process\n", def, ton, mem, won, (ton - mem) / won * 1e6, toff, woff, (toff - mem) / woff * 1e6
    ok = ton <= r * mem
    printf "target: distributed with windows, default shards <= %s x in-process (%.2f s): %.2f s (%.2fx): %s\n", r, r * mem, ton, ton / mem, ok ? "met" : "NOT met"
    exit !(ok && bad == 0)
  }'
