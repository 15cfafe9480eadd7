/* SPDX-License-Identifier: BSD-3-Clause */
/* host_sim/scenario.c - INI scenario parser; see scenario.h. */
#include "scenario.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "vigil/err.h"
#include "vigil/plan.h"
#include "vigil/poly.h"
#include "vigil/rng.h" /* -- sweep: [team] */
#include "radio.h" /* the radio models' defaults (macros only) */
#include "mapload.h"

enum { SEC_NONE, SEC_WORLD, SEC_AREA, SEC_AGENT, SEC_RADIO, SEC_METRICS,
       SEC_UAV, SEC_EVENT, SEC_GRID,
       SEC_OUTPUT /* -- [output] (swarm.gif switch) */,
       SEC_TEAM /* -- sweep */ };

static const char *const sec_names[] = { "", "world", "area", "agent", "radio",
                                         "metrics", "uav", "event", "grid",
                                         "output", "team" /* -- sweep */ };

struct pctx {
    struct sim_scenario *sc;
    const char *file;
    int line;
    int sec;
    const char *key;
    char *err;
    size_t errcap;
    int seen_once[16];
};

static int fail(struct pctx *c, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

static int fail(struct pctx *c, const char *fmt, ...)
{
    char msg[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (c->key)
        snprintf(c->err, c->errcap, "%s:%d: [%s] %s: %s", c->file, c->line,
                 sec_names[c->sec], c->key, msg);
    else
        snprintf(c->err, c->errcap, "%s:%d: %s", c->file, c->line, msg);
    return -1;
}

static char *trim(char *s)
{
    while (*s && isspace((unsigned char)*s))
        s++;
    size_t n = strlen(s);
    while (n > 0 && isspace((unsigned char)s[n - 1]))
        s[--n] = '\0';
    return s;
}

/* A number, optionally "pi", "pi/N", "Kpi", "Kpi/N", "K*pi/N". */
static int parse_num(const char *v, double *out)
{
    char buf[64];
    if (strlen(v) >= sizeof buf || *v == '\0')
        return -1;
    strcpy(buf, v);
    char *pi = strstr(buf, "pi");
    if (pi) {
        double k = 1.0, d = 1.0;
        char *end;
        if (pi != buf) {
            char *star = pi - 1;
            if (*star == '*')
                *star = '\0';
            else
                *pi = '\0';
            errno = 0;
            k = strtod(buf, &end);
            if (errno || *end != '\0' || end == buf || !isfinite(k))
                return -1;
        }
        const char *rest = pi + 2;
        if (*rest == '/') {
            errno = 0;
            d = strtod(rest + 1, &end);
            if (errno || *end != '\0' || end == rest + 1 || d == 0.0 || !isfinite(d))
                return -1;
        } else if (*rest != '\0') {
            return -1;
        }
        double x = k * 3.14159265358979323846 / d;
        if (!isfinite(x))
            return -1;
        *out = x;
        return 0;
    }
    char *end;
    errno = 0;
    double x = strtod(buf, &end);
    if (errno || *end != '\0' || !isfinite(x))
        return -1;
    *out = x;
    return 0;
}

static int num(struct pctx *c, const char *v, double lo, double hi, double *out)
{
    double x = 0;
    if (parse_num(v, &x) != 0)
        return fail(c, "'%s' is not a number", v);
    if (!(x >= lo && x <= hi))
        return fail(c, "%g outside [%g, %g]", x, lo, hi);
    *out = x;
    return 0;
}

static int numf(struct pctx *c, const char *v, double lo, double hi, float *out)
{
    double x = 0;
    if (num(c, v, lo, hi, &x) != 0)
        return -1;
    *out = (float)x;
    return 0;
}

static int numi(struct pctx *c, const char *v, long lo, long hi, int *out)
{
    char *end;
    errno = 0;
    long x = strtol(v, &end, 10);
    if (errno || *end != '\0' || end == v)
        return fail(c, "'%s' is not an integer", v);
    if (x < lo || x > hi)
        return fail(c, "%ld outside [%ld, %ld]", x, lo, hi);
    *out = (int)x;
    return 0;
}

/* The values of v separated by spaces, commas or tabs: pointers into buf
 * (SIM_MAX_LINE + 1 bytes) in tok, at most max + 1 of them, so that a
 * caller sees one too many; their count, or -1 (v too long). */
static int split_vals(struct pctx *c, const char *v, char *buf, char **tok, int max)
{
    if (strlen(v) >= SIM_MAX_LINE + 1)
        return fail(c, "value too long");
    strcpy(buf, v);
    int k = 0;
    char *save = NULL;
    for (char *t = strtok_r(buf, " ,\t", &save); t && k <= max; t = strtok_r(NULL, " ,\t", &save))
        tok[k++] = t;
    return k;
}

/* Exactly n numbers in [lo, hi], separated by spaces or commas. */
static int nums_in(struct pctx *c, const char *v, int n, double lo, double hi, float *out)
{
    char buf[SIM_MAX_LINE + 1], *tok[6];
    float tmp[5];
    if (n < 1 || n > 5)
        return fail(c, "internal: %d numbers", n);
    int k = split_vals(c, v, buf, tok, n);
    if (k < 0)
        return -1;
    for (int i = 0; i < k; i++) {
        double x;
        if (i >= n)
            return fail(c, "expected %d numbers, got more", n);
        if (num(c, tok[i], lo, hi, &x) != 0)
            return -1;
        tmp[i] = (float)x;
    }
    if (k != n)
        return fail(c, "expected %d numbers, got %d", n, k);
    memcpy(out, tmp, (size_t)n * sizeof *out);
    return 0;
}

/* Coordinates: exactly n numbers within +-SIM_COORD_MAX metres. */
static int nums(struct pctx *c, const char *v, int n, float *out)
{
    return nums_in(c, v, n, -SIM_COORD_MAX, SIM_COORD_MAX, out);
}

/* Exactly n integers in [lo, hi], separated by spaces or commas. */
static int ints(struct pctx *c, const char *v, int n, long lo, long hi, int *out)
{
    char buf[SIM_MAX_LINE + 1], *tok[5];
    int tmp[4];
    if (n < 1 || n > 4)
        return fail(c, "internal: %d integers", n);
    int k = split_vals(c, v, buf, tok, n);
    if (k < 0)
        return -1;
    for (int i = 0; i < k; i++) {
        if (i >= n)
            return fail(c, "expected %d integers, got more", n);
        if (numi(c, tok[i], lo, hi, &tmp[i]) != 0)
            return -1;
    }
    if (k != n)
        return fail(c, "expected %d integers, got %d", n, k);
    memcpy(out, tmp, (size_t)n * sizeof *out);
    return 0;
}

static int choice(struct pctx *c, const char *v, const char *const *names, int n,
                  int *out)
{
    char list[160] = "";
    for (int i = 0; i < n; i++) {
        if (strcmp(v, names[i]) == 0) {
            *out = i;
            return 0;
        }
        strncat(list, i ? ", " : "", sizeof list - strlen(list) - 1);
        strncat(list, names[i], sizeof list - strlen(list) - 1);
    }
    return fail(c, "'%s' is not one of: %s", v, list);
}

static int hexkey(struct pctx *c, const char *v, uint8_t *key)
{
    if (strlen(v) != 32)
        return fail(c, "expected 32 hex digits");
    for (int i = 0; i < 16; i++) {
        unsigned b;
        char two[3] = { v[2 * i], v[2 * i + 1], '\0' };
        if (!isxdigit((unsigned char)two[0]) || !isxdigit((unsigned char)two[1]) ||
            sscanf(two, "%x", &b) != 1)
            return fail(c, "'%s' is not hex", two);
        key[i] = (uint8_t)b;
    }
    return 0;
}

static int kv_world(struct pctx *c, const char *k, const char *v)
{
    struct sim_scenario *sc = c->sc;
    if (!strcmp(k, "name")) {
        if (strlen(v) >= sizeof sc->name || !*v)
            return fail(c, "must be 1..%zu characters", sizeof sc->name - 1);
        for (const char *p = v; *p; p++)
            if (!isalnum((unsigned char)*p) && *p != '_' && *p != '-')
                return fail(c, "only letters, digits, '_' and '-'");
        strcpy(sc->name, v);
        return 0;
    }
    if (!strcmp(k, "seed")) {
        char *end;
        errno = 0;
        unsigned long long x = strtoull(v, &end, 0);
        if (errno || *end != '\0' || end == v || *v == '-')
            return fail(c, "'%s' is not an unsigned integer", v);
        sc->seed = (uint64_t)x;
        return 0;
    }
    if (!strcmp(k, "duration")) {
        sc->line_duration = c->line;
        return num(c, v, 0.1, 1e7, &sc->duration);
    }
    if (!strcmp(k, "tick_ms"))
        return numi(c, v, 1, 10000, &sc->tick_ms);
    if (!strcmp(k, "sample")) {
        sc->line_sample = c->line;
        return num(c, v, 0.001, 1e5, &sc->sample);
    }
    if (!strcmp(k, "baseline"))
        return numi(c, v, 0, 1, &sc->baseline);
    if (!strcmp(k, "mission")) {
        static const char *const m[] = { "patrol", "grid" };
        int idx;
        if (choice(c, v, m, 2, &idx) != 0)
            return -1;
        sc->mission = idx + 1;
        return 0;
    }
    return fail(c, "unknown key");
}

static void at(struct pctx *c, int sec, const char *key, int line, int fallback);

/* ---- polygon areas (poly) ----------------------------------------------
 * [area] area_poly = x y x y ... and obstacle_poly = x y x y ...: parsed
 * and checked here (vigil_poly_check), planned by sim_poly_path, and
 * rasterised into a grid mission's grid by poly_raster. */

static int poly_pts(struct pctx *c, const char *v, float (*out)[2], int cap, int *n)
{
    char buf[SIM_MAX_LINE + 1], *tok[2 * VIGIL_POLY_MAX_VERTS + 1];
    float tmp[2 * VIGIL_POLY_MAX_VERTS];
    int k = split_vals(c, v, buf, tok, 2 * cap);
    if (k < 0)
        return -1;
    for (int i = 0; i < k; i++) {
        double x;
        if (i >= 2 * cap)
            return fail(c, "more than %d vertices (VIGIL_POLY_MAX_VERTS, or the vertices "
                        "left of VIGIL_POLY_MAX_TOTAL)", cap);
        if (num(c, tok[i], -SIM_COORD_MAX, SIM_COORD_MAX, &x) != 0)
            return -1;
        tmp[i] = (float)x;
    }
    if (k % 2 != 0)
        return fail(c, "%d numbers: give x y pairs", k);
    if (k < 6)
        return fail(c, "%d vertices: a polygon needs at least 3", k / 2);
    struct vigil_pt q[VIGIL_POLY_MAX_VERTS];
    for (int i = 0; i < k / 2; i++)
        q[i] = (struct vigil_pt){ tmp[2 * i], tmp[2 * i + 1] };
    const char *why;
    int rc = vigil_poly_check(q, (uint16_t)(k / 2), &why);
    if (rc != 0)
        return fail(c, "polygon refused: %s (%s)", vigil_strerror(rc), why);
    for (int i = 0; i < k / 2; i++) {
        out[i][0] = tmp[2 * i];
        out[i][1] = tmp[2 * i + 1];
    }
    *n = k / 2;
    return 0;
}

static int poly_kv_area(struct pctx *c, const char *k, const char *v)
{
    struct sim_scenario *sc = c->sc;
    int n;
    if (!strcmp(k, "area_poly")) {
        if (sc->n_apoly > 0)
            return fail(c, "given twice");
        if (sc->line_rect)
            return fail(c, "rect already gives the area: give rect or area_poly, not both");
        if (poly_pts(c, v, sc->apoly, VIGIL_POLY_MAX_VERTS, &n) != 0)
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
    if (sc->n_opoly >= VIGIL_POLY_MAX_OBST)
        return fail(c, "more than %d obstacle polygons (VIGIL_POLY_MAX_OBST)", VIGIL_POLY_MAX_OBST);
    int room = VIGIL_POLY_MAX_TOTAL - sc->n_opoly_pts;
    room = room < VIGIL_POLY_MAX_VERTS ? room : VIGIL_POLY_MAX_VERTS;
    if (room < 3)
        return fail(c, "more obstacle vertices than VIGIL_POLY_MAX_TOTAL (%d)", VIGIL_POLY_MAX_TOTAL);
    if (poly_pts(c, v, sc->opoly + sc->n_opoly_pts, room, &n) != 0)
        return -1;
    sc->opoly_n[sc->n_opoly++] = n;
    sc->n_opoly_pts += n;
    if (!sc->line_opoly)
        sc->line_opoly = c->line;
    return 0;
}

/* The polygon plan (vigil_poly_plan), back in the scenario's frame. The
 * time cost uses v = the mean vmax of the UAVs and k = 2 s per turn;
 * clearance and overlap are [area] clearance and overlap, as for rect. */
static int sim_poly_path(const struct sim_scenario *sc, struct vigil_path *path, float *q,
                         char *why, size_t whycap)
{
    static const uint16_t four = 4;
    struct vigil_pt area[VIGIL_POLY_MAX_VERTS];
    struct vigil_pt ob[VIGIL_POLY_MAX_TOTAL + 4 * SIM_MAX_OBST];
    uint16_t obn[VIGIL_POLY_MAX_OBST + SIM_MAX_OBST];
    int na = sc->n_apoly, no = 0, nv = 0;
    if (sc->path_src == SIM_PATH_PERIMETER) {
        snprintf(why, whycap, "path = perimeter is not supported with polygons");
        return VIGIL_ERR_INVAL;
    }
    if (na > 0) {
        for (int i = 0; i < na; i++)
            area[i] = (struct vigil_pt){ sc->apoly[i][0], sc->apoly[i][1] };
    } else {
        area[0] = (struct vigil_pt){ sc->area.x0, sc->area.y0 };
        area[1] = (struct vigil_pt){ sc->area.x1, sc->area.y0 };
        area[2] = (struct vigil_pt){ sc->area.x1, sc->area.y1 };
        area[3] = (struct vigil_pt){ sc->area.x0, sc->area.y1 };
        na = 4;
    }
    for (int i = 0; i < sc->n_opoly_pts; i++)
        ob[nv++] = (struct vigil_pt){ sc->opoly[i][0], sc->opoly[i][1] };
    for (int i = 0; i < sc->n_opoly; i++)
        obn[no++] = (uint16_t)sc->opoly_n[i];
    for (int i = 0; i < sc->n_obst; i++) {
        const struct sim_rect *o = &sc->obst[i];
        ob[nv++] = (struct vigil_pt){ o->x0, o->y0 };
        ob[nv++] = (struct vigil_pt){ o->x1, o->y0 };
        ob[nv++] = (struct vigil_pt){ o->x1, o->y1 };
        ob[nv++] = (struct vigil_pt){ o->x0, o->y1 };
        obn[no++] = four;
    }
    double v = 0.0;
    for (int i = 0; i < sc->n_uav; i++)
        v += sc->uav[i].vmax;
    struct vigil_poly_cfg cfg = {
        .area = area, .n_area = (uint16_t)na, .obst = ob, .obst_n = obn,
        .n_obst = (uint16_t)no, .z = sc->z, .theta = sc->theta, .a_max = sc->a_max,
        .overlap = sc->overlap, .clearance = sc->clearance,
        .speed = sc->n_uav > 0 ? (float)(v / sc->n_uav) : 1.0f, .turn_s = 2.0f,
    };
    struct vigil_poly_ws *ws = malloc(sizeof *ws);
    struct vigil_path *local = malloc(sizeof *local);
    struct vigil_pt *pts = malloc(sizeof(struct vigil_pt) * VIGIL_PATH_MAX_PTS);
    int rc = VIGIL_ERR_LIMIT;
    snprintf(why, whycap, "out of memory");
    if (ws && local && pts) {
        struct vigil_poly_stats st;
        rc = vigil_poly_plan(&cfg, ws, local, &st);
        if (rc != 0) {
            snprintf(why, whycap, "%s (%s)", vigil_strerror(rc), vigil_poly_why(ws));
        } else {
            for (uint16_t i = 0; i < local->n; i++)
                pts[i] = (struct vigil_pt){ st.origin_x + local->pt[i].x,
                                            st.origin_y + local->pt[i].y };
            rc = vigil_path_init(path, pts, local->n);
            snprintf(why, whycap, "%s", rc ? vigil_strerror(rc) : "ok");
            *q = st.q;
        }
    }
    free(ws);
    free(local);
    free(pts);
    return rc;
}

/* A grid mission's grid from the polygons (no map, no row lines). */
static int poly_raster(struct pctx *c)
{
    struct sim_scenario *sc = c->sc;
    struct sim_grid *g = &sc->grid;
    if (!sim_scenario_is_poly(sc) || g->map[0] || g->nrows)
        return 0;
    double w = ceil(((double)sc->area.x1 - sc->area.x0) / g->cell - 1e-9);
    double h = ceil(((double)sc->area.y1 - sc->area.y0) / g->cell - 1e-9);
    if (w > VIGIL_GRID_MAX_W || h > VIGIL_GRID_MAX_H || w < 2 || h < 2) {
        at(c, SEC_GRID, "cell", g->line_cell, g->line);
        return fail(c, "the polygon area in %g m cells is a %g x %g grid, outside 2..%d x "
                    "2..%d (VIGIL_GRID_MAX_W / _H)", (double)g->cell, w, h, VIGIL_GRID_MAX_W,
                    VIGIL_GRID_MAX_H);
    }
    g->w = (int)w;
    g->h = (int)h;
    for (int j = 0; j < g->h; j++) {
        for (int i = 0; i < g->w; i++) {
            float x = sc->area.x0 + ((float)i + 0.5f) * g->cell;
            float y = sc->area.y0 + ((float)j + 0.5f) * g->cell;
            g->rows[j][i] = sim_poly_point_free(sc, x, y) ? '.' : '@';
        }
        g->rows[j][g->w] = '\0';
    }
    g->nrows = g->h;
    return 0;
}

/* ---- end of polygon areas ------------------------------------------------ */

static int kv_area(struct pctx *c, const char *k, const char *v)
{
    struct sim_scenario *sc = c->sc;
    if (!strcmp(k, "rect")) {
        float r[4];
        if (sc->n_apoly > 0)
            return fail(c, "area_poly already gives the area (rect is its bounding box)");
        if (nums(c, v, 4, r) != 0)
            return -1;
        if (!(r[2] > r[0] && r[3] > r[1]))
            return fail(c, "need x0 < x1 and y0 < y1");
        sc->area = (struct sim_rect){ r[0], r[1], r[2], r[3] };
        sc->line_rect = c->line;
        return 0;
    }
    if (!strcmp(k, "obstacle")) {
        float r[5];
        if (sc->n_obst >= SIM_MAX_OBST)
            return fail(c, "more than %d obstacles", SIM_MAX_OBST);
        /* -- radio models: an optional fifth number, the height -- */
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
            if (nums(c, v, 5, r) != 0)
                return -1;
            if (!(r[4] >= 0.01f && r[4] <= 1e4f))
                return fail(c, "height %g outside [0.01, 10000]", (double)r[4]);
        } else if (nums(c, v, 4, r) != 0) {
            return -1;
        }
        if (!(r[2] > r[0] && r[3] > r[1]))
            return fail(c, "need x0 < x1 and y0 < y1");
        sc->obst_h[sc->n_obst] = nn == 5 ? r[4] : INFINITY;
        sc->obst[sc->n_obst++] = (struct sim_rect){ r[0], r[1], r[2], r[3] };
        return 0;
    }
    if (!strcmp(k, "z")) {
        sc->line_z = c->line;
        return numf(c, v, 0.01, 1e4, &sc->z);
    }
    if (!strcmp(k, "theta"))
        return numf(c, v, 1e-4, 1.5707, &sc->theta);
    if (!strcmp(k, "a_max"))
        return numf(c, v, 0.01, 1e4, &sc->a_max);
    if (!strcmp(k, "idle_cell")) {
        sc->line_idle = c->line;
        return numf(c, v, 0.05, 100, &sc->idle_cell);
    }
    if (!strcmp(k, "path")) {
        static const char *const m[] = { "plan", "perimeter", "inline" };
        return choice(c, v, m, 3, &sc->path_src);
    }
    if (!strcmp(k, "method")) {
        static const char *const m[] = { "paper", "merged" };
        return choice(c, v, m, 2, &sc->plan_method);
    }
    /* -- plan: sensing and safety parameters of the planner (vigil/plan.h) */
    if (!strcmp(k, "overlap"))
        return numf(c, v, 0.0, 0.9, &sc->overlap);
    if (!strcmp(k, "clearance"))
        return numf(c, v, 0.0, 1e4, &sc->clearance);
    /* -- end plan */
    if (!strcmp(k, "point")) {
        if (sc->n_pts >= SIM_MAX_POINTS)
            return fail(c, "more than %d points", SIM_MAX_POINTS);
        if (nums(c, v, 2, sc->pts[sc->n_pts]) != 0)
            return -1;
        if (sc->n_pts == 0)
            sc->line_point = c->line;
        sc->n_pts++;
        return 0;
    }
    if (!strcmp(k, "area_poly") || !strcmp(k, "obstacle_poly"))
        return poly_kv_area(c, k, v);
    return fail(c, "unknown key");
}

static int kv_agent(struct pctx *c, const char *k, const char *v)
{
    struct sim_scenario *sc = c->sc;
    if (!strcmp(k, "division")) {
        static const char *const m[] = { "paper", "fast" };
        return choice(c, v, m, 2, &sc->division);
    }
    if (!strcmp(k, "beacon_ms"))
        return numi(c, v, 1, 600000, &sc->beacon_ms);
    if (!strcmp(k, "info_ms"))
        return numi(c, v, 1, 600000, &sc->info_ms);
    if (!strcmp(k, "contact_ms"))
        return numi(c, v, 1, 600000, &sc->contact_ms);
    /* ---- responding (issue 13) ---- */
    if (!strcmp(k, "dwell"))
        return num(c, v, 0, 86400, &sc->dwell);
    if (!strcmp(k, "lease"))
        return num(c, v, 1, 86400, &sc->lease);
    return fail(c, "unknown key");
}

static int kv_radio(struct pctx *c, const char *k, const char *v)
{
    struct sim_radio *r = &c->sc->radio;
    if (!strcmp(k, "rcomm"))
        return numf(c, v, 0.001, 1e6, &r->rcomm);
    if (!strcmp(k, "loss"))
        return numf(c, v, 0, 1, &r->loss);
    if (!strcmp(k, "dup"))
        return numf(c, v, 0, 1, &r->dup);
    if (!strcmp(k, "reorder"))
        return numf(c, v, 0, 1, &r->reorder);
    if (!strcmp(k, "reorder_max"))
        return numi(c, v, 1, 16, &r->reorder_max);
    if (!strcmp(k, "corrupt"))
        return numf(c, v, 0, 1, &r->corrupt);
    if (!strcmp(k, "delay"))
        return numi(c, v, 0, 16, &r->delay);
    if (!strcmp(k, "tamper")) /* tamper.h */
        return numf(c, v, 0, 1, &r->tamper);
    if (!strcmp(k, "forge"))
        return numf(c, v, 0, 1, &r->forge);
    if (!strcmp(k, "replay"))
        return numf(c, v, 0, 1, &r->replay);
    if (!strcmp(k, "key")) {
        if (!strcmp(v, "none")) {
            r->use_key = 0;
            return 0;
        }
        if (hexkey(c, v, r->key) != 0)
            return -1;
        r->use_key = 1;
        return 0;
    }
    /* -- radio models (radio.h) -- */
    if (!strcmp(k, "model")) {
        static const char *const m[] = { "disk", "pathloss" };
        return choice(c, v, m, 2, &r->model);
    }
    if (!strcmp(k, "occlusion"))
        return numi(c, v, 0, 1, &r->occlusion);
    static const struct { const char *k; double lo, hi; size_t off; } pl[] = {
        { "tx_power", -100, 60, offsetof(struct sim_radio, tx_dbm) },
        { "l0", 0, 200, offsetof(struct sim_radio, l0_db) },
        { "exponent", 1, 8, offsetof(struct sim_radio, exponent) },
        { "sigma", 0, 30, offsetof(struct sim_radio, sigma_db) },
        { "noise_floor", -200, 0, offsetof(struct sim_radio, noise_dbm) },
        { "sensitivity", -200, 0, offsetof(struct sim_radio, sens_dbm) },
        { "max_range", 0.01, 1e5, offsetof(struct sim_radio, max_range) },
        { "shadow_tau", 0, 1e6, offsetof(struct sim_radio, tau_s) },
        { "wall_loss", 0, 200, offsetof(struct sim_radio, wall_db) },
    };
    for (size_t i = 0; i < sizeof pl / sizeof pl[0]; i++)
        if (!strcmp(k, pl[i].k)) {
            if (!strcmp(k, "wall_loss"))
                r->line_wall = c->line;
            else if (!r->line_pl) {
                r->line_pl = c->line;
                r->key_pl = pl[i].k;
            }
            return numf(c, v, pl[i].lo, pl[i].hi, (float *)(void *)((char *)r + pl[i].off));
        }
    if (!strcmp(k, "burst")) {
        if (!strcmp(v, "none")) {
            r->burst = 0;
            return 0;
        }
        float b[4];
        if (nums_in(c, v, 4, 0, 1, b) != 0)
            return -1;
        if (!(b[0] + b[1] > 0.0f))
            return fail(c, "p_gb + p_bg must be > 0 (p_gb p_bg loss_good loss_bad)");
        r->p_gb = b[0];
        r->p_bg = b[1];
        r->loss_good = b[2];
        r->loss_bad = b[3];
        r->burst = 1;
        return 0;
    }
    if (!strcmp(k, "bitrate")) {
        r->line_bitrate = c->line;
        return num(c, v, 0, 1e10, &r->bitrate);
    }
    if (!strcmp(k, "csma")) {
        r->line_csma = c->line;
        return numi(c, v, 0, 1, &r->csma);
    }
    return fail(c, "unknown key");
}

static int kv_metrics(struct pctx *c, const char *k, const char *v)
{
    struct sim_scenario *sc = c->sc;
    if (!strcmp(k, "converge_eps"))
        return numf(c, v, 1e-6, 1, &sc->converge_eps);
    if (!strcmp(k, "converge_hold"))
        return numf(c, v, 0, 1e6, &sc->converge_hold);
    return fail(c, "unknown key");
}

/* -- [output]: which optional products a run leaves (output.h) */
static int kv_output(struct pctx *c, const char *k, const char *v)
{
    if (!strcmp(k, "gif"))
        return numi(c, v, 0, 1, &c->sc->gif);
    return fail(c, "unknown key");
}
/* -- end [output] */

static int kv_uav(struct pctx *c, const char *k, const char *v)
{
    struct sim_uav *u = &c->sc->uav[c->sc->n_uav - 1];
    if (!strcmp(k, "id"))
        return numi(c, v, 1, 65534, &u->id);
    if (!strcmp(k, "vmax"))
        return numf(c, v, 0.001, 100, &u->vmax);
    if (!strcmp(k, "start")) {
        float p[2];
        if (nums(c, v, 2, p) != 0)
            return -1;
        u->x = p[0];
        u->y = p[1];
        u->has_xy = 1;
        u->line_start = c->line;
        return 0;
    }
    if (!strcmp(k, "s")) {
        u->line_s = c->line;
        return numf(c, v, 0, SIM_MAX_PATH_M, &u->s);
    }
    if (!strcmp(k, "z")) {
        u->line_z = c->line;
        return numf(c, v, 0.01, 1e4, &u->z);
    }
    if (!strcmp(k, "join")) {
        u->line_join = c->line;
        return num(c, v, 0, 1e7, &u->join);
    }
    if (!strcmp(k, "respond")) { /* issue 13 */
        u->line_respond = c->line;
        return numi(c, v, 0, 1, &u->respond);
    }
    return fail(c, "unknown key");
}

static int kv_event(struct pctx *c, const char *k, const char *v)
{
    struct sim_event *e = &c->sc->ev[c->sc->n_ev - 1];
    if (!strcmp(k, "at"))
        return num(c, v, 0, 1e7, &e->at);
    if (!strcmp(k, "kind")) {
        static const char *const m[] = { "", "join", "fail", "leave", "speed",
                                         "intruder" };
        int kind;
        if (choice(c, v, m + 1, 5, &kind) != 0)
            return -1;
        e->kind = kind + 1;
        return 0;
    }
    if (!strcmp(k, "uav"))
        return numi(c, v, 1, 65534, &e->uav);
    if (!strcmp(k, "speed"))
        return numf(c, v, 0.001, 100, &e->speed);
    if (!strcmp(k, "id"))
        return numi(c, v, 1, 15, &e->intruder);
    if (!strcmp(k, "pos")) {
        float p[2];
        if (nums(c, v, 2, p) != 0)
            return -1;
        e->x = p[0];
        e->y = p[1];
        return 0;
    }
    return fail(c, "unknown key");
}

static int kv_grid(struct pctx *c, const char *k, const char *v)
{
    struct sim_grid *g = &c->sc->grid;
    g->present = 1;
    if (!strcmp(k, "map")) {
        if (strlen(v) >= sizeof g->map || !*v)
            return fail(c, "path too long or empty");
        strcpy(g->map, v);
        g->map_line = c->line;
        return 0;
    }
    if (!strcmp(k, "row")) {
        size_t n = strlen(v);
        if (g->nrows >= VIGIL_GRID_MAX_H)
            return fail(c, "more than %d rows (VIGIL_GRID_MAX_H)", VIGIL_GRID_MAX_H);
        if (n > VIGIL_GRID_MAX_W)
            return fail(c, "row of %zu cells, more than %d (VIGIL_GRID_MAX_W)", n,
                        VIGIL_GRID_MAX_W);
        if (g->nrows > 0 && (int)n != g->w)
            return fail(c, "row width %zu differs from %d", n, g->w);
        for (size_t i = 0; i < n; i++)
            if (!strchr(".@TG", v[i]))
                return fail(c, "cell '%c' is not one of . @ T G", v[i]);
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
    if (!strcmp(k, "algorithm")) {
        static const char *const m[] = { "nc", "lrta", "ec", "pg", "rw", "frontier" };
        int a;
        if (choice(c, v, m, 6, &a) != 0)
            return -1;
        strcpy(g->algorithm, m[a]);
        g->alg = a;
        return 0;
    }
    if (!strcmp(k, "D"))
        return numi(c, v, 1, VIGIL_GRID_MAX_D, &g->d);
    if (!strcmp(k, "cell")) {
        g->line_cell = c->line;
        return numf(c, v, 0.01, 1000, &g->cell);
    }
    if (!strcmp(k, "start")) {
        int p[2];
        if (ints(c, v, 2, 0, VIGIL_GRID_MAX_W > VIGIL_GRID_MAX_H ? VIGIL_GRID_MAX_W - 1
                                                                  : VIGIL_GRID_MAX_H - 1,
                 p) != 0)
            return -1;
        g->start_x = p[0];
        g->start_y = p[1];
        g->line_start = c->line;
        return 0;
    }
    return fail(c, "unknown key");
}

/* Everything of a scenario but the UAV slots beyond n_uav: each [uav] block
 * initialises its own slot, so the unused ones (most of the struct) are
 * neither cleared nor copied. */
static void copy_used(struct sim_scenario *dst, const struct sim_scenario *src)
{
    size_t a = offsetof(struct sim_scenario, uav);
    size_t b = offsetof(struct sim_scenario, n_uav);
    memcpy(dst, src, a);
    memcpy(dst->uav, src->uav, (size_t)src->n_uav * sizeof src->uav[0]);
    memcpy((char *)dst + b, (const char *)src + b, sizeof *dst - b);
}

static void defaults(struct sim_scenario *sc, const char *name)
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
    /* -- radio models: path-loss defaults (radio.h) -- */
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
    sc->gif = 1; /* -- [output] */
}

/* Read a whole regular file of at most cap - 1 bytes into buf
 * (NUL-terminated). Returns its length, -1 (errno) if it cannot be read,
 * -2 if too large, -3 if not a regular file (a FIFO or a device would block
 * or never end). */
static long read_file(const char *path, char *buf, size_t cap)
{
    struct stat st;
    if (stat(path, &st) != 0)
        return -1;
    if (!S_ISREG(st.st_mode))
        return -3;
    FILE *f = fopen(path, "rb");
    if (!f)
        return -1;
    size_t n = fread(buf, 1, cap - 1, f);
    int bad = ferror(f);
    int big = !bad && n == cap - 1 && fgetc(f) != EOF;
    int e = errno;
    fclose(f);
    if (bad) {
        errno = e ? e : EIO;
        return -1;
    }
    if (big)
        return -2;
    buf[n] = '\0';
    return (long)n;
}

/* The [grid] map file, through the one Moving AI loader (host_sim/mapload.c),
 * within the firmware's grid limits. */
static int load_map(struct pctx *c)
{
    struct sim_grid *g = &c->sc->grid;
    char path[600];
    const char *slash = strrchr(c->file, '/');
    if (g->map[0] == '/' || !slash)
        snprintf(path, sizeof path, "%s", g->map);
    else
        snprintf(path, sizeof path, "%.*s/%s", (int)(slash - c->file), c->file, g->map);
    c->line = g->map_line;
    c->sec = SEC_GRID;
    c->key = "map";
    char *buf = malloc(SIM_MAX_MAP_FILE);
    if (!buf)
        return fail(c, "out of memory");
    long n = read_file(path, buf, SIM_MAX_MAP_FILE);
    if (n == -1) {
        int e = errno;
        free(buf);
        return fail(c, "cannot read %s: %s", path, strerror(e));
    }
    if (n == -2 || n == -3) {
        free(buf);
        if (n == -3)
            return fail(c, "%s: not a regular file", path);
        return fail(c, "%s: larger than %d bytes", path, SIM_MAX_MAP_FILE - 1);
    }
    uint8_t blocked[VIGIL_GRID_MAX_CELLS];
    uint16_t w = 0, h = 0;
    char msg[160];
    int rc = mapload_parse(buf, (size_t)n, VIGIL_GRID_MAX_W, VIGIL_GRID_MAX_H, &w, &h,
                           blocked, msg, sizeof msg);
    free(buf);
    if (rc == VIGIL_ERR_LIMIT)
        return fail(c, "%s: %s (VIGIL_GRID_MAX_W x VIGIL_GRID_MAX_H = %d x %d)", path, msg,
                    VIGIL_GRID_MAX_W, VIGIL_GRID_MAX_H);
    if (rc != 0)
        return fail(c, "%s: %s", path, msg);
    for (int y = 0; y < h; y++) {
        for (int x = 0; x < w; x++)
            g->rows[y][x] = blocked[y * w + x] ? '@' : '.';
        g->rows[y][w] = '\0';
    }
    g->w = w;
    g->h = h;
    g->nrows = h;
    return 0;
}

/* ---- event timeline -------------------------------------------------------
 * Replays every UAV's events in the order the world applies them (tick,
 * then file order; the [uav] join key first in its tick) and refuses the
 * first impossible one. Sets absent0. */

enum { TL_ABSENT, TL_LIVE, TL_FAILED, TL_LEFT };

static int32_t ev_tick(const struct sim_scenario *sc, double at)
{
    return (int32_t)llround(at * 1000.0 / sc->tick_ms);
}

static int check_timeline(struct pctx *c)
{
    struct sim_scenario *sc = c->sc;
    int ord[SIM_MAX_EVENTS], n = 0;
    for (int i = 0; i < sc->n_ev; i++) {
        if (sc->ev[i].kind == SIM_EV_INTRUDER)
            continue;
        int32_t t = ev_tick(sc, sc->ev[i].at);
        int k = n++;
        while (k > 0 && ev_tick(sc, sc->ev[ord[k - 1]].at) > t) {
            ord[k] = ord[k - 1];
            k--;
        }
        ord[k] = i;
    }
    for (int i = 0; i < sc->n_uav; i++) {
        struct sim_uav *u = &sc->uav[i];
        u->absent0 = u->join > 0.0;
        if (u->absent0)
            continue;
        for (int k = 0; k < n; k++)
            if (sc->ev[ord[k]].uav == u->id) {
                u->absent0 = sc->ev[ord[k]].kind == SIM_EV_JOIN;
                break;
            }
    }
    for (int i = 0; i < sc->n_uav; i++) { /* [uav] join: the UAV's first */
        const struct sim_uav *u = &sc->uav[i];
        for (int k = 0; k < n && u->join > 0.0; k++) {
            const struct sim_event *e = &sc->ev[ord[k]];
            if (e->uav == u->id && e->kind == SIM_EV_JOIN &&
                ev_tick(sc, e->at) < ev_tick(sc, u->join)) {
                c->line = e->line;
                c->sec = SEC_EVENT;
                c->key = "kind";
                return fail(c, "join of UAV %d at %g s: before its first join (join = %g "
                            "at line %d)", u->id, e->at, u->join, u->line);
            }
        }
    }
    static const char *const kname[] = { "", "join", "fail", "leave", "speed" };
    for (int k = 0; k < n; k++) {
        const struct sim_event *e = &sc->ev[ord[k]];
        const struct sim_uav *u = &sc->uav[sim_scenario_slot(sc, e->uav)];
        /* the UAV's state just before e: replay its earlier events */
        int st = u->absent0 ? TL_ABSENT : TL_LIVE, prev = u->line;
        int uj = u->join > 0.0 ? 1 : 0; /* [uav] join still pending */
        for (int j = 0; j <= k; j++) {
            const struct sim_event *p = &sc->ev[ord[j]];
            if (uj && ev_tick(sc, u->join) <= ev_tick(sc, p->at)) {
                uj = 0;
                st = TL_LIVE;
                prev = u->line;
            }
            if (j == k)
                break;
            if (p->uav != u->id)
                continue;
            if (p->kind == SIM_EV_SPEED)
                continue;
            st = p->kind == SIM_EV_JOIN ? TL_LIVE : p->kind == SIM_EV_FAIL ? TL_FAILED
                                                                            : TL_LEFT;
            prev = p->line;
        }
        c->line = e->line;
        c->sec = SEC_EVENT;
        c->key = "kind";
        if (e->kind == SIM_EV_JOIN && st == TL_LIVE)
            return fail(c, "join of UAV %d at %g s: it is already flying (since line %d)",
                        e->uav, e->at, prev);
        if (e->kind != SIM_EV_JOIN && st != TL_LIVE)
            return fail(c, "%s of UAV %d at %g s: it is not flying (%s, line %d)",
                        kname[e->kind], e->uav, e->at,
                        st == TL_ABSENT ? "it has not joined yet"
                        : st == TL_FAILED ? "it failed" : "it left",
                        prev);
    }
    return 0;
}

/* Set the position of a message: section, key and line (the key's own
 * line when it was given, else the fallback, e.g. the section header). */
static void at(struct pctx *c, int sec, const char *key, int line, int fallback)
{
    c->sec = sec;
    c->key = key;
    c->line = line > 0 ? line : fallback > 0 ? fallback : 1;
}

/* The grid of a grid mission, as vigil_grid_init will see it: size within
 * the firmware limits, start cell inside and free, every free cell
 * reachable from it, the grid inside the area. */
static int check_grid(struct pctx *c)
{
    struct sim_scenario *sc = c->sc;
    struct sim_grid *g = &sc->grid;
    if (sc->mission != 2) {
        if (g->present) {
            at(c, SEC_GRID, "mission", g->line, g->line);
            c->key = NULL;
            return fail(c, "[grid] section in a patrol mission (set [world] mission = grid)");
        }
        return 0;
    }
    if (!g->present) {
        at(c, SEC_WORLD, "mission", 0, c->seen_once[SEC_WORLD]);
        return fail(c, "grid mission needs a [grid] section");
    }
    if (g->map[0] && g->nrows) {
        at(c, SEC_GRID, "map", g->map_line, g->line);
        return fail(c, "give either map or row lines, not both");
    }
    if (g->map[0] && load_map(c) != 0)
        return -1;
    if (poly_raster(c) != 0) /* polygon areas */
        return -1;
    at(c, SEC_GRID, "row", g->line_row, g->line);
    if (g->nrows < 1)
        return fail(c, "missing (give row lines or a map file)");
    at(c, SEC_GRID, "start", g->line_start, g->line);
    if (g->start_x >= g->w || g->start_y >= g->h)
        return fail(c, "start cell (%d, %d) is outside the %d x %d grid", g->start_x,
                    g->start_y, g->w, g->h);
    if (g->rows[g->start_y][g->start_x] != '.')
        return fail(c, "start cell (%d, %d) is blocked", g->start_x, g->start_y);
    /* breadth-first search over the 4-neighbourhood, as the firmware does */
    static const int dx[4] = { 1, -1, 0, 0 }, dy[4] = { 0, 0, 1, -1 };
    uint16_t queue[VIGIL_GRID_MAX_CELLS];
    uint8_t seen[VIGIL_GRID_MAX_CELLS];
    memset(seen, 0, sizeof seen);
    int head = 0, tail = 0;
    queue[tail++] = (uint16_t)(g->start_y * g->w + g->start_x);
    seen[queue[0]] = 1;
    while (head < tail) {
        int cell = queue[head++], x = cell % g->w, y = cell / g->w;
        for (int k = 0; k < 4; k++) {
            int nx = x + dx[k], ny = y + dy[k];
            if (nx < 0 || ny < 0 || nx >= g->w || ny >= g->h)
                continue;
            int nc = ny * g->w + nx;
            if (!seen[nc] && g->rows[ny][nx] == '.') {
                seen[nc] = 1;
                queue[tail++] = (uint16_t)nc;
            }
        }
    }
    for (int y = 0; y < g->h; y++)
        for (int x = 0; x < g->w; x++)
            if (g->rows[y][x] == '.' && !seen[y * g->w + x])
                return fail(c, "free cell (%d, %d) cannot be reached from the start cell "
                            "(%d, %d)", x, y, g->start_x, g->start_y);
    float ex = sc->area.x0 + (float)g->w * g->cell, ey = sc->area.y0 + (float)g->h * g->cell;
    if (ex > sc->area.x1 + 1e-3f || ey > sc->area.y1 + 1e-3f) {
        at(c, SEC_GRID, "cell", g->line_cell, g->line);
        return fail(c, "a %d x %d grid of %g m cells does not fit the area", g->w, g->h,
                    (double)g->cell);
    }
    for (int i = 0; i < sc->n_uav; i++)
        if (sc->uav[i].id > VIGIL_GRID_MAX_UAVS) {
            at(c, SEC_UAV, "id", sc->uav[i].line, sc->uav[i].line);
            return fail(c, "%d: a grid mission takes UAV ids 1..%d (VIGIL_GRID_MAX_UAVS)",
                        sc->uav[i].id, VIGIL_GRID_MAX_UAVS);
        }
    return 0;
}

static double gb(double bytes)
{
    return bytes / 1e9;
}

/* The area idleness grid (metrics.c): bounded, and with a free cell. */
static int check_idle(struct pctx *c)
{
    struct sim_scenario *sc = c->sc;
    /* the area idleness grid */
    double cell = sc->mission == 2 ? sc->grid.cell : sc->idle_cell;
    double gw = sc->mission == 2 ? sc->grid.w : ceil(((double)sc->area.x1 - sc->area.x0) / cell);
    double gh = sc->mission == 2 ? sc->grid.h : ceil(((double)sc->area.y1 - sc->area.y0) / cell);
    at(c, SEC_AREA, sc->line_idle ? "idle_cell" : "rect", sc->line_idle, sc->line_rect);
    if (gw * gh > (double)SIM_MAX_IDLE_CELLS)
        return fail(c, "%g m cells over the area make %.3g cells, more than %ld "
                    "(SIM_MAX_IDLE_CELLS)", cell, gw * gh, (long)SIM_MAX_IDLE_CELLS);
    if (sc->mission != 2) {
        int any = 0;
        for (long j = 0; j < (long)gh && !any; j++)
            for (long i = 0; i < (long)gw && !any; i++) {
                float x = sc->area.x0 + ((float)i + 0.5f) * sc->idle_cell;
                float y = sc->area.y0 + ((float)j + 0.5f) * sc->idle_cell;
                int free_ = x <= sc->area.x1 && y <= sc->area.y1;
                for (int k = 0; k < sc->n_obst && free_; k++) {
                    const struct sim_rect *o = &sc->obst[k];
                    if (x > o->x0 && x < o->x1 && y > o->y0 && y < o->y1)
                        free_ = 0;
                }
                any = free_;
            }
        if (!any)
            return fail(c, "no cell centre of the idleness grid is free of obstacles");
    }
    return 0;
}

/* -- radio models: what the keys mean together -- */
static int check_radio(struct pctx *c)
{
    const struct sim_radio *r = &c->sc->radio;
    int sec = c->seen_once[SEC_RADIO];
    if (r->model == 0 && r->line_pl) {
        at(c, SEC_RADIO, r->key_pl, r->line_pl, sec);
        return fail(c, "needs model = pathloss");
    }
    if (r->line_wall && !(r->model == 1 && r->occlusion)) {
        at(c, SEC_RADIO, "wall_loss", r->line_wall, sec);
        return fail(c, "needs model = pathloss and occlusion = 1");
    }
    if (r->bitrate > 0.0) {
        double ms = RADIO_FRAME_MAX * 8.0 / r->bitrate * 1000.0;
        at(c, SEC_RADIO, "bitrate", r->line_bitrate, sec);
        if (ms > c->sc->tick_ms)
            return fail(c, "a %d-byte frame takes %.1f ms, longer than the %d ms tick",
                        RADIO_FRAME_MAX, ms, c->sc->tick_ms);
    } else if (r->csma) {
        at(c, SEC_RADIO, "csma", r->line_csma, sec);
        return fail(c, "needs bitrate > 0 (carrier sense needs airtime)");
    }
    return 0;
}

/* Whatever the core, the planner and the harness's own storage would refuse
 * at run time, refused here with its line. */
static int check_values(struct pctx *c)
{
    struct sim_scenario *sc = c->sc;
    /* the clock: a whole number of ticks, 1 .. 2^31 - 1 of them */
    double ticks = sc->duration * 1000.0 / sc->tick_ms;
    at(c, SEC_WORLD, "duration", sc->line_duration, c->seen_once[SEC_WORLD]);
    if (ticks > 2147483647.0)
        return fail(c, "%g s at tick %d ms is %.3g ticks, more than 2^31 - 1", sc->duration,
                    sc->tick_ms, ticks);
    double st = sc->sample * 1000.0 / sc->tick_ms;
    at(c, SEC_WORLD, "sample", sc->line_sample, c->seen_once[SEC_WORLD]);
    if (st < 1.0 - 1e-9 || fabs(st - floor(st + 0.5)) > 1e-6 * st)
        return fail(c, "%g s is not a whole number of ticks (tick_ms = %d)", sc->sample,
                    sc->tick_ms);
    /* the camera: a footprint needs z <= a_max (vigil_plan_radius) */
    if (sc->z > sc->a_max) {
        at(c, SEC_AREA, "z", sc->line_z, c->seen_once[SEC_AREA]);
        return fail(c, "%g m is above a_max (%g m): the footprint would be empty",
                    (double)sc->z, (double)sc->a_max);
    }
#if SIM_MAX_UAV > VIGIL_TEAM_MAX
    if (sc->n_uav > VIGIL_TEAM_MAX) {
        at(c, SEC_UAV, NULL, sc->uav[VIGIL_TEAM_MAX].line, 1);
        return fail(c, "[uav] block %d: more UAVs than the core's team size "
                    "VIGIL_TEAM_MAX (%d)", VIGIL_TEAM_MAX + 1, VIGIL_TEAM_MAX);
    }
#endif
    for (int i = 0; i < sc->n_uav; i++) {
        const struct sim_uav *u = &sc->uav[i];
        if (u->z > sc->a_max) {
            at(c, SEC_UAV, "z", u->line_z, u->line);
            return fail(c, "%g m is above [area] a_max (%g m): the footprint would be empty",
                        (double)u->z, (double)sc->a_max);
        }
        if (u->respond && sc->mission == 2) { /* responders patrol (vigil/agent.h) */
            at(c, SEC_UAV, "respond", u->line_respond, u->line);
            return fail(c, "responders patrol: a grid search mission cannot respond");
        }
        if (u->line_join && u->join >= sc->duration) {
            at(c, SEC_UAV, "join", u->line_join, u->line);
            return fail(c, "%g s is not before the end of the run (%g s)", u->join,
                        sc->duration);
        }
        if (u->has_xy && sc->mission != 2 &&
            !(u->x >= sc->area.x0 && u->x <= sc->area.x1 && u->y >= sc->area.y0 &&
              u->y <= sc->area.y1)) {
            at(c, SEC_UAV, "start", u->line_start, u->line);
            return fail(c, "(%g, %g) is outside the area [%g, %g] x [%g, %g]", (double)u->x,
                        (double)u->y, (double)sc->area.x0, (double)sc->area.x1,
                        (double)sc->area.y0, (double)sc->area.y1);
        }
    }
    /* the path: planned (or given) as the world will, then every UAV on it */
    struct vigil_path *path = malloc(sizeof *path);
    if (!path)
        return fail(c, "out of memory");
    float q;
    char why[160];
    int rc = sim_scenario_path(sc, path, &q, why, sizeof why);
    if (rc != 0) {
        free(path);
        if (sc->path_src == SIM_PATH_INLINE) {
            at(c, SEC_AREA, "point", sc->line_point, sc->line_rect);
            return fail(c, "the inline path is refused: %s", why);
        }
        at(c, SEC_AREA, sc->n_apoly ? "area_poly" : "rect", sc->line_rect, sc->line_rect);
        return fail(c, "the planner refused the area: %s", why);
    }
    float L = vigil_path_length(path);
    if (sc->mission != 2) {
        if (L > SIM_MAX_PATH_M) {
            free(path);
            at(c, SEC_AREA, sc->path_src == SIM_PATH_INLINE ? "point"
                            : sc->n_apoly ? "area_poly" : "rect", /* polygon areas */
               sc->path_src == SIM_PATH_INLINE ? sc->line_point : sc->line_rect,
               sc->line_rect);
            return fail(c, "the path is %g m long, more than %g m (SIM_MAX_PATH_M)",
                        (double)L, SIM_MAX_PATH_M);
        }
        for (int i = 0; i < sc->n_uav; i++) {
            const struct sim_uav *u = &sc->uav[i];
            if (u->s > L) {
                free(path);
                at(c, SEC_UAV, "s", u->line_s, u->line);
                return fail(c, "%g m is beyond the end of the path (L = %g m)", (double)u->s,
                            (double)L);
            }
        }
    }
    if (check_idle(c) != 0) {
        free(path);
        return -1;
    }
    /* what the run would hold in memory and write */
    struct sim_estimate e;
    sim_scenario_estimate(sc, path, 0.0, 1, &e);
    free(path);
    double files = e.tracks + e.idle;
    if (e.ram > SIM_MAX_SAMPLE_BYTES || files > SIM_MAX_OUTPUT_BYTES) {
        at(c, SEC_WORLD, "sample", sc->line_sample, sc->line_duration);
        if (c->line == 0)
            c->line = c->seen_once[SEC_WORLD];
        return fail(c, "%.3g samples would take about %.3g GB of memory (limit %g GB, "
                    "SIM_MAX_SAMPLE_BYTES) and write about %.3g GB of tracks.csv and "
                    "idleness.csv (limit %g GB, SIM_MAX_OUTPUT_BYTES): raise sample or "
                    "shorten the run", e.samples, gb(e.ram), gb(SIM_MAX_SAMPLE_BYTES),
                    gb(files), gb(SIM_MAX_OUTPUT_BYTES));
    }
    return 0;
}

int sim_scenario_path(const struct sim_scenario *sc, struct vigil_path *path, float *q,
                      char *why, size_t whycap)
{
    *q = 1.0f;
    snprintf(why, whycap, "ok");
    if (sc->mission == 2) { /* grid search: no path */
        vigil_path_clear(path);
        return 0;
    }
    if (sc->path_src == SIM_PATH_INLINE) {
        struct vigil_pt pts[SIM_MAX_POINTS];
        for (int i = 0; i < sc->n_pts; i++)
            pts[i] = (struct vigil_pt){ sc->pts[i][0], sc->pts[i][1] };
        int rc = vigil_path_init(path, pts, (uint16_t)sc->n_pts);
        if (rc != 0)
            snprintf(why, whycap, "%s", rc == VIGIL_ERR_INVAL ? "the path has zero length"
                                                              : vigil_strerror(rc));
        return rc;
    }
    if (sim_scenario_is_poly(sc)) /* polygon areas */
        return sim_poly_path(sc, path, q, why, whycap);
    struct vigil_plan_ws *ws = malloc(sizeof *ws);
    if (!ws) {
        snprintf(why, whycap, "out of memory");
        return VIGIL_ERR_LIMIT;
    }
    struct vigil_rect ob[SIM_MAX_OBST];
    for (int i = 0; i < sc->n_obst; i++)
        ob[i] = (struct vigil_rect){ sc->obst[i].x0, sc->obst[i].y0, sc->obst[i].x1,
                                     sc->obst[i].y1 };
    struct vigil_plan_cfg pc = {
        .area = { sc->area.x0, sc->area.y0, sc->area.x1, sc->area.y1 },
        .obst = ob,
        .n_obst = (uint16_t)sc->n_obst,
        .z = sc->z,
        .theta = sc->theta,
        .a_max = sc->a_max,
        .method = (uint8_t)(sc->plan_method ? VIGIL_PLAN_MERGED : VIGIL_PLAN_PAPER),
        .mode = (uint8_t)(sc->path_src == SIM_PATH_PERIMETER ? VIGIL_PLAN_PERIMETER
                                                             : VIGIL_PLAN_AREA),
        .overlap = sc->overlap,     /* -- plan: [area] overlap, clearance */
        .clearance = sc->clearance,
    };
    struct vigil_plan_stats st;
    int rc = vigil_plan(&pc, ws, path, &st);
    if (rc != 0)
        snprintf(why, whycap, "%s (%s)", vigil_strerror(rc), vigil_plan_why(ws));
    else
        *q = st.q;
    free(ws);
    return rc;
}

void sim_scenario_estimate(const struct sim_scenario *sc, const struct vigil_path *path,
                           double duration, int with_log, struct sim_estimate *e)
{
    double dur = duration > 0 ? duration : sc->duration;
    double ticks = floor(dur * 1000.0 / sc->tick_ms + 0.5);
    double st = floor(sc->sample * 1000.0 / sc->tick_ms + 0.5);
    if (st < 1.0)
        st = 1.0;
    double n = (double)sc->n_uav, sumv = 0.0;
    for (int i = 0; i < sc->n_uav; i++)
        sumv += sc->uav[i].vmax;
    memset(e, 0, sizeof *e);
    e->samples = floor(ticks / st);
    e->ram = e->samples * SIM_SAMPLE_BYTES;
    e->tracks = e->samples * n * SIM_TRACK_BYTES;
    /* idleness.csv: one line per node passed, nodes every c(z) >= 0.1 m */
    double cz = vigil_plan_radius(sc->z, sc->theta, sc->a_max);
    if (sc->mission != 2 && vigil_path_length(path) > 0.0f)
        e->idle = dur * sumv / (cz > 0.1 ? cz : 0.1) * SIM_IDLE_BYTES;
    if (with_log) {
        /* one pose per UAV and sample, at most a beacon and an info frame
         * per period and UAV */
        double fps = 1000.0 / sc->beacon_ms + 1000.0 / sc->info_ms;
        e->log = e->samples * n * SIM_LOG_POSE_BYTES + dur * n * fps * SIM_LOG_FRAME_BYTES;
    }
}

/* -- sweep: [team], a generated team ------------------------------------
 * [team] n = N, vmin, vmax, speeds = even | random, spread = even | random
 * stands for N [uav] blocks with ids 1 .. N at the scenario's z:
 *   speeds even:   v_i = vmin + (vmax - vmin) i / (N - 1), i = 0 .. N - 1
 *                  (v_0 = vmin when N = 1), so sum v = N (vmin + vmax) / 2;
 *   speeds random: v_i uniform on [vmin, vmax];
 *   spread even:   s_i = i L / N along the path of length L;
 *   spread random: s_i uniform on [0, L).
 * Random draws come from PCG32 seeded with the scenario seed (stream
 * "team"), so --seed gives another team and the same seed the same one. */
static int kv_team(struct pctx *c, const char *k, const char *v)
{
    struct sim_team *t = &c->sc->team;
    if (!t->present) {
        t->present = 1;
        t->line = c->line;
        t->vmin = 0.25f;
        t->vmax = 0.5f;
    }
    static const char *const m[] = { "even", "random" };
    if (!strcmp(k, "n"))
        return numi(c, v, 1, SIM_MAX_UAV, &t->n);
    if (!strcmp(k, "vmin"))
        return numf(c, v, 0.001, 100, &t->vmin);
    if (!strcmp(k, "vmax"))
        return numf(c, v, 0.001, 100, &t->vmax);
    if (!strcmp(k, "speeds"))
        return choice(c, v, m, 2, &t->speeds);
    if (!strcmp(k, "spread"))
        return choice(c, v, m, 2, &t->spread);
    return fail(c, "unknown key");
}

static int team_expand(struct pctx *c)
{
    struct sim_scenario *sc = c->sc;
    struct sim_team *t = &sc->team;
    if (!t->present)
        return 0;
    at(c, SEC_TEAM, "n", t->line, t->line);
    c->line = t->line; /* negative for a --set: set_msg names the option */
    if (sc->n_uav > 0)
        return fail(c, "[team] and [uav] blocks exclude each other (first [uav] at line %d)",
                    sc->uav[0].line);
    if (t->n < 1)
        return fail(c, "missing (the number of UAVs of the team)");
    if (t->vmax < t->vmin) {
        c->key = "vmax";
        return fail(c, "%g m/s is below vmin (%g m/s)", (double)t->vmax, (double)t->vmin);
    }
    /* The speeds first (the same draws, in the same order, as one pass):
     * a polygon plan's time cost uses the UAVs' mean speed (sim_poly_path),
     * so the path the team spreads along must be planned with the team. */
    struct vigil_rng rng;
    vigil_rng_seed(&rng, sc->seed, 0x7465616dULL); /* "team" */
    for (int i = 0; i < t->n; i++) {
        float f = t->n > 1 ? (float)i / (float)(t->n - 1) : 0.0f;
        if (t->speeds == 1)
            f = vigil_rng_unit(&rng);
        float u = t->spread == 1 ? vigil_rng_unit(&rng) : 0.0f;
        sc->uav[i] = (struct sim_uav){ .id = i + 1, .vmax = t->vmin + (t->vmax - t->vmin) * f,
                                       .s = u, .line = t->line };
    }
    sc->n_uav = t->n;
    float L = 0.0f;
    if (sc->mission != 2) {
        struct vigil_path *path = malloc(sizeof *path);
        if (!path)
            return fail(c, "out of memory");
        float q;
        char why[160];
        int rc = sim_scenario_path(sc, path, &q, why, sizeof why);
        L = rc == 0 ? vigil_path_length(path) : 0.0f;
        free(path);
        if (rc != 0) {
            at(c, SEC_AREA, sc->path_src == SIM_PATH_INLINE ? "point"
                            : sc->n_apoly ? "area_poly" : "rect", /* polygon areas */
               sc->path_src == SIM_PATH_INLINE ? sc->line_point : sc->line_rect,
               sc->line_rect);
            return fail(c, "no path for the [team] to spread along: %s", why);
        }
    }
    for (int i = 0; i < t->n; i++) /* even: s_i = i L / n; random: u L */
        sc->uav[i].s = sc->mission == 2 ? -1.0f
                     : t->spread == 1 ? sc->uav[i].s * L : (float)i * L / (float)t->n;
    return 0;
}
/* -- end sweep */

/* Cross-field checks, reported at the line of the block at fault. */
static int finish(struct pctx *c)
{
    struct sim_scenario *sc = c->sc;
    c->key = NULL;
    c->sec = SEC_NONE;
    if (c->line < 1) /* an empty file: its errors are on line 1 */
        c->line = 1;
    if (!(sc->area.x1 > sc->area.x0)) {
        c->sec = SEC_AREA;
        c->key = "rect";
        return fail(c, "missing (the area is required)");
    }
    if (sc->path_src == SIM_PATH_INLINE && sc->n_pts < 2) {
        c->sec = SEC_AREA;
        c->key = "point";
        return fail(c, "path = inline needs at least 2 points");
    }
    if (team_expand(c) != 0) /* -- sweep */
        return -1;
    if (sc->n_uav == 0) {
        return fail(c, "no [uav] block: at least one UAV is required");
    }
    for (int i = 0; i < sc->n_uav; i++) {
        struct sim_uav *u = &sc->uav[i];
        c->line = u->line;
        c->sec = SEC_UAV;
        if (u->id == 0) {
            c->key = "id";
            return fail(c, "missing");
        }
        if (u->vmax <= 0.0f) {
            c->key = "vmax";
            return fail(c, "missing");
        }
        if (u->z <= 0.0f)
            u->z = sc->z;
        for (int j = 0; j < i; j++)
            if (sc->uav[j].id == u->id) {
                c->key = "id";
                return fail(c, "UAV %d defined twice (first at line %d)", u->id,
                            sc->uav[j].line);
            }
    }
    for (int i = 0; i < sc->n_ev; i++) {
        struct sim_event *e = &sc->ev[i];
        c->line = e->line;
        c->sec = SEC_EVENT;
        if (e->kind == 0) {
            c->key = "kind";
            return fail(c, "missing");
        }
        if (e->at >= sc->duration) {
            c->key = "at";
            return fail(c, "%g s is not before the end of the run (%g s)", e->at,
                        sc->duration);
        }
        if (e->kind == SIM_EV_INTRUDER) {
            if (e->intruder == 0) {
                c->key = "id";
                return fail(c, "missing intruder id");
            }
        } else {
            c->key = "uav";
            if (e->uav == 0)
                return fail(c, "missing");
            if (sim_scenario_slot(sc, e->uav) < 0)
                return fail(c, "no UAV with id %d", e->uav);
        }
        if (e->kind == SIM_EV_SPEED && e->speed <= 0.0f) {
            c->key = "speed";
            return fail(c, "missing");
        }
    }
    if (check_timeline(c) != 0 || check_grid(c) != 0 || check_values(c) != 0 ||
        check_radio(c) != 0)
        return -1;
    return 0;
}

static int parse_text(struct pctx *pc, const char *text, size_t len);

int sim_scenario_parse(struct sim_scenario *out, const char *name,
                       const char *text, size_t len, char *err, size_t errcap)
{
    struct pctx c = { .file = name, .err = err, .errcap = errcap };
    struct sim_scenario *sc = malloc(sizeof *sc);
    if (!sc)
        return fail(&c, "out of memory");
    c.sc = sc;
    int rc = parse_text(&c, text, len);
    if (rc == 0)
        rc = finish(&c);
    if (rc == 0)
        copy_used(out, sc);
    free(sc);
    return rc;
}

static int parse_text(struct pctx *pc, const char *text, size_t len)
{
    struct pctx c = *pc;
    struct sim_scenario *sc = c.sc;
    defaults(sc, c.file);
    size_t pos = 0;
    /* a UTF-8 byte order mark is not part of the first line */
    if (len >= 3 && memcmp(text, "\xEF\xBB\xBF", 3) == 0)
        pos = 3;
    while (pos < len) {
        size_t end = pos, cut = (size_t)-1;
        c.line++;
        c.key = NULL;
        for (; end < len && text[end] != '\n'; end++) {
            unsigned char ch = (unsigned char)text[end];
            if (ch == '\0')
                return fail(&c, "NUL byte at column %zu", end - pos + 1);
            if ((ch < 0x20 && ch != '\t' && ch != '\r') || ch == 0x7f)
                return fail(&c, "control character 0x%02x at column %zu", ch, end - pos + 1);
            if ((ch == ';' || ch == '#') && cut == (size_t)-1)
                cut = end;
        }
        size_t n = (cut == (size_t)-1 ? end : cut) - pos;
        char line[SIM_MAX_LINE + 1];
        if (n > SIM_MAX_LINE)
            return fail(&c, "line longer than %d characters (comments excluded)",
                        SIM_MAX_LINE);
        memcpy(line, text + pos, n);
        line[n] = '\0';
        pos = end + 1;
        char *s = trim(line);
        if (*s == '\0')
            continue;
        if (*s == '[') {
            char *e = strchr(s, ']');
            if (!e || e[1] != '\0')
                return fail(&c, "malformed section header '%s'", s);
            *e = '\0';
            int sec = SEC_NONE;
            for (int i = 1; i < (int)(sizeof sec_names / sizeof sec_names[0]); i++)
                if (!strcmp(s + 1, sec_names[i]))
                    sec = i;
            if (sec == SEC_NONE)
                return fail(&c, "unknown section [%s]", s + 1);
            if (sec == SEC_GRID)
                sc->grid.line = c.line;
            if (sec == SEC_UAV) {
                if (sc->n_uav >= SIM_MAX_UAV)
                    return fail(&c, "more than %d [uav] blocks", SIM_MAX_UAV);
                sc->uav[sc->n_uav] = (struct sim_uav){ .s = -1.0f, .line = c.line };
                sc->n_uav++;
            } else if (sec == SEC_EVENT) {
                if (sc->n_ev >= SIM_MAX_EVENTS)
                    return fail(&c, "more than %d [event] blocks", SIM_MAX_EVENTS);
                sc->ev[sc->n_ev] = (struct sim_event){ .line = c.line };
                sc->n_ev++;
            } else {
                if (c.seen_once[sec])
                    return fail(&c, "section [%s] appears twice (first at line %d)",
                                sec_names[sec], c.seen_once[sec]);
                c.seen_once[sec] = c.line;
            }
            c.sec = sec;
            continue;
        }
        char *eq = strchr(s, '=');
        if (!eq)
            return fail(&c, "expected 'key = value' or '[section]', got '%s'", s);
        *eq = '\0';
        char *k = trim(s), *v = trim(eq + 1);
        c.key = k;
        if (c.sec == SEC_NONE)
            return fail(&c, "key outside any section");
        if (*v == '\0')
            return fail(&c, "empty value");
        int rc;
        switch (c.sec) {
        case SEC_WORLD: rc = kv_world(&c, k, v); break;
        case SEC_AREA: rc = kv_area(&c, k, v); break;
        case SEC_AGENT: rc = kv_agent(&c, k, v); break;
        case SEC_RADIO: rc = kv_radio(&c, k, v); break;
        case SEC_METRICS: rc = kv_metrics(&c, k, v); break;
        case SEC_UAV: rc = kv_uav(&c, k, v); break;
        case SEC_EVENT: rc = kv_event(&c, k, v); break;
        case SEC_OUTPUT: rc = kv_output(&c, k, v); break; /* -- [output] */
        case SEC_TEAM: rc = kv_team(&c, k, v); break; /* -- sweep */
        default: rc = kv_grid(&c, k, v); break;
        }
        if (rc != 0)
            return -1;
    }
    *pc = c;
    return 0;
}

int sim_scenario_load(struct sim_scenario *sc, const char *path, char *err,
                      size_t errcap)
{
    char *buf = malloc(SIM_MAX_FILE);
    if (!buf) {
        snprintf(err, errcap, "%s: out of memory", path);
        return -1;
    }
    long n = read_file(path, buf, SIM_MAX_FILE);
    int rc = -1;
    if (n == -1)
        snprintf(err, errcap, "%s: cannot read: %s", path, strerror(errno));
    else if (n == -2)
        snprintf(err, errcap, "%s: larger than %d bytes", path, SIM_MAX_FILE - 1);
    else if (n == -3)
        snprintf(err, errcap, "%s: not a regular file", path);
    else
        rc = sim_scenario_parse(sc, path, buf, (size_t)n, err, errcap);
    free(buf);
    return rc;
}

int sim_scenario_slot(const struct sim_scenario *sc, int id)
{
    for (int i = 0; i < sc->n_uav; i++)
        if (sc->uav[i].id == id)
            return i;
    return -1;
}

/* -- sweep: command-line overrides (scenario.h) --------------------------
 * Each "section.key=value" goes through the section's own key parser, as a
 * line of the file would, after the file. An override's messages carry the
 * line number -(k + 1); sim_scenario_load_set rewrites "FILE:-K: " into
 * "FILE: --set ARG: ". */
static void set_msg(const char *file, const char *const *sets, int nsets, char *err,
                    size_t errcap)
{
    size_t fl = strlen(file);
    if (strncmp(err, file, fl) != 0 || err[fl] != ':' || err[fl + 1] != '-')
        return;
    char *end;
    long k = strtol(err + fl + 2, &end, 10);
    if (k < 1 || k > nsets || strncmp(end, ": ", 2) != 0)
        return;
    char rest[SIM_ERR_LEN];
    snprintf(rest, sizeof rest, "%s", end + 2);
    snprintf(err, errcap, "%s: --set %s: %s", file, sets[k - 1], rest);
}

static int apply_set(struct pctx *c, int k, const char *arg)
{
    char buf[SIM_MAX_LINE + 1];
    c->line = -(k + 1);
    c->key = NULL;
    c->sec = SEC_NONE;
    if (strlen(arg) > SIM_MAX_LINE)
        return fail(c, "longer than %d characters", SIM_MAX_LINE);
    strcpy(buf, arg);
    char *eq = strchr(buf, '=');
    char *dot = strchr(buf, '.');
    if (!eq || !dot || dot > eq)
        return fail(c, "expected section.key=value");
    *eq = '\0';
    *dot = '\0';
    char *key = trim(dot + 1), *v = trim(eq + 1), *secname = trim(buf);
    int sec = SEC_NONE;
    for (int i = 1; i < (int)(sizeof sec_names / sizeof sec_names[0]); i++)
        if (!strcmp(secname, sec_names[i]))
            sec = i;
    if (sec == SEC_NONE || sec == SEC_EVENT)
        return fail(c, "unknown section '%s' (world, area, agent, radio, metrics, grid, "
                    "team, uav.ID)", secname);
    if (sec == SEC_UAV) {
        char *dot2 = strchr(key, '.'), *end;
        if (!dot2)
            return fail(c, "expected uav.ID.key=value");
        *dot2 = '\0';
        errno = 0;
        long id = strtol(key, &end, 10);
        int slot = (errno || *end || end == key) ? -1 : sim_scenario_slot(c->sc, (int)id);
        if (slot < 0)
            return fail(c, "no [uav] block with id '%s'", key);
        /* kv_uav edits the last block: bring this one there and back */
        struct sim_uav tmp = c->sc->uav[c->sc->n_uav - 1];
        c->sc->uav[c->sc->n_uav - 1] = c->sc->uav[slot];
        c->sc->uav[slot] = tmp;
        c->sec = SEC_UAV;
        c->key = key = trim(dot2 + 1);
        int rc = *v ? kv_uav(c, key, v) : fail(c, "empty value");
        tmp = c->sc->uav[c->sc->n_uav - 1];
        c->sc->uav[c->sc->n_uav - 1] = c->sc->uav[slot];
        c->sc->uav[slot] = tmp;
        return rc;
    }
    c->sec = sec;
    c->key = key;
    if (*v == '\0')
        return fail(c, "empty value");
    switch (sec) {
    case SEC_WORLD: return kv_world(c, key, v);
    case SEC_AREA: return kv_area(c, key, v);
    case SEC_AGENT: return kv_agent(c, key, v);
    case SEC_RADIO: return kv_radio(c, key, v);
    case SEC_METRICS: return kv_metrics(c, key, v);
    case SEC_TEAM: return kv_team(c, key, v);
    case SEC_OUTPUT: return kv_output(c, key, v);
    default: return kv_grid(c, key, v);
    }
}

int sim_scenario_load_set(struct sim_scenario *out, const char *path,
                          const char *const *sets, int nsets, char *err, size_t errcap)
{
    if (nsets == 0)
        return sim_scenario_load(out, path, err, errcap);
    char *buf = malloc(SIM_MAX_FILE);
    struct sim_scenario *sc = malloc(sizeof *sc);
    struct pctx c = { .file = path, .err = err, .errcap = errcap, .sc = sc };
    int rc = -1;
    long n = buf ? read_file(path, buf, SIM_MAX_FILE) : -1;
    if (!buf || !sc)
        snprintf(err, errcap, "%s: out of memory", path);
    else if (n == -1)
        snprintf(err, errcap, "%s: cannot read: %s", path, strerror(errno));
    else if (n == -2)
        snprintf(err, errcap, "%s: larger than %d bytes", path, SIM_MAX_FILE - 1);
    else if (n == -3)
        snprintf(err, errcap, "%s: not a regular file", path);
    else if (parse_text(&c, buf, (size_t)n) == 0) {
        int last = c.line;
        rc = 0;
        for (int k = 0; k < nsets && rc == 0; k++)
            rc = apply_set(&c, k, sets[k]);
        if (rc == 0) {
            c.line = last;
            c.key = NULL;
            rc = finish(&c);
        }
        if (rc == 0)
            copy_used(out, sc);
        else
            set_msg(path, sets, nsets, err, errcap);
    }
    free(sc);
    free(buf);
    return rc;
}
/* -- end sweep */
