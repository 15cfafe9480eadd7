#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# vigil-mav against an independent MAVLink implementation,
# tests/support/mavpy.py (Python, standard library only, written from the
# published definitions; docs/design/mavlink.md), in both directions, for
# every message of the table with zeros, extremes and seeded random values
# (negative numbers, -0, 1.5, 3.4e38, NaN, infinities, text with quotes,
# backslashes and non-ASCII bytes, arrays):
#  (a) vigil-mav encode: the frame is byte for byte the one mavpy builds
#      (truncation included), and mavpy decodes it to the values given;
#  (b) mavpy's frames (truncated, untruncated, longer than the message,
#      MAVLink 1, signed) decoded by vigil-mav print the line mavpy
#      predicts, and mavpy's spoiled frames (bad CRC, bad tag, another key,
#      an unknown incompat flag, unsigned under a key, replayed, an old
#      timestamp, too short or too long, an id not in the table) print
#      their refusal, with the next valid frame still read.
# python3 comes from tools/scripts/bootstrap.sh sim; when it cannot be
# installed the test skips, saying so, unless VIGIL_REQUIRE_PYTHON=1.
. tests/support/lib.sh
MAV=$BUILD/sim/vigil-mav
[ -x "$MAV" ] || { bad "no $MAV (make sim-build builds it)"; finish; }

PY=/usr/bin/python3 # Debian's, which the bootstrap installs
[ -x "$PY" ] || tools/scripts/bootstrap.sh sim >/dev/null 2>&1 || true
[ -x "$PY" ] || PY=$(command -v python3 || true)
if [ -z "$PY" ]; then
  if [ "${VIGIL_REQUIRE_PYTHON:-0}" = 1 ]; then
    echo "  FAIL: VIGIL_REQUIRE_PYTHON=1 but python3 is not installed and tools/scripts/bootstrap.sh sim could not install it"
    exit 1
  fi
  echo "  SKIP: python3 is not installed and tools/scripts/bootstrap.sh sim could not install it; vigil-mav was not cross-checked"
  exit 0
fi

"$PY" tests/support/mavpy.py selftest || fails=$((fails + 1))
"$PY" tests/support/mav_cross.py "$MAV" || fails=$((fails + 1))
finish
