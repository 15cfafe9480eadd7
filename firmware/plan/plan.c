/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Coverage planner, part 5 of 5: the API and the loop over candidate
 * plans (docs/design/plan.md holds the reconstruction of Algorithm 3 and
 * eqs. 3, 16, 17; firmware/plan/plan_int.h lists the parts).
 */
#include <math.h>
#include <stddef.h>
#include <string.h>
#include "vigil/plan.h"
#include "vigil/err.h"
#include "plan_int.h"

/* ---- public helpers ---------------------------------------------------------- */

float vigil_plan_lopt(float a_free, float c)
{
    return c > 0.0f ? a_free / (2.0f * c) : 0.0f;
}

float vigil_plan_quality(float a_free, float c, float length)
{
    return length > 0.0f ? vigil_plan_lopt(a_free, c) / length : 0.0f;
}

const char *vigil_plan_why(const struct vigil_plan_ws *ws)
{
    if (ws == NULL || ws->why == NULL) {
        return "no plan";
    }
    return ws->why;
}

uint16_t vigil_plan_cells(const struct vigil_plan_ws *ws,
                          const struct vigil_rect **cells)
{
    *cells = ws->best_cell;
    return ws->n_best_cell;
}

/* ---- planning ------------------------------------------------------------------ */

/* The shortest closed tour so far goes straight to the caller's path: once
 * one candidate has succeeded the plan as a whole succeeds, so *out is still
 * untouched whenever vigil_plan() fails. v has room for the closing vertex. */
static int keep_best(struct vigil_plan_ws *ws, struct vigil_pt *v, uint32_t n,
                     float len, struct vigil_path *out)
{
    v[n] = v[0];
    int rc = vigil_path_init(out, v, (uint16_t)(n + 1u));
    if (rc != VIGIL_OK) {
        return vigil_pl_fail(ws, rc, "path could not be stored");
    }
    ws->best_len = len;
    ws->n_best = (uint16_t)(n + 1u);
    ws->best_turns = (uint16_t)vigil_pl_count_turns(v, n);
    ws->n_best_cell = ws->n_cell;
    memcpy(ws->best_cell, ws->cell, ws->n_cell * sizeof ws->cell[0]);
    return VIGIL_OK;
}

/* Plan one candidate and keep it if it is the shortest so far. */
static int candidate(struct vigil_plan_ws *ws, unsigned dec, bool improved,
                     unsigned inset, struct vigil_path *out)
{
    ws->inset = (uint8_t)inset;
    int rc = vigil_pl_cells(ws, dec, improved);
    if (rc != VIGIL_OK) {
        return rc;
    }
    struct vigil_pt *v;
    uint32_t n;
    float len;
    rc = vigil_pl_tour(ws, improved, &v, &n, &len);
    if (rc != VIGIL_OK) {
        return rc;
    }
    if (len < ws->best_len) {
        return keep_best(ws, v, n, len, out);
    }
    return VIGIL_OK;
}

static int plan_perimeter(struct vigil_plan_ws *ws, struct vigil_path *out)
{
    const struct vigil_rect *r = &ws->area;
    struct vigil_pt *v = ws->lv;
    v[0] = pt(r->x0, r->y0);
    v[1] = pt(r->x1, r->y0);
    v[2] = pt(r->x1, r->y1);
    v[3] = pt(r->x0, r->y1);
    for (uint32_t i = 0; i < 4u; i++) {
        if (!vigil_pl_ws_free(ws, v[i], v[(i + 1u) % 4u])) {
            return vigil_pl_fail(ws, VIGIL_ERR_INFEASIBLE, "an obstacle blocks the perimeter");
        }
    }
    float len = 0.0f;
    for (uint32_t i = 0; i < 4u; i++) {
        len += vigil_geom_dist(v[i], v[(i + 1u) % 4u]);
    }
    ws->n_cell = 1u;
    ws->cell[0] = *r;
    return keep_best(ws, v, 4u, len, out);
}

int vigil_plan(const struct vigil_plan_cfg *cfg, struct vigil_plan_ws *ws,
               struct vigil_path *out, struct vigil_plan_stats *stats)
{
    if (ws == NULL) {
        return VIGIL_ERR_INVAL;
    }
    ws->n_best_cell = 0u;
    if (cfg == NULL || out == NULL) {
        return vigil_pl_fail(ws, VIGIL_ERR_INVAL, "NULL argument");
    }
    int rc = vigil_pl_prepare(cfg, ws);
    if (rc != VIGIL_OK) {
        return rc;
    }
    ws->best_len = INFINITY;
    ws->n_best = 0u;
    ws->cur = 0u;
    if (cfg->mode == (uint8_t)VIGIL_PLAN_PERIMETER) {
        rc = plan_perimeter(ws, out);
    } else if (!(ws->a_free / ws->gap > ws->gap)) { /* a_free > gap^2, no overflow */
        rc = vigil_pl_fail(ws, VIGIL_ERR_INFEASIBLE, "obstacles cover the whole area");
    } else {
        vigil_pl_build_nodes(ws);
        rc = candidate(ws, DEC_PAPER, false, 0u, out);
        if (cfg->method == (uint8_t)VIGIL_PLAN_MERGED) {
            /* most inset first: on a tie the path stays off the walls */
            static const uint8_t decs[3] = {DEC_SLAB_X, DEC_SLAB_Y, DEC_PAPER};
            for (uint32_t k = 0; k < 9u; k++) {
                int r2 = candidate(ws, decs[k % 3u], true, 2u - k / 3u, out);
                rc = (rc == VIGIL_OK || r2 == VIGIL_OK) ? VIGIL_OK : rc;
            }
        }
    }
    if (rc != VIGIL_OK) {
        ws->n_best_cell = 0u;
        return rc;
    }
    ws->why = "ok";
    if (stats != NULL) {
        stats->cells = ws->n_best_cell;
        stats->turns = ws->best_turns;
        stats->points = out->n;
        stats->c = vigil_plan_radius(cfg->z, cfg->theta, cfg->a_max);
        stats->a_uncovered = ws->a_unc;
        stats->length = out->length;
        if (cfg->mode == (uint8_t)VIGIL_PLAN_PERIMETER) {
            stats->a_free = 0.0f;
            stats->a_uncovered = 0.0f;
            stats->l_opt = out->length;
            stats->q = 1.0f;
        } else {
            stats->a_free = ws->a_free;
            stats->l_opt = vigil_plan_lopt(ws->a_free, ws->c);
            stats->q = vigil_plan_quality(ws->a_free, ws->c, out->length);
        }
    }
    return VIGIL_OK;
}
