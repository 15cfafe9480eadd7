/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/respond.h - the harness side of responding to events (issue 13;
 * the core side is "Responding to events" in include/vigil/agent.h).
 *
 * Scenario: `respond = 1` in a [uav] block makes that UAV a responder
 * (VIGIL_CAP_RESPOND); `[agent] dwell = S` and `lease = S` set every
 * responder's dwell time and claim lease. In a scenario with a responder,
 * every intruder is an event that needs a response. Responders run as
 * in-process agents only (the world reads their state after each step);
 * --distributed and --target refuse a scenario with responders.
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
 * The report (respond_report) puts the cooperative run next to the
 * non-cooperative baseline (no radio: a responder learns an event only by
 * flying over it itself) and against a twin run of the same scenario with
 * no responder (same seed), for what responding cost the patrol: the max
 * area idleness over the response window.
 */
#ifndef HOST_SIM_RESPOND_H
#define HOST_SIM_RESPOND_H

#include <stdio.h>
#include "scenario.h"

struct world;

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
};

struct respond {
    int on;              /* the scenario has a responder */
    struct resp_event ev[SIM_MAX_INTRUDERS];
    struct resp_uav *u;  /* n */
    struct resp_seen *seen; /* n x SIM_MAX_INTRUDERS */
    double t_first_leave, t_last_rejoin; /* < 0: none */
    FILE *f_track;       /* respond_track.csv: responders' positions while away */
};

/* The scenario has a responder. */
int respond_wanted(const struct sim_scenario *sc);
/* A copy of sc with no responder (the twin run). */
void respond_strip(const struct sim_scenario *sc, struct sim_scenario *out);

/* After world_init's own work. Returns 0, or -1 with w->errmsg. */
int respond_init(struct world *w);
/* After the agents' step of the tick. */
void respond_tick(struct world *w);
void respond_free(struct world *w);
/* Checked close of respond_track*.csv (world_close_outputs, world.h):
 * 0, or -1 with the file named on stderr. */
int respond_close_outputs(struct world *w);

/* Summary (f) and results.txt keys (r); twin: the same scenario without
 * responders, or NULL. */
void respond_report(const struct world *c, const struct world *nc,
                    const struct world *twin, FILE *f, FILE *r);
/* respond.csv: per mode, UAV and intruder the times of seen, claimed,
 * resolved (the event time line figure). */
void respond_write_timeline(const struct world *c, const struct world *nc, FILE *f);

#endif
