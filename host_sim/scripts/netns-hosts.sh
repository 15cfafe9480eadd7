#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# host_sim/scripts/netns-hosts.sh BINDIR SCENARIO OUTDIR [--hosts H] [--cut K:AT:FOR]
#                                 [--duration S] [--seed N] [--quiet]
#                                 [--target SEL [--target-image ELF] [--qemu PATH]]
#
# A distributed run across emulated hosts: H + 1 network namespaces (the
# world's host and H node hosts, vigil-nodes' shards of the scenario's UAVs
# in order), each joined by a veth pair to one bridge in a namespace of its
# own, as machines on one switch are. LCM multicast with ttl = 1 crosses the
# bridge; nothing leaves the namespaces. --cut K:AT:FOR takes node host K's
# link down AT seconds of wall time after the world starts and up again FOR
# seconds later (ip link set down / up): its UAVs become silent failures,
# and when the link is back their node starts again and they rejoin. Prints
# each host's veth packet counters and the summary's lines on lost and
# rejoined UAVs. --target SEL: the nodes run those of their UAVs as
# emulated flight images (vigil-sim --distributed --target; no target.txt,
# the nodes do not know the world's output directory). Needs root (ip
# netns) and iproute2.
set -eu
CLI_NAME=netns-hosts.sh
CLI_USAGE="usage: netns-hosts.sh BINDIR SCENARIO OUTDIR [--hosts H] [--cut K:AT:FOR]
                      [--duration S] [--seed N] [--quiet]
                      [--target all|ID,ID,... [--target-image ELF] [--qemu PATH]]
       netns-hosts.sh --help | --version
  BINDIR  where vigil-sim and vigil-node are (build/sim); H: node hosts (3)"
. "$(dirname "$0")/../../tools/scripts/cli.sh"
for a in "$@"; do case $a in --help|-h|--version) cli_common "$a" ;; esac; done
if [ $# -lt 3 ]; then
  for a in "$@"; do case $a in -*) cli_bad "unknown option '$a'" ;; esac; done
  cli_bad "needs BINDIR, SCENARIO and OUTDIR"
fi
bin=$1 sc=$2 out=$3
shift 3
for a in "$bin" "$sc" "$out"; do
  case $a in -*) cli_bad "unknown option '$a' (BINDIR, SCENARIO and OUTDIR come first)" ;; esac
done
[ -x "$bin/vigil-sim" ] && [ -x "$bin/vigil-node" ] || cli_bad "'$bin': no vigil-sim and vigil-node there"
[ -f "$sc" ] || cli_bad "'$sc': no such scenario file"
hosts=3 cut="" opts="" topts=""
while [ $# -gt 0 ]; do
  case $1 in
    --hosts) [ $# -ge 2 ] || cli_bad "option '--hosts' needs a value"
             cli_uint --hosts "$2"; hosts=$2; shift ;;
    --cut) [ $# -ge 2 ] || cli_bad "option '--cut' needs a value"
           cut=$2; shift
           echo "$cut" | grep -Eq '^[0-9]+:[0-9]+(\.[0-9]+)?:[0-9]+(\.[0-9]+)?$' ||
             cli_bad "--cut $cut: expected K:AT:FOR (node host, seconds, seconds)" ;;
    --duration|--seed) [ $# -ge 2 ] || cli_bad "option '$1' needs a value"
           opts="$opts $1 $2"; shift ;;
    --quiet) opts="$opts --quiet" ;;
    --target|--target-image|--qemu) [ $# -ge 2 ] || cli_bad "option '$1' needs a value"
           case $2 in *' '*) cli_bad "$1 '$2': no blanks" ;; esac
           topts="$topts $1 $2"; shift ;;
    *) cli_bad "unknown option '$1'" ;;
  esac
  shift
done
ids=$(awk '/^\[/{s=$0} s=="[uav]" && $1=="id"{print $3}' "$sc")
n=$(echo $ids | wc -w)
[ "$hosts" -ge 1 ] && [ "$hosts" -le "$n" ] || cli_bad "--hosts $hosts: 1 to $n (the scenario's UAVs)"
ck=${cut%%:*}
if [ -n "$cut" ] && { [ "$ck" -lt 1 ] || [ "$ck" -gt "$hosts" ]; }; then
  cli_bad "--cut $cut: node host 1 to $hosts"
fi
tag=vh$$
sw=$tag-sw
all="$sw $tag-w"
k=1
while [ $k -le "$hosts" ]; do all="$all $tag-$k"; k=$((k + 1)); done
pids=""
cleanup() {
  for p in $pids; do kill "$p" 2>/dev/null || true; done
  for x in $all; do ip netns del "$x" 2>/dev/null || true; done
}
trap cleanup EXIT INT TERM
for x in $all; do
  ip netns add "$x" 2>/dev/null || { echo "netns-hosts: cannot create network namespaces (needs root and iproute2); not run" >&2; exit 1; }
done
ip -n $sw link add br0 type bridge mcast_snooping 0
ip -n $sw link set br0 up
i=1
for h in w $(k=1; while [ $k -le "$hosts" ]; do echo $k; k=$((k + 1)); done); do
  ns=$tag-$h
  ip -n $sw link add p$h type veth peer name v0 netns "$ns"
  ip -n $sw link set p$h master br0 up
  ip -n "$ns" addr add 10.199.1.$i/24 dev v0
  ip -n "$ns" link set lo up
  ip -n "$ns" link set v0 up
  ip -n "$ns" route add 224.0.0.0/4 dev v0
  i=$((i + 1))
done
url='udpm://239.255.76.67:7667?ttl=1&recv_buf_size=4194304'
# the UAVs in order, split into H shards as even as can be
k=1 j=0 list=""
for id in $ids; do
  j=$((j + 1))
  list="$list${list:+,}$id"
  if [ $((j * hosts)) -ge $((k * n)) ]; then
    echo "netns-hosts: node host $k (10.199.1.$((k + 1))): UAVs $list"
    # shellcheck disable=SC2086
    ip netns exec $tag-$k "$bin/vigil-node" "$sc" --uavs "$list" --lcm "$url" $topts \
      2>>"${TMPDIR:-/tmp}/$tag-node$k.err" &
    pids="$pids $!"
    k=$((k + 1)) list=""
  fi
done
echo "netns-hosts: the world on 10.199.1.1"
rc=0
# shellcheck disable=SC2086
ip netns exec $tag-w "$bin/vigil-sim" "$sc" --out "$out" --lcm "$url" --distributed --shards 0 \
  --no-baseline $opts $topts &
world=$!
if [ -n "$cut" ]; then
  rest=${cut#*:}; at=${rest%%:*}; for=${rest#*:}
  sleep "$at"
  if kill -0 $world 2>/dev/null; then
    echo "netns-hosts: node host $ck's link down"
    ip -n $tag-$ck link set v0 down
    sleep "$for"
    ip -n $tag-$ck link set v0 up
    ip -n $tag-$ck route add 224.0.0.0/4 dev v0 2>/dev/null || true
    echo "netns-hosts: node host $ck's link up"
  fi
fi
wait $world || rc=$?
k=1
while [ $k -le "$hosts" ]; do
  echo "netns-hosts: node host $k, v0: $(ip -n $tag-$k -s link show v0 | awk '/RX:/{getline; r=$2} /TX:/{getline; t=$2} END { print r " packets in, " t " out" }')"
  [ -s "${TMPDIR:-/tmp}/$tag-node$k.err" ] && sed "s/^/  node host $k: /" "${TMPDIR:-/tmp}/$tag-node$k.err"
  rm -f "${TMPDIR:-/tmp}/$tag-node$k.err"
  k=$((k + 1))
done
name=$(sed -n 's/^name *= *//p' "$sc" | head -1)
grep -E 'node lost|vigil-node\(s\) lost|rejoined' "$out/$name/summary.txt" 2>/dev/null | sed 's/^/netns-hosts: /' || true
[ $rc -eq 0 ] || { echo "netns-hosts: the world failed ($rc)"; exit 1; }
