/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * firmware/plan/plan_route.c - the planner's one router: the shortest route
 * between two points among the obstacles, through the corner nodes a
 * planner places around them (at its clearance), over the visibility it
 * built between those nodes. Every connector, way home and repair of both
 * methods goes through it.
 *
 * The router knows no obstacle: when it needs to know whether a segment is
 * open (an edge from or to one of the query's ends) it stops and asks, and
 * the planner answers with its own free-space test (vigil_pl_route_run).
 * So the search is one loop for both planners, with no indirect call.
 *
 * A* with the straight distance to q as the estimate: it never
 * overestimates and obeys the triangle inequality, so the first time q is
 * taken its route is shortest. The edges from p are checked only when
 * their far node is taken (seen = 2 until then): one that is blocked gives
 * that node the best distance over the nodes already taken instead, as
 * Dijkstra would have.
 */
#include <math.h>
#include <stddef.h>
#include "plan_int.h"

enum { RT_SELECT, RT_FROM_P, RT_RELAX, RT_EDGE, RT_DONE };

void vigil_pl_route_begin(struct vigil_route *r, struct vigil_pt p, struct vigil_pt q)
{
    uint16_t nn = r->n, src = nn, dst = (uint16_t)(nn + 1u);
    r->node[src] = p;
    r->node[dst] = q;
    for (uint16_t i = 0; i < nn + 2u; i++) {
        r->dist[i] = INFINITY;
        r->prv[i] = NONE;
        r->seen[i] = 0;
        r->hq[i] = vigil_geom_dist(r->node[i], q);
    }
    r->dist[src] = 0.0f;
    r->it = 0;
    r->state = RT_SELECT;
    r->found = 0;
}

static bool sees(const struct vigil_route *r, uint16_t u, uint16_t w)
{
    return (((unsigned)r->vis[(uint32_t)u * r->stride + (w >> 3)] >> (w & 7u)) & 1u) != 0u;
}

/* The node of least f = dist + estimate not yet taken, NONE if none. */
static uint16_t select_node(const struct vigil_route *r)
{
    uint16_t u = NONE;
    float best = INFINITY;
    for (uint16_t i = 0; i < r->n + 2u; i++) {
        float f = r->dist[i] + r->hq[i];
        if (r->seen[i] != 1u && f < best) {
            best = f;
            u = i;
        }
    }
    return u;
}

/* Node u's edge from p is blocked: its best distance over the nodes taken. */
static void reach_other_way(struct vigil_route *r, uint16_t u)
{
    r->dist[u] = INFINITY;
    r->prv[u] = NONE;
    for (uint16_t v = 0; v < r->n; v++) {
        float dv = r->dist[v] + vigil_geom_dist(r->node[v], r->node[u]);
        if (r->seen[v] == 1u && dv < r->dist[u] && sees(r, v, u)) {
            r->dist[u] = dv;
            r->prv[u] = v;
        }
    }
}

/* Relax u's edges from r->w on; true when edge u-w needs asking. */
static bool relax(struct vigil_route *r)
{
    uint16_t nn = r->n, u = r->u, src = nn, dst = (uint16_t)(nn + 1u);
    for (; r->w < nn + 2u; r->w++) {
        uint16_t w = r->w;
        if (r->seen[w] == 1u || w == u) {
            continue;
        }
        float dw = r->dist[u] + vigil_geom_dist(r->node[w], r->node[u]);
        if (!(dw < r->dist[w]) || !(dw + r->hq[w] < r->dist[dst])) {
            continue; /* no shorter, or cannot beat the best route to q */
        }
        if (u < nn && w < nn) {
            if (sees(r, u, w)) {
                r->dist[w] = dw;
                r->prv[w] = u;
                r->seen[w] = 0;
            }
        } else if (u == src && w < nn) {
            r->dist[w] = dw; /* checked when w is taken */
            r->prv[w] = u;
            r->seen[w] = 2u;
        } else {
            r->a = r->node[u];
            r->b = r->node[w];
            return true;
        }
    }
    return false;
}

bool vigil_pl_route_step(struct vigil_route *r)
{
    uint16_t nn = r->n, dst = (uint16_t)(nn + 1u);
    /* one state change per pass: 2 (n + 2) selections, each with at most
       2 (n + 2) + 3 changes */
    uint32_t cap = 4u * ((uint32_t)nn + 2u) * ((uint32_t)nn + 4u);
    for (uint32_t k = 0; k < cap; k++) {
        switch (r->state) {
        case RT_SELECT:
            if (r->it >= 2u * (nn + 2u)) {
                r->state = RT_DONE;
                break;
            }
            r->it++;
            r->u = select_node(r);
            if (r->u == NONE) {
                r->state = RT_DONE;
            } else if (r->seen[r->u] == 2u) { /* its edge from p, unchecked so far */
                r->seen[r->u] = 0;
                r->a = r->node[nn];
                r->b = r->node[r->u];
                r->state = RT_FROM_P;
                return true;
            } else {
                r->state = RT_RELAX;
                r->w = 0;
                if (r->u == dst) {
                    r->state = RT_DONE;
                } else {
                    r->seen[r->u] = 1;
                }
            }
            break;
        case RT_FROM_P:
            if (!r->ok) {
                reach_other_way(r, r->u);
                r->state = RT_SELECT;
            } else if (r->u == dst) {
                r->state = RT_DONE;
            } else {
                r->seen[r->u] = 1;
                r->w = 0;
                r->state = RT_RELAX;
            }
            break;
        case RT_RELAX:
            if (relax(r)) {
                r->state = RT_EDGE;
                return true;
            }
            r->state = RT_SELECT;
            break;
        case RT_EDGE:
            if (r->ok) {
                r->dist[r->w] = r->dist[r->u] + vigil_geom_dist(r->node[r->w], r->node[r->u]);
                r->prv[r->w] = r->u;
                r->seen[r->w] = 0;
            }
            r->w++;
            r->state = RT_RELAX;
            break;
        default:
            r->found = (r->dist[dst] < INFINITY && r->seen[dst] != 2u) ? 1u : 0u;
            return false;
        }
    }
    r->state = RT_DONE;
    r->found = 0;
    return false;
}

int vigil_pl_route_inner(const struct vigil_route *r)
{
    if (!r->found) {
        return -1;
    }
    int k = 0;
    uint16_t src = r->n;
    for (uint16_t i = r->prv[src + 1u]; i != src && i != NONE && k <= (int)r->n; i = r->prv[i]) {
        k++;
    }
    return k;
}
