/* SPDX-License-Identifier: BSD-3-Clause */
/* Real-time grid search (Nattero et al., Algorithms 1-5): state, the
 * paper's choosers, the frontier chooser and Algorithm 1. docs/design/grid.md
 * holds the reconstruction, the beyond-paper choosers and the fusion rules;
 * grid_int.h lists the module's other files. */
#include "vigil/grid.h"

#include <string.h>

#include "vigil/err.h"
#include "grid_int.h"

uint16_t vigil_grid_neighbor(const struct vigil_grid *g, uint16_t cell, int dir)
{
    VIGIL_ASSERT(g != NULL);
    return gi_nb(g, cell, dir);
}

bool vigil_grid_is_free(const struct vigil_grid *g, uint16_t cell)
{
    VIGIL_ASSERT(g != NULL);
    return gi_free(g, cell);
}

static int check_p(const struct vigil_grid_config *cfg, uint16_t ncells)
{
    for (uint16_t c = 0u; c < ncells; c++) {
        uint32_t sum = 0u;
        bool cfree = cfg->blocked == NULL || cfg->blocked[c] == 0u;
        for (int k = 0; k < 4; k++) {
            uint16_t n = step_in(cfg->w, cfg->h, c, k);
            bool open = cfree && n != VIGIL_GRID_NONE &&
                        (cfg->blocked == NULL || cfg->blocked[n] == 0u);
            uint16_t v = cfg->p[4u * c + (unsigned)k];
            if ((!open && v != 0u) || v > VIGIL_GRID_P_ONE) {
                return VIGIL_ERR_RANGE;
            }
            sum += v;
        }
        if (cfree && (sum + 4u < VIGIL_GRID_P_ONE || sum > VIGIL_GRID_P_ONE + 4u)) {
            return VIGIL_ERR_RANGE;
        }
    }
    return VIGIL_OK;
}

int vigil_grid_init(struct vigil_grid *g, const struct vigil_grid_config *cfg,
                    struct vigil_grid_ws *ws)
{
    if (g == NULL || cfg == NULL || ws == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (cfg->w < 1u || cfg->h < 1u || cfg->w > VIGIL_GRID_MAX_W ||
        cfg->h > VIGIL_GRID_MAX_H) {
        return VIGIL_ERR_LIMIT;
    }
    uint16_t ncells = (uint16_t)(cfg->w * cfg->h);
    if (cfg->start >= ncells || cfg->d < 1u || cfg->d > VIGIL_GRID_MAX_D ||
        cfg->alg >= VIGIL_GRID_ALG_COUNT || cfg->id >= VIGIL_GRID_MAX_UAVS) {
        return VIGIL_ERR_RANGE;
    }
    if (cfg->blocked != NULL && cfg->blocked[cfg->start] != 0u) {
        return VIGIL_ERR_RANGE;
    }
#if VIGIL_GRID_COMPACT
    /* EC's switch and PG*'s four edge counters, the frontier chooser's
     * absolute BFS distances, and D beyond the saturation of u need the
     * full layout */
    if (cfg->alg == VIGIL_GRID_EC || cfg->alg == VIGIL_GRID_PG ||
        cfg->alg == VIGIL_GRID_FRONTIER || cfg->d > VIGIL_GRID_U_MAX) {
        return VIGIL_ERR_LIMIT;
    }
#endif
    if (cfg->p != NULL) {
        int rc = check_p(cfg, ncells);
        if (rc != VIGIL_OK) {
            return rc;
        }
    }
    uint16_t nfree = 0u, lev;
#if VIGIL_GRID_COMPACT
    memset(ws->lay, 0xFF, (ncells + 3u) / 4u);
#else
    memset(ws->dist, 0xFF, sizeof(ws->dist[0]) * ncells);
#endif
    for (uint16_t c = 0u; c < ncells; c++) {
        bool b = cfg->blocked != NULL && cfg->blocked[c] != 0u;
        if (b) {
            ws_block(ws, c);
        }
        nfree = (uint16_t)(nfree + (b ? 0u : 1u));
    }
    if (vigil_gi_bfs(cfg->w, ncells, ws, cfg->start, VIGIL_GRID_NONE, &lev) != nfree) {
        return VIGIL_ERR_INFEASIBLE;
    }
    memset(g, 0, sizeof(*g));
    for (uint16_t c = 0u; c < ncells; c++) {
        if (cfg->blocked != NULL && cfg->blocked[c] != 0u) {
            g->blocked[c >> 3] = (uint8_t)(g->blocked[c >> 3] | (1u << (c & 7u)));
        }
    }
    g->w = cfg->w;
    g->h = cfg->h;
    g->ncells = ncells;
    g->hd_max = lev;
#if VIGIL_GRID_COMPACT
    if (cfg->alg != VIGIL_GRID_LRTA) {
        /* the distance from the start, in the word LRTA* keeps u* in: in
         * BFS order every cell's nearer neighbours come before it */
        memset(g->aux, 0xFF, sizeof(g->aux[0]) * ncells);
        g->aux[cfg->start] = 0u;
        for (uint16_t i = 1u; i < nfree; i++) {
            uint16_t c = ws->queue[i], best = DIST_UNSEEN;
            for (int k = 0; k < 4; k++) {
                uint16_t n = gi_nb(g, c, k);
                if (n != VIGIL_GRID_NONE && g->aux[n] < best) {
                    best = g->aux[n];
                }
            }
            g->aux[c] = (uint16_t)(best + 1u);
        }
    }
#else
    memcpy(g->hd, ws->dist, sizeof(g->hd[0]) * ncells);
#endif
    g->nfree = nfree;
    g->start = cfg->start;
    g->cur = cfg->start;
    g->last_from = cfg->start;
    g->last_dir = DIR_NONE;
    g->target = VIGIL_GRID_NONE;
    g->d = cfg->d;
    g->alg = cfg->alg;
    g->id = cfg->id;
    g->phase = VIGIL_GRID_SEARCH;
    g->p = cfg->p;
    vigil_rng_seed(&g->rng, cfg->seed, cfg->id);
    g->team_key = (uint32_t)(cfg->seed ^ (cfg->seed >> 32));
    for (int j = 0; j < VIGIL_GRID_MAX_UAVS; j++) {
        g->peer_cell[j] = VIGIL_GRID_NONE;
        g->peer_target[j] = VIGIL_GRID_NONE;
    }
    g->u[g->start] = 1u;
    g->nunder = (uint16_t)(nfree - (g->d <= 1u ? 1u : 0u));
    return VIGIL_OK;
}

static int choose_nc(struct vigil_grid *g, unsigned open, int lrta)
{
    uint64_t key[4] = {0u, 0u, 0u, 0u};
    for (int k = 0; k < 4; k++) {
        uint16_t n = vigil_grid_neighbor(g, g->cur, k);
        if (n != VIGIL_GRID_NONE) {
            key[k] = lrta ? gi_x(g, n, 0) : g->u[n];
        }
    }
    int a = vigil_gi_oneof(g, vigil_gi_argmin(open, key));
    if (lrta && a >= 0) {
        uint16_t n = vigil_grid_neighbor(g, g->cur, a);
        (void)raise_x(g, g->cur, 0, sat_inc(gi_x(g, n, 0)));
    }
    return a;
}

#if !VIGIL_GRID_COMPACT
/* Edge Counting's first edge at cell c: a hash of the team seed and c, the
 * same in every copy, so the per-vertex edge order is a seeded choice. */
static uint32_t edge_offset(const struct vigil_grid *g, uint16_t c)
{
    uint32_t v = g->team_key ^ ((uint32_t)c * 2654435761u);
    v ^= v >> 16;
    v *= 0x7feb352du;
    v ^= v >> 15;
    v *= 0x846ca68bu;
    v ^= v >> 16;
    return v & 0xFFFFu;
}

static int choose_ec(struct vigil_grid *g, unsigned open)
{
    unsigned deg = 0u;
    for (int k = 0; k < 4; k++) {
        deg += (open >> k) & 1u;
    }
    unsigned idx = (unsigned)((g->x[g->cur][0] + edge_offset(g, g->cur)) % deg);
    int a = -1;
    for (int k = 0; k < 4 && a < 0; k++) {
        if ((open >> k) & 1u) {
            if (idx == 0u) {
                a = k;
            } else {
                idx--;
            }
        }
    }
    g->x[g->cur][0] = sat_inc(g->x[g->cur][0]);
    return a;
}

/* dp(s, a) = k(a)/u(s) - p(a), compared exactly as k(a) * P_ONE - p(a) * u(s)
 * (the common positive factor u(s) * P_ONE drops out). */
static int choose_pg(struct vigil_grid *g, unsigned open)
{
    unsigned deg = 0u;
    for (int k = 0; k < 4; k++) {
        deg += (open >> k) & 1u;
    }
    int64_t best = 0;
    unsigned m = 0u;
    for (int k = 0; k < 4; k++) {
        if (((open >> k) & 1u) == 0u) {
            continue;
        }
        int64_t p = g->p != NULL ? (int64_t)g->p[4u * g->cur + (unsigned)k]
                                 : (int64_t)(VIGIL_GRID_P_ONE / deg);
        int64_t v = (int64_t)g->x[g->cur][k] * (int64_t)VIGIL_GRID_P_ONE -
                    p * (int64_t)g->u[g->cur];
        if (m == 0u || v < best) {
            best = v;
            m = 1u << k;
        } else if (v == best) {
            m |= 1u << k;
        }
    }
    int a = vigil_gi_oneof(g, m);
    if (a >= 0) {
        g->x[g->cur][a] = sat_inc(g->x[g->cur][a]);
    }
    return a;
}

/* ---- beyond the paper: frontier chooser ---------------------------------- */

/* Estimated distance from the nearest searching teammate (its cell or its
 * vigil_gi_claimed target) to c: the larger of two lower bounds, Manhattan distance
 * and |d(c) - d(p)| from our BFS layers d (triangle inequality). */
static uint16_t teammate_estimate(const struct vigil_grid *g,
                                  const struct vigil_grid_ws *ws, uint16_t c)
{
    uint16_t best = 0xFFFFu;
    for (int j = 0; j < VIGIL_GRID_MAX_UAVS; j++) {
        if (!vigil_gi_peer_active(g, j)) {
            continue;
        }
        uint16_t pts[2] = {g->peer_cell[j], g->peer_target[j]};
        for (int i = 0; i < 2; i++) {
            if (pts[i] >= g->ncells || ws->dist[pts[i]] >= DIST_BLOCKED) {
                continue;
            }
            uint16_t m = vigil_gi_manhattan(g, pts[i], c);
            uint16_t dc = ws->dist[c], dp = ws->dist[pts[i]];
            uint16_t t = (uint16_t)(dc > dp ? dc - dp : dp - dc);
            m = t > m ? t : m;
            best = m < best ? m : best;
        }
    }
    return best;
}

/* One BFS from the current cell, then one pass over the cells it reached:
 * the under-visited cell, unclaimed by teammates, minimising
 *     10 d(c) - 15 e(c) - h(c)
 * (d: our distance, e: teammate_estimate, h: distance from the start), so we
 * head for near work that teammates are far from, outward first. Falls back
 * to the nearest under-visited cell if all are vigil_gi_claimed. Leaves the BFS
 * layers in ws->dist. */
static uint16_t find_frontier(const struct vigil_grid *g, struct vigil_grid_ws *ws)
{
    uint16_t head = 0u, tail = 0u;
    vigil_gi_mark(g, ws);
    ws->dist[g->cur] = 0u;
    ws->queue[tail++] = g->cur;
    while (head < tail && head < g->ncells) {
        uint16_t c = ws->queue[head++];
        for (int k = 0; k < 4; k++) {
            uint16_t n = step_in(g->w, g->h, c, k);
            if (n != VIGIL_GRID_NONE && ws->dist[n] == DIST_UNSEEN && tail < g->ncells) {
                ws->dist[n] = (uint16_t)(ws->dist[c] + 1u);
                ws->queue[tail++] = n;
            }
        }
    }
    uint16_t any = VIGIL_GRID_NONE, best = VIGIL_GRID_NONE;
    int32_t best_score = 0;
    for (uint16_t i = 1u; i < tail; i++) {
        uint16_t c = ws->queue[i];
        if (g->u[c] >= g->d) {
            continue;
        }
        if (any == VIGIL_GRID_NONE) {
            any = c;
        }
        if (vigil_gi_claimed(g, c, false)) {
            continue;
        }
        uint16_t e = teammate_estimate(g, ws, c);
        int32_t score = 10 * (int32_t)ws->dist[c] - 15 * (int32_t)(e > 1000u ? 1000u : e) -
                        (int32_t)g->hd[c];
        if (best == VIGIL_GRID_NONE || score < best_score) {
            best = c;
            best_score = score;
        }
    }
    return best != VIGIL_GRID_NONE ? best : any;
}

static int choose_frontier(struct vigil_grid *g, struct vigil_grid_ws *ws,
                           unsigned open)
{
    /* Local step key, smallest first: fewest visits, then dead ends (no
     * under-visited neighbour of their own), then farthest from the start,
     * then fewest under-visited neighbours, then straight on. */
    uint64_t key[4] = {0u, 0u, 0u, 0u};
    unsigned cand = 0u;
    for (int k = 0; k < 4; k++) {
        uint16_t n = vigil_grid_neighbor(g, g->cur, k);
        if (n != VIGIL_GRID_NONE && g->u[n] < g->d && !vigil_gi_claimed(g, n, false)) {
            unsigned under = vigil_gi_under(g, n);
            cand |= 1u << k;
            key[k] = ((uint64_t)g->u[n] << 24) | ((uint64_t)(under != 0u) << 22) |
                     ((uint64_t)(0xFFFFu - gi_hd(g, n)) << 5) | ((uint64_t)under << 1) |
                     ((unsigned)k == g->last_dir ? 0u : 1u);
        }
    }
    if ((cand & open) != 0u) {
        g->target = VIGIL_GRID_NONE;
        return vigil_gi_oneof(g, vigil_gi_argmin(cand & open, key));
    }
    uint16_t t = g->target;
    if (t != VIGIL_GRID_NONE &&
        (g->u[t] >= g->d || t == g->cur || vigil_gi_claimed(g, t, true))) {
        t = VIGIL_GRID_NONE;
    }
    if (t != VIGIL_GRID_NONE) {
        return vigil_gi_step_towards(g, ws, t);
    }
    t = find_frontier(g, ws);
    if (t == VIGIL_GRID_NONE) {
        return vigil_gi_oneof(g, open);
    }
    g->target = t;
    return vigil_gi_first_step(g, ws, t);
}
#endif

/* ---- Algorithm 1 ---------------------------------------------------------- */

static int home_step(struct vigil_grid *g, struct vigil_grid_ws *ws, uint16_t *next)
{
    g->last_from = g->cur;
    if (g->cur == g->start) {
        g->phase = VIGIL_GRID_DONE;
        g->last_dir = DIR_NONE;
        *next = g->cur;
        return 1;
    }
    g->phase = VIGIL_GRID_HOME;
    int k = -1;
#if VIGIL_GRID_COMPACT
    if (g->alg == VIGIL_GRID_LRTA) {
        /* no distance from the start kept: one BFS from it, stopped here */
        uint16_t lev;
        vigil_gi_mark(g, ws);
        (void)vigil_gi_bfs(g->w, g->ncells, ws, g->start, g->cur, &lev);
        k = vigil_gi_downhill(g, ws, g->cur, lev);
    }
#else
    (void)ws;
#endif
    for (int j = 0; j < 4 && k < 0; j++) {
        uint16_t n = vigil_grid_neighbor(g, g->cur, j);
        if (n != VIGIL_GRID_NONE && gi_hd(g, n) + 1u == gi_hd(g, g->cur)) {
            k = j;
        }
    }
    if (k < 0) {
        return VIGIL_ERR_INFEASIBLE;
    }
    g->last_dir = (uint8_t)k;
    g->cur = vigil_grid_neighbor(g, g->cur, k);
    g->home_moves++;
    *next = g->cur;
    return 0;
}

int vigil_grid_next(struct vigil_grid *g, struct vigil_grid_ws *ws, uint16_t *next)
{
    if (g == NULL || ws == NULL || next == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (g->phase == VIGIL_GRID_SEARCH && g->nunder == 0u) {
        g->phase = VIGIL_GRID_HOME;
        g->target = VIGIL_GRID_NONE;
    }
    if (g->phase != VIGIL_GRID_SEARCH) {
        return home_step(g, ws, next);
    }
    unsigned open = vigil_gi_open_mask(g, g->cur);
    if (open == 0u) {
        return VIGIL_ERR_INFEASIBLE;
    }
    int a;
    switch (g->alg) {
    case VIGIL_GRID_NC: a = choose_nc(g, open, 0); break;
    case VIGIL_GRID_LRTA: a = choose_nc(g, open, 1); break;
#if !VIGIL_GRID_COMPACT
    case VIGIL_GRID_EC: a = choose_ec(g, open); break;
    case VIGIL_GRID_PG: a = choose_pg(g, open); break;
    case VIGIL_GRID_FRONTIER: a = choose_frontier(g, ws, open); break;
#endif
    case VIGIL_GRID_PART: a = vigil_gi_choose_part(g, ws, open); break;
    default: a = vigil_gi_oneof(g, open); break;
    }
    if (a < 0 || ((open >> a) & 1u) == 0u) {
        return VIGIL_ERR_INFEASIBLE;
    }
    uint16_t n = vigil_grid_neighbor(g, g->cur, a);
    g->last_from = g->cur;
    g->last_dir = (uint8_t)a;
    g->cur = n;
    (void)raise_u(g, n, sat_inc(g->u[n]));
    if (g->target == n) {
        g->target = VIGIL_GRID_NONE;
    }
    g->moves++;
    *next = n;
    return 0;
}

/* Accessors: no error to return, so a NULL grid stops at VIGIL_ASSERT
 * (the pointer rule of vigil/port.h). */
int vigil_grid_phase(const struct vigil_grid *g)
{
    VIGIL_ASSERT(g != NULL);
    return g->phase;
}

uint16_t vigil_grid_cell(const struct vigil_grid *g)
{
    VIGIL_ASSERT(g != NULL);
    return g->cur;
}

uint32_t vigil_grid_moves(const struct vigil_grid *g)
{
    VIGIL_ASSERT(g != NULL);
    return g->moves;
}

uint32_t vigil_grid_home_moves(const struct vigil_grid *g)
{
    VIGIL_ASSERT(g != NULL);
    return g->home_moves;
}

uint16_t vigil_grid_under(const struct vigil_grid *g)
{
    VIGIL_ASSERT(g != NULL);
    return g->nunder;
}

uint16_t vigil_grid_target(const struct vigil_grid *g)
{
    VIGIL_ASSERT(g != NULL);
    return g->target;
}

uint16_t vigil_grid_visits(const struct vigil_grid *g, uint16_t cell)
{
    VIGIL_ASSERT(g != NULL);
    return cell < g->ncells ? g->u[cell] : 0u;
}

uint16_t vigil_grid_counter(const struct vigil_grid *g, uint16_t cell, int k)
{
    VIGIL_ASSERT(g != NULL);
    return (cell < g->ncells && k >= 0 && k < 4) ? gi_x(g, cell, k) : 0u;
}

int vigil_grid_distance(const struct vigil_grid *g, struct vigil_grid_ws *ws,
                        uint16_t from, uint16_t to)
{
    if (g == NULL || ws == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (!vigil_grid_is_free(g, from) || !vigil_grid_is_free(g, to)) {
        return VIGIL_ERR_RANGE;
    }
    uint16_t lev;
    vigil_gi_mark(g, ws);
    (void)vigil_gi_bfs(g->w, g->ncells, ws, from, to, &lev);
    return lev == DIST_UNSEEN ? VIGIL_ERR_INFEASIBLE : (int)lev;
}
