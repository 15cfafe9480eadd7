/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * One UAV's mission logic (see vigil/agent.h): path tracking, patrol rules,
 * information fusion and the radio protocol.
 *
 * Radio protocol: a BEACON every beacon_ms (pose, segment, speed,
 * direction, coordination variables). While a neighbour has been heard
 * within contact_ms, an INFO chunk every info_ms, walking round-robin over
 * the information vector and the event table, so two UAVs in contact fuse
 * their whole information within a few chunks (paper: "they interchange
 * their info variables and store the maximum value").
 */
#include <math.h>
#include <stddef.h>
#include <string.h>
#include "vigil/agent.h"
#include "vigil/err.h"
#include "patrol_meet.h"

/* How far ahead along the path the setpoint is placed, in seconds of
 * flight at max speed (at least LOOKAHEAD_MIN metres, and never past the
 * next vertex). */
#define LOOKAHEAD_S 2.0f
#define LOOKAHEAD_MIN 0.5f
/* A contact divides only if the two positions along the path are within
 * this many radio ranges; further apart they are on folded lanes or at the
 * two ends of a closed path, and only share information. */
#define CONTACT_SPAN_RCOMM 3.0f
/* Within this distance of the next vertex the setpoint moves on to the one
 * after (metres): a corner is cut by at most about 0.15 m, far inside any
 * footprint the planner assumes. */
#define HANDOVER_M 0.2f
/* Grid merge credit window (s): received frames may raise visit counts by
 * what the whole team can fly in this long (plus one move per UAV). */
/* Grid merge credit: teammates are taken to fly at most this many times
 * our own speed (see agent.h). */
#define GRID_SPEED_RATIO 2.0f

VIGIL_STATIC_ASSERT(offsetof(struct vigil_beacon, y) - offsetof(struct vigil_beacon, x) ==
                            offsetof(struct vigil_pose, y) &&
                        offsetof(struct vigil_beacon, path_len) -
                                offsetof(struct vigil_beacon, x) == sizeof(struct vigil_pose),
                    "beacon pose and struct vigil_pose layouts differ");

/* A grid mission; constant 0 in a patrol-only build, so the grid branches
 * cost no flash there. */
#define IS_GRID(ag) (VIGIL_AGENT_GRID && (ag)->cfg.mission == VIGIL_MISSION_GRID)

static void patrol_cfg(const struct vigil_agent_cfg *cfg, float length,
                       struct vigil_patrol_cfg *pc)
{
    pc->length = length;
    pc->vmax = cfg->vmax;
    pc->contact_span = CONTACT_SPAN_RCOMM * cfg->rcomm;
    pc->end_tol = 0.0f;
    pc->id = cfg->id;
    pc->mode = cfg->division;
}

static int check_common(const struct vigil_agent_cfg *cfg)
{
    /* vmax is checked by the mission (vigil_patrol_init, init_grid) */
    /* x * 0 is 0 for a finite x and NaN for an infinite or NaN one, so a
     * sum of such products tests all at once */
    if (!isfinite(cfg->z * 0.0f + cfg->rcomm * 0.0f + cfg->s0 * 0.0f)) {
        return VIGIL_ERR_NONFINITE;
    }
    if (!(cfg->rcomm > 0.0f) || cfg->z < 0.0f || cfg->dir0 < -1 || cfg->dir0 > 1 ||
        cfg->beacon_ms == 0u || cfg->info_ms == 0u || cfg->contact_ms == 0u ||
        cfg->caps > (uint8_t)VIGIL_AGENT_RESPOND) {
        /* caps: VIGIL_CAP_RESPOND only where the build can respond */
        return VIGIL_ERR_RANGE;
    }
    return VIGIL_OK;
}

static void common_init(struct vigil_agent *ag, const struct vigil_agent_cfg *cfg)
{
    ag->cfg = *cfg;
    ag->cfg.path = NULL; /* no pointer into caller memory survives init */
    ag->cfg.grid = NULL;
    if (cfg->key != NULL) {
        ag->key = *cfg->key;
        ag->has_key = 1u;
    }
    ag->cfg.key = NULL;
    vigil_rng_seed(&ag->rng, cfg->seed, cfg->id);
    /* info and replay: both callers zeroed them, which is the state
     * vigil_info_init and vigil_replay_init give (empty table, no sender) */
    ag->replay.keyless = (uint8_t)!ag->has_key;
#if VIGIL_AGENT_RESPOND
    ag->info.self = (cfg->caps & VIGIL_CAP_RESPOND) != 0u ? cfg->id : VIGIL_SENDER_NONE;
#endif
    ag->seq = cfg->seq0 != 0u ? cfg->seq0 : 1u;
}

#if VIGIL_AGENT_GRID
static int init_grid(struct vigil_agent *ag, const struct vigil_agent_cfg *cfg)
{
    const struct vigil_agent_grid *at = cfg->grid;
    if (!isfinite(at->cell) || !isfinite(at->x0) || !isfinite(at->y0) ||
        !isfinite(cfg->vmax)) {
        return VIGIL_ERR_NONFINITE;
    }
    if (!(at->cell > 0.0f) || !(cfg->vmax > 0.0f) || cfg->vmax > VIGIL_SPEED_MAX) {
        return VIGIL_ERR_RANGE;
    }
    if (cfg->caps != 0u) {
        return VIGIL_ERR_RANGE; /* responders patrol (agent.h) */
    }
    if (cfg->id == VIGIL_SENDER_NONE || cfg->id > VIGIL_GRID_MAX_UAVS) {
        return VIGIL_ERR_ID;
    }
    struct vigil_grid_config gc = at->grid;
    gc.id = (uint8_t)(cfg->id - 1u);
    /* vigil_grid_init leaves the state alone on error and only uses its
     * BFS scratch, which lies outside the mission union */
    int rc = vigil_grid_init(&ag->m.g.g, &gc, &ag->ws);
    if (rc < 0) {
        return rc;
    }
    /* clear everything before the grid state, which stays as initialised
     * (the scratch after it needs no clearing) */
    memset(ag, 0, offsetof(struct vigil_agent, m.g.g));
    common_init(ag, cfg);
    ag->m.g.at = *at;
    ag->m.g.target = gc.start;
    ag->m.g.intent = 0u;
    ag->m.g.done = 0u;
    ag->m.g.at.grid.blocked = NULL; /* read during init only */
    return VIGIL_OK;
}

#endif

int vigil_agent_init(struct vigil_agent *ag, const struct vigil_agent_cfg *cfg)
{
    if (ag == NULL || cfg == NULL) {
        return VIGIL_ERR_INVAL;
    }
    int rc = check_common(cfg);
    if (rc < 0) {
        return rc;
    }
#if VIGIL_AGENT_GRID
    if (cfg->mission == VIGIL_MISSION_GRID && cfg->grid != NULL) {
        return init_grid(ag, cfg);
    }
#endif
    if (cfg->mission != VIGIL_MISSION_PATROL || cfg->path == NULL) {
        return VIGIL_ERR_INVAL;
    }
    const struct vigil_path *path = cfg->path;
    if (path->n < 2u || path->n > VIGIL_PATH_MAX_PTS || !(path->length > 0.0f) ||
        cfg->s0 > path->length) {
        return VIGIL_ERR_RANGE;
    }
    /* The patrol module checks id, speed and division mode; a trial init
     * into scratch keeps *ag untouched when it refuses. */
    struct vigil_patrol trial;
    struct vigil_patrol_cfg pc;
    patrol_cfg(cfg, path->length, &pc);
    rc = vigil_patrol_init(&trial, &pc, 0.0f, 1);
    if (rc < 0) {
        return rc;
    }
    memset(ag, 0, sizeof *ag);
    common_init(ag, cfg);
    ag->m.p.path = *path;
    return vigil_patrol_init(&ag->m.p.patrol, &pc, 0.0f, 1); /* as the trial: 0 */
}

/* Start patrolling at the first pose: the patrol state needs s0. */
static int start(struct vigil_agent *ag, const struct vigil_pose *pose)
{
    if (IS_GRID(ag)) {
        ag->started = 1u;
        return VIGIL_OK;
    }
    struct vigil_pt q = {pose->x, pose->y};
    float s0 = ag->cfg.s0 >= 0.0f ? ag->cfg.s0 : vigil_path_locate(&ag->m.p.path, q);
    int8_t dir = ag->cfg.dir0;
    if (dir == 0) {
        dir = vigil_rng_below(&ag->rng, 2u) ? 1 : -1;
    }
    /* vigil_patrol_init copies its config before it writes the state */
    int rc = vigil_patrol_init(&ag->m.p.patrol, &ag->m.p.patrol.cfg, s0, dir);
    if (rc < 0) {
        return rc;
    }
    ag->started = 1u;
    return VIGIL_OK;
}

static int in_contact(const struct vigil_agent *ag, uint32_t now)
{
    return (uint32_t)(now - ag->last_contact_ms) < ag->cfg.contact_ms;
}

/* A teammate was heard in a way that counts as contact. */
static void heard(struct vigil_agent *ag, uint32_t now)
{
    ag->stats.contacts++;
    ag->last_contact_ms = now;
}

#if VIGIL_AGENT_RESPOND
static void responder_heard(struct vigil_agent *ag, uint32_t now, uint16_t sender);
#endif

static int on_beacon(struct vigil_agent *ag, const struct vigil_frame_hdr *hdr,
                     const uint8_t *pl, int n, uint32_t now)
{
    struct vigil_beacon b;
    int rc = vigil_beacon_decode(pl, (size_t)n, &b);
    if (rc < 0) {
        return rc;
    }
    if (!ag->started) {
        return VIGIL_OK; /* heard before our first step: nothing to divide */
    }
    heard(ag, now);
#if VIGIL_AGENT_RESPOND
    if ((b.flags & VIGIL_BEACON_RESPONDER) != 0u) {
        responder_heard(ag, now, hdr->sender);
    }
#endif
    float L = ag->m.p.patrol.cfg.length;
    if (fabsf(b.path_len - L) > VIGIL_BEACON_TOL_ABS + VIGIL_BEACON_TOL_REL * L) {
        return VIGIL_OK; /* another path (altitude): info only */
    }
    struct vigil_patrol_view v;
    memcpy(&v.s, &b.s, VIGIL_PATROL_VIEW_SPAN);
    v.id = hdr->sender;
    v.dir = b.dir;
    v.flags = b.flags;
    v.s = fminf(v.s, L);
    v.a = fminf(v.a, L);
    v.b = fminf(v.b, L);
    /* vigil_beacon_decode has checked every field against the sender's L,
     * which equals ours within the tolerance, and rx refused our own id */
    ag->stats.divisions += (uint32_t)vigil_patrol_meet(&ag->m.p.patrol, &v);
#if VIGIL_AGENT_RESPOND
    struct vigil_patrol_view *me = &ag->m.p.patrol.me;
    if (ag->r.phase != VIGIL_RESP_IDLE && fabsf(v.s - me->s) <= ag->m.p.patrol.cfg.contact_span) {
        /* a responder on its way: this neighbour takes the segment it
         * advertised; from now on it advertises none (agent.h) */
        me->a = me->s;
        me->b = me->s;
    }
#endif
    return VIGIL_OK;
}

#if VIGIL_AGENT_GRID
static int on_grid(struct vigil_agent *ag, const struct vigil_frame_hdr *hdr,
                   const uint8_t *pl, int n, uint32_t now)
{
    /* another build's payload is refused before its fields are read with
     * our layout (counted as a mismatch, as for beacons) */
    if (n >= 4 && vigil_le32_get(pl + VIGIL_GRID_AT_BUILD) != VIGIL_BUILD_ID) {
        return VIGIL_ERR_MISMATCH;
    }
    /* a payload speaks for one UAV (its grid id): only that UAV may send
     * it, or anyone in range could rewrite a teammate's claims */
    if (n > (int)VIGIL_GRID_AT_ID && (uint16_t)(pl[VIGIL_GRID_AT_ID] + 1u) != hdr->sender) {
        return VIGIL_ERR_ID;
    }
    /* Merge credit (see agent.h): the visit counts of a faithful team sum
     * to at most one per move made, and a team of n UAVs at most
     * GRID_SPEED_RATIO times our speed makes at most n (1 + t v / cell)
     * moves in t seconds of mission; a frame may raise counts up to that
     * sum, never beyond. */
    struct vigil_grid *g = &ag->m.g.g;
    float team = (float)vigil_grid_team(g) + 1.0f;
    float t = ag->started ? (float)(uint32_t)(now - ag->m.g.credit_ms) * 0.001f : 0.0f;
    float bound = 1.0f + team * (1.0f + t * GRID_SPEED_RATIO * ag->cfg.vmax / ag->m.g.at.cell);
    uint32_t sum = 0u;
    for (uint16_t c = 0u; c < g->ncells; c++) {
        sum += g->u[c];
    }
    uint32_t credit = bound > (float)sum ? (uint32_t)(bound - (float)sum) : 0u;
    uint32_t clipped = 0u;
    int rc = hdr->kind == VIGIL_FRAME_GRID
                 ? vigil_grid_chunk_merge(g, pl, (size_t)n, &credit, &clipped)
                 : vigil_grid_intent_merge(g, pl, (size_t)n, &credit, &clipped);
    if (rc < 0) {
        return rc;
    }
    ag->stats.grid_clipped += clipped;
    ag->stats.grid_merged += (uint32_t)rc;
    heard(ag, now);
    return VIGIL_OK;
}

#endif

#if VIGIL_AGENT_RESPOND
/* ---- responding (agent.h "Responding to events") ------------------------- */

/* Within this distance of the goal (along the path and in the plane, m)
 * the responder has arrived. */
#define ARRIVE_M 0.3f

/* Renew the lease of every entry that moved forward since the last scan,
 * or whose holder sent this frame (sender; 0: none) and has been heard as
 * a responder since the entry last moved (lresp, set by responder_heard):
 * a claim naming a teammate that cannot respond, or an id never heard,
 * is not renewed by that teammate's own frames and lapses. */
static void leases(struct vigil_agent *ag, uint32_t now, uint16_t sender)
{
    for (unsigned i = 0; i < ag->info.n_ev && i < VIGIL_EVENT_MAX; i++) {
        const struct vigil_event *e = &ag->info.ev[i];
        uint32_t k = e->life;
        if (ag->r.lid[i] != e->id || ag->r.lkey[i] != k) {
            ag->r.lid[i] = e->id;
            ag->r.lkey[i] = k;
            ag->r.lms[i] = now;
            ag->r.lresp[i] = 0u;
        } else if (sender != VIGIL_SENDER_NONE && sender == VIGIL_EV_HOLDER(k) &&
                   ag->r.lresp[i] != 0u) {
            ag->r.lms[i] = now;
        }
    }
}

/* A beacon of `sender` carried the responder flag: the claims it holds may
 * be renewed by its frames from now on. */
static void responder_heard(struct vigil_agent *ag, uint32_t now, uint16_t sender)
{
    leases(ag, now, VIGIL_SENDER_NONE);
    for (unsigned i = 0; i < ag->info.n_ev && i < VIGIL_EVENT_MAX; i++) {
        uint32_t k = ag->info.ev[i].life;
        if (VIGIL_EV_PHASE(k) == VIGIL_EV_CLAIMED && VIGIL_EV_HOLDER(k) == sender) {
            ag->r.lresp[i] = 1u;
        }
    }
}

/* Claim rule (agent.h): the first open event, or the first lapsed claim.
 * Returns 1 with the claim made and the leave announced, else 0. */
static int claim(struct vigil_agent *ag, uint32_t now)
{
    uint32_t lease = ag->cfg.lease_ms != 0u ? ag->cfg.lease_ms : (uint32_t)VIGIL_CLAIM_LEASE_MS;
    for (unsigned i = 0; i < ag->info.n_ev && i < VIGIL_EVENT_MAX; i++) {
        const struct vigil_event *e = &ag->info.ev[i];
        unsigned ph = VIGIL_EV_PHASE(e->life), gen = VIGIL_EV_GEN(e->life);
        uint32_t life;
        if (ph == VIGIL_EV_SEEN) {
            life = VIGIL_EV_LIFE(VIGIL_EV_CLAIMED, 0u, ag->cfg.id);
        } else if (ph == VIGIL_EV_CLAIMED && VIGIL_EV_HOLDER(e->life) == ag->cfg.id) {
            life = e->life; /* ours already (a claim heard back after a reboot) */
        } else if (ph == VIGIL_EV_CLAIMED && (uint32_t)(now - ag->r.lms[i]) >= lease) {
            /* the next generation; at the last one, the higher id, or (a
             * lower id) the lapsed word itself: go on its holder's behalf
             * and resolve it in that generation and holder */
            life = gen < VIGIL_EV_GEN_MAX ? VIGIL_EV_LIFE(VIGIL_EV_CLAIMED, gen + 1u, ag->cfg.id)
                   : VIGIL_EV_HOLDER(e->life) < ag->cfg.id
                       ? VIGIL_EV_LIFE(VIGIL_EV_CLAIMED, gen, ag->cfg.id)
                       : e->life;
            ag->stats.takeovers++;
        } else {
            continue;
        }
        struct vigil_pt q = {e->x, e->y};
        ag->r.ev = e->id;
        ag->r.goal = vigil_path_locate(&ag->m.p.path, q);
        if (vigil_info_life(&ag->info, e->id, life) < 0) {
            continue; /* never: a well-formed step of a known event */
        }
        ag->r.life = life;
        ag->r.phase = VIGIL_RESP_GOING;
        ag->stats.claims++;
        vigil_patrol_leave(&ag->m.p.patrol);
        return 1;
    }
    return 0;
}

/* Back to the patrol at s, as a joining UAV: empty segment, no side known. */
static void rejoin(struct vigil_agent *ag, float s)
{
    ag->r.phase = VIGIL_RESP_IDLE;
    struct vigil_patrol *p = &ag->m.p.patrol;
    if (vigil_patrol_init(p, &p->cfg, s, p->me.dir) < 0) {
        VIGIL_ASSERT(0); /* s comes from the path: in range */
    }
}

/* One step of a responder at s along the path. Returns 1 while away (then
 * *dir and *stop say where to fly), 0 when patrolling. */
static int respond_step(struct vigil_agent *ag, uint32_t now, float s,
                        const struct vigil_pose *pose, int8_t *dir, float *stop)
{
    leases(ag, now, VIGIL_SENDER_NONE);
    if (ag->r.phase == VIGIL_RESP_IDLE && !claim(ag, now)) {
        return 0;
    }
    const struct vigil_event *e = vigil_info_find(&ag->info, ag->r.ev);
    if (e == NULL || e->life != ag->r.life) {
        ag->stats.yielded++; /* another holds it, or resolved it */
        rejoin(ag, s);
        return 0;
    }
    struct vigil_pt g = vigil_path_at(&ag->m.p.path, ag->r.goal);
    if (ag->r.phase == VIGIL_RESP_GOING && fabsf(s - ag->r.goal) <= ARRIVE_M &&
        hypotf(pose->x - g.x, pose->y - g.y) <= ARRIVE_M) {
        ag->r.phase = VIGIL_RESP_DWELL;
        ag->r.t0 = now;
    }
    if (ag->r.phase == VIGIL_RESP_DWELL && (uint32_t)(now - ag->r.t0) >= ag->cfg.dwell_ms) {
        /* claimed -> resolved: the same generation and holder */
        if (vigil_info_life(&ag->info, ag->r.ev, ag->r.life + ((uint32_t)1 << 22)) > 0) {
            ag->stats.resolved++;
        }
        rejoin(ag, s);
        return 0;
    }
    struct vigil_patrol_view *me = &ag->m.p.patrol.me;
    me->s = s;
    me->dir = ag->r.goal >= s ? 1 : -1;
    *dir = me->dir;
    *stop = ag->r.goal;
    return 1;
}
#endif

int vigil_agent_responding(const struct vigil_agent *ag, uint16_t *ev)
{
    VIGIL_ASSERT(ag != NULL);
#if VIGIL_AGENT_RESPOND
    if (ev != NULL) {
        *ev = ag->r.ev;
    }
    return ag->r.phase;
#else
    (void)ev;
    return VIGIL_RESP_IDLE;
#endif
}

int vigil_agent_rx(struct vigil_agent *ag, const uint8_t *frame, size_t len,
                   uint32_t now_ms)
{
    if (ag == NULL || frame == NULL) {
        return VIGIL_ERR_INVAL;
    }
    struct vigil_frame_hdr hdr;
    const uint8_t *pl = NULL;
    const struct vigil_wire_key *key = ag->has_key ? &ag->key : NULL;
    int n = vigil_wire_open(key, frame, len, &hdr, &pl);
    int rc = n < 0 ? n : VIGIL_OK;
    if (rc == VIGIL_OK && hdr.sender == ag->cfg.id) {
        rc = VIGIL_ERR_ID; /* our own frame, looped back */
    }
    if (rc == VIGIL_OK) {
        rc = vigil_replay_check(&ag->replay, hdr.sender, hdr.seq);
    }
    if (rc == VIGIL_OK) {
        int grid = IS_GRID(ag);
        switch (hdr.kind) {
        case VIGIL_FRAME_BEACON:
            rc = grid ? VIGIL_ERR_KIND : on_beacon(ag, &hdr, pl, n, now_ms);
            break;
        case VIGIL_FRAME_INFO:
            rc = vigil_info_chunk_apply(&ag->info, pl, (size_t)n);
            if (rc > 0) {
                ag->stats.info_refused += (uint32_t)rc;
                rc = VIGIL_OK;
            }
#if VIGIL_AGENT_RESPOND
            if (rc == VIGIL_OK) {
                leases(ag, now_ms, hdr.sender);
            }
#endif
            break;
#if VIGIL_AGENT_GRID
        case VIGIL_FRAME_GRID:
        case VIGIL_FRAME_INTENT:
            rc = grid ? on_grid(ag, &hdr, pl, n, now_ms) : VIGIL_ERR_KIND;
            break;
#endif
        default:
            rc = VIGIL_ERR_KIND;
            break;
        }
    }
    if (rc == VIGIL_OK) {
        rc = vigil_replay_commit(&ag->replay, hdr.sender, hdr.seq);
    }
    if (rc < 0) {
        ag->stats.mismatched += rc == VIGIL_ERR_MISMATCH;
        ag->stats.rx_rejected++;
        ag->stats.last_error = rc;
        return rc;
    }
    ag->stats.rx_ok++;
    return VIGIL_OK;
}

#if VIGIL_AGENT_GRID
/* Grid mission: fly to the centre of the committed cell; on arrival take
 * the next decision (Algorithm 1: the cell is committed, u raised and an
 * INTENT queued before the UAV moves, Remark 1). */
static struct vigil_pt cell_centre(const struct vigil_agent *ag, uint16_t c)
{
    const struct vigil_agent_grid *at = &ag->m.g.at;
    uint16_t w = at->grid.w;
    struct vigil_pt q = {at->x0 + ((float)(c % w) + 0.5f) * at->cell,
                         at->y0 + ((float)(c / w) + 0.5f) * at->cell};
    return q;
}

static int grid_step(struct vigil_agent *ag, const struct vigil_pose *pose,
                     struct vigil_cmd *cmd)
{
    struct vigil_pt t = cell_centre(ag, ag->m.g.target);
    if (!ag->m.g.done &&
        hypotf(pose->x - t.x, pose->y - t.y) <= 0.05f * ag->m.g.at.cell) {
        uint16_t next = ag->m.g.target;
        int rc = vigil_grid_next(&ag->m.g.g, &ag->ws, &next);
        if (rc < 0) {
            return rc;
        }
        ag->m.g.done = (uint8_t)(rc == 1);
        ag->m.g.intent = (uint8_t)(rc == 0);
        ag->m.g.target = next;
        t = cell_centre(ag, next);
    }
    cmd->x = t.x;
    cmd->y = t.y;
    cmd->z = ag->cfg.z;
    cmd->speed = ag->cfg.vmax;
    cmd->mode = ag->m.g.done ? VIGIL_CMD_DONE : VIGIL_CMD_FLY;
    return VIGIL_OK;
}

#endif

int vigil_agent_step(struct vigil_agent *ag, uint32_t now_ms,
                     const struct vigil_pose *pose, struct vigil_cmd *cmd)
{
    if (ag == NULL || pose == NULL || cmd == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (!isfinite(pose->x * 0.0f + pose->y * 0.0f + pose->z * 0.0f)) { /* see check_common */
        return VIGIL_ERR_NONFINITE;
    }
    if (!ag->started) {
        int rc = start(ag, pose);
        if (rc < 0) {
            return rc;
        }
        /* timers start expired: beacon and info are due at once, and no
         * neighbour has been heard */
        ag->last_step_ms = now_ms;
        ag->last_beacon_ms = now_ms - ag->cfg.beacon_ms;
        ag->last_info_ms = now_ms - ag->cfg.info_ms;
        ag->last_contact_ms = now_ms - ag->cfg.contact_ms;
#if VIGIL_AGENT_GRID
        if (IS_GRID(ag)) {
            ag->m.g.credit_ms = now_ms;
        }
#endif
    }
    ag->pose = *pose;
    if (ag->leaving) {
        const struct vigil_cmd hold = {pose->x, pose->y, pose->z, 0.0f, VIGIL_CMD_HOLD};
        *cmd = hold;
        return VIGIL_OK;
    }
#if VIGIL_AGENT_GRID
    if (ag->cfg.mission == VIGIL_MISSION_GRID) {
        return grid_step(ag, pose, cmd);
    }
#endif
    /* Track the position along the path near where we were, so that a
     * neighbouring lane of a back-and-forth sweep is never mistaken for
     * ours. */
    float dt = (float)(uint32_t)(now_ms - ag->last_step_ms) * 0.001f;
    ag->last_step_ms = now_ms;
    const struct vigil_patrol_view *me = &ag->m.p.patrol.me;
    float travel = me->vmax * fminf(dt, 60.0f);
    float pred = me->s + (float)me->dir * travel;
    float win = travel + ag->cfg.rcomm;
    struct vigil_pt q = {pose->x, pose->y};
    float s = vigil_path_track(&ag->m.p.path, q, pred - win, pred + win, pred);
#if VIGIL_AGENT_RESPOND
    int8_t dir = 1;
    float stop = 0.0f;
    int away = (ag->cfg.caps & VIGIL_CAP_RESPOND) != 0u &&
               respond_step(ag, now_ms, s, pose, &dir, &stop);
    if (!away) {
        dir = vigil_patrol_advance(&ag->m.p.patrol, s);
    }
#else
    int8_t dir = vigil_patrol_advance(&ag->m.p.patrol, s);
#endif
    /* The setpoint runs ahead along the path, but never past the next
     * vertex: cutting a corner would leave the corner's footprint
     * uncovered, and on an out-and-back spur shorter than the lookahead it
     * would fold back onto the UAV itself. */
    float ahead = fmaxf(LOOKAHEAD_MIN, LOOKAHEAD_S * me->vmax) * (float)dir;
    float corner = vigil_path_vertex_after(&ag->m.p.path, s, dir);
    if (fabsf(corner - s) < HANDOVER_M) {
        /* close enough: aim past it, so a position controller that slows
         * down onto its setpoint does not crawl into every corner */
        corner = vigil_path_vertex_after(&ag->m.p.path, corner, dir);
    }
    float goal = (s + ahead - corner) * (float)dir > 0.0f ? corner : s + ahead;
#if VIGIL_AGENT_RESPOND
    if (away && (goal - stop) * (float)dir > 0.0f) {
        goal = stop; /* the route ends at the point nearest the event */
    }
#endif
    struct vigil_pt t = vigil_path_at(&ag->m.p.path, goal);
    const struct vigil_cmd fly = {t.x, t.y, ag->cfg.z, me->vmax, VIGIL_CMD_FLY};
    *cmd = fly;
    return VIGIL_OK;
}

static int seal(struct vigil_agent *ag, uint8_t kind, const uint8_t *pl, int n,
                uint8_t *buf, size_t cap)
{
    const struct vigil_wire_key *key = ag->has_key ? &ag->key : NULL;
    int len = vigil_wire_seal(key, kind, ag->cfg.id, ag->seq, pl, (size_t)n, buf, cap);
    if (len > 0) {
        ag->seq++;
        ag->stats.tx++;
    }
    return len;
}

#if VIGIL_AGENT_GRID
/* Grid mission frames: a fresh INTENT at once, then every beacon period
 * one GRID chunk (round-robin over the counters) and the INTENT again, so
 * lost frames are made good and late joiners catch up. */
static int grid_tx(struct vigil_agent *ag, uint8_t *pl, size_t plcap, uint8_t *buf,
                   size_t cap, uint32_t now)
{
    struct vigil_grid *g = &ag->m.g.g;
    int periodic = (uint32_t)(now - ag->last_beacon_ms) >= ag->cfg.beacon_ms;
    if (periodic && !ag->m.g.intent) {
        uint16_t idx = vigil_grid_sync_next(g);
        int n = vigil_grid_chunk_encode(g, idx, pl, plcap);
        int len = n < 0 ? n : seal(ag, VIGIL_FRAME_GRID, pl, n, buf, cap);
        if (len > 0) {
            ag->last_beacon_ms = now;
            ag->m.g.intent = 1u;
        }
        return len;
    }
    if (ag->m.g.intent) {
        int n = vigil_grid_intent_encode(g, pl, plcap);
        int len = n < 0 ? n : seal(ag, VIGIL_FRAME_INTENT, pl, n, buf, cap);
        if (len > 0) {
            ag->m.g.intent = 0u;
        }
        return len;
    }
    return 0;
}

#endif

int vigil_agent_tx(struct vigil_agent *ag, uint8_t *buf, size_t cap, uint32_t now_ms)
{
    if (ag == NULL || buf == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (!ag->started) {
        return 0;
    }
    uint8_t pl[VIGIL_WIRE_PAYLOAD_MAX];
#if VIGIL_AGENT_GRID
    if (ag->cfg.mission == VIGIL_MISSION_GRID) {
        int len = grid_tx(ag, pl, sizeof pl, buf, cap, now_ms);
        if (len != 0) {
            return len;
        }
    } else
#endif
    if ((uint32_t)(now_ms - ag->last_beacon_ms) >= ag->cfg.beacon_ms) {
        const struct vigil_patrol_view *me = &ag->m.p.patrol.me;
        struct vigil_beacon b;
        memcpy(&b.x, &ag->pose, sizeof ag->pose);
        b.path_len = ag->m.p.patrol.cfg.length;
        memcpy(&b.s, &me->s, VIGIL_PATROL_VIEW_SPAN);
        b.dir = me->dir;
#if VIGIL_AGENT_RESPOND
        /* the capability (agent.h); caps is 0 in a build that cannot respond */
        b.flags = (uint8_t)(me->flags | ((ag->cfg.caps & VIGIL_CAP_RESPOND) ? VIGIL_BEACON_RESPONDER : 0u));
#else
        b.flags = me->flags;
#endif
        int n = vigil_beacon_encode(&b, pl, sizeof pl);
        int len = n < 0 ? n : seal(ag, VIGIL_FRAME_BEACON, pl, n, buf, cap);
        /* the period is spent even if the beacon could not be built, so a
         * failure here (never seen: meet keeps the state encodable) is
         * counted and cannot hold back the INFO frames */
        ag->last_beacon_ms = now_ms;
        if (len > 0) {
            return len;
        }
        ag->stats.tx_errors++;
    }
    if (in_contact(ag, now_ms) &&
        (uint32_t)(now_ms - ag->last_info_ms) >= ag->cfg.info_ms) {
        uint16_t cursor = ag->info_cursor;
        int n = vigil_info_chunk_encode(&ag->info, &cursor, pl, sizeof pl);
        if (n < 0) {
            return n;
        }
        int len = seal(ag, VIGIL_FRAME_INFO, pl, n, buf, cap);
        if (len > 0) {
            ag->info_cursor = cursor;
            ag->last_info_ms = now_ms;
        }
        return len;
    }
    return 0;
}

int vigil_agent_detect(struct vigil_agent *ag, uint16_t event_id, float x, float y,
                       uint32_t now_ms)
{
    if (ag == NULL) {
        return VIGIL_ERR_INVAL;
    }
    struct vigil_event e = {
        .id = event_id, .by = ag->cfg.id, .t_ms = now_ms, .x = x, .y = y,
    };
    int rc = vigil_info_note(&ag->info, &e);
    if (rc >= 0) {
        /* the paper's info flag: element id mod VIGIL_INFO_LEN goes to 1 */
        uint8_t *flag = &ag->info.v[event_id % VIGIL_INFO_LEN];
        if (*flag == 0u) {
            *flag = 1u;
        }
    }
    return rc;
}

int vigil_agent_set_speed(struct vigil_agent *ag, float vmax)
{
    if (ag == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (IS_GRID(ag)) {
        if (!isfinite(vmax) || !(vmax > 0.0f) || vmax > VIGIL_SPEED_MAX) {
            return VIGIL_ERR_RANGE;
        }
        ag->cfg.vmax = vmax;
        return VIGIL_OK;
    }
    return vigil_patrol_set_speed(&ag->m.p.patrol, vmax);
}

void vigil_agent_leave(struct vigil_agent *ag)
{
    VIGIL_ASSERT(ag != NULL);
    ag->leaving = 1u;
    if (ag->cfg.mission == VIGIL_MISSION_PATROL) {
        vigil_patrol_leave(&ag->m.p.patrol);
    }
}

const struct vigil_patrol_view *vigil_agent_view(const struct vigil_agent *ag)
{
    VIGIL_ASSERT(ag != NULL);
    if (ag->cfg.mission != VIGIL_MISSION_PATROL || !ag->started) {
        return NULL;
    }
    return &ag->m.p.patrol.me;
}

const struct vigil_grid *vigil_agent_grid(const struct vigil_agent *ag)
{
    VIGIL_ASSERT(ag != NULL);
#if VIGIL_AGENT_GRID
    return ag->cfg.mission == VIGIL_MISSION_GRID ? &ag->m.g.g : NULL;
#else
    (void)ag;
    return NULL;
#endif
}

const struct vigil_info *vigil_agent_info(const struct vigil_agent *ag)
{
    VIGIL_ASSERT(ag != NULL);
    return &ag->info;
}

const struct vigil_agent_stats *vigil_agent_stats(const struct vigil_agent *ag)
{
    VIGIL_ASSERT(ag != NULL);
    return &ag->stats;
}
