/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/world_int.h - the layout of the world (world.h includes it, so
 * that a caller can hold a world by value) and the calls between the
 * world's files: the tick and its set-up (world.c), scenario events and
 * faults (world_events.c), the radio medium between the agents
 * (world_radio.c), the agents' step (world_step.c), the LCM transport
 * (world_lcm.c), the distributed mode's exchanges (world_dist.c), the event log (world_log.c), measurement (world_measure.c),
 * the reports (world_report.c), the responders' record (world_respond.c)
 * and the autopilot links of [autopilot] (world_ap.c).
 * Only these files and output.c read the fields (tests/fuzz/fuzz_scenario.c
 * holds a world by value, through the accessors of world.h only).
 */
#ifndef HOST_SIM_WORLD_INT_H
#define HOST_SIM_WORLD_INT_H

#ifndef HOST_SIM_WORLD_H
#error "include world.h, which includes world_int.h"
#endif

#include <stdint.h>
#include <stdio.h>
#include <lcm/lcm.h>
#include <lcm/eventlog.h>

#include "lockstep.h"
#include "metrics.h"
#include "output_psim.h"
#include "prof.h"
#include "radio.h"
#include "respond.h"
#include "scenario.h"
#include "sim_agent.h"
#include "tamper.h"
#include "control.h"
#include "control_lcm.h"
#include "vigil/agent.h"
#include "vigil/err.h"
#include "vigil_batch_t.h"
#include "vigil_clock_t.h"
#include "vigil_done_t.h"
#include "vigil_frame_t.h"

struct qb;
struct wap;

struct wuav {
    struct vigil_agent *ag;  /* in-process mode only (w->agents[slot]) */
    struct qb *qb;           /* in-process: an emulated UAV (qemu_bridge.h), or NULL */
    struct vigil_wire_key key;
    float pos[3];
    float vmax;
    uint8_t joined, failed, left, leaving;
    uint8_t lost;            /* distributed: its node stopped answering */
    uint8_t emu_lost;        /* --distributed --target: its node lost its emulator */
    uint8_t rejoin;          /* distributed: a new node said hello */
    uint8_t has_hello;       /* distributed: its node has said hello */
    int64_t nonce;           /* distributed: nonce of the node admitted to the slot */
    int shard;               /* distributed: index in w->sh of that node; -1 none */
    struct ctl_counts ref;   /* distributed: messages naming it that the world refused */
    struct resp_agent rs;    /* responders: what the record reads of its agent */
    float vmax_cap;          /* distributed: the highest speed the scenario gives it */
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
    uint8_t (*stx)[RADIO_FRAME_MAX + 2];
    int nstx, capstx, gotstx;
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
};

/* Distributed: one vigil-node process (a shard: the UAVs admitted to its
 * nonce) and what the world exchanges with it this tick. */
struct wshard {
    int64_t nonce;
    char uavs[64];           /* the UAVs its first admitted HELLO named (control.txt) */
    int first;               /* the lowest slot that HELLO named (control.txt's order) */
    int *slot, n_slot, cap_slot; /* the slots admitted to it now, in slot order */
    int want;                /* UAVs this tick's clock made active (0: no DONE awaited) */
    int got_done;
    int32_t *rsrc, *rdst;    /* this tick's VIGIL_RX batch: nrx frames */
    int16_t *rlen;
    int8_t *rkind;           /* each one's TAMPER_* (the tampering medium) */
    uint8_t *rflip;          /* 1: the radio corrupted it */
    uint8_t *rdata;
    int nrx, caprx, nbytes, capbytes;
    int nverd;               /* verdicts its DONE carries (the batch sent, under the
                                tampering medium; else 0) */
    int64_t node_ref[CTL_N]; /* what its node refused (its last DONE) */
    vigil_done_t dm;         /* its DONE of the window being played (owned) */
    int have_dm;
    int *f0, *b0, cap_e;     /* per entry of dm: its first frame, its first byte */
    int *tk0, cap_tk;        /* per tick of the window: its first entry in dm (nstep + 1) */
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
    struct tamper_event *tev; /* the scenario's intruders, by time (forged claims) */
    float (*pos)[3];
    uint8_t *live;
    lcm_t *lcm;              /* in-process frames; distributed: world -> nodes */
    lcm_t *lcm_up;           /* distributed: nodes -> world */
    int64_t cfg_hash;        /* distributed: hash of the scenario file */
    int memq;                /* the provider is memq:// */
    void *sub_txb;           /* in-process: the generated subscription */
    void *sub_done, *sub_hello; /* distributed: raw subscriptions (control_lcm.h) */
    vigil_batch_t batch;     /* in-process frames of this tick, 32 a message */
    vigil_frame_t logf;      /* VIGIL_TX log record being encoded */
    vigil_clock_t clk;       /* distributed: the clock being sent (arrays of n) */
    struct wshard *sh;       /* distributed: every node process admitted so far */
    int n_sh, cap_sh, sh_dirty; /* sh_dirty: an admission changed the shards' slots */
    struct ctl_buf cbuf, cscratch; /* distributed: encoding and tag buffers */
    struct seg_view *sv;     /* n: the segments of a sample */
    int32_t tick, nticks;
    int sample_ticks;
    uint8_t ev_done[SIM_MAX_EVENTS];
    struct intruder in[SIM_MAX_INTRUDERS];
    int n_in;
    struct area_idle area;
    double warmup;           /* s: the area idleness window's start ([metrics] warmup);
                                < 0: first_visit */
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
    FILE *f_tracks, *f_idle, *f_events;
    uint64_t n_events[7];    /* events.csv rows by VIGIL_EVENT_T_* kind (1..6) */
    struct psim_out psim;    /* patrolling_sim's files ([output] format) */
    lcm_eventlog_t *log;
    uint64_t log_write_err; /* event-log writes that failed (world_close_outputs) */
    /* counters */
    uint64_t rx_ok, rx_rej, rx_corrupt, rx_corrupt_ok, rx_dead;
    uint64_t rej_code[32];
    uint64_t memq_pub, memq_handled; /* LCM messages of this process */
    uint64_t frames_out;     /* frames the agents produced */
    uint64_t log_events;
    uint64_t ev_not_applied; /* events whose UAV was lost (distributed) */
    struct ctl_counts refused; /* distributed: refused messages by kind, no slot named */
    int64_t run_id;          /* distributed: drawn at start, in every message */
    struct ctl_key ckey;     /* distributed: --control-key */
    struct ctl_bounds bounds; /* distributed: what a DONE may say */
    int started;             /* distributed: tick 0's clock is out */
    int n_lost;              /* distributed: nodes lost */
    int32_t win_start, win_end; /* distributed: the window being played (ticks) */
    int win_extra;           /* distributed: ticks added to the range bound (test only) */
    uint64_t win_n, win_ticks; /* distributed: windows granted, ticks they held */
    int32_t win_first;       /* distributed: the first window's ticks */
    uint64_t win_missed;     /* distributed: frames or detections inside a window */
    int win_local;           /* distributed: nodes deliver their shard's frames in a window */
    uint64_t win_rx_local;   /* distributed: deliveries a node made in a window */
    int bad_hello;           /* distributed: id of a node with another file */
    struct world_prof prof;  /* o.prof */
    int err;                 /* first fatal error */
    char errmsg[1024];
    struct respond resp;     /* the responders' record (respond.h) */
    const struct world *twin; /* the same run without responders, for the report */
    struct wap *ap;          /* [autopilot]: n links and vehicles (world_ap.c); NULL none */
    const struct world *ap_twin; /* the same run with kind = ideal, for the report */
};

static inline int64_t world_tick_us(const struct world *w, int32_t k)
{
    return (int64_t)k * w->sc->tick_ms * 1000;
}

static inline double world_tick_s(const struct world *w, int32_t k)
{
    return (double)k * w->sc->tick_ms / 1000.0;
}

/* [output] format: Vigil's own files; patrolling_sim's (output_psim.h). */
static inline int world_vigil_files(const struct world *w)
{
    return w->sc->format != SIM_FORMAT_PSIM;
}

static inline int world_psim_files(const struct world *w)
{
    return w->sc->format != SIM_FORMAT_VIGIL;
}

static inline int world_is_live(const struct wuav *u)
{
    return u->joined && !u->failed && !u->left;
}

/* The first fatal error of the run, "tick K: msg[: vigil error]"; returns
 * -1. */
static inline int world_fail(struct world *w, const char *msg, int code)
{
    if (!w->err) {
        w->err = -1;
        if (code)
            snprintf(w->errmsg, sizeof w->errmsg, "tick %d: %s: %s", (int)w->tick,
                     msg, vigil_strerror(code));
        else
            snprintf(w->errmsg, sizeof w->errmsg, "tick %d: %s", (int)w->tick, msg);
    }
    return -1;
}

/* A UAV's state after its step (its node's DONE, or the local step). */
static inline void world_take_view(struct wuav *u, const struct sim_view *v)
{
    u->cmd = v->cmd;
    u->s = v->s;
    u->a = v->a;
    u->b = v->b;
    u->dir = v->dir;
    u->vmax = v->vmax;
    u->known = v->known;
    u->moves = v->moves;
    u->home_moves = v->home_moves;
    u->rx_ok = v->rx_ok;
    u->rx_rej = v->rx_rej;
    u->has_view = 1;
}

/* world_events.c */
/* A disturbance of the team at the current tick (merged with one already
 * recorded at this tick). */
void world_add_dist(struct world *w, int kind, int uav);
/* Step 1: scenario events due now, joins and rejoins. 0 or -1. */
int world_apply_events(struct world *w);
/* Step 3: intruder detections. 0 or -1. */
int world_detect(struct world *w);
/* An emulated UAV whose emulator died or went silent fails now. */
void world_target_lost(struct world *w, int i);
/* UAV slot i lost (its node, its emulator): a silent failure now,
 * counted and logged as a disturbance. */
void world_mark_lost(struct world *w, int i);

/* world_radio.c */
/* The radio and the tampering medium from the scenario. 0 or -1 (errmsg). */
int world_radio_open(struct world *w);
/* Step 2: the frames due now to their receivers. 0 or -1. */
int world_deliver(struct world *w);
/* Step 5: the tick's frames into the radio at the send-time positions. */
int world_radio_gate(struct world *w);
/* The radio's two identities (radio.h) on the summary f, their terms as
 * results.txt keys on r. */
void radio_identities(const struct radio_stats *s, FILE *f, FILE *r);

/* world_step.c */
/* Step 4 in-process: every live agent (or emulated UAV) steps. 0 or -1. */
int world_step_local(struct world *w);
/* Step 6: the vehicles fly one tick. */
void world_fly(struct world *w);

/* world_lcm.c */
/* The LCM instances and subscriptions of the mode. 0 or -1 (errmsg). */
int world_lcm_open(struct world *w);
void world_lcm_close(struct world *w);
/* In-process: an agent's frame into the tick's batch (sim_agent emit). */
struct world_emit { struct world *w; int slot; };
int world_emit_local(void *user, const uint8_t *frame, int len);
/* In-process: publish the batch, then handle our own messages. 0 or -1. */
int world_lcm_flush(struct world *w);
/* Frame k of what UAV slot sent this tick, staged for the radio (step 5;
 * world_dist.c, shared with the in-process transport). */
void world_stage_tx(struct world *w, int slot, int k, const uint8_t *data, int len);

/* world_dist.c: the distributed mode's side of the world */
/* Run id, key, bounds, subscriptions on the "up" instance. 0 or -1 (errmsg). */
int world_dist_open(struct world *w);
/* Unsubscribes and frees the shards (before lcm_destroy of the instance). */
void world_dist_close(struct world *w);
/* Distributed: one delivery into its shard's batch of the tick (VIGIL_RX_<nonce>). 0 or -1. */
int world_lcm_send_rx(struct world *w, int src, int dst, const uint8_t *p, size_t len,
                      int kind, int flipped);
/* Step 4 distributed: the clock out, every node's DONE and frames in. */
int world_step_remote(struct world *w);

/* world_window.c: the distributed mode's windows */
/* The ticks the world may grant from the current tick on (1 ..
 * CTL_WIN_MAX): none of them can bring a frame or a detection to a UAV
 * after the first, nor a scheduled event (docs/design/distributed.md). */
int32_t world_window_len(const struct world *w);
/* A tick inside a window, after its first: nothing may reach a UAV now. */
static inline int world_in_window(const struct world *w)
{
    return w->o.remote && w->tick > w->win_start && w->tick <= w->win_end;
}

/* world_log.c: the LCM event log (vigil*.lcmlog) */
void world_log_event(struct world *w, int kind, int uav, int eid, float x, float y);
/* The frames every UAV sent this tick, in slot order. */
void world_log_tx(struct world *w);
/* UAV slot i's pose at the end of the tick. */
void world_log_pose(struct world *w, int i);

/* world_measure.c: after the vehicles flew (footprints, idleness, samples,
 * tracks). */
void world_measure(struct world *w);

/* world_events.c: a UAV whose autopilot gave control back boots again
 * where it is (its state lost, its boot count + 1). 0 or -1. */
int world_rejoin_here(struct world *w, int i);

/* world_ap.c: [autopilot] */
/* The links, the fence read before take-off and the path planned from it
 * (replaces w->path, w->L, w->q). 0 or -1 (errmsg). */
int world_ap_open(struct world *w);
void world_ap_close(struct world *w);
/* 1 when slot i left the patrol because its autopilot took control. */
int world_ap_out(const struct world *w, int i);
/* The vehicle of slot i put at u->pos (a take-off). */
void world_ap_place(struct world *w, int i);
/* A takeover (reboot 0) or an autopilot reboot (1) of slot i for dur_s. */
void world_ap_takeover(struct world *w, int i, double dur_s, int reboot);
/* The model's frames to the companion and the pose the agent steps on.
 * Returns WORLD_AP_LEAVE (the autopilot took control: the agent leaves)
 * and / or WORLD_AP_REJOIN (control is back: the agent boots where it
 * is), or 0. */
#define WORLD_AP_LEAVE 1
#define WORLD_AP_REJOIN 2
int world_ap_link(struct world *w, int i, struct vigil_pose *pose);
/* The agent's command (NULL: none this tick) as a setpoint; the
 * companion's frames to the model. */
void world_ap_send(struct world *w, int i, const struct vigil_cmd *cmd);
/* Slot i's vehicle flies dt seconds (u->pos). */
void world_ap_fly(struct world *w, int i, float dt);
/* Per tick: the share of an out UAV's segment the others cover. */
void world_ap_measure(struct world *w);
/* Summary lines and results.txt keys. */
void world_ap_report(const struct world *w, FILE *f, FILE *r);

/* world_respond.c */
/* The responders' record of the run (respond_init). 0 or -1 (errmsg). */
int world_respond_open(struct world *w);
/* After the agents' step: the record reads the agents; its disturbances
 * are recorded. */
void world_respond_tick(struct world *w);

#endif
