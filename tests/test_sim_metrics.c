/* Tests for host_sim/metrics.c: idleness on a grid, segment and partition
 * errors. */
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(segment_and_partition),
        cmocka_unit_test(area_idleness),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
