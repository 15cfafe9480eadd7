/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for firmware/plan/poly.c: every segment outside every obstacle (exact
 * segment-polygon tests in double), clearance, coverage on a fine sample,
 * closed paths, determinism, and every bad-input case with its code and
 * text. */
#include "vt.h"
#include "vigil/err.h"
#include "vigil/path.h"
#include "vigil/plan.h"
#include "poly_cases.h"

/* Random layouts planned and checked per run: every TEST_POLY_STRIDE-th
 * of the first TEST_POLY_RANDOM (24; a longer campaign on the host:
 * EXTRA_CFLAGS=-DTEST_POLY_RANDOM=600u) from TEST_POLY_FIRST, all of them
 * by default on the host and on the Cortex-M4 (make test-target). On the
 * M4 every double of the checks below is emulated in software and the
 * suite runs against QEMU_TIMEOUT: EXTRA_CFLAGS="-DTEST_POLY_FIRST=2 -DTEST_POLY_STRIDE=5"
 * (layouts 2, 7, 12, 17, 22; 17 and 22 once folded on the M4 only) makes
 * it lighter there without changing what each layout is checked for. */
#ifndef TEST_POLY_RANDOM
#define TEST_POLY_RANDOM 24u
#endif
#ifndef TEST_POLY_FIRST
#define TEST_POLY_FIRST 0u
#endif
#ifndef TEST_POLY_STRIDE
#define TEST_POLY_STRIDE 1u
#endif

static struct vigil_plan_ws ws;
static struct vigil_path path, path2;
static struct poly_case pc;

/* ---- independent geometry, double precision, caller's frame ------------- */

static double dpt_seg(double px, double py, double ax, double ay, double bx, double by)
{
    double ex = bx - ax, ey = by - ay, e2 = ex * ex + ey * ey;
    double t = e2 > 0.0 ? ((px - ax) * ex + (py - ay) * ey) / e2 : 0.0;
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    double dx = ax + t * ex - px, dy = ay + t * ey - py;
    return sqrt(dx * dx + dy * dy);
}

static double dorient(double ax, double ay, double bx, double by, double cx, double cy)
{
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
}

/* distance between two segments; 0 when they meet */
static double dseg_seg(const double *p, const double *q)
{
    double o1 = dorient(p[0], p[1], p[2], p[3], q[0], q[1]);
    double o2 = dorient(p[0], p[1], p[2], p[3], q[2], q[3]);
    double o3 = dorient(q[0], q[1], q[2], q[3], p[0], p[1]);
    double o4 = dorient(q[0], q[1], q[2], q[3], p[2], p[3]);
    if (((o1 > 0) != (o2 > 0)) && ((o3 > 0) != (o4 > 0)) && o1 != 0 && o2 != 0 &&
        o3 != 0 && o4 != 0) {
        return 0.0;
    }
    double m = dpt_seg(p[0], p[1], q[0], q[1], q[2], q[3]);
    m = fmin(m, dpt_seg(p[2], p[3], q[0], q[1], q[2], q[3]));
    m = fmin(m, dpt_seg(q[0], q[1], p[0], p[1], p[2], p[3]));
    return fmin(m, dpt_seg(q[2], q[3], p[0], p[1], p[2], p[3]));
}

static int dinside(const struct vigil_pt *v, uint16_t n, double x, double y)
{
    int in = 0;
    for (uint16_t i = 0, j = (uint16_t)(n - 1u); i < n; j = i++) {
        double ay = v[j].y, by = v[i].y;
        if ((ay <= y) != (by <= y)) {
            double cx = v[j].x + (y - ay) * ((double)v[i].x - v[j].x) / (by - ay);
            if (cx > x) {
                in = !in;
            }
        }
    }
    return in;
}

/* least distance from segment s (caller frame) to any edge of polygon v */
static double dseg_poly(const double *s, const struct vigil_pt *v, uint16_t n)
{
    double m = INFINITY;
    for (uint16_t i = 0, j = (uint16_t)(n - 1u); i < n; j = i++) {
        double e[4] = {v[j].x, v[j].y, v[i].x, v[i].y};
        m = fmin(m, dseg_seg(s, e));
    }
    return m;
}

/* Is some edge of polygon v nearer than r to the point (x, y)? The same
 * answer as dseg_poly(point) < r, without the double-precision distance
 * for edges whose bounding box is already r away (cheap on the target). */
static int dnear_edge(const struct vigil_pt *v, uint16_t n, double x, double y, double r)
{
    double s[4] = {x, y, x, y};
    for (uint16_t i = 0, j = (uint16_t)(n - 1u); i < n; j = i++) {
        double lx = fmin(v[i].x, v[j].x), hx = fmax(v[i].x, v[j].x);
        double ly = fmin(v[i].y, v[j].y), hy = fmax(v[i].y, v[j].y);
        if (x < lx - r || x > hx + r || y < ly - r || y > hy + r) {
            continue; /* farther than r */
        }
        double e[4] = {v[j].x, v[j].y, v[i].x, v[i].y};
        if (dseg_seg(s, e) < r) {
            return 1;
        }
    }
    return 0;
}

/* polygon v's bounding box grown by r: does it hold (x, y)? */
static int dnear(const struct vigil_pt *v, uint16_t n, double x, double y, double r)
{
    double lx = v[0].x, hx = lx, ly = v[0].y, hy = ly;
    for (uint16_t i = 1; i < n; i++) {
        lx = fmin(lx, v[i].x);
        hx = fmax(hx, v[i].x);
        ly = fmin(ly, v[i].y);
        hy = fmax(hy, v[i].y);
    }
    return x >= lx - r && x <= hx + r && y >= ly - r && y <= hy + r;
}

/* Is (x, y) open (inside the area, outside every obstacle) and at least r
 * from every edge? (cheap on the target: far polygons are skipped) */
static int dopen_far(const struct poly_case *c, double x, double y, double r)
{
    if (!dinside(c->area, c->n_area, x, y) || dnear_edge(c->area, c->n_area, x, y, r)) {
        return 0;
    }
    uint16_t at = 0;
    for (uint16_t k = 0; k < c->n_obst; at = (uint16_t)(at + c->obst_n[k++])) {
        if (!dnear(c->obst + at, c->obst_n[k], x, y, r)) {
            continue;
        }
        if (dinside(c->obst + at, c->obst_n[k], x, y) ||
            dnear_edge(c->obst + at, c->obst_n[k], x, y, r)) {
            return 0;
        }
    }
    return 1;
}

/* Is (x, y) inside the area and outside every obstacle? */
static int dfree(const struct poly_case *c, double x, double y)
{
    int f = dinside(c->area, c->n_area, x, y);
    uint16_t at = 0;
    for (uint16_t k = 0; k < c->n_obst; k++) {
        if (dinside(c->obst + at, c->obst_n[k], x, y)) {
            f = 0;
        }
        at = (uint16_t)(at + c->obst_n[k]);
    }
    return f;
}

/* Every segment: no edge crossed or nearer than clearance, inside the area,
 * outside every obstacle (exact: a segment that meets no edge lies on one
 * side of each, so its midpoint decides). */
static void check_segments(const struct poly_case *c, const struct vigil_path *p,
                           const struct vigil_plan_stats *st)
{
    double ox = st->origin_x, oy = st->origin_y;
    double need = c->clearance - 1e-4 * (1.0 + c->clearance);
    for (uint16_t i = 0; i + 1u < p->n; i++) {
        double s[4] = {ox + p->pt[i].x, oy + p->pt[i].y, ox + p->pt[i + 1].x, oy + p->pt[i + 1].y};
        double m = dseg_poly(s, c->area, c->n_area);
        uint16_t at = 0;
        for (uint16_t k = 0; k < c->n_obst; k++) {
            m = fmin(m, dseg_poly(s, c->obst + at, c->obst_n[k]));
            at = (uint16_t)(at + c->obst_n[k]);
        }
        if (!(m > 0.0) || m < need) {
            fail_msg("%s: segment %u (%.3f %.3f)-(%.3f %.3f) is %.4f m from an edge "
                     "(clearance %.3f)", c->name, (unsigned)i, s[0], s[1], s[2], s[3], m, c->clearance);
        }
        if (!dfree(c, 0.5 * (s[0] + s[2]), 0.5 * (s[1] + s[3]))) {
            fail_msg("%s: segment %u lies outside the area or inside an obstacle", c->name, (unsigned)i);
        }
    }
}

static void check_closed(const struct vigil_path *p)
{
    assert_true(p->n >= 3);
    assert_true(p->pt[0].x == p->pt[p->n - 1u].x && p->pt[0].y == p->pt[p->n - 1u].y);
}

/* The path contract of plan.h (sweep): no segment retraces the one before it (a
 * heading change within about 1 degree of 180), closing vertex included.
 * Such a fold stalls a UAV that aims past the vertex it reaches. */
static void check_no_fold(const char *name, const struct vigil_path *p)
{
    for (uint16_t i = 0; i + 1u < p->n; i++) {
        struct vigil_pt a = p->pt[i == 0 ? p->n - 2u : i - 1u], v = p->pt[i], b = p->pt[i + 1u];
        double ux = (double)v.x - a.x, uy = (double)v.y - a.y;
        double wx = (double)b.x - v.x, wy = (double)b.y - v.y;
        double dot = ux * wx + uy * wy, cr = ux * wy - uy * wx;
        if (dot < 0.0 && fabs(cr) <= 0.02 * -dot) {
            fail_msg("%s: the path folds back on itself at vertex %u of %u: (%.3f, %.3f) "
                     "(%.3f, %.3f) (%.3f, %.3f)", name, (unsigned)i, (unsigned)p->n,
                     (double)a.x, (double)a.y, (double)v.x, (double)v.y, (double)b.x,
                     (double)b.y);
        }
    }
}

/* Fine sample (c / 4): every free point at least clearance + m + h from
 * every edge (so in F, h from F's boundary) is within c + h / sqrt 2 of the
 * path (plan.h's guarantee for sweep; h = stats.sample); returns the share within c. */
static double check_coverage(const struct poly_case *c, const struct vigil_path *p,
                             const struct vigil_plan_stats *st)
{
    double lx = c->area[0].x, hx = lx, ly = c->area[0].y, hy = ly;
    for (uint16_t i = 0; i < c->n_area; i++) {
        lx = fmin(lx, c->area[i].x);
        hx = fmax(hx, c->area[i].x);
        ly = fmin(ly, c->area[i].y);
        hy = fmax(hy, c->area[i].y);
    }
    double ext = fmax(hx - lx, hy - ly), m = 8.0 * fmax(1e-5 * ext, 1e-5);
    double step = st->c / 4.0, h = st->sample, bound = st->c + h * 0.70711 + 1e-3;
    unsigned n = 0, within = 0;
    uint16_t hit = 0;
    static uint16_t rowseg[VIGIL_PATH_MAX_PTS];
    for (double y = ly + 0.37 * step; y < hy; y += step) {
        /* the segments within bound of this row in y (no other can be) */
        uint16_t nrow = 0;
        for (uint16_t i = 0; i + 1u < p->n; i++) {
            double y0 = st->origin_y + p->pt[i].y, y1 = st->origin_y + p->pt[i + 1].y;
            if (fmin(y0, y1) - bound <= y && fmax(y0, y1) + bound >= y) {
                rowseg[nrow++] = i;
            }
        }
        for (double x = lx + 0.61 * step; x < hx; x += step) {
            if (!dopen_far(c, x, y, c->clearance + m + h)) {
                continue;
            }
            /* the segment that covered the previous point first (cheap on
             * the target), the whole path only when that one is too far */
            double ox = st->origin_x, oy = st->origin_y, dp = INFINITY;
            if (hit + 1u < p->n) {
                dp = dpt_seg(x, y, ox + p->pt[hit].x, oy + p->pt[hit].y,
                             ox + p->pt[hit + 1].x, oy + p->pt[hit + 1].y);
            }
            if (dp > st->c) {
                dp = INFINITY;
                for (uint16_t k = 0; k < nrow; k++) {
                    uint16_t i = rowseg[k];
                    double di = dpt_seg(x, y, ox + p->pt[i].x, oy + p->pt[i].y,
                                        ox + p->pt[i + 1].x, oy + p->pt[i + 1].y);
                    if (di < dp) {
                        dp = di;
                        hit = i;
                    }
                }
            }
            n++;
            within += dp <= st->c;
            if (dp > bound) {
                fail_msg("%s: point (%.2f, %.2f) is %.3f m from the path (c %.3f, bound %.3f)",
                         c->name, x, y, dp, st->c, bound);
            }
        }
    }
    assert_true(n > 0);
    return (double)within / n;
}

static void plan_and_check(const struct poly_case *c)
{
    struct vigil_plan_cfg cfg = pc_cfg(c);
    struct vigil_plan_stats st;
    int rc = poly_plan(&cfg, &ws, &path, &st);
    if (rc != 0) {
        fail_msg("%s: rc %d (%s)", c->name, rc, vigil_plan_why(&ws));
    }
    check_closed(&path);
    check_no_fold(c->name, &path);
    check_segments(c, &path, &st);
    double share = check_coverage(c, &path, &st);
    assert_true(share > 0.99);
    assert_true(st.q > 0.0f && st.q < 1.2f);
    assert_true(st.turns >= 2u && st.points == path.n);
    assert_true(fabsf(st.length - vigil_path_length(&path)) < 1e-3f * st.length);
    assert_true(st.time > st.length / cfg.speed);
    /* without repair: no spur, and at least the repaired plan's uncovered
     * area (the samples a spur would have fixed count instead) */
    struct vigil_plan_stats sn;
    cfg.no_repair = 1u;
    assert_int_equal(poly_plan(&cfg, &ws, &path2, &sn), 0);
    check_closed(&path2);
    check_no_fold(c->name, &path2);
    assert_int_equal(sn.spurs, 0);
    assert_int_equal(sn.bends, 0);
    assert_true(sn.a_uncov >= st.a_uncov);
}

static void named_cases(void **state)
{
    (void)state;
    for (int k = 0; k < PC_NAMED; k++) {
        pc_named(k, &pc);
        plan_and_check(&pc);
    }
}

static void random_layouts(void **state)
{
    (void)state;
    unsigned planned = 0;
    unsigned tried = 0;
    for (uint32_t k = TEST_POLY_FIRST; k < TEST_POLY_RANDOM; k += TEST_POLY_STRIDE) {
        tried++;
        pc_random(k, &pc);
        struct vigil_plan_cfg cfg = pc_cfg(&pc);
        struct vigil_plan_stats st;
        int rc = poly_plan(&cfg, &ws, &path, &st);
        if (rc == VIGIL_ERR_INFEASIBLE) {
            continue; /* split free space: refused, with the cause */
        }
        if (rc != 0) {
            fail_msg("random %u: rc %d (%s)", (unsigned)k, rc, vigil_plan_why(&ws));
        }
        planned++;
        check_closed(&path);
        char nm[24] = "random";
        nm[6] = (char)('0' + k / 100u % 10u);
        nm[7] = (char)('0' + k / 10u % 10u);
        nm[8] = (char)('0' + k % 10u);
        nm[9] = '\0';
        pc.name = nm; /* every check's message names the layout */
        check_no_fold(nm, &path);
        check_segments(&pc, &path, &st);
        (void)check_coverage(&pc, &path, &st);
    }
    assert_true(tried > 0 && planned >= (tried + 1u) / 2u);
}

/* Plan pc, check the plan (closed, no fold, segments, coverage) into *st;
 * then plan it without repair into *sn. */
static void plan_checked_and_bare(struct vigil_plan_stats *st, struct vigil_plan_stats *sn)
{
    struct vigil_plan_cfg cfg = pc_cfg(&pc);
    assert_int_equal(poly_plan(&cfg, &ws, &path, st), 0);
    check_closed(&path);
    check_no_fold(pc.name, &path);
    check_segments(&pc, &path, st);
    (void)check_coverage(&pc, &path, st);
    cfg.no_repair = 1u;
    assert_int_equal(poly_plan(&cfg, &ws, &path2, sn), 0);
}

/* Inset lane ends (step 1b in docs/design/plan.md): on a rectangle, turned or not, with
 * lateral overlap, each lane stops sqrt(c^2 - (H / 2n)^2) short of F's
 * edge at the walls it meets (n = ceil(H / s) lanes H / n apart across
 * the height H), and nothing needs repair: the insets alone keep every
 * sample of F within c. */
static void lane_ends_inset(void **state)
{
    (void)state;
    const float turn[2] = {0.0f, 0.3f};
    for (int t = 0; t < 2; t++) {
        memset(&pc, 0, sizeof pc);
        pc.name = "inset";
        const float w = 120.0f, hgt = 50.0f, ct = cosf(turn[t]), st = sinf(turn[t]);
        const float corner[4][2] = {{0, 0}, {w, 0}, {w, hgt}, {0, hgt}};
        for (uint16_t i = 0; i < 4u; i++) {
            pc.area[i].x = 10.0f + corner[i][0] * ct - corner[i][1] * st;
            pc.area[i].y = 20.0f + corner[i][0] * st + corner[i][1] * ct;
        }
        pc.n_area = 4;
        pc.z = 10.0f;
        pc.theta = 0.5f; /* c = 5.46 m */
        pc.clearance = 1.0f;
        pc.overlap = 0.3f;
        struct vigil_plan_stats sp, sn;
        plan_checked_and_bare(&sp, &sn);
        assert_int_equal(sp.spurs, 0);
        assert_int_equal(sp.bends, 0);
        /* lanes along the long side or the short one */
        float da = sp.angle - turn[t];
        bool along = fabsf(cosf(da)) > 0.999f;
        assert_true(along || fabsf(sinf(da)) > 0.999f);
        float len = along ? w : hgt, across = along ? hgt : w;
        float n = ceilf(across / (2.0f * sp.c * (1.0f - pc.overlap)));
        float hb = across / (2.0f * n), inset = sqrtf(sp.c * sp.c - hb * hb);
        float lo = INFINITY, hi = -INFINITY, ca = cosf(sp.angle), sa = sinf(sp.angle);
        for (uint16_t i = 0; i < path.n; i++) {
            float x = path.pt[i].x * ca + path.pt[i].y * sa;
            lo = x < lo ? x : lo;
            hi = x > hi ? x : hi;
        }
        float dm = pc.clearance + 8.0f * 1e-5f * len; /* F's edge: d = clearance + m */
        assert_true(inset > 1.0f);
        assert_true(hi - lo <= len - 2.0f * (dm + 0.99f * inset));
        assert_true(hi - lo >= len - 2.0f * (dm + inset) - 0.01f);
    }
}

/* A long sliver under an obstacle's sloped underside, along the lanes (the
 * lane below sees up to c, the one above is cut by the obstacle): one
 * spur whose tip runs along the sliver covers it. With a short crossing
 * per spur this plan took 8 spurs (T 386 s against 314 s). */
static void long_sliver_few_spurs(void **state)
{
    (void)state;
    static const float area[] = {0, 0, 200, 0, 200, 30, 0, 30};
    static const float slope[] = {40, 22, 160, 16, 160, 26, 40, 26};
    memset(&pc, 0, sizeof pc);
    pc.name = "sliver";
    pc_set_area(&pc, area, 4);
    pc_add_poly(&pc, slope, 4);
    pc.z = 5.0f;
    pc.theta = 0.4636476f; /* tan = 0.5: c = 2.5 m, lanes 5 m apart */
    struct vigil_plan_stats st, sn;
    plan_checked_and_bare(&st, &sn);
    /* the sweep alone leaves the sliver: more than 20 m^2 */
    assert_true(sn.a_uncov > 20.0f);
    assert_true(st.spurs >= 1u && st.spurs <= 2u);
}

/* A trapezoid whose slanted sides meet the lanes at 37 degrees: every
 * second lane gap there has no connector and leaves a sliver beside the
 * lane end. Lane-end bends (the arriving connector runs on along the edge
 * and rejoins the lane, about one turn each) close them; with spurs only
 * this plan took 6 spurs (T 460 s against 428 s). */
static void oblique_ends_bent(void **state)
{
    (void)state;
    static const float area[] = {0, 0, 200, 0, 120, 60, 80, 60};
    memset(&pc, 0, sizeof pc);
    pc.name = "trapezoid";
    pc_set_area(&pc, area, 4);
    pc.z = 5.0f;
    pc.theta = 0.4636476f; /* tan = 0.5: c = 2.5 m, lanes 5 m apart */
    struct vigil_plan_stats st, sn;
    plan_checked_and_bare(&st, &sn);
    /* the sweep alone leaves the slivers: more than 5 m^2 */
    assert_true(sn.a_uncov > 5.0f);
    assert_int_equal(sn.bends, 0);
    assert_true(st.bends >= 3u && st.spurs <= 2u);
    /* a bend adds at most three turns, a spur at most four */
    assert_true(st.turns <= sn.turns + 3u * st.bends + 4u * st.spurs);
}

/* Random layout 99: the tour of one sweep direction keeps a fold that no
 * side step fits, and after repair it is the cheapest candidate; the plan
 * must take the cheapest one without a fold instead. */
static void folded_candidate_loses(void **state)
{
    (void)state;
    pc_random(99u, &pc);
    struct vigil_plan_cfg cfg = pc_cfg(&pc);
    struct vigil_plan_stats st;
    assert_int_equal(poly_plan(&cfg, &ws, &path, &st), 0);
    check_closed(&path);
    check_no_fold("random99", &path);
    check_segments(&pc, &path, &st);
    (void)check_coverage(&pc, &path, &st);
}

static void clearance_kept(void **state)
{
    (void)state;
    pc_named(0, &pc);
    pc.clearance = 4.0f;
    plan_and_check(&pc);
}

/* Random layout 141: three obstacles and the area's edge close off a
 * pocket of F (37 m^2; every gap under 2 clearance). On the host no
 * repaired candidate's path comes within c of all of it and no route
 * reaches the rest: the plan is refused with the cause, not returned with
 * the pocket silently unreached (a point 25 m from the path). On the M4, whose libm turns the lanes a few ulp differently,
 * another candidate sees all of the pocket from outside: then the plan
 * must pass every check. Unrepaired, the pocket counts as uncovered, or
 * the tour cannot join a lane crossing it: both name the split. */
static void sealed_pocket_refused(void **state)
{
    (void)state;
    pc_random(141u, &pc);
    struct vigil_plan_cfg cfg = pc_cfg(&pc);
    struct vigil_plan_stats st;
    path.n = 7u;
    int rp = poly_plan(&cfg, &ws, &path, &st);
    if (rp == 0) {
        /* a candidate whose path sees all of the pocket from outside */
        check_closed(&path);
        check_segments(&pc, &path, &st);
        (void)check_coverage(&pc, &path, &st);
        return;
    }
    assert_int_equal(rp, VIGIL_ERR_INFEASIBLE);
    assert_string_equal(vigil_plan_why(&ws), "open space split by a passage narrower than 2 clearance");
    assert_int_equal(path.n, 7u); /* untouched */
    cfg.no_repair = 1u;
    int rc = poly_plan(&cfg, &ws, &path, &st);
    if (rc == 0) {
        assert_true(st.a_uncov > 100.0f);
    } else {
        assert_int_equal(rc, VIGIL_ERR_INFEASIBLE);
        assert_int_equal(path.n, 7u);
    }
}

static void deterministic_and_local_frame(void **state)
{
    (void)state;
    pc_named(1, &pc);
    struct vigil_plan_cfg cfg = pc_cfg(&pc);
    struct vigil_plan_stats s1, s2;
    assert_int_equal(poly_plan(&cfg, &ws, &path, &s1), 0);
    memset(&ws, 0xA5, sizeof ws);
    assert_int_equal(poly_plan(&cfg, &ws, &path2, &s2), 0);
    assert_int_equal(path.n, path2.n);
    assert_memory_equal(path.pt, path2.pt, path.n * sizeof path.pt[0]);
    assert_memory_equal(&s1, &s2, sizeof s1);
    /* the same layout at UTM magnitude (all values multiples of 0.5 m, so
     * exact in float): the local-frame plan is the same bit for bit */
    static struct poly_case far;
    far = pc;
    for (uint16_t i = 0; i < far.n_area; i++) {
        far.area[i].x += 5.0e6f;
        far.area[i].y += 5.0e6f;
    }
    for (uint16_t i = 0; i < 8; i++) {
        far.obst[i].x = roundf(far.obst[i].x) + 5.0e6f;
        far.obst[i].y = roundf(far.obst[i].y) + 5.0e6f;
        pc.obst[i].x = roundf(pc.obst[i].x);
        pc.obst[i].y = roundf(pc.obst[i].y);
    }
    cfg = pc_cfg(&pc);
    assert_int_equal(poly_plan(&cfg, &ws, &path, &s1), 0);
    cfg = pc_cfg(&far);
    assert_int_equal(poly_plan(&cfg, &ws, &path2, &s2), 0);
    assert_true(s2.origin_x == 5.0e6f && s2.origin_y == 5.0e6f);
    assert_int_equal(path.n, path2.n);
    assert_memory_equal(path.pt, path2.pt, path.n * sizeof path.pt[0]);
    check_segments(&far, &path2, &s2);
}

/* A wall 5 mm thick right across the area (test_plan.c's thin wall in
 * polygon form): never dropped, so the two halves are refused as split. */
static void thin_wall_is_refused(void **state)
{
    (void)state;
    memset(&pc, 0, sizeof pc);
    pc.name = "thinwall";
    static const float a[] = {0, 0, 300, 0, 300, 200, 0, 200};
    static const float w[] = {150, -1, 150.005f, -1, 150.005f, 201, 150, 201};
    pc_set_area(&pc, a, 4);
    pc_add_poly(&pc, w, 4);
    pc.z = 10.0f;
    pc.theta = 0.5f;
    struct vigil_plan_cfg cfg = pc_cfg(&pc);
    struct vigil_plan_stats st;
    vigil_path_clear(&path);
    assert_int_equal(poly_plan(&cfg, &ws, &path, &st), VIGIL_ERR_INFEASIBLE);
    assert_string_equal(vigil_plan_why(&ws),
                        "open space split by a passage narrower than 2 clearance");
    assert_int_equal(path.n, 0); /* untouched */
    /* with a door 6 m wide and clearance 2 m the far side is flown */
    static const float w1[] = {150, -1, 150.005f, -1, 150.005f, 120, 150, 120};
    static const float w2[] = {150, 126, 150.005f, 126, 150.005f, 201, 150, 201};
    pc.n_obst = 0;
    pc_add_poly(&pc, w1, 4);
    pc_add_poly(&pc, w2, 4);
    pc.clearance = 2.0f;
    plan_and_check(&pc);
    /* a door 3.9 m wide is narrower than 2 clearance: refused */
    pc.n_obst = 0;
    static const float w3[] = {150, 123.9f, 150.005f, 123.9f, 150.005f, 201, 150, 201};
    pc_add_poly(&pc, w1, 4);
    pc_add_poly(&pc, w3, 4);
    cfg = pc_cfg(&pc);
    assert_int_equal(poly_plan(&cfg, &ws, &path, &st), VIGIL_ERR_INFEASIBLE);
}

static void expect(const struct vigil_plan_cfg *cfg, int code, const char *why)
{
    static struct vigil_path keep;
    vigil_path_clear(&keep);
    int rc = poly_plan(cfg, &ws, &keep, NULL);
    if (rc != code || strcmp(vigil_plan_why(&ws), why) != 0) {
        fail_msg("expected %d (%s), got %d (%s)", code, why, rc, vigil_plan_why(&ws));
    }
    assert_int_equal(keep.n, 0);
    assert_true(strlen(vigil_strerror(rc)) > 3);
    assert_string_not_equal(vigil_strerror(rc), "unknown error");
}

static void bad_inputs(void **state)
{
    (void)state;
    static const float sq4[] = {0, 0, 100, 0, 100, 100, 0, 100};
    memset(&pc, 0, sizeof pc);
    pc.name = "bad";
    pc_set_area(&pc, sq4, 4);
    pc.z = 10.0f;
    pc.theta = 0.5f;
    struct vigil_plan_cfg cfg = pc_cfg(&pc);
    assert_int_equal(poly_plan(NULL, &ws, &path, NULL), VIGIL_ERR_INVAL);
    assert_int_equal(poly_plan(&cfg, NULL, &path, NULL), VIGIL_ERR_INVAL);
    struct vigil_plan_cfg b = cfg;
    b.area = NULL;
    expect(&b, VIGIL_ERR_INVAL, "NULL area or obstacle array");
    b = cfg;
    b.n_area = 2;
    expect(&b, VIGIL_ERR_POLY_FEW, "area: fewer than 3 vertices");
    /* duplicate vertex */
    static struct vigil_pt dup[5] = {{0, 0}, {100, 0}, {100, 100}, {100, 100}, {0, 100}};
    b = cfg;
    b.area = dup;
    b.n_area = 5;
    expect(&b, VIGIL_ERR_POLY_DUP, "area: two vertices coincide");
    /* bow tie */
    static struct vigil_pt bow[4] = {{0, 0}, {100, 100}, {100, 0}, {0, 60}};
    b.area = bow;
    b.n_area = 4;
    expect(&b, VIGIL_ERR_POLY_SELF, "area: two edges cross or touch");
    /* collinear: zero area */
    static struct vigil_pt flat[3] = {{0, 0}, {50, 0}, {100, 1e-4f}};
    b.area = flat;
    b.n_area = 3;
    expect(&b, VIGIL_ERR_POLY_AREA, "area: area below tolerance x half the perimeter");
    /* non-finite */
    static struct vigil_pt nan_a[4] = {{0, 0}, {100, 0}, {100, 100}, {0, 100}};
    nan_a[2].x = NAN;
    b.area = nan_a;
    b.n_area = 4;
    expect(&b, VIGIL_ERR_NONFINITE, "area: non-finite vertex");
    b = cfg;
    b.z = INFINITY;
    expect(&b, VIGIL_ERR_NONFINITE,
           "non-finite z, theta, a_max, overlap, clearance, speed or turn_s");
    /* over limits */
    static struct vigil_pt many[VIGIL_POLY_MAX_VERTS + 1];
    for (uint16_t i = 0; i <= VIGIL_POLY_MAX_VERTS; i++) {
        float t = 6.2831853f * (float)i / (float)(VIGIL_POLY_MAX_VERTS + 1);
        many[i].x = 50.0f * cosf(t);
        many[i].y = 50.0f * sinf(t);
    }
    b = cfg;
    b.area = many;
    b.n_area = VIGIL_POLY_MAX_VERTS + 1;
    expect(&b, VIGIL_ERR_LIMIT, "area: more vertices than VIGIL_POLY_MAX_VERTS");
    b = cfg;
    static uint16_t nn[VIGIL_POLY_MAX_OBST + 1];
    b.obst_n = nn;
    b.obst = many;
    b.n_obst = VIGIL_POLY_MAX_OBST + 1;
    expect(&b, VIGIL_ERR_LIMIT, "more obstacles than VIGIL_POLY_MAX_OBST");
    /* bad obstacles */
    static uint16_t n3 = 3, n4 = 4;
    b = cfg;
    b.obst = bow;
    b.obst_n = &n4;
    b.n_obst = 1;
    expect(&b, VIGIL_ERR_POLY_SELF, "obstacle 0: two edges cross or touch");
    b.obst = dup;
    expect(&b, VIGIL_ERR_POLY_DUP, "obstacle 0: two vertices coincide");
    b.obst = flat;
    b.obst_n = &n3;
    expect(&b, VIGIL_ERR_POLY_AREA, "obstacle 0: area below tolerance x half the perimeter");
    b.obst_n = &n4;
    b.obst = nan_a;
    expect(&b, VIGIL_ERR_NONFINITE, "obstacle: non-finite vertex");
    static uint16_t n2 = 2;
    b.obst = dup;
    b.obst_n = &n2;
    expect(&b, VIGIL_ERR_POLY_FEW, "obstacle 0: fewer than 3 vertices");
    /* the text names which obstacle: the twelfth of twelve folds back */
    static struct vigil_pt row[12 * 4];
    static uint16_t row_n[12];
    for (uint16_t i = 0; i < 12u; i++) {
        const float x = 5.0f + 7.0f * (float)i;
        const struct vigil_pt box[4] = {{x, 40}, {x + 3, 40}, {x + 3, 45}, {x, 45}};
        for (uint16_t k = 0; k < 4u; k++) {
            row[4u * i + k] = box[k];
        }
        row_n[i] = 4;
    }
    row[4u * 11u + 2u] = row[4u * 11u]; /* (x, 40) twice */
    b.obst = row;
    b.obst_n = row_n;
    b.n_obst = 12;
    expect(&b, VIGIL_ERR_POLY_DUP, "obstacle 11: two vertices coincide");
    /* ranges */
    b = cfg;
    b.overlap = 0.95f;
    expect(&b, VIGIL_ERR_RANGE, "overlap outside [0, 0.9]");
    b = cfg;
    b.theta = 1.6f;
    expect(&b, VIGIL_ERR_RANGE, "theta outside (0, pi/2) or a_max < 0");
    b = cfg;
    b.clearance = -1.0f;
    expect(&b, VIGIL_ERR_RANGE, "clearance < 0, speed <= 0 or turn_s < 0");
    b = cfg;
    b.z = 3e38f;
    b.a_max = 3.4e38f;
    b.theta = 1.0f;
    expect(&b, VIGIL_ERR_RANGE, "c(z) larger than VIGIL_POLY_MAX_EXTENT (z tan theta overflows)");
    b = cfg;
    b.z = 0.0f;
    expect(&b, VIGIL_ERR_INFEASIBLE, "c(z) = 0: z <= 0 or z > a_max");
    static struct vigil_pt huge[4] = {{0, 0}, {1e30f, 0}, {1e30f, 1e30f}, {0, 1e30f}};
    b = cfg;
    b.area = huge;
    expect(&b, VIGIL_ERR_RANGE, "area wider than VIGIL_POLY_MAX_EXTENT");
    b = cfg;
    b.z = 0.01f;
    expect(&b, VIGIL_ERR_LIMIT, "more lane lines than VIGIL_POLY_MAX_LANES (c too small for the area)");
    /* an obstacle covering the whole area */
    static struct vigil_pt cover[4] = {{-10, -10}, {110, -10}, {110, 110}, {-10, 110}};
    b = cfg;
    b.obst = cover;
    b.obst_n = &n4;
    b.n_obst = 1;
    expect(&b, VIGIL_ERR_INFEASIBLE, "no lane: no point of the area is clearance from every edge");
    /* vigil_plan_check_poly on its own */
    const char *why = NULL;
    assert_int_equal(vigil_plan_check_poly(bow, 4, &why), VIGIL_ERR_POLY_SELF);
    assert_string_equal(why, "two edges cross or touch");
    assert_int_equal(vigil_plan_check_poly(sq4 == NULL ? NULL : nan_a, 4, &why), VIGIL_ERR_NONFINITE);
    assert_int_equal(vigil_plan_check_poly(cover, 4, &why), 0);
    assert_string_equal(why, "ok");
    assert_string_equal(vigil_strerror(VIGIL_ERR_POLY_SELF), "polygon is self-intersecting");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(bad_inputs),
        cmocka_unit_test(thin_wall_is_refused),
        cmocka_unit_test(deterministic_and_local_frame),
        cmocka_unit_test(named_cases),
        cmocka_unit_test(lane_ends_inset),
        cmocka_unit_test(long_sliver_few_spurs),
        cmocka_unit_test(oblique_ends_bent),
        cmocka_unit_test(folded_candidate_loses),
        cmocka_unit_test(clearance_kept),
        cmocka_unit_test(sealed_pocket_refused),
        cmocka_unit_test(random_layouts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
