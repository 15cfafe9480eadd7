#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Every tracked source carries "SPDX-License-Identifier: BSD-3-Clause" in its
# first five lines: C, headers, linker scripts, shell (by extension or by a
# shell shebang), make, LCM types, gnuplot, awk, Python, scenarios (.ini),
# fuzzer dictionaries and Markdown. Run by make test (check-spdx); outside a
# git checkout it checks the files on disk instead.
set -eu
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  list=$(git ls-files)
else
  list=$(find . -path ./build -prune -o -type f -print | sed 's|^\./||')
fi
missing="" n=0
for f in $list; do
  [ -f "$f" ] || continue
  case $f in
    build/*) continue ;;
    *.c|*.h|*.ld|*.sh|*.mk|*.lcm|*.gp|*.awk|*.py|*.ini|*.dict|*.md|Makefile|*/Makefile|CMakeLists.txt|*.cmake|*.cmake.in|*.pc.in) ;;
    *) head -c 64 "$f" | head -n 1 | grep -qE '^#!.*(sh|python)' || continue ;;
  esac
  n=$((n + 1))
  head -n 5 "$f" | grep -aq 'SPDX-License-Identifier: BSD-3-Clause' || missing="$missing $f"
done
if [ -n "$missing" ]; then
  echo "check-spdx: no SPDX-License-Identifier: BSD-3-Clause line in the first five lines of:"
  for f in $missing; do echo "  $f"; done
  exit 1
fi
echo "check-spdx: $n files, each with its SPDX line"
