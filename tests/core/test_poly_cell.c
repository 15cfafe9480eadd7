/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for the polygon planner built with VIGIL_POLY_PER_CELL = 1 (a sweep
 * direction per cell, closed cell loops with a way home; docs/design/plan.md):
 * the planner's sources are compiled here with the switch on, whatever the
 * library is built with. On the rectangle cases and seeded random
 * layouts every path is closed, stays out of every obstacle (exact
 * segment-rectangle test in double) and covers every free point away from
 * the walls; on the two cases the per-cell sweep is for, the empty field
 * and the corridor between two bands, Q comes near the merged rectangle
 * planner's. */
#define VIGIL_POLY_PER_CELL 1
/* every part of the polygon planner and the kernel, so that none comes from
 * the library (which may be built with the switch off); before vt.h: cmocka defines a
 * macro fail */
#include "plan_geom.c"
#include "poly_input.c"
#include "poly_sweep.c"
#include "poly_tour.c"
#include "poly.c"

#include "vt.h"
#include "vigil/plan.h"
#include "plan_cases.h"

static struct vigil_plan_ws pws;
static struct vigil_plan_ws mws;
static struct vigil_path path;
static struct vigil_rect robst[VIGIL_PLAN_MAX_OBST];

#define V 0.5f /* the rectangle bench's speed, m/s, and s per turn */
#define K 1.0f

static double d_seg(double px, double py, double ax, double ay, double bx, double by)
{
    double ex = bx - ax, ey = by - ay, e2 = ex * ex + ey * ey;
    double t = e2 > 0.0 ? ((px - ax) * ex + (py - ay) * ey) / e2 : 0.0;
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    return hypot(ax + t * ex - px, ay + t * ey - py);
}

/* distance from (x, y) to the nearest obstacle or the area's edge (< 0
 * outside the area, 0 inside an obstacle) */
static double wall(const struct plan_rcfg *cfg, double x, double y)
{
    double m = fmin(fmin(x - cfg->area.x0, cfg->area.x1 - x),
                    fmin(y - cfg->area.y0, cfg->area.y1 - y));
    for (uint16_t i = 0; i < cfg->n_obst; i++) {
        const struct vigil_rect *r = &cfg->obst[i];
        double dx = fmax(fmax(r->x0 - x, x - r->x1), 0.0);
        double dy = fmax(fmax(r->y0 - y, y - r->y1), 0.0);
        m = fmin(m, hypot(dx, dy));
    }
    return m;
}

/* Closed, out of every obstacle, and every free point at least h (the
 * repair grid's spacing) from every wall within c + h of the path. */
static void check_plan(const char *name, const struct plan_rcfg *cfg,
                       const struct vigil_path *p, const struct vigil_plan_stats *st)
{
    double ox = st->origin_x, oy = st->origin_y;
    assert_true(p->n >= 3u && st->points == p->n);
    assert_true(p->pt[0].x == p->pt[p->n - 1u].x && p->pt[0].y == p->pt[p->n - 1u].y);
    for (uint16_t i = 0; i + 1u < p->n; i++) {
        double ax = ox + p->pt[i].x, ay = oy + p->pt[i].y;
        double bx = ox + p->pt[i + 1u].x, by = oy + p->pt[i + 1u].y;
        if (!(wall(cfg, ax, ay) >= -1e-6)) {
            fail_msg("%s: vertex %u outside the area", name, (unsigned)i);
        }
        for (uint16_t k = 0; k < cfg->n_obst; k++) {
            if (plan_seg_box(ax, ay, bx, by, &cfg->obst[k], 1e-4, 1)) {
                fail_msg("%s: segment %u crosses obstacle %u", name, (unsigned)i, (unsigned)k);
            }
        }
    }
    double c = st->c, h = st->sample, step = c / 2.0;
    for (double y = cfg->area.y0 + step / 2; y < cfg->area.y1; y += step) {
        for (double x = cfg->area.x0 + step / 2; x < cfg->area.x1; x += step) {
            if (wall(cfg, x, y) < h) {
                continue;
            }
            double best = INFINITY;
            for (uint16_t i = 0; i + 1u < p->n && best > c + h; i++) {
                best = fmin(best, d_seg(x, y, ox + p->pt[i].x, oy + p->pt[i].y,
                                        ox + p->pt[i + 1u].x, oy + p->pt[i + 1u].y));
            }
            if (!(best <= c + h)) {
                fail_msg("%s: (%.2f, %.2f) is %.3f m from the path, c = %.3f", name, x, y,
                         best, c);
            }
        }
    }
}

static void rect_cases(void **state)
{
    (void)state;
    for (unsigned k = 0; k < PLAN_N_CASES; k++) {
        struct plan_rcfg rc = plan_case_cfg(&plan_cases[k], VIGIL_PLAN_MERGED);
        struct vigil_plan_stats st;
        int e = plan_rect_sweep(&rc, V, K, &pws, &path, &st);
        if (e != 0) {
            fail_msg("%s: %d (%s)", plan_cases[k].name, e, vigil_plan_why(&pws));
        }
        check_plan(plan_cases[k].name, &rc, &path, &st);
    }
}

/* Seeded random layouts (tests/support/plan_cases.h): each one the merged
 * planner plans is planned and checked; a disconnected one is refused as
 * INFEASIBLE with its text. */
static void random_layouts(void **state)
{
    (void)state;
    unsigned planned = 0;
    for (uint32_t i = 0; i < 24u; i++) {
        struct plan_rcfg rc;
        struct vigil_plan_stats ms;
        struct vigil_plan_stats st;
        char name[32];
        plan_random_layout(i, &rc, robst);
        rc.method = VIGIL_PLAN_MERGED;
        snprintf(name, sizeof name, "random %u", (unsigned)i);
        int em = plan_rect(&rc, &mws, &path, &ms);
        int e = plan_rect_sweep(&rc, V, K, &pws, &path, &st);
        if (e == 0) {
            check_plan(name, &rc, &path, &st);
            planned++;
        } else if (e != VIGIL_ERR_INFEASIBLE || em == 0) {
            fail_msg("%s: %d (%s), merged %d", name, e, vigil_plan_why(&pws), em);
        } else {
            assert_non_null(strstr(vigil_plan_why(&pws), "open space split"));
        }
    }
    assert_true(planned >= 18u);
}

/* Q = L_opt / L of both planners on one rectangle case (the merged
 * planner's L_opt for both, so the two compare lengths). */
static void both_q(const char *case_name, double *qm, double *qp)
{
    for (unsigned k = 0; k < PLAN_N_CASES; k++) {
        if (strcmp(plan_cases[k].name, case_name) != 0) {
            continue;
        }
        struct plan_rcfg rc = plan_case_cfg(&plan_cases[k], VIGIL_PLAN_MERGED);
        struct vigil_plan_stats ms;
        struct vigil_plan_stats st;
        assert_int_equal(plan_rect(&rc, &mws, &path, &ms), 0);
        assert_int_equal(plan_rect_sweep(&rc, V, K, &pws, &path, &st), 0);
        *qm = ms.q;
        *qp = (double)ms.l_opt / st.length;
        return;
    }
    fail_msg("no case %s", case_name);
}

/* The empty field: one closed loop whose way home covers the inner lanes'
 * ends, as the merged planner's (one sweep direction for the whole area
 * falls 5 % short); the corridor between two bands: lanes across the bands
 * and along the corridor (one direction for all falls 15 % short). */
static void near_merged(void **state)
{
    (void)state;
    double qm, qp;
    both_q("empty", &qm, &qp);
    if (!(qp >= 0.995 * qm)) {
        fail_msg("empty: Q %.4f, merged %.4f", qp, qm);
    }
    both_q("narrow", &qm, &qp);
    if (!(qp >= 0.9 * qm)) {
        fail_msg("narrow: Q %.4f, merged %.4f", qp, qm);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(rect_cases),
        cmocka_unit_test(near_merged),
        cmocka_unit_test(random_layouts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
