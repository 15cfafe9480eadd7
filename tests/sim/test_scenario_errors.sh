#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Scenario files with errors are rejected with file, line and field.
. tests/support/lib.sh
t() { # t EXPECTED-MESSAGE-PART < scenario text
  cat > "$TMP/bad.ini"
  if out=$($SIM "$TMP/bad.ini" --out "$TMP/o" --quiet 2>&1); then
    bad "accepted a bad scenario (expected '$1')"
  elif echo "$out" | grep -qF "$TMP/bad.ini:$1"; then
    ok "rejected: $(echo "$out" | sed "s|$TMP/||")"
  else
    bad "wrong message: $out (expected '$TMP/bad.ini:$1')"
  fi
}
printf '[world]\nname = x\n[radio]\nloss = 1.5\n' | t "4: [radio] loss:"
printf '[world]\nduration = ten\n' | t "2: [world] duration:"
printf '[area]\nrect = 0 0 10\n' | t "2: [area] rect:"
printf '[area]\nrect = 0 0 10 10\nobstacle = 5 5 4 6\n' | t "3: [area] obstacle:"
printf '[area]\nrect = 0 0 10 10\n[uav]\nid = 1\nvmax = 0.3\nspeed = 2\n' | t "6: [uav] speed: unknown key"
printf '[area]\nrect = 0 0 10 10\n[uav]\nid = 1\nvmax = 0.3\n[uav]\nid = 1\nvmax = 0.2\n' | t "6: [uav] id: UAV 1 defined twice"
printf '[area]\nrect = 0 0 10 10\n[uav]\nid = 1\nvmax = 0.3\n[event]\nat = 5\nkind = fail\nuav = 9\n' | t "6: [event] uav: no UAV with id 9"
printf '[area]\nrect = 0 0 10 10\n[uav]\nid = 1\nvmax = 0.3\n[event]\nat = 5\nkind = explode\n' | t "8: [event] kind:"
printf '[bogus]\n' | t "1: unknown section [bogus]"
printf '[world]\nname = x\n[world]\n' | t "3: section [world] appears twice"
printf '[grid]\nrow = ..x.\n' | t "2: [grid] row:"
printf '[world]\njust words\n' | t "2: expected 'key = value'"
finish
