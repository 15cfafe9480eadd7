/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for firmware/plan/plan.c (and the parts of firmware/path.c it relies on):
 * closed paths, free-space-only segments, completeness on a sampling grid,
 * quality of both decompositions, errors, and seeded random layouts. */
#include "vt.h"
#include "vigil/err.h"
#include "vigil/path.h"
#include "vigil/plan.h"
#include "vigil/rng.h"
#include "plan_cases.h"

#define N_RANDOM 200u

/* big structs live here rather than on the target's stack */
static struct vigil_plan_ws ws;
static struct vigil_path path, path2;
#define FLOOD_MAX ((2 * VIGIL_PLAN_MAX_OBST + 1) * (2 * VIGIL_PLAN_MAX_OBST + 1))
static uint8_t flood_grid[FLOOD_MAX];
static uint32_t flood_stack[FLOOD_MAX];

static float tol_of(const struct vigil_plan_cfg *cfg)
{
    return (float)VIGIL_PLAN_TOL_PPM * 1e-6f *
           fmaxf(cfg->area.x1 - cfg->area.x0, cfg->area.y1 - cfg->area.y0);
}

static float gap_of(const struct vigil_plan_cfg *cfg)
{
    return (float)VIGIL_PLAN_GAP_PPM * 1e-6f *
           fmaxf(cfg->area.x1 - cfg->area.x0, cfg->area.y1 - cfg->area.y0);
}

static float pt_seg_dist2(struct vigil_pt q, struct vigil_pt a, struct vigil_pt b)
{
    float ex = b.x - a.x, ey = b.y - a.y, e2 = ex * ex + ey * ey;
    float t = e2 > 0.0f ? ((q.x - a.x) * ex + (q.y - a.y) * ey) / e2 : 0.0f;
    t = t < 0.0f ? 0.0f : (t > 1.0f ? 1.0f : t);
    float dx = a.x + t * ex - q.x, dy = a.y + t * ey - q.y;
    return dx * dx + dy * dy;
}

/* distance from q to the path (square roots are slow on the target) */
static float path_dist(const struct vigil_path *p, struct vigil_pt q)
{
    float best = INFINITY;
    for (uint16_t i = 0; i + 1u < p->n; i++) {
        float d2 = pt_seg_dist2(q, p->pt[i], p->pt[i + 1u]);
        best = d2 < best ? d2 : best;
    }
    return sqrtf(best);
}

/* Distance from q to the nearest obstacle (0 inside one). */
static float obst_dist(const struct vigil_plan_cfg *cfg, struct vigil_pt q)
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
static void check_plan(const struct vigil_plan_cfg *cfg, const struct vigil_path *p,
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
            !vigil_plan_seg_clear(cfg, p->pt[i], p->pt[i + 1u], gap)) {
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
        assert_true(vigil_plan_seg_clear(cfg, d0, d1, gap));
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

static int plan(const struct vigil_plan_cfg *cfg, struct vigil_plan_stats *st)
{
    return vigil_plan(cfg, &ws, &path, st);
}

/* ---- named cases -------------------------------------------------------- */

static void named_cases_both_methods(void **state)
{
    (void)state;
    for (size_t k = 0; k < PLAN_N_CASES; k++) {
        const struct plan_case *pc = &plan_cases[k];
        float q[2];
        for (uint8_t m = 0; m < 2u; m++) {
            struct vigil_plan_cfg cfg = plan_case_cfg(pc, m);
            struct vigil_plan_stats st;
            int rc = plan(&cfg, &st);
            if (rc != VIGIL_OK) {
                fail_msg("%s/%u: %s (%s)", pc->name, (unsigned)m, vigil_strerror(rc),
                         vigil_plan_why(&ws));
            }
            check_plan(&cfg, &path, &st, 80u);
            q[m] = st.q;
        }
        if (!(q[1] >= q[0])) {
            fail_msg("%s: Q merged %g < Q paper %g", pc->name, (double)q[1], (double)q[0]);
        }
    }
}

static const struct plan_case *find_case(const char *name)
{
    for (size_t k = 0; k < PLAN_N_CASES; k++) {
        if (strcmp(plan_cases[k].name, name) == 0) {
            return &plan_cases[k];
        }
    }
    fail_msg("no case %s", name);
    return NULL;
}

static void free_areas_are_exact(void **state)
{
    (void)state;
    static const struct { const char *name; float a; } want[] = {
        {"empty", 1200.0f}, {"urban6", 1216.0f}, {"holes160", 13900.0f},
        {"touch", 1400.0f}, {"cross", 1370.0f}, {"overlap", 1305.0f},
        {"narrow", 840.0f},
    };
    for (size_t k = 0; k < sizeof want / sizeof want[0]; k++) {
        struct vigil_plan_cfg cfg = plan_case_cfg(find_case(want[k].name), VIGIL_PLAN_PAPER);
        struct vigil_plan_stats st;
        assert_int_equal(plan(&cfg, &st), VIGIL_OK);
        assert_near(st.a_free, want[k].a, 1e-2f);
    }
}

static void empty_rectangle_is_one_back_and_forth(void **state)
{
    (void)state;
    struct vigil_plan_cfg cfg = plan_case_cfg(find_case("empty"), VIGIL_PLAN_PAPER);
    struct vigil_plan_stats st;
    assert_int_equal(plan(&cfg, &st), VIGIL_OK);
    /* 40 / (2 * 2.071) -> 10 lanes of 30 m, 4 m apart, home along y = 0 */
    assert_int_equal(st.cells, 1);
    assert_near(st.length, 10.0f * 30.0f + 2.0f * 36.0f, 1e-3f);
    assert_int_equal(st.points, 21);
    assert_int_equal(st.turns, 20);
    cfg.method = VIGIL_PLAN_MERGED;
    assert_int_equal(plan(&cfg, &st), VIGIL_OK);
    assert_true(st.length <= 372.0f + 1e-3f);
}

static void urban_block_merged_beats_paper(void **state)
{
    (void)state;
    struct vigil_plan_cfg cfg = plan_case_cfg(find_case("urban6"), VIGIL_PLAN_PAPER);
    struct vigil_plan_stats sp, sm;
    assert_int_equal(plan(&cfg, &sp), VIGIL_OK);
    cfg.method = VIGIL_PLAN_MERGED;
    assert_int_equal(plan(&cfg, &sm), VIGIL_OK);
    assert_near(sp.c, 2.0710678f, 1e-5f);
    assert_true(sm.q > sp.q);
    assert_true(sm.cells < sp.cells);
}

/* Least distance from the path to the area's edge (at a vertex: the path is
 * inside) and, sampled every 5 cm, to the obstacles. */
static void path_clearance(const struct vigil_plan_cfg *cfg, const struct vigil_path *p,
                           float *edge, float *obst)
{
    *edge = INFINITY;
    *obst = INFINITY;
    for (uint16_t i = 0; i < p->n; i++) {
        struct vigil_pt v = p->pt[i];
        *edge = fminf(*edge, fminf(fminf(v.x - cfg->area.x0, cfg->area.x1 - v.x),
                                   fminf(v.y - cfg->area.y0, cfg->area.y1 - v.y)));
    }
    for (float s = 0.0f; s < vigil_path_length(p); s += 0.05f) {
        *obst = fminf(*obst, obst_dist(cfg, vigil_path_at(p, s)));
    }
}

/* Merged lanes end d = sqrt(c^2 - (s/2)^2) short of walls and the area's
 * edge, so the path keeps off them and is shorter than lanes to the edge. */
static void merged_paths_keep_off_walls(void **state)
{
    (void)state;
    struct vigil_plan_cfg cfg = plan_case_cfg(find_case("empty"), VIGIL_PLAN_MERGED);
    struct vigil_plan_stats st;
    float edge, obst;
    assert_int_equal(plan(&cfg, &st), VIGIL_OK);
    path_clearance(&cfg, &path, &edge, &obst);
    assert_true(edge >= 0.5f);          /* 10 lanes 4 m apart: d = 0.54 m */
    assert_true(st.length < 372.0f - 20.0f);
    cfg = plan_case_cfg(find_case("urban6"), VIGIL_PLAN_MERGED);
    assert_int_equal(plan(&cfg, &st), VIGIL_OK);
    path_clearance(&cfg, &path, &edge, &obst);
    assert_true(edge >= 0.5f);
    assert_true(obst >= 0.2f);
    cfg.method = VIGIL_PLAN_PAPER;      /* the paper's lanes run to the walls */
    assert_int_equal(plan(&cfg, &st), VIGIL_OK);
    path_clearance(&cfg, &path, &edge, &obst);
    assert_true(edge == 0.0f);
    assert_true(obst <= 1e-3f);
}

static void plans_are_deterministic(void **state)
{
    (void)state;
    struct vigil_plan_cfg cfg = plan_case_cfg(find_case("urban6"), VIGIL_PLAN_MERGED);
    struct vigil_plan_stats st;
    assert_int_equal(vigil_plan(&cfg, &ws, &path, &st), VIGIL_OK);
    assert_int_equal(vigil_plan(&cfg, &ws, &path2, &st), VIGIL_OK);
    assert_int_equal(path.n, path2.n);
    assert_memory_equal(path.pt, path2.pt, path.n * sizeof path.pt[0]);
}

/* ---- perimeter ---------------------------------------------------------- */

static void perimeter_mode_is_the_boundary(void **state)
{
    (void)state;
    struct vigil_plan_cfg cfg = plan_case_cfg(find_case("urban6"), VIGIL_PLAN_MERGED);
    cfg.mode = VIGIL_PLAN_PERIMETER;
    struct vigil_plan_stats st;
    assert_int_equal(plan(&cfg, &st), VIGIL_OK);
    assert_int_equal(path.n, 5);
    assert_near(st.length, 160.0f, 1e-4f);
    assert_near(st.q, 1.0f, 1e-6f);
    assert_int_equal(st.turns, 4);
    struct vigil_pt mid = vigil_path_at(&path, 60.0f);
    assert_near(mid.x, 40.0f, 1e-4f);
    assert_near(mid.y, 20.0f, 1e-4f);
    assert_near(vigil_path_locate(&path, mid), 60.0f, 1e-4f);
    cfg = plan_case_cfg(find_case("cross"), VIGIL_PLAN_PAPER);
    cfg.mode = VIGIL_PLAN_PERIMETER;
    assert_int_equal(plan(&cfg, &st), VIGIL_ERR_INFEASIBLE);
    assert_non_null(strstr(vigil_plan_why(&ws), "perimeter"));
}

/* ---- errors --------------------------------------------------------------- */

static void expect_error(const struct vigil_plan_cfg *cfg, int rc, const char *why)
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

static void errors_name_their_cause(void **state)
{
    (void)state;
    const struct plan_case *u = find_case("urban6");
    struct vigil_plan_cfg cfg = plan_case_cfg(u, VIGIL_PLAN_MERGED);
    struct vigil_rect all = {-1.0f, -1.0f, 41.0f, 41.0f};
    struct vigil_rect two[2] = {{-1.0f, -1.0f, 20.0f, 41.0f}, {19.0f, -5.0f, 45.0f, 45.0f}};
    struct vigil_rect wall = {19.0f, -1.0f, 21.0f, 41.0f};
    struct vigil_rect many[VIGIL_PLAN_MAX_OBST + 1];
    for (unsigned i = 0; i <= VIGIL_PLAN_MAX_OBST; i++) {
        many[i].x0 = (float)i;
        many[i].y0 = 1.0f;
        many[i].x1 = (float)i + 0.5f;
        many[i].y1 = 2.0f;
    }
    for (uint8_t m = 0; m < 2u; m++) {
        cfg = plan_case_cfg(u, m);
        cfg.obst = &all;
        cfg.n_obst = 1;
        expect_error(&cfg, VIGIL_ERR_INFEASIBLE, "cover");
        cfg.obst = two;
        cfg.n_obst = 2;
        expect_error(&cfg, VIGIL_ERR_INFEASIBLE, "cover");
        cfg.obst = &wall;
        cfg.n_obst = 1;
        expect_error(&cfg, VIGIL_ERR_INFEASIBLE, "not connected");
        cfg = plan_case_cfg(u, m);
        cfg.z = 10.5f; /* above a_max: c = 0 */
        expect_error(&cfg, VIGIL_ERR_INFEASIBLE, "c(z) = 0");
        cfg.z = 0.0f;
        expect_error(&cfg, VIGIL_ERR_INFEASIBLE, "c(z) = 0");
        cfg.z = -1.0f;
        expect_error(&cfg, VIGIL_ERR_INFEASIBLE, "c(z) = 0");
        cfg = plan_case_cfg(u, m);
        cfg.theta = 0.0f;
        expect_error(&cfg, VIGIL_ERR_RANGE, "theta");
        cfg.theta = 1.6f;
        expect_error(&cfg, VIGIL_ERR_RANGE, "theta");
        cfg = plan_case_cfg(u, m);
        cfg.obst = many;
        cfg.n_obst = VIGIL_PLAN_MAX_OBST + 1u;
        expect_error(&cfg, VIGIL_ERR_LIMIT, "VIGIL_PLAN_MAX_OBST");
        cfg = plan_case_cfg(u, m);
        cfg.z = NAN;
        expect_error(&cfg, VIGIL_ERR_NONFINITE, "non-finite");
        cfg = plan_case_cfg(u, m);
        struct vigil_rect bad = {5.0f, 5.0f, 5.0f, 9.0f};
        cfg.obst = &bad;
        cfg.n_obst = 1;
        expect_error(&cfg, VIGIL_ERR_RANGE, "obstacle");
        cfg = plan_case_cfg(u, m);
        cfg.area.x1 = cfg.area.x0;
        expect_error(&cfg, VIGIL_ERR_INVAL, "empty area");
        cfg = plan_case_cfg(u, m);
        cfg.obst = NULL;
        expect_error(&cfg, VIGIL_ERR_INVAL, "NULL");
        cfg = plan_case_cfg(u, m);
        cfg.method = 7;
        expect_error(&cfg, VIGIL_ERR_INVAL, "method");
    }
    /* a lattice of bars: more cells than the table holds */
    struct vigil_rect bars[16];
    for (unsigned i = 0; i < 8; i++) {
        struct vigil_rect v = {5.0f * (float)i + 6.0f, 1.0f, 5.0f * (float)i + 7.0f, 49.0f};
        struct vigil_rect h = {1.0f, 5.0f * (float)i + 6.0f, 49.0f, 5.0f * (float)i + 7.0f};
        bars[i] = v;
        bars[8 + i] = h;
    }
    for (uint8_t m = 0; m < 2u; m++) {
        cfg = plan_case_cfg(u, m);
        cfg.area.x1 = cfg.area.y1 = 50.0f;
        cfg.obst = bars;
        cfg.n_obst = 16;
        expect_error(&cfg, VIGIL_ERR_LIMIT, "VIGIL_PLAN_MAX_CELLS");
    }
    /* 1 km square, c = 0.41 m: about 1200 lanes, more than a path holds */
    cfg = plan_case_cfg(find_case("empty"), VIGIL_PLAN_MERGED);
    cfg.area.x1 = cfg.area.y1 = 1000.0f;
    cfg.z = 1.0f;
    expect_error(&cfg, VIGIL_ERR_LIMIT, "VIGIL_PATH_MAX_PTS");
    /* exactly the limit is fine */
    cfg = plan_case_cfg(u, VIGIL_PLAN_MERGED);
    cfg.obst = many;
    cfg.n_obst = VIGIL_PLAN_MAX_OBST;
    struct vigil_plan_stats st;
    assert_int_equal(plan(&cfg, &st), VIGIL_OK);
    assert_string_equal(vigil_plan_why(&ws), "ok");
    assert_int_equal(vigil_plan(NULL, &ws, &path, &st), VIGIL_ERR_INVAL);
    assert_int_equal(vigil_plan(&cfg, NULL, &path, &st), VIGIL_ERR_INVAL);
    assert_int_equal(vigil_plan(&cfg, &ws, NULL, &st), VIGIL_ERR_INVAL);
    assert_int_equal(vigil_plan(&cfg, &ws, &path, NULL), VIGIL_OK);
}

/* ---- helpers ---------------------------------------------------------------- */

static void helpers(void **state)
{
    (void)state;
    assert_near(vigil_plan_radius(5.0f, PLAN_PI_8, 10.0f), 2.0710678f, 1e-5f);
    assert_near(vigil_plan_radius(10.0f, PLAN_PI_8, 10.0f), 4.1421356f, 1e-5f);
    assert_true(vigil_plan_radius(10.01f, PLAN_PI_8, 10.0f) == 0.0f);
    assert_true(vigil_plan_radius(-1.0f, PLAN_PI_8, 10.0f) == 0.0f);
    assert_true(vigil_plan_radius(NAN, PLAN_PI_8, 10.0f) == 0.0f);
    assert_near(vigil_plan_lopt(1200.0f, 2.0f), 300.0f, 1e-4f);
    assert_true(vigil_plan_lopt(1200.0f, 0.0f) == 0.0f);
    assert_near(vigil_plan_quality(1200.0f, 2.0f, 600.0f), 0.5f, 1e-6f);
    assert_true(vigil_plan_quality(1200.0f, 2.0f, 0.0f) == 0.0f);

    struct vigil_rect ob[2] = {{10.0f, 10.0f, 20.0f, 20.0f}, {20.0f, 20.0f, 30.0f, 30.0f}};
    struct vigil_plan_cfg cfg = plan_case_cfg(find_case("empty"), VIGIL_PLAN_PAPER);
    cfg.area.y1 = 40.0f;
    cfg.obst = ob;
    cfg.n_obst = 2;
    struct vigil_plan_stats st;
    assert_int_equal(plan(&cfg, &st), VIGIL_OK); /* the free-space test needs ws */
    struct vigil_pt a = {0.0f, 15.0f}, b = {40.0f, 15.0f};
    assert_false(vigil_plan_seg_free(&ws, a, b));              /* through */
    assert_false(vigil_plan_seg_clear(&cfg, a, b, 0.0f));
    a.y = b.y = 10.0f;
    assert_true(vigil_plan_seg_free(&ws, a, b));               /* along a wall */
    assert_true(vigil_plan_seg_clear(&cfg, a, b, 0.0f));
    struct vigil_pt c0 = {0.0f, 0.0f}, c1 = {40.0f, 40.0f};
    assert_false(vigil_plan_seg_free(&ws, c0, c1));            /* diagonal */
    struct vigil_pt d0 = {10.0f, 30.0f}, d1 = {30.0f, 10.0f};
    assert_false(vigil_plan_seg_free(&ws, d0, d1));            /* corner contact */
    assert_true(vigil_plan_seg_clear(&cfg, d0, d1, 0.0f));     /* (plain check) */
    struct vigil_pt m0 = {10.0f, 30.0f}, m1 = {20.0f, 20.0f};
    assert_false(vigil_plan_seg_free(&ws, m0, m1));            /* ... even to it */
    struct vigil_pt g0 = {0.0f, 20.0f}, g1 = {20.0f, 0.0f};
    assert_true(vigil_plan_seg_free(&ws, g0, g1));             /* grazes a corner */
    struct vigil_pt h0 = {20.0f, 40.0f}, h1 = {20.0f, 0.0f};
    assert_false(vigil_plan_seg_free(&ws, h0, h1));            /* x = 20 past contact */
    struct vigil_pt e0 = {-1.0f, 5.0f}, e1 = {5.0f, 5.0f};
    assert_false(vigil_plan_seg_free(&ws, e0, e1));            /* leaves area */
    assert_false(vigil_plan_seg_clear(&cfg, e0, e1, 0.0f));
    struct vigil_pt in = {15.0f, 15.0f}, on = {10.0f, 15.0f};
    assert_false(vigil_plan_seg_free(&ws, in, in));
    assert_true(vigil_plan_seg_free(&ws, on, on));
    struct vigil_pt n0 = {10.0f, 14.0f}, n1 = {10.0f, 16.0f};
    assert_true(vigil_plan_seg_clear(&cfg, n0, n1, 0.0f));
    n0.x = n1.x = 10.5f;
    assert_false(vigil_plan_seg_clear(&cfg, n0, n1, 0.4f));
    assert_true(vigil_plan_seg_clear(&cfg, n0, n1, 0.6f));    /* margin */

    struct vigil_rect glued[2] = {{10.0f, 10.0f, 20.0f, 20.0f}, {20.0f, 12.0f, 30.0f, 18.0f}};
    cfg.obst = glued;
    assert_int_equal(plan(&cfg, &st), VIGIL_OK);
    struct vigil_pt s0 = {20.0f, 11.0f}, s1 = {20.0f, 19.0f};
    assert_false(vigil_plan_seg_free(&ws, s0, s1));            /* seam of two walls */
    struct vigil_pt t0 = {20.0f, 11.0f}, t1 = {20.001f, 19.0f};
    assert_false(vigil_plan_seg_free(&ws, t0, t1));            /* ... slightly askew */
    s0.y = 10.0f;
    s1.y = 11.9f;
    assert_true(vigil_plan_seg_free(&ws, s0, s1));             /* one wall only */

    struct vigil_rect flush = {0.0f, 10.0f, 10.0f, 20.0f};
    cfg.obst = &flush;
    cfg.n_obst = 1;
    assert_int_equal(plan(&cfg, &st), VIGIL_OK);
    struct vigil_pt f0 = {0.0f, 5.0f}, f1 = {0.0f, 25.0f};
    assert_false(vigil_plan_seg_free(&ws, f0, f1));            /* wall flush with edge */
    f0.x = f1.x = 10.0f;
    assert_true(vigil_plan_seg_free(&ws, f0, f1));             /* its inner face */

    /* edges 3 mm apart (gap = 4 mm here) meet: the slit is closed */
    struct vigil_rect slit[2] = {{10.0f, 0.0f, 20.0f, 20.0f}, {20.003f, 0.0f, 30.0f, 20.0f}};
    cfg.obst = slit;
    cfg.n_obst = 2;
    assert_int_equal(plan(&cfg, &st), VIGIL_OK);
    struct vigil_pt k0 = {20.0015f, 0.0f}, k1 = {20.0015f, 19.0f};
    assert_false(vigil_plan_seg_free(&ws, k0, k1));
    assert_true(vigil_plan_seg_clear(&cfg, k0, k1, 0.0f));     /* raw: a slit */
}

/* path.c pieces the patrol relies on: arc length both ways on a square */
static void path_maps_on_a_square(void **state)
{
    (void)state;
    const struct vigil_pt sq[5] = {{0, 0}, {10, 0}, {10, 10}, {0, 10}, {0, 0}};
    assert_int_equal(vigil_path_init(&path, sq, 5), VIGIL_OK);
    assert_near(vigil_path_length(&path), 40.0f, 1e-5f);
    struct vigil_pt p = vigil_path_at(&path, 25.0f);
    assert_near(p.x, 5.0f, 1e-5f);
    assert_near(p.y, 10.0f, 1e-5f);
    struct vigil_pt q = {12.0f, 3.0f};
    assert_near(vigil_path_locate(&path, q), 13.0f, 1e-5f);
    struct vigil_pt r = {5.0f, 1.0f}; /* nearest is the bottom edge, s = 5 */
    assert_near(vigil_path_locate(&path, r), 5.0f, 1e-5f);
    assert_near(vigil_path_locate_near(&path, r, 20.0f, 40.0f), 39.0f, 1e-4f);
    p = vigil_path_at(&path, 1000.0f);
    assert_near(p.x, 0.0f, 1e-6f);
}

/* ---- seeded random layouts ----------------------------------------------------- */

/* Sorted copy of the n values v[] into out[]. */
static void sort_into(float *out, const float *v, unsigned n)
{
    for (unsigned i = 0; i < n; i++) {
        unsigned j = i;
        while (j > 0 && out[j - 1] > v[i]) {
            out[j] = out[j - 1];
            j--;
        }
        out[j] = v[i];
    }
}

/* The documented snapping along one axis: low edge i moves down to the
 * lowest facing edge (another's high edge, the area's low edge) within gap
 * below where it started, its high edge up to the highest facing edge
 * within gap above, all edges at once, until nothing moves. */
static void snap_edges(float *lo, float *hi, unsigned n, float alo, float ahi, float gap)
{
    float nlo[VIGIL_PLAN_MAX_OBST], nhi[VIGIL_PLAN_MAX_OBST];
    float lo0[VIGIL_PLAN_MAX_OBST], hi0[VIGIL_PLAN_MAX_OBST];
    memcpy(lo0, lo, n * sizeof lo[0]);
    memcpy(hi0, hi, n * sizeof hi[0]);
    for (unsigned pass = 0; pass < 2 * n + 2; pass++) {
        bool moved = false;
        for (unsigned i = 0; i < n; i++) {
            nlo[i] = (lo[i] > alo && lo0[i] - alo <= gap) ? alo : lo[i];
            nhi[i] = (hi[i] < ahi && ahi - hi0[i] <= gap) ? ahi : hi[i];
            for (unsigned j = 0; j < n; j++) {
                if (j != i && hi[j] < nlo[i] && lo0[i] - hi[j] <= gap) {
                    nlo[i] = hi[j];
                }
                if (j != i && lo[j] > nhi[i] && lo[j] - hi0[i] <= gap) {
                    nhi[i] = lo[j];
                }
            }
            moved = moved || nlo[i] != lo[i] || nhi[i] != hi[i];
        }
        memcpy(lo, nlo, n * sizeof lo[0]);
        memcpy(hi, nhi, n * sizeof hi[0]);
        if (!moved) {
            break;
        }
    }
}

/* A side of an obstacle no thicker than 2 tol becomes 4 tol thick,
 * centred (vigil/plan.h). */
static void thicken_side(float *lo, float *hi, float tol)
{
    if (*hi - *lo <= 2.0f * tol) {
        float m = 0.5f * (*lo + *hi);
        *lo = m - 2.0f * tol;
        *hi = m + 2.0f * tol;
    }
}

/* Exact connectivity of the free space as the header defines it (gaps
 * narrower than gap closed, corner contacts closed): obstacles snapped as
 * documented, then a flood fill over the grid of all their coordinates,
 * whose cells are each wholly free or wholly blocked; connected when every
 * free cell wider and taller than gap is reached. */
static bool free_space_connected(const struct vigil_plan_cfg *cfg)
{
    enum { M = 2 * VIGIL_PLAN_MAX_OBST + 2 };
    float gap = gap_of(cfg), tol = tol_of(cfg);
    unsigned n = 0;
    struct vigil_rect ob[VIGIL_PLAN_MAX_OBST];
    float lo[2][VIGIL_PLAN_MAX_OBST], hi[2][VIGIL_PLAN_MAX_OBST];
    float xs[M], ys[M];
    const struct vigil_rect *a = &cfg->area;
    for (unsigned i = 0; i < cfg->n_obst; i++) { /* thickened, clipped */
        struct vigil_rect o = cfg->obst[i];
        thicken_side(&o.x0, &o.x1, tol);
        thicken_side(&o.y0, &o.y1, tol);
        float x0 = fmaxf(o.x0, a->x0), x1 = fminf(o.x1, a->x1);
        float y0 = fmaxf(o.y0, a->y0), y1 = fminf(o.y1, a->y1);
        if (!(x1 > x0) || !(y1 > y0)) {
            continue;
        }
        lo[0][n] = x0;
        hi[0][n] = x1;
        lo[1][n] = y0;
        hi[1][n] = y1;
        n++;
    }
    snap_edges(lo[0], hi[0], n, a->x0, a->x1, gap);
    snap_edges(lo[1], hi[1], n, a->y0, a->y1, gap);
    unsigned k = 0, nx = 0, ny = 0;
    xs[nx++] = cfg->area.x0;
    xs[nx++] = cfg->area.x1;
    ys[ny++] = cfg->area.y0;
    ys[ny++] = cfg->area.y1;
    for (unsigned i = 0; i < n; i++) {
        struct vigil_rect r = {fmaxf(lo[0][i], cfg->area.x0), fmaxf(lo[1][i], cfg->area.y0),
                               fminf(hi[0][i], cfg->area.x1), fminf(hi[1][i], cfg->area.y1)};
        if (r.x1 - r.x0 > 2.0f * tol && r.y1 - r.y0 > 2.0f * tol) {
            ob[k++] = r;
            xs[nx++] = r.x0;
            xs[nx++] = r.x1;
            ys[ny++] = r.y0;
            ys[ny++] = r.y1;
        }
    }
    float sx[M], sy[M];
    sort_into(sx, xs, nx);
    sort_into(sy, ys, ny);
    unsigned ux = 1, uy = 1;
    for (unsigned i = 1; i < nx; i++) {
        if (sx[i] != sx[ux - 1]) {
            sx[ux++] = sx[i];
        }
    }
    for (unsigned i = 1; i < ny; i++) {
        if (sy[i] != sy[uy - 1]) {
            sy[uy++] = sy[i];
        }
    }
    const unsigned W = ux - 1, H = uy - 1;
    uint32_t nfree = 0, start = W * H;
    for (unsigned j = 0; j < H; j++) {
        for (unsigned i = 0; i < W; i++) {
            /* in double: neighbouring coordinates may be adjacent floats */
            double cx = 0.5 * ((double)sx[i] + sx[i + 1]), cy = 0.5 * ((double)sy[j] + sy[j + 1]);
            bool f = true;
            for (unsigned o = 0; o < k && f; o++) {
                f = !(cx > ob[o].x0 && cx < ob[o].x1 && cy > ob[o].y0 && cy < ob[o].y1);
            }
            flood_grid[j * W + i] = f ? 1u : 0u;
            /* a free strip thinner than gap is a gap, not a place to reach */
            bool big = sx[i + 1] - sx[i] > gap && sy[j + 1] - sy[j] > gap;
            if (f && big) {
                nfree++;
                start = start == W * H ? j * W + i : start;
            }
        }
    }
    if (nfree == 0u) {
        return false;
    }
    uint32_t top = 0, seen = 0;
    flood_stack[top++] = start;
    flood_grid[start] = 2u;
    while (top > 0u) {
        uint32_t v = flood_stack[--top];
        unsigned i = v % W, j = v / W;
        seen += sx[i + 1] - sx[i] > gap && sy[j + 1] - sy[j] > gap;
        uint32_t nb[4] = {i > 0 ? v - 1 : v, i + 1 < W ? v + 1 : v,
                          j > 0 ? v - W : v, j + 1 < H ? v + W : v};
        for (unsigned q = 0; q < 4; q++) {
            if (flood_grid[nb[q]] == 1u) {
                flood_grid[nb[q]] = 2u;
                flood_stack[top++] = nb[q];
            }
        }
    }
    return seen == nfree;
}

static void random_layouts(void **state)
{
    (void)state;
    static struct vigil_rect obst[VIGIL_PLAN_MAX_OBST];
    unsigned ok = 0, infeasible = 0, better = 0;
    for (uint32_t k = 0; k < N_RANDOM; k++) {
        struct vigil_plan_cfg cfg;
        plan_random_layout(k, &cfg, obst);
        float q[2];
        int rc[2];
        for (uint8_t m = 0; m < 2u; m++) {
            cfg.method = m;
            struct vigil_plan_stats st;
            rc[m] = plan(&cfg, &st);
            if (rc[m] == VIGIL_OK) {
                check_plan(&cfg, &path, &st, 24u);
                q[m] = st.q;
            } else if (rc[m] != VIGIL_ERR_INFEASIBLE) {
                fail_msg("layout %u method %u: %s (%s)", (unsigned)k, (unsigned)m,
                         vigil_strerror(rc[m]), vigil_plan_why(&ws));
            }
        }
        assert_int_equal(rc[0], rc[1]);
        if (rc[0] == VIGIL_OK) {
            assert_true(free_space_connected(&cfg));
            ok++;
            if (!(q[1] >= q[0])) {
                fail_msg("layout %u: Q merged %g < Q paper %g", (unsigned)k,
                         (double)q[1], (double)q[0]);
            }
            better += q[1] > q[0] * 1.001f;
        } else {
            infeasible++;
            assert_false(free_space_connected(&cfg));
        }
    }
    print_message("random layouts: %u planned, %u infeasible, merged better on %u\n", ok,
                  infeasible, better);
    /* The README's figures: 177 of the 200 layouts have a connected free
     * space (a property of the generator, checked against the flood fill
     * above), and the merged plan is strictly better on every one of them.
     * Before, `better >= ok / 2` let 88 of them be no better. */
    assert_int_equal(ok, 177u);
    assert_int_equal(better, ok);
}


/* ---- issue 11: defects and the sensing and safety parameters ---------------
 * Each defect test below failed before its fix (noted per test). */

static struct vigil_plan_cfg layout_cfg(struct vigil_rect area, const struct vigil_rect *ob,
                                        uint16_t n, float z, float theta, float a_max)
{
    struct vigil_plan_cfg cfg;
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
static bool crosses_wall(struct vigil_pt a, struct vigil_pt b, float lx, float ylo, float yhi)
{
    if (!((a.x - lx) * (b.x - lx) < 0.0f)) {
        return false;
    }
    float t = (lx - a.x) / (b.x - a.x), y = a.y + t * (b.y - a.y);
    return y >= ylo && y <= yhi;
}

/* Before: the 5 mm wall was thinner than 2 tol (6 mm), dropped, and the
 * plan (rc 0) had two segments through it. Now it is thickened to 4 tol. */
static void thin_walls_are_kept(void **state)
{
    (void)state;
    struct vigil_rect area = {0.0f, 0.0f, 300.0f, 200.0f};
    struct vigil_rect wall = {150.0f, -1.0f, 150.005f, 201.0f};
    struct vigil_plan_cfg cfg = layout_cfg(area, &wall, 1, 10.0f, 0.5f, 20.0f);
    for (uint8_t m = 0; m < 2u; m++) {
        cfg.method = m;
        expect_error(&cfg, VIGIL_ERR_INFEASIBLE, "not connected");
    }
    /* with an opening above y = 120 the plan goes round, never through */
    wall.y1 = 120.0f;
    struct vigil_plan_stats st;
    for (uint8_t m = 0; m < 2u; m++) {
        cfg.method = m;
        assert_int_equal(plan(&cfg, &st), VIGIL_OK);
        for (uint16_t i = 0; i + 1u < path.n; i++) {
            if (crosses_wall(path.pt[i], path.pt[i + 1u], 150.0025f, -1.0f, 120.0f)) {
                fail_msg("segment %u crosses the wall", (unsigned)i);
            }
        }
        check_plan(&cfg, &path, &st, 60u);
    }
}

/* Before: shifted by 5e6 m the layout planned (rc 0) with coverage holes of
 * 0.13 to 0.56 m (float spacing 0.5 m). Now such magnitudes are refused;
 * a shift where the spacing is within the tolerance still plans. */
static void far_coordinates_are_refused(void **state)
{
    (void)state;
    struct vigil_rect wall = {150.0f, -1.0f, 150.005f, 120.0f};
    struct vigil_rect obst[2] = {{40.0f, 30.0f, 90.0f, 80.0f}, wall};
    static const float shift[2] = {5e6f, 2e4f};
    for (unsigned k = 0; k < 2u; k++) {
        float d = shift[k];
        struct vigil_rect area = {d, d, d + 300.0f, d + 200.0f};
        struct vigil_rect ob[2];
        for (unsigned i = 0; i < 2u; i++) {
            ob[i] = obst[i];
            ob[i].x0 += d;
            ob[i].x1 += d;
            ob[i].y0 += d;
            ob[i].y1 += d;
        }
        struct vigil_plan_cfg cfg = layout_cfg(area, ob, 2, 10.0f, 0.5f, 20.0f);
        if (k == 0u) {
            expect_error(&cfg, VIGIL_ERR_RANGE, "far from the origin");
        } else {
            struct vigil_plan_stats st;
            assert_int_equal(plan(&cfg, &st), VIGIL_OK);
            check_plan(&cfg, &path, &st, 60u);
        }
    }
}

/* Before: z = 3e38, theta = 1 was accepted with c = inf and Q = 0; an
 * area 1e30 m wide was refused as "obstacles cover the whole area"
 * (a_free and gap^2 overflowed). */
static void huge_numbers_are_refused_clearly(void **state)
{
    (void)state;
    struct vigil_plan_cfg cfg = plan_case_cfg(find_case("urban6"), VIGIL_PLAN_MERGED);
    cfg.z = 3e38f;
    cfg.theta = 1.0f;
    cfg.a_max = 3.4e38f;
    expect_error(&cfg, VIGIL_ERR_RANGE, "c(z)");
    cfg = plan_case_cfg(find_case("empty"), VIGIL_PLAN_MERGED);
    cfg.area.x1 = 1e30f;
    expect_error(&cfg, VIGIL_ERR_RANGE, "VIGIL_PLAN_MAX_KM");
    cfg.area.x0 = -3e38f;
    cfg.area.x1 = 3e38f;
    expect_error(&cfg, VIGIL_ERR_RANGE, "VIGIL_PLAN_MAX_KM");
    /* large but sane: a 1000 km square with c = 100 km plans */
    cfg = plan_case_cfg(find_case("empty"), VIGIL_PLAN_MERGED);
    cfg.area.x1 = cfg.area.y1 = 1e6f;
    cfg.z = 1e5f;
    cfg.theta = PLAN_PI_4;
    cfg.a_max = 1e6f;
    struct vigil_plan_stats st;
    assert_int_equal(plan(&cfg, &st), VIGIL_OK);
    assert_true(st.q > 0.5f && st.q <= 1.05f);
    assert_near(st.a_free, 1e12f, 1e6f);
}

/* Before: snap_axis grew the first obstacle's x1 from 50 to 50.072 along a
 * chain of slabs 9 mm apart (50 m away in y), and the worst coverage gap
 * beside it was c + 41.8 mm here (c + 17.2 mm in the variant), over
 * c + gap + tol = c + 11 mm. Now an edge moves at most gap from where it
 * started. */
static void snapping_grows_at_most_gap(void **state)
{
    (void)state;
    struct vigil_rect area = {0.0f, 0.0f, 100.0f, 100.0f};
    struct vigil_rect ob[9] = {{40.0f, 0.0f, 50.0f, 10.0f}};
    for (unsigned k = 1; k <= 8u; k++) {
        float x = 50.0f + 0.009f * (float)k;
        struct vigil_rect s = {x, 60.0f, x + 0.0025f, 70.0f};
        ob[k] = s;
    }
    struct vigil_plan_cfg cfg = layout_cfg(area, ob, 9, 4.0f, 0.46364761f, 10.0f);
    float c = vigil_plan_radius(cfg.z, cfg.theta, cfg.a_max);
    assert_near(c, 2.0f, 1e-5f);
    for (uint8_t m = 0; m < 2u; m++) {
        cfg.method = m;
        struct vigil_plan_stats st;
        assert_int_equal(plan(&cfg, &st), VIGIL_OK);
        check_plan(&cfg, &path, &st, 50u);
        /* the free strip right of the first obstacle, 3 gap off it */
        float worst = 0.0f;
        for (unsigned i = 0; i <= 40u; i++) {
            for (unsigned j = 0; j <= 100u; j++) {
                struct vigil_pt q = {50.031f + 0.01f * (float)i, 0.1f * (float)j};
                worst = fmaxf(worst, path_dist(&path, q));
            }
        }
        if (!(worst <= c + gap_of(&cfg) + tol_of(&cfg))) {
            fail_msg("method %u: worst gap c + %g mm", (unsigned)m,
                     (double)(1e3f * (worst - c)));
        }
    }
}

/* ---- overlap and clearance ------------------------------------------------ */

/* Distance from segment a-b to the closed rectangle r (0 when they meet). */
static float seg_rect_dist(struct vigil_pt a, struct vigil_pt b, const struct vigil_rect *r)
{
    bool meets = plan_seg_box(a.x, a.y, b.x, b.y, r, 0.0, 0) != 0;
    if (meets) {
        return 0.0f;
    }
    struct vigil_plan_cfg one;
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
static void check_clearance(const struct vigil_plan_cfg *cfg, const struct vigil_path *p,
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
    struct vigil_plan_cfg cfg = plan_case_cfg(find_case("urban6"), VIGIL_PLAN_MERGED);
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
        struct vigil_plan_cfg cfg = plan_case_cfg(find_case(names[k]), VIGIL_PLAN_MERGED);
        struct vigil_plan_stats s0, st;
        assert_int_equal(plan(&cfg, &s0), VIGIL_OK);
        assert_true(s0.a_uncovered == 0.0f);
        cfg.clearance = 0.5f;
        for (uint8_t m = 0; m < 2u; m++) {
            cfg.method = m;
            int rc = plan(&cfg, &st);
            if (rc != VIGIL_OK) {
                fail_msg("%s/%u: %s", names[k], (unsigned)m, vigil_plan_why(&ws));
            }
            check_clearance(&cfg, &path, st.c, 80u);
            /* what clearance takes out of the guarantee is reported */
            assert_true(st.a_uncovered > 0.0f);
            assert_near(st.a_free + st.a_uncovered, s0.a_free, 1e-4f * s0.a_free);
        }
    }
    /* the urban block's band: perimeter 160 m and six buildings' outlines,
     * 0.5 m + tol deep, square corners */
    struct vigil_plan_cfg cfg = plan_case_cfg(find_case("urban6"), VIGIL_PLAN_MERGED);
    cfg.clearance = 0.5f;
    struct vigil_plan_stats st;
    assert_int_equal(plan(&cfg, &st), VIGIL_OK);
    assert_true(st.a_uncovered > 0.5f * 160.0f);
    assert_true(st.a_uncovered < 0.51f * 160.0f + 0.51f * 2.0f * 94.0f + 6.0f * 4.0f * 0.27f);
}

/* Before (no clearance): a connector threaded a 4.5 cm gap 12 mm from a
 * wall. With clearance 5 cm the gap (narrower than 2 x clearance) is not
 * flown: refused with the cause when it is the only way, flown around when
 * there is another. */
static void passages_narrower_than_twice_clearance_are_not_flown(void **state)
{
    (void)state;
    struct vigil_rect ob[2] = {{0.0f, 10.0f, 19.9775f, 30.0f}, {20.0225f, 10.0f, 40.0f, 30.0f}};
    struct vigil_plan_cfg cfg = layout_cfg(find_case("urban6")->area, ob, 2, 5.0f, PLAN_PI_8,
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
    struct vigil_plan_cfg cfg = plan_case_cfg(find_case("urban6"), VIGIL_PLAN_MERGED);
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
        cmocka_unit_test(helpers),
        cmocka_unit_test(path_maps_on_a_square),
        cmocka_unit_test(empty_rectangle_is_one_back_and_forth),
        cmocka_unit_test(free_areas_are_exact),
        cmocka_unit_test(named_cases_both_methods),
        cmocka_unit_test(urban_block_merged_beats_paper),
        cmocka_unit_test(merged_paths_keep_off_walls),
        cmocka_unit_test(plans_are_deterministic),
        cmocka_unit_test(perimeter_mode_is_the_boundary),
        cmocka_unit_test(errors_name_their_cause),
        cmocka_unit_test(random_layouts),
        cmocka_unit_test(thin_walls_are_kept),
        cmocka_unit_test(far_coordinates_are_refused),
        cmocka_unit_test(huge_numbers_are_refused_clearly),
        cmocka_unit_test(snapping_grows_at_most_gap),
        cmocka_unit_test(overlap_brings_lanes_closer),
        cmocka_unit_test(clearance_keeps_the_path_off_walls),
        cmocka_unit_test(passages_narrower_than_twice_clearance_are_not_flown),
        cmocka_unit_test(bad_overlap_and_clearance),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
