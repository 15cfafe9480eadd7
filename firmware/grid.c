/* SPDX-License-Identifier: BSD-3-Clause */
/* Real-time grid search (Nattero et al., Algorithms 1-5); docs/design/grid.md
 * holds the reconstruction, the beyond-paper chooser and the fusion rules. */
#include "vigil/grid.h"

#include <string.h>

#include "vigil/err.h"

#define DIST_UNSEEN 0xFFFFu
#define DIST_BLOCKED 0xFFFEu
#define DIR_NONE 255u

/* BFS stop rules. */
enum { FIND_CELL = 0, FIND_FRONTIER = 1 };

static uint16_t rd16(const uint8_t *b) { return (uint16_t)(b[0] | (b[1] << 8)); }
static uint32_t rd32(const uint8_t *b)
{
    return (uint32_t)b[0] | ((uint32_t)b[1] << 8) | ((uint32_t)b[2] << 16) |
           ((uint32_t)b[3] << 24);
}
static void wr16(uint8_t *b, uint16_t v)
{
    b[0] = (uint8_t)(v & 0xFFu);
    b[1] = (uint8_t)(v >> 8);
}
static void wr32(uint8_t *b, uint32_t v)
{
    for (int i = 0; i < 4; i++) {
        b[i] = (uint8_t)((v >> (8 * i)) & 0xFFu);
    }
}

static bool blocked_bit(const struct vigil_grid *g, uint16_t c)
{
    return (g->blocked[c >> 3] & (1u << (c & 7u))) != 0u;
}

/* Neighbour of c towards dir inside a w x h grid, ignoring blocked cells. */
static uint16_t step_in(uint16_t w, uint16_t h, uint16_t c, int dir)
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

uint16_t vigil_grid_neighbor(const struct vigil_grid *g, uint16_t cell, int dir)
{
    VIGIL_ASSERT(g != NULL);
    if (cell >= g->ncells || blocked_bit(g, cell)) {
        return VIGIL_GRID_NONE;
    }
    uint16_t n = step_in(g->w, g->h, cell, dir);
    if (n == VIGIL_GRID_NONE || blocked_bit(g, n)) {
        return VIGIL_GRID_NONE;
    }
    return n;
}

bool vigil_grid_is_free(const struct vigil_grid *g, uint16_t cell)
{
    VIGIL_ASSERT(g != NULL);
    return cell < g->ncells && !blocked_bit(g, cell);
}

static int naux(uint8_t alg)
{
    if (alg == VIGIL_GRID_PG) {
        return 4;
    }
    return (alg == VIGIL_GRID_LRTA || alg == VIGIL_GRID_EC) ? 1 : 0;
}

/* Breadth-first search over ws->dist, which the caller pre-marks
 * (DIST_BLOCKED / DIST_UNSEEN). Stops when `stop` is popped (FIND_CELL);
 * returns the number of cells reached. */
static uint16_t bfs_plain(uint16_t w, uint16_t h, uint16_t ncells,
                          struct vigil_grid_ws *ws, uint16_t src, uint16_t stop)
{
    uint16_t head = 0u, tail = 0u;
    ws->dist[src] = 0u;
    ws->queue[tail++] = src;
    while (head < tail && head < ncells) {
        uint16_t c = ws->queue[head++];
        if (c == stop) {
            break;
        }
        for (int k = 0; k < 4; k++) {
            uint16_t n = step_in(w, h, c, k);
            if (n != VIGIL_GRID_NONE && ws->dist[n] == DIST_UNSEEN && tail < ncells) {
                ws->dist[n] = (uint16_t)(ws->dist[c] + 1u);
                ws->queue[tail++] = n;
            }
        }
    }
    return tail;
}

static void mark_from_state(const struct vigil_grid *g, struct vigil_grid_ws *ws)
{
    for (uint16_t c = 0u; c < g->ncells; c++) {
        ws->dist[c] = blocked_bit(g, c) ? DIST_BLOCKED : DIST_UNSEEN;
    }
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
    if (cfg->p != NULL) {
        int rc = check_p(cfg, ncells);
        if (rc != VIGIL_OK) {
            return rc;
        }
    }
    uint16_t nfree = 0u;
    for (uint16_t c = 0u; c < ncells; c++) {
        bool b = cfg->blocked != NULL && cfg->blocked[c] != 0u;
        ws->dist[c] = b ? DIST_BLOCKED : DIST_UNSEEN;
        nfree = (uint16_t)(nfree + (b ? 0u : 1u));
    }
    if (bfs_plain(cfg->w, cfg->h, ncells, ws, cfg->start, VIGIL_GRID_NONE) != nfree) {
        return VIGIL_ERR_INFEASIBLE;
    }
    memset(g, 0, sizeof(*g));
    memcpy(g->hd, ws->dist, sizeof(g->hd[0]) * ncells);
    g->w = cfg->w;
    g->h = cfg->h;
    g->ncells = ncells;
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
    for (uint16_t c = 0u; c < ncells; c++) {
        if (cfg->blocked != NULL && cfg->blocked[c] != 0u) {
            g->blocked[c >> 3] = (uint8_t)(g->blocked[c >> 3] | (1u << (c & 7u)));
        }
    }
    for (int j = 0; j < VIGIL_GRID_MAX_UAVS; j++) {
        g->peer_cell[j] = VIGIL_GRID_NONE;
        g->peer_target[j] = VIGIL_GRID_NONE;
    }
    g->u[g->start] = 1u;
    g->nunder = (uint16_t)(nfree - (g->d <= 1u ? 1u : 0u));
    return VIGIL_OK;
}

/* Raise u(c) to at least v, keeping nunder right. Returns 1 if raised. */
static int raise_u(struct vigil_grid *g, uint16_t c, uint16_t v)
{
    if (v <= g->u[c]) {
        return 0;
    }
    if (g->u[c] < g->d && v >= g->d) {
        g->nunder--;
    }
    g->u[c] = v;
    return 1;
}

/* raise_u for a received value, within *credit visits (NULL: unbounded);
 * a raise cut short counts in *clipped. */
static int merge_u(struct vigil_grid *g, uint16_t c, uint16_t v, uint32_t *credit,
                   uint32_t *clipped)
{
    if (credit != NULL && v > g->u[c] && (uint32_t)(v - g->u[c]) > *credit) {
        v = (uint16_t)(g->u[c] + *credit);
        (*clipped)++;
    }
    if (credit != NULL && v > g->u[c]) {
        *credit -= (uint32_t)(v - g->u[c]);
    }
    return raise_u(g, c, v);
}

static int raise_x(struct vigil_grid *g, uint16_t c, int k, uint16_t v)
{
    if (v <= g->x[c][k]) {
        return 0;
    }
    g->x[c][k] = v;
    return 1;
}

static uint16_t sat_inc(uint16_t v) { return v == 0xFFFFu ? v : (uint16_t)(v + 1u); }

/* Uniform choice among the set bits of mask (nonzero). */
static int oneof(struct vigil_grid *g, unsigned mask)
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

static unsigned open_mask(const struct vigil_grid *g, uint16_t c)
{
    unsigned m = 0u;
    for (int k = 0; k < 4; k++) {
        if (vigil_grid_neighbor(g, c, k) != VIGIL_GRID_NONE) {
            m |= 1u << k;
        }
    }
    return m;
}

/* Directions minimising key[k] among the open ones. */
static unsigned argmin_mask(unsigned open, const uint64_t key[4])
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

static int choose_nc(struct vigil_grid *g, unsigned open, int lrta)
{
    uint64_t key[4] = {0u, 0u, 0u, 0u};
    for (int k = 0; k < 4; k++) {
        uint16_t n = vigil_grid_neighbor(g, g->cur, k);
        if (n != VIGIL_GRID_NONE) {
            key[k] = lrta ? g->x[n][0] : g->u[n];
        }
    }
    int a = oneof(g, argmin_mask(open, key));
    if (lrta && a >= 0) {
        uint16_t n = vigil_grid_neighbor(g, g->cur, a);
        (void)raise_x(g, g->cur, 0, sat_inc(g->x[n][0]));
    }
    return a;
}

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
    int a = oneof(g, m);
    if (a >= 0) {
        g->x[g->cur][a] = sat_inc(g->x[g->cur][a]);
    }
    return a;
}

/* ---- beyond the paper: frontier chooser ---------------------------------- */

static bool peer_active(const struct vigil_grid *g, int j)
{
    return j != (int)g->id && g->peer_step[j] != 0u &&
           g->peer_phase[j] == VIGIL_GRID_SEARCH;
}

/* Claimed by a searching teammate (below_id: only by those with lower id). */
static bool claimed(const struct vigil_grid *g, uint16_t c, bool below_id)
{
    for (int j = 0; j < VIGIL_GRID_MAX_UAVS; j++) {
        if (peer_active(g, j) && g->peer_target[j] == c &&
            (!below_id || j < (int)g->id)) {
            return true;
        }
    }
    return false;
}

static uint16_t manhattan(const struct vigil_grid *g, uint16_t a, uint16_t b)
{
    int ax = a % g->w, ay = a / g->w, bx = b % g->w, by = b / g->w;
    int dx = ax > bx ? ax - bx : bx - ax;
    int dy = ay > by ? ay - by : by - ay;
    return (uint16_t)(dx + dy);
}

static unsigned under_neighbors(const struct vigil_grid *g, uint16_t c)
{
    unsigned n = 0u;
    for (int k = 0; k < 4; k++) {
        uint16_t m = vigil_grid_neighbor(g, c, k);
        if (m != VIGIL_GRID_NONE && g->u[m] < g->d) {
            n++;
        }
    }
    return n;
}

/* Estimated distance from the nearest searching teammate (its cell or its
 * claimed target) to c: the larger of two lower bounds, Manhattan distance
 * and |d(c) - d(p)| from our BFS layers d (triangle inequality). */
static uint16_t teammate_estimate(const struct vigil_grid *g,
                                  const struct vigil_grid_ws *ws, uint16_t c)
{
    uint16_t best = 0xFFFFu;
    for (int j = 0; j < VIGIL_GRID_MAX_UAVS; j++) {
        if (!peer_active(g, j)) {
            continue;
        }
        uint16_t pts[2] = {g->peer_cell[j], g->peer_target[j]};
        for (int i = 0; i < 2; i++) {
            if (pts[i] >= g->ncells || ws->dist[pts[i]] >= DIST_BLOCKED) {
                continue;
            }
            uint16_t m = manhattan(g, pts[i], c);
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
 * to the nearest under-visited cell if all are claimed. Leaves the BFS
 * layers in ws->dist. */
static uint16_t find_frontier(const struct vigil_grid *g, struct vigil_grid_ws *ws)
{
    uint16_t head = 0u, tail = 0u;
    mark_from_state(g, ws);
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
        if (claimed(g, c, false)) {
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

/* Direction from `from` to the neighbour one BFS layer closer to the BFS
 * source (first in N, E, S, W order), or -1. */
static int downhill(const struct vigil_grid *g, const struct vigil_grid_ws *ws,
                    uint16_t from)
{
    for (int k = 0; k < 4; k++) {
        uint16_t n = vigil_grid_neighbor(g, from, k);
        if (n != VIGIL_GRID_NONE && ws->dist[n] != DIST_UNSEEN &&
            ws->dist[n] + 1u == ws->dist[from]) {
            return k;
        }
    }
    return -1;
}

/* Direction of the first step from the current cell towards t along the BFS
 * layers in ws (a BFS from the current cell). */
static int first_step(const struct vigil_grid *g, const struct vigil_grid_ws *ws,
                      uint16_t t)
{
    uint16_t c = t;
    for (uint16_t guard = 0u; guard < g->ncells && ws->dist[c] > 1u; guard++) {
        int k = downhill(g, ws, c);
        if (k < 0) {
            return -1;
        }
        c = vigil_grid_neighbor(g, c, k);
    }
    for (int k = 0; k < 4; k++) {
        if (vigil_grid_neighbor(g, g->cur, k) == c) {
            return k;
        }
    }
    return -1;
}

/* Direction of a shortest-path step from the current cell towards t. */
static int step_towards(const struct vigil_grid *g, struct vigil_grid_ws *ws,
                        uint16_t t)
{
    mark_from_state(g, ws);
    (void)bfs_plain(g->w, g->h, g->ncells, ws, t, g->cur);
    return downhill(g, ws, g->cur);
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
        if (n != VIGIL_GRID_NONE && g->u[n] < g->d && !claimed(g, n, false)) {
            unsigned under = under_neighbors(g, n);
            cand |= 1u << k;
            key[k] = ((uint64_t)g->u[n] << 24) | ((uint64_t)(under != 0u) << 22) |
                     ((uint64_t)(0xFFFFu - g->hd[n]) << 5) | ((uint64_t)under << 1) |
                     ((unsigned)k == g->last_dir ? 0u : 1u);
        }
    }
    if ((cand & open) != 0u) {
        g->target = VIGIL_GRID_NONE;
        return oneof(g, argmin_mask(cand & open, key));
    }
    uint16_t t = g->target;
    if (t != VIGIL_GRID_NONE &&
        (g->u[t] >= g->d || t == g->cur || claimed(g, t, true))) {
        t = VIGIL_GRID_NONE;
    }
    if (t != VIGIL_GRID_NONE) {
        return step_towards(g, ws, t);
    }
    t = find_frontier(g, ws);
    if (t == VIGIL_GRID_NONE) {
        return oneof(g, open);
    }
    g->target = t;
    return first_step(g, ws, t);
}

/* ---- Algorithm 1 ---------------------------------------------------------- */

static int home_step(struct vigil_grid *g, uint16_t *next)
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
    for (int j = 0; j < 4 && k < 0; j++) {
        uint16_t n = vigil_grid_neighbor(g, g->cur, j);
        if (n != VIGIL_GRID_NONE && g->hd[n] + 1u == g->hd[g->cur]) {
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
        return home_step(g, next);
    }
    unsigned open = open_mask(g, g->cur);
    if (open == 0u) {
        return VIGIL_ERR_INFEASIBLE;
    }
    int a;
    switch (g->alg) {
    case VIGIL_GRID_NC: a = choose_nc(g, open, 0); break;
    case VIGIL_GRID_LRTA: a = choose_nc(g, open, 1); break;
    case VIGIL_GRID_EC: a = choose_ec(g, open); break;
    case VIGIL_GRID_PG: a = choose_pg(g, open); break;
    case VIGIL_GRID_FRONTIER: a = choose_frontier(g, ws, open); break;
    default: a = oneof(g, open); break;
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
    return (cell < g->ncells && k >= 0 && k < 4) ? g->x[cell][k] : 0u;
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
    mark_from_state(g, ws);
    (void)bfs_plain(g->w, g->h, g->ncells, ws, from, to);
    return ws->dist[to] == DIST_UNSEEN ? VIGIL_ERR_INFEASIBLE : (int)ws->dist[to];
}

/* ---- fusion -------------------------------------------------------------- */

/* Last-writer-wins on step for a teammate's (cell, target, phase); equal
 * steps resolve to the larger tuple so the join stays commutative. */
static void merge_peer(struct vigil_grid *g, int j, uint32_t step1, uint16_t cell,
                       uint16_t target, uint8_t phase)
{
    if (j == (int)g->id) {
        return;
    }
    uint64_t mine = ((uint64_t)g->peer_cell[j] << 24) |
                    ((uint64_t)g->peer_target[j] << 8) | g->peer_phase[j];
    uint64_t theirs = ((uint64_t)cell << 24) | ((uint64_t)target << 8) | phase;
    if (step1 > g->peer_step[j] || (step1 == g->peer_step[j] && theirs > mine)) {
        g->peer_step[j] = step1;
        g->peer_cell[j] = cell;
        g->peer_target[j] = target;
        g->peer_phase[j] = phase;
    }
}

int vigil_grid_join(struct vigil_grid *dst, const struct vigil_grid *src)
{
    if (dst == NULL || src == NULL || dst->w != src->w || dst->h != src->h ||
        dst->alg != src->alg || dst->d != src->d ||
        memcmp(dst->blocked, src->blocked, sizeof(dst->blocked)) != 0) {
        return VIGIL_ERR_INVAL;
    }
    int nx = naux(dst->alg);
    for (uint16_t c = 0u; c < dst->ncells; c++) {
        (void)raise_u(dst, c, src->u[c]);
        for (int k = 0; k < nx; k++) {
            (void)raise_x(dst, c, k, src->x[c][k]);
        }
    }
    for (int j = 0; j < VIGIL_GRID_MAX_UAVS; j++) {
        if (src->peer_step[j] != 0u) {
            merge_peer(dst, j, src->peer_step[j], src->peer_cell[j],
                       src->peer_target[j], src->peer_phase[j]);
        }
    }
    /* src's own position is news about teammate src->id. */
    merge_peer(dst, src->id, src->moves + src->home_moves + 1u, src->cur,
               src->target, src->phase);
    return VIGIL_OK;
}

bool vigil_grid_same_counters(const struct vigil_grid *a, const struct vigil_grid *b)
{
    if (a->ncells != b->ncells || a->alg != b->alg) {
        return false;
    }
    return memcmp(a->u, b->u, sizeof(a->u[0]) * a->ncells) == 0 &&
           memcmp(a->x, b->x, sizeof(a->x[0]) * a->ncells) == 0;
}

/* ---- payloads -------------------------------------------------------------- */

static uint16_t per_chunk(uint8_t alg)
{
    unsigned rec = 2u + 2u * (unsigned)naux(alg);
    unsigned per = (VIGIL_GRID_PAYLOAD_MAX - VIGIL_GRID_CHUNK_HDR) / rec;
    return (uint16_t)(per > 255u ? 255u : per);
}

uint16_t vigil_grid_chunk_count(const struct vigil_grid *g)
{
    VIGIL_ASSERT(g != NULL);
    uint16_t per = per_chunk(g->alg);
    return (uint16_t)((g->ncells + per - 1u) / per);
}

static void put_header(const struct vigil_grid *g, uint8_t *buf)
{
    wr32(buf + VIGIL_GRID_AT_BUILD, VIGIL_BUILD_ID);
    buf[VIGIL_GRID_AT_ALG] = g->alg;
    buf[VIGIL_GRID_AT_W] = (uint8_t)g->w;
    buf[VIGIL_GRID_AT_H] = (uint8_t)g->h;
    buf[VIGIL_GRID_AT_ID] = g->id;
}

/* The build id first: it sits at byte 0 in every layout, so a payload of
 * another build is named as such, whatever its length, before any field is
 * read with our layout. */
static int check_build(const uint8_t *buf, size_t len)
{
    if (len < 4u) {
        return VIGIL_ERR_LENGTH;
    }
    return rd32(buf + VIGIL_GRID_AT_BUILD) == VIGIL_BUILD_ID ? VIGIL_OK
                                                             : VIGIL_ERR_MISMATCH;
}

static int check_header(const struct vigil_grid *g, const uint8_t *buf)
{
    if (buf[VIGIL_GRID_AT_ALG] != g->alg || buf[VIGIL_GRID_AT_W] != (uint8_t)g->w ||
        buf[VIGIL_GRID_AT_H] != (uint8_t)g->h) {
        return VIGIL_ERR_KIND;
    }
    if (buf[VIGIL_GRID_AT_ID] >= VIGIL_GRID_MAX_UAVS) {
        return VIGIL_ERR_ID;
    }
    return VIGIL_OK;
}

int vigil_grid_chunk_encode(const struct vigil_grid *g, uint16_t index,
                            uint8_t *buf, size_t cap)
{
    if (g == NULL || buf == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (index >= vigil_grid_chunk_count(g)) {
        return VIGIL_ERR_RANGE;
    }
    uint16_t per = per_chunk(g->alg);
    uint16_t first = (uint16_t)(index * per);
    uint16_t n = (uint16_t)(g->ncells - first < per ? g->ncells - first : per);
    int nx = naux(g->alg);
    size_t len = VIGIL_GRID_CHUNK_HDR + (size_t)n * (2u + 2u * (size_t)nx);
    if (cap < len) {
        return VIGIL_ERR_NOSPC;
    }
    put_header(g, buf);
    wr16(buf + VIGIL_GRID_HDR, first);
    buf[VIGIL_GRID_HDR + 2] = (uint8_t)n;
    uint8_t *q = buf + VIGIL_GRID_CHUNK_HDR;
    for (uint16_t i = 0u; i < n; i++) {
        uint16_t c = (uint16_t)(first + i);
        wr16(q, g->u[c]);
        q += 2;
        for (int k = 0; k < nx; k++) {
            wr16(q, g->x[c][k]);
            q += 2;
        }
    }
    return (int)len;
}

uint16_t vigil_grid_sync_next(struct vigil_grid *g)
{
    VIGIL_ASSERT(g != NULL);
    uint16_t n = vigil_grid_chunk_count(g);
    uint16_t i = (uint16_t)(g->sync_next % n);
    g->sync_next = (uint16_t)((i + 1u) % n);
    return i;
}

int vigil_grid_chunk_decode(struct vigil_grid *g, const uint8_t *buf, size_t len)
{
    return vigil_grid_chunk_merge(g, buf, len, NULL, NULL);
}

int vigil_grid_chunk_merge(struct vigil_grid *g, const uint8_t *buf, size_t len,
                           uint32_t *credit, uint32_t *clipped)
{
    if (g == NULL || buf == NULL) {
        return VIGIL_ERR_INVAL;
    }
    int rc = check_build(buf, len);
    if (rc != VIGIL_OK) {
        return rc;
    }
    if (len < VIGIL_GRID_CHUNK_HDR || len > VIGIL_GRID_PAYLOAD_MAX) {
        return VIGIL_ERR_LENGTH;
    }
    rc = check_header(g, buf);
    if (rc != VIGIL_OK) {
        return rc;
    }
    uint16_t first = rd16(buf + VIGIL_GRID_HDR);
    uint16_t n = buf[VIGIL_GRID_HDR + 2];
    int nx = naux(g->alg);
    size_t rec = 2u + 2u * (size_t)nx;
    if (len != VIGIL_GRID_CHUNK_HDR + (size_t)n * rec) {
        return VIGIL_ERR_LENGTH;
    }
    if ((uint32_t)first + n > g->ncells) {
        return VIGIL_ERR_RANGE;
    }
    const uint8_t *q = buf + VIGIL_GRID_CHUNK_HDR;
    for (uint16_t i = 0u; i < n; i++) {
        uint16_t c = (uint16_t)(first + i);
        for (int k = 0; k <= nx; k++) {
            uint16_t v = rd16(q + rec * i + 2u * (size_t)k);
            bool closed = k > 0 && nx == 4 &&
                          vigil_grid_neighbor(g, c, k - 1) == VIGIL_GRID_NONE;
            if (v != 0u && (blocked_bit(g, c) || closed)) {
                return VIGIL_ERR_RANGE;
            }
        }
    }
    int raised = 0;
    for (uint16_t i = 0u; i < n; i++) {
        uint16_t c = (uint16_t)(first + i);
        raised += merge_u(g, c, rd16(q), credit, clipped);
        q += 2;
        for (int k = 0; k < nx; k++) {
            raised += raise_x(g, c, k, rd16(q));
            q += 2;
        }
    }
    return raised;
}

int vigil_grid_intent_encode(const struct vigil_grid *g, uint8_t *buf, size_t cap)
{
    if (g == NULL || buf == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (cap < VIGIL_GRID_INTENT_LEN) {
        return VIGIL_ERR_NOSPC;
    }
    int nx = naux(g->alg);
    uint16_t aux = 0u;
    if (nx == 1) {
        aux = g->x[g->last_from][0];
    } else if (nx == 4 && g->last_dir < 4u) {
        aux = g->x[g->last_from][g->last_dir];
    }
    put_header(g, buf);
    uint8_t *q = buf + VIGIL_GRID_HDR;
    q[0] = g->phase;
    wr32(q + 1, g->moves + g->home_moves);
    wr16(q + 5, g->last_from);
    wr16(q + 7, g->cur);
    wr16(q + 9, g->u[g->cur]);
    q[11] = g->last_dir;
    wr16(q + 12, aux);
    wr16(q + 14, g->target);
    return (int)VIGIL_GRID_INTENT_LEN;
}

int vigil_grid_intent_decode(struct vigil_grid *g, const uint8_t *buf, size_t len)
{
    int rc = vigil_grid_intent_merge(g, buf, len, NULL, NULL);
    return rc < 0 ? rc : VIGIL_OK;
}

int vigil_grid_intent_merge(struct vigil_grid *g, const uint8_t *buf, size_t len,
                            uint32_t *credit, uint32_t *clipped)
{
    if (g == NULL || buf == NULL) {
        return VIGIL_ERR_INVAL;
    }
    int rc = check_build(buf, len);
    if (rc != VIGIL_OK) {
        return rc;
    }
    if (len != VIGIL_GRID_INTENT_LEN) {
        return VIGIL_ERR_LENGTH;
    }
    rc = check_header(g, buf);
    if (rc != VIGIL_OK) {
        return rc;
    }
    const uint8_t *q = buf + VIGIL_GRID_HDR;
    uint8_t phase = q[0];
    uint32_t step = rd32(q + 1);
    uint16_t from = rd16(q + 5), to = rd16(q + 7), uto = rd16(q + 9);
    uint8_t dir = q[11];
    uint16_t aux = rd16(q + 12), target = rd16(q + 14);
    int nx = naux(g->alg);
    if (phase > VIGIL_GRID_DONE || step == 0xFFFFFFFFu ||
        !vigil_grid_is_free(g, from) || !vigil_grid_is_free(g, to) ||
        (target != VIGIL_GRID_NONE && !vigil_grid_is_free(g, target))) {
        return VIGIL_ERR_RANGE;
    }
    if (dir == DIR_NONE ? to != from
                        : (dir > 3u || vigil_grid_neighbor(g, from, dir) != to)) {
        return VIGIL_ERR_RANGE;
    }
    if ((nx == 0 && aux != 0u) || (nx == 4 && dir == DIR_NONE && aux != 0u)) {
        return VIGIL_ERR_RANGE;
    }
    int raised = merge_u(g, to, uto, credit, clipped);
    if (nx == 1) {
        (void)raise_x(g, from, 0, aux);
    } else if (nx == 4 && dir != DIR_NONE) {
        (void)raise_x(g, from, dir, aux);
    }
    merge_peer(g, buf[VIGIL_GRID_AT_ID], step + 1u, to, target, phase);
    return raised;
}

unsigned vigil_grid_team(const struct vigil_grid *g)
{
    VIGIL_ASSERT(g != NULL);
    unsigned n = 1u;
    for (int j = 0; j < VIGIL_GRID_MAX_UAVS; j++) {
        n += j != (int)g->id && g->peer_step[j] != 0u;
    }
    return n;
}
