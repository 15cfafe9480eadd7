# SPDX-License-Identifier: BSD-3-Clause
# tools/scripts/map-sum.awk - used by tools/scripts/size-report.sh: in a GNU ld link map (-Map),
# the bytes of flash input sections (.text*, .rodata*, .data*) kept from the
# objects whose name matches the regular expression re (awk -v re=...).
# With -v list=1 it prints instead each such object's bytes, one
# "member bytes" line per object (the archive member's name alone), in
# the order of the map.
/^Linker script and memory map/ { on = 1; next }
!on { next }
/^ \.[A-Za-z_.0-9]+$/ { sec = $1; next }
{
  s = ""; a = ""; z = ""; o = ""
  if ($1 ~ /^\./ && $2 ~ /^0x/ && $3 ~ /^0x/ && NF == 4) { s = $1; z = $3; o = $4 }
  else if (sec != "" && $1 ~ /^0x/ && $2 ~ /^0x/ && NF == 3) { s = sec; z = $2; o = $3 }
  sec = ""
  if (s == "" || s !~ /^\.(text|rodata|data)/) next
  if (o ~ re) {
    t += hex(z)
    if (list && hex(z) > 0) {
      m = o; sub(/^.*\(/, "", m); sub(/\)$/, "", m)
      if (!(m in per)) order[++nm] = m
      per[m] += hex(z)
    }
  }
}
function hex(h,   v, i, c) {
  v = 0; h = tolower(substr(h, 3))
  for (i = 1; i <= length(h); i++) { c = index("0123456789abcdef", substr(h, i, 1)) - 1; v = v * 16 + c }
  return v
}
END {
  if (list) { for (i = 1; i <= nm; i++) print order[i], per[order[i]] }
  else print t + 0
}
