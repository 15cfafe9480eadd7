#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# make size: footprint of the core on Cortex-M4 (arm-none-eabi, -Os).
#   tools/scripts/size-report.sh LIB OBJDIR SIZEOF_OBJ [SIZEOF_OBJ_16x16 [PATROL_ONLY_DIR [IMAGE]]]
# Prints .text/.data/.bss per module, the largest stack frames, the size of
# each public state struct, and fails if the library references the heap
# or stdio. With VIGIL_PLAN_IMAGES (link maps, set by tools/mk/size.mk) it
# also sums the planner's flash in linked images and holds its budget.
set -eu
lib=$1 objdir=$2 szobj=$3 szobj16=${4:-} patrol_only=${5:-} image=${6:-}
SIZE=${ARM_SIZE:-arm-none-eabi-size}
NM=${ARM_NM:-arm-none-eabi-nm}
status=0

echo "== flash and RAM per module (Cortex-M4F, -Os, bytes)"
printf '  %-16s %7s %7s %7s\n' module .text .data .bss
patrol_core=0 total=0 path_size=0 planner=0 planner_rect=0
# every object under objdir, the planner's in plan/ too: a module in a
# subfolder is named by its path (plan/poly)
for o in $(find "$objdir" -name '*.o' | sort); do
  m=${o#"$objdir"/}; m=${m%.o}
  set -- $($SIZE -B "$o" | awk 'NR == 2 { print $1, $2, $3 }')
  printf '  %-16s %7d %7d %7d\n' "$m" "$1" "$2" "$3"
  total=$((total + $1 + $2))
  if [ "$2" -ne 0 ] || [ "$3" -ne 0 ]; then
    echo "  FAIL: $m has .data/.bss: the core keeps no state in globals"; status=1
  fi
  case $m in patrol|info|wire|agent) patrol_core=$((patrol_core + $1 + $2)) ;; esac
  case $m in path) path_size=$1 ;; esac
  case $m in plan/plan|plan/plan_*) planner_rect=$((planner_rect + $1 + $2)) ;; esac
  case $m in plan/*) planner=$((planner + $1 + $2)) ;; esac
done
printf '  %-16s %7d\n' total "$total"
# the planner: its parts' objects (the flash budget is held in linked images, below)
printf '  planner objects: plan + plan_* %d B, with poly* %d B (before linking)\n' \
  "$planner_rect" "$planner"
if [ -n "$patrol_only" ]; then
  a_full=$($SIZE -B "$objdir/agent.o" | awk 'NR == 2 { print $1 + $2 }')
  a_po=$($SIZE -B "$patrol_only/agent.o" | awk 'NR == 2 { print $1 + $2 }')
  patrol_core=$((patrol_core - a_full + a_po))
  echo "  agent built patrol-only (VIGIL_AGENT_GRID=0): $a_po bytes .text (with the grid mission: $a_full)"
fi
printf '  patrol core (patrol + info + wire + agent): %d bytes in the objects (+ path %d)\n' "$patrol_core" "$path_size"

if [ -n "$image" ]; then
  # Sum, in a linked image (--gc-sections), the code of the symbols each
  # group of objects defines: what a flight firmware really carries.
  in_image() {
    syms=$(for o in "$@"; do $NM --defined-only "$o" | awk 'NF == 3 && $2 ~ /[TtRr]/ { print $3 }'; done | sort -u)
    # one line per symbol instance (address included): static helpers of
    # the same name in two objects are two copies and both count
    $NM -S "$image" | awk 'NF == 4 { print $4, $2, $1 }' | sort -u |
      while read -r name hex addr; do echo "$syms" | grep -qx "$name" && echo $((0x$hex)); done |
      awk '{ t += $1 } END { print t + 0 }'
  }
  core_linked=$(in_image "$objdir/patrol.o" "$objdir/info.o" "$objdir/wire.o" "$patrol_only/agent.o")
  path_linked=$(in_image "$objdir/path.o")
  img_text=$($SIZE -B "$image" | awk 'NR == 2 { print $1 }')
  echo "  in a linked patrol-only image (firmware/target/examples/flight_example.c, --gc-sections):"
  printf '    patrol core %d bytes, path %d bytes, whole image .text %d (with libc/libm parts)\n' \
    "$core_linked" "$path_linked" "$img_text"
  if [ "$core_linked" -le 6144 ]; then
    echo "    patrol core target 6144 B: met ($((6144 - core_linked)) B to spare)"
  else
    echo "    FAIL: patrol core target 6144 B: over by $((core_linked - 6144)) B"; status=1
  fi
fi

echo "== largest stack frames (-fstack-usage; budget 512 B per function)"
find "$objdir" -name "*.su" | sort | xargs cat 2>/dev/null | awk -F'\t' '{ n = split($1, a, ":"); printf "%7d  %-8s %s\n", $2, $3, a[n] }' |
  sort -rn | head -12 | sed 's/^/  /'
over=$(find "$objdir" -name "*.su" | sort | xargs cat | awk -F'\t' '$2 > 512 || $3 !~ /static/' | head -5)
if [ -n "$over" ]; then echo "  FAIL: frames over 512 B or not static:"; echo "$over"; status=1; fi

echo "== worst-case stack depth per entry point (frame + deepest callee chain; -fcallgraph-info)"
cis=$(find "$objdir" -name '*.ci' | sort)
if [ -n "$cis" ]; then
  awk -f "$(dirname "$0")/stack-depth.awk" $cis || status=1
else
  echo "  (no call-graph files: rebuild the target objects)"
fi

# the planner's budgets: workspace and stack
plan_ws=$($NM -S "$szobj" | awk '$4 == "vigil_sizeof_plan_ws" { print $2 }')
if [ -n "$plan_ws" ]; then
  plan_ws=$((0x$plan_ws))
  if [ "$plan_ws" -le 32768 ]; then
    echo "== planner workspace: sizeof(struct vigil_plan_ws) = $plan_ws B, budget 32768 B: met"
  else
    echo "== FAIL: planner workspace: sizeof(struct vigil_plan_ws) = $plan_ws B, over the 32768 B budget"; status=1
  fi
else
  echo "== FAIL: planner workspace: no vigil_sizeof_plan_ws in $(basename "$szobj")"; status=1
fi
if ls "$objdir"/plan/plan*.ci >/dev/null 2>&1; then
  for e in $($NM --defined-only "$objdir"/plan/*.o 2>/dev/null |
             awk '$2 == "T" && ($3 ~ /^vigil_plan/ || $3 ~ /^vigil_poly/) { print $3 }' | sort -u); do
    d=$(awk -v entry="$e" -f "$(dirname "$0")/stack-depth.awk" $cis | awk 'NR == 1 { print $1 }')
    if [ -n "$d" ] && [ "$d" -gt 1024 ]; then
      echo "  FAIL: planner stack: $e needs $d B, over the 1024 B budget"; status=1
    fi
  done
  d=$(awk -v entry=vigil_plan -f "$(dirname "$0")/stack-depth.awk" $cis | awk 'NR == 1 { print $1 }')
  echo "== planner stack: vigil_plan needs $d B (budget 1024 B deepest, 512 B per frame)"
fi

show_sizes() {
  $NM -S "$1" | awk '/vigil_sizeof_/ { sub("vigil_sizeof_", "", $4); print $4, $2 }' |
    while read -r name hex; do printf '  %-10s %8d\n' "$name" "$((0x$hex))"; done
}
echo "== sizeof public state structs on the target (bytes; limits from config.h)"
show_sizes "$szobj"
if [ -n "$patrol_only" ]; then
  echo "== patrol-only build (VIGIL_AGENT_GRID=0)"
  show_sizes "$patrol_only/sizeof.o" | grep -E '^  agent'
fi
if [ -n "$szobj16" ]; then
  echo "== the same with VIGIL_GRID_MAX_W = _H = 16"
  show_sizes "$szobj16" | grep -E '^  grid'
fi

# The planner's flash in linked images (budget 24 KiB: the whole planner,
# paper method, polygon planner and rectangle input, in one image).
# VIGIL_PLAN_IMAGES (tools/mk/target.mk): the link maps of
# firmware/target/examples/plan_example.c built with the methods paper and
# merged only, sweep only (which takes rectangles too, through
# vigil_plan_rects) and all three (firmware/plan/plan.c compiled for each
# with VIGIL_PLAN_WITH_RECT / _SWEEP), --gc-sections. The planner's flash in an image is the
# sum of the .text/.rodata/.data input sections it keeps from plan*.o and
# poly*.o (tools/scripts/map-sum.awk); path, fmath (the sine, cosine,
# tangent and arc tangent) and libc/libm are shown apart, with the members
# of libc, libm and libgcc the image keeps and their bytes.
# The rectangle-only and polygon-only images are gated at 24576 B; the
# image with both is reported against it but does not fail the gate while
# two planners exist.
if [ -n "${VIGIL_PLAN_IMAGES:-}" ]; then
  echo "== planner flash in linked images (firmware/target/examples/plan_example.c, --gc-sections; budget 24576 B)"
  msum() { awk -v re="$2" -f "$(dirname "$0")/map-sum.awk" "$1"; }
  for map in $VIGIL_PLAN_IMAGES; do
    kind=$(basename "$map" .map)
    pl=$(msum "$map" '\\((plan[a-z_]*|poly[a-z_]*)\\.o\\)$')
    pr=$(msum "$map" '\\((plan[a-z_]*)\\.o\\)$')
    pp=$(msum "$map" '\\((poly[a-z_]*)\\.o\\)$')
    pa=$(msum "$map" '\\(path\\.o\\)$')
    lc=$(msum "$map" 'lib(c|c_nano|m|gcc)\\.a')
    case $kind in
      rect) what="paper + merged only" ;;
      poly) what="sweep only (polygons, rectangles)" ;;
      *) what="all three methods" ;;
    esac
    fm=$(msum "$map" '\\(fmath\\.o\\)$')
    printf '  %-34s planner %6d B (plan* %d, poly* %d); + path %d, fmath %d, libc/libm %d\n' \
      "$what:" "$pl" "$pr" "$pp" "$pa" "$fm" "$lc"
    printf '    libc/libm/libgcc kept:'
    awk -v re='lib(c|c_nano|m|gcc)\\.a' -v list=1 -f "$(dirname "$0")/map-sum.awk" "$map" |
      sed 's/^lib_a-//; s/^libc_a-//; s/^libm_a-//' | awk '{ printf " %s %s", $1, $2 } END { print "" }'
    gate=24576
    if [ "$pl" -le $gate ]; then
      verdict="met ($((gate - pl)) B to spare)"
    else
      verdict="not met (over by $((pl - gate)) B)"
    fi
    case $kind in
      rect|poly)
        if [ "$pl" -le $gate ]; then echo "    $kind: $gate B: $verdict"
        else echo "    FAIL: $kind: $gate B: $verdict"; status=1; fi ;;
      *) echo "    combined: $verdict (reported, not gated)" ;;
    esac
  done
fi
# The MAVLink module in a linked image (VIGIL_MAV_IMAGE, tools/mk/target.mk):
# firmware/target/examples/mav_example.c parses signed MAVLink 2 and sends and
# decodes what a companion does, --gc-sections. Its flash is the sum of the
# input sections kept from mavlink*.o and sha256.o (libc apart: the flight
# image links memcpy, memmove and memset anyway); its RAM is the image's
# .data + .bss, the state a companion holds for it (a parser, a signing state
# with four streams, one frame to send). Held to the budget of mavlink and
# autopilot together (6144 B flash, 1536 B RAM), of which this is a share.
if [ -n "${VIGIL_MAV_IMAGE:-}" ]; then
  map=${VIGIL_MAV_IMAGE%.elf}.map
  echo "== MAVLink in a linked image (firmware/target/examples/mav_example.c, --gc-sections)"
  msum() { awk -v re="$2" -f "$(dirname "$0")/map-sum.awk" "$1"; }
  mv=$(msum "$map" '\\((mavlink[a-z_]*)\\.o\\)$')
  sh=$(msum "$map" '\\((sha256)\\.o\\)$')
  lc=$(msum "$map" 'lib(c|c_nano|m|gcc)\\.a')
  ram=$($SIZE -B "$VIGIL_MAV_IMAGE" | awk 'NR == 2 { print $2 + $3 }')
  fl=$((mv + sh))
  printf '  flash %d B (mavlink* %d, sha256 %d; libc %d apart), RAM %d B (.data + .bss)\n' \
    "$fl" "$mv" "$sh" "$lc" "$ram"
  $NM -S "$VIGIL_MAV_IMAGE" | awk '
    function hex(h,  v, i) { v = 0; h = tolower(h); for (i = 1; i <= length(h); i++) v = v * 16 + index("0123456789abcdef", substr(h, i, 1)) - 1; return v }
    NF == 4 && $4 == "vigil_mav_parse" { parse = hex($2) }
    NF == 4 && ($4 ~ /^f_/ || $4 == "vigil_mav_msgs") { table += hex($2) }
    NF == 4 && $4 == "sha_k" { k = hex($2) }
    END { printf "    of which: vigil_mav_parse %d B, the table (entries and field lists) %d B, SHA-256 constants %d B\n", parse, table, k }'
  if [ "$fl" -le 6144 ] && [ "$ram" -le 1536 ]; then
    echo "    mavlink + autopilot budget 6144 B flash, 1536 B RAM: mavlink's share leaves $((6144 - fl)) B and $((1536 - ram)) B"
  else
    echo "    FAIL: mavlink alone is over the mavlink + autopilot budget (6144 B flash, 1536 B RAM)"; status=1
  fi
  for e in vigil_mav_parse vigil_mav_send; do
    d=$(awk -v entry=$e -f "$(dirname "$0")/stack-depth.awk" $cis | awk 'NR == 1 { print $1 }')
    echo "    stack: $e needs $d B"
  done
fi
# The autopilot over MAVLink in a linked image (VIGIL_AP_IMAGE,
# tools/mk/target.mk): firmware/target/examples/ap_example.c runs the
# companion's loop, signed, --gc-sections. Its flash is mavlink*.o,
# sha256.o, autopilot.o, geo.o, fmath.o (the sine for home and the fence,
# the arc tangent for the yaw) and whatever libm it links, libc and libgcc
# apart as above; its RAM is the image's .data + .bss but the fence
# storage (the planner's input) and the planner's workspace, which lends
# the download its stage (both the planner's, counted there). Budget:
# 6144 B flash, 1536 B RAM; RAM is gated, flash reported while over.
if [ -n "${VIGIL_AP_IMAGE:-}" ]; then
  map=${VIGIL_AP_IMAGE%.elf}.map
  echo "== MAVLink + autopilot in a linked image (firmware/target/examples/ap_example.c, --gc-sections)"
  msum() { awk -v re="$2" -f "$(dirname "$0")/map-sum.awk" "$1"; }
  mv=$(msum "$map" '\\((mavlink[a-z_]*)\\.o\\)$')
  sh=$(msum "$map" '\\((sha256)\\.o\\)$')
  au=$(msum "$map" '\\((autopilot)\\.o\\)$')
  ge=$(msum "$map" '\\((geo)\\.o\\)$')
  fm=$(msum "$map" '\\((fmath)\\.o\\)$')
  lm=$(msum "$map" 'libm\\.a')
  lc=$(msum "$map" 'lib(c|c_nano|gcc)\\.a')
  all=$($SIZE -B "$VIGIL_AP_IMAGE" | awk 'NR == 2 { print $2 + $3 }')
  fz=$($NM -S "$VIGIL_AP_IMAGE" | awk 'NF == 4 && $4 == "fence" { print $2 }')
  sz=$($NM -S "$VIGIL_AP_IMAGE" | awk 'NF == 4 && $4 == "plan_ws" { print $2 }')
  az=$($NM -S "$VIGIL_AP_IMAGE" | awk 'NF == 4 && $4 == "ap" { print $2 }')
  if [ -z "$fz" ] || [ -z "$sz" ] || [ -z "$az" ]; then
    # a symbol missing would read as 0 B and pass the RAM budget unmeasured
    echo "  FAIL: no fence, plan_ws or ap in $(basename "$VIGIL_AP_IMAGE")"; exit 1
  fi
  fz=$((0x$fz)); sz=$((0x$sz)); az=$((0x$az))
  ram=$((all - fz - sz))
  fl=$((mv + sh + au + ge + fm + lm))
  printf '  flash %d B (mavlink* %d, sha256 %d, autopilot %d, geo %d, fmath %d, libm %d; libc and libgcc %d apart)\n' \
    "$fl" "$mv" "$sh" "$au" "$ge" "$fm" "$lm" "$lc"
  printf '  RAM %d B (.data + .bss: struct vigil_ap %d B, a signing state with 4 streams, one frame to send)\n' "$ram" "$az"
  printf '  beside it, the planner'"'"'s: the fence storage %d B (its input) and its workspace %d B, which holds the download'"'"'s stage\n' "$fz" "$sz"
  if [ "$fl" -le 6144 ]; then v="met ($((6144 - fl)) B to spare)"; else v="not met (over by $((fl - 6144)) B)"; fi
  echo "    flash budget 6144 B: $v (reported, not gated)"
  if [ "$ram" -le 1536 ]; then
    echo "    RAM budget 1536 B: met ($((1536 - ram)) B to spare)"
  else
    echo "    FAIL: RAM budget 1536 B: over by $((ram - 1536)) B"; status=1
  fi
  for e in vigil_ap_rx vigil_ap_tx vigil_ap_tick; do
    d=$(awk -v entry=$e -f "$(dirname "$0")/stack-depth.awk" $cis | awk 'NR == 1 { print $1 }')
    echo "    stack: $e needs $d B"
  done
fi
if [ -f "$objdir/plan/poly.o" ]; then
  p_ws=$($NM -S "$szobj" | awk '$4 == "vigil_sizeof_poly_ws" { print $2 }')
  if [ -z "$p_ws" ]; then
    # no symbol: read as 0 B, the budget would pass without a measurement
    echo "== FAIL: polygon planner workspace: no vigil_sizeof_poly_ws in $(basename "$szobj")"; status=1
  else
    p_ws=$((0x$p_ws))
    if [ "$p_ws" -le 32768 ]; then
      echo "== polygon planner workspace: sizeof(struct vigil_poly_ws) = $p_ws B, budget 32768 B: met"
    else
      echo "== FAIL: polygon planner workspace: sizeof(struct vigil_poly_ws) = $p_ws B, over the 32768 B budget"; status=1
    fi
  fi
  d=$(awk -v entry=vigil_pl_poly_plan -f "$(dirname "$0")/stack-depth.awk" $cis | awk 'NR == 1 { print $1 }')
  if [ -n "$d" ]; then
    echo "== method sweep's stack: vigil_pl_poly_plan needs $d B (budget 1024 B deepest, 512 B per frame)"
  else
    echo "== FAIL: method sweep's stack: no call-graph depth for vigil_pl_poly_plan"; status=1
  fi
fi

echo "== heap and stdio references in $(basename "$lib")"
defined=$($NM --defined-only "$lib" | awk 'NF == 3 { print $3 }' | sort -u)
external=$($NM -u "$lib" | awk '$1 == "U" { print $2 }' | sort -u |
  while read -r sym; do echo "$defined" | grep -qx "$sym" || echo "$sym"; done)
bad=$(echo "$external" | grep -xE 'malloc|free|calloc|realloc|_malloc_r|_free_r|_calloc_r|_realloc_r|_sbrk|_sbrk_r|printf|fprintf|sprintf|snprintf|vprintf|vsnprintf|puts|fputs|putchar|fputc|fwrite|fread|fopen|fclose|fflush|_printf_r|_puts_r|_fwrite_r|__sfvwrite_r|stdout|stderr|_impure_ptr|abort|exit|__assert_func' || true)
if [ -n "$bad" ]; then
  echo "  FAIL: $(echo $bad)"; status=1
else
  echo "  none; everything the core needs from outside: $(echo $external)"
fi
exit $status
