/* SPDX-License-Identifier: BSD-3-Clause */
/* Breadth-first search and the step helpers the grid choosers share
 * (grid_int.h). */
#include "grid_int.h"

#include <string.h>

uint16_t vigil_gi_bfs(uint16_t w, uint16_t ncells, struct vigil_grid_ws *ws,
                      uint16_t src, uint16_t stop, uint16_t *lev)
{
    uint16_t head = 0u, tail = 0u, level = 0u;
#if VIGIL_GRID_COMPACT
    /* FIFO order keeps each layer contiguous in the queue, ending before
     * queue[end], so the layer of a popped cell is counted, not stored */
    uint16_t end = 1u;
#endif
    ws_set(ws, src, 0u);
    ws->queue[tail++] = src;
    while (head < tail && head < ncells) {
#if VIGIL_GRID_COMPACT
        if (head == end) {
            level++;
            end = tail;
        }
        uint16_t c = ws->queue[head++];
#else
        uint16_t c = ws->queue[head++];
        level = ws->dist[c];
#endif
        if (c == stop) {
            *lev = level;
            return tail;
        }
        uint16_t nb[4];
        gi_around(w, ncells, c, nb);
        for (int k = 0; k < 4; k++) {
            uint16_t n = nb[k];
            if (n != VIGIL_GRID_NONE && ws_unseen(ws, n) && tail < ncells) {
                ws_set(ws, n, (uint16_t)(level + 1u));
                ws->queue[tail++] = n;
            }
        }
    }
    *lev = stop == VIGIL_GRID_NONE ? level : DIST_UNSEEN;
    return tail;
}

/* Every cell not reached, then the blocked ones marked reached (so no
 * search enters them), a byte of the bit set at a time: free bytes cost
 * one test. */
void vigil_gi_mark(const struct vigil_grid *g, struct vigil_grid_ws *ws)
{
#if VIGIL_GRID_COMPACT
    memset(ws->lay, 0xFF, (g->ncells + 3u) / 4u);
#else
    memset(ws->dist, 0xFF, sizeof(ws->dist[0]) * g->ncells);
#endif
    uint16_t nbytes = (uint16_t)((g->ncells + 7u) / 8u);
    for (uint16_t i = 0u; i < nbytes; i++) {
        uint8_t b = g->blocked[i];
        for (uint16_t k = 0u; b != 0u && k < 8u; k++, b = (uint8_t)(b >> 1)) {
            uint16_t c = (uint16_t)(8u * i + k);
            if ((b & 1u) != 0u && c < g->ncells) {
                ws_block(ws, c);
            }
        }
    }
}

/* Uniform choice among the set bits of mask (nonzero). */
int vigil_gi_oneof(struct vigil_grid *g, unsigned mask)
{
    unsigned n = 0u;
    for (int k = 0; k < 4; k++) {
        n += (mask >> k) & 1u;
    }
    uint32_t pick = vigil_rng_below(&g->rng, n);
    for (int k = 0; k < 4; k++) {
        if ((mask >> k) & 1u) {
            if (pick == 0u) {
                return k;
            }
            pick--;
        }
    }
    return -1;
}

unsigned vigil_gi_open_mask(const struct vigil_grid *g, uint16_t c)
{
    unsigned m = 0u;
    for (int k = 0; k < 4; k++) {
        if (gi_nb(g, c, k) != VIGIL_GRID_NONE) {
            m |= 1u << k;
        }
    }
    return m;
}

/* Directions minimising key[k] among the open ones. */
unsigned vigil_gi_argmin(unsigned open, const uint64_t key[4])
{
    uint64_t best = UINT64_MAX;
    unsigned m = 0u;
    for (int k = 0; k < 4; k++) {
        if (((open >> k) & 1u) == 0u) {
            continue;
        }
        if (key[k] < best) {
            best = key[k];
            m = 1u << k;
        } else if (key[k] == best) {
            m |= 1u << k;
        }
    }
    return m;
}

bool vigil_gi_peer_active(const struct vigil_grid *g, int j)
{
    return j != (int)g->id && g->peer_step[j] != 0u &&
           g->peer_phase[j] == VIGIL_GRID_SEARCH;
}

/* Claimed by a searching teammate (below_id: only by those with lower id). */
bool vigil_gi_claimed(const struct vigil_grid *g, uint16_t c, bool below_id)
{
    for (int j = 0; j < VIGIL_GRID_MAX_UAVS; j++) {
        if (vigil_gi_peer_active(g, j) && g->peer_target[j] == c &&
            (!below_id || j < (int)g->id)) {
            return true;
        }
    }
    return false;
}

uint16_t vigil_gi_manhattan(const struct vigil_grid *g, uint16_t a, uint16_t b)
{
    int ax = a % g->w, ay = a / g->w, bx = b % g->w, by = b / g->w;
    int dx = ax > bx ? ax - bx : bx - ax;
    int dy = ay > by ? ay - by : by - ay;
    return (uint16_t)(dx + dy);
}

unsigned vigil_gi_under(const struct vigil_grid *g, uint16_t c)
{
    unsigned n = 0u;
    for (int k = 0; k < 4; k++) {
        uint16_t m = gi_nb(g, c, k);
        if (m != VIGIL_GRID_NONE && g->u[m] < g->d) {
            n++;
        }
    }
    return n;
}

/* Direction from `from` (at layer dfrom) to the neighbour one BFS layer
 * closer to the BFS source (first in N, E, S, W order), or -1. */
int vigil_gi_downhill(const struct vigil_grid *g, const struct vigil_grid_ws *ws,
                      uint16_t from, uint16_t dfrom)
{
    if (dfrom == 0u || dfrom >= DIST_BLOCKED) {
        return -1;
    }
    for (int k = 0; k < 4; k++) {
        uint16_t n = gi_nb(g, from, k);
        if (n != VIGIL_GRID_NONE && ws_at(ws, n, (uint16_t)(dfrom - 1u))) {
            return k;
        }
    }
    return -1;
}

#if !VIGIL_GRID_COMPACT
/* Direction of the first step from the current cell towards t along the BFS
 * layers in ws (a BFS from the current cell). */
int vigil_gi_first_step(const struct vigil_grid *g, const struct vigil_grid_ws *ws,
                      uint16_t t)
{
    uint16_t c = t;
    for (uint16_t guard = 0u; guard < g->ncells && ws->dist[c] > 1u; guard++) {
        int k = vigil_gi_downhill(g, ws, c, ws->dist[c]);
        if (k < 0) {
            return -1;
        }
        c = gi_nb(g, c, k);
    }
    for (int k = 0; k < 4; k++) {
        if (gi_nb(g, g->cur, k) == c) {
            return k;
        }
    }
    return -1;
}
#endif

/* Direction of a shortest-path step from the current cell towards t. */
int vigil_gi_step_towards(const struct vigil_grid *g, struct vigil_grid_ws *ws,
                        uint16_t t)
{
    uint16_t lev;
    vigil_gi_mark(g, ws);
    (void)vigil_gi_bfs(g->w, g->ncells, ws, t, g->cur, &lev);
    return vigil_gi_downhill(g, ws, g->cur, lev);
}
