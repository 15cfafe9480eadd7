/* SPDX-License-Identifier: BSD-3-Clause */
/* Grid layouts M0-M3 and their property checker; see grid_layouts.h. */
#include "grid_layouts.h"

#include <string.h>

#define HDR(h, w) "type octile\nheight " #h "\nwidth " #w "\nmap\n"

const struct grid_layout grid_layouts[] = {
    {"m0-4-4", 0, HDR(4, 4) "....\n....\n....\n....\n"},
    {"m1-4-4", 1, HDR(4, 4) "@...\n....\n....\n...@\n"},
    {"m0-6-6", 0, HDR(6, 6) "......\n......\n......\n......\n......\n......\n"},
    {"m1-6-6", 1, HDR(6, 6) "......\n......\n..@@..\n..@@..\n......\n......\n"},
    {"m2-6-6", 2, HDR(6, 6) "......\n.@..@.\n......\n......\n.@..@.\n......\n"},
    {"m3-6-6", 3, HDR(6, 6) "......\n.@..@.\n......\n......\n.@..@.\n@.....\n"},
    {"m1-8-8", 1, HDR(8, 8) "........\n........\n........\n...@@...\n"
                            "...@@...\n........\n........\n........\n"},
};
const int grid_layout_count = (int)(sizeof grid_layouts / sizeof grid_layouts[0]);

const struct grid_layout *grid_layout_find(const char *name)
{
    for (int i = 0; i < grid_layout_count; i++) {
        if (strcmp(grid_layouts[i].name, name) == 0) {
            return &grid_layouts[i];
        }
    }
    return 0;
}

static int is_free(uint16_t w, uint16_t h, const uint8_t *b, int x, int y)
{
    return x >= 0 && y >= 0 && x < w && y < h && b[y * w + x] == 0;
}

/* Is (x, y) a local cut vertex? Works on the 3x3 block in a 9-cell array. */
static int local_cut(uint16_t w, uint16_t h, const uint8_t *b, int x, int y)
{
    int f[9], lab[9], stack[9];
    for (int i = 0; i < 9; i++) {
        f[i] = is_free(w, h, b, x + i % 3 - 1, y + i / 3 - 1);
        lab[i] = 0;
    }
    /* cells 4-connected to the centre inside the block */
    int sp = 0;
    lab[4] = 1;
    stack[sp++] = 4;
    while (sp > 0) {
        int c = stack[--sp];
        int nb[4] = {c - 3, c + 3, c % 3 > 0 ? c - 1 : -1, c % 3 < 2 ? c + 1 : -1};
        for (int k = 0; k < 4; k++) {
            int n = nb[k];
            if (n >= 0 && n < 9 && f[n] && !lab[n]) {
                lab[n] = 1;
                stack[sp++] = n;
            }
        }
    }
    /* pieces of that set without the centre */
    int pieces = 0;
    lab[4] = 0;
    for (int s = 0; s < 9; s++) {
        if (lab[s] != 1) {
            continue;
        }
        pieces++;
        sp = 0;
        lab[s] = 2;
        stack[sp++] = s;
        while (sp > 0) {
            int c = stack[--sp];
            int nb[4] = {c - 3, c + 3, c % 3 > 0 ? c - 1 : -1, c % 3 < 2 ? c + 1 : -1};
            for (int k = 0; k < 4; k++) {
                int n = nb[k];
                if (n >= 0 && n < 9 && lab[n] == 1) {
                    lab[n] = 2;
                    stack[sp++] = n;
                }
            }
        }
    }
    return pieces > 1;
}

void grid_props_compute(uint16_t w, uint16_t h, const uint8_t *b, struct grid_props *p)
{
    memset(p, 0, sizeof *p);
    p->min_degree = 5;
    int first = -1;
    for (int y = 0; y < h; y++) {
        for (int x = 0; x < w; x++) {
            if (!is_free(w, h, b, x, y)) {
                p->blocked_cells++;
                continue;
            }
            if (first < 0) {
                first = y * w + x;
            }
            p->free_cells++;
            int deg = is_free(w, h, b, x, y - 1) + is_free(w, h, b, x + 1, y) +
                      is_free(w, h, b, x, y + 1) + is_free(w, h, b, x - 1, y);
            if (deg < p->min_degree) {
                p->min_degree = deg;
            }
            p->local_cuts += local_cut(w, h, b, x, y);
        }
    }
    if (p->free_cells == 0) {
        p->min_degree = 0;
        return;
    }
    /* components: repeated flood fills with an explicit stack over labels */
    static const int dx[4] = {0, 1, 0, -1}, dy[4] = {-1, 0, 1, 0};
    enum { MAXC = 256 * 256 };
    static uint16_t stack[MAXC];
    static uint8_t seen[MAXC];
    if ((long)w * h > MAXC) {
        p->components = -1;
        return;
    }
    memset(seen, 0, (size_t)w * h);
    for (int s = 0; s < w * h; s++) {
        if (b[s] != 0 || seen[s]) {
            continue;
        }
        p->components++;
        int sp = 0;
        seen[s] = 1;
        stack[sp++] = (uint16_t)s;
        while (sp > 0) {
            int c = stack[--sp];
            for (int k = 0; k < 4; k++) {
                int nx = c % w + dx[k], ny = c / w + dy[k];
                if (is_free(w, h, b, nx, ny) && !seen[ny * w + nx]) {
                    seen[ny * w + nx] = 1;
                    stack[sp++] = (uint16_t)(ny * w + nx);
                }
            }
        }
    }
}

int grid_props_type(const struct grid_props *p)
{
    if (p->free_cells == 0 || p->components != 1 || p->min_degree < 1) {
        return -1;
    }
    if (p->min_degree == 1) {
        return 3;
    }
    if (p->local_cuts > 0) {
        return 2;
    }
    return p->blocked_cells > 0 ? 1 : 0;
}
