/* SPDX-License-Identifier: BSD-3-Clause */
/* host_sim/scenario_check.c - the cross-field checks of a scenario, after
 * its last line: what the core, the planner and the harness would refuse
 * at run time (grid, map file, idleness grid, radio, clock, path, the
 * run's size), refused here with the line of the block at fault. */
#include "scenario_int.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vigil/err.h"
#include "vigil/geo.h"
#include "vigil/plan.h"
#include "vigil/rng.h"
#include "autopilot_model.h"
#include "radio.h" /* RADIO_FRAME_MAX */
#include "mapload.h"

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
        scn_at(c, SEC_GRID, "cell", g->line_cell, g->line);
        return scn_fail(c, "the polygon area in %g m cells is a %g x %g grid, outside 2..%d x "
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
        return scn_fail(c, "out of memory");
    long n = scn_read_file(path, buf, SIM_MAX_MAP_FILE);
    if (n == -1) {
        int e = errno;
        free(buf);
        return scn_fail(c, "cannot read %s: %s", path, strerror(e));
    }
    if (n == -2 || n == -3) {
        free(buf);
        if (n == -3)
            return scn_fail(c, "%s: not a regular file", path);
        return scn_fail(c, "%s: larger than %d bytes", path, SIM_MAX_MAP_FILE - 1);
    }
    uint8_t blocked[VIGIL_GRID_MAX_CELLS];
    uint16_t w = 0, h = 0;
    char msg[160];
    int rc = mapload_parse(buf, (size_t)n, VIGIL_GRID_MAX_W, VIGIL_GRID_MAX_H, &w, &h,
                           blocked, msg, sizeof msg);
    free(buf);
    if (rc == VIGIL_ERR_LIMIT)
        return scn_fail(c, "%s: %s (VIGIL_GRID_MAX_W x VIGIL_GRID_MAX_H = %d x %d)", path, msg,
                        VIGIL_GRID_MAX_W, VIGIL_GRID_MAX_H);
    if (rc != 0)
        return scn_fail(c, "%s: %s", path, msg);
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

/* The grid of a grid mission, as vigil_grid_init will see it: size within
 * the firmware limits, start cell inside and free, every free cell
 * reachable from it, the grid inside the area. */
static int check_grid(struct pctx *c)
{
    struct sim_scenario *sc = c->sc;
    struct sim_grid *g = &sc->grid;
    if (sc->mission != 2) {
        if (g->present) {
            scn_at(c, SEC_GRID, "mission", g->line, g->line);
            c->key = NULL;
            return scn_fail(c, "[grid] section in a patrol mission (set [world] mission = grid)");
        }
        return 0;
    }
    if (!g->present) {
        scn_at(c, SEC_WORLD, "mission", 0, c->seen_once[SEC_WORLD]);
        return scn_fail(c, "grid mission needs a [grid] section");
    }
    if (sc->format != SIM_FORMAT_VIGIL) {
        scn_at(c, SEC_OUTPUT, "format", sc->line_format, sc->line_format);
        return scn_fail(c, "patrolling_sim's files are of the nodes of a patrol path; a grid "
                           "mission has none (format = vigil)");
    }
    if (g->map[0] && g->nrows) {
        scn_at(c, SEC_GRID, "map", g->map_line, g->line);
        return scn_fail(c, "give either map or row lines, not both");
    }
    if (g->map[0] && load_map(c) != 0)
        return -1;
    if (poly_raster(c) != 0)
        return -1;
    scn_at(c, SEC_GRID, "row", g->line_row, g->line);
    if (g->nrows < 1)
        return scn_fail(c, "missing (give row lines or a map file)");
    scn_at(c, SEC_GRID, "start", g->line_start, g->line);
    if (g->start_x >= g->w || g->start_y >= g->h)
        return scn_fail(c, "start cell (%d, %d) is outside the %d x %d grid", g->start_x,
                        g->start_y, g->w, g->h);
    if (g->rows[g->start_y][g->start_x] != '.')
        return scn_fail(c, "start cell (%d, %d) is blocked", g->start_x, g->start_y);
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
                return scn_fail(c, "free cell (%d, %d) cannot be reached from the start cell "
                                "(%d, %d)", x, y, g->start_x, g->start_y);
    float ex = sc->area.x0 + (float)g->w * g->cell, ey = sc->area.y0 + (float)g->h * g->cell;
    if (ex > sc->area.x1 + 1e-3f || ey > sc->area.y1 + 1e-3f) {
        scn_at(c, SEC_GRID, "cell", g->line_cell, g->line);
        return scn_fail(c, "a %d x %d grid of %g m cells does not fit the area", g->w, g->h,
                        (double)g->cell);
    }
    for (int i = 0; i < sc->n_uav; i++)
        if (sc->uav[i].id > VIGIL_GRID_MAX_UAVS) {
            scn_at(c, SEC_UAV, "id", sc->uav[i].line, sc->uav[i].line);
            return scn_fail(c, "%d: a grid mission takes UAV ids 1..%d (VIGIL_GRID_MAX_UAVS)",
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
    scn_at(c, SEC_AREA, sc->line_idle ? "idle_cell" : "rect", sc->line_idle, sc->line_rect);
    if (gw * gh > (double)SIM_MAX_IDLE_CELLS)
        return scn_fail(c, "%g m cells over the area make %.3g cells, more than %ld "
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
            return scn_fail(c, "no cell centre of the idleness grid is free of obstacles");
    }
    return 0;
}

/* The radio keys together. */
static int check_radio(struct pctx *c)
{
    const struct sim_radio *r = &c->sc->radio;
    int sec = c->seen_once[SEC_RADIO];
    if (r->model == 0 && r->line_pl) {
        scn_at(c, SEC_RADIO, r->key_pl, r->line_pl, sec);
        return scn_fail(c, "needs model = pathloss");
    }
    if (r->line_wall && !(r->model == 1 && r->occlusion)) {
        scn_at(c, SEC_RADIO, "wall_loss", r->line_wall, sec);
        return scn_fail(c, "needs model = pathloss and occlusion = 1");
    }
    if (r->bitrate > 0.0) {
        double ms = RADIO_FRAME_MAX * 8.0 / r->bitrate * 1000.0;
        scn_at(c, SEC_RADIO, "bitrate", r->line_bitrate, sec);
        if (ms > c->sc->tick_ms)
            return scn_fail(c, "a %d-byte frame takes %.1f ms, longer than the %d ms tick",
                            RADIO_FRAME_MAX, ms, c->sc->tick_ms);
    } else if (r->csma) {
        scn_at(c, SEC_RADIO, "csma", r->line_csma, sec);
        return scn_fail(c, "needs bitrate > 0 (carrier sense needs airtime)");
    }
    return 0;
}

/* [autopilot]: a kind, dynamics keys only with a model that has dynamics,
 * a patrol mission, and an area the fence can carry (vigil/autopilot.h). */
static int check_autopilot(struct pctx *c)
{
    const struct sim_scenario *sc = c->sc;
    const struct sim_autopilot *a = &sc->ap;
    if (!a->line)
        return 0;
    /* the lines as they are: a --set override's is negative, and its
     * message then names the override */
    c->sec = SEC_AUTOPILOT;
    c->key = "kind";
    c->line = a->line;
    if (a->kind == SIM_AP_NONE)
        return scn_fail(c, "missing");
    if (a->kind == SIM_AP_IDEAL && a->line_noise) {
        c->key = a->key_noise;
        c->line = a->line_noise;
        return scn_fail(c, "kind = ideal has no dynamics, noise or wind (px4 or ardupilot "
                        "have)");
    }
    if (sc->mission == 2)
        return scn_fail(c, "the autopilot model flies patrol missions (a grid is no fence)");
    if (sc->path_src != SIM_PATH_PLAN)
        return scn_fail(c, "needs [area] path = plan: the path is planned from the fence");
    int n_area = sc->n_apoly > 0 ? sc->n_apoly : 4;
    int n_obst = sc->n_obst + sc->n_opoly, n_pts = 4 * sc->n_obst + sc->n_opoly_pts;
    if (n_obst > VIGIL_POLY_MAX_OBST || n_area + n_pts > VIGIL_POLY_MAX_TOTAL)
        return scn_fail(c, "the fence would have %d obstacles and %d vertices (the companion "
                        "takes %d and %d)", n_obst, n_area + n_pts, VIGIL_POLY_MAX_OBST,
                        VIGIL_POLY_MAX_TOTAL);
    /* every vertex within the geodesy's range of the origin (vigil/geo.h) */
    float far = 0.0f;
    for (int k = 0; k < 4; k++) {
        float x = k & 1 ? sc->area.x1 : sc->area.x0, y = k & 2 ? sc->area.y1 : sc->area.y0;
        float d = sqrtf(x * x + y * y);
        far = d > far ? d : far;
    }
    if (far > 0.5f * VIGIL_GEO_RANGE_M)
        return scn_fail(c, "the area reaches %.0f m from the origin: the fence is served about "
                        "it, at most %.0f m", (double)far, 0.5 * VIGIL_GEO_RANGE_M);
    /* the world plans from the fence the companions read: so does the check */
    struct sim_scenario *f = malloc(sizeof *f);
    if (!f)
        return scn_fail(c, "out of memory");
    char why[160];
    struct vigil_path *path = malloc(sizeof *path);
    float q;
    int rc = !path ? scn_fail(c, "out of memory")
             : apm_fence_scenario(sc, f) != 0 ? scn_fail(c, "a fence vertex is out of the "
                                                         "geodesy's reach of home")
             : sim_scenario_path(f, path, &q, why, sizeof why) != 0
                 ? scn_fail(c, "no patrol path from the fence (the area in degE7 about home): "
                            "%s", why)
                 : 0;
    free(path);
    free(f);
    return rc;
}

/* Whether (x, y) is inside obstacle polygon k (even-odd rule). */
static int in_opoly(const struct sim_scenario *sc, int k, float x, float y)
{
    int first = 0, in = 0;
    for (int j = 0; j < k; j++)
        first += sc->opoly_n[j];
    int m = sc->opoly_n[k];
    for (int i = 0, j = m - 1; i < m; j = i++) {
        const float *p = sc->opoly[first + i], *q = sc->opoly[first + j];
        if ((p[1] > y) != (q[1] > y) && x < (q[0] - p[0]) * (y - p[1]) / (q[1] - p[1]) + p[0])
            in = !in;
    }
    return in;
}

/* What has no effect on a run or cannot be flown, refused rather than run:
 * an obstacle entirely outside the area (no cell of it is blocked), a UAV
 * that starts inside an obstacle (below its top). */
static int check_geometry(struct pctx *c)
{
    const struct sim_scenario *sc = c->sc;
    const struct sim_rect *a = &sc->area;
    for (int k = 0; k < sc->n_obst; k++) {
        const struct sim_rect *o = &sc->obst[k];
        if (o->x1 <= a->x0 || o->x0 >= a->x1 || o->y1 <= a->y0 || o->y0 >= a->y1) {
            scn_at(c, SEC_AREA, "obstacle", sc->obst_line[k], c->seen_once[SEC_AREA]);
            return scn_fail(c, "%g %g %g %g is entirely outside the area [%g, %g] x [%g, %g]",
                            (double)o->x0, (double)o->y0, (double)o->x1, (double)o->y1,
                            (double)a->x0, (double)a->x1, (double)a->y0, (double)a->y1);
        }
    }
    for (int k = 0, first = 0; k < sc->n_opoly; first += sc->opoly_n[k++]) {
        float x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
        for (int i = 0; i < sc->opoly_n[k]; i++) {
            x0 = fminf(x0, sc->opoly[first + i][0]);
            x1 = fmaxf(x1, sc->opoly[first + i][0]);
            y0 = fminf(y0, sc->opoly[first + i][1]);
            y1 = fmaxf(y1, sc->opoly[first + i][1]);
        }
        if (x1 <= a->x0 || x0 >= a->x1 || y1 <= a->y0 || y0 >= a->y1) {
            scn_at(c, SEC_AREA, "obstacle_poly", sc->line_opoly, c->seen_once[SEC_AREA]);
            return scn_fail(c, "polygon %d (bounds %g %g %g %g) is entirely outside the area "
                            "[%g, %g] x [%g, %g]", k + 1, (double)x0, (double)y0, (double)x1,
                            (double)y1, (double)a->x0, (double)a->x1, (double)a->y0,
                            (double)a->y1);
        }
    }
    if (sc->mission == 2) /* a grid search starts at [grid] start, checked there */
        return 0;
    for (int i = 0; i < sc->n_uav; i++) {
        const struct sim_uav *u = &sc->uav[i];
        if (!u->has_xy)
            continue;
        for (int k = 0; k < sc->n_obst; k++) {
            const struct sim_rect *o = &sc->obst[k];
            if (u->x > o->x0 && u->x < o->x1 && u->y > o->y0 && u->y < o->y1 &&
                !(u->z >= sc->obst_h[k])) {
                scn_at(c, SEC_UAV, "start", u->line_start, u->line);
                return scn_fail(c, "(%g, %g) is inside the obstacle %g %g %g %g (line %d)",
                                (double)u->x, (double)u->y, (double)o->x0, (double)o->y0,
                                (double)o->x1, (double)o->y1, sc->obst_line[k]);
            }
        }
        for (int k = 0; k < sc->n_opoly; k++)
            if (in_opoly(sc, k, u->x, u->y)) {
                scn_at(c, SEC_UAV, "start", u->line_start, u->line);
                return scn_fail(c, "(%g, %g) is inside obstacle polygon %d", (double)u->x,
                                (double)u->y, k + 1);
            }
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
    scn_at(c, SEC_WORLD, "duration", sc->line_duration, c->seen_once[SEC_WORLD]);
    if (ticks > 2147483647.0)
        return scn_fail(c, "%g s at tick %d ms is %.3g ticks, more than 2^31 - 1", sc->duration,
                        sc->tick_ms, ticks);
    /* a warm-up that ends at or after the run leaves no window to measure */
    if (sc->warmup_rule == SIM_WARMUP_SECONDS && !(sc->warmup < sc->duration)) {
        scn_at(c, SEC_METRICS, "warmup", sc->line_warmup, c->seen_once[SEC_METRICS]);
        return scn_fail(c, "%g s is not before the end of the run (%g s)", sc->warmup,
                        sc->duration);
    }
    double st = sc->sample * 1000.0 / sc->tick_ms;
    scn_at(c, SEC_WORLD, "sample", sc->line_sample, c->seen_once[SEC_WORLD]);
    if (st < 1.0 - 1e-9 || fabs(st - floor(st + 0.5)) > 1e-6 * st)
        return scn_fail(c, "%g s is not a whole number of ticks (tick_ms = %d)", sc->sample,
                        sc->tick_ms);
    /* the camera: a footprint needs z <= a_max (vigil_plan_radius) */
    if (sc->z > sc->a_max) {
        scn_at(c, SEC_AREA, "z", sc->line_z, c->seen_once[SEC_AREA]);
        return scn_fail(c, "%g m is above a_max (%g m): the footprint would be empty",
                        (double)sc->z, (double)sc->a_max);
    }
#if SIM_MAX_UAV > VIGIL_TEAM_MAX
    if (sc->n_uav > VIGIL_TEAM_MAX) {
        scn_at(c, SEC_UAV, NULL, sc->uav[VIGIL_TEAM_MAX].line, 1);
        return scn_fail(c, "[uav] block %d: more UAVs than the core's team size "
                        "VIGIL_TEAM_MAX (%d)", VIGIL_TEAM_MAX + 1, VIGIL_TEAM_MAX);
    }
#endif
    for (int i = 0; i < sc->n_uav; i++) {
        const struct sim_uav *u = &sc->uav[i];
        if (u->z > sc->a_max) {
            scn_at(c, SEC_UAV, "z", u->line_z, u->line);
            return scn_fail(c, "%g m is above [area] a_max (%g m): the footprint would be empty",
                            (double)u->z, (double)sc->a_max);
        }
        if (u->respond && sc->mission == 2) { /* responders patrol (vigil/agent.h) */
            scn_at(c, SEC_UAV, "respond", u->line_respond, u->line);
            return scn_fail(c, "responders patrol: a grid search mission cannot respond");
        }
        if (u->line_join && u->join >= sc->duration) {
            scn_at(c, SEC_UAV, "join", u->line_join, u->line);
            return scn_fail(c, "%g s is not before the end of the run (%g s)", u->join,
                            sc->duration);
        }
        if (u->has_xy && sc->mission != 2 &&
            !(u->x >= sc->area.x0 && u->x <= sc->area.x1 && u->y >= sc->area.y0 &&
              u->y <= sc->area.y1)) {
            scn_at(c, SEC_UAV, "start", u->line_start, u->line);
            return scn_fail(c, "(%g, %g) is outside the area [%g, %g] x [%g, %g]", (double)u->x,
                            (double)u->y, (double)sc->area.x0, (double)sc->area.x1,
                            (double)sc->area.y0, (double)sc->area.y1);
        }
    }
    if (check_geometry(c) != 0)
        return -1;
    /* the path: planned (or given) as the world will, then every UAV on it */
    struct vigil_path *path = malloc(sizeof *path);
    if (!path)
        return scn_fail(c, "out of memory");
    float q;
    char why[160];
    int rc = sim_scenario_path(sc, path, &q, why, sizeof why);
    if (rc != 0) {
        free(path);
        if (sc->path_src == SIM_PATH_INLINE) {
            scn_at(c, SEC_AREA, "point", sc->line_point, sc->line_rect);
            return scn_fail(c, "the inline path is refused: %s", why);
        }
        scn_at(c, SEC_AREA, sc->n_apoly ? "area_poly" : "rect", sc->line_rect, sc->line_rect);
        return scn_fail(c, "the planner refused the area: %s", why);
    }
    float L = vigil_path_length(path);
    if (sc->mission != 2) {
        /* a path of one point: no UAV can move, no node is ever revisited */
        if (!(L > 0.0f) || path->n < 2) {
            int np = path->n;
            free(path);
            scn_at(c, SEC_AREA, sc->path_src == SIM_PATH_INLINE ? "point"
                            : sc->n_apoly ? "area_poly" : "rect",
                   sc->path_src == SIM_PATH_INLINE ? sc->line_point : sc->line_rect,
                   sc->line_rect);
            return scn_fail(c, "the path has length %g m (%d points): no UAV could move "
                            "(the area is smaller than a camera footprint, c(z) = %g m)",
                            (double)L, np,
                            (double)vigil_plan_radius(sc->z, sc->theta, sc->a_max));
        }
        /* an area inside one footprint is seen whole at every instant: no
         * cell's idleness ever grows, no patrol can be measured */
        float cz = vigil_plan_radius(sc->z, sc->theta, sc->a_max);
        float hw = 0.5f * (sc->area.x1 - sc->area.x0), hh = 0.5f * (sc->area.y1 - sc->area.y0);
        if (sc->path_src != SIM_PATH_INLINE && sqrtf(hw * hw + hh * hh) <= cz) {
            free(path);
            scn_at(c, SEC_AREA, sc->n_apoly ? "area_poly" : "rect", sc->line_rect,
                   sc->line_rect);
            return scn_fail(c, "the area (%g x %g m) fits inside one camera footprint (radius "
                            "c(z) = %g m at z = %g m): every point is seen at every instant, "
                            "there is nothing to patrol", (double)(2.0f * hw),
                            (double)(2.0f * hh), (double)cz, (double)sc->z);
        }
        if (L > SIM_MAX_PATH_M) {
            free(path);
            scn_at(c, SEC_AREA, sc->path_src == SIM_PATH_INLINE ? "point"
                            : sc->n_apoly ? "area_poly" : "rect",
                   sc->path_src == SIM_PATH_INLINE ? sc->line_point : sc->line_rect,
                   sc->line_rect);
            return scn_fail(c, "the path is %g m long, more than %g m (SIM_MAX_PATH_M)",
                            (double)L, SIM_MAX_PATH_M);
        }
        for (int i = 0; i < sc->n_uav; i++) {
            const struct sim_uav *u = &sc->uav[i];
            if (u->s > L) {
                free(path);
                scn_at(c, SEC_UAV, "s", u->line_s, u->line);
                return scn_fail(c, "%g m is beyond the end of the path (L = %g m)", (double)u->s,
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
        scn_at(c, SEC_WORLD, "sample", sc->line_sample, sc->line_duration);
        if (c->line == 0)
            c->line = c->seen_once[SEC_WORLD];
        return scn_fail(c, "%.3g samples would take about %.3g GB of memory (limit %g GB, "
                        "SIM_MAX_SAMPLE_BYTES) and write about %.3g GB of tracks.csv and "
                        "idleness.csv (limit %g GB, SIM_MAX_OUTPUT_BYTES): raise sample or "
                        "shorten the run", e.samples, gb(e.ram), gb(SIM_MAX_SAMPLE_BYTES),
                        gb(files), gb(SIM_MAX_OUTPUT_BYTES));
    }
    if (e.radio > SIM_MAX_RADIO_BYTES) {
        scn_at(c, SEC_RADIO, "rcomm", 0, sc->uav[0].line);
        c->key = NULL;
        return scn_fail(c, "%d UAVs: the radio's deliveries at the start positions would "
                        "take about %.3g GB of memory (limit %g GB, SIM_MAX_RADIO_BYTES): "
                        "spread the UAVs out or fly fewer", sc->n_uav, gb(e.radio),
                        gb(SIM_MAX_RADIO_BYTES));
    }
    return 0;
}

/* A generated team:  * [team] n = N, vmin, vmax, speeds = even | random, spread = even | random
 * stands for N [uav] blocks with ids 1 .. N at the scenario's z:
 *   speeds even:   v_i = vmin + (vmax - vmin) i / (N - 1), i = 0 .. N - 1
 *                  (v_0 = vmin when N = 1), so sum v = N (vmin + vmax) / 2;
 *   speeds random: v_i uniform on [vmin, vmax];
 *   spread even:   s_i = i L / N along the path of length L;
 *   spread random: s_i uniform on [0, L).
 * Random draws come from PCG32 seeded with the scenario seed (stream
 * "team"), so --seed gives another team and the same seed the same one. */
static int team_expand(struct pctx *c)
{
    struct sim_scenario *sc = c->sc;
    struct sim_team *t = &sc->team;
    if (!t->present)
        return 0;
    scn_at(c, SEC_TEAM, "n", t->line, t->line);
    c->line = t->line; /* negative for a --set: set_msg names the option */
    if (sc->n_uav > 0)
        return scn_fail(c, "[team] and [uav] blocks exclude each other (first [uav] at line %d)",
                        sc->uav[0].line);
    if (t->n < 1)
        return scn_fail(c, "missing (the number of UAVs of the team)");
    if (t->vmax < t->vmin) {
        c->key = "vmax";
        return scn_fail(c, "%g m/s is below vmin (%g m/s)", (double)t->vmax, (double)t->vmin);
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
            return scn_fail(c, "out of memory");
        float q;
        char why[160];
        int rc = sim_scenario_path(sc, path, &q, why, sizeof why);
        L = rc == 0 ? vigil_path_length(path) : 0.0f;
        free(path);
        if (rc != 0) {
            scn_at(c, SEC_AREA, sc->path_src == SIM_PATH_INLINE ? "point"
                            : sc->n_apoly ? "area_poly" : "rect",
                   sc->path_src == SIM_PATH_INLINE ? sc->line_point : sc->line_rect,
                   sc->line_rect);
            return scn_fail(c, "no path for the [team] to spread along: %s", why);
        }
    }
    for (int i = 0; i < t->n; i++) /* even: s_i = i L / n; random: u L */
        sc->uav[i].s = sc->mission == 2 ? -1.0f
                     : t->spread == 1 ? sc->uav[i].s * L : (float)i * L / (float)t->n;
    return 0;
}

/* Cross-field checks, reported at the line of the block at fault. */
int scn_finish(struct pctx *c)
{
    struct sim_scenario *sc = c->sc;
    c->key = NULL;
    c->sec = SEC_NONE;
    if (c->line < 1) /* an empty file: its errors are on line 1 */
        c->line = 1;
    if (!(sc->area.x1 > sc->area.x0)) {
        c->sec = SEC_AREA;
        c->key = "rect";
        return scn_fail(c, "missing (the area is required)");
    }
    if (sc->path_src == SIM_PATH_INLINE && sc->n_pts < 2) {
        c->sec = SEC_AREA;
        c->key = "point";
        return scn_fail(c, "path = inline needs at least 2 points");
    }
    if (team_expand(c) != 0)
        return -1;
    if (sc->n_uav == 0) {
        return scn_fail(c, "no [uav] block: at least one UAV is required");
    }
    for (int i = 0; i < sc->n_uav; i++) {
        struct sim_uav *u = &sc->uav[i];
        c->line = u->line;
        c->sec = SEC_UAV;
        if (u->id == 0) {
            c->key = "id";
            return scn_fail(c, "missing");
        }
        if (u->vmax <= 0.0f) {
            c->key = "vmax";
            return scn_fail(c, "missing");
        }
        if (u->z <= 0.0f)
            u->z = sc->z;
        for (int j = 0; j < i; j++)
            if (sc->uav[j].id == u->id) {
                c->key = "id";
                return scn_fail(c, "UAV %d defined twice (first at line %d)", u->id,
                                sc->uav[j].line);
            }
    }
    if (scn_check_events(c) != 0 || scn_check_timeline(c) != 0 || check_grid(c) != 0 ||
        check_values(c) != 0 || check_radio(c) != 0 || check_autopilot(c) != 0)
        return -1;
    return 0;
}
