/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/tamper.h - a hostile medium on top of the radio: someone in
 * range who rewrites frames, forges them and replays them. Unlike the
 * radio's bit-flip corruption (which CRC-32C always detects), every frame
 * this module hands out has a valid CRC, so only the team key (SipHash tag)
 * and the replay filter stand between it and the agent.
 *
 * Per delivery, from its own seeded stream (the radio's draws are not
 * disturbed, so a run with every probability 0 is the run without it):
 *   rewrite (p = tamper): one payload field changed to another value the
 *       decoder accepts (BEACON: s, [a, b], vmax, a side's speed sum and
 *       count, or dir, through the core's beacon codec; other kinds: one
 *       payload byte), CRC recomputed, the tag left as it was;
 *   forge (p = forge): one more frame to the same receiver, sealed without
 *       the team key (the attacker does not have it), random seq, in a
 *       teammate's name: a BEACON with plausible in-range values, or (half
 *       the time, once an event of the scenario has appeared) an INFO
 *       chunk with that event's real sighting and a forged claim or
 *       resolution (any generation; a teammate, 65534 or any id as the
 *       holder). Both are built by the core's encoders (wire.h, info.h),
 *       so they have today's layout and build id;
 *   replay (p = replay): one more frame to the same receiver, a copy of an
 *       earlier frame that receiver accepted untouched.
 * The world counts, per kind, how many the agents accepted and rejected.
 */
#ifndef HOST_SIM_TAMPER_H
#define HOST_SIM_TAMPER_H

#include <stddef.h>
#include <stdint.h>
#include "radio.h"
#include "vigil/rng.h"

enum { TAMPER_NONE = 0, TAMPER_REWRITE = 1, TAMPER_FORGE = 2, TAMPER_REPLAY = 3,
       TAMPER_KINDS = 4 };

/* An event of the scenario, for forged claims: its id, when it appears and
 * where (what a forger hears on the air once it is seen). */
struct tamper_event {
    uint16_t id;
    uint64_t t_ms; /* ms of the run */
    float x, y;
};

struct tamper_cfg {
    float tamper, forge, replay; /* probabilities per delivery */
    uint64_t forge_max;          /* forged frames in all; 0: no limit */
    uint64_t forge_from_ms;      /* no forged frame before this time, ms of the run */
    float L;                     /* path length, m (forged beacons) */
    float x0, y0, x1, y1;        /* area, m (forged poses) */
    const int *ids;              /* team ids, n of them (forged senders) */
    int n;
    const struct tamper_event *ev; /* the scenario's events, n_ev (forged claims) */
    int n_ev;
};

struct tamper_stats {
    uint64_t made[TAMPER_KINDS];     /* frames handed out, per kind */
    uint64_t accepted[TAMPER_KINDS]; /* of those, accepted by the agent */
    uint64_t forged_info;            /* forged frames that were INFO */
    uint64_t rej_layout[TAMPER_KINDS]; /* rejected for their layout
                                          (tamper_layout_error), per kind */
    uint64_t rej_auth, rej_replay, rej_other; /* rejected for other reasons */
};

struct tamper {
    /* internal; do not touch fields */
    struct tamper_cfg cfg;
    struct vigil_rng rng;
    uint8_t (*last)[RADIO_FRAME_MAX + 1]; /* per receiver: its last clean
                                             accepted frame, [0] = length */
    uint8_t buf[RADIO_FRAME_MAX];
    struct tamper_stats st;
};

/* 0, or -1 (no memory). ids must outlive t. Nothing is allocated when every
 * probability is 0. */
int tamper_init(struct tamper *t, const struct tamper_cfg *cfg, uint64_t seed);
void tamper_free(struct tamper *t);
/* 1 if any probability is above 0. */
int tamper_on(const struct tamper *t);

/* The bytes to deliver instead of frame[0, len) (maybe frame itself):
 * *kind is TAMPER_NONE or TAMPER_REWRITE. Valid until the next call. */
const uint8_t *tamper_rewrite(struct tamper *t, const uint8_t *frame, size_t len,
                              size_t *olen, int *kind);
/* An extra frame for receiver dst, after its delivery: returns its length
 * (0: none) and *kind TAMPER_FORGE or TAMPER_REPLAY; now_ms is the run's
 * time in ms, which does not wrap (which events have appeared). Valid
 * until the next call. */
size_t tamper_inject(struct tamper *t, int dst, uint64_t now_ms, const uint8_t **out,
                     int *kind);
/* tamper_inject for a receiver that keeps its own last clean accepted
 * frame (a vigil-node, an emulated UAV's bridge: the verdicts come back
 * after the tick's deliveries). The same draws in the same order; a
 * replay comes out as a request (length 0, *kind TAMPER_REPLAY), which the
 * receiver's side fills with its last clean accepted frame or drops when
 * it has none. It is not counted as made: tamper_replayed does that when
 * the receiver's side made one. */
size_t tamper_inject_req(struct tamper *t, int dst, uint64_t now_ms, const uint8_t **out,
                         int *kind);
/* A replay request was filled (counted as made). */
void tamper_replayed(struct tamper *t);
/* 1 if an agent's rc refuses a frame for its layout (length, kind,
 * version, build id), not for its values, tag or freshness. */
int tamper_layout_error(int rc);
/* What the agent of dst said (rc of vigil_agent_rx) about a frame of
 * `kind` (frame[0, len) as delivered): counted; a clean accepted frame is
 * kept for replays. */
void tamper_result(struct tamper *t, int dst, int kind, const uint8_t *frame,
                   size_t len, int rc);

#endif
