#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# The tampering medium with emulated UAVs (docs/harness.md): the world
# draws what the medium does to each delivery, the bridge sends it to the
# flight image, fills a replay with the last clean frame the image
# accepted (the frames before it go ahead so their verdicts are in) and
# counts the image's verdicts. tamper.ini for 900 s keyless with UAVs 1 and
# 3 emulated, and keyed with all four, against the in-process runs: every
# compared output byte for byte, the medium's counts the in-process ones.
. tests/support/lib.sh
. tests/support/compare.sh
IMG=$BUILD/arm/uav.elf
[ -f "$IMG" ] || { bad "no flight image $IMG (make firmware)"; finish; }
D=900
sed 's/^name = tamper/name = tamperkey/; s/^replay = 0.2/replay = 0.2\nkey = 00112233445566778899aabbccddeeff/' \
  tests/fixtures/sim/tamper.ini > "$TMP/tamperkey.ini"
for c in "tamper tests/fixtures/sim/tamper.ini 1,3" "tamperkey $TMP/tamperkey.ini all"; do
  set -- $c
  "$SIM" "$2" --out "$TMP/in" --duration $D --no-baseline --no-gif --quiet 2>"$TMP/err" ||
    { bad "in-process run failed: $(tail -1 "$TMP/err")"; continue; }
  if ! "$SIM" "$2" --out "$TMP/t" --duration $D --no-baseline --no-gif --quiet --target "$3" \
      --target-image "$IMG" 2>"$TMP/err"; then
    bad "--target $3 run failed: $(tail -1 "$TMP/err")"; continue
  fi
  echo "$1, $D s, --target $3, against in-process"
  same_outputs "$TMP/in/$1" "$TMP/t/$1"
  r=$TMP/t/$1/results.txt
  for k in tamper_replayed tamper_rej_replay rx_rejected; do
    check "$(value $k "$r") > 0 && $(value $k "$r") == $(value $k "$TMP/in/$1/results.txt")" \
      "$k = $(value $k "$r"), as in-process"
  done
  acc=$([ "$1" = tamper ] && echo "> 0" || echo "== 0")
  check "$(value tamper_accepted "$r") $acc" "tamper_accepted = $(value tamper_accepted "$r")"
  grep -q '^lost' "$TMP/t/$1/target.txt" && bad "an emulator was lost" || ok "no emulator lost"
done
finish
