/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Tests for vigil/geo.h: WGS-84 degE7 to the mission frame, against a
 * double-precision reference (geodetic -> ECEF -> east, north at home)
 * written here from the ellipsoid's definition, on the host and on the
 * Cortex-M4 (whose double is in software).
 */
#include "vt.h"
#include "vigil/geo.h"
#include "vigil/rng.h"

static const double A = 6378137.0, F = 1.0 / 298.257223563;
static const double PI = 3.14159265358979323846;

static void ecef(double lat, double lon, double *p)
{
    double e2 = F * (2.0 - F), s = sin(lat), n = A / sqrt(1.0 - e2 * s * s);
    p[0] = n * cos(lat) * cos(lon);
    p[1] = n * cos(lat) * sin(lon);
    p[2] = n * (1.0 - e2) * s;
}

/* East and north of (lat, lon) at home, both degE7, on the ellipsoid. */
static void ref_local(int32_t lat0, int32_t lon0, int32_t lat, int32_t lon, double *x, double *y)
{
    double k = PI / 180.0 * 1e-7, h[3], p[3];
    double la0 = lat0 * k, lo0 = lon0 * k;
    ecef(la0, lo0, h);
    ecef(lat * k, lon * k, p);
    double d[3] = {p[0] - h[0], p[1] - h[1], p[2] - h[2]};
    *x = -sin(lo0) * d[0] + cos(lo0) * d[1];
    *y = -sin(la0) * cos(lo0) * d[0] - sin(la0) * sin(lo0) * d[1] + cos(la0) * d[2];
}

static int32_t clamp_e7(double v, double lim)
{
    return (int32_t)llround(v < -lim ? -lim : v > lim ? lim : v);
}

/* Points uniform in the 10 km disc about homes at every latitude up to
 * 89.9 degrees and every longitude (the antimeridian included): the float
 * result is within 0.1 m of the reference (the target), and in fact far
 * closer. */
static void within_10km_error_below_a_decimetre(void **state)
{
    (void)state;
    struct vigil_rng r;
    vigil_rng_seed(&r, 84u, 7u);
    double worst = 0.0, worst_far = 0.0;
    int n = 0;
    for (int it = 0; it < 4000; it++) {
        double lat0 = (vigil_rng_unit(&r) * 2.0 - 1.0) * 89.9;
        double lon0 = it % 5 == 0 ? (vigil_rng_below(&r, 2) ? 179.99 : -179.99)
                                  : (vigil_rng_unit(&r) * 2.0 - 1.0) * 180.0;
        int32_t la0 = clamp_e7(lat0 * 1e7, 9e8), lo0 = clamp_e7(lon0 * 1e7, 1.8e9);
        struct vigil_geo_home h;
        assert_int_equal(vigil_geo_home(&h, la0, lo0), 0);
        double dist = 10000.0 * sqrt(vigil_rng_unit(&r)), brg = 2.0 * PI * vigil_rng_unit(&r);
        double m = 6.35e6, nn = 6.39e6 * cos(lat0 * PI / 180.0);
        double lat = lat0 + dist * cos(brg) / m * 180.0 / PI;
        double lon = lon0 + dist * sin(brg) / nn * 180.0 / PI;
        if (lat > 90.0 || lat < -90.0) {
            continue;
        }
        lon = lon > 180.0 ? lon - 360.0 : lon < -180.0 ? lon + 360.0 : lon;
        int32_t la = clamp_e7(lat * 1e7, 9e8), lo = clamp_e7(lon * 1e7, 1.8e9);
        double rx, ry;
        ref_local(la0, lo0, la, lo, &rx, &ry);
        if (hypot(rx, ry) > 10000.0) {
            continue; /* the rough inverse above overshot the disc */
        }
        float x = 0.0f, y = 0.0f;
        assert_int_equal(vigil_geo_local(&h, la, lo, &x, &y), 0);
        double e = hypot((double)x - rx, (double)y - ry);
        worst = e > worst ? e : worst;
        if (hypot(rx, ry) > 9000.0) {
            worst_far = e > worst_far ? e : worst_far;
        }
        n++;
    }
    print_message("%d points within 10 km: worst error %.4f m (%.4f m beyond 9 km)\n", n,
                  worst, worst_far);
    assert_true(n > 3000);
    assert_true(worst <= 0.1);
}

/* Home is the origin; a degree of latitude north is about 111 km north
 * and no east; the frame's axes: east is +x, north is +y. */
static void axes_and_origin(void **state)
{
    (void)state;
    struct vigil_geo_home h;
    assert_int_equal(vigil_geo_home(&h, 473977420, 85455940), 0); /* 47.397742 N, 8.545594 E */
    float x = 1.0f, y = 1.0f;
    assert_int_equal(vigil_geo_local(&h, 473977420, 85455940, &x, &y), 0);
    assert_true(x == 0.0f && y == 0.0f);
    assert_int_equal(vigil_geo_local(&h, 473977420 + 100000, 85455940, &x, &y), 0);
    assert_true(y > 1100.0f && y < 1115.0f && fabsf(x) < 0.01f); /* 0.01 degree north */
    assert_int_equal(vigil_geo_local(&h, 473977420, 85455940 + 100000, &x, &y), 0);
    assert_true(x > 740.0f && x < 760.0f && fabsf(y) < 0.1f); /* 0.01 degree east */
    assert_int_equal(vigil_geo_local(&h, 473977420, 85455940 - 100000, &x, &y), 0);
    assert_true(x < -740.0f);
}

/* Bad inputs are refused and change nothing. */
static void bad_inputs_refused(void **state)
{
    (void)state;
    struct vigil_geo_home h, keep;
    assert_int_equal(vigil_geo_home(&h, 0, 1799999000), 0);
    keep = h;
    assert_int_equal(vigil_geo_home(&h, 900000001, 0), VIGIL_ERR_RANGE);
    assert_int_equal(vigil_geo_home(&h, 0, -1800000001), VIGIL_ERR_RANGE);
    assert_int_equal(vigil_geo_home(NULL, 0, 0), VIGIL_ERR_INVAL);
    assert_memory_equal(&h, &keep, sizeof h);
    float x = 7.0f, y = 8.0f;
    assert_int_equal(vigil_geo_local(&h, -900000001, 0, &x, &y), VIGIL_ERR_RANGE);
    assert_int_equal(vigil_geo_local(&h, 10000000, 1799999000, &x, &y), VIGIL_ERR_RANGE); /* 111 km */
    assert_int_equal(vigil_geo_local(&h, 0, 1799999000, NULL, &y), VIGIL_ERR_INVAL);
    assert_true(x == 7.0f && y == 8.0f);
    /* across the antimeridian: 0.002 degree east of 179.9999 E is 179.9981 W */
    assert_int_equal(vigil_geo_local(&h, 0, -1799981000, &x, &y), 0);
    assert_true(x > 200.0f && x < 250.0f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(within_10km_error_below_a_decimetre),
        cmocka_unit_test(axes_and_origin),
        cmocka_unit_test(bad_inputs_refused),
    };
    return cmocka_run_group_tests_name("geo", tests, NULL, NULL);
}
