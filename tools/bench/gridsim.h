/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tools/bench/gridsim.h - in-process team simulation of the grid module (host):
 * M UAVs, each with its own struct vigil_grid copy, moving one edge per
 * tick in a fixed order (UAV 0 first). After each decision the UAV's INTENT
 * payload reaches every teammate within rcomm cells (Euclidean distance
 * between cell centres) before the next UAV decides; with chunks set, each
 * UAV also sends one GRID chunk (round-robin) per tick to those in range.
 * Unlimited range gives the paper's shared memory exactly. Deliveries in
 * range may then be lost (Bernoulli or Gilbert-Elliott, seeded from the
 * run's seed).
 */
#ifndef VIGIL_TOOLS_GRIDSIM_H
#define VIGIL_TOOLS_GRIDSIM_H

#include <stdint.h>

#define GRIDSIM_MAX_UAVS 16

struct gridsim_cfg {
    uint16_t w, h;
    const uint8_t *blocked;
    uint16_t start;
    int m;              /* UAVs, 1..GRIDSIM_MAX_UAVS */
    uint16_t d;
    int alg;            /* enum vigil_grid_alg */
    uint64_t seed;
    const uint16_t *p;  /* PatrolGRAPH* table or NULL */
    double rcomm;       /* cells; <= 0 means unlimited */
    int chunks;         /* 1 = GRID chunk sync every tick */
    long max_ticks;     /* 0 = automatic */
    /* loss of each delivery (after the range test): 0 none; 1 Bernoulli,
     * lost with probability loss_p; 2 Gilbert-Elliott, a two-state chain
     * per directed link stepped at each of its frames: good -> bad with
     * ge_gb, bad -> good with ge_bg, lost with ge_lg in good, ge_lb in bad */
    int loss;
    double loss_p, ge_gb, ge_bg, ge_lg, ge_lb;
};

struct gridsim_result {
    long l[GRIDSIM_MAX_UAVS];    /* search moves per UAV */
    long home[GRIDSIM_MAX_UAVS]; /* moves of the trip home */
    long max_l, sum_l;
    double sigma;                /* population std of l_i */
    long cover_tick;             /* first tick every cell truly had D visits */
    long end_tick;               /* last UAV home */
    int completed;               /* all UAVs home and coverage truly complete */
    long decisions;              /* moves decided (search and home) */
    long frames, bytes;          /* sent by all UAVs: INTENTs and GRID chunks, bytes
                                    with the keyless envelope (14 bytes a frame) */
};

/* Run one simulation; returns 0 or a negative error (bad config). */
int gridsim_run(const struct gridsim_cfg *cfg, struct gridsim_result *res);

#endif
