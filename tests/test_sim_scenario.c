/* Tests for host_sim/scenario.c: a full scenario parses; every error names
 * file, line and field; a failed parse leaves the output untouched. */
#include "vt.h"
#include "../host_sim/scenario.h"
#include "vigil/rng.h"

static struct sim_scenario sc;
static char err[SIM_ERR_LEN];

static int parse(const char *text)
{
    return sim_scenario_parse(&sc, "t.ini", text, strlen(text), err, sizeof err);
}

static void good_scenario(void **state)
{
    (void)state;
    assert_int_equal(parse("[world]\nname = a\nseed = 9\nduration = 100\nmission = grid\n"
                           "[area]\nrect = 0 0 10 5\nobstacle = 1 1 2 2\ntheta = pi/8\n"
                           "[radio]\nloss = 0.3\nkey = 000102030405060708090a0b0c0d0e0f\n"
                           "[uav]\nid = 4\nvmax = 0.5\nstart = 1 2\n"
                           "[uav]\nid = 5\nvmax = 0.25\ns = 3\n"
                           "[event]\nat = 50\nkind = join\nuav = 5\n"
                           "[event]\nat = 20\nkind = intruder\nid = 2\npos = 3 4\n"
                           "[grid]\nrow = ..@.\nrow = ....\nalgorithm = lrta\nD = 2\nstart = 0 1\n"),
                     0);
    assert_string_equal(sc.name, "a");
    assert_int_equal(sc.seed, 9);
    assert_int_equal(sc.n_obst, 1);
    assert_near(sc.theta, 0.39269908f, 1e-6);
    assert_near(sc.radio.loss, 0.3f, 1e-6);
    assert_int_equal(sc.radio.use_key, 1);
    assert_int_equal(sc.radio.key[15], 15);
    assert_int_equal(sc.n_uav, 2);
    assert_true(sc.uav[0].has_xy);
    assert_near(sc.uav[1].join, 50.0, 1e-9); /* join event sets the join time */
    assert_int_equal(sc.n_ev, 2);
    assert_int_equal(sc.ev[1].kind, SIM_EV_INTRUDER);
    assert_int_equal(sc.grid.w, 4);
    assert_int_equal(sc.grid.h, 2);
    assert_int_equal(sc.grid.d, 2);
    assert_string_equal(sc.grid.algorithm, "lrta");
}

static void errors_name_file_line_field(void **state)
{
    (void)state;
    static const struct { const char *text, *want; } cases[] = {
        { "[radio]\nloss = 2\n", "t.ini:2: [radio] loss: 2 outside [0, 1]" },
        { "[area]\n\nrect = 1 1 0 0\n", "t.ini:3: [area] rect: need x0 < x1" },
        { "[world]\nseed = -3\n", "t.ini:2: [world] seed:" },
        { "[area]\ntheta = pi/0\n", "t.ini:2: [area] theta: 'pi/0' is not a number" },
        { "[uav]\nvmax = 0\n", "t.ini:2: [uav] vmax: 0 outside" },
        { "[uav]\nid = 70000\n", "t.ini:2: [uav] id: 70000 outside [1, 65534]" },
        { "[area]\nrect = 0 0 1 1\n[uav]\nid = 2\n", "t.ini:3: [uav] vmax: missing" },
        { "[area]\nrect = 0 0 1 1\n[uav]\nid = 2\nvmax = 1\n[event]\nat = 1e6\nkind = fail\nuav = 2\n",
          "t.ini:6: [event] at:" },
        { "x = 1\n", "t.ini:1: [] x: key outside any section" },
        { "[world\n", "t.ini:1: malformed section header" },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        memset(&sc, 0x5a, sizeof sc);
        assert_int_equal(parse(cases[i].text), -1);
        if (strstr(err, cases[i].want) == NULL)
            fail_msg("case %zu: got '%s', want '%s'", i, err, cases[i].want);
        assert_int_equal(((unsigned char *)&sc)[0], 0x5a); /* untouched */
    }
}

/* Seeded mutations of a valid scenario: every outcome is a clean accept or
 * a reject whose message starts with the file name and a line number. */
static void mutations_never_crash(void **state)
{
    (void)state;
    static const char base[] =
        "[world]\nname = m\nduration = 50\n[area]\nrect = 0 0 10 5\nobstacle = 1 1 2 2\n"
        "[radio]\nloss = 0.3\n[uav]\nid = 4\nvmax = 0.5\nstart = 1 2\n"
        "[event]\nat = 20\nkind = intruder\nid = 2\npos = 3 4\n";
    static const char alphabet[] = "[]=;#.-0123456789 \n\tpiabcdxyz/,";
    struct vigil_rng r;
    vigil_rng_seed(&r, 2024u, 1u);
    char buf[sizeof base + 16];
    int accepted = 0, rejected = 0;
    for (int k = 0; k < 3000; k++) {
        memcpy(buf, base, sizeof base);
        size_t n = sizeof base - 1;
        int edits = 1 + (int)vigil_rng_below(&r, 4);
        for (int e = 0; e < edits; e++) {
            size_t at = vigil_rng_below(&r, (uint32_t)n);
            buf[at] = alphabet[vigil_rng_below(&r, sizeof alphabet - 1)];
        }
        if (parse(buf) == 0) {
            accepted++;
        } else {
            rejected++;
            if (strncmp(err, "t.ini:", 6) != 0 || err[6] < '0' || err[6] > '9')
                fail_msg("mutation %d: message '%s'", k, err);
        }
    }
    assert_true(accepted > 0);
    assert_true(rejected > 1000);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(good_scenario),
        cmocka_unit_test(errors_name_file_line_field),
        cmocka_unit_test(mutations_never_crash),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
