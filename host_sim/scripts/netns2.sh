#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# host_sim/scripts/netns2.sh BINDIR SCENARIO [OUTDIR]
#
# Two emulated hosts: network namespaces vigil-a-PID and vigil-b-PID joined
# by a veth pair (10.199.0.1 <-> 10.199.0.2), nothing else. The first half
# of the scenario's UAVs run as one vigil-node shard on host A, the rest as
# another with the world (vigil-sim --distributed) on host B, over udpm
# with ttl=1 so
# multicast crosses the veth. Prints the veth packet counters (the frames
# crossing hosts) and checks the metrics against the in-process run.
set -eu
CLI_NAME=netns2.sh
CLI_USAGE="usage: netns2.sh BINDIR SCENARIO [OUTDIR]
       netns2.sh --help | --version
  BINDIR  where vigil-sim and vigil-node are (build/sim); OUTDIR: out/netns2"
. "$(dirname "$0")/../../tools/scripts/cli.sh"
for a in "$@"; do
  case $a in
    --help|-h|--version) cli_common "$a" ;;
    -*) cli_bad "unknown option '$a'" ;;
  esac
done
[ $# -ge 2 ] || cli_bad "needs BINDIR and SCENARIO"
[ $# -le 3 ] || cli_bad "'$4': one output folder only"
bin=$1 sc=$2 out=${3:-out/netns2}
[ -x "$bin/vigil-sim" ] && [ -x "$bin/vigil-node" ] || cli_bad "'$bin': no vigil-sim and vigil-node there"
[ -f "$sc" ] || cli_bad "'$sc': no such scenario file"
a=vigil-a-$$
b=vigil-b-$$
cleanup() {
  ip netns del "$a" 2>/dev/null || true
  ip netns del "$b" 2>/dev/null || true
}
trap cleanup EXIT INT TERM
if ! ip netns add "$a" 2>/dev/null || ! ip netns add "$b" 2>/dev/null; then
  echo "netns2: cannot create network namespaces (needs root and iproute2); not run" >&2
  exit 1
fi
ip -n "$a" link add va type veth peer name vb netns "$b"
ip -n "$a" addr add 10.199.0.1/24 dev va
ip -n "$b" addr add 10.199.0.2/24 dev vb
for x in "$a va" "$b vb"; do
  set -- $x
  ip -n "$1" link set lo up
  ip -n "$1" link set "$2" up
  ip -n "$1" route add 224.0.0.0/4 dev "$2"
done
url='udpm://239.255.76.67:7667?ttl=1&recv_buf_size=4194304'
ids=$(awk '/^\[/{s=$0} s=="[uav]" && $1=="id"{print $3}' "$sc")
n=$(echo $ids | wc -w)
# one shard per host: the first half on A, the rest on B
k=0 la="" lb=""
for id in $ids; do
  k=$((k + 1))
  if [ $k -le $((n / 2)) ]; then la="$la${la:+,}$id"; else lb="$lb${lb:+,}$id"; fi
done
echo "netns2: UAVs $la on host A, $lb on host B"
pids=""
ip netns exec "$a" "$bin/vigil-node" "$sc" --uavs "$la" --lcm "$url" &
pids="$pids $!"
ip netns exec "$b" "$bin/vigil-node" "$sc" --uavs "$lb" --lcm "$url" &
pids="$pids $!"
sleep 0.5
echo "netns2: world and radio on host B"
rc=0
ip netns exec "$b" "$bin/vigil-sim" "$sc" --out "$out/two-hosts" --lcm "$url" --distributed --shards 0 --quiet || rc=$?
for p in $pids; do wait "$p" || rc=1; done
echo "netns2: veth counters on host A (every frame of A's UAVs crossed it):"
ip -n "$a" -s link show va | sed 's/^/    /'
[ $rc -eq 0 ] || { echo "netns2: distributed run failed"; exit 1; }
"$bin/vigil-sim" "$sc" --out "$out/in-process" --quiet
name=$(sed -n 's/^name *= *//p' "$sc" | head -1)
if cmp -s "$out/two-hosts/$name/tracks.csv" "$out/in-process/$name/tracks.csv" &&
   cmp -s "$out/two-hosts/$name/timeseries.csv" "$out/in-process/$name/timeseries.csv"; then
  echo "netns2: two-host run and in-process run give identical tracks and metrics"
else
  echo "netns2: two-host run differs from the in-process run"; exit 1
fi
sed -n '1,40p' "$out/two-hosts/$name/summary.txt"
