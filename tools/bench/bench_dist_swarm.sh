#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tools/bench/bench_dist_swarm.sh BINDIR [SCENARIO] - the distributed mode at
# scale: host_sim/scenarios/swarm1000.ini (a generated team of 1,000 UAVs)
# in-process and over 2 and 4 vigil-node shards, windows on and off (in a
# private network namespace: netns.sh), and with VIGIL_SWARM_PER_UAV=1 one
# shard per UAV (a thousand processes: not run by default, the table says
# so): wall time, us per UAV-tick, mean K, the load average, outputs
# identical to the in-process run's. Target: 4 shards at
# most VIGIL_SWARM_RATIO (2) times the in-process cost per UAV-tick; exits 1
# when over it or when any run's outputs differ.
set -eu
bin=${1:?usage: bench_dist_swarm.sh BINDIR [SCENARIO]}
sc=${2:-host_sim/scenarios/swarm1000.ini}
ratio=${VIGIL_SWARM_RATIO:-2}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/vigil-bench.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM
now() { date +%s.%N; }
load() { cut -d' ' -f1 /proc/loadavg; }
name=$(sed -n 's/^name *= *//p' "$sc" | head -1)
n=$(awk '/^\[team\]/{t=1; next} /^\[/{t=0} t && $1=="n"{print $3}' "$sc")
dur=$(awk '/^\[world\]/{t=1; next} /^\[/{t=0} t && $1=="duration"{print $3}' "$sc")
ticks=$(awk -v d="$dur" 'BEGIN { print d * 10 }')
l0=$(load); t0=$(now)
unshare -rn "$bin/vigil-sim" "$sc" --out "$tmp/mem" --quiet --no-gif >/dev/null 2>&1 ||
  "$bin/vigil-sim" "$sc" --out "$tmp/mem" --quiet --no-gif >/dev/null
t1=$(now)
rows="in-process;$t0;$t1;-;$l0;-
"
bad=0
per=${VIGIL_SWARM_PER_UAV:-0}
ks="2 4"; [ "$per" = 1 ] && ks="2 4 $n"
for k in $ks; do
  for w in on off; do
    [ "$k" = "$n" ] && [ $w = off ] && continue
    opt=""; [ $w = off ] && opt=--no-windows
    d=$tmp/d$k$w
    l=$(load); a=$(now)
    if ! host_sim/scripts/netns.sh "$bin" "$sc" "$d" --shards "$k" --quiet --no-gif $opt \
        >/dev/null 2>"$tmp/err"; then
      b=$(now); bad=1
      rows="$rows$k shards, windows $w;$a;$b;-;$l;no (failed: $(grep -v 'did not answer' "$tmp/err" | tail -1))
"
      continue
    fi
    b=$(now)
    same=yes
    for f in tracks.csv timeseries.csv idleness.csv info.csv intruders.csv vigil.lcmlog; do
      cmp -s "$tmp/mem/$name/$f" "$d/$name/$f" || same="no ($f)"
    done
    [ "$same" = yes ] || bad=1
    kk=$(sed -n 's/^window_mean = //p' "$d/$name/control.txt")
    rows="$rows$k shards, windows $w;$a;$b;$kk;$l;$same
"
  done
done
printf '%s' "$rows" | awk -F';' -v sc="$sc" -v n="$n" -v t="$ticks" -v r="$ratio" -v bad="$bad" -v per="$per" \
  -v cpus="$(getconf _NPROCESSORS_ONLN)" -v le="$(load)" '
  BEGIN {
    printf "%s, %d UAVs, %d ticks, %d CPUs, load average (1 min) at each start and %s at the end\n", sc, n, t, cpus, le
    printf "%-26s %8s %16s %7s %6s  %s\n", "mode", "wall s", "us / UAV-tick", "mean K", "load", "outputs identical"
  }
  { w = $3 - $2; c = w / (n * t) * 1e6; if (NR == 1) mem = c; if ($1 == "4 shards, windows on") four = c
    printf "%-26s %8.2f %16.3f %7s %6s  %s\n", $1, w, c, $4, $5, $6 }
  END {
    ok = four <= r * mem
    printf "target: 4 shards <= %s x the in-process cost per UAV-tick (%.3f us): %.3f us (%.2fx): %s\n", r, r * mem, four, four / mem, ok ? "met" : "NOT met"
    if (per != 1) printf "%d shards (1 a UAV): not run on %d CPUs (VIGIL_SWARM_PER_UAV=1 runs it): as many node processes, each stepped every tick (K = 1 here)\n", n, cpus
    exit !(ok && bad == 0)
  }'
