#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# make install and make uninstall (tools/mk/install.mk).
#   install-files.sh install ROOT LIST    copy each "MODE:SOURCE:DEST" line of
#                                         LIST to ROOT/DEST (DEST relative)
#   install-files.sh uninstall ROOT       remove what install wrote there
# ROOT is $(DESTDIR)$(PREFIX). install keeps a manifest in ROOT/MANIFEST:
# "f PATH" for every file it wrote, "d PATH" for every directory it made
# (ROOT itself and its missing parents as ".", "..", ...), paths relative
# to ROOT. uninstall removes those files, the manifest, and then those
# directories that are empty, deepest first; a directory that holds
# anything else is left. Installing again adds to the manifest.
set -eu
MANIFEST=share/vigil/install-manifest.txt
cmd=$1 root=$2
man=$root/$MANIFEST

# mkdirs DIR REL: mkdir -p DIR (REL: the same, relative to ROOT), recording
# in $made each directory it creates, parents first
made=""
mkdirs() {
  d=$1 r=$2 todo=""
  while [ ! -d "$d" ]; do
    todo="$r $todo"
    d=$(dirname "$d") r=$(dirname "$r")
  done
  mkdir -p "$1"
  for x in $todo; do made="$made $x"; done
}

case $cmd in
install)
  list=$3
  old=""
  [ -f "$man" ] && old=$(cat "$man")
  # ROOT and its parents first ("." , "..", ...), then the folders inside
  d=$root up=. pre=""
  while [ ! -d "$d" ]; do
    pre="$up $pre"
    d=$(dirname "$d")
    case $up in .) up=.. ;; *) up=$up/.. ;; esac
  done
  mkdir -p "$root"
  for x in $pre; do made="$made $x"; done
  files=""
  while IFS=: read -r mode src dest; do
    [ -n "$dest" ] || continue
    dir=$(dirname "$dest")
    [ -d "$root/$dir" ] || mkdirs "$root/$dir" "$dir"
    install -m "$mode" "$src" "$root/$dest"
    echo "  $root/$dest"
    files="$files $dest"
  done < "$list"
  [ -d "$root/${MANIFEST%/*}" ] || mkdirs "$root/${MANIFEST%/*}" "${MANIFEST%/*}"
  {
    [ -z "$old" ] || printf '%s\n' "$old"
    for x in $made; do echo "d $x"; done
    for x in $files; do echo "f $x"; done
  } | awk '!seen[$0]++' > "$man.tmp"
  mv "$man.tmp" "$man"
  echo "install: $(grep -c '^f ' "$man") files in $root (manifest: $man)"
  ;;
uninstall)
  if [ ! -f "$man" ]; then
    echo "uninstall: no $man: nothing was installed in $root by make install" >&2
    exit 1
  fi
  n=0
  for f in $(sed -n 's/^f //p' "$man"); do
    if [ -e "$root/$f" ] || [ -L "$root/$f" ]; then rm -f "$root/$f"; n=$((n + 1)); fi
  done
  dirs=$(sed -n 's/^d //p' "$man")
  rm -f "$man"
  # deepest first: the reverse of the order they were made in; ".." and
  # the like come before their children in the manifest, so reversing
  # the whole list removes children before parents
  for d in $(echo "$dirs" | awk '{ l[NR] = $0 } END { for (i = NR; i > 0; i--) print l[i] }'); do
    case $d in
      .|..|../*)
        # ROOT or a parent: by name, since ROOT/.. is gone with ROOT
        p=$root
        for _ in $(echo "$d" | tr / ' '); do [ "$_" = .. ] && p=$(dirname "$p"); done
        rmdir "$p" 2>/dev/null || true ;;
      *) rmdir "$root/$d" 2>/dev/null || true ;;
    esac
  done
  echo "uninstall: $n files removed from $root"
  ;;
*) echo "install-files.sh: install ROOT LIST | uninstall ROOT" >&2; exit 2 ;;
esac
