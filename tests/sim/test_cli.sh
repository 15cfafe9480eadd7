#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# The programs' command lines: --version prints "PROGRAM X.Y.Z" (the version
# in include/vigil/version.h) on stdout and exits 0; --help prints the usage
# on stdout and exits 0; an unknown option is named on stderr, exit 2.
. tests/support/lib.sh
want=$(awk '$1 == "#define" && $2 ~ /^VIGIL_VERSION_(MAJOR|MINOR|PATCH)$/ {
  v = v s $3; s = "." } END { print v }' include/vigil/version.h)
[ -n "$want" ] || bad "no version in include/vigil/version.h"

# cli NAME COMMAND...: the checks above for one program
cli() {
  name=$1; shift
  echo "$name"
  out=$("$@" --version 2>"$TMP/err"); rc=$?
  if [ $rc -eq 0 ] && [ "$out" = "$name $want" ] && [ ! -s "$TMP/err" ]; then
    ok "--version: '$out', exit 0"
  else bad "--version: '$out' (want '$name $want'), exit $rc, stderr '$(cat "$TMP/err")'"; fi
  out=$("$@" --help 2>"$TMP/err"); rc=$?
  if [ $rc -eq 0 ] && echo "$out" | grep -q "^usage: $name " && [ ! -s "$TMP/err" ]; then
    ok "--help: the usage on stdout, exit 0"
  else bad "--help: exit $rc, stdout '$out', stderr '$(cat "$TMP/err")'"; fi
  out=$("$@" --no-such-option 2>"$TMP/err"); rc=$?
  if [ $rc -eq 2 ] && [ -z "$out" ] && grep -q "unknown option '--no-such-option'" "$TMP/err" &&
      grep -q "^usage: $name " "$TMP/err"; then
    ok "an unknown option: named on stderr with the usage, exit 2"
  else bad "an unknown option: exit $rc, stdout '$out', stderr '$(cat "$TMP/err")'"; fi
  out=$("$@" 2>"$TMP/err"); rc=$?
  if [ $rc -eq 2 ] && [ -z "$out" ] && grep -q "^usage: $name " "$TMP/err"; then
    ok "no arguments: the usage on stderr, exit 2"
  else bad "no arguments: exit $rc, stdout '$out', stderr '$(cat "$TMP/err")'"; fi
}
cli vigil-sim "$SIM"
cli vigil-node "$BUILD/sim/vigil-node"
cli vigil-replay "$BUILD/sim/vigil-replay"
cli vigil-sweep sh host_sim/apps/vigil-sweep
finish
