#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tools/bench/bench_dist_target.sh BINDIR IMAGE [SCENARIO] - the flight
# image at swarm speed: urban6 (the whole mission) in-process, then with 1,
# 3 and 6 of its UAVs on emulated Cortex-M4s (--target 1, 1,3,5 and all;
# qemu-system-arm, mps2-an386, the image over semihosting): wall time, us
# per tick, us per emulated UAV-tick over the in-process run, the load
# average at each start, and whether the outputs are identical to the host
# run's. Target: all six emulated in at most VIGIL_TARGET_WALL (60) seconds
# on a quiet machine; exits 1 when over it or when any run's outputs differ.
set -eu
bin=${1:?usage: bench_dist_target.sh BINDIR IMAGE [SCENARIO]}
img=${2:?usage: bench_dist_target.sh BINDIR IMAGE [SCENARIO]}
sc=${3:-host_sim/scenarios/urban6.ini}
limit=${VIGIL_TARGET_WALL:-60}
[ -f "$img" ] || { echo "bench_dist_target.sh: no flight image $img (make firmware)" >&2; exit 1; }
tmp=$(mktemp -d "${TMPDIR:-/tmp}/vigil-bench.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM
now() { date +%s.%N; }
load() { cut -d' ' -f1 /proc/loadavg; }
name=$(sed -n 's/^name *= *//p' "$sc" | head -1)
l0=$(load); t0=$(now)
"$bin/vigil-sim" "$sc" --out "$tmp/host" --no-baseline --quiet >/dev/null
t1=$(now)
ticks=$(awk -F';' 'END { print $1 * 10 }' "$tmp/host/$name/timeseries.csv")
rows="in-process;0;$t0;$t1;$l0;-
"
bad=0
for sel in 1 1,3,5 all; do
  d=$tmp/t$sel
  l=$(load); a=$(now)
  if "$bin/vigil-sim" "$sc" --out "$d" --no-baseline --quiet --target "$sel" \
      --target-image "$img" >/dev/null 2>"$tmp/err"; then
    same=yes
    for f in tracks.csv timeseries.csv idleness.csv summary.txt results.txt info.csv \
        intruders.csv vigil.lcmlog; do
      [ -f "$tmp/host/$name/$f" ] || continue
      cmp -s "$tmp/host/$name/$f" "$d/$name/$f" || { same="no ($f)"; break; }
    done
    k=$(grep -c '^\[uav' "$d/$name/target.txt" || true)
  else
    same="no (failed: $(head -1 "$tmp/err"))"; k=0
  fi
  b=$(now)
  [ "$same" = yes ] || bad=1
  rows="$rows--target $sel;$k;$a;$b;$l;$same
"
done
printf '%s' "$rows" | awk -F';' -v n="$ticks" -v lim="$limit" -v sc="$sc" -v bad="$bad" \
  -v l1="$(load)" -v cpus="$(getconf _NPROCESSORS_ONLN)" '
  BEGIN {
    printf "%s with emulated UAVs, %d ticks, %d CPUs, load average (1 min) at each start and %s at the end; no baseline runs\n", sc, n, cpus, l1
    printf "%-22s %8s %8s %10s %22s %6s  %s\n", "mode", "emulated", "wall s", "us / tick", "us / emulated UAV-tick", "load", "outputs identical"
  }
  {
    wall = $4 - $3
    if ($1 == "in-process") { mem = wall; per = "-" }
    else per = ($2 > 0) ? sprintf("%.1f", (wall - mem) / n / $2 * 1e6) : "-"
    printf "%-22s %8d %8.2f %10.1f %22s %6s  %s\n", $1, $2, wall, wall / n * 1e6, per, $5, $6
    if ($1 == "--target all") all = wall
  }
  END {
    ok = all <= lim
    printf "target: urban6 with all six UAVs emulated <= %s s (quiet machine): %.2f s: %s\n", lim, all, ok ? "met" : "NOT met"
    exit !(ok && bad == 0)
  }'
