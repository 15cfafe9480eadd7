#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Write vigil/limits_installed.h on stdout: the compile-time limits a
# library is built with, pinned. Every overridable VIGIL_ limit of the
# public headers (a default under "#ifndef VIGIL_X") is evaluated by the C
# preprocessor twice, with the build's flags and without (the default), and
# gets a check that stops a consumer's compile with an #error naming the
# limit when it would see another value than the library. config.h includes
# the header before it applies its defaults, so at that point a limit is
# defined only if the consumer defined it.
#   tools/scripts/limits-header.sh INCLUDE_DIR CC [FLAGS...]
# FLAGS: the -D options the library was built with (others are ignored).
set -eu
inc=$1 cc=$2
shift 2
defs=""
for f in "$@"; do case $f in -D*) defs="$defs $f" ;; esac; done
# a limit: "#ifndef VIGIL_X" followed by "#define VIGIL_X VALUE" (an include
# guard's #define has no value; the assertion hooks of port.h are not limits)
names=$(awk '$1 == "#ifndef" { n = $2; next }
  $1 == "#define" && $2 == n && NF > 2 && n ~ /^VIGIL_/ && n !~ /^VIGIL_ASSERT/ { print n }
  { n = "" }' "$inc"/vigil/*.h | sort -u)
[ -n "$names" ] || { echo "limits-header.sh: no limits found in $inc/vigil" >&2; exit 1; }
# values [DEFS]: "NAME VALUE" lines, VALUE the fully expanded definition
values() {
  {
    for h in "$inc"/vigil/*.h; do
      case $h in */limits_installed.h) ;; *) echo "#include \"vigil/${h##*/}\"" ;; esac
    done
    for n in $names; do echo "vigil_limit_ ${n#VIGIL_} $n"; done
  } | $cc -E -P -I"$inc" "$@" -x c - | sed -n 's/^vigil_limit_ \([A-Z0-9_]*\) \(.*\)$/VIGIL_\1 \2/p'
}
# shellcheck disable=SC2086
built=$(values $defs)
dflt=$(values)
[ "$(echo "$built" | wc -l)" -eq "$(echo "$names" | wc -l)" ] ||
  { echo "limits-header.sh: could not evaluate every limit" >&2; exit 1; }

cat <<'HEAD'
/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/limits_installed.h - generated when the library was installed: the
 * compile-time limits it was built with. config.h includes it when
 * VIGIL_INSTALLED is defined (the flags of vigil.pc, vigil-cortex-m4f.pc and
 * the CMake package vigil define it). A consumer that would compile with
 * another value of a limit than the library stops here, with an error that
 * names the limit, rather than link state structs of another size. Other
 * limits need the core built from source (firmware/vigil.mk, CMakeLists.txt).
 */
#ifndef VIGIL_LIMITS_INSTALLED_H
#define VIGIL_LIMITS_INSTALLED_H
HEAD
echo "$built" | while read -r n v; do
  d=$(echo "$dflt" | sed -n "s/^$n //p")
  case $v in
    0[xX]*) float=0 ;;
    *[.eE]*) float=1 ;;
    *) float=0 ;;
  esac
  msg="$n: the installed libvigil was built with $v"
  if [ "$v" = "$d" ]; then
    if [ $float = 1 ]; then
      # the preprocessor cannot compare floats: a pinned float is not defined
      printf '#ifdef %s\n#error "%s (the default): do not define it, or build the core from source"\n#endif\n' \
        "$n" "$msg"
    else
      printf '#if defined(%s) && (%s) != (%s)\n#error "%s (the default): build with that value, or build the core from source"\n#endif\n' \
        "$n" "$n" "$v" "$msg"
    fi
  else
    if [ $float = 1 ]; then
      # the preprocessor cannot compare floats, and a C99 header has no
      # static assertion that can: a library with another value of a float
      # limit cannot be pinned, so it is not installed
      echo "limits-header.sh: $n = $v is not its default ($d): a float limit cannot be pinned in an installed library; build the core from source (firmware/vigil.mk, CMakeLists.txt) for it" >&2
      exit 1
    else
      printf '#if !defined(%s) || (%s) != (%s)\n#error "%s: build with -D%s=%s (the package flags give it), or build the core from source"\n#endif\n' \
        "$n" "$n" "$v" "$msg" "$n" "$v"
    fi
  fi
done
echo '#endif'
