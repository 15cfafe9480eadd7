/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for firmware/plan/plan_geom.c, the planners' geometry kernel, on its
 * own: hand-derived values (3-4-5 triangles, unit squares, an L-shape),
 * degenerate input (zero-length segments, collinear overlap, touching ends,
 * points on edges, a polygon with a hole) and symmetries that must hold
 * bit for bit (distance and segment distance do not depend on the order of
 * their arguments, orientation changes sign). */
#include "vt.h"
#include "vigil/plan.h"
#include "plan_int.h"

static struct vigil_pt P(float x, float y)
{
    struct vigil_pt p = {x, y};
    return p;
}

static bool same(struct vigil_pt a, struct vigil_pt b)
{
    return a.x == b.x && a.y == b.y;
}

/* A fixed pseudo-random point in [-50, 50)^2 (LCG; the same on host and M4). */
static struct vigil_pt rnd(uint32_t *s)
{
    float c[2];
    for (int k = 0; k < 2; k++) {
        *s = *s * 1664525u + 1013904223u;
        c[k] = (float)(*s >> 8) / 16777216.0f * 100.0f - 50.0f;
    }
    return P(c[0], c[1]);
}

static void distances(void **state)
{
    (void)state;
    assert_true(vigil_geom_dist(P(1, 2), P(4, 6)) == 5.0f);
    assert_true(vigil_geom_dist2(P(1, 2), P(4, 6)) == 25.0f);
    assert_true(vigil_geom_dist(P(3, 3), P(3, 3)) == 0.0f);
    uint32_t s = 7u;
    for (int i = 0; i < 200; i++) {
        struct vigil_pt a = rnd(&s), b = rnd(&s);
        assert_true(vigil_geom_dist(a, b) == vigil_geom_dist(b, a));
        assert_true(vigil_geom_dist2(a, b) == vigil_geom_dist2(b, a));
    }
}

static void orientation(void **state)
{
    (void)state;
    /* twice the area of the 3-4-5 triangle, counter-clockwise */
    assert_true(vigil_geom_orient(P(0, 0), P(4, 0), P(0, 3)) == 12.0f);
    assert_true(vigil_geom_orient(P(0, 0), P(0, 3), P(4, 0)) == -12.0f);
    assert_true(vigil_geom_orient(P(0, 0), P(1, 1), P(5, 5)) == 0.0f); /* collinear */
    assert_true(vigil_geom_orient(P(2, 2), P(2, 2), P(7, 1)) == 0.0f); /* a repeated point */
    uint32_t s = 11u;
    for (int i = 0; i < 200; i++) {
        struct vigil_pt a = rnd(&s), b = rnd(&s), c = rnd(&s);
        assert_true(vigil_geom_orient(a, c, b) == -vigil_geom_orient(a, b, c));
    }
}

static void point_to_segment(void **state)
{
    (void)state;
    struct vigil_pt a = P(0, 0), b = P(10, 0);
    assert_true(same(vigil_geom_closest(P(2, 5), a, b), P(2, 0)));
    assert_true(vigil_geom_pt_seg_d2(P(2, 5), a, b) == 25.0f);
    /* beyond either end: the end */
    assert_true(same(vigil_geom_closest(P(-3, 4), a, b), a));
    assert_true(vigil_geom_pt_seg_d2(P(-3, 4), a, b) == 25.0f);
    assert_true(same(vigil_geom_closest(P(13, -4), a, b), b));
    /* on the segment, and on its end */
    assert_true(vigil_geom_pt_seg_d2(P(7, 0), a, b) == 0.0f);
    assert_true(vigil_geom_pt_seg_d2(b, a, b) == 0.0f);
    /* a zero-length segment is its point */
    assert_true(same(vigil_geom_closest(P(4, 7), P(1, 3), P(1, 3)), P(1, 3)));
    assert_true(vigil_geom_pt_seg_d2(P(4, 7), P(1, 3), P(1, 3)) == 25.0f);
    /* a slanted segment: the foot of the perpendicular from (0, 10) onto
     * y = x is (5, 5) */
    struct vigil_pt f = vigil_geom_closest(P(0, 10), P(0, 0), P(10, 10));
    assert_near(f.x, 5.0f, 1e-5f);
    assert_near(f.y, 5.0f, 1e-5f);
    assert_near(vigil_geom_pt_seg_d2(P(0, 10), P(0, 0), P(10, 10)), 50.0f, 1e-4f);
}

static void crossing(void **state)
{
    (void)state;
    float t = -1.0f;
    assert_true(vigil_geom_cross(P(0, 0), P(4, 4), P(0, 4), P(4, 0), &t));
    assert_true(t == 0.5f);
    assert_true(vigil_geom_cross(P(0, 0), P(4, 0), P(1, -1), P(1, 3), &t));
    assert_near(t, 0.25f, 1e-7f);
    /* touching is not crossing: an end on the other segment, shared ends */
    assert_false(vigil_geom_cross(P(0, 0), P(4, 0), P(2, 0), P(2, 3), NULL));
    assert_false(vigil_geom_cross(P(0, 0), P(4, 0), P(2, 0), P(2, -3), NULL));
    assert_false(vigil_geom_cross(P(0, 0), P(4, 0), P(2, -3), P(2, 0), NULL));
    assert_false(vigil_geom_cross(P(2, 0), P(2, 3), P(0, 0), P(4, 0), NULL));
    assert_false(vigil_geom_cross(P(2, 0), P(2, -3), P(0, 0), P(4, 0), NULL));
    assert_false(vigil_geom_cross(P(0, 0), P(4, 0), P(4, 0), P(4, 3), NULL));
    /* collinear overlap, parallel, zero length */
    assert_false(vigil_geom_cross(P(0, 0), P(4, 0), P(2, 0), P(6, 0), NULL));
    assert_false(vigil_geom_cross(P(0, 0), P(4, 0), P(0, 1), P(4, 1), NULL));
    assert_false(vigil_geom_cross(P(2, 2), P(2, 2), P(0, 0), P(4, 4), NULL));
    /* apart */
    assert_false(vigil_geom_cross(P(0, 0), P(1, 1), P(3, 0), P(2, 1), NULL));
    uint32_t s = 13u;
    for (int i = 0; i < 300; i++) {
        struct vigil_pt a = rnd(&s), b = rnd(&s), c = rnd(&s), d = rnd(&s);
        bool x = vigil_geom_cross(a, b, c, d, NULL);
        assert_true(x == vigil_geom_cross(c, d, a, b, NULL));
        assert_true(x == vigil_geom_cross(b, a, c, d, NULL));
        assert_true(x == vigil_geom_cross(a, b, d, c, NULL));
        if (x) {
            assert_true(vigil_geom_cross(a, b, c, d, &t));
            assert_true(t > 0.0f && t < 1.0f);
            assert_true(vigil_geom_seg_d2(a, b, c, d) == 0.0f);
        }
    }
}

static void segment_to_segment(void **state)
{
    (void)state;
    /* parallel, 3 apart, overlapping in x */
    assert_true(vigil_geom_seg_d2(P(0, 0), P(10, 0), P(2, 3), P(8, 3)) == 9.0f);
    /* end to end: the 3-4-5 gap between (10, 0) and (13, 4) */
    assert_true(vigil_geom_seg_d2(P(0, 0), P(10, 0), P(13, 4), P(20, 4)) == 25.0f);
    /* crossing, collinear overlap, touching ends: 0 */
    assert_true(vigil_geom_seg_d2(P(0, 0), P(4, 4), P(0, 4), P(4, 0)) == 0.0f);
    assert_true(vigil_geom_seg_d2(P(0, 0), P(4, 0), P(2, 0), P(6, 0)) == 0.0f);
    assert_true(vigil_geom_seg_d2(P(0, 0), P(4, 0), P(4, 0), P(4, 3)) == 0.0f);
    /* zero-length segments: point to segment, point to point */
    assert_true(vigil_geom_seg_d2(P(2, 5), P(2, 5), P(0, 0), P(10, 0)) == 25.0f);
    assert_true(vigil_geom_seg_d2(P(1, 2), P(1, 2), P(4, 6), P(4, 6)) == 25.0f);
    /* the nearest points: a T with a gap of 2 */
    struct vigil_pt p, q;
    assert_true(vigil_geom_seg_near(P(0, 0), P(10, 0), P(5, 2), P(5, 7), &p, &q) == 2.0f);
    assert_true(same(p, P(5, 0)) && same(q, P(5, 2)));
    assert_true(vigil_geom_seg_near(P(0, 0), P(4, 4), P(0, 4), P(4, 0), &p, &q) == 0.0f);
    assert_true(same(p, P(2, 2)) && same(q, P(2, 2)));
    uint32_t s = 17u;
    for (int i = 0; i < 300; i++) {
        struct vigil_pt a = rnd(&s), b = rnd(&s), c = rnd(&s), d = rnd(&s);
        float d2 = vigil_geom_seg_d2(a, b, c, d);
        /* the same set of candidates either way round: bit for bit */
        assert_true(d2 == vigil_geom_seg_d2(c, d, a, b));
        /* reversed segments: the same distance up to rounding */
        assert_near(vigil_geom_seg_d2(b, a, d, c), d2, 1e-4f * (1.0f + d2));
        float dn = vigil_geom_seg_near(a, b, c, d, &p, &q);
        assert_near(dn * dn, d2, 1e-4f * (1.0f + d2));
        assert_true(dn == vigil_geom_dist(p, q));
        /* p lies on a-b and q on c-d */
        assert_true(vigil_geom_pt_seg_d2(p, a, b) <= 1e-6f * (1.0f + d2));
        assert_true(vigil_geom_pt_seg_d2(q, c, d) <= 1e-6f * (1.0f + d2));
        /* the box gap never exceeds the distance */
        assert_true(vigil_geom_seg_gap2(a, b, c, d) <= d2 * (1.0f + 1e-5f) + 1e-6f);
    }
}

static void nearest_edge(void **state)
{
    (void)state;
    /* the square (0,0) (10,0) (10,10) (0,10) closed: edges 0 .. 3 */
    const struct vigil_pt sq4[5] = {{0, 0}, {10, 0}, {10, 10}, {0, 10}, {0, 0}};
    uint16_t hit = 99u;
    assert_true(vigil_geom_nearest(sq4, NULL, 4u, P(8, 5), -1.0f, INFINITY, &hit) == 4.0f);
    assert_int_equal(hit, 1);
    assert_true(vigil_geom_nearest(sq4, NULL, 4u, P(5, 11), -1.0f, INFINITY, &hit) == 1.0f);
    assert_int_equal(hit, 2);
    /* only edges 0 and 3 asked: the left edge at 2 */
    const uint16_t idx[2] = {0u, 3u};
    hit = 99u;
    assert_true(vigil_geom_nearest(sq4, idx, 2u, P(2, 5), -1.0f, INFINITY, &hit) == 4.0f);
    assert_int_equal(hit, 3);
    /* nothing below best: hit untouched */
    hit = 99u;
    assert_true(vigil_geom_nearest(sq4, NULL, 4u, P(5, 5), -1.0f, 1.0f, &hit) == 1.0f);
    assert_int_equal(hit, 99);
    /* stop once within 30: the first edge (25) ends the search */
    assert_true(vigil_geom_nearest(sq4, NULL, 4u, P(5, 5), 30.0f, INFINITY, &hit) == 25.0f);
    assert_int_equal(hit, 0);
}

static void boxes(void **state)
{
    (void)state;
    const struct vigil_rect a = {0, 0, 2, 2}, b = {5, 6, 7, 9}, c = {1, 1, 4, 4},
                            d = {2, 0, 3, 1};
    assert_true(vigil_geom_box_gap2(&a, &b) == 25.0f); /* 3 by 4 apart */
    assert_true(vigil_geom_box_gap2(&b, &a) == 25.0f);
    assert_true(vigil_geom_box_gap2(&a, &c) == 0.0f); /* overlapping */
    assert_true(vigil_geom_box_gap2(&a, &d) == 0.0f); /* touching */
    assert_true(vigil_geom_seg_gap2(P(0, 0), P(2, 2), P(7, 9), P(5, 6)) == 25.0f);
    assert_true(vigil_geom_in_box(&a, 0.0f, P(2, 1)));          /* on the edge */
    assert_false(vigil_geom_in_box(&a, 0.0f, P(2.01f, 1)));
    assert_true(vigil_geom_in_box(&a, 0.1f, P(2.05f, 1)));      /* grown */
    const struct vigil_rect r = {10, 10, 20, 20};
    assert_true(vigil_geom_seg_box(&r, 0.0f, P(0, 15), P(30, 15)));   /* through */
    assert_false(vigil_geom_seg_box(&r, 0.0f, P(0, 20), P(30, 20)));  /* along an edge */
    assert_false(vigil_geom_seg_box(&r, 0.0f, P(5, 15), P(15, 25)));  /* through a corner */
    assert_true(vigil_geom_seg_box(&r, 0.0f, P(5, 14), P(15, 25)));   /* cuts the corner */
    assert_true(vigil_geom_seg_box(&r, 0.0f, P(15, 15), P(15, 15)));  /* a point inside */
    assert_false(vigil_geom_seg_box(&r, 0.0f, P(25, 15), P(25, 15))); /* a point outside */
    assert_false(vigil_geom_seg_box(&r, 0.0f, P(0, 0), P(9, 30)));    /* beside it */
    assert_false(vigil_geom_seg_box(&r, 1.0f, P(0, 19.5f), P(30, 19.5f))); /* shrunk by 1 */
    assert_false(vigil_geom_seg_box(&r, 6.0f, P(15, 15), P(15, 15)));      /* no interior */
}

static void polygons(void **state)
{
    (void)state;
    const struct vigil_pt sq1[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    const struct vigil_pt cw[4] = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};
    /* the L: a 2 x 2 square less its upper right unit square, area 3 */
    const struct vigil_pt ell[6] = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
    assert_true(vigil_geom_area2(sq1, 4u, P(0, 0), NULL) == 2.0f);
    assert_true(vigil_geom_area2(cw, 4u, P(0, 0), NULL) == -2.0f);
    float per = 0.0f;
    assert_true(vigil_geom_area2(ell, 6u, P(0, 0), &per) == 6.0f);
    assert_true(per == 8.0f);
    assert_true(vigil_geom_area2(ell, 6u, P(-3, 5), NULL) == 6.0f); /* any origin */
    float b[4];
    vigil_geom_bbox(ell, 6u, b);
    assert_true(b[0] == 0.0f && b[1] == 0.0f && b[2] == 2.0f && b[3] == 2.0f);
    vigil_geom_bbox(&ell[3], 1u, b); /* one point */
    assert_true(b[0] == 1.0f && b[1] == 1.0f && b[2] == 1.0f && b[3] == 1.0f);
    assert_true(vigil_geom_inside(ell, 0, 6, P(0.5f, 1.5f)));
    assert_true(vigil_geom_inside(ell, 0, 6, P(1.5f, 0.5f)));
    assert_false(vigil_geom_inside(ell, 0, 6, P(1.5f, 1.5f))); /* the notch */
    assert_false(vigil_geom_inside(ell, 0, 6, P(3.0f, 0.5f)));
    /* on an edge the crossing number is half-open: the left and bottom
     * edges in, the right and top ones out */
    assert_true(vigil_geom_inside(sq1, 0, 4, P(0.0f, 0.5f)));
    assert_false(vigil_geom_inside(sq1, 0, 4, P(1.0f, 0.5f)));
    assert_true(vigil_geom_inside(sq1, 0, 4, P(0.5f, 0.0f)));
    assert_false(vigil_geom_inside(sq1, 0, 4, P(0.5f, 1.0f)));
    /* a hole: the area 0 .. 10 and the obstacle 4 .. 6 in one vertex array,
     * as the planner keeps them (polygon k at v[first[k] .. first[k + 1])) */
    const struct vigil_pt v[8] = {{0, 0}, {10, 0}, {10, 10}, {0, 10},
                                  {4, 4}, {6, 4}, {6, 6}, {4, 6}};
    struct vigil_pt in_hole = P(5, 5), in_area = P(2, 5);
    assert_true(vigil_geom_inside(v, 0, 4, in_hole) && vigil_geom_inside(v, 4, 8, in_hole));
    assert_true(vigil_geom_inside(v, 0, 4, in_area) && !vigil_geom_inside(v, 4, 8, in_area));
}

static void lane_line(void **state)
{
    (void)state;
    float x[5] = {3.0f, -1.0f, 2.0f, 2.0f, 0.5f};
    vigil_geom_sort(x, 5u);
    assert_true(x[0] == -1.0f && x[1] == 0.5f && x[2] == 2.0f && x[3] == 2.0f && x[4] == 3.0f);
    /* the U: 0 .. 3 wide, 3 high, a slot 1 .. 2 from y = 1 up */
    const struct vigil_pt u[8] = {{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
    float ix[8];
    assert_int_equal(vigil_geom_crossings(u, 0, 8, 2.0f, ix), 4);
    assert_true(ix[0] == 0.0f && ix[1] == 1.0f && ix[2] == 2.0f && ix[3] == 3.0f);
    assert_int_equal(vigil_geom_crossings(u, 0, 8, 0.5f, ix), 2);
    assert_true(ix[0] == 0.0f && ix[1] == 3.0f);
    assert_int_equal(vigil_geom_crossings(u, 0, 8, 5.0f, ix), 0);
    /* the line through a vertex: counted once where the boundary passes
     * through it, not at all at the apex of a triangle */
    const struct vigil_pt dia[4] = {{0, 1}, {1, 0}, {2, 1}, {1, 2}};
    const struct vigil_pt tri[3] = {{0, 0}, {4, 0}, {2, 2}};
    assert_int_equal(vigil_geom_crossings(dia, 0, 4, 1.0f, ix), 2);
    assert_true(ix[0] == 0.0f && ix[1] == 2.0f);
    assert_int_equal(vigil_geom_crossings(tri, 0, 3, 2.0f, ix), 0);
    /* a slanted edge: x on y = 1 of (0, 0)-(4, 2) is 2 */
    const struct vigil_pt sl[3] = {{0, 0}, {4, 2}, {0, 2}};
    assert_int_equal(vigil_geom_crossings(sl, 0, 3, 1.0f, ix), 2);
    assert_true(ix[0] == 0.0f && ix[1] == 2.0f);
}

static void capsules(void **state)
{
    (void)state;
    float lo, hi, w = sqrtf(0.75f);
    /* along the segment (0,0)-(10,0), radius 1 */
    assert_true(vigil_geom_capsule(P(0, 0), P(10, 0), 0.0f, 1.0f, &lo, &hi));
    assert_true(lo == -1.0f && hi == 11.0f);
    assert_true(vigil_geom_capsule(P(0, 0), P(10, 0), 0.5f, 1.0f, &lo, &hi));
    assert_near(lo, -w, 1e-6f);
    assert_near(hi, 10.0f + w, 1e-5f);
    assert_false(vigil_geom_capsule(P(0, 0), P(10, 0), 2.0f, 1.0f, &lo, &hi));
    /* the band is closed: a line exactly d from the segment meets it */
    assert_true(vigil_geom_capsule(P(0, 0), P(10, 0), -1.0f, 1.0f, &lo, &hi));
    assert_true(lo == 0.0f && hi == 10.0f);
    /* across a vertical segment: the band, then the end disc */
    assert_true(vigil_geom_capsule(P(0, 0), P(0, 10), 5.0f, 1.0f, &lo, &hi));
    assert_true(lo == -1.0f && hi == 1.0f);
    assert_true(vigil_geom_capsule(P(0, 0), P(0, 10), -0.5f, 1.0f, &lo, &hi));
    assert_near(lo, -w, 1e-6f);
    assert_near(hi, w, 1e-6f);
    /* a diagonal: |x - y| <= sqrt 2 on y = 5 */
    assert_true(vigil_geom_capsule(P(0, 0), P(10, 10), 5.0f, 1.0f, &lo, &hi));
    assert_near(lo, 5.0f - sqrtf(2.0f), 1e-5f);
    assert_near(hi, 5.0f + sqrtf(2.0f), 1e-5f);
    /* the same segment the other way round: the same interval */
    float lo2, hi2;
    assert_true(vigil_geom_capsule(P(10, 10), P(0, 0), 5.0f, 1.0f, &lo2, &hi2));
    assert_near(lo2, lo, 1e-5f);
    assert_near(hi2, hi, 1e-5f);
    /* a zero-length segment is a disc */
    assert_true(vigil_geom_capsule(P(3, 0), P(3, 0), 0.5f, 1.0f, &lo, &hi));
    assert_near(lo, 3.0f - w, 1e-6f);
    assert_near(hi, 3.0f + w, 1e-6f);
    /* radius 0: only the segment's own line meets it */
    assert_false(vigil_geom_capsule(P(0, 0), P(10, 0), 0.5f, 0.0f, &lo, &hi));
    assert_true(vigil_geom_capsule(P(0, 0), P(10, 0), 0.0f, 0.0f, &lo, &hi));
    assert_true(lo == 0.0f && hi == 10.0f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(distances),    cmocka_unit_test(orientation),
        cmocka_unit_test(point_to_segment), cmocka_unit_test(crossing),
        cmocka_unit_test(segment_to_segment), cmocka_unit_test(nearest_edge),
        cmocka_unit_test(boxes),        cmocka_unit_test(polygons),
        cmocka_unit_test(lane_line),    cmocka_unit_test(capsules),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
