/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for firmware/plan/plan.c (and the parts of firmware/path.c it relies on):
 * closed paths, free-space-only segments, completeness on a sampling grid,
 * quality of both decompositions, errors, and the inputs it refuses or
 * repairs (thin walls, far coordinates, huge numbers, snapping). Random
 * layouts: test_plan_random.c; overlap and clearance: test_plan_clearance.c. */
#include "plan_check.h"
#include "vigil/rng.h"

/* ---- named cases -------------------------------------------------------- */

static void named_cases_both_methods(void **state)
{
    (void)state;
    for (size_t k = 0; k < PLAN_N_CASES; k++) {
        const struct plan_case *pc = &plan_cases[k];
        float q[2];
        for (uint8_t m = 0; m < 2u; m++) {
            struct plan_rcfg cfg = plan_case_cfg(pc, m);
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

static void free_areas_are_exact(void **state)
{
    (void)state;
    static const struct { const char *name; float a; } want[] = {
        {"empty", 1200.0f}, {"urban6", 1216.0f}, {"holes160", 13900.0f},
        {"touch", 1400.0f}, {"cross", 1370.0f}, {"overlap", 1305.0f},
        {"narrow", 840.0f},
    };
    for (size_t k = 0; k < sizeof want / sizeof want[0]; k++) {
        struct plan_rcfg cfg = plan_case_cfg(find_case(want[k].name), VIGIL_PLAN_PAPER);
        struct vigil_plan_stats st;
        assert_int_equal(plan(&cfg, &st), VIGIL_OK);
        assert_near(st.a_free, want[k].a, 1e-2f);
    }
}

static void empty_rectangle_is_one_back_and_forth(void **state)
{
    (void)state;
    struct plan_rcfg cfg = plan_case_cfg(find_case("empty"), VIGIL_PLAN_PAPER);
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
    struct plan_rcfg cfg = plan_case_cfg(find_case("urban6"), VIGIL_PLAN_PAPER);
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
static void path_clearance(const struct plan_rcfg *cfg, const struct vigil_path *p,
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
    struct plan_rcfg cfg = plan_case_cfg(find_case("empty"), VIGIL_PLAN_MERGED);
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
    struct plan_rcfg cfg = plan_case_cfg(find_case("urban6"), VIGIL_PLAN_MERGED);
    struct vigil_plan_stats st;
    assert_int_equal(plan_rect(&cfg, &ws, &path, &st), VIGIL_OK);
    assert_int_equal(plan_rect(&cfg, &ws, &path2, &st), VIGIL_OK);
    assert_int_equal(path.n, path2.n);
    assert_memory_equal(path.pt, path2.pt, path.n * sizeof path.pt[0]);
}

/* ---- perimeter ---------------------------------------------------------- */

static void perimeter_mode_is_the_boundary(void **state)
{
    (void)state;
    struct plan_rcfg cfg = plan_case_cfg(find_case("urban6"), VIGIL_PLAN_MERGED);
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

static void errors_name_their_cause(void **state)
{
    (void)state;
    const struct plan_case *u = find_case("urban6");
    struct plan_rcfg cfg = plan_case_cfg(u, VIGIL_PLAN_MERGED);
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
    assert_int_equal(plan_rect(NULL, &ws, &path, &st), VIGIL_ERR_INVAL);
    assert_int_equal(plan_rect(&cfg, NULL, &path, &st), VIGIL_ERR_INVAL);
    assert_int_equal(plan_rect(&cfg, &ws, NULL, &st), VIGIL_ERR_INVAL);
    assert_int_equal(plan_rect(&cfg, &ws, &path, NULL), VIGIL_OK);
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
    struct plan_rcfg cfg = plan_case_cfg(find_case("empty"), VIGIL_PLAN_PAPER);
    cfg.area.y1 = 40.0f;
    cfg.obst = ob;
    cfg.n_obst = 2;
    struct vigil_plan_stats st;
    assert_int_equal(plan(&cfg, &st), VIGIL_OK); /* the free-space test needs ws */
    struct vigil_pt a = {0.0f, 15.0f}, b = {40.0f, 15.0f};
    assert_false(vigil_plan_seg_free(&ws, a, b));              /* through */
    assert_false(plan_seg_clear(&cfg, a, b, 0.0f));
    a.y = b.y = 10.0f;
    assert_true(vigil_plan_seg_free(&ws, a, b));               /* along a wall */
    assert_true(plan_seg_clear(&cfg, a, b, 0.0f));
    struct vigil_pt c0 = {0.0f, 0.0f}, c1 = {40.0f, 40.0f};
    assert_false(vigil_plan_seg_free(&ws, c0, c1));            /* diagonal */
    struct vigil_pt d0 = {10.0f, 30.0f}, d1 = {30.0f, 10.0f};
    assert_false(vigil_plan_seg_free(&ws, d0, d1));            /* corner contact */
    assert_true(plan_seg_clear(&cfg, d0, d1, 0.0f));     /* (plain check) */
    struct vigil_pt m0 = {10.0f, 30.0f}, m1 = {20.0f, 20.0f};
    assert_false(vigil_plan_seg_free(&ws, m0, m1));            /* ... even to it */
    struct vigil_pt g0 = {0.0f, 20.0f}, g1 = {20.0f, 0.0f};
    assert_true(vigil_plan_seg_free(&ws, g0, g1));             /* grazes a corner */
    struct vigil_pt h0 = {20.0f, 40.0f}, h1 = {20.0f, 0.0f};
    assert_false(vigil_plan_seg_free(&ws, h0, h1));            /* x = 20 past contact */
    struct vigil_pt e0 = {-1.0f, 5.0f}, e1 = {5.0f, 5.0f};
    assert_false(vigil_plan_seg_free(&ws, e0, e1));            /* leaves area */
    assert_false(plan_seg_clear(&cfg, e0, e1, 0.0f));
    struct vigil_pt in = {15.0f, 15.0f}, on = {10.0f, 15.0f};
    assert_false(vigil_plan_seg_free(&ws, in, in));
    assert_true(vigil_plan_seg_free(&ws, on, on));
    struct vigil_pt n0 = {10.0f, 14.0f}, n1 = {10.0f, 16.0f};
    assert_true(plan_seg_clear(&cfg, n0, n1, 0.0f));
    n0.x = n1.x = 10.5f;
    assert_false(plan_seg_clear(&cfg, n0, n1, 0.4f));
    assert_true(plan_seg_clear(&cfg, n0, n1, 0.6f));    /* margin */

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
    assert_true(plan_seg_clear(&cfg, k0, k1, 0.0f));     /* raw: a slit */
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

/* ---- inputs refused or repaired ------------------------------------------ */

/* A 5 mm wall is thinner than 2 tol (6 mm): it is thickened to 4 tol, not
 * dropped, so no plan flies through it. */
static void thin_walls_are_kept(void **state)
{
    (void)state;
    struct vigil_rect area = {0.0f, 0.0f, 300.0f, 200.0f};
    struct vigil_rect wall = {150.0f, -1.0f, 150.005f, 201.0f};
    struct plan_rcfg cfg = layout_cfg(area, &wall, 1, 10.0f, 0.5f, 20.0f);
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

/* Shifted by 5e6 m, float spacing (0.5 m) would leave coverage holes of
 * 0.13 to 0.56 m: such magnitudes are refused; a shift where the spacing is
 * within the tolerance still plans. */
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
        struct plan_rcfg cfg = layout_cfg(area, ob, 2, 10.0f, 0.5f, 20.0f);
        if (k == 0u) {
            expect_error(&cfg, VIGIL_ERR_RANGE, "far from the origin");
        } else {
            struct vigil_plan_stats st;
            assert_int_equal(plan(&cfg, &st), VIGIL_OK);
            check_plan(&cfg, &path, &st, 60u);
        }
    }
}

/* Numbers that overflow are refused with their own cause: z = 3e38,
 * theta = 1 (c = inf, Q would be 0) and an area 1e30 m wide (a_free and
 * gap^2 overflow; not "obstacles cover the whole area"). */
static void huge_numbers_are_refused_clearly(void **state)
{
    (void)state;
    struct plan_rcfg cfg = plan_case_cfg(find_case("urban6"), VIGIL_PLAN_MERGED);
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

/* Snapping moves an edge at most gap from where it started: along a chain
 * of slabs 9 mm apart (50 m away in y), an edge that followed the chain
 * link by link would grow the first obstacle's x1 from 50 to 50.072 and
 * leave a coverage gap of c + 41.8 mm beside it, over the bound
 * c + gap + tol = c + 11 mm. */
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
    struct plan_rcfg cfg = layout_cfg(area, ob, 9, 4.0f, 0.46364761f, 10.0f);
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

static struct vigil_pt P(float x, float y)
{
    struct vigil_pt p = {x, y};
    return p;
}

/* The rectangle methods take the one input, polygons: any axis-aligned
 * rectangle, either orientation, from any corner, plans as the constructor's
 * does, bit for bit; anything else is refused naming the polygon; sweep
 * plans the same input and leaves no rectangle cells behind. */
static void polygons_for_the_rectangle_methods(void **state)
{
    (void)state;
    static struct vigil_plan_ws ws2;
    static struct vigil_path p1, p2;
    struct plan_rcfg rc = plan_case_cfg(find_case("urban6"), VIGIL_PLAN_MERGED);
    rc.speed = 0.5f;
    rc.turn_s = 1.0f;
    struct vigil_plan_stats s1, s2;
    assert_int_equal(plan_rect(&rc, &ws, &p1, &s1), VIGIL_OK);
    assert_near(s1.time, s1.length / 0.5f + 1.0f * (float)s1.turns, 1e-3f);
    assert_true(s1.origin_x == 0.0f && s1.origin_y == 0.0f);
    /* by hand: clockwise, each starting at its top-left corner */
    static struct vigil_pt area[4], ob[4 * 6];
    static uint16_t obn[6];
    const struct vigil_rect *r = &rc.area;
    area[0] = P(r->x0, r->y1);
    area[1] = P(r->x1, r->y1);
    area[2] = P(r->x1, r->y0);
    area[3] = P(r->x0, r->y0);
    for (uint16_t i = 0; i < rc.n_obst; i++) {
        r = &rc.obst[i];
        ob[4 * i] = P(r->x0, r->y1);
        ob[4 * i + 1] = P(r->x1, r->y1);
        ob[4 * i + 2] = P(r->x1, r->y0);
        ob[4 * i + 3] = P(r->x0, r->y0);
        obn[i] = 4;
    }
    struct vigil_plan_cfg cfg = {
        .area = area, .n_area = 4, .obst = ob, .obst_n = obn, .n_obst = rc.n_obst,
        .z = rc.z, .theta = rc.theta, .a_max = rc.a_max, .method = VIGIL_PLAN_MERGED,
        .speed = 0.5f, .turn_s = 1.0f,
    };
    int e0 = vigil_plan(&cfg, &ws2, &p2, &s2);
    if (e0 != VIGIL_OK) {
        fail_msg("merged on polygons: %d (%s)", e0, vigil_plan_why(&ws2));
    }
    assert_int_equal(p1.n, p2.n);
    assert_memory_equal(p1.pt, p2.pt, p1.n * sizeof p1.pt[0]);
    assert_true(s1.q == s2.q && s1.cells == s2.cells);
    /* a triangle, a rectangle turned by a little, a pentagon: refused */
    struct vigil_pt tri[3] = {P(1, 1), P(3, 1), P(2, 3)};
    uint16_t one = 3;
    cfg.obst = tri;
    cfg.obst_n = &one;
    cfg.n_obst = 1;
    expect_error_cfg(&cfg, VIGIL_ERR_RANGE, "obstacle: not an axis-aligned rectangle");
    struct vigil_pt tilt[4] = {P(1, 1), P(3, 1.01f), P(3, 3), P(1, 3)};
    uint16_t four = 4;
    cfg.obst = tilt;
    cfg.obst_n = &four;
    expect_error_cfg(&cfg, VIGIL_ERR_RANGE, "obstacle: not an axis-aligned rectangle");
    struct vigil_pt pent[5] = {P(0, 0), P(40, 0), P(40, 40), P(0, 40), P(0, 20)};
    cfg.n_obst = 0;
    cfg.area = pent;
    cfg.n_area = 5;
    expect_error_cfg(&cfg, VIGIL_ERR_RANGE, "area: not an axis-aligned rectangle");
    /* sweep plans the pentagon; no rectangle cells after it */
    cfg.method = VIGIL_PLAN_SWEEP;
    assert_int_equal(vigil_plan(&cfg, &ws2, &p2, &s2), VIGIL_OK);
    const struct vigil_rect *cells;
    assert_int_equal(vigil_plan_cells(&ws2, &cells), 0);
    assert_false(vigil_plan_seg_free(&ws2, P(1, 1), P(2, 2)));
    /* the perimeter is the rectangle methods' */
    cfg.mode = VIGIL_PLAN_PERIMETER;
    expect_error_cfg(&cfg, VIGIL_ERR_RANGE, "perimeter");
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
        cmocka_unit_test(thin_walls_are_kept),
        cmocka_unit_test(far_coordinates_are_refused),
        cmocka_unit_test(huge_numbers_are_refused_clearly),
        cmocka_unit_test(snapping_grows_at_most_gap),
        cmocka_unit_test(polygons_for_the_rectangle_methods),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
