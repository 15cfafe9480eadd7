# SPDX-License-Identifier: BSD-3-Clause
# tests/support/compare.sh - sourced after lib.sh: same_outputs REF DIR
# checks that every file of the in-process run REF is in DIR with the same
# bytes, but the files about the run itself (wall time, the mode's own
# reports and the pages that quote them), and in results.txt the keys both
# write (test-modes.sh compares the same way).
same_outputs() {
  for f in "$1"/*; do
    b=$(basename "$f")
    case $b in wallclock.txt|control.txt|target.txt|summary.txt|replay.html) continue ;; esac
    if [ ! -e "$2/$b" ]; then bad "$b missing"; continue; fi
    if [ "$b" = results.txt ]; then
      grep -v '^#' "$2/$b" | sed 's/ *=.*//' | sort > "$TMP/cmp.k"
      awk -F' = ' 'NR==FNR { k[$1] = 1; next } ($1 in k)' "$TMP/cmp.k" "$f" > "$TMP/cmp.1"
      grep -v '^#' "$f" | sed 's/ *=.*//' | sort > "$TMP/cmp.k"
      awk -F' = ' 'NR==FNR { k[$1] = 1; next } ($1 in k)' "$TMP/cmp.k" "$2/$b" > "$TMP/cmp.2"
      if cmp -s "$TMP/cmp.1" "$TMP/cmp.2"; then ok "results.txt: the keys both write identical"
      else bad "results.txt differs: $(diff "$TMP/cmp.1" "$TMP/cmp.2" | grep '^[<>]' | head -4 | tr '\n' ' ')"; fi
    elif cmp -s "$f" "$2/$b"; then ok "$b byte-identical"
    else bad "$b differs from the in-process run"; fi
  done
}
