#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Publishing never loses the last good run. vigil-sim swaps its finished
# .<name>.tmp- directory with DIR/<name> in one renameat2(RENAME_EXCHANGE)
# (host_sim/apps/vigil_sim.c, publish()). Each run here is killed by strace
# (SIGKILL injected at the Nth call of one system call) at every call of
# the system calls that create, lock, rename and remove the outputs, once
# with the exchange and once with the exchange refused (EINVAL: the
# two-rename fallback). After each kill DIR/<name> is a whole run, the
# previous one or the new one (in the fallback, a kill between the two
# renames may leave it only as .<name>.old-); the next run puts it back or
# replaces it, and leaves no temporary directory. Also: the directories and
# files take the umask. strace comes from tools/scripts/bootstrap.sh sim.
. tests/support/lib.sh
if ! command -v strace > /dev/null 2>&1; then
  bad "strace is not installed (tools/scripts/bootstrap.sh sim installs it)"; finish
fi
if ! strace -f -o /dev/null true 2> "$TMP/err"; then
  bad "strace cannot trace here: $(head -c 200 "$TMP/err")"; finish
fi
OUT=$TMP/out
S=host_sim/scenarios/urban6.ini
FAST="--quiet --no-log --no-gif --no-replay --no-baseline"
# sim DURATION [strace options...]: one short urban6 run; status in $st
sim() {
  d=$1; shift
  st=0
  if [ $# -gt 0 ]; then
    strace -f -o /dev/null "$@" "$SIM" "$S" --out "$OUT" --duration "$d" $FAST \
      > /dev/null 2> "$TMP/err" || st=$?
  else
    "$SIM" "$S" --out "$OUT" --duration "$d" $FAST > /dev/null 2> "$TMP/err" || st=$?
  fi
}
# leftovers: the temporary directories of urban6 in $OUT
leftovers() { ls -A "$OUT" | grep -E '^\.urban6\.(tmp|old)-' || true; }
# whole DIR: DIR is a complete run of 300 s (prints A) or 400 s (prints B)
whole() {
  [ -d "$1" ] || { echo none; return; }
  [ "$(cd "$1" && ls | sort)" = "$files" ] || { echo partial; return; }
  if cmp -s "$1/results.txt" "$TMP/A.txt"; then echo A
  elif cmp -s "$1/results.txt" "$TMP/B.txt"; then echo B
  else echo partial; fi
}

# the two runs every kill is between: A (300 s), B (400 s)
sim 400
cp "$OUT/urban6/results.txt" "$TMP/B.txt" 2> /dev/null
files=$(cd "$OUT/urban6" 2> /dev/null && ls | sort)
rm -rf "$OUT"
sim 300
cp "$OUT/urban6/results.txt" "$TMP/A.txt" 2> /dev/null
if [ "$st" -ne 0 ] || cmp -s "$TMP/A.txt" "$TMP/B.txt" || [ -z "$files" ]; then
  bad "the reference runs failed or do not differ ($st): $(head -c 300 "$TMP/err")"; finish
fi
ok "reference runs: $(echo "$files" | wc -l) files, results.txt of 300 s and 400 s differ"

# the calls of one whole run B over A, per system call
SYSCALLS="mkdir,openat,flock,chmod,fchmodat,renameat2,rename,unlink,rmdir"
for mode in exchange fallback; do
  inj=""
  [ "$mode" = fallback ] && inj="-e inject=renameat2:error=EINVAL"
  # shellcheck disable=SC2086
  strace -f -c -U name,calls -e trace=$SYSCALLS $inj -o "$TMP/count" \
    "$SIM" "$S" --out "$OUT" --duration 400 $FAST > /dev/null 2>&1
  [ "$(whole "$OUT/urban6")" = B ] || bad "$mode: the counted run did not publish B"
  # the last file opened before the outputs are published (the one after
  # is the removal of the previous run)
  last_open=$(($(awk '$1 == "openat" { print $2 }' "$TMP/count") - 1))
  kills=0 lost=0 aside=0
  for sc in $(echo "$SYSCALLS" | tr , ' '); do
    n=$(awk -v s="$sc" '$1 == s { print $2 }' "$TMP/count")
    [ -n "$n" ] || continue
    i=1
    while [ "$i" -le "$n" ]; do
      # start from A, kill B at the i-th call of sc
      sim 300
      [ "$(whole "$OUT/urban6")" = A ] || bad "$mode: the run of A before $sc #$i failed ($st)"
      # shellcheck disable=SC2086
      sim 400 $inj -e inject=$sc:signal=SIGKILL:when=$i
      kills=$((kills + 1))
      got=$(whole "$OUT/urban6")
      case "$got" in
        A|B) ;;
        none)
          # the fallback's window: the previous run is the one .old- directory
          old=$(ls -A "$OUT" | grep -E '^\.urban6\.old-' || true)
          if [ "$mode" = fallback ] && [ "$(echo "$old" | grep -c .)" -eq 1 ] &&
             [ "$(whole "$OUT/$old")" = A ]; then
            got=aside aside=$((aside + 1))
          else
            bad "$mode: killed at $sc #$i ($st): no $OUT/urban6 and no whole run aside"
            lost=$((lost + 1))
          fi ;;
        *) bad "$mode: killed at $sc #$i ($st): $OUT/urban6 is not a whole run"
           lost=$((lost + 1)) ;;
      esac
      if [ "$got" = aside ]; then
        # the next start puts A back before it runs: killed after its last
        # output file is open, before it publishes, A is in place
        sim 400 -e inject=openat:signal=SIGKILL:when=$last_open
        [ "$(whole "$OUT/urban6")" = A ] ||
          bad "$mode: the run after the kill at $sc #$i did not put A back"
      fi
      # the next run replaces it and cleans up what the killed one left
      sim 400
      if [ "$st" -ne 0 ] || [ "$(whole "$OUT/urban6")" != B ]; then
        bad "$mode: the run after the kill at $sc #$i failed ($st): $(head -c 200 "$TMP/err")"
      elif [ -n "$(leftovers)" ]; then
        bad "$mode: after the kill at $sc #$i and one more run, left over: $(leftovers)"
      fi
      i=$((i + 1))
    done
  done
  check "$kills >= 20 && $lost == 0" \
    "$mode: $kills kills, each left a whole run ($lost lost, $aside only as .old-, put back)"
done

# ENOSYS (a kernel without renameat2) takes the same fallback
sim 300
sim 400 -e inject=renameat2:error=ENOSYS
[ "$st" -eq 0 ] && [ "$(whole "$OUT/urban6")" = B ] && [ -z "$(leftovers)" ] &&
  ok "renameat2 refused with ENOSYS: published through the fallback" ||
  bad "renameat2 refused with ENOSYS: exit $st, $(whole "$OUT/urban6"), left: $(leftovers)"

# a killed run's directory is removed by the next start, a live one's is not
rm -rf "$OUT"
sim 300
sim 400 -e inject=openat:signal=SIGKILL:when=$last_open
n=$(leftovers | grep -c .)
[ "$(whole "$OUT/urban6")" = A ] || bad "the run killed before it published changed A"
sim 300
check "$n == 1" "a run killed before it published left its .tmp- directory ($n)"
[ -z "$(leftovers)" ] && ok "the next run removed it" || bad "left over: $(leftovers)"
# a run stopped before its exchange holds its lock: another run of the same
# name leaves its directory alone, and it still publishes when resumed
strace -f -o /dev/null -e inject=openat:signal=SIGSTOP:when=$last_open "$SIM" "$S" --out "$OUT" \
  --duration 400 $FAST > /dev/null 2>&1 &
tracer=$!
t=0
while [ -z "$(leftovers)" ] && [ "$t" -lt 100 ]; do sleep 0.1; t=$((t + 1)); done
sleep 0.5
sim 300
live=$(leftovers | grep -c .)
pid=$(pgrep -P "$tracer" || true)
[ -n "$pid" ] && kill -CONT "$pid"
wait "$tracer"
check "$live == 1" "a live run's .tmp- directory survives another run of the same name ($live)"
[ "$(whole "$OUT/urban6")" = B ] && ok "the resumed run published" ||
  bad "the resumed run did not publish: $(whole "$OUT/urban6")"

# the umask, not a forced 0700
for m in 022 027; do
  rm -rf "$OUT"
  (umask "$m" && sim 300 && [ "$st" -eq 0 ]) || bad "umask $m: the run failed"
  dm=$(stat -c %a "$OUT/urban6")
  fm=$(stat -c %a "$OUT/urban6/results.txt")
  want_d=$(printf '%o' $((0777 & ~0$m)))
  want_f=$(printf '%o' $((0666 & ~0$m)))
  check "\"$dm\" == \"$want_d\" && \"$fm\" == \"$want_f\"" \
    "umask $m: directory $dm, results.txt $fm"
done
finish
