/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tools/bench/grid_check.c - verify that every layout of tools/bench/grid_layouts.c has
 * its M0-M3 property and that <dir>/<name>.map holds the same text.
 *     grid_check [dir]          check (exit 1 on any mismatch)
 *     grid_check -w dir         (re)write the .map files
 */
#include <stdio.h>
#include <string.h>

#include "grid_layouts.h"
#include "mapload.h"
#include "vigil/config.h"

int main(int argc, char **argv)
{
    int write = argc > 2 && strcmp(argv[1], "-w") == 0;
    const char *dir = argc > 1 ? argv[argc - 1] : NULL;
    int bad = 0;
    for (int i = 0; i < grid_layout_count; i++) {
        const struct grid_layout *l = &grid_layouts[i];
        static uint8_t blocked[VIGIL_GRID_MAX_CELLS];
        uint16_t w, h;
        char msg[160];
        if (mapload_parse(l->text, strlen(l->text), VIGIL_GRID_MAX_W, VIGIL_GRID_MAX_H, &w, &h,
                          blocked, msg, sizeof msg) != 0) {
            printf("%-8s parse error: %s\n", l->name, msg);
            bad = 1;
            continue;
        }
        struct grid_props p;
        grid_props_compute(w, h, blocked, &p);
        int t = grid_props_type(&p);
        printf("%-8s %ux%u free %3d blocked %2d components %d local cuts %2d min degree %d"
               " -> M%d (%s)\n",
               l->name, w, h, p.free_cells, p.blocked_cells, p.components, p.local_cuts,
               p.min_degree, t, t == l->type ? "ok" : "WRONG");
        bad |= t != l->type;
        if (dir != NULL) {
            char path[512];
            snprintf(path, sizeof path, "%s/%s.map", dir, l->name);
            if (write) {
                FILE *f = fopen(path, "wb");
                /* a failed write may only show at the close (disk full) */
                int wrote = f != NULL && fputs(l->text, f) >= 0;
                if (f != NULL && fclose(f) != 0) {
                    wrote = 0;
                }
                if (!wrote) {
                    printf("%-8s cannot write %s\n", l->name, path);
                    bad = 1;
                }
            } else {
                static char text[1 << 16];
                FILE *f = fopen(path, "rb");
                size_t n = f ? fread(text, 1, sizeof text - 1, f) : 0;
                if (f) {
                    fclose(f);
                }
                text[n] = '\0';
                if (strcmp(text, l->text) != 0) {
                    printf("%-8s %s differs from the embedded layout\n", l->name, path);
                    bad = 1;
                }
            }
        }
    }
    printf("grid layouts: %s\n", bad ? "FAILED" : "all properties hold");
    return bad;
}
