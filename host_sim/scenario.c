/* host_sim/scenario.c - INI scenario parser; see scenario.h. */
#include "scenario.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { SEC_NONE, SEC_WORLD, SEC_AREA, SEC_AGENT, SEC_RADIO, SEC_METRICS,
       SEC_UAV, SEC_EVENT, SEC_GRID };

static const char *const sec_names[] = { "", "world", "area", "agent", "radio",
                                         "metrics", "uav", "event", "grid" };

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
            if (errno || *end != '\0' || end == buf)
                return -1;
        }
        const char *rest = pi + 2;
        if (*rest == '/') {
            errno = 0;
            d = strtod(rest + 1, &end);
            if (errno || *end != '\0' || end == rest + 1 || d == 0.0)
                return -1;
        } else if (*rest != '\0') {
            return -1;
        }
        *out = k * 3.14159265358979323846 / d;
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

/* Up to n numbers separated by spaces or commas; exactly n required. */
static int nums(struct pctx *c, const char *v, int n, float *out)
{
    char buf[256];
    if (strlen(v) >= sizeof buf)
        return fail(c, "value too long");
    strcpy(buf, v);
    int k = 0;
    char *save = NULL;
    for (char *t = strtok_r(buf, " ,\t", &save); t; t = strtok_r(NULL, " ,\t", &save)) {
        double x;
        if (k >= n)
            return fail(c, "expected %d numbers, got more", n);
        if (parse_num(t, &x) != 0)
            return fail(c, "'%s' is not a number", t);
        out[k++] = (float)x;
    }
    if (k != n)
        return fail(c, "expected %d numbers, got %d", n, k);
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
    if (!strcmp(k, "duration"))
        return num(c, v, 0.1, 1e7, &sc->duration);
    if (!strcmp(k, "tick_ms"))
        return numi(c, v, 1, 10000, &sc->tick_ms);
    if (!strcmp(k, "sample"))
        return num(c, v, 0.01, 1e5, &sc->sample);
    if (!strcmp(k, "baseline"))
        return numi(c, v, 0, 1, &sc->baseline);
    if (!strcmp(k, "mission")) {
        static const char *const m[] = { "none", "patrol", "grid" };
        return choice(c, v, m, 3, &sc->mission);
    }
    return fail(c, "unknown key");
}

static int kv_area(struct pctx *c, const char *k, const char *v)
{
    struct sim_scenario *sc = c->sc;
    if (!strcmp(k, "rect")) {
        float r[4];
        if (nums(c, v, 4, r) != 0)
            return -1;
        if (!(r[2] > r[0] && r[3] > r[1]))
            return fail(c, "need x0 < x1 and y0 < y1");
        sc->area = (struct sim_rect){ r[0], r[1], r[2], r[3] };
        return 0;
    }
    if (!strcmp(k, "obstacle")) {
        float r[4];
        if (sc->n_obst >= SIM_MAX_OBST)
            return fail(c, "more than %d obstacles", SIM_MAX_OBST);
        if (nums(c, v, 4, r) != 0)
            return -1;
        if (!(r[2] > r[0] && r[3] > r[1]))
            return fail(c, "need x0 < x1 and y0 < y1");
        sc->obst[sc->n_obst++] = (struct sim_rect){ r[0], r[1], r[2], r[3] };
        return 0;
    }
    if (!strcmp(k, "z"))
        return numf(c, v, 0.01, 1e4, &sc->z);
    if (!strcmp(k, "theta"))
        return numf(c, v, 1e-4, 1.5707, &sc->theta);
    if (!strcmp(k, "a_max"))
        return numf(c, v, 0.01, 1e4, &sc->a_max);
    if (!strcmp(k, "idle_cell"))
        return numf(c, v, 0.05, 100, &sc->idle_cell);
    if (!strcmp(k, "path")) {
        static const char *const m[] = { "plan", "perimeter", "inline" };
        return choice(c, v, m, 3, &sc->path_src);
    }
    if (!strcmp(k, "method")) {
        static const char *const m[] = { "paper", "merged" };
        return choice(c, v, m, 2, &sc->plan_method);
    }
    if (!strcmp(k, "point")) {
        if (sc->n_pts >= SIM_MAX_POINTS)
            return fail(c, "more than %d points", SIM_MAX_POINTS);
        if (nums(c, v, 2, sc->pts[sc->n_pts]) != 0)
            return -1;
        sc->n_pts++;
        return 0;
    }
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
        return 0;
    }
    if (!strcmp(k, "s"))
        return numf(c, v, 0, 1e7, &u->s);
    if (!strcmp(k, "z"))
        return numf(c, v, 0.01, 1e4, &u->z);
    if (!strcmp(k, "join"))
        return num(c, v, 0, 1e7, &u->join);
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
        if (g->nrows >= 64)
            return fail(c, "more than 64 rows");
        if (n < 2 || n > 64)
            return fail(c, "row width must be 2..64");
        if (g->nrows > 0 && (int)n != g->w)
            return fail(c, "row width %zu differs from %d", n, g->w);
        for (size_t i = 0; i < n; i++)
            if (!strchr(".@TG", v[i]))
                return fail(c, "cell '%c' is not one of . @ T G", v[i]);
        for (size_t i = 0; i < n; i++)
            g->rows[g->nrows][i] = strchr(".G", v[i]) ? '.' : '@';
        g->rows[g->nrows][n] = '\0';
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
        return numi(c, v, 1, 1000, &g->d);
    if (!strcmp(k, "cell"))
        return numf(c, v, 0.01, 1000, &g->cell);
    if (!strcmp(k, "start")) {
        float p[2];
        if (nums(c, v, 2, p) != 0)
            return -1;
        if (p[0] != floorf(p[0]) || p[1] != floorf(p[1]) || p[0] < 0 || p[1] < 0)
            return fail(c, "start cell must be two non-negative integers");
        g->start_x = (int)p[0];
        g->start_y = (int)p[1];
        return 0;
    }
    return fail(c, "unknown key");
}

static void defaults(struct sim_scenario *sc, const char *name)
{
    memset(sc, 0, sizeof *sc);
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
    sc->converge_eps = 0.25f; /* of the expected segment L / N */
    sc->converge_hold = 60.0f;
    sc->grid.d = 1;
    sc->grid.cell = 1.0f;
    strcpy(sc->grid.algorithm, "nc");
}

/* Moving AI map: "type octile", "height H", "width W", "map", H rows;
 * '.', 'G', 'S' passable, '@', 'O', 'T', 'W' blocked. */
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
    FILE *f = fopen(path, "r");
    if (!f)
        return fail(c, "cannot open %s: %s", path, strerror(errno));
    char line[256];
    int w = -1, h = -1, in_map = 0, row = 0, rc = 0;
    int ln = 0;
    while (fgets(line, sizeof line, f)) {
        ln++;
        char *t = trim(line);
        if (!in_map) {
            if (!strncmp(t, "height ", 7))
                h = atoi(t + 7);
            else if (!strncmp(t, "width ", 6))
                w = atoi(t + 6);
            else if (!strcmp(t, "map"))
                in_map = 1;
            continue;
        }
        if (*t == '\0')
            continue;
        if (w < 2 || h < 2 || w > 64 || h > 64) {
            rc = fail(c, "%s: width and height must be 2..64 (got %d x %d)", path, w, h);
            break;
        }
        if ((int)strlen(t) != w || row >= h) {
            rc = fail(c, "%s:%d: row of %zu cells, expected %d (%d rows)", path, ln,
                      strlen(t), w, h);
            break;
        }
        for (int i = 0; i < w; i++) {
            char ch = t[i];
            if (strchr(".GS", ch))
                g->rows[row][i] = '.';
            else if (strchr("@OTW", ch))
                g->rows[row][i] = '@';
            else {
                rc = fail(c, "%s:%d: unknown map cell '%c'", path, ln, ch);
                break;
            }
        }
        if (rc)
            break;
        g->rows[row][w] = '\0';
        row++;
    }
    fclose(f);
    if (rc)
        return rc;
    if (!in_map || row != h)
        return fail(c, "%s: not a Moving AI map (%d of %d rows)", path, row, h);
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

/* Cross-field checks, reported at the line of the block at fault. */
static int finish(struct pctx *c)
{
    struct sim_scenario *sc = c->sc;
    c->key = NULL;
    c->sec = SEC_NONE;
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
    if (sc->n_uav == 0) {
        c->key = "[uav]";
        return fail(c, "no UAV defined");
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
    if (check_timeline(c) != 0)
        return -1;
    if (sc->mission == 2) {
        struct sim_grid *g = &sc->grid;
        if (!g->present) {
            c->sec = SEC_WORLD;
            c->key = "mission";
            return fail(c, "grid mission needs a [grid] section");
        }
        if (g->map[0] && g->nrows) {
            c->sec = SEC_GRID;
            c->key = "map";
            c->line = g->map_line;
            return fail(c, "give either map or row lines, not both");
        }
        if (g->map[0] && load_map(c) != 0)
            return -1;
        c->sec = SEC_GRID;
        c->line = g->line;
        c->key = "row";
        if (g->nrows < 2)
            return fail(c, "the grid needs at least 2 rows (or a map file)");
        c->key = "start";
        if (g->start_x >= g->w || g->start_y >= g->h ||
            g->rows[g->start_y][g->start_x] != '.')
            return fail(c, "start cell (%d, %d) is outside the grid or blocked", g->start_x,
                        g->start_y);
        float ex = sc->area.x0 + (float)g->w * g->cell, ey = sc->area.y0 + (float)g->h * g->cell;
        if (ex > sc->area.x1 + 1e-3f || ey > sc->area.y1 + 1e-3f) {
            c->key = "cell";
            return fail(c, "a %d x %d grid of %g m cells does not fit the area", g->w, g->h,
                        (double)g->cell);
        }
    }
    return 0;
}

int sim_scenario_parse(struct sim_scenario *out, const char *name,
                       const char *text, size_t len, char *err, size_t errcap)
{
    static struct sim_scenario tmp_storage;
    struct sim_scenario *sc = &tmp_storage;
    defaults(sc, name);
    struct pctx c = { .sc = sc, .file = name, .err = err, .errcap = errcap };
    size_t pos = 0;
    while (pos < len) {
        size_t end = pos;
        while (end < len && text[end] != '\n')
            end++;
        char line[512];
        c.line++;
        c.key = NULL;
        if (end - pos >= sizeof line)
            return fail(&c, "line longer than %zu characters", sizeof line - 1);
        memcpy(line, text + pos, end - pos);
        line[end - pos] = '\0';
        pos = end + 1;
        for (char *p = line; *p; p++)
            if (*p == ';' || *p == '#') {
                *p = '\0';
                break;
            }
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
        default: rc = kv_grid(&c, k, v); break;
        }
        if (rc != 0)
            return -1;
    }
    if (finish(&c) != 0)
        return -1;
    *out = *sc;
    return 0;
}

int sim_scenario_load(struct sim_scenario *sc, const char *path, char *err,
                      size_t errcap)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, errcap, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    static char buf[1 << 20];
    size_t n = fread(buf, 1, sizeof buf, f);
    int big = !feof(f);
    fclose(f);
    if (big) {
        snprintf(err, errcap, "%s: larger than %zu bytes", path, sizeof buf);
        return -1;
    }
    return sim_scenario_parse(sc, path, buf, n, err, errcap);
}

int sim_scenario_slot(const struct sim_scenario *sc, int id)
{
    for (int i = 0; i < sc->n_uav; i++)
        if (sc->uav[i].id == id)
            return i;
    return -1;
}
