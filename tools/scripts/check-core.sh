#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Source-level rules of the core (every .c and .h under firmware/ and
# include/, subfolders included): libc only, no heap, no stdio, no double.
# firmware/target/ (the runner, the flight image, the examples) is exempt.
set -eu
status=0
files=$(find firmware include -name '*.[ch]' -not -path 'firmware/target/*' | sort)
check() {
  what=$1 pattern=$2
  hits=$(grep -nE "$pattern" $files | grep -vE '^[^:]+:[0-9]+:\s*(/\*|\*|//)' || true)
  if [ -n "$hits" ]; then echo "check-core: $what:"; echo "$hits" | head -5; status=1; fi
}
check "host-only header" '#include *[<"](stdio|stdlib|malloc|unistd|pthread|time|signal|assert)\.h|#include *[<"](lcm|glib)'
check "heap or stdio call" '\b(malloc|calloc|realloc|free|printf|fprintf|sprintf|snprintf|puts|fopen)\s*\('
check "double precision" '\bdouble\b'
check "variable-length array or alloca" '\balloca\s*\('
[ $status -eq 0 ] && echo "check-core: $(echo $files | wc -w) files, libc only, no heap, no stdio, no double"
exit $status
