#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# check-cycles.sh WHAT OBJ...: fails when two of the objects call into each
# other (A uses a symbol B defines and B one A defines): each file of the
# core and of the harness is one job, and jobs call downwards only. Run by
# make test on the core's objects and by make test-sim on the harness's.
set -eu
what=$1; shift
dir=$(mktemp -d "${TMPDIR:-/tmp}/vigil-cycles.XXXXXX")
trap 'rm -rf "$dir"' EXIT
i=0
for o in "$@"; do
  i=$((i + 1))
  nm --defined-only "$o" | awk 'NF == 3 && $2 ~ /[TDBRC]/ { print $3 }' | sort -u > "$dir/def.$i"
  nm -u "$o" | awk '{ print $NF }' | sort -u > "$dir/und.$i"
done
status=0 i=0
for a in "$@"; do
  i=$((i + 1)) j=0
  for b in "$@"; do
    j=$((j + 1))
    [ "$j" -gt "$i" ] || continue
    ab=$(comm -12 "$dir/und.$i" "$dir/def.$j" | head -2 | tr '\n' ' ')
    ba=$(comm -12 "$dir/und.$j" "$dir/def.$i" | head -2 | tr '\n' ' ')
    if [ -n "$ab" ] && [ -n "$ba" ]; then
      echo "check-cycles: $a and $b call into each other ($ab/ $ba)"
      status=1
    fi
  done
done
[ $status -eq 0 ] && echo "check-cycles: $what: $# objects, no two call into each other"
exit $status
