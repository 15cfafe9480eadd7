/* Tests for host_sim/metrics.c: idleness on a grid, segment and partition
 * errors, convergence after a disturbance. */
#include "vt.h"
#include "../host_sim/metrics.h"

static void segment_and_partition(void **state)
{
    (void)state;
    struct seg_view v[3] = { { 50, 100, 0.5f }, { 0, 20, 0.2f }, { 20, 50, 0.3f } };
    double part;
    assert_near(segment_error(v, 3, 100.0f, &part), 0.0, 1e-6);
    assert_near(part, 0.0, 1e-9);
    v[2].b = 40; /* gap [40, 50] */
    assert_near(segment_error(v, 3, 100.0f, &part), 0.1, 1e-6);
    assert_near(part, 0.1, 1e-6);
}

static void area_idleness(void **state)
{
    (void)state;
    static struct sim_scenario sc;
    memset(&sc, 0, sizeof sc);
    sc.area = (struct sim_rect){ 0, 0, 10, 10 };
    sc.obst[0] = (struct sim_rect){ 0, 0, 5, 10 };
    sc.n_obst = 1;
    sc.idle_cell = 1.0f;
    struct area_idle m;
    assert_int_equal(area_idle_init(&m, &sc), 0);
    assert_int_equal(m.nfree, 50);
    area_idle_cover(&m, 7.5f, 5.0f, 100.0f, 10.0); /* everything */
    double mx, mean;
    area_idle_stat(&m, 12.0, &mx, &mean);
    assert_near(mx, 2.0, 1e-9);
    assert_near(mean, 2.0, 1e-9);
    area_idle_cover(&m, 9.5f, 9.5f, 0.1f, 12.0); /* one cell */
    area_idle_stat(&m, 13.0, &mx, &mean);
    assert_near(mx, 3.0, 1e-9);
    assert_near(mean, (49.0 * 3.0 + 1.0) / 50.0, 1e-9);
    area_idle_free(&m);
}

/* n samples, 1 s apart from t = 0, all with the same errors. */
static void fill(struct sample *s, int n, double seg, double part, int nlive)
{
    for (int i = 0; i < n; i++)
        s[i] = (struct sample){ .t = i, .seg = seg, .part = part, .nlive = nlive };
}

/* 30 UAVs, one failed: a gap of one segment is a partition error of about
 * 1/30 = 0.033. With the fixed threshold eps = 0.05 (before) this sample
 * passed and the run said "converged after 0 s"; relative to L / N it
 * does not. */
static void threshold_sees_one_missing_segment(void **state)
{
    (void)state;
    static struct sample s[200];
    fill(s, 200, 0.0, 1.0 / 29.0, 29);
    assert_true(converge_threshold(0.25f, 29) < 1.0 / 29.0);
    assert_true(converge_after(s, 200, 0.0, 1e300, 0.25f, 60.0f) < 0);
    assert_near(converge_threshold(0.25f, 6), 0.25 / 6, 1e-9);
    assert_near(converge_threshold(0.25f, 0), 0.25, 1e-9); /* no UAV: no division by 0 */
    for (int i = 50; i < 200; i++) /* the gap closes at t = 50 s */
        s[i].part = 0.001;
    assert_near(converge_after(s, 200, 10.0, 1e300, 0.25f, 60.0f), 40.0, 1e-9);
    s[120].seg = 0.2; /* a relapse restarts the clock */
    assert_near(converge_after(s, 200, 10.0, 1e300, 0.25f, 60.0f), 111.0, 1e-9);
}

/* A window with no sample (the next disturbance in the same tick) cannot
 * converge: the world merges such disturbances (world.c add_dist). */
static void empty_window_never_converges(void **state)
{
    (void)state;
    static struct sample s[100];
    fill(s, 100, 0.0, 0.0, 4);
    assert_true(converge_after(s, 100, 20.0, 20.0, 0.25f, 0.0f) < 0);
    assert_near(converge_after(s, 100, 20.0, 1e300, 0.25f, 60.0f), 0.0, 1e-9);
    /* held for less than converge_hold before the next disturbance */
    assert_true(converge_after(s, 100, 20.0, 50.0, 0.25f, 60.0f) < 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(segment_and_partition),
        cmocka_unit_test(area_idleness),
        cmocka_unit_test(threshold_sees_one_missing_segment),
        cmocka_unit_test(empty_window_never_converges),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
