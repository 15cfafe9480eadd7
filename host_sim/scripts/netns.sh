#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# host_sim/scripts/netns.sh BINDIR SCENARIO OUTDIR [vigil-sim options...]
#
# Distributed run over udpm: the world (vigil-sim --distributed), which
# starts its vigil-node shards itself (--shards K, default one per CPU but
# the world's),
# inside a private network namespace where only loopback exists (multicast
# must never reach a real interface). Re-executes itself under `unshare -n`
# when not already inside one.
set -eu
CLI_NAME=netns.sh
CLI_USAGE="usage: netns.sh BINDIR SCENARIO OUTDIR [--seed N] [--duration S] [--quiet]
                 [--no-log] [--no-gif] [--no-baseline] [--no-windows] [--shards K] [--control-key FILE]
                 [--target all|ID,ID,... [--target-image ELF] [--qemu PATH] [--target-icount SHIFT]
                  [--target-fault SPEC]...]
       netns.sh --help | --version
  BINDIR  where vigil-sim and vigil-node are (build/sim); the options go to vigil-sim
  --target: the nodes run those UAVs as emulated flight images (vigil-sim --distributed --target)"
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
# the options vigil-sim takes here, checked before any process starts
i=1
while [ $i -le $# ]; do
  eval "a=\${$i}"
  case $a in
    --quiet|--no-log|--no-gif|--no-baseline|--no-windows) ;;
    --seed|--duration|--shards|--control-key|--target|--target-image|--qemu|--target-icount|--target-fault)
      [ $i -lt $# ] || cli_bad "option '$a' needs a value"
      i=$((i + 1)); eval "v=\${$i}"
      case $a in --seed|--shards|--target-icount) cli_uint "$a" "$v" ;; --duration) cli_pos --duration "$v" ;; esac ;;
    *) cli_bad "unknown option '$a'" ;;
  esac
  i=$((i + 1))
done
url=${VIGIL_LCM_URL:-udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304}
if [ "${VIGIL_IN_NETNS:-}" != 1 ]; then
  exec unshare -n env VIGIL_IN_NETNS=1 sh -c \
    'ip link set lo up && ip route add 224.0.0.0/4 dev lo && exec "$0" "$@"' \
    "$0" "$bin" "$sc" "$out" "$@"
fi
# no sleep: the world waits for every node's hello before tick 0
exec "$bin/vigil-sim" "$sc" --out "$out" --lcm "$url" --distributed "$@"
