/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tools/bench/grid_layouts.h - the grid layouts of the benchmark (Nattero et al.'s M0-M3
 * typology) as Moving AI map text, and a checker of their properties.
 * libc only: the test suite uses it on the target too.
 *
 * Typology (Nattero et al., Set 2): M0 no holes; M1 holes but no local cut
 * vertices; M2 local cut vertices, minimum degree 2; M3 minimum degree 1.
 * A free cell v is a local cut vertex when the free cells of its 3x3 block
 * that are 4-connected to v inside the block fall apart into more than one
 * 4-connected piece (inside the block) once v is removed; cells outside the
 * map count as blocked. The paper's Fig. 1 did not survive extraction, so
 * these layouts are ours, chosen to have exactly the stated property.
 */
#ifndef VIGIL_TOOLS_GRID_LAYOUTS_H
#define VIGIL_TOOLS_GRID_LAYOUTS_H

#include <stdint.h>

struct grid_layout {
    const char *name; /* file stem, e.g. "m1-6-6" */
    int type;         /* 0..3 for M0..M3 */
    const char *text; /* Moving AI .map text */
};

extern const struct grid_layout grid_layouts[];
extern const int grid_layout_count;

/* The layout called name, or NULL. */
const struct grid_layout *grid_layout_find(const char *name);

struct grid_props {
    int free_cells, blocked_cells, components, local_cuts, min_degree;
};

/* Properties of a w x h grid (blocked[y*w+x] != 0 = blocked). */
void grid_props_compute(uint16_t w, uint16_t h, const uint8_t *blocked,
                        struct grid_props *out);

/* Type 0..3 (M0..M3) the properties satisfy, or -1 (disconnected, no free
 * cell, or isolated cells). */
int grid_props_type(const struct grid_props *p);

#endif
