/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tests/support/plan_check.h - what the planner suites share: the planner's
 * workspace and two paths, the checks every plan must pass (check_plan),
 * refusals that leave the outputs untouched (expect_error), distances to
 * the path and the obstacles, and a layout builder.
 *
 * Header-only (static): each suite is its own executable.
 */
#ifndef VIGIL_TEST_PLAN_CHECK_H
#define VIGIL_TEST_PLAN_CHECK_H

#include "vt.h"
#include "vigil/err.h"
#include "vigil/path.h"
#include "vigil/plan.h"
#include "plan_cases.h"

/* big structs live here rather than on the target's stack */
static struct vigil_plan_ws ws;
static struct vigil_path path, path2;

static inline float tol_of(const struct plan_rcfg *cfg)
{
    return (float)VIGIL_PLAN_TOL_PPM * 1e-6f *
           fmaxf(cfg->area.x1 - cfg->area.x0, cfg->area.y1 - cfg->area.y0);
}

static inline float gap_of(const struct plan_rcfg *cfg)
{
    return (float)VIGIL_PLAN_GAP_PPM * 1e-6f *
           fmaxf(cfg->area.x1 - cfg->area.x0, cfg->area.y1 - cfg->area.y0);
}

static inline float pt_seg_dist2(struct vigil_pt q, struct vigil_pt a, struct vigil_pt b)
{
    float ex = b.x - a.x, ey = b.y - a.y, e2 = ex * ex + ey * ey;
    float t = e2 > 0.0f ? ((q.x - a.x) * ex + (q.y - a.y) * ey) / e2 : 0.0f;
    t = t < 0.0f ? 0.0f : (t > 1.0f ? 1.0f : t);
    float dx = a.x + t * ex - q.x, dy = a.y + t * ey - q.y;
    return dx * dx + dy * dy;
}

/* distance from q to the path (square roots are slow on the target) */
static inline float path_dist(const struct vigil_path *p, struct vigil_pt q)
{
    float best = INFINITY;
    for (uint16_t i = 0; i + 1u < p->n; i++) {
        float d2 = pt_seg_dist2(q, p->pt[i], p->pt[i + 1u]);
        best = d2 < best ? d2 : best;
    }
    return sqrtf(best);
}

/* Distance from q to the nearest obstacle (0 inside one). */
static inline float obst_dist(const struct plan_rcfg *cfg, struct vigil_pt q)
{
    float best = INFINITY;
    for (uint16_t i = 0; i < cfg->n_obst; i++) {
        const struct vigil_rect *o = &cfg->obst[i];
        float dx = fmaxf(0.0f, fmaxf(o->x0 - q.x, q.x - o->x1));
        float dy = fmaxf(0.0f, fmaxf(o->y0 - q.y, q.y - o->y1));
        best = fminf(best, dx * dx + dy * dy);
    }
    return sqrtf(best);
}

/* Everything a plan must satisfy; grid = samples per axis for coverage. */
static inline void check_plan(const struct plan_rcfg *cfg, const struct vigil_path *p,
                              const struct vigil_plan_stats *st, unsigned grid)
{
    float tol = tol_of(cfg), gap = gap_of(cfg);
    float c = vigil_plan_radius(cfg->z, cfg->theta, cfg->a_max);
    assert_true(p->n >= 3u);
    /* closed */
    assert_true(p->pt[0].x == p->pt[p->n - 1u].x && p->pt[0].y == p->pt[p->n - 1u].y);
    /* free space only */
    for (uint16_t i = 0; i + 1u < p->n; i++) {
        if (!vigil_plan_seg_free(&ws, p->pt[i], p->pt[i + 1u]) ||
            !plan_seg_clear(cfg, p->pt[i], p->pt[i + 1u], gap)) {
            fail_msg("segment %u (%g,%g)-(%g,%g) is not free", (unsigned)i,
                     (double)p->pt[i].x, (double)p->pt[i].y,
                     (double)p->pt[i + 1u].x, (double)p->pt[i + 1u].y);
        }
    }
    /* complete: every free sample point away from walls is within c */
    float w = cfg->area.x1 - cfg->area.x0, h = cfg->area.y1 - cfg->area.y0;
    for (unsigned i = 0; i <= grid; i++) {
        for (unsigned j = 0; j <= grid; j++) {
            struct vigil_pt q = {cfg->area.x0 + w * (float)i / (float)grid,
                                 cfg->area.y0 + h * (float)j / (float)grid};
            if (obst_dist(cfg, q) <= 3.0f * gap) {
                continue;
            }
            float d = path_dist(p, q);
            if (!(d <= c + gap + tol)) {
                fail_msg("free point (%g,%g) is %g m from the path, c = %g",
                         (double)q.x, (double)q.y, (double)d, (double)c);
            }
        }
    }
    /* stats agree with the path */
    assert_near(st->length, vigil_path_length(p), 1e-3f);
    assert_int_equal(st->points, p->n);
    assert_near(st->c, c, 1e-6f);
    assert_near(st->l_opt, vigil_plan_lopt(st->a_free, c), 1e-3f);
    assert_near(st->q, st->l_opt / st->length, 1e-6f);
    assert_true(st->q > 0.0f && st->q <= 1.05f);
    assert_true(st->turns >= 2u && st->turns <= p->n);
    /* cells: inside the area, obstacle-free, their area is the free area */
    const struct vigil_rect *cells;
    uint16_t nc = vigil_plan_cells(&ws, &cells);
    assert_int_equal(nc, st->cells);
    assert_true(nc >= 1u);
    float sum = 0.0f;
    for (uint16_t k = 0; k < nc; k++) {
        const struct vigil_rect *r = &cells[k];
        assert_true(r->x0 >= cfg->area.x0 && r->x1 <= cfg->area.x1);
        assert_true(r->y0 >= cfg->area.y0 && r->y1 <= cfg->area.y1);
        assert_true(r->x1 > r->x0 && r->y1 > r->y0);
        struct vigil_pt d0 = {r->x0, r->y0}, d1 = {r->x1, r->y1};
        struct vigil_pt e0 = {r->x0, r->y1}, e1 = {r->x1, r->y0};
        assert_true(vigil_plan_seg_free(&ws, d0, d1));
        assert_true(vigil_plan_seg_free(&ws, e0, e1));
        assert_true(plan_seg_clear(cfg, d0, d1, gap));
        sum += (r->x1 - r->x0) * (r->y1 - r->y0);
    }
    assert_true(sum <= st->a_free * 1.0001f + 1e-3f);
    assert_true(sum >= st->a_free * 0.999f - 1e-3f);
    /* arc-length maps round-trip on the path */
    for (unsigned k = 0; k <= 16u; k++) {
        float s = vigil_path_length(p) * (float)k / 16.0f;
        struct vigil_pt a = vigil_path_at(p, s);
        struct vigil_pt b = vigil_path_at(p, vigil_path_locate(p, a));
        assert_near(a.x, b.x, 1e-3f);
        assert_near(a.y, b.y, 1e-3f);
    }
}

static inline int plan(const struct plan_rcfg *cfg, struct vigil_plan_stats *st)
{
    return plan_rect(cfg, &ws, &path, st);
}

static inline const struct plan_case *find_case(const char *name)
{
    for (size_t k = 0; k < PLAN_N_CASES; k++) {
        if (strcmp(plan_cases[k].name, name) == 0) {
            return &plan_cases[k];
        }
    }
    fail_msg("no case %s", name);
    return NULL;
}

static inline void expect_error(const struct plan_rcfg *cfg, int rc, const char *why)
{
    struct vigil_plan_stats st;
    memset(&path, 0xA5, sizeof path);
    memset(&st, 0x5A, sizeof st);
    memcpy(&path2, &path, sizeof path);
    struct vigil_plan_stats st2 = st;
    assert_int_equal(plan_rect(cfg, &ws, &path, &st), rc);
    assert_memory_equal(&path, &path2, sizeof path);
    assert_memory_equal(&st, &st2, sizeof st);
    if (strstr(vigil_plan_why(&ws), why) == NULL) {
        fail_msg("why = \"%s\", expected it to mention \"%s\"", vigil_plan_why(&ws), why);
    }
}

/* The same on the planner's own input, polygons. */
static inline void expect_error_cfg(const struct vigil_plan_cfg *cfg, int rc, const char *why)
{
    struct vigil_plan_stats st;
    memset(&path, 0xA5, sizeof path);
    memset(&st, 0x5A, sizeof st);
    memcpy(&path2, &path, sizeof path);
    struct vigil_plan_stats st2 = st;
    assert_int_equal(vigil_plan(cfg, &ws, &path, &st), rc);
    assert_memory_equal(&path, &path2, sizeof path);
    assert_memory_equal(&st, &st2, sizeof st);
    if (strstr(vigil_plan_why(&ws), why) == NULL) {
        fail_msg("why = \"%s\", expected it to mention \"%s\"", vigil_plan_why(&ws), why);
    }
}

/* A merged-method configuration of area, n obstacles ob[] and the sensing
 * parameters, everything else zero. */
static inline struct plan_rcfg layout_cfg(struct vigil_rect area,
                                          const struct vigil_rect *ob, uint16_t n,
                                               float z, float theta, float a_max)
{
    struct plan_rcfg cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.area = area;
    cfg.obst = ob;
    cfg.n_obst = n;
    cfg.z = z;
    cfg.theta = theta;
    cfg.a_max = a_max;
    cfg.method = VIGIL_PLAN_MERGED;
    return cfg;
}

/* Does segment a-b cross the vertical line x = lx at a height within
 * [ylo, yhi]? */
static inline bool crosses_wall(struct vigil_pt a, struct vigil_pt b, float lx, float ylo,
                                float yhi)
{
    if (!((a.x - lx) * (b.x - lx) < 0.0f)) {
        return false;
    }
    float t = (lx - a.x) / (b.x - a.x), y = a.y + t * (b.y - a.y);
    return y >= ylo && y <= yhi;
}

#endif
