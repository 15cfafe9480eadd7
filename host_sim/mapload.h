/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/mapload.h - Moving AI grid map (.map) parser for host tools and
 * tests. libc only, parses from a memory buffer (so its tests also run on
 * the target), never allocates.
 *
 * Format (Sturtevant 2012): "type octile", "height H", "width W", "map",
 * then H rows of W characters. Passable: '.', 'G', 'S'. Blocked: '@', 'O',
 * 'T', 'W'. Row 0 is the top row; cell index y * W + x. Line endings "\n"
 * or "\r\n"; a missing newline after the last row is accepted.
 */
#ifndef VIGIL_TOOLS_MAPLOAD_H
#define VIGIL_TOOLS_MAPLOAD_H

#include <stddef.h>
#include <stdint.h>

/* Parse len bytes of buf. On success fills *w, *h and blocked[y*w + x]
 * (1 = blocked, 0 = free; blocked must hold max_w * max_h bytes) and
 * returns 0. On failure returns a negative vigil_err (VIGIL_ERR_RANGE for a
 * malformed map, VIGIL_ERR_LIMIT for a map larger than max_w x max_h),
 * writes "line L, column C: what" into msg (NUL-terminated, truncated to
 * msgcap) and leaves *w, *h and blocked untouched. */
int mapload_parse(const char *buf, size_t len, uint16_t max_w, uint16_t max_h,
                  uint16_t *w, uint16_t *h, uint8_t *blocked, char *msg,
                  size_t msgcap);

#endif
