#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# No output file is lost silently. vigil-sim writes into a fresh directory
# (DIR/.<name>.tmp-XXXXXX, see host_sim/apps/vigil_sim.c), so a file cannot be
# pointed at /dev/full from outside by a symbolic link; a small LD_PRELOAD
# library (built here from the text below) does it instead: the file whose
# base name is in VIGIL_TEST_FULL is opened as /dev/full (its writes fail
# with ENOSPC when the buffer is flushed, as on a full disk), the one in
# VIGIL_TEST_DENY is refused (EACCES). For each file, one at a time, the
# run must exit non-zero, name that file on stderr and leave the previous
# outputs as they were, patrolling_sim's files ([output] format = both)
# too. Also: --out under a regular file, and the summary
# printed into a full stdout; a figure plot_sim.sh cannot write. Uses the
# release binary (ASan refuses to be preloaded after).
. tests/support/lib.sh
cat > "$TMP/full.c" <<'EOF'
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef FILE *open_fn(const char *, const char *);

static FILE *redirect(const char *sym, const char *path, const char *mode)
{
    open_fn *real = (open_fn *)dlsym(RTLD_NEXT, sym);
    const char *full = getenv("VIGIL_TEST_FULL"), *deny = getenv("VIGIL_TEST_DENY");
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    if (mode[0] == 'w' || mode[0] == 'a') {
        if (full && strcmp(base, full) == 0)
            return real("/dev/full", mode);
        if (deny && strcmp(base, deny) == 0) {
            errno = EACCES;
            return NULL;
        }
    }
    return real(path, mode);
}

FILE *fopen(const char *path, const char *mode) { return redirect("fopen", path, mode); }
FILE *fopen64(const char *path, const char *mode) { return redirect("fopen64", path, mode); }
EOF
${CC:-cc} -shared -fPIC -O1 -o "$TMP/full.so" "$TMP/full.c" -ldl || { bad "cannot build the preload library"; finish; }

OUT=$TMP/out
EXTRA= # more options of every run
# run SCENARIO VAR FILE: one short run with VAR=FILE; status in $st, stderr in $TMP/err
run() {
  st=0
  env "$2=$3" LD_PRELOAD="$TMP/full.so" "$SIM" "host_sim/scenarios/$1.ini" --out "$OUT" \
    --quiet --duration 600 $EXTRA > /dev/null 2> "$TMP/err" || st=$?
}
# expect SCENARIO VAR FILE: the run fails and names FILE; the old outputs stay
expect() {
  run "$@"
  if [ "$st" -eq 0 ]; then
    bad "$1: $3 ($2): exit status 0"
  elif ! grep -q "$3" "$TMP/err"; then
    bad "$1: $3 ($2): exit $st but stderr does not name it: $(head -c 300 "$TMP/err")"
  elif ! cmp -s "$OUT/$1/results.txt" "$TMP/good-$1.txt"; then
    bad "$1: $3 ($2): the previous $OUT/$1 was changed"
  else
    ok "$1: $3 ($2): exit $st, $(grep "$3" "$TMP/err" | head -1)"
  fi
}

for s in urban6 urban6-respond urban6-poly; do
  # a good run first (through the preload library, nothing redirected)
  run "$s" VIGIL_TEST_FULL none
  if [ "$st" -ne 0 ] || [ ! -s "$OUT/$s/results.txt" ]; then
    bad "$s: the run with nothing redirected failed ($st): $(head -c 300 "$TMP/err")"
    continue
  fi
  cp "$OUT/$s/results.txt" "$TMP/good-$s.txt"
  files=$(cd "$OUT/$s" && ls)
  check "$(echo "$files" | wc -l) >= 15" "$s: $(echo "$files" | wc -l) output files"
  for f in $files; do
    expect "$s" VIGIL_TEST_FULL "$f"
  done
done
# a file that cannot be created (during the run, at the end, in respond.c)
for f in tracks.csv idleness_noncoop.csv vigil.lcmlog results.txt heatmap.csv wallclock.txt; do
  expect urban6 VIGIL_TEST_DENY "$f"
done
for f in respond_track.csv respond_events.csv respond.csv; do
  expect urban6-respond VIGIL_TEST_DENY "$f"
done
expect urban6-poly VIGIL_TEST_DENY polygons.csv
# patrolling_sim's files ([output] format = both), full and refused
EXTRA="--set output.format=both --duration 2000" # a complete patrol cycle: a report block
for f in experiments.txt 00000000_000001_idleness.csv 00000000_000001_timeresults.csv \
    00000000_000001_results.txt 00000000_000001_info.csv; do
  expect urban6 VIGIL_TEST_FULL "$f"
  expect urban6 VIGIL_TEST_DENY "$f"
done
EXTRA=

# target.txt (the emulated UAVs' statistics, written as they are stopped)
IMG=$BUILD/arm/uav.elf
if [ -f "$IMG" ]; then
  st=0
  VIGIL_TEST_FULL=target.txt LD_PRELOAD="$TMP/full.so" "$SIM" host_sim/scenarios/urban6.ini \
    --out "$OUT" --quiet --duration 100 --no-baseline --target 1 --target-image "$IMG" \
    > /dev/null 2> "$TMP/err" || st=$?
  if [ "$st" -ne 0 ] && grep -q "target.txt" "$TMP/err"; then
    ok "urban6 --target 1: target.txt (VIGIL_TEST_FULL): exit $st, $(grep target.txt "$TMP/err" | head -1)"
  else
    bad "urban6 --target 1: target.txt (VIGIL_TEST_FULL): exit $st, stderr: $(head -c 300 "$TMP/err")"
  fi
else
  bad "no flight image $IMG (make firmware)"
fi
# --out where no directory can be made: under a regular file
: > "$TMP/plain"
st=0
"$SIM" host_sim/scenarios/urban6.ini --out "$TMP/plain/sub" --quiet --duration 600 \
  > /dev/null 2> "$TMP/err" || st=$?
if [ "$st" -ne 0 ] && grep -q "$TMP/plain/sub" "$TMP/err"; then
  ok "--out under a regular file: exit $st, $(head -1 "$TMP/err")"
else
  bad "--out under a regular file: exit $st, stderr: $(head -c 300 "$TMP/err")"
fi
# the summary printed into a full standard output
st=0
"$SIM" host_sim/scenarios/urban6.ini --out "$OUT" --duration 600 > /dev/full 2> "$TMP/err" || st=$?
if [ "$st" -ne 0 ] && grep -q "standard output" "$TMP/err"; then
  ok "stdout on /dev/full: exit $st, $(grep "standard output" "$TMP/err" | head -1)"
else
  bad "stdout on /dev/full: exit $st, stderr: $(head -c 300 "$TMP/err")"
fi
# the figures: gnuplot does not report a failed write, plot_sim.sh must
"$SIM" host_sim/scenarios/urban6.ini --out "$TMP/fig" --quiet --no-gif --duration 600 > /dev/null ||
  bad "urban6 for the figures: vigil-sim failed"
ln -s /dev/full "$TMP/fig/urban6/map.png"
st=0
sh tools/plot/plot_sim.sh "$TMP/fig/urban6" > /dev/null 2> "$TMP/err" || st=$?
if [ "$st" -ne 0 ] && grep -q "map.png" "$TMP/err"; then
  ok "plot_sim.sh, map.png on /dev/full: exit $st, $(grep map.png "$TMP/err" | head -1)"
else
  bad "plot_sim.sh, map.png on /dev/full: exit $st, stderr: $(head -c 300 "$TMP/err")"
fi
# the responder figures and the animation, each on /dev/full; a short
# responder run (nobody has learnt of an event yet) still draws its time
# line (its empty plot once stopped gnuplot and left a 0-byte PNG)
"$SIM" host_sim/scenarios/urban6-respond.ini --out "$TMP/fig" --quiet --duration 900 > /dev/null ||
  bad "urban6-respond for the figures: vigil-sim failed"
R=$TMP/fig/urban6-respond
st=0
sh tools/plot/plot_respond.sh "$R" > /dev/null 2> "$TMP/err" || st=$?
if [ "$st" -eq 0 ] && [ "$(tail -c 8 "$R/respond_timeline.png" | od -An -tx1 | tr -d ' \n')" = 49454e44ae426082 ]; then
  ok "plot_respond.sh after 900 s: respond_timeline.png whole ($(wc -c < "$R/respond_timeline.png") B)"
else
  bad "plot_respond.sh after 900 s: exit $st, stderr: $(head -c 300 "$TMP/err")"
fi
for f in respond_timeline.png swarm.gif; do
  rm -f "$R/$f" && ln -s /dev/full "$R/$f"
  case $f in swarm.gif) cmd=tools/plot/plot_swarm.sh ;; *) cmd=tools/plot/plot_respond.sh ;; esac
  st=0
  sh $cmd "$R" > /dev/null 2> "$TMP/err" || st=$?
  if [ "$st" -ne 0 ] && grep -q "$f" "$TMP/err"; then
    ok "$(basename $cmd), $f on /dev/full: exit $st, $(grep "$f" "$TMP/err" | head -1)"
  else
    bad "$(basename $cmd), $f on /dev/full: exit $st, stderr: $(head -c 300 "$TMP/err")"
  fi
  rm -f "$R/$f"
done
finish
