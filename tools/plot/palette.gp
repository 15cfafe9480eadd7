# SPDX-License-Identifier: BSD-3-Clause
# tools/plot/palette.gp - the colours of every figure, loaded by each
# tools/plot/*.gp after nu (the largest UAV id) is set. UAV i is drawn in
# uavc(i) everywhere, and linetype i is that colour, so that 'lc i' and
# 'lc variable' (the id) pick it too: Okabe and Ito's colour-blind safe
# set for up to 8 UAVs (blue, vermillion, bluish green, reddish purple,
# sky blue, orange, yellow, black), more UAVs sampled along viridis (its
# dark end to 90 %, where the yellow still shows on white). The palette of
# maps and counts (set palette) is viridis too; curves that are not a UAV
# use black and greys.
array oi = [0x0072B2, 0xD55E00, 0x009E73, 0xCC79A7, 0x56B4E9, 0xE69F00, 0xF0E442, 0x000000]
# viridis at 0, 1/8, ..., 1
array vr = [0x44, 0x48, 0x3E, 0x31, 0x26, 0x1F, 0x35, 0x6E, 0xFD]
array vg = [0x01, 0x28, 0x4A, 0x68, 0x82, 0x9E, 0xB7, 0xCE, 0xE7]
array vb = [0x54, 0x78, 0x89, 0x8E, 0x8E, 0x89, 0x79, 0x58, 0x25]
nu = exists('nu') ? nu : 1
v_at(i) = (nu > 1 ? (i - 1.0) / (nu - 1) : 0) * 0.9 * 8
v_k(i) = int(v_at(i)) < 8 ? int(v_at(i)) : 7
v_mix(a, b, f) = int(a + (b - a) * f + 0.5)
v_rgb(i, k, f) = v_mix(vr[k + 1], vr[k + 2], f) * 65536 + v_mix(vg[k + 1], vg[k + 2], f) * 256 + v_mix(vb[k + 1], vb[k + 2], f)
uavc(i) = (nu <= 8) ? oi[(int(i) - 1) % 8 + 1] : v_rgb(i, v_k(i), v_at(i) - v_k(i))
do for [i = 1:(nu > 0 ? nu : 1)] {
  set linetype i lc rgb uavc(i) lw 1 dt solid
}
set palette defined (0 '#440154', 1 '#482878', 2 '#3E4A89', 3 '#31688E', 4 '#26828E', \
                     5 '#1F9E89', 6 '#35B779', 7 '#6ECE58', 8 '#FDE725')
c_text = 0x333333
c_event = 0x555555
c_building = 0x8C8C8C
