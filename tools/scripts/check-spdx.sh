#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Every tracked source carries "SPDX-License-Identifier: BSD-3-Clause" in its
# first five lines: C, headers, linker scripts, shell (by extension or by a
# shell shebang), make, LCM types, gnuplot, awk, Python, scenarios (.ini),
# fuzzer dictionaries, Markdown, CMake files and templates (.in). Run by
# make test (check-spdx); outside a git checkout it checks the files on disk.
set -eu
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  list() { git ls-files -z | tr '\0' '\n'; }
else
  list() { find . -path ./build -prune -o -type f -print | sed 's|^\./||'; }
fi
# names are read one per line, so a name with spaces is one file; a name
# with a newline in it is refused (no source has one)
if git rev-parse --is-inside-work-tree >/dev/null 2>&1 &&
   [ "$(git ls-files -z | tr -cd '\0' | wc -c)" -ne "$(git ls-files -z | tr '\0' '\n' | wc -l)" ]; then
  echo "check-spdx: a tracked file name holds a newline"; exit 1
fi
missing=$(mktemp "${TMPDIR:-/tmp}/vigil-spdx.XXXXXX")
trap 'rm -f "$missing"' EXIT
n=$(list | while IFS= read -r f; do
  [ -f "$f" ] || continue
  case $f in
    build/*) continue ;;
    *.c|*.h|*.ld|*.sh|*.mk|*.lcm|*.gp|*.awk|*.py|*.ini|*.dict|*.md|*.cmake|*.in) ;;
    Makefile|*/Makefile|CMakeLists.txt|*/CMakeLists.txt) ;;
    *) head -c 64 "$f" | head -n 1 | grep -qE '^#!.*(sh|python)' || continue ;;
  esac
  echo x
  head -n 5 "$f" | grep -aq 'SPDX-License-Identifier: BSD-3-Clause' || echo "$f" >> "$missing"
done | wc -l)
if [ -s "$missing" ]; then
  echo "check-spdx: no SPDX-License-Identifier: BSD-3-Clause line in the first five lines of:"
  sed 's/^/  /' "$missing"
  exit 1
fi
echo "check-spdx: $n files, each with its SPDX line"
