/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for host_sim/metrics.c: idleness on a grid, segment and partition
 * errors, convergence after a disturbance, the cells' window under each
 * warm-up rule, patrolling_sim node idleness and interferences
 * (hand-computed). */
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

/* Two cells of 1 m, A at (0.5, 0.5) and B at (1.5, 0.5), a tick of 1 s (a
 * visit: a cover after more than 1.5 s without one). A is covered at 1,
 * 2 (the same visit), 6, 12, 15; B at 5, 8, 14; samples at 3, 7, 9, 13, 16
 * (h of A, B: 1 3 | 1 2 | 3 1 | 1 5 | 1 2). Rule `first_visit` when
 * first_visit, else rule "seconds" from `from`. */
static void two_cells(struct area_idle *m, int first_visit, double from, double smp[5][3])
{
    static struct sim_scenario sc;
    memset(&sc, 0, sizeof sc);
    sc.area = (struct sim_rect){ 0, 0, 2, 1 };
    sc.idle_cell = 1.0f;
    sc.tick_ms = 1000;
    assert_int_equal(area_idle_init(m, &sc), 0);
    assert_int_equal(m->nfree, 2);
    area_idle_rule(m, first_visit, from);
    static const struct { double t; int cell; } ev[] = {
        { 1, 0 }, { 2, 0 }, { 3, -1 }, { 5, 1 }, { 6, 0 }, { 7, -1 }, { 8, 1 },
        { 9, -1 }, { 12, 0 }, { 13, -1 }, { 14, 1 }, { 15, 0 }, { 16, -1 },
    };
    int k = 0;
    for (size_t i = 0; i < sizeof ev / sizeof ev[0]; i++) {
        if (ev[i].cell < 0) {
            area_idle_sample(m, ev[i].t, &smp[k][0], &smp[k][1], &smp[k][2]);
            k++;
        } else {
            area_idle_cover(m, 0.5f + (float)ev[i].cell, 0.5f, 0.1f, ev[i].t);
            area_idle_cover(m, 0.5f + (float)ev[i].cell, 0.5f, 0.1f, ev[i].t); /* a second UAV */
        }
    }
}

/* The time series ignores the rule: max, mean and standard deviation of h
 * over both cells at every sample. */
static void cells_sample_stats(void **state)
{
    (void)state;
    static const double want[5][3] = {
        { 3, 2, 1 }, { 2, 1.5, 0.5 }, { 3, 2, 1 }, { 5, 3, 2 }, { 2, 1.5, 0.5 },
    };
    for (int rule = 0; rule < 2; rule++) {
        struct area_idle m;
        double smp[5][3];
        two_cells(&m, rule, 7.0, smp);
        for (int k = 0; k < 5; k++)
            for (int j = 0; j < 3; j++)
                assert_near(smp[k][j], want[k][j], 1e-12);
        assert_int_equal(m.acc[0].visits, 4); /* 1-2, 6, 12, 15 */
        assert_int_equal(m.acc[1].visits, 3);
        assert_int_equal(m.visits[0], 5);     /* ticks covered (heatmap) */
        area_idle_free(&m);
    }
}

/* Rule "seconds" from 0: the start is a visit of every cell. A's
 * intervals 4, 6, 3 (the cover at 1 continues the start's visit); B's 5
 * (from the start), 3, 6. Per cell h: A 1 1 3 1 1, B 3 2 1 5 2. */
static void cells_warmup_from_start(void **state)
{
    (void)state;
    struct area_idle m;
    double smp[5][3];
    two_cells(&m, 0, 0.0, smp);
    struct area_window w;
    area_idle_window(&m, &w);
    assert_int_equal(w.samples, 5);
    assert_near(w.peak, 5.0, 1e-12);
    assert_near(w.avg_max, 3.0, 1e-12);          /* (3 + 2 + 3 + 5 + 2) / 5 */
    assert_near(w.avg_mean, 2.0, 1e-12);
    assert_near(w.idle_avg, 2.0, 1e-12);         /* (7/5 + 13/5) / 2 */
    assert_near(w.idle_avg_std, 0.6, 1e-12);
    assert_near(w.idle_max, 5.0, 1e-12);
    assert_near(w.idle_max_std, 1.0, 1e-12);     /* 3 and 5 */
    assert_int_equal(w.intervals, 6);
    assert_near(w.iv_avg, 27.0 / 6.0, 1e-12);
    assert_near(w.iv_std, sqrt(131.0 / 6.0 - 4.5 * 4.5), 1e-9);
    assert_near(w.iv_max, 6.0, 1e-12);
    assert_near(w.iv_cell_std, 1.0 / 6.0, 1e-9); /* 13/3 and 14/3 */
    assert_int_equal(w.cells_no_interval, 0);
    assert_int_equal(w.cells_no_sample, 0);
    assert_near(m.acc[0].imax, 6.0, 1e-12);
    area_idle_free(&m);
}

/* Rule "seconds" from 7: samples 7, 9, 13, 16; a cell opens at its first
 * visit at t >= 7 (A at 12, B at 8), so A keeps 3 and B 6. */
static void cells_warmup_seconds(void **state)
{
    (void)state;
    struct area_idle m;
    double smp[5][3];
    two_cells(&m, 0, 7.0, smp);
    struct area_window w;
    area_idle_window(&m, &w);
    assert_int_equal(w.samples, 4);
    assert_near(w.peak, 5.0, 1e-12);
    assert_near(w.avg_max, 3.0, 1e-12);          /* (2 + 3 + 5 + 2) / 4 */
    assert_near(w.avg_mean, 2.0, 1e-12);         /* (1.5 + 2 + 3 + 1.5) / 4 */
    assert_near(w.idle_avg, 2.0, 1e-12);         /* (1.5 + 2.5) / 2 */
    assert_near(w.idle_avg_std, 0.5, 1e-12);
    assert_int_equal(m.acc[0].samples, 4);
    assert_int_equal(w.intervals, 2);
    assert_near(w.iv_avg, 4.5, 1e-12);
    assert_near(w.iv_std, 1.5, 1e-12);
    assert_near(w.iv_max, 6.0, 1e-12);
    assert_near(w.iv_cell_std, 1.5, 1e-12);
    area_idle_free(&m);
}

/* Rule first_visit (patrolling_sim's): a cell counts from its first visit
 * (A at 1, B at 5), which closes no interval: A 4, 6, 3; B 3, 6. The
 * sample at 3 counts A alone. */
static void cells_warmup_first_visit(void **state)
{
    (void)state;
    struct area_idle m;
    double smp[5][3];
    two_cells(&m, 1, 99.0, smp); /* from is ignored */
    struct area_window w;
    area_idle_window(&m, &w);
    assert_int_equal(w.samples, 5);
    assert_int_equal(m.acc[1].samples, 4);
    assert_near(w.avg_max, 13.0 / 5.0, 1e-12);   /* (1 + 2 + 3 + 5 + 2) / 5 */
    assert_near(w.avg_mean, 9.0 / 5.0, 1e-12);   /* (1 + 1.5 + 2 + 3 + 1.5) / 5 */
    assert_near(w.idle_avg, 1.95, 1e-12);        /* (7/5 + 10/4) / 2 */
    assert_near(w.idle_avg_std, 0.55, 1e-12);
    assert_near(w.idle_max, 5.0, 1e-12);
    assert_int_equal(w.intervals, 5);
    assert_near(w.iv_avg, 4.4, 1e-12);
    assert_near(w.iv_std, sqrt(106.0 / 5.0 - 4.4 * 4.4), 1e-9);
    assert_near(w.iv_cell_std, (4.5 - 13.0 / 3.0) / 2.0, 1e-9);
    area_idle_free(&m);
}

/* A cell no footprint reaches: idle since t = 0 under rule "seconds",
 * left out (and counted) under first_visit. */
static void cells_never_visited(void **state)
{
    (void)state;
    static struct sim_scenario sc;
    memset(&sc, 0, sizeof sc);
    sc.area = (struct sim_rect){ 0, 0, 1, 1 };
    sc.idle_cell = 1.0f;
    sc.tick_ms = 100;
    for (int rule = 0; rule < 2; rule++) {
        struct area_idle m;
        assert_int_equal(area_idle_init(&m, &sc), 0);
        area_idle_rule(&m, rule, 2.0);
        double mx, mean, sd;
        area_idle_sample(&m, 1.0, &mx, &mean, &sd);
        area_idle_sample(&m, 4.0, &mx, &mean, &sd);
        assert_near(mx, 4.0, 1e-12);
        assert_near(sd, 0.0, 1e-12);
        struct area_window w;
        area_idle_window(&m, &w);
        assert_int_equal(w.cells_no_interval, 1);
        assert_int_equal(w.cells_no_sample, rule ? 1 : 0);
        assert_int_equal(w.samples, rule ? 0 : 1);
        assert_near(w.idle_avg, rule ? 0.0 : 4.0, 1e-12);
        area_idle_free(&m);
    }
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
        cmocka_unit_test(cells_sample_stats),
        cmocka_unit_test(cells_warmup_from_start),
        cmocka_unit_test(cells_warmup_seconds),
        cmocka_unit_test(cells_warmup_first_visit),
        cmocka_unit_test(cells_never_visited),
        cmocka_unit_test(threshold_sees_one_missing_segment),
        cmocka_unit_test(empty_window_never_converges),
        cmocka_unit_test(node_span),
        cmocka_unit_test(node_stats_by_hand),
        cmocka_unit_test(interferences_windowed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
