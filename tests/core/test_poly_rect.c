/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for rectangles as input (vigil_plan_rects) planned by method sweep,
 * the polygon planner. The path equals the polygon planner's on the same
 * polygons written by hand bit for bit, stays out of every obstacle (exact
 * segment-rectangle test in double), is closed and covers every free point
 * away from the walls; each bad input gets its code and a text naming the
 * polygon and leaves the output untouched. */
#include "vt.h"
#include "vigil/err.h"
#include "vigil/path.h"
#include "vigil/plan.h"
#include "plan_cases.h"

static struct vigil_plan_ws ws;
static struct vigil_path path, path2;

#define V 0.5f /* the rectangle bench's speed, m/s, and s per turn */
#define K 1.0f

static double d_seg(double px, double py, double ax, double ay, double bx, double by)
{
    double ex = bx - ax, ey = by - ay, e2 = ex * ex + ey * ey;
    double t = e2 > 0.0 ? ((px - ax) * ex + (py - ay) * ey) / e2 : 0.0;
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    return hypot(ax + t * ex - px, ay + t * ey - py);
}

/* distance from (x, y) to the nearest obstacle or the area's edge */
static double wall(const struct plan_rcfg *cfg, double x, double y)
{
    double m = fmin(fmin(x - cfg->area.x0, cfg->area.x1 - x), fmin(y - cfg->area.y0, cfg->area.y1 - y));
    for (uint16_t i = 0; i < cfg->n_obst; i++) {
        const struct vigil_rect *r = &cfg->obst[i];
        double dx = fmax(fmax(r->x0 - x, x - r->x1), 0.0);
        double dy = fmax(fmax(r->y0 - y, y - r->y1), 0.0);
        if (dx == 0.0 && dy == 0.0) {
            return -1.0; /* inside */
        }
        m = fmin(m, hypot(dx, dy));
    }
    return m;
}

static void check_rect_plan(const struct plan_rcfg *cfg, const struct vigil_path *p,
                            const struct vigil_plan_stats *st)
{
    double ox = st->origin_x, oy = st->origin_y;
    assert_true(ox == cfg->area.x0 && oy == cfg->area.y0);
    assert_true(p->n >= 3u && st->points == p->n);
    assert_true(p->pt[0].x == p->pt[p->n - 1u].x && p->pt[0].y == p->pt[p->n - 1u].y);
    for (uint16_t i = 0; i + 1u < p->n; i++) {
        double ax = ox + p->pt[i].x, ay = oy + p->pt[i].y;
        double bx = ox + p->pt[i + 1u].x, by = oy + p->pt[i + 1u].y;
        assert_true(wall(cfg, ax, ay) >= -1e-6);
        for (uint16_t k = 0; k < cfg->n_obst; k++) {
            if (plan_seg_box(ax, ay, bx, by, &cfg->obst[k], 1e-4, 1)) {
                fail_msg("segment %u crosses obstacle %u", (unsigned)i, (unsigned)k);
            }
        }
    }
    /* every free point at least h from every wall within c + h of the path
     * (plan.h: c + h / sqrt 2 for points h from F's boundary) */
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
                fail_msg("(%.2f, %.2f) is %.3f m from the path, c = %.3f", x, y, best, c);
            }
        }
    }
}

/* The same path as method sweep on the polygons written by hand. */
static void same_as_polygons(void **state)
{
    (void)state;
    const struct plan_case *pc = &plan_cases[1]; /* urban6 */
    struct plan_rcfg rc = plan_case_cfg(pc, VIGIL_PLAN_MERGED);
    struct vigil_plan_stats st, st2;
    assert_int_equal(plan_rect_sweep(&rc, V, K, &ws, &path, &st), 0);
    static struct vigil_pt area[4], ob[4 * 6];
    static uint16_t obn[6];
    const struct vigil_rect *r = &rc.area;
    area[0] = (struct vigil_pt){r->x0, r->y0};
    area[1] = (struct vigil_pt){r->x1, r->y0};
    area[2] = (struct vigil_pt){r->x1, r->y1};
    area[3] = (struct vigil_pt){r->x0, r->y1};
    for (uint16_t i = 0; i < rc.n_obst; i++) {
        r = &rc.obst[i];
        ob[4 * i] = (struct vigil_pt){r->x0, r->y0};
        ob[4 * i + 1] = (struct vigil_pt){r->x1, r->y0};
        ob[4 * i + 2] = (struct vigil_pt){r->x1, r->y1};
        ob[4 * i + 3] = (struct vigil_pt){r->x0, r->y1};
        obn[i] = 4;
    }
    struct vigil_plan_cfg cfg = {
        .area = area, .n_area = 4, .obst = ob, .obst_n = obn, .n_obst = rc.n_obst, .z = rc.z,
        .theta = rc.theta, .a_max = rc.a_max, .method = VIGIL_PLAN_SWEEP, .speed = V,
        .turn_s = K,
    };
    assert_int_equal(vigil_plan(&cfg, &ws, &path2, &st2), 0);
    assert_int_equal(path.n, path2.n);
    assert_memory_equal(path.pt, path2.pt, path.n * sizeof path.pt[0]);
    assert_true(st.q == st2.q && st.time == st2.time && st.turns == st2.turns);
}

static void rect_cases(void **state)
{
    (void)state;
    for (unsigned k = 0; k < PLAN_N_CASES; k++) {
        struct plan_rcfg rc = plan_case_cfg(&plan_cases[k], VIGIL_PLAN_MERGED);
        struct vigil_plan_stats st;
        int e = plan_rect_sweep(&rc, V, K, &ws, &path, &st);
        if (e != 0) {
            fail_msg("%s: %d (%s)", plan_cases[k].name, e, vigil_plan_why(&ws));
        }
        check_rect_plan(&rc, &path, &st);
        assert_true(st.q > 0.3f && st.q < 1.2f);
    }
}

/* The empty field is one cell of eight lanes: a closed loop whose way home
 * covers the inner lanes' low ends, so the plan comes within 0.5 % of the
 * merged rectangle planner's length (a plain snake falls 5 % short), and
 * still covers everything. */
static void way_home(void **state)
{
    (void)state;
    static struct vigil_plan_ws mws;
    struct plan_rcfg rc = plan_case_cfg(&plan_cases[0], VIGIL_PLAN_MERGED);
    struct vigil_plan_stats ms;
    struct vigil_plan_stats st;
    assert_string_equal(plan_cases[0].name, "empty");
    assert_int_equal(plan_rect(&rc, &mws, &path, &ms), 0);
    assert_int_equal(plan_rect_sweep(&rc, V, K, &ws, &path, &st), 0);
    check_rect_plan(&rc, &path, &st);
    assert_int_equal(st.cells, 1);
    if (!(st.length <= 1.005f * ms.length)) {
        fail_msg("empty: L %.2f m, merged %.2f m", (double)st.length, (double)ms.length);
    }
}

/* One bad input: code, a text naming it, and the output untouched. */
static void expect(const struct plan_rcfg *rc, int code, const char *why)
{
    struct vigil_plan_stats st;
    memset(&st, 0x5a, sizeof st);
    memset(&path2, 0x5a, sizeof path2);
    int e = plan_rect(rc, &ws, &path2, &st);
    if (e != code) {
        fail_msg("got %d (%s), expected %d (%s)", e, vigil_plan_why(&ws), code, why);
    }
    if (strstr(vigil_plan_why(&ws), why) == NULL) {
        fail_msg("why '%s' does not name '%s'", vigil_plan_why(&ws), why);
    }
    const unsigned char *b = (const unsigned char *)&path2, *s = (const unsigned char *)&st;
    for (size_t i = 0; i < sizeof path2; i++) {
        assert_int_equal(b[i], 0x5a);
    }
    for (size_t i = 0; i < sizeof st; i++) {
        assert_int_equal(s[i], 0x5a);
    }
}

static void bad_inputs(void **state)
{
    (void)state;
    struct plan_rcfg ok = plan_case_cfg(&plan_cases[1], VIGIL_PLAN_SWEEP), rc;
    ok.speed = V;
    ok.turn_s = K;
    static struct vigil_rect many[VIGIL_POLY_MAX_OBST + 1], bad[2];
    static struct vigil_plan_rects buf;
    struct vigil_plan_cfg cfg;
    memset(&cfg, 0, sizeof cfg);
    struct vigil_plan_stats st;
    assert_int_equal(plan_rect(&ok, NULL, &path, &st), VIGIL_ERR_INVAL);
    assert_int_equal(plan_rect(NULL, &ws, &path, &st), VIGIL_ERR_INVAL);
    assert_int_equal(plan_rect(&ok, &ws, NULL, &st), VIGIL_ERR_INVAL);
    /* the constructor: NULL storage or rectangles, cfg untouched */
    assert_int_equal(vigil_plan_rects(&cfg, NULL, &ok.area, ok.obst, ok.n_obst), VIGIL_ERR_INVAL);
    assert_int_equal(vigil_plan_rects(&cfg, &buf, NULL, ok.obst, ok.n_obst), VIGIL_ERR_INVAL);
    assert_int_equal(vigil_plan_rects(&cfg, &buf, &ok.area, NULL, 1), VIGIL_ERR_INVAL);
    assert_null(cfg.area);
    /* an inverted rectangle, the area or an obstacle: refused, cfg untouched */
    rc = ok;
    rc.area.x0 = ok.area.x1;
    rc.area.x1 = ok.area.x0;
    assert_int_equal(vigil_plan_rects(&cfg, &buf, &rc.area, rc.obst, rc.n_obst), VIGIL_ERR_RANGE);
    bad[0] = ok.obst[0];
    bad[1] = ok.obst[1];
    bad[1].y0 = ok.obst[1].y1;
    bad[1].y1 = ok.obst[1].y0;
    assert_int_equal(vigil_plan_rects(&cfg, &buf, &ok.area, bad, 2), VIGIL_ERR_RANGE);
    assert_null(cfg.area);
    assert_int_equal(vigil_plan_rects(&cfg, &buf, &ok.area, ok.obst, ok.n_obst), 0);
    assert_ptr_equal(cfg.area, buf.area);
    assert_int_equal(cfg.n_area, 4);
    assert_int_equal(cfg.n_obst, ok.n_obst);
    assert_true(buf.area[1].x == ok.area.x1 && buf.area[1].y == ok.area.y0);
    assert_true(buf.obst[4 * 5 + 2].x == ok.obst[5].x1 && buf.obst[4 * 5 + 2].y == ok.obst[5].y1);
    rc = ok;
    rc.obst = NULL;
    expect(&rc, VIGIL_ERR_INVAL, "NULL");
    rc = ok;
    rc.method = 7;
    expect(&rc, VIGIL_ERR_INVAL, "unknown method");
    rc = ok;
    rc.mode = 9;
    expect(&rc, VIGIL_ERR_INVAL, "unknown method or mode");
    rc = ok;
    rc.mode = VIGIL_PLAN_PERIMETER;
    expect(&rc, VIGIL_ERR_RANGE, "perimeter");
    rc = ok;
    rc.n_obst = VIGIL_POLY_MAX_OBST + 1;
    rc.obst = many;
    assert_int_equal(vigil_plan_rects(&cfg, &buf, &rc.area, rc.obst, rc.n_obst),
                     VIGIL_PLAN_RECTS_MAX < VIGIL_POLY_MAX_OBST + 1 ? VIGIL_ERR_LIMIT : 0);
    expect(&rc, VIGIL_ERR_LIMIT, "VIGIL_POLY_MAX_OBST");
    /* degenerate and non-finite rectangles: the polygon planner's refusals,
     * naming the polygon */
    rc = ok;
    rc.area.x1 = rc.area.x0;
    expect(&rc, VIGIL_ERR_POLY_DUP, "area");
    rc = ok;
    rc.area.y0 = NAN;
    expect(&rc, VIGIL_ERR_NONFINITE, "non-finite");
    bad[0] = ok.obst[0];
    bad[1] = ok.obst[1];
    bad[1].y1 = bad[1].y0;
    rc = ok;
    rc.obst = bad;
    rc.n_obst = 2;
    expect(&rc, VIGIL_ERR_POLY_DUP, "obstacle 1");
    bad[1] = ok.obst[1];
    bad[1].x0 = INFINITY;
    expect(&rc, VIGIL_ERR_NONFINITE, "non-finite");
    rc = ok;
    rc.z = 0.0f; /* the polygon planner's own checks still apply */
    expect(&rc, VIGIL_ERR_INFEASIBLE, "c(z) = 0");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(bad_inputs),
        cmocka_unit_test(same_as_polygons),
        cmocka_unit_test(rect_cases),
        cmocka_unit_test(way_home),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
