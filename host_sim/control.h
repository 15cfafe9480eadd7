/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/control.h - the rules of the distributed mode's control channel
 * (lockstep.h): which clock a node follows, which frame it keeps, which
 * HELLO and DONE the world takes, the run id, the optional key and the
 * refusal counts. Pure functions over small state structs, so the rules are
 * tested without a network (tests/sim/test_sim_control.c); world_dist.c and
 * vigil_node.c apply them to the LCM messages. The threat model:
 * docs/design/distributed.md.
 */
#ifndef HOST_SIM_CONTROL_H
#define HOST_SIM_CONTROL_H
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

/* Frames a node keeps: stamped for one of the next CTL_RX_WINDOW ticks
 * after the last tick the latest clock of its run granted. */
#define CTL_RX_WINDOW 2
/* The most ticks one clock grants (a window, docs/design/distributed.md). */
#define CTL_WIN_MAX 256
/* Frames one UAV may send in one tick (all in its shard's DONE); a node
 * that would send more stops with an error. */
#define CTL_MAX_TX 64

/* Why a message was refused. */
enum ctl_kind {
    CTL_TAG = 0,     /* keyed run: no tag, or a wrong one */
    CTL_RUN,         /* another run id (another or a stranger's world) */
    CTL_HASH,        /* another scenario file */
    CTL_UNADMITTED,  /* node: a clock of a world that has not admitted it */
    CTL_STALE,       /* a tick not after the last one followed */
    CTL_SEQUENCE,    /* a tick that skips ahead without a reboot */
    CTL_WINDOW,      /* a frame stamped outside the window */
    CTL_SLOT,        /* no such UAV, or not this node's */
    CTL_BOOT,        /* DONE of another boot, or from another node */
    CTL_DUPLICATE,   /* a second DONE for one tick */
    CTL_MALFORMED,   /* lengths or counts out of range */
    CTL_IMPLAUSIBLE, /* DONE: a setpoint, speed or state no UAV can have */
    CTL_HELLO_LIVE,  /* HELLO for a UAV that is flying */
    CTL_HELLO_DOWN,  /* HELLO for a UAV the scenario failed or sent away */
    CTL_QUIT,        /* a quit that is not the run's world's */
    CTL_FULL,        /* node: more frames waiting than it keeps */
    CTL_N            /* <= 16: done_t carries refused[16] */
};

const char *ctl_kind_name(int kind);

struct ctl_counts {
    uint64_t n[CTL_N];
};

static inline void ctl_count(struct ctl_counts *c, int kind)
{
    c->n[kind]++;
}

uint64_t ctl_total(const struct ctl_counts *c);

/* "kind=count kind=count ..." of the non-zero counts ("none" if all are). */
void ctl_print(FILE *f, const struct ctl_counts *c);

/* --control-key FILE: 32 hexadecimal digits (white space around them
 * allowed), the 16-byte key. Returns 0, or -1 with a message in err. */
struct ctl_key {
    int on;
    uint8_t k[16];
};
int ctl_key_load(const char *path, struct ctl_key *key, char *err, size_t cap);

/* The tag of an encoded message (its tag field zero when encoded). */
int64_t ctl_tag(const struct ctl_key *key, const uint8_t *enc, size_t len);

/* A fresh random 63-bit id, never 0 (the run id, a node's nonce). Returns 0
 * or -1 when the system has no random source. */
int ctl_random_id(int64_t *out);

/* ---- the node's side ---------------------------------------------------- */

/* A node process hosts a shard: one or more UAVs, one nonce. The run, the
 * latest tick of its run and the adoption are the process's; the ticks
 * stepped and the boot counts are each UAV's. */
struct ctl_uav {
    int32_t last_tick;  /* last tick it was stepped; -1 none */
    int32_t pending;    /* tick of the clock taken, not yet stepped; -1 none */
    int32_t boot;       /* boot count of its last step */
    int stepped;
};

struct ctl_node {
    int64_t cfg_hash;   /* of the scenario file it loaded */
    int64_t nonce;      /* drawn at start, sent in every HELLO and DONE */
    int64_t run;        /* the run it was admitted to; 0 not yet */
    int32_t run_tick;   /* first tick of the latest clock of its run; -1 none */
    int32_t run_last;   /* last tick that clock granted; -1 none */
    int n;              /* UAVs it hosts */
    struct ctl_uav *u;  /* n, the caller's */
};

void ctl_node_init(struct ctl_node *n, int64_t cfg_hash, int64_t nonce, struct ctl_uav *u,
                   int nu);

/* The entries of the clock's block with this node's nonce (ids, count of
 * them) against the ids it hosts (mine, n_mine): map[k] = the index in mine
 * of entry k. Returns 0, or -1 - kind: an id it does not host (CTL_SLOT),
 * one twice (CTL_MALFORMED). */
int ctl_node_block(const int32_t *mine, int n_mine, const int32_t *ids, int count, int *map);

/* What a clock says of one of the node's UAVs. */
struct ctl_uav_clock {
    int in;             /* listed in the block of the node's nonce */
    int active;         /* step it now */
    int32_t boot;       /* its boot count */
};

enum ctl_clock_action { CTL_STEP = 1, CTL_IDLE = 2, CTL_EXIT = 3 };

/* A clock (tag already checked): run id, file hash, its tick and the
 * ticks it grants (nstep, the window tick .. tick + nstep - 1; 1 .. 
 * CTL_WIN_MAX, any with quit), the quit flag, whether it has a block for
 * this node's nonce (admitted), and per UAV of the node what it says (c,
 * n->n of them). Returns CTL_STEP (step the UAVs marked in step[] through
 * the window now), CTL_IDLE (a clock of its run, nothing to
 * do; step[] is left as it was), CTL_EXIT (the run's world ended the
 * run), or -1 - kind: refused, as a whole. State changes only on CTL_STEP,
 * CTL_IDLE and CTL_EXIT. A
 * UAV taken (CTL_STEP) is pending until ctl_node_stepped() records its
 * step; that clock again, or an older one, is refused meanwhile. */
int ctl_node_clock(struct ctl_node *n, int64_t run, int64_t cfg_hash, int32_t tick,
                   int32_t nstep, int quit, int admitted, const struct ctl_uav_clock *c,
                   uint8_t *step);
/* UAV i of the node was stepped up to tick (a window's last) with that
 * boot count. */
void ctl_node_stepped(struct ctl_node *n, int i, int32_t tick, int32_t boot);

/* A batch of frames for this node (tag checked), stamped tick: 0 keep it,
 * or -1 - kind. */
int ctl_node_frame(const struct ctl_node *n, int64_t run, int32_t tick);

/* ---- the world's side --------------------------------------------------- */

/* What the world knows of the UAV a HELLO names. */
struct ctl_slot {
    int live;       /* flying the mission now */
    int lost;       /* down because its node stopped answering */
    int started;    /* the run has begun (tick 0 sent) */
    int64_t nonce;  /* nonce admitted for the slot; 0 none */
};

enum ctl_hello_action { CTL_ADMIT = 1, CTL_REPEAT = 2 };

/* A HELLO (tag checked; the id names an existing slot): CTL_ADMIT (take the
 * nonce; after the start, the UAV rejoins), CTL_REPEAT (its own node again),
 * or -1 - kind. */
int ctl_world_hello(const struct ctl_slot *s, int64_t world_run, int64_t world_hash,
                    int64_t run, int64_t cfg_hash, int64_t nonce);

/* The bounds a DONE must respect. */
struct ctl_bounds {
    float x0, y0, x1, y1;   /* where a setpoint may be (area, starts, margin) */
    float z_max;            /* highest setpoint */
    float path_len;         /* |s|, |a|, |b| <= path_len (0: no path, unchecked) */
    int n_modes;            /* mode in [0, n_modes) */
};

/* The plausibility of a DONE's state for a UAV whose speed limit is vmax:
 * 0, or -1 - CTL_IMPLAUSIBLE. */
int ctl_world_done_state(const struct ctl_bounds *b, float vmax, float cx, float cy, float cz,
                         float speed, int mode, float s, float a, float bb, float v_report,
                         int dir);

#endif
