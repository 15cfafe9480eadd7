#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# check-plan-geom.sh OBJ...: the planner's objects (firmware/plan/*.c, built
# with -g) define each geometry primitive once, in the kernel plan_geom.o.
# Run by make test. Fails when
#   - a vigil_geom_ function is defined in no object or in more than one,
#     or in an object other than plan_geom.o;
#   - plan_geom.o defines a global function outside the vigil_geom_ names;
#   - another planner object defines a function named like a kernel one
#     without its prefix (orient, closest, seg_d2, ...) or like one of the
#     helpers the kernel replaced (dist_pt, cross3, seg_seg, ...);
#   - the router (vigil_pl_route_*) is defined outside plan_route.o, or an
#     object defines a router of its own by a former name (node_sees,
#     vigil_pl_route).
# Functions come from nm (what the object defines) and from the debug
# information (DWARF subprograms that are not declarations), so a static
# copy is found even where the compiler inlined it everywhere.
set -eu
[ $# -gt 0 ] || { echo "usage: check-plan-geom.sh OBJ..." >&2; exit 2; }
NM=${NM:-nm}
READELF=${READELF:-readelf}
# the helpers the kernel replaced, by the names the planners gave them
FORMER="dist dist_pt sq_dist closest pt_seg_d2 pt_seg_dist seg_param lerp cross3 orient
 seg_d2 seg_seg box_gap2 rect_gap bbox inside crossings capsule sort_f near_d2
 seg_hits in_area line_x seg_box area2 node_sees vigil_pl_route"
kernel=""
for o in "$@"; do
  [ "$(basename "$o")" = plan_geom.o ] && kernel=$o
done
[ -n "$kernel" ] || { echo "check-plan-geom: no plan_geom.o among the objects"; exit 1; }
dir=$(mktemp -d "${TMPDIR:-/tmp}/vigil-geom.XXXXXX")
trap 'rm -rf "$dir"' EXIT
# the functions an object defines: nm's text symbols (local and global,
# compiler suffixes such as .constprop.0 cut off) and DWARF's definitions
funcs() {
  {
    "$NM" --defined-only "$1" | awk '$2 ~ /^[TtWw]$/ { sub(/\..*/, "", $3); print $3 }'
    "$READELF" --debug-dump=info "$1" 2>/dev/null | awk '
      /\(DW_TAG_/ { if (sub_ && name != "" && !decl) print name
                    sub_ = ($0 ~ /\(DW_TAG_subprogram\)/); name = ""; decl = 0; next }
      sub_ && /DW_AT_name/ { n = split($0, f, ": "); name = f[n] }
      sub_ && /DW_AT_declaration/ { decl = 1 }
      END { if (sub_ && name != "" && !decl) print name }'
  } | sort -u
}
status=0
"$NM" --defined-only "$kernel" | awk '$2 == "T" { print $3 }' | sort -u > "$dir/kernel"
if [ ! -s "$dir/kernel" ]; then
  echo "check-plan-geom: $kernel defines no function"; exit 1
fi
bad=$(grep -v '^vigil_geom_' "$dir/kernel" || true)
if [ -n "$bad" ]; then
  echo "check-plan-geom: $kernel defines global functions outside vigil_geom_: $bad"; status=1
fi
# the banned names: the kernel's without their prefix, and the former helpers
{ sed 's/^vigil_geom_//' "$dir/kernel"; for n in $FORMER; do echo "$n"; done; } | sort -u > "$dir/banned"
: > "$dir/alldefs"
for o in "$@"; do
  "$NM" --defined-only "$o" | awk '$2 == "T" && $3 ~ /^vigil_geom_/ { print $3 }' >> "$dir/alldefs"
  [ "$o" = "$kernel" ] && continue
  funcs "$o" > "$dir/f"
  if [ "$(basename "$o")" != plan_route.o ]; then
    hits=$(grep '^vigil_pl_route_' "$dir/f" || true)
    if [ -n "$hits" ]; then
      echo "check-plan-geom: $o defines router functions: $(echo $hits) (use plan_route.c)"; status=1
    fi
  fi
  hits=$(grep '^vigil_geom_' "$dir/f" || true)
  if [ -n "$hits" ]; then
    echo "check-plan-geom: $o defines kernel functions: $(echo $hits)"; status=1
  fi
  hits=$(comm -12 "$dir/f" "$dir/banned" | tr '\n' ' ')
  if [ -n "$hits" ]; then
    echo "check-plan-geom: $o defines geometry of its own: $hits(use plan_geom.c)"; status=1
  fi
done
# every kernel symbol defined exactly once over all the objects
sort "$dir/alldefs" | uniq -c | awk '$1 != 1 { print $2 " defined " $1 " times" }' > "$dir/dups"
if [ -s "$dir/dups" ]; then
  echo "check-plan-geom: $(tr '\n' ';' < "$dir/dups")"; status=1
fi
if [ $status -eq 0 ]; then
  echo "check-plan-geom: $# planner objects, $(wc -l < "$dir/kernel") geometry functions, each defined once (plan_geom.o); one router (plan_route.o)"
fi
exit $status
