#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tools/bench/radio-table.sh - what the radio models change: urban6 and grid12
# under each model against the disk, over SEEDS seeds: the `make
# radio-table` table of docs/measurements.md (markdown on stdout).
#
#   tools/bench/radio-table.sh [BUILD_DIR] [SEEDS]     (make radio-table)
#
# Each variant is its base scenario with [world] name changed and keys
# added to [radio] (and, for grid12, the map's blocked blocks as
# buildings in [area]); the variant files are written to
# $BUILD/radio/ so a user can run one with make sim SIM_SCENARIO=...
# Outputs: out/radio/<variant>-s<seed>/.
set -eu
BUILD=${1:-build}
SEEDS=${2:-5}
SIM=$BUILD/sim/vigil-sim
DIR=$BUILD/radio
OUT=out/radio
[ -x "$SIM" ] || { echo "radio-table: $SIM missing (make sim-build)" >&2; exit 1; }
mkdir -p "$DIR" "$OUT"
cp -r host_sim/scenarios/maps "$DIR/"

# urban6: 64-byte beacons have their 50 % range at Rcomm = 2 m with
# tx_power = -36 dBm (the other path-loss values: Gazebo RFComms');
# grid12 (Rcomm 6 m): -24 dBm.
PL_U="model = pathloss\ntx_power = -36"
PL_G="model = pathloss\ntx_power = -24"
OC="occlusion = 1"
BU="burst = 0.01 0.1 0 1"
AIR="bitrate = 250000"
CS="bitrate = 250000\ncsma = 1"
# The blocked 2 m cells of maps/yard12.map as buildings (x0 y0 x1 y1).
YARD="obstacle = 4 4 10 8\nobstacle = 16 4 20 8\nobstacle = 10 10 14 14\nobstacle = 4 16 8 20\nobstacle = 16 16 22 20"

variant() { # variant BASE NAME AREA-LINES RADIO-LINES [RCOMM]
  awk -v name="$2" -v area="$3" -v radio="$4" -v rcomm="${5:-}" '
    /^\[area\]/ { print; if (area != "") print area; next }
    /^\[radio\]/ { print; if (radio != "") print radio; next }
    /^name *=/ { print "name = " name; next }
    /^rcomm *=/ && rcomm != "" { print "rcomm = " rcomm; next }
    { print }' "host_sim/scenarios/$1.ini" | sed 's/\\n/\n/g' > "$DIR/$2.ini"
}

variant urban6 u-disk "" ""
variant urban6 u-occl "" "$OC"
variant urban6 u-pl "" "$PL_U"
variant urban6 u-disk10 "" "" 10
variant urban6 u-occl10 "" "$OC" 10
variant urban6 u-pl-occl "" "$PL_U\n$OC"
variant urban6 u-pl-occl-burst "" "$PL_U\n$OC\n$BU"
variant urban6 u-pl-occl-burst-air "" "$PL_U\n$OC\n$BU\n$AIR"
variant urban6 u-pl-occl-burst-csma "" "$PL_U\n$OC\n$BU\n$CS"
variant grid12 g-disk "" ""
variant grid12 g-occl "$YARD" "$OC"
variant grid12 g-pl "" "$PL_G"
variant grid12 g-pl-occl "$YARD" "$PL_G\n$OC"
variant grid12 g-pl-occl-burst "$YARD" "$PL_G\n$OC\n$BU"
variant grid12 g-pl-occl-burst-air "$YARD" "$PL_G\n$OC\n$BU\n$AIR"
variant grid12 g-pl-occl-burst-csma "$YARD" "$PL_G\n$OC\n$BU\n$CS"

key() { sed -n "s/^$2 = //p" "$1/results.txt"; }

run_all() { # run_all PREFIX: every variant of it, every seed
  for f in "$DIR"/$1-*.ini; do
    v=$(basename "$f" .ini)
    s=1
    while [ "$s" -le "$SEEDS" ]; do
      $SIM "$f" --out "$OUT/$v-s$s" --seed "$s" --quiet --no-log >/dev/null || exit 1
      s=$((s + 1))
    done
  done
}
run_all u
run_all g

# mean over the seeds of a results.txt key; negative values (not
# converged / never known) are left out and counted
mean() { # mean VARIANT KEY [KEY2: value = KEY - KEY2]
  s=1; vals=""
  while [ "$s" -le "$SEEDS" ]; do
    d=$OUT/$1-s$s/$1
    a=$(key "$d" "$2")
    if [ $# -ge 3 ]; then b=$(key "$d" "$3"); else b=0; fi
    vals="$vals $a $b"
    s=$((s + 1))
  done
  echo "$vals" | awk -v n="$SEEDS" '{ k = 0; m = 0; for (i = 1; i < NF; i += 2) {
      if ($i < 0) continue; k++; m += $i - $(i + 1) }
    if (k == 0) printf "never"; else if (k < n) printf "%.0f (%d/%d)", m / k, k, n;
    else printf "%.0f", m / k }'
}
ratio() { # mean of KEY / KEY2 over the seeds
  s=1; vals=""
  while [ "$s" -le "$SEEDS" ]; do
    d=$OUT/$1-s$s/$1
    vals="$vals $(key "$d" "$2") $(key "$d" "$3") $(key "$d" "$4")"
    s=$((s + 1))
  done
  echo "$vals" | awk '{ k = 0; m = 0; for (i = 1; i < NF; i += 3) {
      if ($i < 0 || $(i + 1) < 0) continue; k++; m += ($(i + 1) - $i) / $(i + 2) }
    if (k == 0) printf "never"; else printf "%.2f", m / k }'
}
frac() { # delivered / (deliveries the disk of the same seed made)
  s=1; vals=""
  while [ "$s" -le "$SEEDS" ]; do
    vals="$vals $(key "$OUT/$1-s$s/$1" "$2") $(key "$OUT/$3-s$s/$3" "$2")"
    s=$((s + 1))
  done
  echo "$vals" | awk '{ m = 0; k = 0; for (i = 1; i < NF; i += 2) { m += $i / $(i + 1); k++ }
    printf "%.2f", m / k }'
}
sum() { # mean over the seeds of a count (0 when the key is absent: the disk)
  s=1; t=0
  while [ "$s" -le "$SEEDS" ]; do
    x=$(key "$OUT/$1-s$s/$1" "$2")
    t=$((t + ${x:-0}))
    s=$((s + 1))
  done
  echo $((t / SEEDS))
}
coll() { # collided + half-duplex per seed, mean
  s=1; t=0
  while [ "$s" -le "$SEEDS" ]; do
    d=$OUT/$1-s$s/$1
    c=$(key "$d" pairs_collided); h=$(key "$d" pairs_halfduplex)
    t=$((t + ${c:-0} + ${h:-0}))
    s=$((s + 1))
  done
  echo $((t / SEEDS))
}

echo "urban6 (6000 s; start, join at 1200 s, silent failure at 3000 s, intruder at 2000 s), mean of seeds 1..$SEEDS:"
echo
echo "| model | deliveries vs disk | occluded / through walls | conv. start s | conv. join s | conv. failure s | coop / non-coop max idleness s | intruder latency / eq. (18) bound | lost to collisions |"
echo "|---|---|---|---|---|---|---|---|---|"
for v in u-disk u-occl u-disk10 u-occl10 u-pl u-pl-occl u-pl-occl-burst u-pl-occl-burst-air u-pl-occl-burst-csma; do
  printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' "${v#u-}" "$(frac "$v" frames_delivered u-disk)" \
    "$(sum "$v" pairs_occluded) / $(sum "$v" pairs_walled)" "$(mean "$v" conv_0)" "$(mean "$v" conv_1)" "$(mean "$v" conv_2)" \
    "$(mean "$v" coop_hmax_avg) / $(mean "$v" nc_hmax_avg)" \
    "$(ratio "$v" intruder_1_detect intruder_1_all intruder_1_bound)" "$(coll "$v")"
done
echo
echo "grid12 (4 UAVs, Node Count, D = 2, range-limited sharing), mean of seeds 1..$SEEDS:"
echo
echo "| model | deliveries vs disk | occluded / through walls | cover time s | max l_i | lost to collisions |"
echo "|---|---|---|---|---|---|"
for v in g-disk g-occl g-pl g-pl-occl g-pl-occl-burst g-pl-occl-burst-air g-pl-occl-burst-csma; do
  printf '| %s | %s | %s | %s | %s | %s |\n' "${v#g-}" "$(frac "$v" frames_delivered g-disk)" \
    "$(sum "$v" pairs_occluded) / $(sum "$v" pairs_walled)" \
    "$(mean "$v" grid_cover)" "$(mean "$v" grid_lmax)" "$(coll "$v")"
done
