/* SPDX-License-Identifier: BSD-3-Clause */
/* The partition chooser (VIGIL_GRID_PART): each UAV claims the
 * under-visited cells nearer to it than to every teammate it knows of, by
 * one multi-source BFS from the known positions; docs/design/grid.md gives
 * the tie and re-claim rules and the work per decision. */
#include "grid_int.h"

static bool bit(const uint8_t *set, uint16_t c) { return (set[c >> 3] & (1u << (c & 7u))) != 0u; }
static void set_bit(uint8_t *set, uint16_t c) { set[c >> 3] = (uint8_t)(set[c >> 3] | (1u << (c & 7u))); }

/* Is neighbour n of the current cell ours? We are 1 edge from it; a
 * searching teammate on n is nearer, one next to n ties and the lower id
 * takes the tie. */
static bool neighbour_is_ours(const struct vigil_grid *g, uint16_t n)
{
    for (int j = 0; j < VIGIL_GRID_MAX_UAVS; j++) {
        if (!vigil_gi_peer_active(g, j)) {
            continue;
        }
        uint16_t p = g->peer_cell[j];
        if (p == n) {
            return false;
        }
        if (j < (int)g->id) {
            for (int k = 0; k < 4; k++) {
                if (gi_nb(g, n, k) == p) {
                    return false;
                }
            }
        }
    }
    return true;
}

/* Multi-source BFS from every known searching position, seeded in id
 * order (ours included), so a cell goes to the nearest UAV and, among
 * equally near ones, to the lowest id (a FIFO keeps each layer sorted by
 * owner). ws->dist: distance to the owner; ws->mine: owned by us. Returns
 * the cells reached (queue[0 .. n)). */
static uint16_t partition(const struct vigil_grid *g, struct vigil_grid_ws *ws)
{
    vigil_gi_mark(g, ws);
    for (uint16_t i = 0u; i < (uint16_t)sizeof ws->mine; i++) {
        ws->mine[i] = 0u;
        ws->claim[i] = 0u;
    }
    uint16_t head = 0u, tail = 0u;
    for (int j = 0; j < VIGIL_GRID_MAX_UAVS; j++) {
        bool me = j == (int)g->id;
        uint16_t p = me ? g->cur : g->peer_cell[j];
        if (!me && vigil_gi_peer_active(g, j) && gi_free(g, g->peer_target[j])) {
            set_bit(ws->claim, g->peer_target[j]);
        }
        if ((!me && !vigil_gi_peer_active(g, j)) || !gi_free(g, p) ||
            ws->dist[p] != DIST_UNSEEN) {
            continue;
        }
        ws->dist[p] = 0u;
        ws->queue[tail++] = p;
        if (me) {
            set_bit(ws->mine, p);
        }
    }
    while (head < tail) {
        uint16_t c = ws->queue[head++];
        bool m = bit(ws->mine, c);
        for (int k = 0; k < 4; k++) {
            uint16_t n = step_in(g->w, g->h, c, k);
            if (n != VIGIL_GRID_NONE && ws->dist[n] == DIST_UNSEEN && tail < g->ncells) {
                ws->dist[n] = (uint16_t)(ws->dist[c] + 1u);
                ws->queue[tail++] = n;
                if (m) {
                    set_bit(ws->mine, n);
                }
            }
        }
    }
    return tail;
}

/* Pick a target from the partition: our nearest under-visited unclaimed
 * cell (outward first: minimise 10 d - h, h the distance from the start);
 * if we own none, the cell far from its owner for what it costs us to get
 * there (minimise 10 m - 5 e - h, m our Manhattan distance, e the owner's
 * BFS distance). */
static uint16_t pick(const struct vigil_grid *g, const struct vigil_grid_ws *ws, uint16_t n)
{
    uint16_t own = VIGIL_GRID_NONE, other = VIGIL_GRID_NONE, any = VIGIL_GRID_NONE;
    int32_t own_s = 0, other_s = 0;
    for (uint16_t i = 0u; i < n; i++) {
        uint16_t c = ws->queue[i];
        if (g->u[c] >= g->d || c == g->cur) {
            continue;
        }
        any = any == VIGIL_GRID_NONE ? c : any;
        if (bit(ws->claim, c)) {
            continue;
        }
        if (bit(ws->mine, c)) {
            int32_t s = 10 * (int32_t)ws->dist[c] - (int32_t)g->hd[c];
            if (own == VIGIL_GRID_NONE || s < own_s) {
                own = c;
                own_s = s;
            }
        } else if (own == VIGIL_GRID_NONE) {
            uint16_t e = ws->dist[c] > 1000u ? 1000u : ws->dist[c];
            int32_t mh = (int32_t)vigil_gi_manhattan(g, g->cur, c);
            int32_t s = 10 * mh - 5 * (int32_t)e - (int32_t)g->hd[c];
            if (other == VIGIL_GRID_NONE || s < other_s) {
                other = c;
                other_s = s;
            }
        }
    }
    return own != VIGIL_GRID_NONE ? own : (other != VIGIL_GRID_NONE ? other : any);
}

/* A step along a shortest path to t that, among the shortest, prefers
 * an under-visited neighbour (the trip covers what it can), then straight
 * on: one BFS from t, stopped when the current cell is reached. */
static int travel(struct vigil_grid *g, struct vigil_grid_ws *ws, uint16_t t)
{
    vigil_gi_mark(g, ws);
    (void)vigil_gi_bfs(g->w, g->h, g->ncells, ws, t, g->cur);
    int best = -1;
    unsigned best_key = 0u;
    for (int k = 0; k < 4; k++) {
        uint16_t n = gi_nb(g, g->cur, k);
        if (n == VIGIL_GRID_NONE || ws->dist[n] >= DIST_BLOCKED ||
            ws->dist[n] + 1u != ws->dist[g->cur]) {
            continue;
        }
        unsigned key = (g->u[n] < g->d ? 0u : 2u) + ((unsigned)k == g->last_dir ? 0u : 1u);
        if (best < 0 || key < best_key) {
            best = k;
            best_key = key;
        }
    }
    return best;
}

int vigil_gi_choose_part(struct vigil_grid *g, struct vigil_grid_ws *ws, unsigned open)
{
    /* Local step: an under-visited, unclaimed neighbour that is ours, by
     * the frontier chooser's key (fewest visits, dead ends first, farthest
     * from the start, fewest under-visited neighbours, straight on). */
    uint64_t key[4] = {0u, 0u, 0u, 0u};
    unsigned cand = 0u;
    for (int k = 0; k < 4; k++) {
        uint16_t n = gi_nb(g, g->cur, k);
        if (n != VIGIL_GRID_NONE && g->u[n] < g->d && !vigil_gi_claimed(g, n, false) &&
            neighbour_is_ours(g, n)) {
            unsigned under = vigil_gi_under(g, n);
            cand |= 1u << k;
            key[k] = ((uint64_t)g->u[n] << 24) | ((uint64_t)(under != 0u) << 22) |
                     ((uint64_t)(0xFFFFu - g->hd[n]) << 5) | ((uint64_t)under << 1) |
                     ((unsigned)k == g->last_dir ? 0u : 1u);
        }
    }
    if ((cand & open) != 0u) {
        g->target = VIGIL_GRID_NONE;
        return vigil_gi_oneof(g, vigil_gi_argmin(cand & open, key));
    }
    /* Re-claim: keep the target while it is under-visited and no lower id
     * claims it; else partition again. */
    uint16_t t = g->target;
    if (t != VIGIL_GRID_NONE &&
        (g->u[t] >= g->d || t == g->cur || vigil_gi_claimed(g, t, true))) {
        t = VIGIL_GRID_NONE;
    }
    if (t == VIGIL_GRID_NONE) {
        t = pick(g, ws, partition(g, ws));
        if (t == VIGIL_GRID_NONE) {
            return vigil_gi_oneof(g, open);
        }
        g->target = t;
    }
    return travel(g, ws, t);
}
