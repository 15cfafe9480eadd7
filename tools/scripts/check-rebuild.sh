#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tools/scripts/check-rebuild.sh - a build with other limits must
# really rebuild. Builds tools/bench/limits_probe (header limits vs what the linked
# library accepts) in its own build directory three times: default limits,
# 64 x 64, then the default again; each time the probe must report the
# limits asked for and a library that agrees (stale objects would not).
# Then 255 x 255, the documented maximum, must build and agree and pass the
# grid suites, and an out-of-range limit must stop the build with an #error
# naming it.
# Run by `make check-limits`; exits non-zero on the first failure.
set -u
MAKE=${MAKE:-make}
B=${CHECK_BUILD:-build/check-rebuild}
PROBE=$B/rel/limits_probe
fail() { echo "check-rebuild: FAILED: $*"; exit 1; }

probe() { # $1 = expected "WxH", $2 = EXTRA_CFLAGS
  "$MAKE" --no-print-directory -s BUILD="$B" EXTRA_CFLAGS="$2" "$PROBE" \
    >"$B.log" 2>&1 || { cat "$B.log"; fail "build with EXTRA_CFLAGS='$2'"; }
  out=$("$PROBE") || fail "probe with EXTRA_CFLAGS='$2': $out"
  case "$out" in
    *"header grid $1 "*"agree"*) echo "check-rebuild: EXTRA_CFLAGS='$2': $out" ;;
    *) fail "expected a $1 grid with EXTRA_CFLAGS='$2', got: $out" ;;
  esac
}

mkdir -p "$B"
probe 32x32 ""
probe 64x64 "-DVIGIL_GRID_MAX_W=64 -DVIGIL_GRID_MAX_H=64"
probe 32x32 ""
probe 255x255 "-DVIGIL_GRID_MAX_W=255 -DVIGIL_GRID_MAX_H=255"

# The grid suites pass at the largest grid too (host, ASan/UBSan).
big="-DVIGIL_GRID_MAX_W=255 -DVIGIL_GRID_MAX_H=255"
for t in grid grid_map; do
  "$MAKE" --no-print-directory -s BUILD="$B" EXTRA_CFLAGS="$big" "$B/host/test_$t" \
    >"$B.log" 2>&1 || { cat "$B.log"; fail "build of test_$t at 255x255"; }
  "$B/host/test_$t" >"$B.log" 2>&1 || { cat "$B.log"; fail "test_$t at 255x255"; }
  echo "check-rebuild: test_$t passes with $big"
done

# Out of range: the build must stop and name the limit and its range.
for bad in "VIGIL_GRID_MAX_W=256:#error \"VIGIL_GRID_MAX_W must be in \[2, 255\]\"" \
           "VIGIL_GRID_MAX_H=1:#error \"VIGIL_GRID_MAX_H must be in \[2, 255\]\"" \
           "VIGIL_TEAM_MAX=1:#error \"VIGIL_TEAM_MAX must be in \[2, 65535\]\"" \
           "VIGIL_GRID_COMPACT=2:#error \"VIGIL_GRID_COMPACT must be 0 or 1\"" \
           "VIGIL_SPEED_MAX=2000.0f:VIGIL_SPEED_MAX_must_be_in_1_to_1000_m_s. is negative"; do
  def=${bad%%:*}; msg=${bad#*:}
  if "$MAKE" --no-print-directory -s BUILD="$B" EXTRA_CFLAGS="-D$def" "$PROBE" \
      >"$B.log" 2>&1; then
    fail "-D$def built; it must be refused"
  fi
  grep -q "$msg" "$B.log" || { cat "$B.log"; fail "-D$def: no error naming the limit"; }
  echo "check-rebuild: -D$def refused: $(grep -m1 -o "$msg" "$B.log")"
done
rm -f "$B.log"
echo "check-rebuild: every build with changed limits rebuilt; out-of-range limits refused"
