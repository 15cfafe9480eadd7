#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tools/bench/check-bench-grid.sh - `make bench-grid MAPS=<dir>` on a directory of
# broken map files next to good ones (run by `make bench-grid-check`):
#   - each broken file gets exactly one line naming it and the reason
#     (every cell blocked, disconnected, a single free cell, empty,
#     malformed, a directory named *.map, and unreadable when not run as
#     root);
#   - a file without the .map suffix is reported as ignored, once;
#   - every good map still runs (its rows are in the Maps table);
#   - the exit status is non-zero, with bit 1 (maps refused) set;
#   - a target miss alone (few seeds, good maps only) exits with status 1;
#   - pg_opt refuses the maps without a search, with the reason.
set -u
MAKE=${MAKE:-make}
BUILD=${BUILD:-build}
D=$BUILD/bench-grid-check
BENCH=$BUILD/rel/bench_grid
fail() { echo "check-bench-grid: FAILED: $*"; exit 1; }

rm -rf "$D"
mkdir -p "$D/maps" "$D/good"
cp tests/fixtures/grids/m0-4-4.map tests/fixtures/grids/m1-6-6.map "$D/maps/"
cp tests/fixtures/grids/m0-4-4.map tests/fixtures/grids/m1-6-6.map "$D/good/"
hdr() { printf 'type octile\nheight %s\nwidth %s\nmap\n' "$1" "$2"; }
{ hdr 3 3; printf '@@@\n@@@\n@@@\n'; } >"$D/maps/all-blocked.map"
{ hdr 3 4; printf '..@.\n..@.\n..@.\n'; } >"$D/maps/disconnected.map"
{ hdr 1 1; printf '.\n'; } >"$D/maps/one-cell.map"
{ hdr 2 3; printf '...\n.x.\n'; } >"$D/maps/malformed.map"
: >"$D/maps/empty.map"
mkdir "$D/maps/a-directory.map"
echo "not a map" >"$D/maps/notes.txt"
expect="all-blocked:every cell of the 3x3 map is blocked
disconnected:free cells are not connected: 2 components
one-cell:single free cell
malformed:line 6, column 2: unknown map character 'x'
empty:empty file
a-directory:read error: Is a directory"
if [ "$(id -u)" != 0 ]; then
  { hdr 2 2; printf '..\n..\n'; } >"$D/maps/unreadable.map"
  chmod 000 "$D/maps/unreadable.map"
  expect="$expect
unreadable:cannot open: Permission denied"
fi

"$MAKE" --no-print-directory -s BUILD="$BUILD" bench-grid MAPS="$D/maps" \
  >"$D/out.txt" 2>"$D/err.txt"
rc=$?
[ $rc -ne 0 ] || fail "make bench-grid exited 0 with broken maps"
grep "^bench-grid:" "$D/err.txt"
echo "$expect" | while IFS=: read -r name why; do
  n=$(grep -c "$D/maps/$name.map" "$D/err.txt")
  [ "$n" -eq 1 ] || fail "$name.map: $n messages naming it, expected 1"
  grep "skipped $D/maps/$name.map: " "$D/err.txt" | grep -qF "$why" ||
    fail "$name.map: the message does not say '$why'"
done || exit 1
grep -q "^bench-grid: ignored 1 entry of $D/maps without the .map suffix: notes.txt$" \
  "$D/err.txt" || fail "notes.txt not reported as ignored"
grep -q "see message above" "$D/out.txt" "$D/err.txt" && fail "a message points at nothing"
for m in m0-4-4 m1-6-6; do
  grep -q "^$m  " "$D/out.txt" || fail "good map $m did not run"
done
grep -q "map file(s) of $D/maps refused" "$D/out.txt" || fail "no summary of refused maps"
"$BENCH" "$D/maps" >/dev/null 2>&1
rc=$?
[ $((rc & 2)) -eq 2 ] || fail "bench_grid exit status $rc without bit 1 (maps refused)"
echo "check-bench-grid: broken maps: one message each, good maps ran, exit status $rc"

# A target missed: 2 seeds put Node Count outside 15 % of Table II.
"$BENCH" -s 2 -S 1 "$D/good" >"$D/miss.txt" 2>&1
rc=$?
[ $rc -eq 1 ] || fail "a missed target gave exit status $rc, expected 1"
grep -q "MISSED" "$D/miss.txt" || fail "exit status 1 without a MISSED line"
echo "check-bench-grid: a missed target alone exits with status 1"
# pg_opt refuses the same maps, each with its reason and exit status 1.
for name in all-blocked disconnected one-cell empty; do
  "$BUILD/rel/pg_opt" "$D/maps/$name.map" >/dev/null 2>"$D/pg.txt"
  rc=$?
  why=$(echo "$expect" | grep "^$name:" | cut -d: -f2-)
  [ $rc -eq 1 ] || fail "pg_opt $name.map: exit status $rc, expected 1"
  grep -qF "$why" "$D/pg.txt" || fail "pg_opt $name.map: no message saying '$why'"
done
echo "check-bench-grid: pg_opt refuses all-blocked, disconnected, one-cell and empty maps"
chmod -R u+rw "$D" 2>/dev/null
echo "check-bench-grid: passed"
