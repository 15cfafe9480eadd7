#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# The command line of every program a user runs (vigil-sim, vigil-node,
# vigil-sweep, vigil-logcheck, vigil-replay, vigil-mav, bench-sim, the plot
# scripts, the namespace scripts): --version prints "PROGRAM X.Y.Z" (the version in
# include/vigil/version.h) on stdout and exits 0; --help prints the usage
# on stdout and exits 0; an unknown or malformed option is named on the
# first line of stderr ("PROGRAM: ..."), the usage follows, exit 2, and
# nothing is run.
. tests/support/lib.sh
want=$(awk '$1 == "#define" && $2 ~ /^VIGIL_VERSION_(MAJOR|MINOR|PATCH)$/ {
  v = v s $3; s = "." } END { print v }' include/vigil/version.h)
[ -n "$want" ] || bad "no version in include/vigil/version.h"

# cli NAME NOARGS COMMAND...: --version, --help, an unknown option; with
# NOARGS = usage also no arguments at all (a usage error), with NOARGS =
# runs not (the program has work to do without any)
cli() {
  name=$1 noargs=$2; shift 2
  echo "$name"
  out=$("$@" --version 2>"$TMP/err"); rc=$?
  if [ $rc -eq 0 ] && [ "$out" = "$name $want" ] && [ ! -s "$TMP/err" ]; then
    ok "--version: '$out', exit 0"
  else bad "--version: '$out' (want '$name $want'), exit $rc, stderr '$(cat "$TMP/err")'"; fi
  out=$("$@" --help 2>"$TMP/err"); rc=$?
  if [ $rc -eq 0 ] && echo "$out" | grep -q "^usage: $name " && [ ! -s "$TMP/err" ]; then
    ok "--help: the usage on stdout, exit 0"
  else bad "--help: exit $rc, stdout '$out', stderr '$(cat "$TMP/err")'"; fi
  bad_option "$name" "unknown option '--no-such-option'" "$@" --no-such-option
  if [ "$noargs" = usage ]; then
    out=$("$@" 2>"$TMP/err"); rc=$?
    if [ $rc -eq 2 ] && [ -z "$out" ] && grep -q "^usage: $name " "$TMP/err"; then
      ok "no arguments: the usage on stderr, exit 2"
    else bad "no arguments: exit $rc, stdout '$out', stderr '$(cat "$TMP/err")'"; fi
  fi
}
# bad_option NAME MESSAGE COMMAND...: exit 2, nothing on stdout, stderr's
# first line "NAME: MESSAGE", the usage after it
bad_option() {
  name=$1 msg=$2; shift 2
  out=$("$@" 2>"$TMP/err"); rc=$?
  first=$(head -n 1 "$TMP/err")
  if [ $rc -eq 2 ] && [ -z "$out" ] && [ "$first" = "$name: $msg" ] &&
      sed -n 2p "$TMP/err" | grep -q "^usage: $name "; then
    ok "'$(echo "$@" | sed 's/.* \(--[a-z-]*\)/\1/')': '$first', the usage, exit 2"
  else bad "$*: exit $rc, stdout '$out', stderr '$(cat "$TMP/err")' (want '$name: $msg')"; fi
}

sc=host_sim/scenarios/urban6.ini
cli vigil-sim usage "$SIM"
bad_option vigil-sim "--seed 'x': not an unsigned 64-bit integer" "$SIM" $sc --out "$TMP/o" --seed x
bad_option vigil-sim "--duration '-1': not a number of seconds in [0.1, 1e7]" "$SIM" $sc --out "$TMP/o" --duration -1
bad_option vigil-sim "option '--out' needs a value" "$SIM" $sc --out
[ ! -e "$TMP/o" ] && ok "vigil-sim: nothing written after a usage error" || bad "vigil-sim wrote $TMP/o"

cli vigil-node usage "$BUILD/sim/vigil-node"
uavs_msg="expected UAV ids in 1 .. 65534 and ranges A-B (A <= B), separated by commas"
bad_option vigil-node "--uavs 'x': $uavs_msg" "$BUILD/sim/vigil-node" $sc --id x --lcm udpm://239.255.76.67:7667
bad_option vigil-node "--uavs '0': $uavs_msg" "$BUILD/sim/vigil-node" $sc --id 0
bad_option vigil-node "--uavs '3-1': $uavs_msg" "$BUILD/sim/vigil-node" $sc --uavs 3-1
bad_option vigil-node "one --uavs (or --id) only" "$BUILD/sim/vigil-node" $sc --uavs 1 --id 2

cli vigil-replay usage "$BUILD/sim/vigil-replay"
bad_option vigil-replay "unknown option '--bogus'" "$BUILD/sim/vigil-replay" "$TMP" --bogus

cli vigil-mav usage "$BUILD/sim/vigil-mav"
bad_option vigil-mav "unknown option '--bogus'" "$BUILD/sim/vigil-mav" decode --bogus
bad_option vigil-mav "option '--key' needs a value" "$BUILD/sim/vigil-mav" decode --key

cli vigil-sweep usage sh host_sim/apps/vigil-sweep
bad_option vigil-sweep "--jobs '0': expected a positive integer" sh host_sim/apps/vigil-sweep host_sim/sweeps/team.ini --jobs 0
bad_option vigil-sweep "--jobs 'x': expected a positive integer" sh host_sim/apps/vigil-sweep host_sim/sweeps/team.ini --jobs x
bad_option vigil-sweep "option '--out' needs a value" sh host_sim/apps/vigil-sweep host_sim/sweeps/team.ini --out

cli vigil-logcheck runs "$BUILD/sim/vigil-logcheck"
bad_option vigil-logcheck "--expect 'x': expected an integer in 0 .. 1000000000" "$BUILD/sim/vigil-logcheck" --expect x
bad_option vigil-logcheck "--idle '-1': expected an integer in 1 .. 86400" "$BUILD/sim/vigil-logcheck" --idle -1
bad_option vigil-logcheck "option '--lcm' needs a value" "$BUILD/sim/vigil-logcheck" --lcm

B=$BUILD/sim/bench-sim
if [ -x "$B" ]; then
  cli bench-sim runs "$B"
  bad_option bench-sim "--only 'x': expected an integer in 1 .. 65534" "$B" --only x
  bad_option bench-sim "--model '9': expected an integer in 0 .. 6" "$B" --model 9
else bad "no $B (make bench-sim builds it; make test-sim does)"; fi

cli plot_sim.sh usage sh tools/plot/plot_sim.sh
bad_option plot_sim.sh "'$TMP/none': no such folder" sh tools/plot/plot_sim.sh "$TMP/none"
cli plot_swarm.sh usage sh tools/plot/plot_swarm.sh
bad_option plot_swarm.sh "--frame 'x': not a frame number" sh tools/plot/plot_swarm.sh "$TMP" --frame x "$TMP/f.png"
bad_option plot_swarm.sh "option '--frame' needs a frame number and a file" sh tools/plot/plot_swarm.sh "$TMP" --frame 3
cli plot_respond.sh usage sh tools/plot/plot_respond.sh
bad_option plot_respond.sh "'$TMP/none': no such folder" sh tools/plot/plot_respond.sh "$TMP/none"

# the namespace scripts check their command line before any namespace or process
cli netns.sh usage sh host_sim/scripts/netns.sh
bad_option netns.sh "--seed 'x': expected an unsigned integer" sh host_sim/scripts/netns.sh "$BUILD/sim" $sc "$TMP/n" --seed x
bad_option netns.sh "--duration '-1': expected a positive number" sh host_sim/scripts/netns.sh "$BUILD/sim" $sc "$TMP/n" --duration -1
bad_option netns.sh "unknown option '--jobs'" sh host_sim/scripts/netns.sh "$BUILD/sim" $sc "$TMP/n" --jobs 2
bad_option netns.sh "'$TMP': no vigil-sim and vigil-node there" sh host_sim/scripts/netns.sh "$TMP" $sc "$TMP/n"
cli netns2.sh usage sh host_sim/scripts/netns2.sh
bad_option netns2.sh "'$TMP/none.ini': no such scenario file" sh host_sim/scripts/netns2.sh "$BUILD/sim" "$TMP/none.ini"
cli netns-hosts.sh usage sh host_sim/scripts/netns-hosts.sh
bad_option netns-hosts.sh "--cut 9:1:1: node host 1 to 3" sh host_sim/scripts/netns-hosts.sh "$BUILD/sim" $sc "$TMP/n" --cut 9:1:1
bad_option netns-hosts.sh "--cut x: expected K:AT:FOR (node host, seconds, seconds)" sh host_sim/scripts/netns-hosts.sh "$BUILD/sim" $sc "$TMP/n" --cut x
bad_option netns-hosts.sh "unknown option '--jobs'" sh host_sim/scripts/netns-hosts.sh "$BUILD/sim" $sc "$TMP/n" --jobs 2
[ ! -e "$TMP/n" ] && ok "netns.sh: nothing written after a usage error" || bad "netns.sh wrote $TMP/n"
finish
