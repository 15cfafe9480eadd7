/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for firmware/plan/ with the sensing and safety parameters: overlap
 * brings lanes closer, clearance keeps the path off walls and the edge,
 * passages narrower than twice the clearance are not flown, and bad values
 * are refused. */
#include "plan_check.h"

/* Distance from segment a-b to the closed rectangle r (0 when they meet). */
static float seg_rect_dist(struct vigil_pt a, struct vigil_pt b, const struct vigil_rect *r)
{
    bool meets = plan_seg_box(a.x, a.y, b.x, b.y, r, 0.0, 0) != 0;
    if (meets) {
        return 0.0f;
    }
    struct plan_rcfg one;
    memset(&one, 0, sizeof one);
    one.obst = r;
    one.n_obst = 1;
    float best = fminf(obst_dist(&one, a), obst_dist(&one, b));
    const struct vigil_pt c[4] = {{r->x0, r->y0}, {r->x1, r->y0}, {r->x0, r->y1}, {r->x1, r->y1}};
    for (int k = 0; k < 4; k++) {
        best = fminf(best, sqrtf(pt_seg_dist2(c[k], a, b)));
    }
    return best;
}

/* No point of the path closer than clearance to an obstacle or the area's
 * edge (float rounding aside), and every point farther than
 * clearance + tol + 3 gap from both (L-infinity distance: obstacles grow
 * with square corners) within c + gap + tol of the path. */
static void check_clearance(const struct plan_rcfg *cfg, const struct vigil_path *p,
                            float c_cov, unsigned grid)
{
    const struct vigil_rect *a = &cfg->area;
    float tol = tol_of(cfg), gap = gap_of(cfg), clr = cfg->clearance;
    float eps = 1e-6f * fmaxf(a->x1 - a->x0, a->y1 - a->y0) + 1e-6f;
    for (uint16_t i = 0; i < p->n; i++) {
        struct vigil_pt v = p->pt[i];
        float e = fminf(fminf(v.x - a->x0, a->x1 - v.x), fminf(v.y - a->y0, a->y1 - v.y));
        if (!(e >= clr - eps)) {
            fail_msg("vertex %u is %g m from the edge, clearance %g", (unsigned)i, (double)e,
                     (double)clr);
        }
    }
    for (uint16_t i = 0; i + 1u < p->n; i++) {
        for (uint16_t k = 0; k < cfg->n_obst; k++) {
            float d = seg_rect_dist(p->pt[i], p->pt[i + 1u], &cfg->obst[k]);
            if (!(d >= clr - eps)) {
                fail_msg("segment %u is %g m from obstacle %u, clearance %g", (unsigned)i,
                         (double)d, (unsigned)k, (double)clr);
            }
        }
    }
    float keep = clr + tol + 3.0f * gap;
    float w = a->x1 - a->x0, h = a->y1 - a->y0;
    for (unsigned i = 0; i <= grid; i++) {
        for (unsigned j = 0; j <= grid; j++) {
            struct vigil_pt q = {a->x0 + w * (float)i / (float)grid,
                                 a->y0 + h * (float)j / (float)grid};
            bool far = fminf(fminf(q.x - a->x0, a->x1 - q.x), fminf(q.y - a->y0, a->y1 - q.y)) > keep;
            for (uint16_t k = 0; k < cfg->n_obst && far; k++) {
                const struct vigil_rect *o = &cfg->obst[k];
                float dx = fmaxf(o->x0 - q.x, q.x - o->x1), dy = fmaxf(o->y0 - q.y, q.y - o->y1);
                far = fmaxf(dx, dy) > keep;
            }
            if (far && !(path_dist(p, q) <= c_cov + gap + tol)) {
                fail_msg("point (%g,%g) is %g m from the path, c = %g", (double)q.x, (double)q.y,
                         (double)path_dist(p, q), (double)c_cov);
            }
        }
    }
}

static void overlap_brings_lanes_closer(void **state)
{
    (void)state;
    struct plan_rcfg cfg = plan_case_cfg(find_case("urban6"), VIGIL_PLAN_MERGED);
    struct vigil_plan_stats s0, s1;
    assert_int_equal(plan(&cfg, &s0), VIGIL_OK);
    cfg.overlap = 0.5f;
    for (uint8_t m = 0; m < 2u; m++) {
        cfg.method = m;
        assert_int_equal(plan(&cfg, &s1), VIGIL_OK);
        /* lanes 2c(1 - overlap) apart: everything within c(1 - overlap) */
        check_clearance(&cfg, &path, 0.5f * s1.c, 80u);
        assert_near(s1.c, s0.c, 1e-6f);
        assert_near(s1.l_opt, s1.a_free / (2.0f * s1.c * 0.5f), 1e-2f);
        assert_near(s1.q, s1.l_opt / s1.length, 1e-5f);
    }
    assert_true(s1.length > 1.6f * s0.length);
    cfg.overlap = 0.9f;
    assert_int_equal(plan(&cfg, &s1), VIGIL_OK);
}

static void clearance_keeps_the_path_off_walls(void **state)
{
    (void)state;
    static const char *const names[] = {"urban6", "holes160", "touch", "cross", "overlap"};
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
        struct plan_rcfg cfg = plan_case_cfg(find_case(names[k]), VIGIL_PLAN_MERGED);
        struct vigil_plan_stats s0, st;
        assert_int_equal(plan(&cfg, &s0), VIGIL_OK);
        assert_true(s0.a_uncov == 0.0f);
        cfg.clearance = 0.5f;
        for (uint8_t m = 0; m < 2u; m++) {
            cfg.method = m;
            int rc = plan(&cfg, &st);
            if (rc != VIGIL_OK) {
                fail_msg("%s/%u: %s", names[k], (unsigned)m, vigil_plan_why(&ws));
            }
            check_clearance(&cfg, &path, st.c, 80u);
            /* what clearance takes out of the guarantee is reported */
            assert_true(st.a_uncov > 0.0f);
            assert_near(st.a_free + st.a_uncov, s0.a_free, 1e-4f * s0.a_free);
        }
    }
    /* the urban block's band: perimeter 160 m and six buildings' outlines,
     * 0.5 m + tol deep, square corners */
    struct plan_rcfg cfg = plan_case_cfg(find_case("urban6"), VIGIL_PLAN_MERGED);
    cfg.clearance = 0.5f;
    struct vigil_plan_stats st;
    assert_int_equal(plan(&cfg, &st), VIGIL_OK);
    assert_true(st.a_uncov > 0.5f * 160.0f);
    assert_true(st.a_uncov < 0.51f * 160.0f + 0.51f * 2.0f * 94.0f + 6.0f * 4.0f * 0.27f);
}

/* Without clearance a connector threads a 4.5 cm gap 12 mm from a wall.
 * With clearance 5 cm the gap (narrower than 2 x clearance) is not flown:
 * refused with the cause when it is the only way, flown around when there
 * is another. */
static void passages_narrower_than_twice_clearance_are_not_flown(void **state)
{
    (void)state;
    struct vigil_rect ob[2] = {{0.0f, 10.0f, 19.9775f, 30.0f}, {20.0225f, 10.0f, 40.0f, 30.0f}};
    struct plan_rcfg cfg = layout_cfg(find_case("urban6")->area, ob, 2, 5.0f, PLAN_PI_8,
                                           10.0f);
    struct vigil_plan_stats st;
    assert_int_equal(plan(&cfg, &st), VIGIL_OK); /* clearance 0: through the gap */
    bool through = false;
    for (uint16_t i = 0; i + 1u < path.n; i++) {
        through = through || crosses_wall(path.pt[i], path.pt[i + 1u], 20.0f, 10.0f, 30.0f) ||
                  (path.pt[i].x > 19.9f && path.pt[i].x < 20.1f && path.pt[i].y > 10.0f &&
                   path.pt[i].y < 30.0f);
    }
    assert_true(through);
    cfg.clearance = 0.05f;
    for (uint8_t m = 0; m < 2u; m++) {
        cfg.method = m;
        expect_error(&cfg, VIGIL_ERR_INFEASIBLE, "clearance");
    }
    ob[0].x0 = 1.0f; /* a 1 m passage along the west edge */
    for (uint8_t m = 0; m < 2u; m++) {
        cfg.method = m;
        assert_int_equal(plan(&cfg, &st), VIGIL_OK);
        check_clearance(&cfg, &path, st.c, 80u);
    }
    /* nothing is far enough from the edge */
    cfg.clearance = 20.0f;
    expect_error(&cfg, VIGIL_ERR_INFEASIBLE, "2 x clearance");
}

static void bad_overlap_and_clearance(void **state)
{
    (void)state;
    struct plan_rcfg cfg = plan_case_cfg(find_case("urban6"), VIGIL_PLAN_MERGED);
    static const float bad_ov[] = {-0.01f, 0.91f, 1.0f};
    for (size_t k = 0; k < sizeof bad_ov / sizeof bad_ov[0]; k++) {
        cfg.overlap = bad_ov[k];
        expect_error(&cfg, VIGIL_ERR_RANGE, "overlap");
    }
    cfg.overlap = NAN;
    expect_error(&cfg, VIGIL_ERR_NONFINITE, "overlap");
    cfg.overlap = 0.0f;
    cfg.clearance = -0.1f;
    expect_error(&cfg, VIGIL_ERR_RANGE, "clearance");
    cfg.clearance = INFINITY;
    expect_error(&cfg, VIGIL_ERR_NONFINITE, "clearance");
    cfg.clearance = 2e9f;
    expect_error(&cfg, VIGIL_ERR_RANGE, "clearance");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(overlap_brings_lanes_closer),
        cmocka_unit_test(clearance_keeps_the_path_off_walls),
        cmocka_unit_test(passages_narrower_than_twice_clearance_are_not_flown),
        cmocka_unit_test(bad_overlap_and_clearance),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
