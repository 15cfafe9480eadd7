#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# The tampering medium (tamper.h): rewritten frames with a valid CRC,
# forged beacons and INFO claims, and replays. Keyed: every tampered frame is rejected (tag
# or replay filter). Keyless: the agents cannot tell, and the damage stays
# bounded (wire.h): nobody is silenced or stuck, the information still
# reaches every UAV, the run completes. (Bit flips alone would prove
# nothing here: CRC-32C catches them all.)
. tests/support/lib.sh
echo "keyed team under tampering"
sed 's/^name = tamper/name = tamperkey/; s/^replay = 0.2/replay = 0.2\nkey = 00112233445566778899aabbccddeeff/' \
  tests/fixtures/sim/tamper.ini > "$TMP/tamperkey.ini"
$SIM "$TMP/tamperkey.ini" --out "$TMP" --quiet --no-log || bad "vigil-sim failed (keyed)"
r=$TMP/tamperkey/results.txt
check "$(value tamper_rewritten "$r") > 100 && $(value tamper_forged "$r") > 100 && $(value tamper_replayed "$r") > 100" \
  "tampered: $(value tamper_rewritten "$r") rewritten, $(value tamper_forged "$r") forged, $(value tamper_replayed "$r") replayed"
check "$(value tamper_accepted "$r") == 0" "accepted: $(value tamper_accepted "$r") of $(value tamper_made "$r")"
check "$(value tamper_rej_auth "$r") == $(value tamper_rewritten "$r") + $(value tamper_forged "$r")" \
  "rewritten and forged frames fail the tag: $(value tamper_rej_auth "$r")"
check "$(value tamper_rej_replay "$r") == $(value tamper_replayed "$r")" "replays fail the replay filter: $(value tamper_rej_replay "$r")"
check "$(value conv_0 "$r") >= 0 && $(value part_err_end "$r") < 0.01" "the team converges regardless: $(value conv_0 "$r") s"
grep -q "^Tampering (valid CRC, keyed team): .* accepted 0 " "$TMP/tamperkey/summary.txt" &&
  ok "summary reports it" || bad "summary line missing"
echo "keyless team under tampering: bounded damage"
$SIM tests/fixtures/sim/tamper.ini --out "$TMP" --quiet --no-log || bad "vigil-sim failed (keyless)"
r=$TMP/tamper/results.txt
check "$(value tamper_accepted "$r") > 0" "accepted (keyless cannot tell): $(value tamper_accepted "$r") of $(value tamper_made "$r")"
# forged frames come from the core's encoders: none may be refused for its
# layout (length, kind, build id), or the forgery would test nothing
check "$(value tamper_accepted_forged "$r") > 0 && $(value tamper_rej_layout_forged "$r") == 0" \
  "forged frames accepted: $(value tamper_accepted_forged "$r") of $(value tamper_forged "$r"), $(value tamper_rej_layout_forged "$r") refused for their layout"
check "$(value tamper_forged_info "$r") > 0" "forged INFO claims and resolutions: $(value tamper_forged_info "$r")"
check "$(value stalls "$r") == 0" "no UAV stuck on the path"
check "$(value n_live_end "$r") == 4" "every UAV still flying"
check "$(value intruder_1_all "$r") > 0" "the intruder still reaches every UAV: $(value intruder_1_all "$r") s"
finish
