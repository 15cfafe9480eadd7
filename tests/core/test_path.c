/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for firmware/path.c: arc-length maps, windowed search against a
 * brute-force reference, and tracking through an out-and-back spur. */
#include "vt.h"
#include "vigil/err.h"
#include "vigil/path.h"
#include "vigil/rng.h"

static struct vigil_path path;

/* Distance to the nearest point, sampling every 1 mm of arc length: the
 * reference. */
static float brute_distance(const struct vigil_path *p, struct vigil_pt q, float lo, float hi)
{
    float best_d = INFINITY;
    for (float s = lo; s <= hi; s += 0.001f) {
        struct vigil_pt r = vigil_path_at(p, s);
        best_d = fminf(best_d, hypotf(r.x - q.x, r.y - q.y));
    }
    return best_d;
}

static void init_rejects_bad_input_and_keeps_state(void **state)
{
    (void)state;
    struct vigil_pt ok[3] = {{0, 0}, {3, 4}, {3, 10}};
    assert_int_equal(vigil_path_init(&path, ok, 3), 0);
    struct vigil_path before = path;
    struct vigil_pt same[2] = {{1, 1}, {1, 1}};
    assert_int_equal(vigil_path_init(&path, same, 2), VIGIL_ERR_INVAL);
    assert_int_equal(vigil_path_init(&path, ok, 1), VIGIL_ERR_INVAL);
    struct vigil_pt nan[2] = {{0, 0}, {NAN, 1}};
    assert_int_equal(vigil_path_init(&path, nan, 2), VIGIL_ERR_NONFINITE);
    assert_int_equal(vigil_path_init(&path, ok, VIGIL_PATH_MAX_PTS + 1), VIGIL_ERR_LIMIT);
    assert_memory_equal(&path, &before, sizeof path);
    assert_near(vigil_path_length(&path), 11.0f, 1e-5f);
    struct vigil_pt m = vigil_path_at(&path, 5.0f);
    assert_near(m.x, 3.0f, 1e-5f);
    assert_near(m.y, 4.0f, 1e-5f);
    m = vigil_path_at(&path, 8.0f);
    assert_near(m.y, 7.0f, 1e-5f);
    /* s is clamped to [0, L] */
    m = vigil_path_at(&path, -3.0f);
    assert_near(m.x, 0.0f, 0.0f);
    m = vigil_path_at(&path, 99.0f);
    assert_near(m.y, 10.0f, 0.0f);
}

static void windowed_search_matches_brute_force(void **state)
{
    (void)state;
    struct vigil_rng r;
    vigil_rng_seed(&r, 3u, 4u);
    for (int k = 0; k < 40; k++) {
        struct vigil_pt pts[12];
        for (int i = 0; i < 12; i++) {
            pts[i].x = 20.0f * vigil_rng_unit(&r);
            pts[i].y = 20.0f * vigil_rng_unit(&r);
        }
        assert_int_equal(vigil_path_init(&path, pts, 12), 0);
        float L = vigil_path_length(&path);
        for (int j = 0; j < 10; j++) {
            struct vigil_pt q = {20.0f * vigil_rng_unit(&r), 20.0f * vigil_rng_unit(&r)};
            float lo = L * vigil_rng_unit(&r);
            float hi = fminf(L, lo + 5.0f);
            float s = vigil_path_locate_near(&path, q, lo, hi);
            assert_true(s >= lo - 1e-4f && s <= hi + 1e-4f);
            struct vigil_pt p = vigil_path_at(&path, s);
            float d = hypotf(p.x - q.x, p.y - q.y);
            assert_true(d <= brute_distance(&path, q, lo, hi) + 2e-3f);
        }
    }
}

static void tracking_passes_the_tip_of_a_spur(void **state)
{
    (void)state;
    /* out along y = 0 to x = 10 and straight back: both legs coincide */
    struct vigil_pt spur[3] = {{0, 0}, {10, 0}, {0, 0}};
    assert_int_equal(vigil_path_init(&path, spur, 3), 0);
    struct vigil_pt q = {9.0f, 0.0f};
    /* plain search: ties go to the smaller s (outgoing leg) */
    assert_near(vigil_path_locate_near(&path, q, 8.0f, 12.0f), 9.0f, 1e-4f);
    /* tracking prefers the predicted side of the tip */
    assert_near(vigil_path_track(&path, q, 8.0f, 12.0f, 11.5f), 11.0f, 1e-4f);
    assert_near(vigil_path_track(&path, q, 8.0f, 12.0f, 8.5f), 9.0f, 1e-4f);
    /* a UAV flying the spur at 0.5 m per step is tracked through the tip */
    float s = 0.0f;
    for (int k = 1; k <= 40; k++) {
        float truth = 0.5f * (float)k;
        struct vigil_pt at = vigil_path_at(&path, truth);
        float pred = s + 0.5f;
        s = vigil_path_track(&path, at, pred - 1.0f, pred + 1.0f, pred);
        assert_near(s, truth, 1e-3f);
    }
    /* an empty window gives the clamped preference, not garbage */
    assert_near(vigil_path_track(&path, q, 5.0f, 4.0f, 30.0f), 20.0f, 0.0f);
}

static void next_vertex_in_both_directions_and_on_long_paths(void **state)
{
    (void)state;
    struct vigil_pt pts[4] = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
    assert_int_equal(vigil_path_init(&path, pts, 4), 0);
    assert_near(vigil_path_vertex_after(&path, 3.0f, 1), 10.0f, 0.0f);
    assert_near(vigil_path_vertex_after(&path, 10.0f, 1), 20.0f, 0.0f); /* at a vertex: the next */
    assert_near(vigil_path_vertex_after(&path, 25.0f, 1), 30.0f, 0.0f);
    assert_near(vigil_path_vertex_after(&path, 30.0f, 1), 30.0f, 0.0f); /* past the last: L */
    assert_near(vigil_path_vertex_after(&path, 15.0f, -1), 10.0f, 0.0f);
    assert_near(vigil_path_vertex_after(&path, 10.0f, -1), 0.0f, 0.0f);
    assert_near(vigil_path_vertex_after(&path, 0.0f, -1), 0.0f, 0.0f);
    /* 40 km legs: float spacing there is ~4 mm, larger than the 1 mm step */
    struct vigil_pt far[3] = {{0, 0}, {40000, 0}, {40000, 40000}};
    assert_int_equal(vigil_path_init(&path, far, 3), 0);
    assert_near(vigil_path_vertex_after(&path, 40000.0f, 1), 80000.0f, 0.0f);
    assert_near(vigil_path_vertex_after(&path, 40000.0f, -1), 0.0f, 0.0f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(init_rejects_bad_input_and_keeps_state),
        cmocka_unit_test(windowed_search_matches_brute_force),
        cmocka_unit_test(tracking_passes_the_tip_of_a_spur),
        cmocka_unit_test(next_vertex_in_both_directions_and_on_long_paths),
    };
    return cmocka_run_group_tests_name("path", tests, NULL, NULL);
}
