/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * firmware/grid_int.h - private to the grid module (grid.c: state, the
 * paper's choosers, the frontier chooser, Algorithm 1; grid_search.c: BFS
 * and the step helpers every chooser shares; grid_part.c: the partition
 * chooser; grid_wire.c: fusion and payloads). Not installed.
 */
#ifndef VIGIL_GRID_INT_H
#define VIGIL_GRID_INT_H

#include <stdbool.h>
#include <stdint.h>

#include "vigil/grid.h"

#define DIST_UNSEEN 0xFFFFu
#define DIST_BLOCKED 0xFFFEu
#define DIR_NONE 255u

static inline uint16_t rd16(const uint8_t *b) { return (uint16_t)(b[0] | (b[1] << 8)); }
static inline uint32_t rd32(const uint8_t *b)
{
    return (uint32_t)b[0] | ((uint32_t)b[1] << 8) | ((uint32_t)b[2] << 16) |
           ((uint32_t)b[3] << 24);
}
static inline void wr16(uint8_t *b, uint16_t v)
{
    b[0] = (uint8_t)(v & 0xFFu);
    b[1] = (uint8_t)(v >> 8);
}
static inline void wr32(uint8_t *b, uint32_t v)
{
    for (int i = 0; i < 4; i++) {
        b[i] = (uint8_t)((v >> (8 * i)) & 0xFFu);
    }
}

static inline bool blocked_bit(const struct vigil_grid *g, uint16_t c)
{
    return (g->blocked[c >> 3] & (1u << (c & 7u))) != 0u;
}

/* Neighbour of c towards dir inside a w x h grid, ignoring blocked cells. */
static inline uint16_t step_in(uint16_t w, uint16_t h, uint16_t c, int dir)
{
    uint16_t x = (uint16_t)(c % w), y = (uint16_t)(c / w);
    switch (dir) {
    case VIGIL_GRID_N: return y > 0u ? (uint16_t)(c - w) : VIGIL_GRID_NONE;
    case VIGIL_GRID_E: return x + 1u < w ? (uint16_t)(c + 1u) : VIGIL_GRID_NONE;
    case VIGIL_GRID_S: return y + 1u < h ? (uint16_t)(c + w) : VIGIL_GRID_NONE;
    case VIGIL_GRID_W: return x > 0u ? (uint16_t)(c - 1u) : VIGIL_GRID_NONE;
    default: return VIGIL_GRID_NONE;
    }
}

/* The four grid neighbours of c in N, E, S, W order (VIGIL_GRID_NONE off
 * the grid), blocked or not, with one division: the BFS inner loop. */
static inline void gi_around(uint16_t w, uint16_t ncells, uint16_t c, uint16_t n[4])
{
    uint16_t x = (uint16_t)(c % w);
    n[0] = c >= w ? (uint16_t)(c - w) : VIGIL_GRID_NONE;
    n[1] = x + 1u < w ? (uint16_t)(c + 1u) : VIGIL_GRID_NONE;
    n[2] = (uint32_t)c + w < ncells ? (uint16_t)(c + w) : VIGIL_GRID_NONE;
    n[3] = x > 0u ? (uint16_t)(c - 1u) : VIGIL_GRID_NONE;
}

/* vigil_grid_neighbor() and vigil_grid_is_free() for the module's files. */
static inline uint16_t gi_nb(const struct vigil_grid *g, uint16_t cell, int dir)
{
    if (cell >= g->ncells || blocked_bit(g, cell)) {
        return VIGIL_GRID_NONE;
    }
    uint16_t n = step_in(g->w, g->h, cell, dir);
    if (n == VIGIL_GRID_NONE || blocked_bit(g, n)) {
        return VIGIL_GRID_NONE;
    }
    return n;
}

static inline bool gi_free(const struct vigil_grid *g, uint16_t cell)
{
    return cell < g->ncells && !blocked_bit(g, cell);
}

/* Extra counters per cell carried by alg: LRTA* u*, EC sw (1), PG* k (4). */
static inline int naux(uint8_t alg)
{
    if (alg == VIGIL_GRID_PG) {
        return 4;
    }
    return (alg == VIGIL_GRID_LRTA || alg == VIGIL_GRID_EC) ? 1 : 0;
}

/* The per-cell words of the two layouts (grid.h): the distance from the
 * start, and extra counter k. The compact layout holds LRTA*'s u* only
 * (in the word the other choosers use for the distance). */
#if VIGIL_GRID_COMPACT
static inline uint16_t gi_hd(const struct vigil_grid *g, uint16_t c) { return g->aux[c]; }
static inline uint16_t gi_x(const struct vigil_grid *g, uint16_t c, int k)
{
    return k == 0 ? g->aux[c] : 0u;
}
static inline void gi_setx(struct vigil_grid *g, uint16_t c, int k, uint16_t v)
{
    (void)k;
    g->aux[c] = v;
}
#else
static inline uint16_t gi_hd(const struct vigil_grid *g, uint16_t c) { return g->hd[c]; }
static inline uint16_t gi_x(const struct vigil_grid *g, uint16_t c, int k)
{
    return g->x[c][k];
}
static inline void gi_setx(struct vigil_grid *g, uint16_t c, int k, uint16_t v)
{
    g->x[c][k] = v;
}
#endif

/* BFS layers in the workspace: ws_unseen (not reached, not blocked),
 * ws_set (reached at layer d), ws_block (blocked: never entered), ws_at
 * (n, a neighbour of a cell of layer d + 1, lies at layer d). Compact:
 * the layer modulo 3, which tells a neighbour's three possible layers
 * apart; blocked cells read as layer 0 and are never asked about (callers
 * test neighbours with gi_nb). */
#if VIGIL_GRID_COMPACT
static inline unsigned ws_lay(const struct vigil_grid_ws *ws, uint16_t c)
{
    return ((unsigned)ws->lay[c >> 2] >> (2u * (c & 3u))) & 3u;
}
static inline bool ws_unseen(const struct vigil_grid_ws *ws, uint16_t c)
{
    return ws_lay(ws, c) == 3u;
}
static inline void ws_set(struct vigil_grid_ws *ws, uint16_t c, uint16_t d)
{
    unsigned s = 2u * (c & 3u);
    ws->lay[c >> 2] = (uint8_t)((ws->lay[c >> 2] & ~(3u << s)) | ((d % 3u) << s));
}
static inline bool ws_at(const struct vigil_grid_ws *ws, uint16_t c, uint16_t d)
{
    return ws_lay(ws, c) == d % 3u;
}
static inline void ws_block(struct vigil_grid_ws *ws, uint16_t c) { ws_set(ws, c, 0u); }
#else
static inline void ws_block(struct vigil_grid_ws *ws, uint16_t c) { ws->dist[c] = DIST_BLOCKED; }
static inline bool ws_unseen(const struct vigil_grid_ws *ws, uint16_t c)
{
    return ws->dist[c] == DIST_UNSEEN;
}
static inline void ws_set(struct vigil_grid_ws *ws, uint16_t c, uint16_t d) { ws->dist[c] = d; }
static inline bool ws_at(const struct vigil_grid_ws *ws, uint16_t c, uint16_t d)
{
    return ws->dist[c] == d;
}
#endif

/* Raise u(c) to at least v (saturating at VIGIL_GRID_U_MAX), keeping
 * nunder right. Returns 1 if raised. */
static inline int raise_u(struct vigil_grid *g, uint16_t c, uint16_t v)
{
#if VIGIL_GRID_COMPACT
    if (v > VIGIL_GRID_U_MAX) {
        v = VIGIL_GRID_U_MAX;
    }
#endif
    if (v <= g->u[c]) {
        return 0;
    }
    if (g->u[c] < g->d && v >= g->d) {
        g->nunder--;
    }
#if VIGIL_GRID_COMPACT
    g->u[c] = (uint8_t)v;
#else
    g->u[c] = v;
#endif
    return 1;
}

static inline int raise_x(struct vigil_grid *g, uint16_t c, int k, uint16_t v)
{
    if (v <= gi_x(g, c, k)) {
        return 0;
    }
    gi_setx(g, c, k, v);
    return 1;
}

static inline uint16_t sat_inc(uint16_t v) { return v == 0xFFFFu ? v : (uint16_t)(v + 1u); }

/* ---- grid_search.c ---- */

/* Breadth-first search over the workspace layers, which the caller
 * pre-marks (vigil_gi_mark). Stops when `stop` is popped; returns the
 * number of cells reached, queued in BFS order in ws->queue. *lev: the
 * layer of `stop` (DIST_UNSEEN if not reached); with stop =
 * VIGIL_GRID_NONE, the last layer. */
uint16_t vigil_gi_bfs(uint16_t w, uint16_t ncells, struct vigil_grid_ws *ws,
                      uint16_t src, uint16_t stop, uint16_t *lev);
void vigil_gi_mark(const struct vigil_grid *g, struct vigil_grid_ws *ws);
int vigil_gi_oneof(struct vigil_grid *g, unsigned mask);
unsigned vigil_gi_open_mask(const struct vigil_grid *g, uint16_t c);
unsigned vigil_gi_argmin(unsigned open, const uint64_t key[4]);
bool vigil_gi_peer_active(const struct vigil_grid *g, int j);
bool vigil_gi_claimed(const struct vigil_grid *g, uint16_t c, bool below_id);
uint16_t vigil_gi_manhattan(const struct vigil_grid *g, uint16_t a, uint16_t b);
unsigned vigil_gi_under(const struct vigil_grid *g, uint16_t c);
int vigil_gi_downhill(const struct vigil_grid *g, const struct vigil_grid_ws *ws, uint16_t from,
                      uint16_t dfrom);
int vigil_gi_first_step(const struct vigil_grid *g, const struct vigil_grid_ws *ws, uint16_t t);
int vigil_gi_step_towards(const struct vigil_grid *g, struct vigil_grid_ws *ws, uint16_t t);

/* ---- grid_part.c ---- */

/* The partition chooser's direction from the current cell (open: the open
 * directions, nonzero), or -1. */
int vigil_gi_choose_part(struct vigil_grid *g, struct vigil_grid_ws *ws, unsigned open);

#endif
