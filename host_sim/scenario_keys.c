/* SPDX-License-Identifier: BSD-3-Clause */
/* host_sim/scenario_keys.c - every key of every section in one table
 * (scn_keys): its type, unit, range, default, an example and one line of
 * help. The parser dispatches from it and checks ranges from it, and
 * docs/scenario.md documents it (the parser's suite holds the two
 * together). */
#include "scenario_int.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vigil/err.h"
#include "vigil/plan.h"
#include "radio.h" /* the radio models' defaults (macros only) */

/* ---- values that need more than a range ---------------------------------- */

/* Coordinates: exactly n numbers in the key's range. */
static int coords(struct pctx *c, const struct scn_key *k, const char *v, int n, float *out)
{
    return scn_nums_in(c, v, n, k->lo, k->hi, out);
}

static int set_name(struct pctx *c, const struct scn_key *k, void *base, const char *v)
{
    (void)k;
    char *name = base;
    size_t cap = sizeof ((struct sim_scenario *)0)->name;
    if (strlen(v) >= cap || !*v)
        return scn_fail(c, "must be 1..%zu characters", cap - 1);
    for (const char *p = v; *p; p++)
        if (!isalnum((unsigned char)*p) && *p != '_' && *p != '-')
            return scn_fail(c, "only letters, digits, '_' and '-'");
    strcpy(name, v);
    return 0;
}

static int set_seed(struct pctx *c, const struct scn_key *k, void *base, const char *v)
{
    (void)k;
    char *end;
    errno = 0;
    unsigned long long x = strtoull(v, &end, 0);
    if (errno || *end != '\0' || end == v || *v == '-')
        return scn_fail(c, "'%s' is not an unsigned integer", v);
    *(uint64_t *)base = (uint64_t)x;
    return 0;
}

static int set_rect(struct pctx *c, const struct scn_key *k, void *base, const char *v)
{
    struct sim_scenario *sc = base;
    float r[4];
    if (sc->n_apoly > 0)
        return scn_fail(c, "area_poly already gives the area (rect is its bounding box)");
    if (coords(c, k, v, 4, r) != 0)
        return -1;
    if (!(r[2] > r[0] && r[3] > r[1]))
        return scn_fail(c, "need x0 < x1 and y0 < y1");
    sc->area = (struct sim_rect){ r[0], r[1], r[2], r[3] };
    sc->line_rect = c->line;
    return 0;
}

/* x0 y0 x1 y1, and an optional fifth number, the height. */
static int set_obstacle(struct pctx *c, const struct scn_key *k, void *base, const char *v)
{
    struct sim_scenario *sc = base;
    float r[5];
    if (sc->n_obst >= SIM_MAX_OBST)
        return scn_fail(c, "more than %d obstacles", SIM_MAX_OBST);
    int nn = 0;
    for (const char *q = v; *q;) {
        while (*q == ' ' || *q == ',' || *q == '\t')
            q++;
        if (!*q)
            break;
        nn++;
        while (*q && *q != ' ' && *q != ',' && *q != '\t')
            q++;
    }
    if (nn == 5) {
        if (coords(c, k, v, 5, r) != 0)
            return -1;
        if (!(r[4] >= 0.01f && r[4] <= 1e4f))
            return scn_fail(c, "height %g outside [0.01, 10000]", (double)r[4]);
    } else if (coords(c, k, v, 4, r) != 0) {
        return -1;
    }
    if (!(r[2] > r[0] && r[3] > r[1]))
        return scn_fail(c, "need x0 < x1 and y0 < y1");
    sc->obst_h[sc->n_obst] = nn == 5 ? r[4] : INFINITY;
    sc->obst_line[sc->n_obst] = c->line;
    sc->obst[sc->n_obst++] = (struct sim_rect){ r[0], r[1], r[2], r[3] };
    return 0;
}

static int set_point(struct pctx *c, const struct scn_key *k, void *base, const char *v)
{
    struct sim_scenario *sc = base;
    if (sc->n_pts >= SIM_MAX_POINTS)
        return scn_fail(c, "more than %d points", SIM_MAX_POINTS);
    if (coords(c, k, v, 2, sc->pts[sc->n_pts]) != 0)
        return -1;
    if (sc->n_pts == 0)
        sc->line_point = c->line;
    sc->n_pts++;
    return 0;
}

/* A polygon "x y x y ...": at most cap vertices, at least 3, accepted by
 * vigil_plan_check_poly (simple, no repeated vertex). */
static int poly_pts(struct pctx *c, const struct scn_key *k, const char *v, float (*out)[2],
                    int cap, int *n)
{
    char buf[SIM_MAX_LINE + 1], *tok[2 * VIGIL_POLY_MAX_VERTS + 1];
    float tmp[2 * VIGIL_POLY_MAX_VERTS];
    int nt = scn_split_vals(c, v, buf, tok, 2 * cap);
    if (nt < 0)
        return -1;
    for (int i = 0; i < nt; i++) {
        double x;
        if (i >= 2 * cap)
            return scn_fail(c, "more than %d vertices (VIGIL_POLY_MAX_VERTS, or the vertices "
                            "left of VIGIL_POLY_MAX_TOTAL)", cap);
        if (scn_num(c, tok[i], k->lo, k->hi, &x) != 0)
            return -1;
        tmp[i] = (float)x;
    }
    if (nt % 2 != 0)
        return scn_fail(c, "%d numbers: give x y pairs", nt);
    if (nt < 6)
        return scn_fail(c, "%d vertices: a polygon needs at least 3", nt / 2);
    struct vigil_pt q[VIGIL_POLY_MAX_VERTS];
    for (int i = 0; i < nt / 2; i++)
        q[i] = (struct vigil_pt){ tmp[2 * i], tmp[2 * i + 1] };
    const char *why;
    int rc = vigil_plan_check_poly(q, (uint16_t)(nt / 2), &why);
    if (rc != 0)
        return scn_fail(c, "polygon refused: %s (%s)", vigil_strerror(rc), why);
    for (int i = 0; i < nt / 2; i++) {
        out[i][0] = tmp[2 * i];
        out[i][1] = tmp[2 * i + 1];
    }
    *n = nt / 2;
    return 0;
}

/* The area as a polygon; rect becomes its bounding box. */
static int set_area_poly(struct pctx *c, const struct scn_key *k, void *base, const char *v)
{
    struct sim_scenario *sc = base;
    int n;
    if (sc->n_apoly > 0)
        return scn_fail(c, "given twice");
    if (sc->line_rect)
        return scn_fail(c, "rect already gives the area: give rect or area_poly, not both");
    if (poly_pts(c, k, v, sc->apoly, VIGIL_POLY_MAX_VERTS, &n) != 0)
        return -1;
    struct sim_rect b = { sc->apoly[0][0], sc->apoly[0][1], sc->apoly[0][0], sc->apoly[0][1] };
    for (int i = 1; i < n; i++) {
        b.x0 = fminf(b.x0, sc->apoly[i][0]);
        b.y0 = fminf(b.y0, sc->apoly[i][1]);
        b.x1 = fmaxf(b.x1, sc->apoly[i][0]);
        b.y1 = fmaxf(b.y1, sc->apoly[i][1]);
    }
    sc->n_apoly = n;
    sc->area = b;
    sc->line_rect = sc->line_apoly = c->line;
    return 0;
}

/* One more obstacle polygon, within VIGIL_POLY_MAX_OBST and _TOTAL. */
static int set_obstacle_poly(struct pctx *c, const struct scn_key *k, void *base,
                             const char *v)
{
    struct sim_scenario *sc = base;
    int n;
    if (sc->n_opoly >= VIGIL_POLY_MAX_OBST)
        return scn_fail(c, "more than %d obstacle polygons (VIGIL_POLY_MAX_OBST)",
                        VIGIL_POLY_MAX_OBST);
    int room = VIGIL_POLY_MAX_TOTAL - sc->n_opoly_pts;
    room = room < VIGIL_POLY_MAX_VERTS ? room : VIGIL_POLY_MAX_VERTS;
    if (room < 3)
        return scn_fail(c, "more obstacle vertices than VIGIL_POLY_MAX_TOTAL (%d)",
                        VIGIL_POLY_MAX_TOTAL);
    if (poly_pts(c, k, v, sc->opoly + sc->n_opoly_pts, room, &n) != 0)
        return -1;
    sc->opoly_n[sc->n_opoly++] = n;
    sc->n_opoly_pts += n;
    if (!sc->line_opoly)
        sc->line_opoly = c->line;
    return 0;
}

/* The team key: 32 hex digits, or none. */
static int set_key(struct pctx *c, const struct scn_key *k, void *base, const char *v)
{
    (void)k;
    struct sim_radio *r = base;
    if (!strcmp(v, "none")) {
        r->use_key = 0;
        return 0;
    }
    if (strlen(v) != 32)
        return scn_fail(c, "expected 32 hex digits");
    for (int i = 0; i < 16; i++) {
        unsigned b;
        char two[3] = { v[2 * i], v[2 * i + 1], '\0' };
        if (!isxdigit((unsigned char)two[0]) || !isxdigit((unsigned char)two[1]) ||
            sscanf(two, "%x", &b) != 1)
            return scn_fail(c, "'%s' is not hex", two);
        r->key[i] = (uint8_t)b;
    }
    r->use_key = 1;
    return 0;
}

/* Gilbert-Elliott losses: p_gb p_bg loss_good loss_bad, or none. */
static int set_burst(struct pctx *c, const struct scn_key *k, void *base, const char *v)
{
    struct sim_radio *r = base;
    if (!strcmp(v, "none")) {
        r->burst = 0;
        return 0;
    }
    float b[4];
    if (scn_nums_in(c, v, 4, k->lo, k->hi, b) != 0)
        return -1;
    if (!(b[0] + b[1] > 0.0f))
        return scn_fail(c, "p_gb + p_bg must be > 0 (p_gb p_bg loss_good loss_bad)");
    r->p_gb = b[0];
    r->p_bg = b[1];
    r->loss_good = b[2];
    r->loss_bad = b[3];
    r->burst = 1;
    return 0;
}

static int set_uav_start(struct pctx *c, const struct scn_key *k, void *base, const char *v)
{
    struct sim_uav *u = base;
    float p[2];
    if (coords(c, k, v, 2, p) != 0)
        return -1;
    u->x = p[0];
    u->y = p[1];
    u->has_xy = 1;
    return 0;
}

static int set_event_pos(struct pctx *c, const struct scn_key *k, void *base, const char *v)
{
    struct sim_event *e = base;
    float p[2];
    if (coords(c, k, v, 2, p) != 0)
        return -1;
    e->x = p[0];
    e->y = p[1];
    return 0;
}

static int set_map(struct pctx *c, const struct scn_key *k, void *base, const char *v)
{
    (void)k;
    struct sim_grid *g = base;
    if (strlen(v) >= sizeof g->map || !*v)
        return scn_fail(c, "path too long or empty");
    strcpy(g->map, v);
    g->map_line = c->line;
    return 0;
}

/* One row of the grid: '.' and 'G' free, '@' and 'T' blocked. */
static int set_row(struct pctx *c, const struct scn_key *k, void *base, const char *v)
{
    (void)k;
    struct sim_grid *g = base;
    size_t n = strlen(v);
    if (g->nrows >= VIGIL_GRID_MAX_H)
        return scn_fail(c, "more than %d rows (VIGIL_GRID_MAX_H)", VIGIL_GRID_MAX_H);
    if (n > VIGIL_GRID_MAX_W)
        return scn_fail(c, "row of %zu cells, more than %d (VIGIL_GRID_MAX_W)", n,
                        VIGIL_GRID_MAX_W);
    if (g->nrows > 0 && (int)n != g->w)
        return scn_fail(c, "row width %zu differs from %d", n, g->w);
    for (size_t i = 0; i < n; i++)
        if (!strchr(".@TG", v[i]))
            return scn_fail(c, "cell '%c' is not one of . @ T G", v[i]);
    for (size_t i = 0; i < n; i++)
        g->rows[g->nrows][i] = strchr(".G", v[i]) ? '.' : '@';
    g->rows[g->nrows][n] = '\0';
    if (g->nrows == 0)
        g->line_row = c->line;
    g->nrows++;
    g->w = (int)n;
    g->h = g->nrows;
    return 0;
}

static int set_algorithm(struct pctx *c, const struct scn_key *k, void *base, const char *v)
{
    struct sim_grid *g = base;
    int a;
    if (scn_choice(c, v, k->choices, k->n_choices, &a) != 0)
        return -1;
    strcpy(g->algorithm, k->choices[a]);
    g->alg = a;
    return 0;
}

static int set_grid_start(struct pctx *c, const struct scn_key *k, void *base, const char *v)
{
    struct sim_grid *g = base;
    int p[2];
    if (scn_ints(c, v, 2, (long)k->lo, (long)k->hi, p) != 0)
        return -1;
    g->start_x = p[0];
    g->start_y = p[1];
    return 0;
}

/* [metrics] warmup: seconds, auto or first_visit. */
static int set_warmup(struct pctx *c, const struct scn_key *k, void *base, const char *v)
{
    struct sim_scenario *sc = base;
    if (strcmp(v, "auto") == 0) {
        sc->warmup_rule = SIM_WARMUP_AUTO;
        sc->warmup = 0.0;
        return 0;
    }
    if (strcmp(v, "first_visit") == 0) {
        sc->warmup_rule = SIM_WARMUP_FIRST_VISIT;
        sc->warmup = 0.0;
        return 0;
    }
    double s;
    if (scn_parse_num(v, &s) != 0)
        return scn_fail(c, "'%s' is not a number of seconds, auto or first_visit", v);
    if (!(s >= k->lo && s <= k->hi))
        return scn_fail(c, "%g outside [%g, %g]", s, k->lo, k->hi);
    sc->warmup_rule = SIM_WARMUP_SECONDS;
    sc->warmup = s;
    sc->line_warmup = c->line;
    return 0;
}

/* [autopilot] wind: east and north, m/s (base: the scenario's [autopilot]). */
static int set_wind(struct pctx *c, const struct scn_key *k, void *base, const char *v)
{
    struct sim_autopilot *ap = base;
    if (coords(c, k, v, 2, ap->wind) != 0)
        return -1;
    if (!ap->line_noise) {
        ap->line_noise = c->line;
        ap->key_noise = k->name;
    }
    return 0;
}

/* [autopilot] home: latitude in [-89, 89], longitude in [-180, 180], kept
 * in degE7 (base: the scenario's [autopilot]). */
static int set_home(struct pctx *c, const struct scn_key *k, void *base, const char *v)
{
    struct sim_autopilot *ap = base;
    char buf[SIM_MAX_LINE + 1], *tok[3];
    int n = scn_split_vals(c, v, buf, tok, 2);
    if (n < 0)
        return -1;
    if (n != 2)
        return scn_fail(c, "expected 2 numbers (latitude longitude), got %d", n);
    double lat, lon;
    /* 89 degrees: the fence's 50 km (check_autopilot) stay clear of the pole */
    if (scn_num(c, tok[0], -89.0, 89.0, &lat) != 0 || scn_num(c, tok[1], k->lo, k->hi, &lon) != 0)
        return -1;
    ap->home_lat = (int)llround(lat * 1e7);
    ap->home_lon = (int)llround(lon * 1e7);
    return 0;
}

/* ---- the table ----------------------------------------------------------- */

#define SC(f) offsetof(struct sim_scenario, f)
#define RA(f) offsetof(struct sim_radio, f)
#define UA(f) offsetof(struct sim_uav, f)
#define EV(f) offsetof(struct sim_event, f)
#define GR(f) offsetof(struct sim_grid, f)
#define TM(f) offsetof(struct sim_team, f)
#define AP(f) offsetof(struct sim_autopilot, f)
#define CH(a) .choices = a, .n_choices = (int)(sizeof a / sizeof a[0])
/* section, key, type, unit, range, default, example; then the help line
 * and whatever else the key needs */
#define K(s, n, t, u, l, h, d, e) .sec = s, .name = n, .type = t, .unit = u, .lo = l, .hi = h, \
                                  .def = d, .example = e, .help =
#define XY SIM_COORD_MAX     /* |x|, |y| of a point */
#define CELL_MAX (VIGIL_GRID_MAX_W > VIGIL_GRID_MAX_H ? VIGIL_GRID_MAX_W - 1 : VIGIL_GRID_MAX_H - 1)

static const char *const mission_names[] = { "patrol", "grid" };
static const char *const path_names[] = { "plan", "perimeter", "inline" };
static const char *const method_names[] = { "paper", "merged", "sweep" };
static const char *const division_names[] = { "paper", "fast" };
static const char *const model_names[] = { "disk", "pathloss" };
static const char *const kind_names[] = { "join", "fail", "leave", "speed", "intruder",
                                          "takeover", "autopilot_reboot" };
static const char *const ap_names[] = { "ideal", "px4", "ardupilot" };
static const char *const alg_names[] = { "nc", "lrta", "ec", "pg", "rw", "frontier", "part" };
static const char *const even_names[] = { "even", "random" };
static const char *const format_names[] = { "vigil", "patrolling_sim", "both" };

const struct scn_key scn_keys[] = {
    { K(SEC_WORLD, "name", KT_CUSTOM, "-", 0, 0, "scenario", "urban6")
      "the run's name: its outputs go to OUT/NAME",
      .off = SC(name), .set = set_name, .form = "1..63 letters, digits, _ or -" },
    { K(SEC_WORLD, "seed", KT_CUSTOM, "-", 0, 0, "1", "42")
      "seed of every random draw of the run",
      .off = SC(seed), .set = set_seed, .form = "unsigned 64-bit integer (0x: hex, 0: octal)" },
    { K(SEC_WORLD, "duration", KT_REAL, "s", 0.1, 1e7, "600", "6000")
      "simulated time of the run",
      .off = SC(duration), .line_off = SC(line_duration) },
    { K(SEC_WORLD, "tick_ms", KT_INT, "ms", 1, 10000, "100", "100")
      "simulation step; times are rounded to whole ticks",
      .off = SC(tick_ms) },
    { K(SEC_WORLD, "sample", KT_REAL, "s", 0.001, 1e5, "1", "1")
      "period of the metric samples and tracks.csv; a whole number of ticks",
      .off = SC(sample), .line_off = SC(line_sample) },
    { K(SEC_WORLD, "baseline", KT_INT, "-", 0, 1, "0", "1")
      "1: also run the non-cooperative baseline",
      .off = SC(baseline) },
    { K(SEC_WORLD, "mission", KT_CHOICE, "-", 0, 0, "patrol", "grid")
      "patrol a path, or search the grid of [grid]",
      .off = SC(mission), CH(mission_names), .base = 1 },

    { K(SEC_AREA, "rect", KT_CUSTOM, "m", -XY, XY, "(required, or area_poly)", "0 0 60 40")
      "the area, x0 < x1 and y0 < y1; with area_poly, its bounding box",
      .set = set_rect, .form = "x0 y0 x1 y1" },
    { K(SEC_AREA, "obstacle", KT_CUSTOM, "m", -XY, XY, "none", "10 10 20 15 12")
      "a building (up to 16); height 0.01..10000 m, or taller than any flight if omitted",
      .set = set_obstacle, .form = "x0 y0 x1 y1 [height]" },
    { K(SEC_AREA, "z", KT_FLOAT, "m", 0.01, 1e4, "5", "5")
      "flight altitude (each [uav] may set its own); at most a_max",
      .off = SC(z), .line_off = SC(line_z) },
    { K(SEC_AREA, "theta", KT_FLOAT, "rad", 1e-4, 1.5707, "pi/8", "pi/8")
      "half field of view of the camera: footprint radius c(z) = z tan(theta)",
      .off = SC(theta) },
    { K(SEC_AREA, "a_max", KT_FLOAT, "m", 0.01, 1e4, "10", "10")
      "highest useful camera altitude (the footprint is empty above it)",
      .off = SC(a_max) },
    { K(SEC_AREA, "idle_cell", KT_FLOAT, "m", 0.05, 100, "0.5", "0.5")
      "cell of the area idleness grid of the metrics",
      .off = SC(idle_cell), .line_off = SC(line_idle) },
    { K(SEC_AREA, "path", KT_CHOICE, "-", 0, 0, "plan", "perimeter")
      "the patrol path: planned, the area's perimeter, or the point keys",
      .off = SC(path_src), CH(path_names) },
    { K(SEC_AREA, "method", KT_CHOICE, "-", 0, 0, "merged", "sweep")
      "coverage planner of a rectangle area: merged, sweep (the polygon planner) or paper (Algorithm 3); polygons: sweep",
      .off = SC(plan_method), CH(method_names) },
    { K(SEC_AREA, "overlap", KT_FLOAT, "-", 0.0, 0.9, "0", "0.2")
      "lateral overlap of neighbouring camera strips, a fraction",
      .off = SC(overlap) },
    { K(SEC_AREA, "clearance", KT_FLOAT, "m", 0.0, 1e4, "0", "0.5")
      "vehicle radius plus margin kept from obstacles and the border",
      .off = SC(clearance) },
    { K(SEC_AREA, "point", KT_CUSTOM, "m", -XY, XY, "none", "0 0")
      "a vertex of the inline path (path = inline; at least 2, up to 512)",
      .set = set_point, .form = "x y" },
    { K(SEC_AREA, "area_poly", KT_CUSTOM, "m", -XY, XY, "none", "0 0 60 0 60 40 0 40")
      "the area as a simple polygon of 3..32 vertices, instead of rect",
      .set = set_area_poly, .form = "x y x y ..." },
    { K(SEC_AREA, "obstacle_poly", KT_CUSTOM, "m", -XY, XY, "none", "20 10 30 10 25 18")
      "an obstacle polygon (up to 16, 160 vertices in all)",
      .set = set_obstacle_poly, .form = "x y x y ..." },

    { K(SEC_AGENT, "division", KT_CHOICE, "-", 0, 0, "paper", "fast")
      "how neighbours divide the path between them",
      .off = SC(division), CH(division_names) },
    { K(SEC_AGENT, "beacon_ms", KT_INT, "ms", 1, 600000, "500", "500")
      "beacon period of every UAV",
      .off = SC(beacon_ms) },
    { K(SEC_AGENT, "info_ms", KT_INT, "ms", 1, 600000, "500", "500")
      "period of the information chunks while in contact",
      .off = SC(info_ms) },
    { K(SEC_AGENT, "contact_ms", KT_INT, "ms", 1, 600000, "1500", "1500")
      "a neighbour counts as in contact this long after its last beacon",
      .off = SC(contact_ms) },
    { K(SEC_AGENT, "dwell", KT_REAL, "s", 0, 86400, "0", "30")
      "responders: time spent at an event before resolving it",
      .off = SC(dwell) },
    { K(SEC_AGENT, "lease", KT_REAL, "s", 1, 86400, "VIGIL_CLAIM_LEASE_MS (1800)", "60")
      "responders: a claim that is not refreshed lapses after this",
      .off = SC(lease) },

    { K(SEC_RADIO, "rcomm", KT_FLOAT, "m", 0.001, 1e6, "2", "10")
      "radio range of the disk model (3-D distance)",
      .off = RA(rcomm) },
    { K(SEC_RADIO, "loss", KT_FLOAT, "-", 0, 1, "0", "0.1")
      "probability that a delivery is lost",
      .off = RA(loss) },
    { K(SEC_RADIO, "dup", KT_FLOAT, "-", 0, 1, "0", "0.05")
      "probability that a delivery is duplicated",
      .off = RA(dup) },
    { K(SEC_RADIO, "reorder", KT_FLOAT, "-", 0, 1, "0", "0.05")
      "probability that a delivery is held back 1..reorder_max ticks",
      .off = RA(reorder) },
    { K(SEC_RADIO, "reorder_max", KT_INT, "ticks", 1, 16, "3", "3")
      "longest hold-back of a reordered delivery",
      .off = RA(reorder_max) },
    { K(SEC_RADIO, "corrupt", KT_FLOAT, "-", 0, 1, "0", "0.01")
      "probability that a delivery gets 1..3 bits flipped",
      .off = RA(corrupt) },
    { K(SEC_RADIO, "delay", KT_INT, "ticks", 0, 16, "0", "1")
      "extra latency beyond the next tick",
      .off = RA(delay) },
    { K(SEC_RADIO, "tamper", KT_FLOAT, "-", 0, 1, "0", "0.01")
      "probability that a delivery is rewritten (its CRC fixed)",
      .off = RA(tamper) },
    { K(SEC_RADIO, "forge", KT_FLOAT, "-", 0, 1, "0", "0.01")
      "probability that a forged frame follows a delivery",
      .off = RA(forge) },
    { K(SEC_RADIO, "forge_max", KT_INT, "frames", 0, 1000000000, "0", "4")
      "at most this many forged frames in the run (0: no limit)",
      .off = RA(forge_max) },
    { K(SEC_RADIO, "forge_from", KT_FLOAT, "s", 0, 1e9, "0", "2100")
      "no forged frame before this time",
      .off = RA(forge_from) },
    { K(SEC_RADIO, "replay", KT_FLOAT, "-", 0, 1, "0", "0.01")
      "probability that a replayed frame follows a delivery",
      .off = RA(replay) },
    { K(SEC_RADIO, "key", KT_CUSTOM, "-", 0, 0, "none", "000102030405060708090a0b0c0d0e0f")
      "team key: every frame carries a MAC",
      .set = set_key, .form = "32 hex digits, or none" },
    { K(SEC_RADIO, "model", KT_CHOICE, "-", 0, 0, "disk", "pathloss")
      "radio model: a disk of radius rcomm, or log-distance path loss",
      .off = RA(model), CH(model_names) },
    { K(SEC_RADIO, "occlusion", KT_INT, "-", 0, 1, "0", "1")
      "1: buildings block (disk) or attenuate (pathloss) the link",
      .off = RA(occlusion) },
    { K(SEC_RADIO, "tx_power", KT_FLOAT, "dBm", -100, 60, "27", "20")
      "path loss: transmit power",
      .off = RA(tx_dbm), .flags = KF_PATHLOSS },
    { K(SEC_RADIO, "l0", KT_FLOAT, "dB", 0, 200, "40", "40")
      "path loss: loss at 1 m",
      .off = RA(l0_db), .flags = KF_PATHLOSS },
    { K(SEC_RADIO, "exponent", KT_FLOAT, "-", 1, 8, "2.5", "3")
      "path loss: distance exponent",
      .off = RA(exponent), .flags = KF_PATHLOSS },
    { K(SEC_RADIO, "sigma", KT_FLOAT, "dB", 0, 30, "3.16", "4")
      "path loss: standard deviation of the shadowing",
      .off = RA(sigma_db), .flags = KF_PATHLOSS },
    { K(SEC_RADIO, "noise_floor", KT_FLOAT, "dBm", -200, 0, "-90", "-90")
      "path loss: noise power at the receiver",
      .off = RA(noise_dbm), .flags = KF_PATHLOSS },
    { K(SEC_RADIO, "sensitivity", KT_FLOAT, "dBm", -200, 0, "-95", "-95")
      "path loss: weakest signal received",
      .off = RA(sens_dbm), .flags = KF_PATHLOSS },
    { K(SEC_RADIO, "max_range", KT_FLOAT, "m", 0.01, 1e5, "50", "80")
      "path loss: no delivery beyond this distance",
      .off = RA(max_range), .flags = KF_PATHLOSS },
    { K(SEC_RADIO, "shadow_tau", KT_FLOAT, "s", 0, 1e6, "10", "5")
      "path loss: correlation time of the shadowing",
      .off = RA(tau_s), .flags = KF_PATHLOSS },
    { K(SEC_RADIO, "wall_loss", KT_FLOAT, "dB", 0, 200, "12", "15")
      "path loss with occlusion: loss through each building",
      .off = RA(wall_db), .line_off = RA(line_wall) },
    { K(SEC_RADIO, "burst", KT_CUSTOM, "-", 0, 1, "none", "0.01 0.2 0 0.8")
      "Gilbert-Elliott bursts: good-to-bad and bad-to-good per delivery, loss in each state",
      .set = set_burst, .form = "p_gb p_bg loss_good loss_bad, or none" },
    { K(SEC_RADIO, "bitrate", KT_REAL, "bit/s", 0, 1e10, "0", "250000")
      "airtime of a frame; 0: none (a 255-byte frame must fit in a tick)",
      .off = RA(bitrate), .line_off = RA(line_bitrate) },
    { K(SEC_RADIO, "csma", KT_INT, "-", 0, 1, "0", "1")
      "1: carrier sense before sending (needs bitrate > 0)",
      .off = RA(csma), .line_off = RA(line_csma) },

    { K(SEC_METRICS, "converge_eps", KT_FLOAT, "-", 1e-6, 1, "0.25", "0.25")
      "convergence: segment error below this fraction of L / N",
      .off = SC(converge_eps) },
    { K(SEC_METRICS, "converge_hold", KT_FLOAT, "s", 0, 1e6, "60", "60")
      "convergence: the error stays below converge_eps this long",
      .off = SC(converge_hold) },
    { K(SEC_METRICS, "warmup", KT_CUSTOM, "s", 0, 1e7, "auto", "first_visit")
      "area idleness left out of the summary: before S s; auto: 2 L / sum v, at least 10% of "
      "the run; first_visit: each cell until its first visit",
      .set = set_warmup, .form = "S, auto or first_visit" },

    { K(SEC_OUTPUT, "gif", KT_INT, "-", 0, 1, "1", "0")
      "1: the run's figures include swarm.gif",
      .off = SC(gif) },
    { K(SEC_OUTPUT, "format", KT_CHOICE, "-", 0, 0, "vigil", "both")
      "the run's files: Vigil's, patrolling_sim's results/ tree, or both (docs/outputs.md)",
      .off = SC(format), .line_off = SC(line_format), CH(format_names) },
    { K(SEC_OUTPUT, "replay", KT_INT, "-", 0, 1, "1", "0")
      "1: the run writes replay.html, the run in a browser",
      .off = SC(replay) },

    { K(SEC_UAV, "id", KT_INT, "-", 1, 65534, "(required)", "1")
      "the UAV's id, unique in the scenario",
      .off = UA(id) },
    { K(SEC_UAV, "vmax", KT_FLOAT, "m/s", 0.001, 100, "(required)", "0.5")
      "top speed",
      .off = UA(vmax) },
    { K(SEC_UAV, "start", KT_CUSTOM, "m", -XY, XY, "the path at s", "10 5")
      "start position, inside the area",
      .line_off = UA(line_start), .set = set_uav_start, .form = "x y" },
    { K(SEC_UAV, "s", KT_FLOAT, "m", 0, SIM_MAX_PATH_M, "nearest to start, else 0", "12.5")
      "start position along the path",
      .off = UA(s), .line_off = UA(line_s) },
    { K(SEC_UAV, "z", KT_FLOAT, "m", 0.01, 1e4, "[area] z", "6")
      "flight altitude; at most [area] a_max",
      .off = UA(z), .line_off = UA(line_z) },
    { K(SEC_UAV, "join", KT_REAL, "s", 0, 1e7, "0", "120")
      "take-off time; 0: flying from the start",
      .off = UA(join), .line_off = UA(line_join) },
    { K(SEC_UAV, "respond", KT_INT, "-", 0, 1, "0", "1")
      "1: a responder, sent to intruders (patrol missions)",
      .off = UA(respond), .line_off = UA(line_respond) },

    { K(SEC_EVENT, "at", KT_REAL, "s", 0, 1e7, "0", "300")
      "time of the event, before the end of the run",
      .off = EV(at) },
    { K(SEC_EVENT, "kind", KT_CHOICE, "-", 0, 0, "(required)", "fail")
      "what happens to the UAV (or an intruder appears)",
      .off = EV(kind), CH(kind_names), .base = 1 },
    { K(SEC_EVENT, "uav", KT_INT, "-", 1, 65534, "(required but for intruder)", "3")
      "id of the UAV",
      .off = EV(uav) },
    { K(SEC_EVENT, "speed", KT_FLOAT, "m/s", 0.001, 100, "(required for speed)", "0.25")
      "the UAV's new top speed",
      .off = EV(speed) },
    { K(SEC_EVENT, "id", KT_INT, "-", 1, 15, "(required for intruder)", "2")
      "id of the intruder",
      .off = EV(intruder) },
    { K(SEC_EVENT, "pos", KT_CUSTOM, "m", -XY, XY, "0 0", "30 20")
      "position of the intruder",
      .set = set_event_pos, .form = "x y" },
    { K(SEC_EVENT, "for", KT_REAL, "s", 0.1, 1e7, "(required for takeover, autopilot_reboot)", "60")
      "takeover: how long the pilot keeps the UAV; autopilot_reboot: how long it is silent",
      .off = EV(dur) },

    { K(SEC_GRID, "map", KT_CUSTOM, "-", 0, 0, "none", "maps/yard12.map")
      "a Moving AI .map file, relative to the scenario (or row lines)",
      .set = set_map, .form = "file path" },
    { K(SEC_GRID, "row", KT_CUSTOM, "-", 0, 0, "none", "..@.")
      "one row of the grid, y = 0 first: . or G free, @ or T blocked (up to 32 x 32)",
      .set = set_row, .form = "cells . G @ T" },
    { K(SEC_GRID, "algorithm", KT_CUSTOM, "-", 0, 0, "nc", "lrta")
      "grid search algorithm (vigil/grid.h)",
      .set = set_algorithm, CH(alg_names), .form = "nc, lrta, ec, pg, rw, frontier or part" },
    { K(SEC_GRID, "D", KT_INT, "-", 1, VIGIL_GRID_MAX_D, "1", "2")
      "visits each free cell needs",
      .off = GR(d) },
    { K(SEC_GRID, "cell", KT_FLOAT, "m", 0.01, 1000, "1", "2.5")
      "side of a grid cell; the grid starts at the area's (x0, y0)",
      .off = GR(cell), .line_off = GR(line_cell) },
    { K(SEC_GRID, "start", KT_CUSTOM, "cells", 0, CELL_MAX, "0 0", "0 1")
      "start cell of every UAV: free, and every free cell reachable from it",
      .line_off = GR(line_start), .set = set_grid_start, .form = "x y" },

    { K(SEC_TEAM, "n", KT_INT, "-", 1, SIM_MAX_UAV, "(required)", "12")
      "UAVs of the team, ids 1..n",
      .off = TM(n) },
    { K(SEC_TEAM, "vmin", KT_FLOAT, "m/s", 0.001, 100, "0.25", "0.2")
      "lowest top speed",
      .off = TM(vmin) },
    { K(SEC_TEAM, "vmax", KT_FLOAT, "m/s", 0.001, 100, "0.5", "1")
      "highest top speed, at least vmin",
      .off = TM(vmax) },
    { K(SEC_TEAM, "speeds", KT_CHOICE, "-", 0, 0, "even", "random")
      "top speeds evenly spaced from vmin to vmax, or uniform draws",
      .off = TM(speeds), CH(even_names) },
    { K(SEC_TEAM, "spread", KT_CHOICE, "-", 0, 0, "even", "random")
      "start positions evenly spaced along the path, or uniform draws",
      .off = TM(spread), CH(even_names) },

    { K(SEC_AUTOPILOT, "kind", KT_CHOICE, "-", 0, 0, "(required)", "px4")
      "the autopilot model: ideal kinematics, PX4's OFFBOARD rules or ArduPilot's GUIDED",
      .off = AP(kind), CH(ap_names), .base = 1 },
    { K(SEC_AUTOPILOT, "accel", KT_FLOAT, "m/s^2", 0.01, 100, "3", "2")
      "top acceleration of the vehicle (PX4 MPC_ACC_HOR)",
      .off = AP(accel), .flags = KF_DYN },
    { K(SEC_AUTOPILOT, "pos_gain", KT_FLOAT, "1/s", 0.01, 100, "0.95", "1")
      "position controller: velocity per metre of error (PX4 MPC_XY_P)",
      .off = AP(pos_gain), .flags = KF_DYN },
    { K(SEC_AUTOPILOT, "vel_gain", KT_FLOAT, "1/s", 0.01, 100, "1.8", "2")
      "velocity controller: acceleration per m/s of error (PX4 MPC_XY_VEL_P_ACC)",
      .off = AP(vel_gain), .flags = KF_DYN },
    { K(SEC_AUTOPILOT, "drag", KT_FLOAT, "1/s", 0, 100, "0.3", "0.5")
      "the air's pull on the vehicle's velocity towards the wind",
      .off = AP(drag), .flags = KF_DYN },
    { K(SEC_AUTOPILOT, "gps_sigma", KT_FLOAT, "m", 0, 100, "0", "0.05")
      "white noise of each reported position axis",
      .off = AP(gps_sigma), .flags = KF_DYN },
    { K(SEC_AUTOPILOT, "gps_bias", KT_FLOAT, "m", 0, 100, "0", "0.1")
      "random-walk bias of each position axis: its steady standard deviation",
      .off = AP(gps_bias), .flags = KF_DYN },
    { K(SEC_AUTOPILOT, "gps_tau", KT_FLOAT, "s", 0.1, 1e6, "100", "60")
      "correlation time of the bias",
      .off = AP(gps_tau), .flags = KF_DYN },
    { K(SEC_AUTOPILOT, "wind", KT_CUSTOM, "m/s", -50, 50, "0 0", "0.1 -0.05")
      "mean wind, east and north",
      .set = set_wind, .form = "east north" },
    { K(SEC_AUTOPILOT, "gust", KT_FLOAT, "m/s", 0, 50, "0", "0.1")
      "gusts: standard deviation of each horizontal axis",
      .off = AP(gust), .flags = KF_DYN },
    { K(SEC_AUTOPILOT, "gust_tau", KT_FLOAT, "s", 0.1, 1e6, "3", "5")
      "correlation time of the gusts",
      .off = AP(gust_tau), .flags = KF_DYN },
    { K(SEC_AUTOPILOT, "of_detect", KT_FLOAT, "s", 0.01, 100, "0.5", "0.5")
      "px4: a setpoint gap this long loses offboard (the 2 Hz rule)",
      .off = AP(of_detect), .flags = KF_DYN },
    { K(SEC_AUTOPILOT, "of_loss_t", KT_FLOAT, "s", 0, 100, "1", "1")
      "px4: COM_OF_LOSS_T, offboard lost to the failsafe (Position mode)",
      .off = AP(of_loss_t), .flags = KF_DYN },
    { K(SEC_AUTOPILOT, "guid_timeout", KT_FLOAT, "s", 0.1, 100, "3", "3")
      "ardupilot: GUID_TIMEOUT, a setpoint older than this stops the vehicle",
      .off = AP(guid_timeout), .flags = KF_DYN },
    { K(SEC_AUTOPILOT, "home", KT_CUSTOM, "deg", -180, 180, "47.397742 8.545594", "52.0 4.37")
      "latitude (-89 .. 89) and longitude of the scenario's origin (0, 0); the fence is served "
      "about it",
      .set = set_home, .form = "lat lon" },
};


const int scn_n_keys = (int)(sizeof scn_keys / sizeof scn_keys[0]);

const struct scn_key *scn_key_find(int sec, const char *name)
{
    for (int i = 0; i < scn_n_keys; i++)
        if (scn_keys[i].sec == sec && !strcmp(scn_keys[i].name, name))
            return &scn_keys[i];
    return NULL;
}

/* The struct a key of section sec writes into: the scenario, its radio,
 * grid or team, or the block being read ([uav], [event]). */
static void *sec_base(struct sim_scenario *sc, int sec)
{
    switch (sec) {
    case SEC_RADIO: return &sc->radio;
    case SEC_UAV: return &sc->uav[sc->n_uav - 1];
    case SEC_EVENT: return &sc->ev[sc->n_ev - 1];
    case SEC_GRID: return &sc->grid;
    case SEC_TEAM: return &sc->team;
    case SEC_AUTOPILOT: return &sc->ap;
    default: return sc;
    }
}

int scn_key_set(struct pctx *c, int sec, const char *name, const char *v)
{
    struct sim_scenario *sc = c->sc;
    if (sec == SEC_GRID)
        sc->grid.present = 1;
    if (sec == SEC_TEAM && !sc->team.present) {
        sc->team.present = 1;
        sc->team.line = c->line;
        sc->team.vmin = 0.25f;
        sc->team.vmax = 0.5f;
    }
    const struct scn_key *k = scn_key_find(sec, name);
    if (!k)
        return scn_fail(c, "unknown key");
    char *base = sec_base(sc, sec);
    void *field = base + k->off;
    if (k->line_off)
        *(int *)(void *)(base + k->line_off) = c->line;
    if (sec == SEC_AUTOPILOT && !sc->ap.line)
        sc->ap.line = c->line; /* a --set override: no header */
    if ((k->flags & KF_DYN) && !sc->ap.line_noise) {
        sc->ap.line_noise = c->line;
        sc->ap.key_noise = k->name;
    }
    if ((k->flags & KF_PATHLOSS) && !sc->radio.line_pl) {
        sc->radio.line_pl = c->line;
        sc->radio.key_pl = k->name;
    }
    switch (k->type) {
    case KT_REAL:
        return scn_num(c, v, k->lo, k->hi, field);
    case KT_FLOAT:
        return scn_numf(c, v, k->lo, k->hi, field);
    case KT_INT:
        return scn_numi(c, v, (long)k->lo, (long)k->hi, field);
    case KT_CHOICE: {
        int i;
        if (scn_choice(c, v, k->choices, k->n_choices, &i) != 0)
            return -1;
        *(int *)field = i + k->base;
        return 0;
    }
    default:
        return k->set(c, k, field, v);
    }
}

/* The defaults of docs/scenario.md (the suite checks the two agree). */
void scn_defaults(struct sim_scenario *sc, const char *name)
{
    size_t a = offsetof(struct sim_scenario, uav);
    size_t b = offsetof(struct sim_scenario, n_uav);
    memset(sc, 0, a);
    memset((char *)sc + b, 0, sizeof *sc - b);
    snprintf(sc->file, sizeof sc->file, "%s", name);
    strcpy(sc->name, "scenario");
    sc->seed = 1;
    sc->duration = 600;
    sc->tick_ms = 100;
    sc->sample = 1.0;
    sc->baseline = 0;
    sc->mission = 1;
    sc->z = 5.0f;
    sc->theta = 0.39269908f;
    sc->a_max = 10.0f;
    sc->idle_cell = 0.5f;
    sc->path_src = SIM_PATH_PLAN;
    sc->plan_method = 1;
    sc->division = 0;
    sc->beacon_ms = 500;
    sc->info_ms = 500;
    sc->contact_ms = 1500;
    sc->radio.rcomm = 2.0f;
    sc->radio.reorder_max = 3;
    /* the path-loss model's defaults (radio.h) */
    sc->radio.tx_dbm = RADIO_PL_TX_DBM;
    sc->radio.l0_db = RADIO_PL_L0_DB;
    sc->radio.exponent = RADIO_PL_EXPONENT;
    sc->radio.sigma_db = RADIO_PL_SIGMA_DB;
    sc->radio.noise_dbm = RADIO_PL_NOISE_DBM;
    sc->radio.sens_dbm = RADIO_PL_SENS_DBM;
    sc->radio.max_range = RADIO_PL_MAX_RANGE;
    sc->radio.wall_db = RADIO_PL_WALL_DB;
    sc->radio.tau_s = RADIO_PL_TAU_S;
    sc->converge_eps = 0.25f; /* of the expected segment L / N */
    sc->converge_hold = 60.0f;
    sc->grid.d = 1;
    sc->grid.cell = 1.0f;
    strcpy(sc->grid.algorithm, "nc");
    sc->gif = 1;
    sc->replay = 1;
    /* [autopilot]: PX4's defaults where it has the parameter (docs/design/autopilot.md) */
    sc->ap.accel = 3.0f;
    sc->ap.pos_gain = 0.95f;
    sc->ap.vel_gain = 1.8f;
    sc->ap.drag = 0.3f;
    sc->ap.gps_tau = 100.0f;
    sc->ap.gust_tau = 3.0f;
    sc->ap.of_detect = 0.5f;
    sc->ap.of_loss_t = 1.0f;
    sc->ap.guid_timeout = 3.0f;
    sc->ap.home_lat = 473977420;
    sc->ap.home_lon = 85455940;
}
