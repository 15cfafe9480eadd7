/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/radio_link.c - one (frame, receiver) pair through the stages of
 * radio.h: stages 1-3 evaluated without a draw, their counters, the draws
 * of stages 3-4, and stage 6 with the delivery queue.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "radio_int.h"

/* One copy into the queue of its due tick, with its corruption drawn.
 * Returns 1 corrupted, 0 intact, or RADIO_ERR_NOMEM (nothing queued). */
static int schedule(struct radio *r, int32_t due, uint32_t frame, int ring, int dst,
                    size_t len)
{
    struct radio_bucket *b = &r->b[radio_bucket_of(r, due)];
    if (GROW(b->d, b->capd, b->nd + 1) != 0)
        return RADIO_ERR_NOMEM;
    struct radio_delivery *d = &b->d[b->nd++];
    memset(d, 0, sizeof *d);
    d->frame = frame;
    d->ring = (uint16_t)ring;
    d->dst = (uint16_t)dst;
    if (r->cfg.corrupt > 0.0f && vigil_rng_unit(&r->rng) < r->cfg.corrupt && len > 0) {
        d->nflip = (uint8_t)(1u + vigil_rng_below(&r->rng, 3u));
        uint32_t bits = (uint32_t)(len * 8u);
        for (int f = 0; f < d->nflip; f++) {
            uint32_t at = vigil_rng_below(&r->rng, bits);
            /* distinct bits, so a corrupted copy always differs */
            for (int g = 0; g < f; g++)
                if (d->flip[g] == at) {
                    at = (at + 1u) % bits;
                    g = -1;
                }
            d->flip[f] = (uint16_t)at;
        }
        if (bits < d->nflip)
            d->nflip = (uint8_t)bits;
        r->st.corrupted++;
    }
    return d->nflip != 0;
}

/* Stage 6 and the queue: one (frame, receiver) pair that got through the
 * models, with the independent faults drawn from the medium's first stream
 * in a fixed order. The pair's outcome is its first copy's; *got gets 1
 * if that copy was queued. Returns 0 or RADIO_ERR_NOMEM (a copy refused). */
int radio_deliver_one(struct radio *r, int32_t tick, uint32_t fi, int ring, int dst, size_t len,
                      int *got)
{
    int rc = 0;
    *got = 0;
    if (r->cfg.loss > 0.0f && vigil_rng_unit(&r->rng) < r->cfg.loss) {
        r->st.lost++;
        return 0;
    }
    int copies = 1;
    if (r->cfg.dup > 0.0f && vigil_rng_unit(&r->rng) < r->cfg.dup)
        copies = 2;
    for (int c = 0; c < copies; c++) {
        int32_t due = tick + 1 + r->cfg.delay;
        if (r->cfg.reorder > 0.0f && vigil_rng_unit(&r->rng) < r->cfg.reorder) {
            due += 1 + (int32_t)vigil_rng_below(&r->rng, (uint32_t)r->cfg.reorder_max);
            r->st.reordered++;
        }
        int s = schedule(r, due, fi, ring, dst, len);
        if (c == 0) {
            if (s < 0) {
                r->st.refused++;
                rc = RADIO_ERR_NOMEM;
            } else if (s) {
                r->st.rx_corrupt++;
                *got = 1;
            } else {
                r->st.rx_intact++;
                *got = 1;
            }
        } else if (s < 0) {
            r->st.dup_refused++;
            rc = RADIO_ERR_NOMEM;
        } else {
            r->st.duplicated++;
        }
    }
    return rc;
}

/* Stages 1-3 of the pair i -> j at tick without a draw (shadowing is a
 * hash; with tau = 0 a draw of its own stream): LF_ flags, and the
 * received power in *p (path loss). */
unsigned radio_link_eval(struct radio *r, int32_t tick, int i, int j, double *p)
{
    const float *a = r->pos[i], *b = r->pos[j];
    *p = 0.0;
    if (r->cfg.model == RADIO_MODEL_DISK) {
        if (r->cfg.occlusion && radio_walls(r, a, b) > 0)
            return LF_OCCLUDED;
        return LF_HEARD;
    }
    float dx = b[0] - a[0], dy = b[1] - a[1], dz = b[2] - a[2];
    double d2 = (double)(dx * dx + dy * dy + dz * dz);
    /* P_tx - L0 - 10 n log10(max(d, 1)) = pl_a - 5 n log10(d^2) */
    double fl = radio_pl_floor(&r->cfg);
    double S;
    int in = 0; /* 1: above the floor before walls by the product test */
    if (radio_node_shadow(r)) {
        /* S = sigma (u_i + u_j) / sqrt 2, clamped to +-4 sigma (stage 3);
         * out of range (not a loss, as the disk's pairs beyond Rcomm)
         * unless max(d^2, 1) <= T_ij, the same test as scan_pl's */
        radio_nodes_ensure(r, tick);
        const struct radio_node *ni = &r->nd[i], *nj = &r->nd[j];
        if (!((d2 < 1.0 ? 1.0 : d2) <= radio_node_thr(r, ni->B, nj->B)))
            return 0;
        double z = (ni->u + nj->u) * 0.7071067811865476;
        if (z > 4.0) z = 4.0;
        if (z < -4.0) z = -4.0;
        S = (double)r->cfg.sigma_db * z;
        in = 1;
    } else {
        S = radio_shadow_frame(r);
    }
    /* 5 n log10(d^2) = (5 n / ln 10) ln(d^2) */
    double q = r->pl_a + S - (d2 > 1.0 ? 5.0 * (double)r->cfg.exponent * 0.43429448190325176 * log(d2)
                                       : 0.0);
    if (!in && !(q >= fl))
        return 0; /* out of range: below the floor before any wall */
    unsigned f = 0;
    if (r->cfg.occlusion) {
        int w = radio_walls(r, a, b);
        q -= w * (double)r->cfg.wall_db;
        if (w > 0)
            f |= LF_WALLED;
    }
    *p = q;
    /* in range but below the floor: only through walls (in = 1 with the
     * rounding of the log next to the product test apart) */
    return f | (q >= fl ? LF_HEARD : LF_FLOOR);
}

/* The counters of one (frame, receiver) pair's stages 1-3; 1 if heard,
 * with its PER for a len-byte frame in *per. No flag: out of range (not
 * a pair, as a disk receiver beyond rcomm). */
int radio_link_count(struct radio *r, unsigned f, double p, size_t len, float *per)
{
    *per = 0.0f;
    if (f == 0)
        return 0;
    r->st.rx_pairs++;
    if (f & LF_WALLED)
        r->st.walled++;
    if (f & LF_OCCLUDED) {
        r->st.occluded++;
        return 0;
    }
    if (f & LF_FLOOR) {
        r->st.floor++;
        return 0;
    }
    if (r->cfg.model == RADIO_MODEL_PATHLOSS)
        *per = (float)radio_pl_per_drawn(r, p, len);
    return 1;
}

/* 1 if j hears i's frame (carrier sense): no counter. */
int radio_link_heard(struct radio *r, int32_t tick, int i, int j)
{
    double p;
    return (radio_link_eval(r, tick, i, j, &p) & LF_HEARD) != 0;
}

/* Stages 3 (the PER draw) and 4 for a pair that was heard: 1 lost, 0
 * through, or RADIO_ERR_NOMEM. */
int radio_draw_loss(struct radio *r, int32_t tick, int src, int dst, float per)
{
    if (per > 0.0f && vigil_rng_unit(&r->rng_pl) < per) {
        r->st.pl_drop++;
        return 1;
    }
    if (r->cfg.burst) {
        int bad = radio_ge_state(r, tick, src, dst);
        if (bad < 0)
            return bad;
        float l = bad ? r->cfg.loss_bad : r->cfg.loss_good;
        if (l > 0.0f && vigil_rng_unit(&r->rng_ge) < l) {
            r->st.burst_lost++;
            return 1;
        }
    }
    return 0;
}
