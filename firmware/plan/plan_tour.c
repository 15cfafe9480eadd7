/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Coverage planner, part 4 of 5: tours, routing around obstacles,
 * joins (connectors and splices) and finishing.
 */
#include <math.h>
#include <stddef.h>
#include <string.h>
#include "vigil/plan.h"
#include "vigil/err.h"
#include "plan_int.h"

/* shortcut passes over the finished tour */
#define SHORTCUT_PASSES 8u

/* ---- tours ------------------------------------------------------------------- */

struct tour {
    struct vigil_pt *v;
    uint8_t *l;
    uint32_t n;
    bool over;
};

static struct tour tour_of(struct vigil_rect_ws *ws, unsigned which)
{
    struct tour t;
    t.v = ws->t[which];
    t.l = ws->tl[which];
    t.n = ws->n_t[which];
    t.over = false;
    return t;
}

/* Append vertex p whose outgoing edge has lane flag f; a repeat of the last
 * vertex replaces the flag (the zero-length edge disappears). */
static void tour_push(struct tour *t, struct vigil_pt p, uint8_t f)
{
    if (t->n > 0u && same_pt(t->v[t->n - 1u], p)) {
        t->l[t->n - 1u] = f;
        return;
    }
    if (t->n >= TOUR_CAP) {
        t->over = true;
        return;
    }
    t->v[t->n] = p;
    t->l[t->n] = f;
    t->n++;
}

static void tour_close(struct tour *t)
{
    while (t->n > 1u && same_pt(t->v[t->n - 1u], t->v[0])) {
        t->n--;
    }
}

static float tour_len(const struct vigil_pt *v, uint32_t n)
{
    float l = 0.0f;
    for (uint32_t i = 0; i < n; i++) {
        l += vigil_geom_dist(v[i], v[(i + 1u) % n]);
    }
    return l;
}

static int tour_commit(struct vigil_rect_ws *ws, struct tour *t)
{
    if (t->over) {
        return vigil_pl_fail(ws, VIGIL_ERR_LIMIT, "path needs more than VIGIL_PATH_MAX_PTS vertices");
    }
    tour_close(t);
    ws->cur ^= 1u;
    ws->n_t[ws->cur] = (uint16_t)t->n;
    return VIGIL_OK;
}

/* ---- routing around obstacles -------------------------------------------------- */

void vigil_pl_build_nodes(struct vigil_rect_ws *ws)
{
    float d = 4.0f * ws->tol;
    ws->n_node = 0u;
    for (uint32_t i = 0; i < ws->n_real; i++) {
        for (unsigned k = 0; k < 4u; k++) {
            const struct vigil_rect *o = &ws->ob[i];
            struct vigil_pt p = pt((k & 1u) ? o->x1 + d : o->x0 - d,
                                   (k & 2u) ? o->y1 + d : o->y0 - d);
            bool ok = vigil_geom_in_box(&ws->area, 0.0f, p);
            for (uint32_t j = 0; ok && j < ws->n_ob; j++) {
                ok = !vigil_geom_seg_box(&ws->ob[j], -0.5f * d, p, p);
            }
            if (ok) {
                ws->node[ws->n_node++] = p;
            }
        }
    }
    memset(ws->vis, 0, sizeof ws->vis);
    for (uint32_t i = 0; i < ws->n_node; i++) {
        for (uint32_t j = i + 1u; j < ws->n_node; j++) {
            if (vigil_pl_ws_free(ws, ws->node[i], ws->node[j])) {
                ws->vis[i][j >> 3] |= (uint8_t)(1u << (j & 7u));
                ws->vis[j][i >> 3] |= (uint8_t)(1u << (i & 7u));
            }
        }
    }
    VIGIL_PL_ROUTE_INIT(&ws->rt, ws, ws->n_node);
}

/* Shortest route p -> q through obstacle corners (plan_route.c), the
 * free-space test answering the router's asks; fills ws->route with the
 * inner corners. Returns the route's length, INFINITY if there is none. */
static float route(struct vigil_rect_ws *ws, struct vigil_pt p, struct vigil_pt q)
{
    struct vigil_route *r = &ws->rt;
    vigil_pl_route_begin(r, p, q);
    for (uint32_t k = 0; k < VIGIL_PL_ROUTE_ASKS(r->n) && vigil_pl_route_step(r); k++) {
        r->ok = vigil_pl_ws_free(ws, r->a, r->b) ? 1u : 0u;
    }
    int n = vigil_pl_route_inner(r);
    ws->n_route = 0u;
    if (n < 0) {
        return INFINITY;
    }
    uint16_t at = (uint16_t)n;
    for (uint16_t v = ws->prv[r->n + 1u]; v != r->n && v != NONE && at > 0u; v = ws->prv[v]) {
        ws->route[--at] = ws->node[v];
    }
    ws->n_route = (uint16_t)n;
    return ws->dist[r->n + 1u];
}

/* ---- join ------------------------------------------------------------------- */

struct link {
    uint32_t i, j;        /* edge of the tour, edge of the loop          */
    struct vigil_pt p, q; /* connector ends (doubled join)               */
    bool routed;          /* connector follows ws->route                 */
    bool splice;          /* splice instead of a connector               */
    bool reverse;         /* splice: walk the loop backwards             */
    float cost;           /* added length                                */
};

/* Cheapest connector between the tour and ws->lv, flown out and back. */
static int best_connector(struct vigil_rect_ws *ws, const struct tour *a,
                          struct link *lk)
{
    const struct vigil_pt *lv = ws->lv;
    uint32_t nb = ws->n_lv;
    struct vigil_pt blo = lv[0], bhi = lv[0];
    for (uint32_t j = 1; j < nb; j++) {
        blo = pt(mn(blo.x, lv[j].x), mn(blo.y, lv[j].y));
        bhi = pt(mx(bhi.x, lv[j].x), mx(bhi.y, lv[j].y));
    }
    float best = INFINITY;
    for (uint32_t i = 0; i < a->n; i++) {
        struct vigil_pt a0 = a->v[i], a1 = a->v[(i + 1u) % a->n];
        if (vigil_geom_seg_gap2(a0, a1, blo, bhi) >= best * best) {
            continue;
        }
        for (uint32_t j = 0; j < nb; j++) {
            struct vigil_pt p, q;
            if (vigil_geom_seg_gap2(a0, a1, lv[j], lv[(j + 1u) % nb]) >= best * best) {
                continue;
            }
            float d = vigil_geom_seg_near(a0, a1, lv[j], lv[(j + 1u) % nb], &p, &q);
            if (d < best) {
                best = d;
                lk->i = i;
                lk->j = j;
                lk->p = p;
                lk->q = q;
            }
        }
    }
    lk->splice = false;
    lk->routed = false;
    lk->cost = 2.0f * best;
    if (vigil_pl_ws_free(ws, lk->p, lk->q)) {
        return VIGIL_OK;
    }
    float r = route(ws, lk->p, lk->q);
    lk->routed = r < INFINITY;
    lk->cost = 2.0f * r;
    /* a farther pair may see each other directly and be cheaper */
    for (uint32_t i = 0; i < a->n; i++) {
        struct vigil_pt a0 = a->v[i], a1 = a->v[(i + 1u) % a->n];
        for (uint32_t j = 0; j < nb; j++) {
            struct vigil_pt p, q;
            if (4.0f * vigil_geom_seg_gap2(a0, a1, lv[j], lv[(j + 1u) % nb]) >=
                lk->cost * lk->cost) {
                continue;
            }
            float d = vigil_geom_seg_near(a0, a1, lv[j], lv[(j + 1u) % nb], &p, &q);
            if (2.0f * d < lk->cost && vigil_pl_ws_free(ws, p, q)) {
                lk->cost = 2.0f * d;
                lk->i = i;
                lk->j = j;
                lk->p = p;
                lk->q = q;
                lk->routed = false;
            }
        }
    }
    if (!(lk->cost < INFINITY)) {
        return vigil_pl_fail(ws, VIGIL_ERR_INFEASIBLE,
                             ws->clr > 0.0f ? "the open space is not connected with this "
                                              "clearance (passages narrower than 2 x "
                                              "clearance are not flown)"
                                            : "the open space between the obstacles is not "
                                              "connected");
    }
    return VIGIL_OK;
}

/* Cheaper than lk: remove one non-lane edge of the tour and one of the
 * loop and close the two cycles with two free edges. */
static void best_splice(const struct vigil_rect_ws *ws, const struct tour *a,
                        struct link *lk)
{
    const struct vigil_pt *lv = ws->lv;
    uint32_t nb = ws->n_lv;
    struct vigil_pt blo = lv[0], bhi = lv[0];
    float bmax = 0.0f;
    for (uint32_t j = 0; j < nb; j++) {
        blo = pt(mn(blo.x, lv[j].x), mn(blo.y, lv[j].y));
        bhi = pt(mx(bhi.x, lv[j].x), mx(bhi.y, lv[j].y));
        bmax = mx(bmax, vigil_geom_dist(lv[j], lv[(j + 1u) % nb]));
    }
    for (uint32_t i = 0; i < a->n; i++) {
        if (a->l[i]) {
            continue;
        }
        struct vigil_pt a0 = a->v[i], a1 = a->v[(i + 1u) % a->n];
        float da = vigil_geom_dist(a0, a1);
        float reach = lk->cost + da + bmax;
        if (reach <= 0.0f || 4.0f * vigil_geom_seg_gap2(a0, a1, blo, bhi) >= reach * reach) {
            continue; /* no edge of the loop is near enough to pay off */
        }
        for (uint32_t j = 0; j < nb; j++) {
            if (ws->ll[j]) {
                continue;
            }
            struct vigil_pt b0 = lv[j], b1 = lv[(j + 1u) % nb];
            float g2 = vigil_geom_seg_gap2(a0, a1, b0, b1);
            float bound = lk->cost + da + vigil_geom_dist(b0, b1);
            if (bound <= 0.0f || 4.0f * g2 >= bound * bound) {
                continue; /* both new edges span at least the box gap */
            }
            float base = da + vigil_geom_dist(b0, b1);
            float c1 = vigil_geom_dist(a0, b1) + vigil_geom_dist(b0, a1) - base;
            float c2 = vigil_geom_dist(a0, b0) + vigil_geom_dist(b1, a1) - base;
            if (c1 < lk->cost && vigil_pl_ws_free(ws, a0, b1) && vigil_pl_ws_free(ws, b0, a1)) {
                lk->cost = c1;
                lk->i = i;
                lk->j = j;
                lk->splice = true;
                lk->reverse = false;
            }
            if (c2 < lk->cost && vigil_pl_ws_free(ws, a0, b0) && vigil_pl_ws_free(ws, b1, a1)) {
                lk->cost = c2;
                lk->i = i;
                lk->j = j;
                lk->splice = true;
                lk->reverse = true;
            }
        }
    }
}

static int apply_link(struct vigil_rect_ws *ws, const struct link *lk)
{
    struct tour a = tour_of(ws, ws->cur);
    struct tour t = tour_of(ws, ws->cur ^ 1u);
    const struct vigil_pt *lv = ws->lv;
    const uint8_t *ll = ws->ll;
    uint32_t nb = ws->n_lv;
    t.n = 0u;
    for (uint32_t k = 0; k <= lk->i; k++) {
        tour_push(&t, a.v[k], a.l[k]);
    }
    if (lk->splice && !lk->reverse) {
        t.l[t.n - 1u] = 0u;
        for (uint32_t m = 1; m <= nb; m++) {
            uint32_t k = (lk->j + m) % nb;
            tour_push(&t, lv[k], m == nb ? 0u : ll[k]);
        }
    } else if (lk->splice) {
        t.l[t.n - 1u] = 0u;
        for (uint32_t m = 0; m < nb; m++) {
            uint32_t k = (lk->j + nb - m) % nb;
            tour_push(&t, lv[k], m + 1u == nb ? 0u : ll[(k + nb - 1u) % nb]);
        }
    } else {
        uint32_t nr = lk->routed ? ws->n_route : 0u;
        tour_push(&t, lk->p, 0u);
        for (uint32_t k = 0; k < nr; k++) {
            tour_push(&t, ws->route[k], 0u);
        }
        tour_push(&t, lk->q, ll[lk->j]);
        for (uint32_t m = 1; m <= nb; m++) {
            uint32_t k = (lk->j + m) % nb;
            tour_push(&t, lv[k], ll[k]);
        }
        tour_push(&t, lk->q, 0u);
        for (uint32_t k = nr; k > 0u; k--) {
            tour_push(&t, ws->route[k - 1u], 0u);
        }
        tour_push(&t, lk->p, a.l[lk->i]);
    }
    for (uint32_t k = lk->i + 1u; k < a.n; k++) {
        tour_push(&t, a.v[k], a.l[k]);
    }
    return tour_commit(ws, &t);
}

/* Join ws->lv into the current tour. */
static int join(struct vigil_rect_ws *ws, bool improved)
{
    struct tour a = tour_of(ws, ws->cur);
    struct link lk;
    int rc = best_connector(ws, &a, &lk);
    if (improved) {
        struct link sp = lk;
        best_splice(ws, &a, &sp);
        if (sp.splice) {
            lk = sp;
        }
    }
    if (rc != VIGIL_OK && !lk.splice) {
        return rc;
    }
    return apply_link(ws, &lk);
}

static int start_tour(struct vigil_rect_ws *ws)
{
    struct tour t = tour_of(ws, ws->cur ^ 1u);
    t.n = 0u;
    for (uint32_t k = 0; k < ws->n_lv; k++) {
        tour_push(&t, ws->lv[k], ws->ll[k]);
    }
    return tour_commit(ws, &t);
}

/* Join every cell's loop into one tour: in the paper's order (Algorithm 3,
 * last cell first) or nearest cell first. */
static int build_tour(struct vigil_rect_ws *ws, bool improved)
{
    uint32_t nc = ws->n_cell, todo = 0;
    uint32_t first = improved ? 0u : nc - 1u;
    for (uint32_t k = 0; k < nc; k++) {
        ws->cell_done[k] = ws->cell_abs[k] == 1u ? 1u : 0u;
        ws->cell_gap[k] = INFINITY;
        todo += ws->cell_done[k] ? 0u : 1u;
    }
    while (first + 1u < nc && ws->cell_done[first]) {
        first++; /* the first cell with a loop of its own */
    }
    int rc = vigil_pl_cell_loop(ws, first);
    if (rc == VIGIL_OK) {
        rc = start_tour(ws);
    }
    ws->cell_done[first] = 1u;
    uint32_t last = first;
    for (uint32_t step = 1; rc == VIGIL_OK && step < todo; step++) {
        uint32_t next;
        if (improved) {
            next = nc;
            float best = INFINITY;
            for (uint32_t k = 0; k < nc; k++) {
                if (ws->cell_done[k]) {
                    continue;
                }
                ws->cell_gap[k] = mn(ws->cell_gap[k],
                                        sqrtf(vigil_geom_box_gap2(&ws->cell[k], &ws->cell[last])));
                if (ws->cell_gap[k] < best || next == nc) {
                    best = ws->cell_gap[k];
                    next = k;
                }
            }
        } else {
            next = nc - 1u - step;
        }
        ws->cell_done[next] = 1u;
        last = next;
        rc = vigil_pl_cell_loop(ws, next);
        if (rc == VIGIL_OK) {
            rc = join(ws, improved);
        }
    }
    return rc;
}

/* ---- finishing ---------------------------------------------------------------- */

static void tour_remove(struct tour *t, uint32_t i)
{
    memmove(&t->v[i], &t->v[i + 1u], (t->n - i - 1u) * sizeof t->v[0]);
    memmove(&t->l[i], &t->l[i + 1u], (t->n - i - 1u) * sizeof t->l[0]);
    t->n--;
}

/* Drop vertices that change nothing: repeats, and straight-through points
 * between edges of the same kind. Geometry and coverage are unchanged. */
static void tour_tidy(struct tour *t)
{
    uint32_t i = 0, guard = 0;
    while (i < t->n && t->n > 2u && guard++ < 4u * NPTS) {
        uint32_t ip = (i + t->n - 1u) % t->n, in = (i + 1u) % t->n;
        struct vigil_pt a = t->v[ip], b = t->v[i], c = t->v[in];
        if (same_pt(a, b)) {
            t->l[ip] = t->l[i];
            tour_remove(t, i);
            continue;
        }
        float cr = vigil_geom_orient(a, b, c);
        float dt = (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y);
        if (t->l[ip] == t->l[i] && dt > 0.0f &&
            fabsf(cr) <= 1e-6f * vigil_geom_dist(a, b) * vigil_geom_dist(b, c)) {
            tour_remove(t, i);
            continue;
        }
        i++;
    }
}

/* Cut corners made of two non-lane edges when the shortcut is free. */
static void tour_shortcut(const struct vigil_rect_ws *ws, struct tour *t)
{
    for (uint32_t pass = 0; pass < SHORTCUT_PASSES; pass++) {
        bool changed = false;
        uint32_t i = 0;
        while (i < t->n && t->n > 3u) {
            uint32_t ip = (i + t->n - 1u) % t->n, in = (i + 1u) % t->n;
            if (!t->l[ip] && !t->l[i] && vigil_pl_ws_free(ws, t->v[ip], t->v[in])) {
                tour_remove(t, i);
                changed = true;
                continue;
            }
            i++;
        }
        tour_tidy(t);
        if (!changed) {
            break;
        }
    }
}

uint32_t vigil_pl_count_turns(const struct vigil_pt *v, uint32_t n)
{
    uint32_t turns = 0;
    for (uint32_t i = 0; i < n; i++) {
        struct vigil_pt a = v[(i + n - 1u) % n], b = v[i], c = v[(i + 1u) % n];
        float cr = vigil_geom_orient(a, b, c);
        float dt = (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y);
        if (!(dt > 0.0f) || fabsf(cr) > 1e-6f * vigil_geom_dist(a, b) * vigil_geom_dist(b, c)) {
            turns++;
        }
    }
    return turns;
}


int vigil_pl_tour(struct vigil_rect_ws *ws, bool improved, struct vigil_pt **v,
                  uint32_t *n, float *len)
{
    int rc = build_tour(ws, improved);
    if (rc != VIGIL_OK) {
        return rc;
    }
    struct tour t = tour_of(ws, ws->cur);
    if (improved) {
        tour_shortcut(ws, &t);
    }
    tour_tidy(&t);
    *v = t.v;
    *n = t.n;
    *len = tour_len(t.v, t.n);
    return VIGIL_OK;
}
