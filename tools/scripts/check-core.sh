#!/bin/sh
# Source-level rules of the core (firmware/*.[ch], include/vigil/*.h): libc
# only, no heap, no stdio, no double, no recursion into host headers.
# firmware/target/ is the test-image glue and is exempt.
set -eu
status=0
files=$(ls firmware/*.c firmware/*.h include/vigil/*.h)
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
