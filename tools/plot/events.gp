# SPDX-License-Identifier: BSD-3-Clause
# tools/plot/events.gp - the scenario's events on a time axis, the same on
# every figure: a dotted vertical line at each event and its short label
# along it at the top, in grey. Load it after the arrays of
# tools/plot/events.sh (nev, ev_t, ev_s); then 'eval events_on' before a
# plot with time on x and 'eval events_off' after it. Arrows and labels
# 900 + k are theirs.
events_on = "do for [k = 1:nev] { \
  set arrow 900 + k from ev_t[k], graph 0 to ev_t[k], graph 1 nohead dt 3 lw 1 lc rgb c_event front; \
  set label 900 + k ev_s[k] at ev_t[k], graph 0.98 right rotate by 90 offset -0.5, 0 font ',6' tc rgb c_event front }"
events_off = "do for [k = 1:nev] { unset arrow 900 + k; unset label 900 + k }"
