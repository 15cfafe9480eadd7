#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Windows of the distributed mode (docs/design/distributed.md "Windows"):
# a clock grants K ticks at once when no frame, detection or scheduled
# event can reach a UAV inside them. In a private network namespace:
#  - urban6 through the join of UAV 6 at 1200 s, on 1 shard (the node
#    delivers the frames between its own UAVs) and on 3 shards, windows on
#    and off (--no-windows): the compared outputs are the in-process run's
#    in every case, and no window let anything reach a UAV it had stepped;
#  - radio_all (path loss, occlusion, bursts, airtime: not a pure range
#    gate) on 2 shards: the same with windows;
#  - the tightness of the bound on headon (two UAVs one per shard, closing
#    head-on at full speed from 0.35 m outside the range): with the
#    computed K the outputs are the in-process run's; with windows one tick
#    longer than the range bound (VIGIL_WINDOW_EXTRA=1, test only) a frame
#    arrives inside a window and the outputs differ.
. tests/support/lib.sh
if ! can_unshare; then
  echo "  SKIP: cannot create a network namespace (unshare -n); not run"
  exit 0
fi
files="tracks.csv timeseries.csv idleness.csv info.csv intruders.csv vigil.lcmlog"
# run SCENARIO NAME TAG [vigil-sim options]: distributed run into $TMP/TAG
run() {
  sc=$1 name=$2 tag=$3
  shift 3
  host_sim/scripts/netns.sh "$BUILD/sim" "$sc" "$TMP/$tag" --no-baseline --quiet "$@" \
    2>"$TMP/$tag.err" || bad "$tag: the run failed: $(tail -1 "$TMP/$tag.err")"
  c=$TMP/$tag/$name/control.txt
  echo "    $tag: $(value windows "$c") windows, mean K $(value window_mean "$c"), \
$(value window_rx_local "$c") frames delivered by the nodes inside windows"
}
# same TAG NAME: every compared file identical to the in-process run's
same() {
  for f in $files; do
    if cmp -s "$TMP/mem-$2/$2/$f" "$TMP/$1/$2/$f"; then ok "$1: $f identical to the in-process run"
    else bad "$1: $f differs from the in-process run"; fi
  done
}
# differs TAG NAME: one compared file at least differs
differs() {
  d=""
  for f in $files; do cmp -s "$TMP/mem-$2/$2/$f" "$TMP/$1/$2/$f" || d="$d $f"; done
  [ -n "$d" ] && ok "$1: differs from the in-process run:$d" || bad "$1: identical to the in-process run"
}
win() { value "$1" "$TMP/$2/$3/control.txt"; }

echo "urban6 to 1500 s, windows on (1 and 3 shards) and off (3 shards)"
u=host_sim/scenarios/urban6.ini
$SIM $u --out "$TMP/mem-urban6" --duration 1500 --no-baseline --quiet || bad "in-process run failed"
run $u urban6 u1 --shards 1 --duration 1500
run $u urban6 u3 --shards 3 --duration 1500
run $u urban6 u3off --shards 3 --duration 1500 --no-windows
for t in u1 u3 u3off; do same $t urban6; done
check "$(win window_mean u1 urban6) > 4" "1 shard: a clock grants $(win window_mean u1 urban6) ticks on average"
check "$(win window_rx_local u1 urban6) > 0" "1 shard: its node delivered $(win window_rx_local u1 urban6) frames between its UAVs inside windows"
check "$(win window_mean u3 urban6) > 2" "3 shards: $(win window_mean u3 urban6) ticks a clock"
check "$(win window_mean u3off urban6) == 1" "--no-windows: one tick a clock ($(win windows u3off urban6) clocks)"
for t in u1 u3 u3off; do
  check "$(win window_missed $t urban6) == 0" "$t: nothing reached a UAV inside a window"
  check "$(value refused_total "$TMP/$t/urban6/control.txt") == 0" "$t: nothing refused"
done

echo "radio_all (every radio model) on 2 shards"
r=tests/fixtures/sim/radio_all.ini
$SIM $r --out "$TMP/mem-radio_all" --duration 600 --no-baseline --quiet || bad "in-process run failed"
run $r radio_all ra --shards 2 --duration 600
same ra radio_all
check "$(win window_missed ra radio_all) == 0" "radio_all: nothing reached a UAV inside a window"
check "$(win window_rx_local ra radio_all) == 0" "radio_all: not a pure range gate, so no node delivered a frame itself"

echo "headon: the bound is tight"
h=tests/fixtures/sim/headon.ini
$SIM $h --out "$TMP/mem-headon" --quiet >/dev/null || bad "in-process run failed"
run $h headon h0 --shards 2
same h0 headon
check "$(win window_first h0 headon) == 5" "the first window: K = $(win window_first h0 headon) (a frame sent at tick 4 arrives at 5)"
check "$(win window_missed h0 headon) == 0" "computed K: nothing reached a UAV inside a window"
export VIGIL_WINDOW_EXTRA=1
run $h headon h1 --shards 2
unset VIGIL_WINDOW_EXTRA
check "$(win window_first h1 headon) == 6" "forced: the first window K + 1 = $(win window_first h1 headon)"
differs h1 headon
check "$(win window_missed h1 headon) > 0" "K + 1: $(win window_missed h1 headon) deliveries fell inside a window"
finish
