/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * firmware/plan/poly_tour.c - the polygon planner's routing, joins, tours and their
 * time cost.
 */
#include <math.h>
#include <stddef.h>
#include "vigil/err.h"
#include "plan_int.h"

/* ---- routing and tours ----------------------------------------------------- */

/* Room for add more vertices in the tour? 0, or VIGIL_ERR_LIMIT. */
int vigil_pl_room(struct vigil_poly_ws *ws, uint32_t add)
{
    if ((uint32_t)ws->n_t + add > VIGIL_POLY_MAX_PTS) {
        ws->why = "path longer than VIGIL_POLY_MAX_PTS vertices";
        return VIGIL_ERR_LIMIT;
    }
    return 0;
}

int vigil_pl_make_room(struct vigil_poly_ws *ws, uint16_t at, uint32_t add)
{
    int rc = vigil_pl_room(ws, add);
    for (uint16_t j = ws->n_t; rc == 0 && j > at; j--) {
        ws->t[j - 1u + add] = ws->t[j - 1u];
    }
    ws->n_t = (uint16_t)(ws->n_t + (rc == 0 ? add : 0u));
    return rc;
}

int vigil_pl_push(struct vigil_poly_ws *ws, struct vigil_pt p)
{
    if (ws->n_t > 0 && ws->t[ws->n_t - 1u].x == p.x && ws->t[ws->n_t - 1u].y == p.y) {
        return 0;
    }
    int rc = vigil_pl_room(ws, 1u);
    if (rc == 0) {
        ws->t[ws->n_t++] = p;
    }
    return rc;
}

/* Shortest route p -> q through the corner nodes (plan_route.c), the open
 * test answering the router's asks. */
int vigil_pl_poly_route(struct vigil_poly_ws *ws, struct vigil_pt p, struct vigil_pt q)
{
    struct vigil_route *r = &ws->rt;
    vigil_pl_route_begin(r, p, q);
    for (uint32_t k = 0; k < VIGIL_PL_ROUTE_ASKS(r->n) && vigil_pl_route_step(r); k++) {
        r->ok = vigil_pl_open(ws, r->a, r->b) ? 1u : 0u;
    }
    return vigil_pl_route_inner(r);
}

/* Fly from the tour's last point to q: straight when clear, else routed. */
int vigil_pl_join(struct vigil_poly_ws *ws, struct vigil_pt q)
{
    struct vigil_pt p = ws->t[ws->n_t - 1u];
    if (vigil_pl_open(ws, p, q)) {
        return vigil_pl_push(ws, q);
    }
    int k = vigil_pl_poly_route(ws, p, q);
    if (k < 0) {
        ws->why = "open space split by a passage narrower than 2 clearance";
        return VIGIL_ERR_INFEASIBLE;
    }
    if (vigil_pl_room(ws, (uint32_t)k + 1u) != 0) {
        return VIGIL_ERR_LIMIT;
    }
    uint16_t at = (uint16_t)(ws->n_t + (uint16_t)k);
    for (uint16_t i = ws->prv[ws->n_node + 1u]; i != ws->n_node && at > ws->n_t; i = ws->prv[i]) {
        ws->t[--at] = ws->node[i];
    }
    ws->n_t = (uint16_t)(ws->n_t + (uint16_t)k);
    return vigil_pl_push(ws, q);
}

/* End side (0: x0, 1: x1) of lane piece i. A piece laid across the sweep
 * (lane bit ACROSS) lies on the line x = -ln_y of the sweep frame, from
 * y = x0 to x1 (the frame turned by +90 degrees: x' = y, y' = -x). */
static struct vigil_pt lane_end(const struct vigil_poly_ws *ws, uint16_t i, int side)
{
    const struct vigil_poly_lane *l = &ws->ln[i];
    float u = side ? l->x1 : l->x0, v = ws->ln_y[l->lane & ~ACROSS];
    return (l->lane & ACROSS) ? vigil_pl_unrot(ws, -v, u) : vigil_pl_unrot(ws, u, v);
}


/* Take the folds out of tour ws->t (closed): where the path turns back
 * onto the line it came along (heading change within 3 degrees of 180:
 * |u x w| <= 0.05 (-u . w)), a UAV that aims past the vertex it reaches
 * would aim behind itself and stall (see spur()). After such a vertex v,
 * a point v' = v + w n is inserted, n normal to the incoming edge, on the
 * side the outgoing edge leans to, w = c / 4, c / 8, c / 16, c / 32, then
 * the same on the other side: the first with both new legs in F (narrow
 * dead ends need the small ones): two turns of about 90 degrees
 * instead. What the moved leg no longer covers, repair (step 4) adds. */
int vigil_pl_unfold(struct vigil_poly_ws *ws)
{
    for (uint16_t i = 0; i + 1u < ws->n_t; i++) {
        struct vigil_pt a = ws->t[i == 0 ? ws->n_t - 2u : i - 1u], v = ws->t[i], b = ws->t[i + 1u];
        float ux = v.x - a.x, uy = v.y - a.y, wx = b.x - v.x, wy = b.y - v.y;
        float cr = ux * wy - uy * wx, dt = ux * wx + uy * wy, ul = sqrtf(ux * ux + uy * uy);
        if (!(dt < 0.0f && fabsf(cr) <= -0.05f * dt) || !(ul > 0.0f)) {
            continue;
        }
        struct vigil_pt q = v;
        bool ok = false;
        for (uint16_t m = 0; m < 8u && !ok; m++) {
            float k = ws->c * 0.25f / (float)(1u << (m & 3u)) / ul;
            k = ((cr < 0.0f) != (m >= 4u)) ? -k : k; /* n = (-uy, ux) / ul */
            q.x = v.x - k * uy;
            q.y = v.y + k * ux;
            ok = vigil_pl_open(ws, v, q) && vigil_pl_open(ws, q, b);
        }
        if (!ok) {
            continue; /* left as it is: test_poly's contract check finds it */
        }
        if (vigil_pl_make_room(ws, (uint16_t)(i + 1u), 1u) != 0) {
            return VIGIL_ERR_LIMIT;
        }
        ws->t[i + 1u] = q;
    }
    return 0;
}

/* Fly closed-loop cell c (cell_loop) around from lane end q0 (q0 = 2 j +
 * (side ^ (j & 1)), lane j of its chain) back to it: lanes, links and the
 * way home. Returns 0, 1 when its first point cannot be reached, or a
 * code. */
static int loop(struct vigil_poly_ws *ws, uint16_t c, uint16_t q0)
{
    uint16_t n2 = 0, f = ws->cell_first[c], i = f;
    for (uint16_t g = 0; g < VIGIL_POLY_MAX_LANES && i != NONE; g++) {
        n2 = (uint16_t)(n2 + 2u);
        i = ws->ln[i].next;
    }
    i = f;
    for (uint16_t g = 0; g < q0 / 2u && ws->ln[i].next != NONE; g++) {
        i = ws->ln[i].next;
    }
    for (uint16_t k = 0; k <= n2; k++) {
        uint16_t q = (uint16_t)((q0 + k) % n2);
        if (k > 0u && (q & 1u) == 0u) {
            i = q == 0u ? f : ws->ln[i].next;
        }
        struct vigil_pt a = lane_end(ws, i, (int)((q ^ (q >> 1)) & 1u));
        /* a lane (into an odd q) is in F; a link or the way home is joined */
        int rc = ws->n_t == 0u || (k > 0u && (q & 1u)) ? vigil_pl_push(ws, a)
                                                        : vigil_pl_join(ws, a);
        if (rc != 0) {
            return rc == VIGIL_ERR_INFEASIBLE && k == 0u ? 1 : rc;
        }
    }
    return 0;
}

/* One candidate tour of the current sweep from start cell s0: each cell
 * flown back and forth from the nearest of its four corner lane ends, or,
 * a closed loop (cell_loop), around from its nearest lane end (loop()). */
int vigil_pl_sweep_tour(struct vigil_poly_ws *ws, uint16_t s0)
{
    ws->n_t = 0;
    for (uint16_t c = 0; c < ws->n_cell; c++) {
        ws->cell_done[c] = 0;
    }
    uint16_t cell = s0, q0 = 0;
    int from_tail = 0, side = 0;
    for (uint16_t step = 0; step < ws->n_cell; step++) {
        if (step > 0) { /* the nearest open cell, at its nearest corner */
            struct vigil_pt p = ws->t[ws->n_t - 1u];
            float best = INFINITY;
            cell = NONE;
            for (uint16_t c = 0; c < ws->n_cell; c++) {
                if (ws->cell_done[c]) {
                    continue;
                }
                /* a loop: every lane end, e = 2 j + (side ^ (j & 1)) */
                bool lp = VIGIL_POLY_PER_CELL && ws->cell_loop[c];
                uint16_t i = ws->cell_first[c];
                for (uint16_t e = 0; e < (lp ? 2u * VIGIL_POLY_MAX_LANES : 4u); e++) {
                    int sd = lp ? (int)((e ^ (e >> 1)) & 1u) : (int)(e & 1u);
                    if (!lp) {
                        i = (e >> 1) ? ws->cell_last[c] : ws->cell_first[c];
                    } else if (e > 0u && (e & 1u) == 0u && (i = ws->ln[i].next) == NONE) {
                        break;
                    }
                    struct vigil_pt q = lane_end(ws, i, sd);
                    float d2 = vigil_geom_dist2(q, p);
                    if (d2 < best) {
                        best = d2;
                        cell = c;
                        from_tail = e >> 1;
                        side = sd;
                        q0 = e;
                    }
                }
            }
            if (cell == NONE) {
                break;
            }
        }
        ws->cell_done[cell] = 1;
        if (VIGIL_POLY_PER_CELL && ws->cell_loop[cell]) {
            int rc = loop(ws, cell, q0);
            if (rc == 1) {
                ws->cell_done[cell] = 2; /* not reachable from here */
            } else if (rc != 0) {
                return rc;
            }
            continue;
        }
        uint16_t i = from_tail ? ws->cell_last[cell] : ws->cell_first[cell];
        for (uint16_t g = 0; g < VIGIL_POLY_MAX_LANES && i != NONE; g++) {
            struct vigil_pt a = lane_end(ws, i, side), b = lane_end(ws, i, !side);
            int rc = ws->n_t == 0 ? vigil_pl_push(ws, a) : vigil_pl_join(ws, a);
            if (rc == VIGIL_ERR_INFEASIBLE && g == 0) {
                ws->cell_done[cell] = 2; /* not reachable from here */
                break;
            }
            if (rc != 0) {
                return rc;
            }
            rc = vigil_pl_push(ws, b);
            if (rc != 0) {
                return rc;
            }
            side = !side;
            i = from_tail ? ws->ln[i].prev : ws->ln[i].next;
        }
    }
    for (uint16_t c = 0; c < ws->n_cell; c++) {
        if (ws->cell_done[c] != 1) {
            ws->why = "open space split by a passage narrower than 2 clearance";
            return VIGIL_ERR_INFEASIBLE;
        }
    }
    if (ws->n_t < 2u) {
        ws->why = "no lane: no point of the area is clearance from every edge";
        return VIGIL_ERR_INFEASIBLE;
    }
    int rc = vigil_pl_join(ws, ws->t[0]);
    if (rc == 0 && ws->n_t < 3u) { /* one lane: out and back (unfolded) */
        rc = vigil_pl_push(ws, ws->t[0]);
    }
    return rc != 0 ? rc : vigil_pl_unfold(ws);
}

/* Is v a turn of a -> v -> b (heading change over 0.01 rad)? 1 or 0. */
uint16_t vigil_pl_turn_at(struct vigil_pt a, struct vigil_pt v, struct vigil_pt b)
{
    float ex = v.x - a.x, ey = v.y - a.y, fx = b.x - v.x, fy = b.y - v.y;
    float cr = ex * fy - ey * fx, dt = ex * fx + ey * fy;
    return (dt <= 0.0f || fabsf(cr) > TURN_TAN * dt) ? 1u : 0u;
}

float vigil_pl_measure(const struct vigil_poly_ws *ws, const struct vigil_pt *t, uint16_t n,
                       float *len, uint16_t *turns)
{
    float l = 0.0f;
    uint16_t k = 0;
    for (uint16_t i = 0; i + 1u < n; i++) {
        l += vigil_geom_dist(t[i + 1u], t[i]);
        k = (uint16_t)(k + vigil_pl_turn_at(t[i == 0 ? n - 2u : i - 1u], t[i], t[i + 1u]));
    }
    *len = l;
    *turns = k;
    return l / ws->spd + ws->tk * (float)k; /* T = L / v + k x turns */
}
