#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# vigil-mav (docs/design/mavlink.md): encode | decode round trips for every
# message of the table, MAVLink 2 unsigned and signed and MAVLink 1 (its
# extension fields read back 0); floats as %.9g and char arrays with their
# escapes; the refusal line of each corruption (bad CRC, unknown incompat
# flag, tampered, replayed, unsigned under a key, old timestamp), a valid
# frame found inside a bad one, an id not in the table; usage errors.
. tests/support/lib.sh
MAV=$BUILD/sim/vigil-mav
KEY=000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f
OTHER=ff0102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f
[ -x "$MAV" ] || { bad "no $MAV (make sim-build builds it)"; finish; }

# put FILE OFFSET HEXBYTE: overwrite one byte
put() { printf "\\$(printf %o "0x$3")" | dd of="$1" bs=1 seek="$2" conv=notrunc 2>/dev/null; }
# byte FILE OFFSET: one byte in hex
byte() { od -An -tx1 -j "$2" -N 1 "$1" | tr -d ' \n'; }

msgs=$("$MAV" --help | sed -n 's/^Messages: //p')
[ "$(echo $msgs | wc -w)" -ge 16 ] && ok "the table lists $(echo $msgs | wc -w) messages" ||
  bad "--help lists messages '$msgs'"

# ---- every message, three ways ------------------------------------------------
n=0 good=0
for m in $msgs; do
  n=$((n + 1))
  # the fields, from the decoded all-zero frame
  zero=$("$MAV" encode "$m" | "$MAV" decode)
  fields=$(echo "$zero" | cut -d' ' -f6-)
  # a value for each: k for a scalar, k,k+1,... for an array, a string for text
  args='' want='' want1='' k=0
  for f in $fields; do
    k=$((k + 1)); name=${f%%=*}; v=${f#*=}
    case $v in
      '""') val="t$k ok"; shown="\"t$k ok\"" ;;
      *,*) val=$(echo "$v" | awk -F, -v k=$k '{ for (i = 1; i <= NF; i++) printf "%s%d", (i > 1 ? "," : ""), k + i - 1 }'); shown=$val ;;
      *) val=$k; shown=$k ;;
    esac
    args="$args|$name=$val"
    want="$want $name=$shown"
  done
  IFS='|'; set -- $args; unset IFS; shift
  "$MAV" encode --sys 7 --comp 42 --seq 9 "$m" "$@" > "$TMP/v2.bin"
  "$MAV" encode --key $KEY --link 3 --timestamp 123456 --seq 10 "$m" "$@" > "$TMP/s.bin"
  "$MAV" encode --v1 --seq 11 "$m" "$@" > "$TMP/v1.bin"
  id=$(echo "$zero" | cut -d' ' -f1)
  got2=$("$MAV" decode < "$TMP/v2.bin")
  gots=$("$MAV" decode --key $KEY < "$TMP/s.bin")
  got1=$("$MAV" decode < "$TMP/v1.bin")
  e2="$id $m sys=7 comp=42 seq=9$want"
  es="$id $m sys=1 comp=1 seq=10$want"
  fail=''
  [ "$got2" = "$e2" ] || fail="$fail v2: '$got2' (want '$e2')"
  [ "$gots" = "$es" ] || fail="$fail signed: '$gots' (want '$es')"
  [ "$(byte "$TMP/v2.bin" 0)" = fd ] && [ "$(byte "$TMP/s.bin" 2)" = 01 ] &&
    [ "$(byte "$TMP/v1.bin" 0)" = fe ] || fail="$fail start bytes or signed flag"
  # the MAVLink 1 line: the same values, then 0 for the extensions, which
  # are the last fields of a message
  set -- $got1
  [ "$1 $2 $3 $4 $5" = "$id $m sys=1 comp=1 seq=11" ] || fail="$fail v1 header: '$got1'"
  shift 5
  ext=0
  for f in $want; do
    g=$1; shift
    [ "$g" = "$f" ] && [ $ext -eq 0 ] && continue
    case $g in *=0|*=\"\") ext=$((ext + 1)) ;; *) fail="$fail v1: '$g' (want '$f', or 0 for an extension)" ;; esac
  done
  [ $(wc -c < "$TMP/v1.bin") -le $(( $(wc -c < "$TMP/v2.bin") + 4 )) ] || fail="$fail v1 longer than v2"
  if [ -z "$fail" ]; then good=$((good + 1)); else bad "$m:$fail"; fi
done
[ $good -eq $n ] && ok "$n messages: MAVLink 2, signed and MAVLink 1 frames decode to the values encoded"

# the MAVLink 1 extension rule on one message: MISSION_COUNT's mission_type
out=$("$MAV" encode --v1 MISSION_COUNT count=5 mission_type=1 opaque_id=9 | "$MAV" decode)
[ "$out" = "44 MISSION_COUNT sys=1 comp=1 seq=0 target_system=0 target_component=0 count=5 mission_type=0 opaque_id=0" ] &&
  ok "MAVLink 1 drops the extension fields: $out" || bad "MAVLink 1 MISSION_COUNT: '$out'"
# truncation: a zero tail is not sent
"$MAV" encode STATUSTEXT severity=6 text=hi > "$TMP/st.bin"
[ "$(byte "$TMP/st.bin" 1)" = 03 ] && [ $(wc -c < "$TMP/st.bin") -eq 15 ] &&
  ok "STATUSTEXT 'hi' is sent in 3 payload bytes of 54 (15-byte frame)" ||
  bad "STATUSTEXT 'hi': length byte $(byte "$TMP/st.bin" 1), $(wc -c < "$TMP/st.bin") bytes"

# floats and escapes
out=$("$MAV" encode LOCAL_POSITION_NED x=-1.25 y=1e-7 z=nan vx=3.4028235e38 | "$MAV" decode)
case $out in
  *" x=-1.25 y=1.00000001e-07 z=nan vx=3.40282347e+38 "*) ok "floats as %.9g: $(echo "$out" | cut -d' ' -f7-10)" ;;
  *) bad "floats: '$out'" ;;
esac
out=$("$MAV" encode STATUSTEXT 'text=say "hi" \ café' | "$MAV" decode)
case $out in
  *' text="say \"hi\" \\ caf\xc3\xa9" '*) ok "char array escapes: $(echo "$out" | sed 's/.*text=\(".*"\) id.*/\1/')" ;;
  *) bad "escapes: '$out'" ;;
esac

# ---- refusals -----------------------------------------------------------------
"$MAV" encode HEARTBEAT type=2 autopilot=12 > "$TMP/hb.bin"
cp "$TMP/hb.bin" "$TMP/c.bin"; put "$TMP/c.bin" 12 ff
out=$("$MAV" decode < "$TMP/c.bin")
[ "$out" = "! bad-crc" ] && ok "a corrupted payload byte: '$out'" || bad "corrupted: '$out'"
cp "$TMP/hb.bin" "$TMP/c.bin"; put "$TMP/c.bin" 2 02
out=$("$MAV" decode < "$TMP/c.bin")
[ "$out" = "! bad-incompat-flags" ] && ok "an unknown incompat flag: '$out'" || bad "incompat: '$out'"
out=$("$MAV" decode --key $KEY < "$TMP/hb.bin")
[ "$out" = "! unsigned" ] && ok "an unsigned frame under a key: '$out'" || bad "unsigned: '$out'"
"$MAV" encode --v1 HEARTBEAT > "$TMP/hb1.bin"
out=$("$MAV" decode --key $KEY < "$TMP/hb1.bin")
[ "$out" = "! unsigned" ] && ok "a MAVLink 1 frame under a key: '$out'" || bad "v1 under a key: '$out'"
"$MAV" encode --key $KEY --timestamp 500000000 HEARTBEAT > "$TMP/s1.bin"
out=$("$MAV" decode --key $OTHER < "$TMP/s1.bin")
[ "$out" = "! bad-signature" ] && ok "signed with another key: '$out'" || bad "other key: '$out'"
cp "$TMP/s1.bin" "$TMP/c.bin"; put "$TMP/c.bin" $(( $(wc -c < "$TMP/s1.bin") - 1 )) 00
put "$TMP/c.bin" $(( $(wc -c < "$TMP/s1.bin") - 2 )) 00
out=$("$MAV" decode --key $KEY < "$TMP/c.bin")
[ "$out" = "! bad-signature" ] && ok "a tampered tag: '$out'" || bad "tampered tag: '$out'"
out=$(cat "$TMP/s1.bin" "$TMP/s1.bin" | "$MAV" decode --key $KEY | cut -d' ' -f1-2 | tr '\n' '|')
[ "$out" = "0 HEARTBEAT|! replay|" ] && ok "the same signed frame twice: '$out'" || bad "replay: '$out'"
# a second stream (comp 2) more than a minute (6000000) behind the first
"$MAV" encode --key $KEY --comp 2 --timestamp 493999999 HEARTBEAT > "$TMP/s2.bin"
"$MAV" encode --key $KEY --comp 3 --timestamp 494000000 HEARTBEAT > "$TMP/s3.bin"
out=$(cat "$TMP/s1.bin" "$TMP/s2.bin" "$TMP/s3.bin" | "$MAV" decode --key $KEY | cut -d' ' -f1-4 | tr '\n' '|')
[ "$out" = "0 HEARTBEAT sys=1 comp=1|! old-timestamp|0 HEARTBEAT sys=1 comp=3|" ] &&
  ok "a new stream over a minute behind is refused, one at a minute is not: '$out'" ||
  bad "old timestamp: '$out'"
# without a key, signed frames are read
out=$("$MAV" decode < "$TMP/s1.bin" | cut -d' ' -f1-2)
[ "$out" = "0 HEARTBEAT" ] && ok "a signed frame without --key is decoded" || bad "signed without key: '$out'"

# resync: garbage, a frame whose length covers a whole valid frame and
# whose CRC fails, then another frame
printf '\001\002\375\060\000\000\000\001\001\000\000\000' > "$TMP/bad.bin"
"$MAV" encode --seq 1 HEARTBEAT custom_mode=111 > "$TMP/in.bin"
head -c 40 /dev/zero > "$TMP/pad.bin"
"$MAV" encode --seq 2 HEARTBEAT custom_mode=222 > "$TMP/after.bin"
out=$(cat "$TMP/bad.bin" "$TMP/in.bin" "$TMP/pad.bin" "$TMP/after.bin" | "$MAV" decode |
  sed 's/ type=.*custom_mode=\([0-9]*\).*/ \1/' | tr '\n' '|')
[ "$out" = "! bad-crc|0 HEARTBEAT sys=1 comp=1 seq=1 111|0 HEARTBEAT sys=1 comp=1 seq=2 222|" ] &&
  ok "a frame inside a bad one is found: '$out'" || bad "resync: '$out'"
# an id not in the table (257)
cp "$TMP/hb.bin" "$TMP/u.bin"; put "$TMP/u.bin" 7 01; put "$TMP/u.bin" 8 01
out=$("$MAV" decode < "$TMP/u.bin")
[ "$out" = "257 UNKNOWN sys=1 comp=1 seq=0 len=6" ] && ok "an unknown id: '$out'" || bad "unknown: '$out'"

# ---- usage errors ----------------------------------------------------------------
err() {
  want=$1; shift
  out=$("$MAV" "$@" 2>"$TMP/err"); rc=$?
  if [ $rc -eq 2 ] && [ -z "$out" ] && [ "$(head -n 1 "$TMP/err")" = "vigil-mav: $want" ]; then
    ok "'$*': $want"
  else bad "'$*': exit $rc, stdout '$out', stderr '$(head -n 1 "$TMP/err")' (want '$want')"; fi
}
err "HEARTBEAT has no field 'q'" encode HEARTBEAT q=1
err "type: '300' is not a uint8_t" encode HEARTBEAT type=300
err "lat: '-2147483649' is not a int32_t" encode GLOBAL_POSITION_INT lat=-2147483649
err "q: 3 values given, the array holds 4" encode HOME_POSITION q=1,2,3
err "text: 51 characters, the field holds 50" encode STATUSTEXT text=$(printf '%051d' 0)
err "field 'type' given twice" encode HEARTBEAT type=1 type=2
err "encode: unknown message 'ATTITUDE'" encode ATTITUDE
err "--key: MAVLink 1 frames cannot be signed" encode --v1 --key $KEY HEARTBEAT
err "--key 'abc': expected 64 hex digits" decode --key abc
err "--seq '256': expected an integer in 0 .. 255" encode --seq 256 HEARTBEAT
err "--link and --timestamp sign a frame: they need --key" encode --timestamp 5 HEARTBEAT
# the input ends inside a frame: it is named, and the frame inside it read
out=$( { printf '\375\310\000\000\003\001\001\114\000\000'
          "$MAV" encode --sys 1 --comp 1 HEARTBEAT custom_mode=77; } |
  "$MAV" decode | sed 's/^\(0 HEARTBEAT\) .* \(custom_mode=[0-9]*\) .*/\1 \2/' | tr '\n' '|')
[ "$out" = "! incomplete|0 HEARTBEAT custom_mode=77|" ] &&
  ok "a frame cut by the end of the input is named, the frame inside it read" ||
  bad "end of input inside a frame: '$out'"
finish
