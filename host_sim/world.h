/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/world.h - the world of one run: clock, scenario events, vehicles,
 * radio medium, metrics, logs. It drives one firmware agent per UAV, either
 * in this process (frames sent go through LCM memq://) or in vigil-node
 * processes over any LCM provider (udpm://) with the lockstep protocol of
 * lockstep.h.
 *
 * Tick k (dt = tick_ms), in this order, identically in both modes:
 *   1. scenario events due at k (join or rejoin, silent failure, leave,
 *      speed, intruder; see scenario.h for the timelines allowed), then
 *      distributed rejoins of restarted nodes
 *   2. frames due at k are handed to their receivers (radio order; the
 *      tampering medium, tamper.h, may rewrite them or add frames)
 *   3. a live UAV whose footprint covers an intruder it has not reported
 *      gets one detection (one per UAV per tick)
 *   4. every live UAV runs sim_agent_step (sim_agent.h: detection, step,
 *      frames out) with its pose; the responders' record (respond.h) reads
 *      the agents
 *   5. the radio gates those frames on the send-time positions (due k + 1..)
 *   6. vehicles fly one dt towards their setpoints (first-order kinematics,
 *      speed min(cmd.speed, vmax)); footprints mark the area; metrics
 *
 * A caller holds a world by value (its layout is in world_int.h, included
 * at the end) and uses it only through the functions here; the world's
 * own files (world*.c) and the output writer (output.c) read its fields.
 */
#ifndef HOST_SIM_WORLD_H
#define HOST_SIM_WORLD_H

#include <stdint.h>
#include <stdio.h>

#include "prof.h"

struct world;
struct sim_scenario;
struct radio;
struct qb_opts;

struct world_opts {
    int coop;               /* 0: non-cooperative baseline (no radio) */
    const char *lcm_url;    /* NULL: memq:// */
    int remote;             /* 1: agents live in vigil-node processes */
    int nodes;              /* distributed: nodes this process starts (hello wait) */
    const char *control_key; /* distributed: key file of the control messages, or NULL */
    int no_windows;         /* distributed: every clock grants one tick (lockstep) */
    const char *outdir;     /* NULL: no files */
    const char *suffix;     /* file name suffix ("" or "_noncoop") */
    int write_log;          /* LCM event log */
    int progress;           /* progress line on stderr */
    double duration;        /* > 0: override the scenario's */
    int prof;               /* 1: count core / harness time (world_prof, prof.h) */
    const struct qb_opts *target; /* in-process: UAVs on emulated MCUs, or NULL */
};

#define WORLD_PROGRESS_S 1.0      /* progress line period (wall s) when stderr is not a terminal */

/* sc must outlive w. Returns 0, or -1 with world_error(w). */
int world_init(struct world *w, const struct sim_scenario *sc,
               const struct world_opts *o);
/* Run to the end (or stop on a fatal error). Returns 0 or -1 (world_error). */
int world_run(struct world *w);
/* One tick; returns 0 or -1. */
int world_tick(struct world *w);
/* Compute convergence times (after the run). A disturbance has converged
 * after d s when, from d s after it until the next disturbance (at least
 * converge_hold s), the segment error stays below converge_eps / N and the
 * partition error below converge_eps, N being the live UAVs of each
 * sample: the segment error is relative to L while each UAV's expected
 * segment is about L / N, so a fixed threshold would accept a whole
 * missing UAV once N >= 1 / eps (30 UAVs at eps 0.05). */
void world_finish(struct world *w);
/* Distributed: tell the nodes the run is over (a quit clock, 3 times). */
void world_stop_nodes(struct world *w);
/* Distributed: control.txt, the control channel's refusals by kind, for
 * the run and per UAV (world_lcm.c). Returns 0, or -1 on a write error. */
int world_control_report(const struct world *w, FILE *f);
/* Distributed: messages to the world refused, every kind and UAV. */
uint64_t world_control_refused(const struct world *w);
/* Checked close of what the run wrote as it went (tracks*.csv,
 * idleness*.csv, the event log, respond_track*.csv, target.txt; see
 * outfile.h); call it before reporting success. Returns 0, or -1 with
 * every failed file named on stderr. */
int world_close_outputs(struct world *w);
/* Frees everything; closes whatever is left open without a check (the
 * error paths). */
void world_free(struct world *w);

/* The first fatal error ("" if none). */
const char *world_error(const struct world *w);
/* Ticks run so far, and ticks of the whole run. */
int32_t world_ticks(const struct world *w);
int32_t world_length(const struct world *w);
/* Simulated seconds of the whole run. */
double world_duration(const struct world *w);
/* The radio medium (radio_describe, its counters in st). */
const struct radio *world_radio(const struct world *w);
/* Time split counters (opts.prof); world_set_prof switches counting. */
const struct world_prof *world_prof(const struct world *w);
void world_set_prof(struct world *w, int on);
/* What went through the transport. */
struct world_traffic {
    uint64_t frames_out;     /* frames the agents produced */
    uint64_t lcm_pub;        /* LCM messages published by this process */
    uint64_t lcm_handled;    /* ... and handled */
    uint64_t log_events;     /* event-log records written */
};
struct world_traffic world_traffic(const struct world *w);
/* The same run without responders, for the responders' report. */
void world_set_twin(struct world *w, const struct world *twin);
/* [autopilot]: the same run with kind = ideal, for the report. */
void world_set_ap_twin(struct world *w, const struct world *twin);

/* Summary lines of the world's own (tamper, lost nodes, events): to f
 * (summary.txt) and r (results.txt). */
void world_report(const struct world *w, FILE *f, FILE *r);
/* The responders' report (respond.h) of c next to the baseline nc (or
 * NULL) and the twin, if one was set; and respond.csv. */
void world_respond_report(const struct world *c, const struct world *nc, FILE *f, FILE *r);
void world_respond_timeline(const struct world *c, const struct world *nc, FILE *f);
/* The area idleness over the summary's window ([metrics] warmup,
 * metrics.h struct area_window). */
struct area_window;
void world_idle_window(const struct world *w, struct area_window *out);
/* The window's start (s; < 0: each cell from its first visit). */
double world_warmup(const struct world *w);

#include "world_int.h"

#endif
