/* SPDX-License-Identifier: BSD-3-Clause */
/* host_sim/sim_agent.c - shared agent glue; see sim_agent.h. */
#include "sim_agent.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "vigil/err.h"
#include "vigil/info.h"
#include "vigil/plan.h"

int sim_build_path(const struct sim_scenario *sc, struct vigil_path *path,
                   float *q, char *err, size_t errcap)
{
    char why[160];
    if (sim_scenario_path(sc, path, q, why, sizeof why) != 0) {
        snprintf(err, errcap, "%s: [area]: no patrol path: %s", sc->file, why);
        return -1;
    }
    return 0;
}

float sim_radius(const struct sim_scenario *sc, float z)
{
    return vigil_plan_radius(z, sc->theta, sc->a_max);
}

static void agent_cfg(const struct sim_scenario *sc, int slot,
                      const struct vigil_path *path, struct vigil_wire_key *key,
                      struct sim_grid_scratch *gs, struct vigil_agent_cfg *cfg)
{
    const struct sim_uav *u = &sc->uav[slot];
    memset(cfg, 0, sizeof *cfg);
    cfg->id = (uint16_t)u->id;
    cfg->mission = VIGIL_MISSION_PATROL;
    if (sc->mission == 2) {
        struct vigil_agent_grid *ag = &gs->ag;
        uint8_t *blocked = gs->blocked;
        const struct sim_grid *g = &sc->grid;
        for (int r = 0; r < g->h; r++)
            for (int col = 0; col < g->w; col++)
                blocked[r * g->w + col] = (uint8_t)(g->rows[r][col] != '.');
        memset(ag, 0, sizeof *ag);
        ag->grid.w = (uint16_t)g->w;
        ag->grid.h = (uint16_t)g->h;
        ag->grid.blocked = blocked;
        ag->grid.start = (uint16_t)(g->start_y * g->w + g->start_x);
        ag->grid.d = (uint16_t)g->d;
        ag->grid.alg = (uint8_t)g->alg;
        ag->grid.seed = sc->seed;
        ag->grid.p = NULL;
        ag->cell = g->cell;
        ag->x0 = sc->area.x0;
        ag->y0 = sc->area.y0;
        cfg->mission = VIGIL_MISSION_GRID;
        cfg->grid = ag;
        path = NULL;
    }
    cfg->division = (uint8_t)(sc->division ? VIGIL_DIV_FAST : VIGIL_DIV_PAPER);
    cfg->vmax = u->vmax;
    cfg->z = u->z;
    cfg->rcomm = sc->radio.rcomm;
    cfg->path = path;
    cfg->s0 = u->s;
    cfg->dir0 = 0;
    cfg->beacon_ms = (uint32_t)sc->beacon_ms;
    cfg->info_ms = (uint32_t)sc->info_ms;
    cfg->contact_ms = (uint32_t)sc->contact_ms;
    /* responders: patrol missions only, refused for grid at parse time */
    if (cfg->mission == VIGIL_MISSION_PATROL && u->respond) {
        cfg->caps = VIGIL_CAP_RESPOND;
        cfg->dwell_ms = (uint32_t)(sc->dwell * 1000.0 + 0.5);
        cfg->lease_ms = (uint32_t)(sc->lease * 1000.0 + 0.5);
    }
    if (sc->radio.use_key) {
        memcpy(key->k, sc->radio.key, 16);
        cfg->key = key;
    } else {
        cfg->key = NULL;
    }
    /* splitmix-style spread so neighbouring ids get unrelated streams */
    uint64_t z = sc->seed + 0x9E3779B97F4A7C15ull * (uint64_t)(u->id + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    cfg->seed = z ^ (z >> 31);
}

void sim_start_pose(const struct sim_scenario *sc, int slot,
                    const struct vigil_path *path, float pos[3])
{
    const struct sim_uav *u = &sc->uav[slot];
    if (sc->mission == 2) { /* grid search: everyone starts at the start cell */
        pos[0] = sc->area.x0 + ((float)sc->grid.start_x + 0.5f) * sc->grid.cell;
        pos[1] = sc->area.y0 + ((float)sc->grid.start_y + 0.5f) * sc->grid.cell;
    } else if (u->has_xy) {
        pos[0] = u->x;
        pos[1] = u->y;
    } else {
        struct vigil_pt p = vigil_path_at(path, u->s < 0.0f ? 0.0f : u->s);
        pos[0] = p.x;
        pos[1] = p.y;
    }
    pos[2] = u->z;
}

int32_t sim_known_mask(const struct vigil_agent *ag)
{
    const struct vigil_info *info = vigil_agent_info(ag);
    int32_t m = 0;
    for (uint16_t e = 1; e < 16; e++)
        if (vigil_info_knows(info, e))
            m |= (int32_t)(1u << e);
    return m;
}

static int boot_at(struct vigil_agent *ag, const struct sim_scenario *sc, int slot,
                   const struct vigil_path *path, struct vigil_wire_key *key,
                   uint32_t boot, int here)
{
    struct vigil_agent_cfg cfg;
    struct sim_grid_scratch *gs = sc->mission == 2 ? malloc(sizeof *gs) : NULL;
    if (sc->mission == 2 && !gs)
        return VIGIL_ERR_NOSPC;
    agent_cfg(sc, slot, path, key, gs, &cfg);
    cfg.seq0 = boot << SIM_BOOT_SEQ_SHIFT;
    if (here)
        cfg.s0 = -1.0f;
    memset(ag, 0, sizeof *ag);
    int rc = vigil_agent_init(ag, &cfg);
    free(gs); /* copied by the init */
    return rc;
}

int sim_agent_boot(struct vigil_agent *ag, const struct sim_scenario *sc, int slot,
                   const struct vigil_path *path, struct vigil_wire_key *key,
                   uint32_t boot)
{
    return boot_at(ag, sc, slot, path, key, boot, 0);
}

int sim_agent_boot_here(struct vigil_agent *ag, const struct sim_scenario *sc, int slot,
                        const struct vigil_path *path, struct vigil_wire_key *key,
                        uint32_t boot)
{
    return boot_at(ag, sc, slot, path, key, boot, 1);
}

void sim_agent_cfg(const struct sim_scenario *sc, int slot, const struct vigil_path *path,
                   struct vigil_wire_key *key, struct sim_grid_scratch *gs,
                   struct vigil_agent_cfg *cfg)
{
    agent_cfg(sc, slot, path, key, gs, cfg);
}

int sim_agent_cmds(struct vigil_agent *ag, int leave, float speed)
{
    if (leave)
        vigil_agent_leave(ag);
    if (speed > 0.0f)
        return vigil_agent_set_speed(ag, speed);
    return 0;
}

int sim_agent_step(struct vigil_agent *ag, uint32_t now_ms,
                   const struct vigil_pose *pose, int det_id, float det_x,
                   float det_y, sim_emit_fn emit, void *user,
                   struct sim_view *out, const char **what)
{
    int rc;
    if (det_id > 0) {
        rc = vigil_agent_detect(ag, (uint16_t)det_id, det_x, det_y, now_ms);
        if (rc < 0) {
            *what = "vigil_agent_detect";
            return rc;
        }
    }
    rc = vigil_agent_step(ag, now_ms, pose, &out->cmd);
    if (rc != 0) {
        *what = "vigil_agent_step";
        return rc < 0 ? rc : VIGIL_ERR_STATE;
    }
    uint8_t buf[VIGIL_FRAME_MAX];
    int guard;
    for (guard = 0; guard < 64; guard++) {
        int n = vigil_agent_tx(ag, buf, sizeof buf, now_ms);
        if (n < 0) {
            *what = "vigil_agent_tx";
            return n;
        }
        if (n == 0)
            break;
        if (emit(user, buf, n) != 0) {
            *what = "sending a frame";
            return VIGIL_ERR_STATE;
        }
    }
    if (guard == 64) {
        *what = "vigil_agent_tx (more than 64 frames in one tick)";
        return VIGIL_ERR_STATE;
    }
    const struct vigil_patrol_view *v = vigil_agent_view(ag);
    if (v) {
        out->s = v->s;
        out->a = v->a;
        out->b = v->b;
        out->dir = v->dir;
        out->vmax = v->vmax;
    }
    const struct vigil_grid *g = vigil_agent_grid(ag);
    if (g) {
        out->moves = vigil_grid_moves(g);
        out->home_moves = vigil_grid_home_moves(g);
    }
    /* an empty event table knows nothing: skip the look-ups */
    out->known = vigil_agent_info(ag)->n_ev ? sim_known_mask(ag) : 0;
    const struct vigil_agent_stats *st = vigil_agent_stats(ag);
    out->rx_ok = st->rx_ok;
    out->rx_rej = st->rx_rejected;
    return 0;
}
