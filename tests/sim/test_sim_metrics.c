/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for host_sim/metrics.c: idleness on a grid, segment and partition
 * errors, convergence after a disturbance, patrolling_sim node idleness and
 * interferences (hand-computed). */
#include <math.h>
#include "vt.h"
#include "metrics.h"

static void segment_and_partition(void **state)
{
    (void)state;
    struct seg_view v[3] = { { 50, 100, 0.5f }, { 0, 20, 0.2f }, { 20, 50, 0.3f } };
    double part;
    assert_near(segment_error(v, 3, 100.0f, &part), 0.0, 1e-6);
    assert_near(part, 0.0, 1e-9);
    /* sorted in place by a */
    assert_true(v[0].a == 0 && v[1].a == 20 && v[2].a == 50);
    v[1].b = 40; /* gap [40, 50] */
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
 * converge: the world merges such disturbances (world_add_dist in world_events.c). */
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

/* Nodes every 2 m of a 10 m path (0, 2, .., 10): which nodes a move
 * reaches, start excluded, end included, the path ends (s = 0, s = L) too. */
static void node_span(void **state)
{
    (void)state;
    struct node_idle m;
    assert_int_equal(node_idle_init(&m, 10.0f, 6), 0);
    int first = -1, dir = 0;
    assert_int_equal(node_idle_span(&m, 3.0f, 3.0f, &first, &dir), 0);
    assert_int_equal(node_idle_span(&m, 0.5f, 4.0f, &first, &dir), 2);
    assert_int_equal(first, 1);
    assert_int_equal(dir, 1);
    assert_int_equal(node_idle_span(&m, 4.0f, 1.9f, &first, &dir), 1); /* 4 itself excluded */
    assert_int_equal(first, 1);
    assert_int_equal(dir, -1);
    assert_int_equal(node_idle_span(&m, 0.3f, 0.0f, &first, &dir), 1); /* the path start */
    assert_int_equal(first, 0);
    assert_int_equal(node_idle_span(&m, 9.9f, 10.0f, &first, &dir), 1); /* the path end */
    assert_int_equal(first, 5);
    /* float rounding: 5.99999 is node 3 (s = 6) */
    assert_int_equal(node_idle_span(&m, 5.5f, 5.99999f, &first, &dir), 1);
    assert_int_equal(first, 3);
    assert_int_equal(node_idle_span(&m, 10.0f, 0.0f, &first, &dir), 5);
    assert_int_equal(first, 4);
    node_idle_free(&m);
}

/* Three nodes; visits (t): node 0 at 1, 3, 7; node 1 at 2, 7; node 2 at
 * 4, 10. Intervals: node 0: 2, 4; node 1: 5; node 2: 6. By hand: global
 * min 2, max 6, avg 17/4, std sqrt(81/4 - (17/4)^2); node averages 3, 5, 6:
 * worst 6 (node 2), avg 14/3, median 5, std sqrt(70/3 - (14/3)^2); node
 * stds 1, 0, 0: avg 1/3; 7 visits, 4 intervals, 1 complete cycle. */
static void node_stats_by_hand(void **state)
{
    (void)state;
    struct node_idle m;
    assert_int_equal(node_idle_init(&m, 4.0f, 3), 0);
    struct node_stats st;
    double ws[3];
    assert_true(node_idle_visit(&m, 0, 1.0) < 0); /* a first visit closes nothing */
    node_idle_stats(&m, &st, ws);
    assert_int_equal(st.cycles, 0);
    assert_int_equal(st.intervals, 0);
    assert_int_equal(st.nodes_no_interval, 3);
    assert_true(node_idle_visit(&m, 1, 2.0) < 0);
    assert_near(node_idle_visit(&m, 0, 3.0), 2.0, 1e-12);
    assert_true(node_idle_visit(&m, 2, 4.0) < 0);
    assert_near(node_idle_visit(&m, 0, 7.0), 4.0, 1e-12);
    assert_near(node_idle_visit(&m, 1, 7.0), 5.0, 1e-12);
    node_idle_stats(&m, &st, ws);
    assert_int_equal(st.cycles, 0); /* node 2 has no interval yet */
    assert_int_equal(st.nodes_no_interval, 1);
    assert_near(node_idle_visit(&m, 2, 10.0), 6.0, 1e-12);
    node_idle_stats(&m, &st, ws);
    assert_int_equal(st.visits, 7);
    assert_int_equal(st.intervals, 4);
    assert_int_equal(st.cycles, 1);
    assert_int_equal(st.nodes_no_interval, 0);
    assert_near(st.gmin, 2.0, 1e-12);
    assert_near(st.gmax, 6.0, 1e-12);
    assert_near(st.gavg, 17.0 / 4.0, 1e-12);
    assert_near(st.gstd, sqrt(81.0 / 4.0 - (17.0 / 4.0) * (17.0 / 4.0)), 1e-9);
    assert_near(st.worst_avg, 6.0, 1e-12);
    assert_int_equal(st.worst_node, 2);
    assert_near(st.avg_avg, 14.0 / 3.0, 1e-12);
    assert_near(st.median_avg, 5.0, 1e-12);
    assert_near(st.std_avg, sqrt(70.0 / 3.0 - (14.0 / 3.0) * (14.0 / 3.0)), 1e-9);
    assert_near(st.avg_std, 1.0 / 3.0, 1e-12);
    /* an even number of node averages: the median is the mean of the middle two */
    struct node_idle m4;
    assert_int_equal(node_idle_init(&m4, 3.0f, 4), 0);
    double t[4] = { 1, 2, 4, 8 };
    for (int k = 0; k < 4; k++) {
        node_idle_visit(&m4, k, 0.0);
        node_idle_visit(&m4, k, t[k]);
    }
    double ws4[4];
    node_idle_stats(&m4, &st, ws4);
    assert_near(st.median_avg, 3.0, 1e-12);
    assert_int_equal(st.cycles, 1);
    node_idle_free(&m4);
    node_idle_free(&m);
}

/* Interferences are cumulative and counted at most once per
 * INTERF_WINDOW_S per UAV. */
static void interferences_windowed(void **state)
{
    (void)state;
    struct interf m;
    assert_int_equal(interf_init(&m, 2), 0);
    assert_int_equal(interf_update(&m, 0, 0, 0.0), 0);            /* nobody near */
    assert_int_equal(interf_update(&m, 0, 1, 0.5), 1);
    assert_int_equal(interf_open(&m, 0, 0.5 + INTERF_WINDOW_S - 0.1), 0);
    assert_int_equal(interf_update(&m, 0, 1, 5.0), 0);            /* same window */
    assert_int_equal(interf_update(&m, 1, 1, 5.0), 1);            /* the other UAV */
    assert_int_equal(interf_update(&m, 0, 1, 0.5 + INTERF_WINDOW_S), 1);
    assert_int_equal(m.count, 3);
    interf_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(segment_and_partition),
        cmocka_unit_test(area_idleness),
        cmocka_unit_test(threshold_sees_one_missing_segment),
        cmocka_unit_test(empty_window_never_converges),
        cmocka_unit_test(node_span),
        cmocka_unit_test(node_stats_by_hand),
        cmocka_unit_test(interferences_windowed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
