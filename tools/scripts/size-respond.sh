#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tools/scripts/size-respond.sh OBJDIR PO_AGENT PO_IMAGE RESP_AGENT RESP_IMAGE
# The patrol core (patrol + info + wire + agent) as linked in the flight
# image without and with the responder (VIGIL_AGENT_RESPOND), summed over
# the core's symbols as tools/scripts/size-report.sh does.
set -eu
objdir=$1 po_agent=$2 po_image=$3 r_agent=$4 r_image=$5
NM=${ARM_NM:-arm-none-eabi-nm}
in_image() {
  image=$1; shift
  syms=$(for o in "$@"; do $NM --defined-only "$o" | awk 'NF == 3 && $2 ~ /[TtRr]/ { print $3 }'; done | sort -u)
  $NM -S "$image" | awk 'NF == 4 { print $4, $2, $1 }' | sort -u |
    while read -r name hex addr; do echo "$syms" | grep -qx "$name" && echo $((0x$hex)); done |
    awk '{ t += $1 } END { print t + 0 }'
}
po=$(in_image "$po_image" "$objdir/patrol.o" "$objdir/info.o" "$objdir/wire.o" "$po_agent")
re=$(in_image "$r_image" "$objdir/patrol.o" "$objdir/info.o" "$objdir/wire.o" "$r_agent")
echo "== responding to events (VIGIL_AGENT_RESPOND; flight_example.c as a responder)"
printf '  patrol core, linked: patrol-only (VIGIL_AGENT_RESPOND=0) %d B; patrol+respond %d B: responding adds %d B\n' \
  "$po" "$re" $((re - po))
