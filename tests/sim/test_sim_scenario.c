/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for the scenario parser (host_sim/scenario*.c): a full scenario
 * parses; every error names file, line and field; a failed parse leaves the
 * output untouched; docs/scenario.md documents exactly the keys of the key
 * table, with its defaults and examples.
 *
 * `test_sim_scenario --keys-md` prints the key tables of docs/scenario.md. */
#include "vt.h"
#include <dirent.h>
#include <stdio.h>
#include "radio.h"
#include "scenario.h"
#include "scenario_int.h"
#include "sim_agent.h"
#include "vigil/rng.h"

static struct sim_scenario sc;
static char err[SIM_ERR_LEN];

static int parse(const char *text)
{
    return sim_scenario_parse(&sc, "t.ini", text, strlen(text), err, sizeof err);
}

/* The fixtures' expected messages and docs/scenario.md's ranges are those
 * of the default limits (include/vigil/config.h). Built with others (make
 * test EXTRA_CFLAGS=-DVIGIL_GRID_MAX_W=64, say), the checks that compare
 * those texts are skipped, saying so; every other check still runs. */
static int default_limits(void)
{
    return VIGIL_GRID_MAX_W == 32 && VIGIL_GRID_MAX_H == 32 && VIGIL_GRID_MAX_UAVS == 16 &&
           VIGIL_GRID_MAX_D == 1000 && VIGIL_TEAM_MAX == 16384 && VIGIL_PATH_MAX_PTS == 512 &&
           VIGIL_POLY_MAX_VERTS == 32 && VIGIL_POLY_MAX_OBST == 16 &&
           VIGIL_POLY_MAX_TOTAL == 160 && VIGIL_CLAIM_LEASE_MS == 1800000;
}

static int skip_unless_default_limits(const char *what)
{
    if (default_limits())
        return 0;
    print_message("skipped: %s are written for the default limits\n", what);
    skip();
    return 1;
}

/* [autopilot]: every key into its field, the other blocks untouched. */
static void autopilot_section(void **state)
{
    (void)state;
    assert_int_equal(parse("[world]\nduration = 100\n[area]\nrect = 0 0 40 40\n"
                           "[uav]\nid = 3\nvmax = 0.5\ns = 2\n"
                           "[uav]\nid = 4\nvmax = 0.25\ns = 30\n"
                           "[event]\nat = 10\nkind = takeover\nuav = 4\nfor = 20\n"
                           "[event]\nat = 50\nkind = autopilot_reboot\nuav = 3\nfor = 5\n"
                           "[autopilot]\nkind = ardupilot\naccel = 2\npos_gain = 1.5\n"
                           "vel_gain = 2.5\ndrag = 0.4\ngps_sigma = 0.05\ngps_bias = 0.1\n"
                           "gps_tau = 60\nwind = 0.1 -0.05\ngust = 0.2\ngust_tau = 4\n"
                           "of_detect = 0.3\nof_loss_t = 2\nguid_timeout = 5\n"
                           "home = -33.8688 151.2093\n"),
                     0);
    const struct sim_autopilot *a = &sc.ap;
    assert_int_equal(a->kind, SIM_AP_ARDUPILOT);
    assert_true(a->accel == 2.0f && a->pos_gain == 1.5f && a->vel_gain == 2.5f);
    assert_true(a->drag == 0.4f && a->gps_sigma == 0.05f && a->gps_bias == 0.1f);
    assert_true(a->gps_tau == 60.0f && a->gust == 0.2f && a->gust_tau == 4.0f);
    assert_true(a->wind[0] == 0.1f && a->wind[1] == -0.05f);
    assert_true(a->of_detect == 0.3f && a->of_loss_t == 2.0f && a->guid_timeout == 5.0f);
    assert_int_equal(a->home_lat, -338688000);
    assert_int_equal(a->home_lon, 1512093000);
    assert_int_equal(sc.n_uav, 2);
    assert_true(sc.uav[0].id == 3 && sc.uav[0].vmax == 0.5f && sc.uav[0].s == 2.0f);
    assert_true(sc.uav[1].id == 4 && sc.uav[1].vmax == 0.25f && sc.uav[1].s == 30.0f);
    assert_int_equal(sc.n_ev, 2);
    assert_int_equal(sc.ev[0].kind, SIM_EV_TAKEOVER);
    assert_true(sc.ev[0].dur == 20.0 && sc.ev[1].dur == 5.0);
    assert_int_equal(sc.ev[1].kind, SIM_EV_AP_REBOOT);
    /* without the section: none of it */
    assert_int_equal(parse("[area]\nrect = 0 0 40 40\n[uav]\nid = 1\nvmax = 0.5\n"), 0);
    assert_int_equal(sc.ap.kind, SIM_AP_NONE);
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
    /* a join event stays an event; its UAV starts absent (no join-time rewrite) */
    assert_near(sc.uav[1].join, 0.0, 1e-9);
    assert_int_equal(sc.uav[1].absent0, 1);
    assert_int_equal(sc.ev[0].kind, SIM_EV_JOIN);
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

/* Every tests/fixtures/scenarios/bad/NAME.ini names, on its line "; expect: MSG",
 * the exact message it must be refused with; a crash, a hang, an
 * acceptance or another message fails this test. Run from the top of the
 * tree, as make does. */
static void bad_files_give_their_exact_message(void **state)
{
    (void)state;
    if (skip_unless_default_limits("the bad files' expected messages"))
        return;
    DIR *d = opendir("tests/fixtures/scenarios/bad");
    assert_non_null(d);
    int n = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        size_t len = strlen(e->d_name);
        if (len < 5 || strcmp(e->d_name + len - 4, ".ini") != 0)
            continue;
        char path[300], line[1024], want[1024] = "";
        snprintf(path, sizeof path, "tests/fixtures/scenarios/bad/%s", e->d_name);
        FILE *f = fopen(path, "rb");
        assert_non_null(f);
        while (fgets(line, sizeof line, f))
            if (strncmp(line, "; expect: ", 10) == 0) {
                snprintf(want, sizeof want, "%s", line + 10);
                want[strcspn(want, "\n")] = '\0';
                break;
            }
        fclose(f);
        if (!want[0])
            fail_msg("%s: no '; expect: ' line", path);
        memset(&sc, 0x5a, sizeof sc);
        if (sim_scenario_load(&sc, path, err, sizeof err) == 0)
            fail_msg("%s: accepted, expected '%s'", path, want);
        if (strcmp(err, want) != 0)
            fail_msg("%s:\n  got  '%s'\n  want '%s'", path, err, want);
        assert_int_equal(((unsigned char *)&sc)[0], 0x5a); /* untouched */
        n++;
    }
    closedir(d);
    assert_true(n >= 30);
}

/* tests/fixtures/scenarios/good/: a UTF-8 BOM, a 600-character comment
 * line, CRLF endings and a map file all parse. */
static void good_files_parse(void **state)
{
    (void)state;
    static const char *const files[] = { "bom", "long_comment", "crlf", "grid_map" };
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        char path[128];
        snprintf(path, sizeof path, "tests/fixtures/scenarios/good/%s.ini", files[i]);
        if (sim_scenario_load(&sc, path, err, sizeof err) != 0)
            fail_msg("%s: %s", path, err);
        assert_string_equal(sc.name, "good");
        assert_int_equal(sc.n_uav, 1);
    }
    /* the map: 4 x 3, '@' and 'T' blocked, CRLF */
    assert_int_equal(sc.mission, 2);
    assert_int_equal(sc.grid.w, 4);
    assert_int_equal(sc.grid.h, 3);
    assert_string_equal(sc.grid.rows[0], "@...");
    assert_string_equal(sc.grid.rows[1], ".@..");
}

/* Numbers: the pi syntax yields finite values only, every list is range
 * checked, integers have no trailing garbage. */
static void numbers_are_finite_and_in_range(void **state)
{
    (void)state;
    if (skip_unless_default_limits("the expected range messages"))
        return;
    static const struct { const char *text, *want; } cases[] = {
        { "[area]\ntheta = nanpi\n", "t.ini:2: [area] theta: 'nanpi' is not a number" },
        { "[area]\ntheta = pi/1e-320\n", "t.ini:2: [area] theta: 'pi/1e-320' is not a number" },
        { "[area]\ntheta = infpi/8\n", "t.ini:2: [area] theta: 'infpi/8' is not a number" },
        { "[area]\npoint = 1e39 0\n", "t.ini:2: [area] point: 1e+39 outside [-100000, 100000]" },
        { "[area]\nobstacle = 0 0 1 3e38\n",
          "t.ini:2: [area] obstacle: 3e+38 outside [-100000, 100000]" },
        { "[grid]\nstart = -1 0\n", "t.ini:2: [grid] start: -1 outside [0, 31]" },
        { "[grid]\nstart = 1.5 0\n", "t.ini:2: [grid] start: '1.5' is not an integer" },
        { "[world]\nmission = Patrol\n", "t.ini:2: [world] mission: 'Patrol' is not one of" },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        assert_int_equal(parse(cases[i].text), -1);
        if (strstr(err, cases[i].want) == NULL)
            fail_msg("case %zu: got '%s', want '%s'", i, err, cases[i].want);
    }
}

/* What the parser accepts, the core accepts: every UAV of every shipped
 * and test scenario (every *.ini of the directories below, so a new
 * scenario is checked the day it is added) initialises its agent on the
 * parser's path. */
static void accepted_scenarios_initialise_every_agent(void **state)
{
    (void)state;
    static const char *const dirs[] = {
        "host_sim/scenarios", "tests/fixtures/sim", "tests/fixtures/scenarios/good",
    };
    static struct vigil_path path;
    static struct vigil_agent ag;
    int booted = 0;
    for (size_t di = 0; di < sizeof dirs / sizeof dirs[0]; di++) {
        DIR *d = opendir(dirs[di]);
        assert_non_null(d);
        struct dirent *e;
        while ((e = readdir(d)) != NULL) {
            size_t len = strlen(e->d_name);
            if (len < 5 || strcmp(e->d_name + len - 4, ".ini") != 0)
                continue;
            char file[512];
            snprintf(file, sizeof file, "%s/%s", dirs[di], e->d_name);
            if (sim_scenario_load(&sc, file, err, sizeof err) != 0)
                fail_msg("%s: %s", file, err);
            float q;
            char why[160];
            if (sim_scenario_path(&sc, &path, &q, why, sizeof why) != 0)
                fail_msg("%s: no path: %s", file, why);
            for (int k = 0; k < sc.n_uav; k++) {
                struct vigil_wire_key key;
                int rc = sim_agent_boot(&ag, &sc, k, &path, &key, 0);
                if (rc != 0)
                    fail_msg("%s: UAV %d: %d", file, sc.uav[k].id, rc);
            }
            booted++;
        }
        closedir(d);
    }
    /* urban6, perimeter6, grid12, the three responder files, the harness
     * tests' and the good files: far more than this, but never none */
    assert_true(booted >= 20);
}

/* The output estimate of urban6 (6000 s, samples every 1 s, 6 UAVs). */
static void estimate_counts_samples_and_lines(void **state)
{
    (void)state;
    static struct vigil_path path;
    assert_int_equal(sim_scenario_load(&sc, "host_sim/scenarios/urban6.ini", err, sizeof err), 0);
    float q;
    char why[160];
    assert_int_equal(sim_scenario_path(&sc, &path, &q, why, sizeof why), 0);
    struct sim_estimate e;
    sim_scenario_estimate(&sc, &path, 0.0, 0, &e);
    assert_near(e.samples, 6000.0, 0.5);
    assert_near(e.ram, 6000.0 * SIM_SAMPLE_BYTES, 0.5);
    assert_near(e.tracks, 6000.0 * 6 * SIM_TRACK_BYTES, 0.5);
    assert_true(e.idle > 0.0);
    assert_near(e.log, 0.0, 0.0);
    sim_scenario_estimate(&sc, &path, 1e7, 1, &e); /* --duration 1e7 */
    assert_near(e.samples, 1e7, 0.5);
    assert_true(e.log > SIM_MAX_OUTPUT_BYTES);
    /* the radio: at most every other UAV in range, 2 frames a tick, in
     * every bucket of the ring */
    double ring = sc.radio.delay + sc.radio.reorder_max + 3;
    double all = 6.0 * 5.0 * 2.0 * (double)sizeof(struct radio_delivery) * ring;
    assert_true(e.radio >= 0.0 && e.radio <= all);
    /* the same team at one point: every pair is in range */
    for (int i = 0; i < sc.n_uav; i++) {
        sc.uav[i].has_xy = 1;
        sc.uav[i].x = sc.area.x0 + 1.0f;
        sc.uav[i].y = sc.area.y0 + 1.0f;
    }
    sim_scenario_estimate(&sc, &path, 0.0, 0, &e);
    assert_near(e.radio, all, 0.5);
}


/* ---- the key table and docs/scenario.md ---------------------------------- */

/* One row of docs/scenario.md for key k (no newline). */
static void key_row(const struct scn_key *k, char *out, size_t cap)
{
    char value[160] = "", range[64] = "-";
    switch (k->type) {
    case KT_REAL:
    case KT_FLOAT: snprintf(value, sizeof value, "number"); break;
    case KT_INT: snprintf(value, sizeof value, "integer"); break;
    case KT_CHOICE:
        for (int i = 0; i < k->n_choices; i++)
            snprintf(value + strlen(value), sizeof value - strlen(value), "%s`%s`",
                     i ? ", " : "", k->choices[i]);
        break;
    default: snprintf(value, sizeof value, "%s", k->form ? k->form : "text"); break;
    }
    if (k->lo < k->hi)
        snprintf(range, sizeof range, "%g .. %g", k->lo, k->hi);
    snprintf(out, cap, "| `%s` | %s | %s | %s | %s | `%s = %s` | %s |", k->name, value,
             k->unit, range, k->def, k->name, k->example, k->help);
}

static const char key_head[] = "| Key | Value | Unit | Range | Default | Example | Meaning |\n"
                               "|-----|-------|------|-------|---------|---------|---------|\n";

/* The tables of docs/scenario.md, one per section under "## [name]". */
static void print_keys_md(FILE *f)
{
    for (int sec = 1; sec < SEC_COUNT; sec++) {
        fprintf(f, "## [%s]\n\n%s", scn_sec_names[sec], key_head);
        for (int i = 0; i < scn_n_keys; i++)
            if (scn_keys[i].sec == sec) {
                char row[1024];
                key_row(&scn_keys[i], row, sizeof row);
                fprintf(f, "%s\n", row);
            }
        fprintf(f, "\n");
    }
}

/* docs/scenario.md: a key row is a line "| `key` | ..." under a heading
 * "## [section]" (before the next "## " heading). Every key of the table
 * has exactly one row, in its section, equal to key_row's; every row names
 * a key of the table. */
static void every_key_documented_and_no_other(void **state)
{
    (void)state;
    static const char doc[] = "docs/scenario.md";
    FILE *f = fopen(doc, "rb");
    assert_non_null(f);
    static int rows_of[256];
    assert_true(scn_n_keys <= 256);
    memset(rows_of, 0, sizeof rows_of);
    char line[2048];
    int sec = -1, n = 0, bad = 0; /* -1: not under a section heading */
    while (fgets(line, sizeof line, f)) {
        n++;
        line[strcspn(line, "\r\n")] = '\0';
        if (strncmp(line, "## [", 4) == 0) {
            char *e = strchr(line + 4, ']');
            sec = SEC_NONE;
            for (int i = 1; e && i < SEC_COUNT; i++)
                if ((size_t)(e - line - 4) == strlen(scn_sec_names[i]) &&
                    strncmp(line + 4, scn_sec_names[i], (size_t)(e - line - 4)) == 0)
                    sec = i;
            if (sec == SEC_NONE) {
                print_error("%s:%d: heading '%s' names no section of the parser\n", doc, n,
                            line);
                bad++;
            }
            continue;
        }
        if (strncmp(line, "## ", 3) == 0)
            sec = -1;
        if (sec < 0 || strncmp(line, "| `", 3) != 0)
            continue;
        char key[128];
        size_t len = strcspn(line + 3, "`");
        snprintf(key, sizeof key, "%.*s", (int)len, line + 3);
        const struct scn_key *k = sec == SEC_NONE ? NULL : scn_key_find(sec, key);
        if (!k) {
            print_error("%s:%d: [%s] %s: documented, but the parser knows no such key\n", doc,
                        n, scn_sec_names[sec], key);
            bad++;
            continue;
        }
        if (rows_of[k - scn_keys]++) {
            print_error("%s:%d: [%s] %s: documented twice\n", doc, n, scn_sec_names[sec], key);
            bad++;
        }
        char want[1024];
        key_row(k, want, sizeof want);
        if (default_limits() && strcmp(line, want) != 0) {
            print_error("%s:%d: [%s] %s: the row differs from the key table "
                        "(test_sim_scenario --keys-md prints it)\n  doc:   %s\n  table: %s\n",
                        doc, n, scn_sec_names[sec], key, line, want);
            bad++;
        }
    }
    fclose(f);
    for (int i = 0; i < scn_n_keys; i++) {
        const struct scn_key *k = &scn_keys[i];
        if (!rows_of[i]) {
            print_error("%s: [%s] %s: a key of the parser that the document does not "
                        "describe\n", doc, scn_sec_names[k->sec], k->name);
            bad++;
        }
        if (strchr(k->help, '|') || strchr(k->def, '|') || strchr(k->example, '|') ||
            (k->form && strchr(k->form, '|'))) {
            print_error("[%s] %s: '|' would split its table row\n", scn_sec_names[k->sec],
                        k->name);
            bad++;
        }
    }
    if (bad)
        fail_msg("%d key(s) of the parser and docs/scenario.md disagree", bad);
    if (!default_limits())
        print_message("the rows' text was not compared: docs/scenario.md gives the ranges "
                      "of the default limits\n");
}

/* The defaults the table documents are the parser's: for the sections
 * that appear once, a numeric default or a choice equals the field ([team]
 * gets its defaults with its first key). */
static void key_defaults_are_the_parsers(void **state)
{
    (void)state;
    static struct sim_scenario d;
    scn_defaults(&d, "t.ini");
    struct pctx c = { .sc = &d, .file = "t.ini", .line = 1, .sec = SEC_TEAM, .key = "speeds",
                      .err = err, .errcap = sizeof err };
    assert_int_equal(scn_key_set(&c, SEC_TEAM, "speeds", "even"), 0);
    int checked = 0;
    for (int i = 0; i < scn_n_keys; i++) {
        const struct scn_key *k = &scn_keys[i];
        if (k->sec == SEC_UAV || k->sec == SEC_EVENT)
            continue;
        const char *base = k->sec == SEC_RADIO  ? (const char *)&d.radio
                           : k->sec == SEC_GRID ? (const char *)&d.grid
                           : k->sec == SEC_TEAM ? (const char *)&d.team
                           : k->sec == SEC_AUTOPILOT ? (const char *)&d.ap
                                                : (const char *)&d;
        const void *field = base + k->off;
        double x;
        if (k->type == KT_CHOICE && k->def[0] == '(') { /* required: no default */
            continue;
        } else if (k->type == KT_CHOICE) {
            int idx = *(const int *)field - k->base;
            assert_true(idx >= 0 && idx < k->n_choices);
            if (strcmp(k->def, k->choices[idx]) != 0)
                fail_msg("[%s] %s: documented default '%s', the parser's '%s'",
                         scn_sec_names[k->sec], k->name, k->def, k->choices[idx]);
        } else if (k->type != KT_CUSTOM && scn_parse_num(k->def, &x) == 0) {
            double got = k->type == KT_REAL    ? *(const double *)field
                         : k->type == KT_FLOAT ? (double)*(const float *)field
                                               : (double)*(const int *)field;
            double want = k->type == KT_FLOAT ? (double)(float)x : x;
            if (got != want)
                fail_msg("[%s] %s: documented default %s, the parser's %g",
                         scn_sec_names[k->sec], k->name, k->def, got);
        } else {
            continue;
        }
        checked++;
    }
    assert_true(checked >= 40);
}

/* Every documented example is a value its key accepts. */
static void key_examples_parse(void **state)
{
    (void)state;
    static struct sim_scenario s;
    for (int i = 0; i < scn_n_keys; i++) {
        const struct scn_key *k = &scn_keys[i];
        scn_defaults(&s, "t.ini");
        s.uav[0] = (struct sim_uav){ .s = -1.0f, .line = 1 };
        s.n_uav = 1;
        s.ev[0] = (struct sim_event){ .line = 1 };
        s.n_ev = 1;
        struct pctx c = { .sc = &s, .file = "t.ini", .line = 2, .sec = k->sec, .key = k->name,
                          .err = err, .errcap = sizeof err };
        if (scn_key_set(&c, k->sec, k->name, k->example) != 0)
            fail_msg("[%s] %s: its example '%s' is refused: %s", scn_sec_names[k->sec],
                     k->name, k->example, err);
    }
}

int main(int argc, char **argv)
{
    if (argc == 2 && strcmp(argv[1], "--keys-md") == 0) {
        print_keys_md(stdout);
        return 0;
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(good_scenario),
        cmocka_unit_test(autopilot_section),
        cmocka_unit_test(errors_name_file_line_field),
        cmocka_unit_test(mutations_never_crash),
        cmocka_unit_test(bad_files_give_their_exact_message),
        cmocka_unit_test(good_files_parse),
        cmocka_unit_test(numbers_are_finite_and_in_range),
        cmocka_unit_test(accepted_scenarios_initialise_every_agent),
        cmocka_unit_test(estimate_counts_samples_and_lines),
        cmocka_unit_test(every_key_documented_and_no_other),
        cmocka_unit_test(key_defaults_are_the_parsers),
        cmocka_unit_test(key_examples_parse),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
