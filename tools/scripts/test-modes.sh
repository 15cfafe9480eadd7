#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tools/scripts/test-modes.sh BINDIR [SLICE/SLICES] - every mission in every
# mode: each mission of the matrix runs in-process, then distributed (one
# vigil-node shard per UAV, and 2 shards), with UAV 1 on an emulated
# Cortex-M4 (--target 1), and distributed on 2 shards with UAV 1 emulated
# in its node (dist+target: --distributed --target 1), and each run's
# outputs are compared byte for byte
# with the in-process run's. Prints the table mission x mode.
#
# Compared: every file the in-process run writes, but those that describe
# the run itself: wallclock.txt (wall time), control.txt and target.txt
# (the mode's own report), summary.txt and replay.html (which quote them),
# and in results.txt the keys only one mode writes (n_lost, ...): the keys
# both write are compared. A cell reads "same", "DIFF: <files>", "failed"
# (the run exited non-zero: its last error line follows the table) or
# "refused" (the mode refuses the mission with a message: not built yet).
# Exits 1 on any DIFF or failed cell, and on a refused one with
# MODES_STRICT=1. SLICE/SLICES runs every SLICES-th mission from SLICE
# (1-based), so CI can run the matrix in parts.
set -eu
bin=${1:?usage: test-modes.sh BINDIR [SLICE/SLICES]}
slice=${2:-1/1}
k=${slice%/*}; nk=${slice#*/}
dur=${MODES_DURATION:-600}
img=${MODES_IMAGE:-$(dirname "$bin")/arm/uav.elf}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/vigil-modes.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM
if unshare -n true 2>/dev/null; then ns="unshare -n"; else ns="unshare -rn"; fi
# mission;scenario;extra options (no blanks inside one option)
missions="patrol;host_sim/scenarios/urban6.ini;
polygon;host_sim/scenarios/urban6-poly.ini;
perimeter;host_sim/scenarios/perimeter6.ini;
grid;host_sim/scenarios/grid12.ini;
responders;host_sim/scenarios/urban6-respond.ini;
tamper;tests/fixtures/sim/tamper.ini;
radio-models;tests/fixtures/sim/radio_all.ini;
radio-key;$tmp/urban6-key.ini;
autopilot;host_sim/scenarios/urban6-px4.ini;"
modes="dist-1 dist-2 target-1 dist+target"
sed 's/^\[radio\]/[radio]\nkey = 00112233445566778899aabbccddeeff/' host_sim/scenarios/urban6.ini > "$tmp/urban6-key.ini"
refusal='in-process\|--target\|--distributed\|refuse\|not supported'
run() { # mode scenario outdir extra...
  m=$1; sc=$2; o=$3; shift 3
  case $m in
    inproc) $ns "$bin/vigil-sim" "$sc" --out "$o" --duration "$dur" --no-baseline --no-gif --quiet "$@" ;;
    dist-1) n=$(awk '/^\[/{s=$0} s=="[uav]" && $1=="id"{c++} END { print c + 0 }' "$sc")
            host_sim/scripts/netns.sh "$bin" "$sc" "$o" --shards "$n" --duration "$dur" --no-baseline --no-gif --quiet "$@" ;;
    dist-2) host_sim/scripts/netns.sh "$bin" "$sc" "$o" --shards 2 --duration "$dur" --no-baseline --no-gif --quiet "$@" ;;
    target-1) $ns "$bin/vigil-sim" "$sc" --out "$o" --duration "$dur" --no-baseline --no-gif --quiet \
                --target 1 --target-image "$img" "$@" ;;
    dist+target) host_sim/scripts/netns.sh "$bin" "$sc" "$o" --shards 2 --duration "$dur" --no-baseline --no-gif --quiet \
                --target 1 --target-image "$img" "$@" ;;
  esac
}
keys() { grep -v '^#' "$1" | sed 's/ *=.*//' | sort; }
compare() { # refdir dir -> prints the differing files, nothing when same
  for f in "$1"/*; do
    b=$(basename "$f")
    case $b in wallclock.txt|control.txt|target.txt|summary.txt|replay.html) continue ;; esac
    if [ ! -e "$2/$b" ]; then printf ' %s(missing)' "$b"; continue; fi
    if [ "$b" = results.txt ]; then
      keys "$f" > "$tmp/k1"; keys "$2/$b" > "$tmp/k2"
      comm -12 "$tmp/k1" "$tmp/k2" > "$tmp/kc"
      awk -F' = ' 'NR==FNR { c[$1] = 1; next } ($1 in c)' "$tmp/kc" "$f" > "$tmp/r1"
      awk -F' = ' 'NR==FNR { c[$1] = 1; next } ($1 in c)' "$tmp/kc" "$2/$b" > "$tmp/r2"
      cmp -s "$tmp/r1" "$tmp/r2" || printf ' %s' "$b"
    else
      cmp -s "$f" "$2/$b" || printf ' %s' "$b"
    fi
  done
}
rows=""; errs=""; bad=0; refused=0; i=0
IFS_=$IFS
printf '%s\n' "$missions" > "$tmp/missions"
while IFS=';' read -r name sc extra; do
  i=$((i + 1))
  [ $(( (i - k) % nk )) -eq 0 ] || continue
  IFS=$IFS_
  label=$(sed -n 's/^name *= *//p' "$sc" | head -1)
  # shellcheck disable=SC2086
  if ! run inproc "$sc" "$tmp/$name-inproc" $extra > "$tmp/err" 2>&1; then
    rows="$rows$name;in-process failed"; errs="$errs$name in-process: $(tail -1 "$tmp/err")
"; bad=1; continue
  fi
  row="$name"
  for m in $modes; do
    o="$tmp/$name-$m"
    # shellcheck disable=SC2086
    if run "$m" "$sc" "$o" $extra > "$tmp/err" 2>&1; then
      d=$(compare "$tmp/$name-inproc/$label" "$o/$label")
      if [ -z "$d" ]; then cell=same; else cell="DIFF:$d"; bad=1; fi
    elif grep -q -e "$refusal" "$tmp/err"; then
      cell=refused; refused=1; errs="$errs$name $m: $(grep -e "$refusal" "$tmp/err" | head -1)
"
    else
      cell=failed; bad=1; errs="$errs$name $m: $(tail -1 "$tmp/err")
"
    fi
    row="$row;$cell"
  done
  rows="$rows$row
"
done < "$tmp/missions"
echo "every mission in every mode: ${dur} s of each scenario, outputs against the in-process run (slice $slice)"
printf '%s' "$rows" | awk -F';' -v modes="$modes" '
  BEGIN { n = split(modes, m, " "); printf "%-14s", "mission"; for (j = 1; j <= n; j++) printf " | %-12s", m[j]; printf "\n" }
  { printf "%-14s", $1; for (j = 2; j <= NF; j++) printf " | %-12s", $j; printf "\n" }'
[ -z "$errs" ] || printf '\n%s' "$errs"
if [ "$bad" -ne 0 ]; then echo "test-modes: FAILED (a mode differs or failed)"; exit 1; fi
if [ "$refused" -ne 0 ] && [ "${MODES_STRICT:-0}" = 1 ]; then echo "test-modes: FAILED (a mode refuses a mission)"; exit 1; fi
echo "test-modes: no mode differs$( [ "$refused" -eq 0 ] || echo '; refused cells are missions a mode does not run yet')"
