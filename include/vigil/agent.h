/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/agent.h - one UAV's mission logic: the single object a flight
 * firmware (or the host harness) drives.
 *
 * The agent composes path + patrol + info + wire (and, for search
 * missions, grid). It never reads a clock, a radio or a sensor itself: the
 * caller feeds time, the vehicle's pose and received frames in, and takes
 * setpoints and frames out. It never learns a teammate's position except
 * from frames.
 *
 * Typical loop (10 Hz):
 *     for each frame heard:   vigil_agent_rx(ag, buf, len, now)
 *     vigil_agent_step(ag, now, &pose, &cmd);      fly towards cmd
 *     while ((n = vigil_agent_tx(ag, buf, sizeof buf, now)) > 0) radio_send(buf, n)
 *     if the camera saw something: vigil_agent_detect(ag, id, x, y, now)
 *
 * Storage: struct vigil_agent is caller-allocated (see `make size` for its
 * size); it holds no pointers into caller memory after init returns, except
 * a grid mission's PatrolGRAPH* table (vigil_agent_grid.grid.p), which must
 * outlive the agent.
 * Time: uint32_t milliseconds from any origin; comparisons are wrap-safe.
 * Units: metres in the mission frame, m/s, radians.
 * Trust: a refused frame changes nothing but the counters; accepted frames
 * are bounded in what they can change (docs/security.md).
 *
 * Method (trust, bounded grid merges, responding to events):
 * docs/design/agent.md; integration into a firmware: docs/integration.md.
 */
#ifndef VIGIL_AGENT_H
#define VIGIL_AGENT_H

#include <stddef.h>
#include <stdint.h>
#include "vigil/config.h"
#include "vigil/grid.h"
#include "vigil/info.h"
#include "vigil/path.h"
#include "vigil/patrol.h"
#include "vigil/rng.h"
#include "vigil/wire.h"

#ifdef __cplusplus
extern "C" {
#endif

#define VIGIL_MISSION_PATROL 1u /* patrol a closed path (coverage/perimeter) */
#define VIGIL_MISSION_GRID 2u   /* real-time grid search, then home */

/* Grid search mission: the grid and where it lies. Cell (col, row), index
 * row * w + col, has its centre at (x0 + (col + 0.5) cell, y0 + (row + 0.5)
 * cell). grid.id is ignored: the agent uses id - 1 (so agent ids 1 ..
 * VIGIL_GRID_MAX_UAVS). grid.blocked is read during init only; grid.p (the
 * PatrolGRAPH* table, if any) must outlive the agent. */
struct vigil_agent_grid {
    struct vigil_grid_config grid;
    float cell;   /* cell side, metres, > 0 */
    float x0, y0; /* corner of cell (0, 0), metres */
};

/* Capabilities (vigil_agent_cfg.caps). Every UAV detects and relays; a
 * responder can also act on an event. The bit goes out in the beacon
 * (VIGIL_BEACON_RESPONDER). */
#define VIGIL_CAP_RESPOND 1u

/* Responding (VIGIL_CAP_RESPOND, in a VIGIL_AGENT_RESPOND build, patrol
 * missions): the first responder to learn of an open event claims it,
 * leaves the patrol announced, flies along the path to the point nearest
 * the event, dwells dwell_ms, resolves it and rejoins where it is. A claim
 * neither moved forward nor refreshed by its holder for lease_ms lapses
 * and may be taken over; only a holder heard as a responder refreshes its
 * claim with its frames. Rules: docs/design/agent.md. */
struct vigil_agent_cfg {
    uint16_t id;          /* 1..65534, unique in the team */
    uint8_t mission;      /* VIGIL_MISSION_* */
    uint8_t division;     /* VIGIL_DIV_PAPER or VIGIL_DIV_FAST */
    float vmax;           /* max speed, m/s, (0, 100] */
    float z;              /* flight altitude, m */
    float rcomm;          /* radio range, m; sets the contact span (> 0) */
    const struct vigil_path *path; /* patrol: the path; copied at init */
    const struct vigil_agent_grid *grid; /* grid: the grid; copied at init */
    float s0;             /* start position along the path, m; < 0: nearest
                             point of the path to the first pose given */
    int8_t dir0;          /* +1 / -1; 0: drawn from the seed */
    uint32_t beacon_ms;   /* beacon period, ms (> 0) */
    uint32_t info_ms;     /* info chunk period while in contact, ms (> 0) */
    uint32_t contact_ms;  /* a neighbour counts as in contact this long
                             after its last beacon, ms (> 0) */
    const struct vigil_wire_key *key; /* team key, or NULL: no MAC */
    uint64_t seed;        /* PRNG seed (tie-breaks, initial direction) */
    uint32_t seq0;        /* first frame sequence number (0 means 1). In a
                             keyed team, teammates refuse sequence numbers
                             they have seen, so a UAV that reboots must not
                             start again from 1: put a persisted boot count
                             in the high bits, e.g. seq0 = boot << 20. */
    uint8_t caps;         /* VIGIL_CAP_*; VIGIL_CAP_RESPOND needs a patrol
                             mission and a VIGIL_AGENT_RESPOND build */
    uint32_t dwell_ms;    /* responder: time at the event before resolving */
    uint32_t lease_ms;    /* responder: claim lease; 0: VIGIL_CLAIM_LEASE_MS */
};

struct vigil_pose {
    float x, y, z; /* metres, mission frame */
};

#define VIGIL_CMD_FLY 1u  /* fly towards (x, y, z) at `speed` */
#define VIGIL_CMD_HOLD 2u /* hover (left the mission) */
#define VIGIL_CMD_DONE 3u /* grid search complete, back at the start: land */

struct vigil_cmd {
    float x, y, z; /* setpoint, metres */
    float speed;   /* m/s */
    uint8_t mode;  /* VIGIL_CMD_* */
};

/* Statistics, for logs and tests. */
struct vigil_agent_stats {
    uint32_t rx_ok;        /* frames accepted */
    uint32_t rx_rejected;  /* frames rejected (any reason) */
    uint32_t tx;           /* frames produced */
    uint32_t contacts;     /* beacons from neighbours accepted */
    uint32_t divisions;    /* divisions applied (patrol) */
    uint32_t grid_merged;  /* counters raised by received GRID/INTENT */
    uint32_t grid_clipped; /* GRID/INTENT raises cut by the merge bound */
    uint32_t info_refused; /* INFO raises deferred and sightings refused
                              (full table), see info.h */
    uint32_t mismatched;   /* beacons from another build (VIGIL_ERR_MISMATCH) */
    uint32_t tx_errors;    /* frames that could not be built (never expected) */
    uint32_t claims;       /* events this responder claimed (takeovers included) */
    uint32_t takeovers;    /* of which lapsed claims taken over */
    uint32_t resolved;     /* events this responder resolved */
    uint32_t yielded;      /* responses abandoned: another holds the event */
    int32_t last_error;    /* code of the last rejected frame */
};

struct vigil_agent {
    /* internal; do not touch fields, use the accessors. Small, often used
     * fields first and the large path and grid tables last, so that the
     * code reaches every hot field with short offsets. */
    struct vigil_agent_cfg cfg;
    struct vigil_wire_key key;
    uint8_t has_key;
    uint8_t started;     /* patrol state initialised (first step seen) */
    uint8_t leaving;
    uint32_t seq;        /* next sequence number */
    uint32_t last_step_ms;
    uint32_t last_beacon_ms;
    uint32_t last_info_ms;
    uint32_t last_contact_ms;
    uint16_t info_cursor;
    struct vigil_rng rng;
    struct vigil_pose pose;
    struct vigil_agent_stats stats;
    struct vigil_info info;
    struct vigil_replay replay;
#if VIGIL_AGENT_RESPOND
    struct {
        uint8_t phase;     /* VIGIL_RESP_* */
        uint16_t ev;       /* the event */
        uint32_t life;     /* our claim (info.h life cycle) */
        float goal;        /* where on the path we go, m */
        uint32_t t0;       /* dwell start, ms */
        /* leases, per table slot: the event, its life key, when it last
         * moved forward or was sent by its holder */
        uint16_t lid[VIGIL_EVENT_MAX];
        uint32_t lkey[VIGIL_EVENT_MAX];
        uint32_t lms[VIGIL_EVENT_MAX];
        uint8_t lresp[VIGIL_EVENT_MAX]; /* holder heard as a responder since */
    } r;
#endif
    union {
        struct {
            struct vigil_patrol patrol;
            struct vigil_path path;
        } p; /* VIGIL_MISSION_PATROL */
#if VIGIL_AGENT_GRID
        struct {
            struct vigil_agent_grid at;
            uint16_t target;   /* cell flying to */
            uint8_t intent;    /* an INTENT is waiting to be sent */
            uint8_t done;
            uint32_t credit_ms; /* mission start (first step), for the merge credit */
            struct vigil_grid g;
        } g; /* VIGIL_MISSION_GRID */
#endif
    } m;
#if VIGIL_AGENT_GRID
    /* BFS scratch of the grid mission, outside the union so that a grid
     * init that fails (it uses this as scratch) leaves a live patrol
     * mission's path intact; meaningless between calls */
    struct vigil_grid_ws ws;
#endif
};

/* Initialise from cfg (copied, path included). Returns 0 or a negative
 * code naming the bad field class (VIGIL_ERR_ID, _RANGE, _INVAL,
 * _NONFINITE, _INFEASIBLE for a grid whose free cells are not connected).
 * On error *ag is untouched, but for its grid BFS scratch (ag->ws), which a
 * grid config's reachability check uses. */
VIGIL_CHECK int vigil_agent_init(struct vigil_agent *ag,
                                 const struct vigil_agent_cfg *cfg);

/* A frame heard on the radio. Returns 0 if accepted, or the decoder's
 * negative code; a rejected frame leaves all state untouched except the
 * rejection counters in the stats. */
VIGIL_CHECK int vigil_agent_rx(struct vigil_agent *ag, const uint8_t *frame,
                               size_t len, uint32_t now_ms);

/* Decide: given the current pose, write the next setpoint to *cmd.
 * Returns 0 or VIGIL_ERR_INVAL / _NONFINITE (bad pose; *cmd untouched). */
VIGIL_CHECK int vigil_agent_step(struct vigil_agent *ag, uint32_t now_ms,
                                 const struct vigil_pose *pose,
                                 struct vigil_cmd *cmd);

/* Next frame to send, written to buf (cap >= VIGIL_FRAME_MAX is always
 * enough). Returns its length, 0 when there is nothing to send now, or
 * VIGIL_ERR_NOSPC. Call repeatedly until it returns 0. */
VIGIL_CHECK int vigil_agent_tx(struct vigil_agent *ag, uint8_t *buf, size_t cap,
                               uint32_t now_ms);

/* The monitoring module saw event `event_id` at (x, y). Returns 1 if new,
 * 0 if already known, or a negative code. */
VIGIL_CHECK int vigil_agent_detect(struct vigil_agent *ag, uint16_t event_id,
                                   float x, float y, uint32_t now_ms);

/* Responding (VIGIL_CAP_RESPOND): VIGIL_RESP_IDLE (patrolling), _GOING (on the
 * way to event *ev), _DWELL (at it). */
#define VIGIL_RESP_IDLE 0
#define VIGIL_RESP_GOING 1
#define VIGIL_RESP_DWELL 2
int vigil_agent_responding(const struct vigil_agent *ag, uint16_t *ev);

/* Mission events. */
VIGIL_CHECK int vigil_agent_set_speed(struct vigil_agent *ag, float vmax);
void vigil_agent_leave(struct vigil_agent *ag);

/* Read-only views. vigil_agent_view: NULL unless a patrol mission has
 * started; vigil_agent_grid: NULL unless a grid mission. */
const struct vigil_patrol_view *vigil_agent_view(const struct vigil_agent *ag);
const struct vigil_grid *vigil_agent_grid(const struct vigil_agent *ag);
const struct vigil_info *vigil_agent_info(const struct vigil_agent *ag);
const struct vigil_agent_stats *vigil_agent_stats(const struct vigil_agent *ag);

#ifdef __cplusplus
}
#endif

#endif
