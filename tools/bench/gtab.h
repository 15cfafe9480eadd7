/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tools/bench/gtab.h - one row of the grid cover-time table (make
 * grid-table, docs/grid-benchmark.md): a Moving AI map, M UAVs on distinct
 * start cells drawn from a seed, D visits per cell, one chooser, shared
 * memory (every INTENT reaches every teammate before the next decision).
 * Host tool code: libc, malloc.
 */
#ifndef VIGIL_TOOLS_GTAB_H
#define VIGIL_TOOLS_GTAB_H

#include <stdint.h>

#define GTAB_MAX_UAVS 16

struct gtab_map {
    char name[64];
    uint16_t w, h;
    int nfree;
    uint8_t *blocked;  /* w*h bytes, 1 = blocked */
    uint16_t *free;    /* the nfree free cells in row-major order */
    uint16_t *p;       /* PatrolGRAPH* table (4*w*h) once computed, or NULL */
};

struct gtab_result {
    uint16_t start[GTAB_MAX_UAVS];
    long max_l, sum_l;  /* search moves (trip home excluded) */
    long lb;            /* lower bound for these starts (gtab_lb) */
    long frames;        /* INTENT payloads broadcast */
    long decisions;     /* vigil_grid_next calls that ran the chooser */
    long ticks;
    int covered;        /* 1: every free cell truly had D visits */
};

/* Chooser name (NC, LRTA, EC, PG, RW, FRONT; ALG<k> for an index the
 * table does not name) and the index of a name (case-insensitive, a
 * trailing '*' or a number accepted), -1 if none. */
const char *gtab_alg_name(int alg);
int gtab_alg_index(const char *name);

/* Parse a map text; 0, or -1 with the reason in why. Fills m (allocates). */
int gtab_map_parse(struct gtab_map *m, const char *name, const char *text, long len,
                   char *why, int whycap);
void gtab_map_free(struct gtab_map *m);

/* PatrolGRAPH*'s p table for m as bench-grid computes it (pgopt, floor
 * 0.02, 20000 iterations), once; 0 or -1 (no memory). */
int gtab_map_pg(struct gtab_map *m);

/* The first m start cells for a seed: a Fisher-Yates shuffle of the free
 * cells in row-major order driven by SplitMix64(seed), so the starts of M
 * UAVs are the first M of one sequence per (map, seed). */
void gtab_starts(const struct gtab_map *m, uint64_t seed, int nuav, uint16_t *start);

/* Lower bound on max l_i with the UAVs on the given starts (any of them
 * may coincide): with S the distinct start cells, F free cells and N_r the
 * free cells at BFS distance >= r from the nearest start,
 *   LB = max(ceil((F D - S) / M), max_{r >= 1, N_r > 0} r - 1 + ceil(D N_r / M)).
 * With every UAV on one cell it is bench-grid's bound. */
long gtab_lb(const struct gtab_map *m, const uint16_t *start, int nuav, int d);

/* Run one row; 0, or a negative code (vigil_err of init/next, -100 no
 * memory, -101 a teammate refused a payload). */
int gtab_run(const struct gtab_map *m, int nuav, int d, int alg, uint64_t seed,
             struct gtab_result *r);

#endif
