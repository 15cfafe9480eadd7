/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tools/baselines/pgopt.h - PatrolGRAPH*'s off-line phase: transition probabilities
 * p_ij on a grid graph whose stationary visit distribution is as uniform as
 * the graph allows (Cannata & Sgorbissa 2011, least squares).
 *
 * With lambda* = 1/N uniform, lambda* P = lambda* is linear in P: every
 * column of P must sum to 1 (P doubly stochastic). We minimise
 *     f(P) = sum_j (sum_i p_ij - 1)^2
 * over row-stochastic P supported on the grid's edges with p_ij >= floor
 * (floor > 0 keeps the chain irreducible; without it a degree-1 cell would
 * trap its neighbour), by projected gradient descent with Nesterov momentum
 * (each row projected onto {p >= floor, sum = 1}). f = 0 exactly when the
 * graph admits a doubly stochastic P with that floor.
 *
 * Host tool code: uses double and malloc.
 */
#ifndef VIGIL_TOOLS_PGOPT_H
#define VIGIL_TOOLS_PGOPT_H

#include <stddef.h>
#include <stdint.h>

struct pgopt_report {
    double ls_rms;      /* sqrt(f / N): RMS of column sums minus 1 */
    double stat_maxdev; /* max_i |N pi_i - 1| of the stationary distribution */
    double stat_l2;     /* ||pi - 1/N||_2 * sqrt(N) */
    int iters;
};

/* Is the grid one PatrolGRAPH* (and a grid search) can run on? Needs at
 * least two free cells and every free cell 4-connected to every other one:
 * an all-blocked map has no vertex, a single free cell (a 1 x 1 map) no edge,
 * and a cell outside the start's component can never be visited. Returns 0,
 * or -1 with "what is wrong" in msg (NUL-terminated, truncated to cap), e.g.
 * "free cells are not connected: 2 components; cell (3,0) cannot be
 * reached from cell (0,0)". */
int pgopt_check(uint16_t w, uint16_t h, const uint8_t *blocked, char *msg, size_t cap);

/* Optimise p for a w x h grid (blocked[y*w+x] != 0 = blocked) and write it
 * in the firmware's form: p[4c + k] (dir k = N, E, S, W) in units of
 * 1/32768, 0 on closed directions, each free cell summing to exactly 32768.
 * Returns 0, or -1 (no memory, or a grid pgopt_check refuses). rep may be
 * NULL. */
int pgopt_solve(uint16_t w, uint16_t h, const uint8_t *blocked, double floor_p,
                int max_iters, uint16_t *p, struct pgopt_report *rep);

/* Stationary-distribution deviation of a fixed-point table (for reporting
 * uniform p or a loaded table). */
void pgopt_evaluate(uint16_t w, uint16_t h, const uint8_t *blocked,
                    const uint16_t *p, struct pgopt_report *rep);

#endif
