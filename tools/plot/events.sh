#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tools/plot/events.sh OUTDIR OUT.gp - the scenario's events of a vigil-sim
# run as gnuplot arrays, for tools/plot/events.gp: nev, ev_t[k] (s) and
# ev_s[k] (a short label), in time order. The events are those the outputs
# carry (docs/outputs.md): the disturbances of results.txt (conv_<k>_kind:
# 1 join, 2 failure, 3 leave, 4 speed change; k = 0 is the start) and the
# intruders of intruders.csv (appearing, first found).
set -eu
d=${1:?usage: events.sh OUTDIR OUT.gp}
o=${2:?usage: events.sh OUTDIR OUT.gp}
{
  if [ -f "$d/results.txt" ]; then
    awk -F' = ' '{ v[$1] = $2 }
      END { for (k = 1; k < v["n_conv"] + 0; k++) {
              n = v["conv_" k "_kind"] + 0
              s = n == 1 ? "join" : n == 2 ? "failure" : n == 3 ? "leave" : n == 4 ? "speed" : "event"
              printf "%s;%s\n", v["conv_" k "_t"] + 0, s } }' "$d/results.txt"
  fi
  if [ -f "$d/intruders.csv" ]; then
    awk -F';' 'NR > 1 { printf "%s;intruder %d appears\n", $4 + 0, $1
      if ($5 != "") printf "%s;intruder %d found\n", $5 + 0, $1 }' "$d/intruders.csv"
  fi
} | sort -t';' -k1,1g | awk -F';' '{ t[NR] = $1; s[NR] = $2 }
  END { m = NR > 0 ? NR : 1
        printf "nev = %d\narray ev_t[%d]\narray ev_s[%d]\n", NR, m, m
        for (k = 1; k <= NR; k++) printf "ev_t[%d] = %s; ev_s[%d] = \"%s\"\n", k, t[k], k, s[k] }' > "$o"
