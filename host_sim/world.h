/*
 * host_sim/world.h - the world of one run: clock, scenario events, vehicles,
 * radio medium, metrics, logs. It drives one firmware agent per UAV, either
 * in this process (frames sent go through LCM memq://) or in vigil-node
 * processes over any LCM provider (udpm://) with the lockstep tick
 * protocol below.
 *
 * Tick k (dt = tick_ms), in this order, identically in both modes:
 *   1. scenario events due at k: join, silent failure, leave, speed, intruder
 *   2. frames due at k are handed to their receivers (radio order)
 *   3. a live UAV whose footprint covers an intruder it has not reported
 *      calls vigil_agent_detect (one per UAV per tick)
 *   4. every live UAV steps its agent with its pose and sends its frames
 *   5. the radio gates those frames on the send-time positions (due k + 1..)
 *   6. vehicles fly one dt towards their setpoints (first-order kinematics,
 *      speed min(cmd.speed, vmax)); footprints mark the area; metrics
 *
 * Distributed protocol (channels): world -> VIGIL_RX_<id> (frame_t, one per
 * delivery), then VIGIL_CLOCK (clock_t: active slots, poses, frames to
 * expect, detections, speed / leave commands); node -> VIGIL_TX (frame_t,
 * the frames it sent) then VIGIL_DONE (done_t: setpoint, state, frame
 * count). The world waits for every active node's DONE and frames before
 * step 5, so the distributed run computes exactly what the in-process run
 * computes.
 */
#ifndef HOST_SIM_WORLD_H
#define HOST_SIM_WORLD_H

#include <stdint.h>
#include <stdio.h>
#include <lcm/lcm.h>
#include <lcm/eventlog.h>

#include "metrics.h"
#include "prof.h"
#include "radio.h"
#include "scenario.h"
#include "vigil/agent.h"

struct wuav {
    struct vigil_agent *ag;  /* in-process mode only (w->agents[slot]) */
    struct vigil_wire_key key;
    float pos[3];
    float vmax;
    uint8_t joined, failed, left, leaving;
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
    int nstx, capstx;
    int got_done, want_tx;
    uint32_t rx_ok, rx_rej;
    /* grid search */
    int gcell;               /* last cell reached, -1 none */
    double t_done;           /* reported VIGIL_CMD_DONE; < 0 not yet */
    uint32_t moves, home_moves;
    /* patrol: stuck detection (s unchanged while flying) */
    float stall_s, stall_pos;
    double stall_from, stall_max, stall_at;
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

struct sample {
    double t, hmax, hmean, phmax, seg, part, sumv;
    int nlive;
};

struct disturbance {
    double t;
    int kind;          /* 0 start, SIM_EV_JOIN, _FAIL, _LEAVE, _SPEED */
    int uav;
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
};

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
    float (*pos)[3];
    uint8_t *live;
    lcm_t *lcm;
    int memq;                /* the provider is memq:// */
    void *sub_tx, *sub_txb, *sub_done; /* generated subscriptions */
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
    struct disturbance dist[SIM_MAX_EVENTS + 1];
    int n_dist;
    FILE *f_tracks, *f_idle;
    lcm_eventlog_t *log;
    /* counters */
    uint64_t rx_ok, rx_rej, rx_corrupt, rx_corrupt_ok, rx_dead;
    uint64_t rej_code[32];
    uint64_t memq_pub, memq_handled; /* LCM messages of this process */
    uint64_t frames_out;     /* frames the agents produced */
    uint64_t log_events;
    struct world_prof prof;  /* o.prof */
    int err;                 /* first fatal error */
    char errmsg[1024];
};

int world_init(struct world *w, const struct sim_scenario *sc,
               const struct world_opts *o);
/* Run to the end (or stop on a fatal error). Returns 0 or -1 (w->errmsg). */
int world_run(struct world *w);
/* One tick; returns 0 or -1. */
int world_tick(struct world *w);
/* Compute convergence times (after the run). */
void world_finish(struct world *w);
void world_free(struct world *w);

/* Maximum of h_max and the mean of h_max over samples with t >= from. */
void world_idle_window(const struct world *w, double from, double *peak,
                       double *avg, double *mean_avg);

#endif
