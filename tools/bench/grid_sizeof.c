/* SPDX-License-Identifier: BSD-3-Clause */
/* tools/bench/grid_sizeof.c - RAM of the grid state for the limits it is compiled
 * with (make grid-sizeof builds it at 32x32 and 16x16). */
#include <stdio.h>

#include "vigil/grid.h"

int main(void)
{
    printf("grid %2dx%-2d uavs %2d: struct vigil_grid %6zu B, struct vigil_grid_ws %6zu B\n",
           VIGIL_GRID_MAX_W, VIGIL_GRID_MAX_H, VIGIL_GRID_MAX_UAVS, sizeof(struct vigil_grid),
           sizeof(struct vigil_grid_ws));
    return 0;
}
