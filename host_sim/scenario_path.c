/* SPDX-License-Identifier: BSD-3-Clause */
/* host_sim/scenario_path.c - the patrol path of a scenario (the planner,
 * vigil_plan, or the inline points) and the estimate of
 * what a run holds in memory and writes. */
#include "scenario_int.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "radio.h"
#include "vigil/err.h"
#include "vigil/plan.h"

/* Plan cfg (vigil_plan, any method) into *path, in the scenario's frame
 * (sweep plans in its local frame: shifted by stats.origin). */
static int sim_plan(const struct vigil_plan_cfg *cfg, struct vigil_path *path, float *q,
                    char *why, size_t whycap)
{
    struct vigil_plan_ws *ws = malloc(sizeof *ws);
    struct vigil_path *local = malloc(sizeof *local);
    struct vigil_pt *pts = malloc(sizeof(struct vigil_pt) * VIGIL_PATH_MAX_PTS);
    int rc = VIGIL_ERR_LIMIT;
    snprintf(why, whycap, "out of memory");
    if (ws && local && pts) {
        struct vigil_plan_stats st;
        rc = vigil_plan(cfg, ws, local, &st);
        if (rc != 0) {
            snprintf(why, whycap, "%s (%s)", vigil_strerror(rc), vigil_plan_why(ws));
        } else if (cfg->method != VIGIL_PLAN_SWEEP) { /* the caller's frame */
            *path = *local;
            snprintf(why, whycap, "ok");
            *q = st.q;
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

/* The sweep plan, back in the scenario's frame. The time cost uses v = the
 * mean vmax of the UAVs and k = 2 s per turn; clearance and overlap are
 * [area] clearance and overlap, as for rect. */
static int sim_poly_path(const struct sim_scenario *sc, struct vigil_path *path, float *q,
                         char *why, size_t whycap)
{
    static const uint16_t four = 4;
    struct vigil_pt area[VIGIL_POLY_MAX_VERTS];
    struct vigil_pt ob[VIGIL_POLY_MAX_TOTAL + 4 * SIM_MAX_OBST];
    uint16_t obn[VIGIL_POLY_MAX_OBST + SIM_MAX_OBST];
    int na = sc->n_apoly, no = 0, nv = 0;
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
    struct vigil_plan_cfg cfg = {
        .area = area, .n_area = (uint16_t)na, .obst = ob, .obst_n = obn,
        .n_obst = (uint16_t)no, .z = sc->z, .theta = sc->theta, .a_max = sc->a_max,
        .method = VIGIL_PLAN_SWEEP, .overlap = sc->overlap, .clearance = sc->clearance,
        .speed = sc->n_uav > 0 ? (float)(v / sc->n_uav) : 1.0f, .turn_s = 2.0f,
    };
    return sim_plan(&cfg, path, q, why, whycap);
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
    if (sim_scenario_is_poly(sc) && sc->path_src == SIM_PATH_PERIMETER) {
        snprintf(why, whycap, "path = perimeter is not supported with polygons");
        return VIGIL_ERR_INVAL;
    }
    if (sim_scenario_is_poly(sc) && sc->plan_method == 0) {
        snprintf(why, whycap, "method = paper plans rectangles only (Algorithm 3): "
                              "polygons need method = sweep");
        return VIGIL_ERR_INVAL;
    }
    /* polygons and method = sweep: the polygon planner; the perimeter mode,
     * merged and the paper's method: the rectangle planner */
    if (sim_scenario_is_poly(sc) || (sc->plan_method == 2 && sc->path_src != SIM_PATH_PERIMETER))
        return sim_poly_path(sc, path, q, why, whycap);
    struct vigil_rect ob[SIM_MAX_OBST];
    for (int i = 0; i < sc->n_obst; i++)
        ob[i] = (struct vigil_rect){ sc->obst[i].x0, sc->obst[i].y0, sc->obst[i].x1,
                                     sc->obst[i].y1 };
    struct vigil_rect area = { sc->area.x0, sc->area.y0, sc->area.x1, sc->area.y1 };
    struct vigil_plan_cfg pc = {
        .z = sc->z,
        .theta = sc->theta,
        .a_max = sc->a_max,
        .method = (uint8_t)(sc->plan_method == 1 ? VIGIL_PLAN_MERGED : VIGIL_PLAN_PAPER),
        .mode = (uint8_t)(sc->path_src == SIM_PATH_PERIMETER ? VIGIL_PLAN_PERIMETER
                                                             : VIGIL_PLAN_AREA),
        .overlap = sc->overlap,
        .clearance = sc->clearance,
    };
    static struct vigil_plan_rects rects;
    int rc = vigil_plan_rects(&pc, &rects, &area, ob, (uint16_t)sc->n_obst);
    if (rc == VIGIL_ERR_INVAL || rc == VIGIL_ERR_RANGE) {
        snprintf(why, whycap, "%s%s", vigil_strerror(rc),
                 rc == VIGIL_ERR_RANGE ? ": an inverted rectangle (x0 > x1 or y0 > y1)" : "");
        return rc;
    }
    return sim_plan(&pc, path, q, why, whycap);
}

/* Bytes of the radio's deliveries at the start positions: every frame of
 * one tick (a beacon and an info frame per UAV at most) to every UAV within
 * range, the range rounded up to a grid of cells of that size (a pair in
 * neighbouring cells counts as in range), kept in every bucket of the
 * radio's ring (radio.c: delay + reorder_max + 3), one struct
 * radio_delivery each. An upper estimate of the first ticks:
 * the UAVs spread out from there. */
static double radio_estimate(const struct sim_scenario *sc, const struct vigil_path *path)
{
    enum { G = 256 }; /* cells per side, at most */
    int n = sc->n_uav;
    double per = 2.0 * (double)sizeof(struct radio_delivery) *
                 (sc->radio.delay + sc->radio.reorder_max + 3);
    if (n < 2)
        return 0.0;
    int *cnt = sc->mission == 2 ? NULL : calloc((size_t)G * G, sizeof *cnt);
    if (!cnt) /* a grid search's UAVs start in one cell; or no memory: all */
        return (double)n * (n - 1) * per;
    double range = sc->radio.model ? fmax(sc->radio.rcomm, sc->radio.max_range)
                                   : sc->radio.rcomm;
    const struct sim_rect *a = &sc->area;
    double cw = fmax(range, fmax(a->x1 - a->x0, a->y1 - a->y0) / G);
    int gw = (int)fmin(G, floor((a->x1 - a->x0) / cw) + 1);
    int gh = (int)fmin(G, floor((a->y1 - a->y0) / cw) + 1);
    float L = vigil_path_length(path);
    for (int i = 0; i < n; i++) {
        const struct sim_uav *u = &sc->uav[i];
        struct vigil_pt p = { u->x, u->y };
        if (!u->has_xy && L > 0.0f)
            p = vigil_path_at(path, u->s);
        int gx = (int)fmin(gw - 1, fmax(0, floor((p.x - a->x0) / cw)));
        int gy = (int)fmin(gh - 1, fmax(0, floor((p.y - a->y0) / cw)));
        cnt[gy * G + gx]++;
    }
    double pairs = 0.0;
    for (int gy = 0; gy < gh; gy++)
        for (int gx = 0; gx < gw; gx++) {
            int k = cnt[gy * G + gx];
            if (!k)
                continue;
            int around = 0;
            for (int dy = -1; dy <= 1; dy++)
                for (int dx = -1; dx <= 1; dx++)
                    if (gx + dx >= 0 && gx + dx < gw && gy + dy >= 0 && gy + dy < gh)
                        around += cnt[(gy + dy) * G + gx + dx];
            pairs += (double)k * (around - 1);
        }
    free(cnt);
    return pairs * per;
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
    e->radio = radio_estimate(sc, path);
}
