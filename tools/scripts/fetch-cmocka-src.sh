#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Fetch CMocka's source from Debian's archive into DIR (default
# build/cmocka-src) without touching the system's apt configuration: apt gets
# a private deb-src list, state and cache under DIR. Prints nothing when the
# source is already there. The Cortex-M target's CMocka is built from it:
# Debian packages none for that target.
set -eu
dir=${1:-build/cmocka-src}
[ -f "$dir/src/cmocka.c" ] && exit 0
command -v apt-get >/dev/null || { echo "fetch-cmocka-src: needs apt-get" >&2; exit 1; }
mkdir -p "$dir/apt/parts" "$dir/apt/lists/partial" "$dir/apt/cache/archives/partial" "$dir/dl"
src=/etc/apt/sources.list.d/debian.sources
if [ -f "$src" ]; then
  sed 's/^Types:.*/Types: deb-src/' "$src" > "$dir/apt/parts/vigil-src.sources"
else
  grep -E '^deb ' /etc/apt/sources.list | sed 's/^deb /deb-src /' > "$dir/apt/parts/vigil-src.list"
fi
opts="-o Dir::Etc::SourceList=/dev/null -o Dir::Etc::SourceParts=$PWD/$dir/apt/parts \
 -o Dir::State::Lists=$PWD/$dir/apt/lists -o Dir::Cache=$PWD/$dir/apt/cache -o APT::Sandbox::User=root"
# shellcheck disable=SC2086
apt-get $opts -qq update >/dev/null
# shellcheck disable=SC2086
(cd "$dir/dl" && apt-get $opts -qq source --download-only cmocka >/dev/null)
tarball=$(ls "$dir"/dl/cmocka_*.orig.tar.* | head -n 1)
tar -xf "$tarball" -C "$dir" --strip-components=1
[ -f "$dir/src/cmocka.c" ] || { echo "fetch-cmocka-src: no src/cmocka.c in $tarball" >&2; exit 1; }
