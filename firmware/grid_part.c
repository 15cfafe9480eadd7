/* SPDX-License-Identifier: BSD-3-Clause */
/* The partition chooser (VIGIL_GRID_PART): each UAV claims the
 * under-visited cells nearer to it than to every teammate it knows of, by
 * one multi-source BFS from the known positions; docs/design/grid.md gives
 * the tie and re-claim rules and the work per decision. */
#include "grid_int.h"

#include <string.h>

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

/* One candidate of the partition: keep c if its score s is lower. */
struct best {
    uint16_t c, d; /* the cell and its BFS layer */
    int32_t s;
};

static void consider(struct best *b, uint16_t c, uint16_t d, int32_t s)
{
    if (b->c == VIGIL_GRID_NONE || s < b->s) {
        b->c = c;
        b->d = d;
        b->s = s;
    }
}

/* Multi-source BFS from every known searching position, seeded in id
 * order (ours included), so a cell goes to the nearest UAV and, among
 * equally near ones, to the lowest id (a FIFO keeps each layer sorted by
 * owner). The layers: distance to the owner; ws->mine: owned by us. Each
 * cell is scored as it is reached; the target is our nearest
 * under-visited unclaimed cell, outward first (minimise 10 d - h, h the
 * distance from the start); if we own none, the unclaimed under-visited
 * cell far from its owner for what it costs us to get there (minimise
 * 10 m - 5 e - h, m our Manhattan distance, e the owner's distance); if
 * every under-visited cell is claimed, the first one reached. The search
 * stops once no later layer can beat our best own cell (10 d - max h
 * above its score), which changes no choice. *dt: the target's layer when
 * it is ours. */
static uint16_t partition(const struct vigil_grid *g, struct vigil_grid_ws *ws, uint16_t *dt)
{
    vigil_gi_mark(g, ws);
    memset(ws->mine, 0, (g->ncells + 7u) / 8u);
    memset(ws->claim, 0, (g->ncells + 7u) / 8u);
    uint16_t head = 0u, tail = 0u, w = g->w;
    for (int j = 0; j < VIGIL_GRID_MAX_UAVS; j++) {
        bool me = j == (int)g->id;
        uint16_t p = me ? g->cur : g->peer_cell[j];
        if (!me && vigil_gi_peer_active(g, j) && gi_free(g, g->peer_target[j])) {
            set_bit(ws->claim, g->peer_target[j]);
        }
        if ((!me && !vigil_gi_peer_active(g, j)) || !gi_free(g, p) || !ws_unseen(ws, p)) {
            continue;
        }
        ws_set(ws, p, 0u);
        ws->queue[tail++] = p;
        if (me) {
            set_bit(ws->mine, p);
        }
    }
    struct best own = {VIGIL_GRID_NONE, 0, 0}, other = {VIGIL_GRID_NONE, 0, 0};
    uint16_t any = VIGIL_GRID_NONE, any_d = 0u, nc = g->ncells;
    uint16_t *queue = ws->queue;
    uint8_t *mine = ws->mine;
    int32_t cy = g->cur / w, cx = g->cur - cy * w;
    /* each cell is queued once (marked when it is), so head < tail <=
     * ncells bounds the loop */
    int32_t d = 0;
#if VIGIL_GRID_COMPACT
    /* layer d ends before queue[end] (FIFO order keeps layers contiguous) */
    uint16_t end = tail;
    uint8_t *lay = ws->lay;
    unsigned d1m = 1u; /* (d + 1) mod 3 */
#else
    uint16_t *dist = ws->dist;
#endif
    while (head < tail) {
#if VIGIL_GRID_COMPACT
        if (head == end) {
            d++;
            end = tail;
            d1m = d1m == 2u ? 0u : d1m + 1u;
        }
        uint16_t c = queue[head++];
#else
        uint16_t c = queue[head++];
        d = (int32_t)dist[c];
#endif
        if (own.c != VIGIL_GRID_NONE && 10 * d - (int32_t)g->hd_max > own.s) {
            break;
        }
        bool m = (mine[c >> 3] & (1u << (c & 7u))) != 0u;
        uint16_t y = (uint16_t)(c / w), x = (uint16_t)(c - y * w);
        if (g->u[c] < g->d && c != g->cur) {
            if (any == VIGIL_GRID_NONE) {
                any = c;
                any_d = (uint16_t)d;
            }
            if (!bit(ws->claim, c)) {
                if (m) {
                    consider(&own, c, (uint16_t)d, 10 * d - (int32_t)gi_hd(g, c));
                } else if (own.c == VIGIL_GRID_NONE) {
                    int32_t mh = (x > cx ? x - cx : cx - x) + (y > cy ? y - cy : cy - y);
                    consider(&other, c, (uint16_t)d,
                             10 * mh - 5 * (d > 1000 ? 1000 : d) - (int32_t)gi_hd(g, c));
                }
            }
        }
#if VIGIL_GRID_COMPACT
/* the 2 bits of n_ go from 3 (not reached) to (d + 1) mod 3 */
#define PART_SEEN(n_) ((((unsigned)lay[(n_) >> 2] >> (2u * ((n_) & 3u))) & 3u) != 3u)
#define PART_MARK(n_) \
    (lay[(n_) >> 2] = (uint8_t)(lay[(n_) >> 2] ^ ((3u ^ d1m) << (2u * ((n_) & 3u)))))
#else
        uint16_t d1 = (uint16_t)(d + 1);
#define PART_SEEN(n_) (dist[n_] != DIST_UNSEEN)
#define PART_MARK(n_) (dist[n_] = d1)
#endif
#define PART_VISIT(n)                                                   \
    do {                                                                \
        uint16_t n_ = (n);                                              \
        if (!PART_SEEN(n_)) {                                           \
            PART_MARK(n_);                                              \
            queue[tail++] = n_;                                         \
            if (m) {                                                    \
                mine[n_ >> 3] = (uint8_t)(mine[n_ >> 3] | (1u << (n_ & 7u))); \
            }                                                           \
        }                                                               \
    } while (0)
        if (c >= w) {
            PART_VISIT((uint16_t)(c - w));
        }
        if (x + 1u < w) {
            PART_VISIT((uint16_t)(c + 1u));
        }
        if ((uint32_t)c + w < nc) {
            PART_VISIT((uint16_t)(c + w));
        }
        if (x > 0u) {
            PART_VISIT((uint16_t)(c - 1u));
        }
#undef PART_VISIT
#undef PART_SEEN
#undef PART_MARK
    }
    *dt = own.c != VIGIL_GRID_NONE ? own.d : any_d; /* `other` is never ours */
    return own.c != VIGIL_GRID_NONE ? own.c : (other.c != VIGIL_GRID_NONE ? other.c : any);
}

/* A step along a shortest path to t that, among the shortest, prefers
 * an under-visited neighbour (the trip covers what it can), then straight
 * on: one BFS from t, stopped when the current cell is reached. */
static int travel(struct vigil_grid *g, struct vigil_grid_ws *ws, uint16_t t)
{
    uint16_t lev;
    vigil_gi_mark(g, ws);
    (void)vigil_gi_bfs(g->w, g->ncells, ws, t, g->cur, &lev);
    if (lev == 0u || lev >= DIST_BLOCKED) {
        return -1;
    }
    int best = -1;
    unsigned best_key = 0u;
    for (int k = 0; k < 4; k++) {
        uint16_t n = gi_nb(g, g->cur, k);
        if (n == VIGIL_GRID_NONE || !ws_at(ws, n, (uint16_t)(lev - 1u))) {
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

/* The first step towards t (at layer dt), one of our cells, along the
 * partition's BFS tree: every cell we own has a neighbour we own one layer
 * closer to us (its BFS parent), so the walk back from t ends next to us. */
static int first_step(const struct vigil_grid *g, const struct vigil_grid_ws *ws, uint16_t t,
                      uint16_t dt)
{
    uint16_t c = t;
    for (uint16_t d = dt; d > 1u; d--) {
        uint16_t next = VIGIL_GRID_NONE;
        for (int k = 0; k < 4 && next == VIGIL_GRID_NONE; k++) {
            uint16_t n = gi_nb(g, c, k);
            if (n != VIGIL_GRID_NONE && bit(ws->mine, n) && ws_at(ws, n, (uint16_t)(d - 1u))) {
                next = n;
            }
        }
        if (next == VIGIL_GRID_NONE) {
            return -1;
        }
        c = next;
    }
    for (int k = 0; k < 4; k++) {
        if (gi_nb(g, g->cur, k) == c) {
            return k;
        }
    }
    return -1;
}

/* An open direction that brings us nearest to t in Manhattan distance,
 * preferring an under-visited neighbour, then straight on. */
static int towards(const struct vigil_grid *g, uint16_t t, unsigned open)
{
    int best = -1;
    uint32_t best_key = 0u;
    for (int k = 0; k < 4; k++) {
        uint16_t n = gi_nb(g, g->cur, k);
        if (((open >> k) & 1u) == 0u || n == VIGIL_GRID_NONE) {
            continue;
        }
        uint32_t key = ((uint32_t)vigil_gi_manhattan(g, n, t) << 2) |
                       (g->u[n] < g->d ? 0u : 2u) | ((unsigned)k == g->last_dir ? 0u : 1u);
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
     * the key (dead ends first, farthest from the start, fewest visits,
     * fewest under-visited neighbours, straight on). With D >= 2 a dead
     * end needs its visits anyway and costs one step now, a return trip
     * later; with D = 1 every candidate has u = 0 and this is the frontier
     * chooser's key. */
    uint64_t key[4] = {0u, 0u, 0u, 0u};
    unsigned cand = 0u;
    for (int k = 0; k < 4; k++) {
        uint16_t n = gi_nb(g, g->cur, k);
        if (n != VIGIL_GRID_NONE && g->u[n] < g->d && !vigil_gi_claimed(g, n, false) &&
            neighbour_is_ours(g, n)) {
            unsigned under = vigil_gi_under(g, n);
            cand |= 1u << k;
            key[k] = ((uint64_t)(under != 0u) << 40) |
                     ((uint64_t)(0xFFFFu - gi_hd(g, n)) << 22) | ((uint64_t)g->u[n] << 5) |
                     ((uint64_t)under << 1) | ((unsigned)k == g->last_dir ? 0u : 1u);
        }
    }
    if ((cand & open) != 0u) {
        g->target = VIGIL_GRID_NONE;
        return vigil_gi_oneof(g, vigil_gi_argmin(cand & open, key));
    }
    /* Re-claim: keep the target while it is under-visited and no lower id
     * claims it (a target taken when every under-visited cell was claimed
     * is kept whoever claims it, or two UAVs could trade it forever); else
     * partition again. */
    uint16_t t = g->target;
    if (t != VIGIL_GRID_NONE &&
        (g->u[t] >= g->d || t == g->cur ||
         (g->target_held == 0u && vigil_gi_claimed(g, t, true)))) {
        t = VIGIL_GRID_NONE;
    }
    if (t == VIGIL_GRID_NONE) {
        uint16_t dt;
        t = partition(g, ws, &dt);
        if (t == VIGIL_GRID_NONE) {
            return vigil_gi_oneof(g, open);
        }
        g->target = t;
        g->target_held = bit(ws->claim, t) ? 1u : 0u;
        /* one BFS per decision at most: the first step follows the
         * partition's tree to a cell we own, or heads for a teammate's by
         * Manhattan distance; the BFS from t starts with the next one */
        return bit(ws->mine, t) ? first_step(g, ws, t, dt) : towards(g, t, open);
    }
    return travel(g, ws, t);
}
