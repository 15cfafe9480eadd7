# SPDX-License-Identifier: BSD-3-Clause
# Worst-case stack depth of the core from gcc's -fcallgraph-info=su files:
#   awk -f tools/scripts/stack-depth.awk build/arm/core/*.ci
# For every function, its own frame plus the deepest chain of callees
# (library functions count 0: their frames are the toolchain's). Prints the
# deepest entry points with their chains; fails on recursion (a cycle in
# the call graph) or an indirect call the graph cannot follow.
# -v entry=NAME: that function only (an image's reset handler, say).
function field(s, key,   i, rest) {
    i = index(s, key ": \"")
    if (i == 0) return ""
    rest = substr(s, i + length(key) + 3)
    return substr(rest, 1, index(rest, "\"") - 1)
}
function short(t,   k) { k = split(t, parts, ":"); return parts[k] }
function depth(f,   i, d, best) {
    if (f in memo) return memo[f]
    if (f in onstack) { cycle = cycle " " short(f); return 0 }
    onstack[f] = 1
    best = 0; next_of[f] = ""
    for (i = 1; i <= nout[f]; i++) {
        d = depth(out[f, i])
        if (d > best) { best = d; next_of[f] = out[f, i] }
    }
    delete onstack[f]
    memo[f] = bytes[f] + best
    return memo[f]
}
/^node:/ {
    t = field($0, "title"); l = field($0, "label")
    seen[t] = 1
    if (!(t in bytes)) bytes[t] = 0   # a declaration elsewhere must not erase a frame
    if (match(l, /\\n[0-9]+ bytes/)) {
        bytes[t] = substr(l, RSTART + 2, RLENGTH - 8) + 0
        if (l ~ /dynamic/ && l !~ /bounded/) dynamic = dynamic " " short(t)
    }
}
/^edge:/ {
    s = field($0, "sourcename"); d = field($0, "targetname")
    if (d == "__indirect_call") indirect = indirect " " short(s)
    out[s, ++nout[s]] = d
}
END {
    for (f in seen) if (f !~ /:/ && (entry != "" ? f == entry : f ~ /^vigil_/)) { depth(f); pub[++np] = f }
    # sort entry points by depth, deepest first
    for (i = 1; i <= np; i++) for (j = i + 1; j <= np; j++)
        if (memo[pub[j]] > memo[pub[i]]) { t = pub[i]; pub[i] = pub[j]; pub[j] = t }
    for (i = 1; i <= np && i <= 8; i++) {
        c = short(pub[i]); f = next_of[pub[i]]
        while (f != "") { c = c " > " short(f); f = next_of[f] }
        printf "  %6d  %s\n", memo[pub[i]], c
    }
    bad = 0
    if (cycle != "") { print "  FAIL: recursion through" cycle; bad = 1 }
    if (indirect != "") { print "  FAIL: indirect calls in" indirect; bad = 1 }
    if (dynamic != "") { print "  FAIL: unbounded (dynamic) frames in" dynamic; bad = 1 }
    exit bad
}
