/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/respond.h - the harness side of responding to events (the core
 * side is "Responding to events" in include/vigil/agent.h).
 *
 * Scenario: `respond = 1` in a [uav] block makes that UAV a responder
 * (VIGIL_CAP_RESPOND); `[agent] dwell = S` and `lease = S` set every
 * responder's dwell time and claim lease. In a scenario with a responder,
 * every intruder is an event that needs a response. Responders run as
 * in-process agents, in --distributed vigil-nodes and on emulated flight
 * images (the world reads what the record needs of each agent after its
 * step, struct resp_agent: a node sends it in its DONE, the image in its
 * tick reply).
 *
 * Per tick (after the agents' step) respond_tick() reads every agent's
 * event table and response state and records, per intruder: when the first
 * responder knew it, the first claim, the arrival, the resolution, and how
 * many resolutions were made; per UAV and intruder when its table first
 * showed it seen, claimed and resolved. A responder that leaves is a
 * disturbance of the team (leave), its rejoin another (join), so the
 * convergence after the rejoin is measured like any other; while away it
 * is left out of the segment and partition errors (like a leaving UAV).
 *
 * The record sees the world through the small structs below and nothing
 * else: at init what the run is (struct respond_cfg), per tick what each
 * UAV's agent says and its position (struct resp_view, filled by the
 * world), and for the
 * report the finished run's times (struct resp_run). A responder's leave
 * and rejoin go back to the world as queued disturbances (struct
 * resp_dist), which the world drains after respond_tick.
 *
 * The report (respond_report) puts the cooperative run next to the
 * non-cooperative baseline (no radio: a responder learns an event only by
 * flying over it itself) and against a twin run of the same scenario with
 * no responder (same seed), for what responding cost the patrol: the max
 * area idleness over the response window.
 */
#ifndef HOST_SIM_RESPOND_H
#define HOST_SIM_RESPOND_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include "metrics.h"
#include "scenario.h"
#include "vigil/agent.h"

struct resp_event {
    double t_resp_know;  /* a responder's table first held it; < 0 never */
    int know_by;
    double t_claim;      /* first claim seen in any table; < 0 never */
    int claim_by;
    double t_arrive;     /* first responder to reach it (dwell) */
    int arrive_by;
    double t_resolve;    /* first table showing it resolved */
    int resolve_by;
    double t_rejoin;     /* the resolving responder rejoined the patrol */
    int n_resolutions;   /* resolutions made by responders (exactly one expected) */
    int n_claims;        /* claims made (takeovers included) */
    int n_yields;        /* responses abandoned to another holder */
};

/* When a UAV's table first showed an intruder in each phase. */
struct resp_seen {
    double t[3];         /* seen, claimed, resolved; < 0 not yet */
};

struct resp_uav {
    int phase;           /* VIGIL_RESP_* after the last step */
    int ev;              /* intruder index of the response, -1 none */
    unsigned claims, resolved, yielded;
    uint8_t away;        /* away from the patrol, out of the segment error */
};

/* What the record needs to know of the run (respond_init). */
struct respond_cfg {
    const struct sim_scenario *sc;
    int n;                   /* UAV slots, in sc->uav order */
    const char *outdir;      /* NULL: no files */
    const char *suffix;      /* file name suffix */
    int n_in;                /* intruders, in the world's order */
    const int *in_id;        /* n_in intruder ids */
};

/* What the record reads of one agent after its step (respond_read): the
 * same in-process and from a vigil-node's DONE. */
struct resp_agent {
    int32_t life[SIM_MAX_INTRUDERS]; /* intruder k's life word in its info; -1 absent */
    int phase;                       /* vigil_agent_responding */
    uint16_t ev;                     /* the event it responds to */
    uint32_t claims, resolved, yielded; /* vigil_agent_stats */
};

/* Fill out from the agent, for the n_in intruders in_id (respond_cfg's). */
void respond_read(const struct vigil_agent *ag, const int *in_id, int n_in,
                  struct resp_agent *out);

/* One UAV after the agents' step of a tick, filled by the world. */
struct resp_view {
    const struct resp_agent *st; /* NULL: not flying (not joined, failed or left) */
    float x, y;
};

/* A responder's leave (SIM_EV_LEAVE) or rejoin (SIM_EV_JOIN): a
 * disturbance of the team for the world to record, UAV by id. */
struct resp_dist {
    int kind, uav;
};

struct respond {
    int on;              /* the scenario has a responder */
    struct resp_event ev[SIM_MAX_INTRUDERS];
    struct resp_uav *u;  /* n */
    struct resp_seen *seen; /* n x SIM_MAX_INTRUDERS */
    double t_first_leave, t_last_rejoin; /* < 0: none */
    FILE *f_track;       /* respond_track.csv: responders' positions while away */
    const struct sim_scenario *sc;
    int n, n_in;
    int in_id[SIM_MAX_INTRUDERS];
    const char *outdir, *suffix;
    struct resp_view *view; /* n: the world fills it before respond_tick */
    struct resp_dist *dq;   /* n: the tick's disturbances, oldest first */
    int n_dq;               /* the world drains them and sets it to 0 */
};

/* The scenario has a responder. */
int respond_wanted(const struct sim_scenario *sc);
/* A copy of sc with no responder (the twin run). */
void respond_strip(const struct sim_scenario *sc, struct sim_scenario *out);

/* Returns 0, or -1 with a message in err (cap bytes). The strings and the
 * scenario of cfg must outlive R. */
int respond_init(struct respond *R, const struct respond_cfg *cfg, char *err, size_t cap);
/* After the agents' step of the tick at t s, R->view filled; sample: the
 * tick is a sample tick (respond_track.csv). Queues disturbances in R->dq. */
void respond_tick(struct respond *R, double t, int sample);
/* 1 if UAV slot i is away from the patrol responding. */
int respond_away(const struct respond *R, int i);
void respond_free(struct respond *R);
/* Checked close of respond_track*.csv: 0, or -1 with the file named on
 * stderr. */
int respond_close_outputs(struct respond *R);

/* An intruder of a finished run, as the report reads it. */
struct resp_intruder {
    int id;
    double t_appear, t_detect; /* s; t_detect < 0: never */
    double bound;              /* eq. (18) bound at the first detection */
};

/* A finished run, as the report reads it (the world fills it). */
struct resp_run {
    const struct respond *R;
    const struct sim_scenario *sc;
    int n;                     /* UAV slots */
    double t_end;              /* s, the end of the run */
    const struct sample *smp;  /* the time series */
    int n_smp;
    const struct disturbance *dist;
    int n_dist;
    int n_in;
    struct resp_intruder in[SIM_MAX_INTRUDERS];
};

/* Summary (f) and results.txt keys (r) of the cooperative run c next to
 * the baseline nc and the twin (the same scenario without responders);
 * nc and twin may be NULL. */
void respond_report(const struct resp_run *c, const struct resp_run *nc,
                    const struct resp_run *twin, FILE *f, FILE *r);
/* respond.csv: per mode, UAV and intruder the times of seen, claimed,
 * resolved (the event time line figure). */
void respond_write_timeline(const struct resp_run *c, const struct resp_run *nc, FILE *f);

#endif
