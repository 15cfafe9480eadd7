# SPDX-License-Identifier: BSD-3-Clause
# tests/support/lib.sh - helpers for the harness test scripts (sourced).
BUILD=${BUILD:-build}
SIM=$BUILD/sim/vigil-sim
TMP=$(mktemp -d "${TMPDIR:-/tmp}/vigil-test.XXXXXX")
trap 'rm -rf "$TMP"' EXIT INT TERM
fails=0
ok() { echo "  ok: $*"; }
bad() { echo "  FAIL: $*"; fails=$((fails + 1)); }
# value KEY FILE: the value of "KEY = value" in a results.txt
value() { sed -n "s/^$1 = //p" "$2"; }
# check EXPR MESSAGE: awk-evaluated condition
check() { if awk "BEGIN { exit !($1) }"; then ok "$2"; else bad "$2 ($1)"; fi; }
finish() { if [ "$fails" -ne 0 ]; then echo "  $fails check(s) failed"; exit 1; fi; }
# can_unshare: 0 if a private network namespace with multicast can be made.
# With VIGIL_REQUIRE_NETNS=1 (CI sets it) being unable to is a failure, so
# the namespace tests cannot pass by skipping.
can_unshare() {
  if unshare -n sh -c 'ip link set lo up && ip route add 224.0.0.0/4 dev lo' 2>/dev/null; then
    return 0
  fi
  if [ "${VIGIL_REQUIRE_NETNS:-0}" = 1 ]; then
    echo "  FAIL: VIGIL_REQUIRE_NETNS=1 but no network namespace can be made (unshare -n)"
    exit 1
  fi
  return 1
}
