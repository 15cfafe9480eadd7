/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Tests for vigil/fmath.h against the C library's double sin, cos, tan and
 * atan2, on the host and on the Cortex-M4: the error bounds the header
 * states, the small angles geo.c feeds the sine, the cosine and tangent
 * over the planner's angles, the octants and the special values of the arc
 * tangent.
 */
#include "vt.h"
#include "vigil/fmath.h"
#include "vigil/rng.h"

static const double PI = 3.14159265358979323846;

/* [-pi, pi] evenly and at random: within 1.5e-7 absolute, 3e-7 relative. */
static void sin_within_bounds_on_a_turn(void **state)
{
    (void)state;
    struct vigil_rng r;
    vigil_rng_seed(&r, 31u, 4u);
    double worst_abs = 0.0, worst_rel = 0.0;
    for (int i = 0; i <= 40000; i++) {
        float x = i <= 20000 ? (float)(PI * (i - 10000) / 10000.0)
                             : (float)(PI * (2.0 * vigil_rng_unit(&r) - 1.0));
        if (x > 3.14159274f || x < -3.14159274f) {
            continue;
        }
        double ref = sin((double)x), e = fabs((double)vigil_sinf(x) - ref);
        worst_abs = e > worst_abs ? e : worst_abs;
        if (ref != 0.0 && e / fabs(ref) > worst_rel) {
            worst_rel = e / fabs(ref);
        }
    }
    print_message("sin on [-pi, pi]: worst %.3g absolute, %.3g relative\n", worst_abs, worst_rel);
    assert_true(worst_abs <= 1.5e-7);
    assert_true(worst_rel <= 3e-7);
}

/* The angles of geo.c (a degE7 difference is 1.745e-9 rad): relative
 * error within 3e-7 from 1e-13 to 1 rad, both signs; sin(0) is 0. */
static void sin_small_angles_relative(void **state)
{
    (void)state;
    double worst = 0.0;
    for (int d = -12; d <= -1; d++) {
        for (int m = 1; m <= 99; m += 7) {
            double v = m * 0.1 * pow(10.0, d);
            for (int sg = -1; sg <= 1; sg += 2) {
                float x = (float)(sg * v);
                double ref = sin((double)x), e = fabs((double)vigil_sinf(x) - ref) / fabs(ref);
                worst = e > worst ? e : worst;
            }
        }
    }
    print_message("sin of small angles: worst relative error %.3g\n", worst);
    assert_true(worst <= 3e-7);
    assert_true(vigil_sinf(0.0f) == 0.0f);
    assert_true(vigil_sinf(1.74532925e-9f) == 1.74532925e-9f);
}

/* On to 3 pi / 2 within the same bound; NaN beyond it, for NaN and for
 * infinities. */
static void sin_domain_and_specials(void **state)
{
    (void)state;
    double worst = 0.0;
    for (int i = -15000; i <= 15000; i++) {
        float x = (float)(1.5 * PI * i / 15000.0);
        if (x > 4.71238898f || x < -4.71238898f) {
            continue;
        }
        double e = fabs((double)vigil_sinf(x) - sin((double)x));
        worst = e > worst ? e : worst;
    }
    print_message("sin on [-3 pi/2, 3 pi/2]: worst absolute error %.3g\n", worst);
    assert_true(worst <= 1.5e-7);
    assert_near(vigil_sinf(4.7f), sin(4.7), 1.5e-7);
    assert_true(isnan(vigil_sinf(4.72f)));
    assert_true(isnan(vigil_sinf(-4.72f)));
    assert_true(isnan(vigil_sinf(1.0e7f)));
    assert_true(isnan(vigil_sinf(NAN)));
    assert_true(isnan(vigil_sinf(INFINITY)));
    assert_true(isnan(vigil_sinf(-INFINITY)));
}

/* [-2 pi, 2 pi] evenly and at random, and the planner's rotations
 * (directions in [0, pi) and those plus pi/2): within 1.5e-7 absolute;
 * cos(0) is 1, the cosine even; NaN beyond 2 pi. */
static void cos_within_bound_on_two_turns(void **state)
{
    (void)state;
    struct vigil_rng r;
    vigil_rng_seed(&r, 33u, 6u);
    double worst = 0.0;
    for (int i = 0; i <= 60000; i++) {
        float x = i <= 40000 ? (float)(2.0 * PI * (i - 20000) / 20000.0)
                             : (float)(2.0 * PI * (2.0 * vigil_rng_unit(&r) - 1.0));
        if (x > 6.28318548f || x < -6.28318548f) {
            continue;
        }
        double e = fabs((double)vigil_cosf(x) - cos((double)x));
        worst = e > worst ? e : worst;
        assert_true(vigil_cosf(-x) == vigil_cosf(x));
    }
    for (int i = 0; i < 4096; i++) {
        float a = 3.14159265f * (float)i / 4096.0f, b = a + 1.5707964f;
        double e = fabs((double)vigil_cosf(a) - cos((double)a));
        double f = fabs((double)vigil_cosf(b) - cos((double)b));
        worst = e > worst ? e : worst;
        worst = f > worst ? f : worst;
    }
    print_message("cos on [-2 pi, 2 pi]: worst absolute error %.3g\n", worst);
    assert_true(worst <= 1.5e-7);
    assert_true(vigil_cosf(0.0f) == 1.0f);
    assert_true(isnan(vigil_cosf(6.3f)));
    assert_true(isnan(vigil_cosf(-6.3f)));
    assert_true(isnan(vigil_cosf(NAN)));
    assert_true(isnan(vigil_cosf(INFINITY)));
}

/* (-pi/2, pi/2) evenly, at random and near both ends (where the tangent
 * grows past 1e7): within 4e-7 relative of the double tan; tan(0) is 0,
 * the tangent odd; NaN from the float nearest pi/2 on. */
static void tan_within_bound_relative(void **state)
{
    (void)state;
    struct vigil_rng r;
    vigil_rng_seed(&r, 34u, 7u);
    double worst = 0.0;
    for (int i = 0; i <= 50000; i++) {
        float x = i <= 30000 ? (float)(0.5 * PI * (i - 15000) / 15000.0)
                             : (float)(0.5 * PI * (2.0 * vigil_rng_unit(&r) - 1.0));
        if (!(fabsf(x) < 1.57079637f) || x == 0.0f) {
            continue;
        }
        double ref = tan((double)x), e = fabs((double)vigil_tanf(x) - ref) / fabs(ref);
        worst = e > worst ? e : worst;
        assert_true(vigil_tanf(-x) == -vigil_tanf(x));
    }
    float x = 1.57079625f; /* the float below pi/2 */
    for (int i = 0; i < 2000; i++, x = nextafterf(x, 0.0f)) {
        double ref = tan((double)x), e = fabs((double)vigil_tanf(x) - ref) / fabs(ref);
        worst = e > worst ? e : worst;
    }
    print_message("tan on (-pi/2, pi/2): worst relative error %.3g\n", worst);
    assert_true(worst <= 4e-7);
    assert_true(vigil_tanf(0.0f) == 0.0f);
    assert_near(vigil_tanf(0.39269908f), tan(0.39269908), 1e-7); /* pi/8 */
    assert_true(vigil_tanf(1.57079625f) > 1.0e7f);
    assert_true(isnan(vigil_tanf(1.57079637f)));
    assert_true(isnan(vigil_tanf(-1.57079637f)));
    assert_true(isnan(vigil_tanf(NAN)));
}

/* Every direction at radii from 1e-6 to 1e6, and random pairs: within
 * 3e-7 rad (1.7e-5 degrees) of the double atan2. */
static void atan2_within_bound_all_around(void **state)
{
    (void)state;
    struct vigil_rng r;
    vigil_rng_seed(&r, 32u, 5u);
    double worst = 0.0;
    for (int i = 0; i < 36000; i++) {
        double th = 2.0 * PI * i / 36000.0 - PI;
        double rad = pow(10.0, (double)(i % 13) - 6.0);
        float x = (float)(rad * cos(th)), y = (float)(rad * sin(th));
        double e = fabs((double)vigil_atan2f(y, x) - atan2((double)y, (double)x));
        worst = e > worst ? e : worst;
    }
    for (int i = 0; i < 4000; i++) {
        float x = (float)(200.0 * vigil_rng_unit(&r) - 100.0);
        float y = (float)(200.0 * vigil_rng_unit(&r) - 100.0);
        double e = fabs((double)vigil_atan2f(y, x) - atan2((double)y, (double)x));
        worst = e > worst ? e : worst;
    }
    print_message("atan2: worst error %.3g rad = %.3g degrees\n", worst, worst * 180.0 / PI);
    assert_true(worst <= 3e-7);
}

/* The axes and diagonals exactly where they belong; (0, 0) is 0; infinities
 * give the octant; NaN propagates. */
static void atan2_axes_and_specials(void **state)
{
    (void)state;
    assert_true(vigil_atan2f(0.0f, 1.0f) == 0.0f);
    assert_near(vigil_atan2f(1.0f, 0.0f), PI / 2.0, 1e-7);
    assert_near(vigil_atan2f(0.0f, -1.0f), PI, 2e-7);
    assert_near(vigil_atan2f(-1.0f, 0.0f), -PI / 2.0, 1e-7);
    assert_near(vigil_atan2f(1.0f, 1.0f), PI / 4.0, 1e-7);
    assert_near(vigil_atan2f(-2.0f, -2.0f), -3.0 * PI / 4.0, 2e-7);
    assert_near(vigil_atan2f(3.0f, -3.0f), 3.0 * PI / 4.0, 2e-7);
    assert_true(vigil_atan2f(0.0f, 0.0f) == 0.0f);
    assert_near(vigil_atan2f(INFINITY, INFINITY), PI / 4.0, 1e-7);
    assert_near(vigil_atan2f(1.0f, -INFINITY), PI, 2e-7);
    assert_near(vigil_atan2f(-INFINITY, 5.0f), -PI / 2.0, 1e-7);
    assert_true(isnan(vigil_atan2f(NAN, 1.0f)));
    assert_true(isnan(vigil_atan2f(1.0f, NAN)));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sin_within_bounds_on_a_turn),
        cmocka_unit_test(sin_small_angles_relative),
        cmocka_unit_test(sin_domain_and_specials),
        cmocka_unit_test(cos_within_bound_on_two_turns),
        cmocka_unit_test(tan_within_bound_relative),
        cmocka_unit_test(atan2_within_bound_all_around),
        cmocka_unit_test(atan2_axes_and_specials),
    };
    return cmocka_run_group_tests_name("fmath", tests, NULL, NULL);
}
