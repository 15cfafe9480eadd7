#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Every relative link of every tracked Markdown file names a file or folder
# of the tree (the part before any '#'). Prints each broken link as
# FILE: TARGET and exits 1 if there is one.
set -eu
cd "$(dirname "$0")/../.."
bad=0
for f in $(git ls-files '*.md'); do
  d=$(dirname "$f")
  # ](target) and ](target "title"), outside code spans is good enough: code
  # spans in these documents do not hold "](".
  for t in $(grep -o '](\([^)# ]*\)[^)]*)' "$f" | sed 's/^](\([^)# ]*\).*/\1/'); do
    case "$t" in
      ''|http://*|https://*|mailto:*) continue ;;
    esac
    if [ ! -e "$d/$t" ]; then
      echo "$f: broken link: $t"
      bad=1
    fi
  done
done
[ "$bad" -eq 0 ] || { echo "check-links: FAILED"; exit 1; }
