/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for firmware/plan/plan_free.c on its own: the planner's free-space
 * predicate (vigil_pl_free_seg) on hand-made, already prepared obstacles,
 * without running the planner. The rule (vigil/plan.h, "Free space and
 * tolerances"): a segment is free when it stays inside the area grown by
 * tol, out of the interior of every obstacle shrunk by tol, off every seam
 * (two obstacles meeting, or a wall flush with the area's edge) and through
 * no corner contact. */
#include "vt.h"
#include "vigil/plan.h"
#include "plan_int.h"

static const struct vigil_rect area = {0.0f, 0.0f, 100.0f, 100.0f};
#define TOL 1e-3f /* 10 ppm of 100 m */

static struct vigil_pt P(float x, float y)
{
    struct vigil_pt p = {x, y};
    return p;
}

static bool fr(const struct vigil_rect *ob, uint32_t n, struct vigil_pt a, struct vigil_pt b)
{
    bool f = vigil_pl_free_seg(&area, ob, n, TOL, a, b);
    /* the predicate does not depend on the direction of travel */
    assert_true(f == vigil_pl_free_seg(&area, ob, n, TOL, b, a));
    return f;
}

static void tolerance_is_ten_ppm(void **state)
{
    (void)state;
    assert_near(vigil_pl_tol(&area), TOL, 1e-9f);
    struct vigil_rect tall = {5.0f, -3.0f, 7.0f, 497.0f};
    assert_near(vigil_pl_tol(&tall), 5e-3f, 1e-8f);
}

static void one_obstacle(void **state)
{
    (void)state;
    const struct vigil_rect ob[1] = {{40.0f, 40.0f, 60.0f, 60.0f}};
    assert_true(fr(ob, 0, P(0, 50), P(100, 50)));       /* nothing in the way */
    assert_false(fr(ob, 1, P(0, 50), P(100, 50)));      /* through it */
    assert_false(fr(ob, 1, P(50, 50), P(50, 50)));      /* a point inside */
    assert_true(fr(ob, 1, P(40, 50), P(40, 50)));       /* a point on a wall */
    assert_true(fr(ob, 1, P(0, 40), P(100, 40)));       /* along a wall */
    assert_true(fr(ob, 1, P(0, 60.0005f), P(100, 60))); /* within tol of it */
    assert_false(fr(ob, 1, P(0, 59.99f), P(100, 59.99f))); /* 10 mm inside */
    assert_true(fr(ob, 1, P(30, 50), P(50, 70)));       /* grazes a corner */
    assert_false(fr(ob, 1, P(30, 50), P(50, 69)));      /* cuts the corner */
    assert_false(fr(ob, 1, P(39, 39), P(61, 61)));      /* the diagonal */
    assert_true(fr(ob, 1, P(10, 10), P(39.9f, 39.9f))); /* ends short of it */
    assert_false(fr(ob, 1, P(10, 10), P(40.5f, 40.5f))); /* ends inside */
}

static void the_area(void **state)
{
    (void)state;
    assert_true(fr(NULL, 0, P(0, 0), P(100, 100)));     /* corner to corner */
    assert_true(fr(NULL, 0, P(0, 0), P(100, 0)));       /* along the edge */
    assert_true(fr(NULL, 0, P(-0.0005f, 5), P(5, 5)));  /* within tol outside */
    assert_false(fr(NULL, 0, P(-0.01f, 5), P(5, 5)));   /* leaves the area */
    assert_false(fr(NULL, 0, P(50, 50), P(50, 100.1f)));
}

static void seams(void **state)
{
    (void)state;
    /* two walls glued along x = 50, the second one shorter */
    const struct vigil_rect ob[2] = {{40.0f, 40.0f, 50.0f, 60.0f}, {50.0f, 45.0f, 60.0f, 55.0f}};
    assert_false(fr(ob, 2, P(50, 46), P(50, 54)));      /* the seam itself */
    assert_false(fr(ob, 2, P(50, 30), P(50, 70)));      /* across the seam */
    assert_false(fr(ob, 2, P(50, 46), P(50.0005f, 54))); /* slightly askew */
    assert_true(fr(ob, 2, P(50, 30), P(50, 44.9f)));    /* one wall only */
    assert_true(fr(ob, 2, P(50, 55.1f), P(50, 70)));
    /* a wall flush with the area's west edge: the edge beside it is a seam */
    const struct vigil_rect fl[1] = {{0.0f, 10.0f, 10.0f, 20.0f}};
    assert_false(fr(fl, 1, P(0, 5), P(0, 25)));
    assert_true(fr(fl, 1, P(0, 0), P(0, 9.9f)));
    assert_true(fr(fl, 1, P(10, 5), P(10, 25)));        /* its inner face */
}

static void corner_contacts(void **state)
{
    (void)state;
    /* two obstacles touching corner to corner at (50, 50) */
    const struct vigil_rect ob[2] = {{40.0f, 40.0f, 50.0f, 50.0f}, {50.0f, 50.0f, 60.0f, 60.0f}};
    assert_false(fr(ob, 2, P(40, 60), P(60, 40)));      /* squeezes through */
    assert_false(fr(ob, 2, P(45, 55), P(55, 45)));
    assert_true(fr(ob, 2, P(30, 50), P(50, 30)));       /* grazes one corner */
    assert_false(fr(ob, 2, P(50, 30), P(50, 70)));      /* x = 50 past the contact */
    /* a corner contact within tol counts as one */
    const struct vigil_rect nr[2] = {{40.0f, 40.0f, 50.0f, 50.0f},
                                     {50.0005f, 50.0005f, 60.0f, 60.0f}};
    assert_false(fr(nr, 2, P(40, 60), P(60, 40)));
    /* a real gap of 10 mm is free space */
    const struct vigil_rect gp[2] = {{40.0f, 40.0f, 50.0f, 50.0f}, {50.01f, 50.01f, 60.0f, 60.0f}};
    assert_true(fr(gp, 2, P(40.005f, 60.005f), P(60.005f, 40.005f)));
}

static void thin_obstacles_have_no_interior(void **state)
{
    (void)state;
    /* thinner than 2 tol: no interior to avoid (plan_input.c thickens such
     * walls before they reach the predicate; see test_plan.c) */
    const struct vigil_rect thin[1] = {{50.0f, 0.0f, 50.0015f, 100.0f}};
    assert_true(fr(thin, 1, P(0, 50), P(100, 50)));
    const struct vigil_rect ok[1] = {{50.0f, 0.0f, 50.004f, 100.0f}};
    assert_false(fr(ok, 1, P(0, 50), P(100, 50)));
}

static void clip_to_area(void **state)
{
    (void)state;
    struct vigil_rect r;
    const struct vigil_rect cross = {-5.0f, 10.0f, 10.0f, 20.0f};
    assert_true(vigil_pl_clip_one(&area, &cross, TOL, &r));
    assert_true(r.x0 == 0.0f && r.x1 == 10.0f && r.y0 == 10.0f && r.y1 == 20.0f);
    const struct vigil_rect out = {-5.0f, 10.0f, -1.0f, 20.0f};
    assert_false(vigil_pl_clip_one(&area, &out, TOL, &r));
    assert_true(vigil_geom_in_box(&area, TOL, P(100.0005f, 0)));
    assert_false(vigil_geom_in_box(&area, TOL, P(100.01f, 0)));
    const struct vigil_rect box = {10.0f, 10.0f, 20.0f, 20.0f};
    assert_true(vigil_geom_seg_box(&box, TOL, P(0, 15), P(30, 15)));
    assert_false(vigil_geom_seg_box(&box, TOL, P(0, 20), P(30, 20)));
    assert_false(vigil_geom_seg_box(&box, -1.0f, P(0, 21.5f), P(30, 21.5f)) == true);
    assert_true(vigil_geom_seg_box(&box, -1.0f, P(0, 20.5f), P(30, 20.5f))); /* grown by 1 m */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(tolerance_is_ten_ppm),
        cmocka_unit_test(one_obstacle),
        cmocka_unit_test(the_area),
        cmocka_unit_test(seams),
        cmocka_unit_test(corner_contacts),
        cmocka_unit_test(thin_obstacles_have_no_interior),
        cmocka_unit_test(clip_to_area),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
