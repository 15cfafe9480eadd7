#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# The tampering medium in a distributed run (docs/design/distributed.md
# "The tampering medium"): the world draws what the medium does to each
# delivery, the nodes deliver it, fill the replays and send every verdict
# back in their DONE. tamper.ini (keyless, an intruder at 600 s: forged
# INFO claims too) for 1200 s on two shards, against the in-process run:
# every compared output byte for byte, and the medium's counts, which
# exist only through the nodes' verdicts, are the in-process ones.
. tests/support/lib.sh
. tests/support/compare.sh
can_unshare || { echo "  skip: no network namespace (unshare -n)"; exit 0; }
sc=tests/fixtures/sim/tamper.ini
D=1200
unshare -n "$SIM" $sc --out "$TMP/in" --duration $D --no-baseline --no-gif --quiet 2>"$TMP/err" ||
  { bad "in-process run failed: $(tail -1 "$TMP/err")"; finish; }
host_sim/scripts/netns.sh "$BUILD/sim" $sc "$TMP/d" --shards 2 --duration $D --no-baseline \
  --no-gif --quiet 2>"$TMP/err" || { bad "distributed run failed: $(tail -1 "$TMP/err")"; finish; }
echo "tamper.ini, $D s, 2 shards, against in-process"
same_outputs "$TMP/in/tamper" "$TMP/d/tamper"
r=$TMP/d/tamper/results.txt
for k in tamper_accepted_rewritten tamper_accepted_forged tamper_replayed tamper_rej_replay \
    tamper_forged_info rx_rejected rx_rej_replay; do
  check "$(value $k "$r") > 0 && $(value $k "$r") == $(value $k "$TMP/in/tamper/results.txt")" \
    "$k = $(value $k "$r"), as in-process"
done
check "$(value window_mean "$TMP/d/tamper/control.txt") > 1" \
  "windows longer than a tick: mean $(value window_mean "$TMP/d/tamper/control.txt")"
check "$(value window_missed "$TMP/d/tamper/control.txt") == 0" "no delivery inside a window"
finish
