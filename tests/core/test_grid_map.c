/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for host_sim/mapload.c (Moving AI .map parser), tools/bench/grid_layouts.c
 * (the M0-M3 layouts and their property checker) and the map check of
 * tools/baselines/pgopt.c that bench_grid and pg_opt apply, host and target. */
#include "vt.h"

#include "vigil/config.h"
#include "vigil/err.h"
#include "vigil/grid.h"

#include "grid_layouts.h"
#include "mapload.h"
#include "pgopt.h"

static uint8_t blocked[VIGIL_GRID_MAX_CELLS], before[VIGIL_GRID_MAX_CELLS];
static char msg[160];

static int parse(const char *text, uint16_t *w, uint16_t *h)
{
    return mapload_parse(text, strlen(text), VIGIL_GRID_MAX_W, VIGIL_GRID_MAX_H, w, h,
                         blocked, msg, sizeof msg);
}

static void good_map(void **state)
{
    (void)state;
    uint16_t w = 0, h = 0;
    const char *m = "type octile\nheight 2\nwidth 3\nmap\n.@G\nSTW\n";
    assert_int_equal(parse(m, &w, &h), 0);
    assert_int_equal(w, 3);
    assert_int_equal(h, 2);
    static const uint8_t want[6] = {0, 1, 0, 0, 1, 1};
    assert_memory_equal(blocked, want, 6);
    assert_string_equal(msg, "");
    /* CRLF line endings and no final newline are accepted too */
    const char *crlf = "type octile\r\nheight 1\r\nwidth 2\r\nmap\r\n.@";
    assert_int_equal(parse(crlf, &w, &h), 0);
    assert_int_equal(w, 2);
    assert_int_equal(blocked[1], 1);
}

/* Each bad map fails with `code`, a message starting with `where`, and
 * leaves the outputs untouched. */
static void expect_bad(const char *text, int code, const char *where)
{
    uint16_t w = 77, h = 88;
    memset(blocked, 0xA5, sizeof blocked);
    memcpy(before, blocked, sizeof before);
    int rc = parse(text, &w, &h);
    if (rc != code || strncmp(msg, where, strlen(where)) != 0) {
        fail_msg("map %s: rc %d msg '%s', expected %d '%s...'", text, rc, msg, code, where);
    }
    assert_int_equal(w, 77);
    assert_int_equal(h, 88);
    assert_memory_equal(blocked, before, sizeof blocked);
}

static void malformed_maps_are_rejected_with_line_and_column(void **state)
{
    (void)state;
    /* bad header */
    expect_bad("type square\nheight 1\nwidth 1\nmap\n.\n", VIGIL_ERR_RANGE, "line 1, column 1:");
    expect_bad("", VIGIL_ERR_RANGE, "line 1, column 1:");
    expect_bad("type octile\nheigth 1\nwidth 1\nmap\n.\n", VIGIL_ERR_RANGE, "line 2, column 1:");
    expect_bad("type octile\nheight 1x\nwidth 1\nmap\n.\n", VIGIL_ERR_RANGE, "line 2, column 9:");
    expect_bad("type octile\nheight 0\nwidth 1\nmap\n", VIGIL_ERR_RANGE, "line 2");
    expect_bad("type octile\nheight 1\nwidth 1\nmop\n.\n", VIGIL_ERR_RANGE, "line 4, column 1:");
    /* ragged rows: short and long */
    expect_bad("type octile\nheight 3\nwidth 4\nmap\n....\n...\n....\n", VIGIL_ERR_RANGE,
               "line 6, column 4: row has 3 cells, expected 4");
    expect_bad("type octile\nheight 2\nwidth 2\nmap\n..\n...\n", VIGIL_ERR_RANGE,
               "line 6, column 3: row has 3 cells");
    expect_bad("type octile\nheight 3\nwidth 2\nmap\n..\n..\n", VIGIL_ERR_RANGE,
               "line 7, column 1: map ends after 2 of 3 rows");
    expect_bad("type octile\nheight 1\nwidth 2\nmap\n..\n..\n", VIGIL_ERR_RANGE,
               "line 6, column 1: text after");
    /* unknown characters */
    expect_bad("type octile\nheight 2\nwidth 3\nmap\n...\n.x.\n", VIGIL_ERR_RANGE,
               "line 6, column 2: unknown map character 'x'");
    expect_bad("type octile\nheight 1\nwidth 3\nmap\n..\t\n", VIGIL_ERR_RANGE,
               "line 5, column 3: unknown map character 0x09");
    /* over the size limit */
    char big[128];
    snprintf(big, sizeof big, "type octile\nheight 2\nwidth %d\nmap\n", VIGIL_GRID_MAX_W + 1);
    expect_bad(big, VIGIL_ERR_LIMIT, "line 3, column 7: width");
    snprintf(big, sizeof big, "type octile\nheight %d\nwidth 2\nmap\n", VIGIL_GRID_MAX_H + 1);
    expect_bad(big, VIGIL_ERR_LIMIT, "line 2, column 8: height");
    expect_bad("type octile\nheight 99999999\nwidth 2\nmap\n", VIGIL_ERR_RANGE, "line 2");
}

static void layouts_have_their_properties(void **state)
{
    (void)state;
    int seen[4] = {0, 0, 0, 0};
    for (int i = 0; i < grid_layout_count; i++) {
        uint16_t w, h;
        assert_int_equal(parse(grid_layouts[i].text, &w, &h), 0);
        struct grid_props p;
        grid_props_compute(w, h, blocked, &p);
        assert_int_equal(grid_props_type(&p), grid_layouts[i].type);
        seen[grid_layouts[i].type]++;
        /* and the firmware accepts every layout (connected, in limits) */
        static struct vigil_grid g;
        static struct vigil_grid_ws ws;
        struct vigil_grid_config c = {w, h, blocked, 0, 1, VIGIL_GRID_NC, 0, 1, NULL};
        while (blocked[c.start]) {
            c.start++;
        }
        assert_int_equal(vigil_grid_init(&g, &c, &ws), 0);
    }
    for (int t = 0; t < 4; t++) {
        assert_true(seen[t] > 0);
    }
    assert_non_null(grid_layout_find("m2-6-6"));
    assert_null(grid_layout_find("m9"));
}

static void property_checker_by_hand(void **state)
{
    (void)state;
    struct grid_props p;
    uint16_t w, h;
    /* a hole next to the border: the two cells beside it are local cut
     * vertices, and so is the corner between them. */
    assert_int_equal(parse("type octile\nheight 3\nwidth 3\nmap\n...\n.@.\n...\n", &w, &h), 0);
    grid_props_compute(w, h, blocked, &p);
    assert_int_equal(p.free_cells, 8);
    assert_int_equal(p.local_cuts, 8); /* a ring: every cell is one */
    assert_int_equal(p.min_degree, 2);
    assert_int_equal(grid_props_type(&p), 2);
    /* a spur: degree 1 */
    assert_int_equal(parse("type octile\nheight 2\nwidth 3\nmap\n...\n@@.\n", &w, &h), 0);
    grid_props_compute(w, h, blocked, &p);
    assert_int_equal(p.min_degree, 1);
    assert_int_equal(grid_props_type(&p), 3);
    /* two components */
    assert_int_equal(parse("type octile\nheight 1\nwidth 3\nmap\n.@.\n", &w, &h), 0);
    grid_props_compute(w, h, blocked, &p);
    assert_int_equal(p.components, 2);
    assert_int_equal(grid_props_type(&p), -1);
    /* open 4x4: no cut vertices, M0 */
    assert_int_equal(parse(grid_layout_find("m0-4-4")->text, &w, &h), 0);
    grid_props_compute(w, h, blocked, &p);
    assert_int_equal(p.local_cuts, 0);
    assert_int_equal(p.blocked_cells, 0);
}

/* A map with no search on it (all blocked, one free cell, free cells not
 * connected) is refused by pgopt_check with a reason; pg_opt and bench_grid
 * call it before they use a map. */
static void maps_without_a_search_are_refused(void **state)
{
    (void)state;
    static const struct {
        const char *text, *why;
    } bad[] = {
        {"type octile\nheight 2\nwidth 2\nmap\n@@\n@@\n", "every cell of the 2x2 map is blocked"},
        {"type octile\nheight 1\nwidth 1\nmap\n.\n", "single free cell (0,0)"},
        {"type octile\nheight 2\nwidth 3\nmap\n@@.\n@@@\n", "single free cell (2,0)"},
        {"type octile\nheight 2\nwidth 3\nmap\n.@.\n.@.\n",
         "not connected: 2 components; cell (2,0) cannot be reached from cell (0,0)"},
        {"type octile\nheight 3\nwidth 3\nmap\n.@.\n@.@\n.@.\n", "5 components"},
    };
    char why[160];
    uint16_t w, h;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(parse(bad[i].text, &w, &h), 0);
        why[0] = '\0';
        assert_int_equal(pgopt_check(w, h, blocked, why, sizeof why), -1);
        if (strstr(why, bad[i].why) == NULL) {
            fail_msg("map %u: '%s' does not say '%s'", (unsigned)i, why, bad[i].why);
        }
    }
    /* connected maps pass, with an empty message */
    static const char *good[] = {"type octile\nheight 1\nwidth 2\nmap\n..\n",
                                 "type octile\nheight 2\nwidth 3\nmap\n.@.\n...\n"};
    for (size_t i = 0; i < 2; i++) {
        assert_int_equal(parse(good[i], &w, &h), 0);
        assert_int_equal(pgopt_check(w, h, blocked, why, sizeof why), 0);
        assert_string_equal(why, "");
    }
    assert_int_equal(parse(grid_layout_find("m3-6-6")->text, &w, &h), 0);
    assert_int_equal(pgopt_check(w, h, blocked, why, sizeof why), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(good_map),
        cmocka_unit_test(malformed_maps_are_rejected_with_line_and_column),
        cmocka_unit_test(layouts_have_their_properties),
        cmocka_unit_test(property_checker_by_hand),
        cmocka_unit_test(maps_without_a_search_are_refused),
    };
    return cmocka_run_group_tests_name("grid_map", tests, NULL, NULL);
}
