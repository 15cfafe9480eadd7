/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tools/bench/limits_probe.c - which grid limits a build really has. Prints the
 * limits this file was compiled with, then asks the linked library to set up
 * the largest grid those limits allow: a library compiled with other limits
 * (stale objects) refuses it or disagrees on the distance across it.
 * tools/scripts/check-rebuild.sh builds it twice with different limits.
 *
 * Usage: limits_probe     prints one line, exits 0 if header and library agree
 */
#include <stdio.h>
#include <stdlib.h>

#include "vigil/err.h"
#include "vigil/grid.h"

int main(void)
{
    struct vigil_grid *g = calloc(1, sizeof *g);
    struct vigil_grid_ws *ws = calloc(1, sizeof *ws);
    if (g == NULL || ws == NULL) {
        fprintf(stderr, "limits_probe: out of memory\n");
        return 2;
    }
    uint16_t w = VIGIL_GRID_MAX_W, h = VIGIL_GRID_MAX_H;
    struct vigil_grid_config cfg = {w, h, NULL, 0, 1, VIGIL_GRID_FRONTIER, 0, 1, NULL};
    int rc = vigil_grid_init(g, &cfg, ws);
    int far = (int)(w * h - 1u), dist = rc == 0 ? vigil_grid_distance(g, ws, 0, (uint16_t)far) : rc;
    int ok = rc == 0 && dist == (int)(w + h - 2u);
    printf("limits_probe: header grid %ux%u (%zu B state); library init %s, distance across %d"
           " (expected %u): %s\n",
           w, h, sizeof *g, rc == 0 ? "ok" : vigil_strerror(rc), dist, w + h - 2u,
           ok ? "agree" : "DISAGREE (objects built with other limits)");
    free(g);
    free(ws);
    return ok ? 0 : 1;
}
