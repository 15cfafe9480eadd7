/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/world.h - the world of one run: clock, scenario events, vehicles,
 * radio medium, metrics, logs. It drives one firmware agent per UAV, either
 * in this process (frames sent go through LCM memq://) or in vigil-node
 * processes over any LCM provider (udpm://) with the lockstep tick
 * protocol below.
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
 *      frames out) with its pose
 *   5. the radio gates those frames on the send-time positions (due k + 1..)
 *   6. vehicles fly one dt towards their setpoints (first-order kinematics,
 *      speed min(cmd.speed, vmax)); footprints mark the area; metrics
 *
 * Distributed protocol. Two LCM instances, so no process hears traffic it
 * does not need: "down" (the --lcm URL) world -> nodes: VIGIL_RX_<id>
 * (frame_t, one per delivery) then VIGIL_CLOCK (clock_t: active slots,
 * poses, frames to expect, detections, speed / leave commands, boot
 * counts, the seed and the scenario file's hash); "up" (the same URL with
 * port + 1, sim_up_url) nodes -> world: VIGIL_DONE (done_t: setpoint,
 * state, up to 4 of its frames inline, the frame count), VIGIL_TX (frame_t,
 * the 5th frame of a tick and later, dst = index in the tick) and
 * VIGIL_HELLO (a node process started). The world waits for every active
 * node's DONE and frames before step 5, so a distributed run computes
 * exactly what the in-process run computes, and logs frames in slot order.
 *
 * A node that has not answered WORLD_NODE_WAIT_MS after a clock is lost:
 * that UAV fails silently at that tick (a disturbance, reported as lost in
 * the summary) and the run goes on. A node process started later says
 * hello and rejoins at the next tick with a fresh agent (boot count + 1).
 * A node that hears no clock for NODE_WORLD_GONE_S (5 s, vigil_node.c)
 * exits 1 with a message: the world has gone.
 */
#ifndef HOST_SIM_WORLD_H
#define HOST_SIM_WORLD_H

#include <stdint.h>
#include <stdio.h>
#include <lcm/lcm.h>
#include <lcm/eventlog.h>

#include "metrics.h"
#include "sim_agent.h"
#include "tamper.h"
#include "prof.h"
#include "radio.h"
#include "respond.h"
#include "scenario.h"
#include "vigil/agent.h"
#include "vigil_batch_t.h"
#include "vigil_clock_t.h"
#include "vigil_frame_t.h"

struct qb;
struct qb_opts;

struct wuav {
    struct vigil_agent *ag;  /* in-process mode only (w->agents[slot]) */
    struct qb *qb;           /* in-process: an emulated UAV (qemu_bridge.h), or NULL */
    struct vigil_wire_key key;
    float pos[3];
    float vmax;
    uint8_t joined, failed, left, leaving;
    uint8_t lost;            /* distributed: its node stopped answering */
    uint8_t rejoin;          /* distributed: a new node said hello */
    uint8_t has_hello;       /* distributed: its node has said hello */
    uint32_t boot;           /* persisted boot count (reboots so far) */
    double t_lost;           /* s, when it was lost; < 0 never */
    uint8_t has_view;
    struct vigil_cmd cmd;
    float s, a, b, prev_s;
    int8_t dir;
    int32_t known;
    uint8_t reported[SIM_MAX_INTRUDERS];
    double t_know[SIM_MAX_INTRUDERS];  /* < 0: not yet */
    /* remote: commands for the next clock, frames staged this tick */
    int16_t det_id;
    float det_x, det_y, set_speed;
    int8_t do_leave;
    int16_t nrx;
    uint8_t (*stx)[RADIO_FRAME_MAX + 2];
    int nstx, capstx, gotstx;
    int got_done, want_tx;
    float set_speed_local;   /* in-process: speed command of this tick */
    uint32_t rx_ok, rx_rej;       /* this boot's agent counters */
    uint64_t rx_ok_base, rx_rej_base; /* earlier boots' */
    /* grid search */
    int gcell;               /* last cell reached, -1 none */
    double t_done;           /* reported VIGIL_CMD_DONE; < 0 not yet */
    uint32_t moves, home_moves;
    /* patrol: stuck detection (s unchanged while flying) */
    float stall_s, stall_pos;
    double stall_from, stall_max, stall_at;
    /* responding (respond.h): away from the patrol, out of the segment error */
    uint8_t away;
};

struct intruder {
    int id;
    float x, y;
    double t_appear;
    int active;
    double t_detect;   /* < 0: not yet */
    int by;            /* first detector's UAV id */
    double t_all;      /* every live UAV knows; < 0: not yet */
    int n_live_at_all;
    double bound;      /* eq. (18): N L / sum v at detection */
};

/* A disturbance of the team. Several in one tick are one disturbance
 * (the first one's kind and UAV, n_more others): each would otherwise get
 * an empty window up to the next and could never converge. */
struct disturbance {
    double t;
    int kind;          /* 0 start, SIM_EV_JOIN, _FAIL, _LEAVE, _SPEED */
    int uav;
    int n_more;        /* further disturbances in the same tick */
    int lost;          /* 1: a distributed node stopped answering */
    double conv;       /* s to converge; < 0: did not converge */
};

struct world_opts {
    int coop;               /* 0: non-cooperative baseline (no radio) */
    const char *lcm_url;    /* NULL: memq:// */
    int remote;             /* 1: agents live in vigil-node processes */
    const char *outdir;     /* NULL: no files */
    const char *suffix;     /* file name suffix ("" or "_noncoop") */
    int write_log;          /* LCM event log */
    int progress;           /* progress line on stderr */
    double duration;        /* > 0: override the scenario's */
    int prof;               /* 1: count core / harness time in w->prof (prof.h) */
    const struct qb_opts *target; /* in-process: UAVs on emulated MCUs, or NULL */
};

#define WORLD_NODE_WAIT_MS 4000   /* a node silent this long after a clock is lost */
#define WORLD_PROGRESS_S 1.0      /* progress line period (wall s) when stderr is not a terminal */
#define WORLD_HELLO_WAIT_MS 10000 /* every node must say hello before tick 0 */

struct world {
    const struct sim_scenario *sc;
    struct world_opts o;
    struct vigil_path path;
    float L, c, q;
    int n;
    struct wuav *u;
    struct vigil_agent *agents; /* apart from u[], which stays small and dense */
    int32_t *slot_of;        /* id -> slot, -1 */
    struct radio radio;
    struct tamper tamper;    /* hostile medium on top of the radio */
    int *ids;                /* n: UAV ids by slot (forged senders) */
    float (*pos)[3];
    uint8_t *live;
    lcm_t *lcm;              /* in-process frames; distributed: world -> nodes */
    lcm_t *lcm_up;           /* distributed: nodes -> world */
    int64_t cfg_hash;        /* distributed: hash of the scenario file */
    int memq;                /* the provider is memq:// */
    void *sub_tx, *sub_txb, *sub_done, *sub_hello; /* generated subscriptions */
    vigil_batch_t batch;     /* in-process frames of this tick, 32 a message */
    vigil_frame_t logf;      /* VIGIL_TX log record being encoded */
    vigil_clock_t clk;       /* distributed: the clock being sent */
    struct seg_view *sv;     /* n: the segments of a sample */
    int32_t tick, nticks;
    int sample_ticks;
    uint8_t ev_done[SIM_MAX_EVENTS];
    struct intruder in[SIM_MAX_INTRUDERS];
    int n_in;
    struct area_idle area;
    int grid;                /* 1: grid search mission */
    unsigned *gvisits;       /* arrivals per grid cell (all UAVs) */
    double t_cover;          /* every free cell reached D times; < 0 not yet */
    struct path_idle pidle;
    struct node_idle nodes;  /* patrolling_sim node idleness, nodes every c metres */
    int n_nodes;
    struct interf itf;       /* interferences (metrics.h) */
    struct sample *smp;
    int n_smp, cap_smp;
    struct disturbance *dist;
    int n_dist, cap_dist;
    FILE *f_tracks, *f_idle;
    lcm_eventlog_t *log;
    uint64_t log_write_err; /* event-log writes that failed (world_close_outputs) */
    /* counters */
    uint64_t rx_ok, rx_rej, rx_corrupt, rx_corrupt_ok, rx_dead;
    uint64_t rej_code[32];
    uint64_t memq_pub, memq_handled; /* LCM messages of this process */
    uint64_t frames_out;     /* frames the agents produced */
    uint64_t log_events;
    uint64_t ev_not_applied; /* events whose UAV was lost (distributed) */
    uint64_t node_refused;   /* distributed: DONE messages refused (world.c on_done) */
    int n_lost;              /* distributed: nodes lost */
    int bad_hello;           /* distributed: id of a node with another file */
    struct world_prof prof;  /* o.prof */
    int err;                 /* first fatal error */
    char errmsg[1024];
    /* responding (respond.h) */
    struct respond resp;
    const struct world *twin; /* the same run without responders, for the report */
};

int world_init(struct world *w, const struct sim_scenario *sc,
               const struct world_opts *o);
/* Run to the end (or stop on a fatal error). Returns 0 or -1 (w->errmsg). */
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
/* Threshold of the segment error for a sample with n live UAVs. */
double world_seg_threshold(const struct world *w, int n);

/* Distributed: the "up" URL (nodes -> world) for a --lcm URL: the same
 * with port + 1 (7668 when none is given). Returns 0 or -1. */
int sim_up_url(const char *url, char *out, size_t cap);
/* FNV-1a 64 of a file's bytes (the scenario both sides loaded); 0 on error. */
int64_t sim_file_hash(const char *path);
/* Summary lines of the world's own (tamper, lost nodes, events): to f
 * (summary.txt) and r (results.txt). */
void world_report(const struct world *w, FILE *f, FILE *r);
void world_free(struct world *w);
/* -- checked output files. sim_close_file() flushes and closes f (NULL:
 * nothing to do) and returns 0, or -1 after naming path and the error on
 * stderr ("vigil-sim: writing PATH failed: ..."): a disk that fills up
 * shows only at the flush, and must fail the run, not leave a short file.
 * world_close_outputs() closes, checked, what the run wrote as it went
 * (tracks*.csv, idleness*.csv, the event log, respond_track*.csv,
 * target.txt); call it before reporting success. Returns 0, or -1 with
 * every failed file named on stderr. world_free() closes whatever is left
 * open without a check (the error paths). */
int sim_close_file(FILE *f, const char *path);
int world_close_outputs(struct world *w);
/* -- end checked output files */
/* A disturbance of the team at the current tick (respond.c: a responder's
 * leave and rejoin). */
void world_disturb(struct world *w, int kind, int uav);

/* Maximum of h_max and the mean of h_max over samples with t >= from. */
void world_idle_window(const struct world *w, double from, double *peak,
                       double *avg, double *mean_avg);

#endif
