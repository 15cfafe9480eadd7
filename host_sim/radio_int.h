/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/radio_int.h - what the radio's files share and nobody else
 * reads: the storage growth, the models' small helpers, and the calls
 * between the send loop (radio.c), a pair's way through the stages
 * (radio_link.c), the spatial index (radio_index.c), the models
 * (radio_pathloss.c, radio_occlusion.c, radio_burst.c) and airtime
 * (radio_airtime.c). The stages are those of radio.h. No two of these
 * files call each other: radio.c calls the others, radio_airtime.c calls
 * radio_link.c, and radio_link.c the models.
 */
#ifndef HOST_SIM_RADIO_INT_H
#define HOST_SIM_RADIO_INT_H

#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include "radio.h"

/* Grow *p to hold `need` elements (doubling). On failure (no memory, or a
 * size that would overflow size_t) *p and *cap are unchanged and
 * RADIO_ERR_NOMEM is returned. */
#define GROW(p, cap, need) radio_grow((void **)&(p), &(cap), (need), sizeof *(p))
static inline int radio_grow(void **p, size_t *cap, size_t need, size_t elem)
{
    if (need <= *cap)
        return 0;
    size_t c = *cap ? *cap : 64;
    while (c < need) {
        if (c > SIZE_MAX / 2)
            return RADIO_ERR_NOMEM;
        c *= 2;
    }
    if (c > SIZE_MAX / elem)
        return RADIO_ERR_NOMEM;
    void *q = realloc(*p, c * elem);
    if (!q)
        return RADIO_ERR_NOMEM;
    *p = q;
    *cap = c;
    return 0;
}

/* The tick's length, s. */
static inline double radio_tick_s(const struct radio *r)
{
    return (r->cfg.tick_us > 0 ? r->cfg.tick_us : 100000) * 1e-6;
}

/* Ring bucket of a tick (frames by send tick, deliveries by due tick). */
static inline int radio_bucket_of(const struct radio *r, int32_t tick)
{
    return (int)(((tick % r->ring) + r->ring) % r->ring);
}

static inline uint64_t radio_mix64(uint64_t z)
{
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static inline double radio_clamp700(double x)
{
    return x > 700.0 ? 700.0 : x < -700.0 ? -700.0 : x;
}

/* 1 if any model beyond the plain disk is on. */
static inline int radio_models_any(const struct radio *r)
{
    return r->cfg.model != RADIO_MODEL_DISK || r->cfg.occlusion || r->cfg.burst ||
           r->cfg.bitrate > 0.0;
}

/* 1: the shadowing is the per-UAV one with a correlation time (stage 3),
 * whose per-sender reach bounds the neighbour search */
static inline int radio_node_shadow(const struct radio *r)
{
    return r->cfg.model == RADIO_MODEL_PATHLOSS && r->cfg.sigma_db > 0.0f && r->cfg.tau_s > 0.0f;
}

/* The receiver locks on a frame only at P_rx >= max(sensitivity, N0),
 * i.e. SNR >= 0 dB too (a 16-byte frame at 0 dB is lost with probability
 * 1 - 3e-5 by the BER anyway); this bounds the candidate range. */
static inline double radio_pl_floor(const struct radio_cfg *c)
{
    return c->sens_dbm > c->noise_dbm ? (double)c->sens_dbm : (double)c->noise_dbm;
}

/* The range test of stage 3 with per-UAV shadowing: T_ij = K B_i B_j,
 * clamped to the +-4 sigma values of S; j is above the floor iff
 * max(d^2, 1 m^2) <= T_ij (d < 1 m counts as the reference 1 m). */
static inline double radio_node_thr(const struct radio *r, double bi, double bj)
{
    double t = r->pl_K * bi * bj;
    return t > r->pl_Kmax ? r->pl_Kmax : t < r->pl_Kmin ? r->pl_Kmin : t;
}

/* radio_index.c: the slots within the stage-1 range of i, in index order;
 * the first `cap` go to out, the count of all of them is returned;
 * *pairs gets the distance checks. */
int radio_scan(const struct radio *r, int i, int *out, int cap, uint64_t *pairs);

/* radio_pathloss.c */
/* The path-loss model's checks and tables (radio_init). Returns 0,
 * RADIO_ERR_ARG or RADIO_ERR_NOMEM. */
int radio_pl_setup(struct radio *r, uint64_t seed);
/* radio_scan for a path-loss sender with per-UAV shadowing. */
int radio_scan_pl(struct radio *r, int32_t tick, int i, int *out, int cap, uint64_t *pairs);
/* The per-UAV shadowing terms of `tick` are computed (once per tick). */
void radio_nodes_ensure(struct radio *r, int32_t tick);
/* Shadowing drawn per frame (tau = 0) or none (sigma = 0), dB. */
double radio_shadow_frame(struct radio *r);

/* radio_occlusion.c: the buildings' copy and grid (radio_init). Returns
 * 0, RADIO_ERR_ARG or RADIO_ERR_NOMEM. */
int radio_occl_setup(struct radio *r);

/* radio_burst.c: Gilbert-Elliott state of the directed link src -> dst at
 * tick (stage 4). Returns 1 bad, 0 good, or RADIO_ERR_NOMEM. */
int radio_ge_state(struct radio *r, int32_t tick, int src, int dst);

/* radio_link.c: one (frame, receiver) pair */
/* The verdict of stages 1-3 on a pair (radio_link_eval). */
#define LF_HEARD 1u
#define LF_OCCLUDED 2u
#define LF_FLOOR 4u
#define LF_WALLED 8u
/* Stages 1-3 of the pair i -> j at tick without a draw (shadowing is a
 * hash; with tau = 0 a draw of its own stream): LF_ flags, and the
 * received power in *p (path loss). */
unsigned radio_link_eval(struct radio *r, int32_t tick, int i, int j, double *p);
/* The counters of one pair's stages 1-3; 1 if heard, with its PER for a
 * len-byte frame in *per. */
int radio_link_count(struct radio *r, unsigned f, double p, size_t len, float *per);
/* 1 if j hears i's frame by stages 1-3 without a draw (carrier sense):
 * no counter. */
int radio_link_heard(struct radio *r, int32_t tick, int i, int j);
/* Stages 3 (the PER draw) and 4 for a pair that was heard: 1 lost, 0
 * through, or RADIO_ERR_NOMEM. */
int radio_draw_loss(struct radio *r, int32_t tick, int src, int dst, float per);
/* Stage 6 and the queue for one pair that got through the models; *got
 * gets 1 if its first copy was queued. Returns 0 or RADIO_ERR_NOMEM. */
int radio_deliver_one(struct radio *r, int32_t tick, uint32_t fi, int ring, int dst, size_t len,
                      int *got);

#endif
