/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tests/support/plan_cases.h - the planner's named scenarios, shared by
 * tests/core/test_plan.c, tools/bench/bench_plan.c and tools/plot/plot_plan.c so that the
 * tests, the benchmark table and the figures talk about the same inputs.
 *
 * "urban6" is the paper-like urban block (Acevedo et al., section 8: quadrotors
 * at z = 5 m, half field of view pi/8, buildings as obstacles):
 * a 40 m x 40 m area, six buildings, c = 5 tan(pi/8) = 2.071 m. The
 * harness scenario host_sim/scenarios/urban6.ini uses the same numbers.
 */
#ifndef VIGIL_PLAN_CASES_H
#define VIGIL_PLAN_CASES_H

#include <math.h>
#include <string.h>
#include "vigil/plan.h"
#include "vigil/rng.h"

/* A rectangle mission as the tests and tools write it: the area and the
 * obstacles as rectangles and the planner's parameters. plan_rect() turns
 * it into the planner's input with vigil_plan_rects() and plans it. */
struct plan_rcfg {
    struct vigil_rect area;
    const struct vigil_rect *obst;
    uint16_t n_obst;
    float z, theta, a_max;
    uint8_t method, mode;
    float overlap, clearance;
    float speed, turn_s;
};

/* vigil_plan() on rc's rectangles (rc NULL: on a NULL cfg). */
static inline int plan_rect(const struct plan_rcfg *rc, struct vigil_plan_ws *ws,
                            struct vigil_path *out, struct vigil_plan_stats *st)
{
    static struct vigil_plan_rects buf;
    if (rc == NULL) {
        return vigil_plan(NULL, ws, out, st);
    }
    struct vigil_plan_cfg cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.z = rc->z;
    cfg.theta = rc->theta;
    cfg.a_max = rc->a_max;
    cfg.method = rc->method;
    cfg.mode = rc->mode;
    cfg.overlap = rc->overlap;
    cfg.clearance = rc->clearance;
    cfg.speed = rc->speed;
    cfg.turn_s = rc->turn_s;
    /* INVAL (obst NULL) leaves cfg without an area: vigil_plan refuses it;
     * LIMIT leaves the count for vigil_plan to name */
    int e = vigil_plan_rects(&cfg, &buf, &rc->area, rc->obst, rc->n_obst);
    (void)e;
    return vigil_plan(&cfg, ws, out, st);
}

/* plan_rect() with method sweep, ranking plans by T = L / speed +
 * turn_s x turns. */
static inline int plan_rect_sweep(const struct plan_rcfg *rc, float speed, float turn_s,
                                  struct vigil_plan_ws *ws, struct vigil_path *out,
                                  struct vigil_plan_stats *st)
{
    struct plan_rcfg c = *rc;
    c.method = VIGIL_PLAN_SWEEP;
    c.speed = speed;
    c.turn_s = turn_s;
    return plan_rect(&c, ws, out, st);
}

/* plan_seg_clear() on rc's rectangles. */
static inline bool plan_seg_clear(const struct plan_rcfg *rc, struct vigil_pt a, struct vigil_pt b,
                                  float margin)
{
    return vigil_plan_seg_clear(&rc->area, rc->obst, rc->n_obst, a, b, margin);
}

#define PLAN_PI_8 0.39269908f /* pi / 8 */
#define PLAN_PI_4 0.78539816f /* pi / 4 */

struct plan_case {
    const char *name;
    struct vigil_rect area;
    struct vigil_rect obst[6];
    uint16_t n_obst;
    float z, theta, a_max;
};

/* The six buildings of the urban block (metres). */
#define PLAN_URBAN6_BUILDINGS                                                 \
    {{5.0f, 5.0f, 12.0f, 14.0f},   {18.0f, 4.0f, 25.0f, 11.0f},                \
     {30.0f, 6.0f, 36.0f, 16.0f},  {5.0f, 21.0f, 13.0f, 30.0f},                \
     {19.0f, 18.0f, 26.0f, 27.0f}, {29.0f, 24.0f, 36.0f, 35.0f}}

static const struct plan_case plan_cases[] = {
    {"empty", {0.0f, 0.0f, 40.0f, 30.0f}, {{0.0f, 0.0f, 0.0f, 0.0f}}, 0, 5.0f, PLAN_PI_8, 10.0f},
    {"urban6", {0.0f, 0.0f, 40.0f, 40.0f}, PLAN_URBAN6_BUILDINGS, 6,
     5.0f, PLAN_PI_8, 10.0f},
    /* two holes in a 160 x 100 field, as in a public polygon planner's
     * example; c = 5 m */
    {"holes160", {0.0f, 0.0f, 160.0f, 100.0f},
     {{30.0f, 30.0f, 60.0f, 60.0f}, {100.0f, 40.0f, 140.0f, 70.0f}}, 2,
     5.0f, PLAN_PI_4, 10.0f},
    /* obstacles touching the boundary: along the west edge, in a corner */
    {"touch", {0.0f, 0.0f, 40.0f, 40.0f},
     {{0.0f, 15.0f, 10.0f, 25.0f}, {30.0f, 0.0f, 40.0f, 10.0f}}, 2,
     5.0f, PLAN_PI_8, 10.0f},
    /* obstacles crossing the boundary */
    {"cross", {0.0f, 0.0f, 40.0f, 40.0f},
     {{-5.0f, 12.0f, 10.0f, 20.0f}, {25.0f, 30.0f, 45.0f, 50.0f}}, 2,
     5.0f, PLAN_PI_8, 10.0f},
    /* two overlapping obstacles */
    {"overlap", {0.0f, 0.0f, 40.0f, 40.0f},
     {{10.0f, 10.0f, 25.0f, 20.0f}, {18.0f, 15.0f, 30.0f, 30.0f}}, 2,
     5.0f, PLAN_PI_8, 10.0f},
    /* a corridor 2 m wide (narrower than 2c = 4.14 m) joins two bands */
    {"narrow", {0.0f, 0.0f, 40.0f, 40.0f},
     {{0.0f, 10.0f, 19.0f, 30.0f}, {21.0f, 10.0f, 40.0f, 30.0f}}, 2,
     5.0f, PLAN_PI_8, 10.0f},
};

#define PLAN_N_CASES (sizeof plan_cases / sizeof plan_cases[0])

/* Does segment (ax, ay)-(bx, by) meet the box r shrunk by e on every side
 * (e < 0 grows it)? The closed box, or with open_box the open one (a
 * segment along or touching its edge does not count). Liang-Barsky
 * clipping in double: the tests' and tools' own check, apart from the
 * planner's free-space predicate. */
static inline int plan_seg_box(double ax, double ay, double bx, double by,
                               const struct vigil_rect *r, double e, int open_box)
{
    double p[2] = {ax, ay}, d[2] = {bx - ax, by - ay};
    double lo[2] = {r->x0 + e, r->y0 + e}, hi[2] = {r->x1 - e, r->y1 - e};
    double t0 = 0.0, t1 = 1.0;
    for (int k = 0; k < 2; k++) {
        if (d[k] == 0.0) {
            if (open_box ? (p[k] <= lo[k] || p[k] >= hi[k]) : (p[k] < lo[k] || p[k] > hi[k])) {
                return 0;
            }
            continue;
        }
        double ta = (lo[k] - p[k]) / d[k], tb = (hi[k] - p[k]) / d[k];
        t0 = fmax(t0, fmin(ta, tb));
        t1 = fmin(t1, fmax(ta, tb));
    }
    return open_box ? t0 < t1 : t0 <= t1;
}

static inline struct plan_rcfg plan_case_cfg(const struct plan_case *pc,
                                                  uint8_t method)
{
    struct plan_rcfg cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.area = pc->area;
    cfg.obst = pc->obst;
    cfg.n_obst = pc->n_obst;
    cfg.z = pc->z;
    cfg.theta = pc->theta;
    cfg.a_max = pc->a_max;
    cfg.method = method;
    cfg.mode = VIGIL_PLAN_AREA;
    return cfg;
}

/* Seeded random layout number k: up to VIGIL_PLAN_MAX_OBST obstacles in a
 * 100 m x 80 m area, some crossing the boundary, half of the layouts
 * snapped to a 5 m grid so that edges coincide, touch and overlap, and
 * every fourth one of those shaken by +-6 mm so that they nearly do (the
 * planner's gap is 10 mm here). */
static inline void plan_random_layout(uint32_t k, struct plan_rcfg *cfg,
                                      struct vigil_rect *obst)
{
    struct vigil_rng r;
    vigil_rng_seed(&r, 0x9e3779b9u + k, 3u);
    memset(cfg, 0, sizeof *cfg);
    cfg->area.x0 = 0.0f;
    cfg->area.y0 = 0.0f;
    cfg->area.x1 = 100.0f;
    cfg->area.y1 = 80.0f;
    uint16_t n = (uint16_t)vigil_rng_below(&r, VIGIL_PLAN_MAX_OBST + 1u);
    int snap = (k & 1u) != 0u;
    for (uint16_t i = 0; i < n; i++) {
        float w = 3.0f + 22.0f * vigil_rng_unit(&r);
        float h = 3.0f + 22.0f * vigil_rng_unit(&r);
        float x = -8.0f + 110.0f * vigil_rng_unit(&r);
        float y = -8.0f + 90.0f * vigil_rng_unit(&r);
        if (snap) {
            x = 5.0f * floorf(x / 5.0f);
            y = 5.0f * floorf(y / 5.0f);
            w = 5.0f * ceilf(w / 5.0f);
            h = 5.0f * ceilf(h / 5.0f);
        }
        if ((k & 3u) == 3u) { /* edges a few millimetres apart: near-misses */
            x += 0.012f * (vigil_rng_unit(&r) - 0.5f);
            y += 0.012f * (vigil_rng_unit(&r) - 0.5f);
            w += 0.012f * (vigil_rng_unit(&r) - 0.5f);
            h += 0.012f * (vigil_rng_unit(&r) - 0.5f);
        }
        obst[i].x0 = x;
        obst[i].y0 = y;
        obst[i].x1 = x + w;
        obst[i].y1 = y + h;
    }
    cfg->obst = obst;
    cfg->n_obst = n;
    cfg->z = 4.0f + 6.0f * vigil_rng_unit(&r);
    cfg->theta = PLAN_PI_8 + 0.3f * vigil_rng_unit(&r);
    cfg->a_max = 12.0f;
    cfg->mode = VIGIL_PLAN_AREA;
}

#endif
