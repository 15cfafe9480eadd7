/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/radio.c - the radio medium (radio.h): set-up, the send loop
 * that takes a frame through the models' stages to its receivers, the
 * independent faults and the delivery queue. The index, the models and
 * airtime are in radio_index.c, radio_pathloss.c, radio_occlusion.c,
 * radio_burst.c and radio_airtime.c.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "radio_int.h"

int radio_grow(void **p, size_t *cap, size_t need, size_t elem)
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

static int models_init(struct radio *r, uint64_t seed)
{
    const struct radio_cfg *c = &r->cfg;
    r->seed = seed;
    r->air_tick = -1;
    r->range = c->rcomm;
    r->ring_n = 1;
    if (c->model != RADIO_MODEL_DISK && c->model != RADIO_MODEL_PATHLOSS)
        return RADIO_ERR_ARG;
    if (c->model == RADIO_MODEL_PATHLOSS) {
        int rc = radio_pl_setup(r, seed);
        if (rc != 0)
            return rc;
    }
    if (c->burst && !(c->p_gb >= 0.0f && c->p_gb <= 1.0f && c->p_bg >= 0.0f && c->p_bg <= 1.0f &&
                      c->loss_good >= 0.0f && c->loss_good <= 1.0f && c->loss_bad >= 0.0f &&
                      c->loss_bad <= 1.0f))
        return RADIO_ERR_ARG;
    if (c->bitrate < 0.0 || !isfinite(c->bitrate) || c->tick_us < 0)
        return RADIO_ERR_ARG;
    if (c->bitrate > 0.0 && (double)RADIO_FRAME_MAX * 8.0 / c->bitrate > radio_tick_s(r))
        return RADIO_ERR_ARG; /* a longest frame must fit in a tick */
    vigil_rng_seed(&r->rng_pl, seed, 0x706cu);
    vigil_rng_seed(&r->rng_ge, seed, 0x6765u);
    vigil_rng_seed(&r->rng_air, seed, 0x6169u);
    if (c->occlusion && c->n_bld > 0) {
        int rc = radio_occl_setup(r);
        if (rc != 0)
            return rc;
    }
    r->cfg.bld = NULL; /* the caller's array is not kept */
    return 0;
}

int radio_models_on(const struct radio *r)
{
    return radio_models_any(r);
}

void radio_describe(const struct radio *r, char *buf, size_t cap)
{
    const struct radio_cfg *c = &r->cfg;
    size_t n = 0;
    buf[0] = '\0';
#define PUT(...) do { if (n < cap) { int k_ = snprintf(buf + n, cap - n, __VA_ARGS__); \
                      if (k_ > 0) n += (size_t)k_; } } while (0)
    if (!radio_models_any(r))
        return;
    if (c->model == RADIO_MODEL_PATHLOSS) {
        int l1, l2;
        double a = radio_pl_range50(c, 32, &l1), b = radio_pl_range50(c, 255, &l2);
        PUT("path loss (P_tx %.1f dBm, L0 %.1f dB, n %.2f, sigma %.2f dB, tau %.1f s, "
            "N0 %.1f dBm, sensitivity %.1f dBm): 50 %% range %.2f m (32 B)%s, %.2f m (255 B)%s "
            "vs rcomm %.2f m; candidates within %.2f m", (double)c->tx_dbm, (double)c->l0_db,
            (double)c->exponent, (double)c->sigma_db, (double)c->tau_s, (double)c->noise_dbm,
            (double)c->sens_dbm, a, l1 == 2 ? " = max_range" : l1 ? " (sensitivity)" : "", b,
            l2 == 2 ? " = max_range" : l2 ? " (sensitivity)" : "", (double)c->rcomm,
            (double)r->range);
    } else {
        PUT("disk, rcomm %.2f m", (double)c->rcomm);
    }
    if (c->occlusion) {
        if (c->model == RADIO_MODEL_PATHLOSS)
            PUT("; occlusion by %d buildings, %.1f dB per wall", r->n_bld, (double)c->wall_db);
        else
            PUT("; occlusion by %d buildings (a blocked line of sight drops the frame)", r->n_bld);
    }
    if (c->burst) {
        double s = (double)c->p_gb + (double)c->p_bg, pb = s > 0 ? (double)c->p_gb / s : 0;
        PUT("; Gilbert-Elliott p_gb %.4g p_bg %.4g loss %.3g/%.3g (stationary loss %.4f)",
            (double)c->p_gb, (double)c->p_bg, (double)c->loss_good, (double)c->loss_bad,
            (1 - pb) * (double)c->loss_good + pb * (double)c->loss_bad);
    }
    if (c->bitrate > 0.0)
        PUT("; airtime at %.0f bit/s (255 B: %.2f ms)%s", c->bitrate,
            RADIO_FRAME_MAX * 8.0 / c->bitrate * 1e3, c->csma ? ", carrier sense" : ", ALOHA");
#undef PUT
}

int radio_init(struct radio *r, const struct radio_cfg *cfg, uint64_t seed)
{
    memset(r, 0, sizeof *r);
    r->cfg = *cfg;
    if (!(cfg->rcomm > 0.0f) || !isfinite(cfg->rcomm) || cfg->delay < 0 ||
        cfg->reorder_max < 0)
        return RADIO_ERR_ARG;
    if (cfg->delay > 10000 || cfg->reorder_max > 10000)
        return RADIO_ERR_ARG; /* the ring index is 16 bits */
    r->ring = cfg->delay + cfg->reorder_max + 3;
    r->b = calloc((size_t)r->ring, sizeof *r->b);
    if (!r->b)
        return RADIO_ERR_NOMEM;
    for (int i = 0; i < r->ring; i++)
        r->b[i].ftick = -1;
    vigil_rng_seed(&r->rng, seed, 0x7261646fu);
    return models_init(r, seed);
}

void radio_free(struct radio *r)
{
    if (r->b)
        for (int i = 0; i < r->ring; i++) {
            free(r->b[i].f);
            free(r->b[i].d);
        }
    free(r->b);
    free(r->cell_start);
    free(r->cell_items);
    free(r->cell_of);
    free(r->nb);
    free(r->bld);
    free(r->bcell_start);
    free(r->bcell_items);
    free(r->bstamp);
    free(r->ge);
    free(r->tx);
    free(r->rx);
    free(r->rec);
    free(r->heap);
    free(r->busy);
    free(r->ztab);
    free(r->lbtab);
    free(r->nd);
    free(r->cellB);
    free(r->pc_p);
    free(r->pc_fl);
    memset(r, 0, sizeof *r);
}

static int schedule(struct radio *r, int32_t due, uint32_t frame, int ring, int dst,
                    size_t len)
{
    struct radio_bucket *b = &r->b[radio_bucket_of(r, due)];
    if (GROW(b->d, b->capd, b->nd + 1) != 0) {
        r->st.refused++;
        return RADIO_ERR_NOMEM;
    }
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
    return 0;
}

/* Stage 6 and the queue: one (frame, receiver) pair that got through the
 * models, with the independent faults drawn from the medium's first stream
 * in a fixed order. */
int radio_deliver_one(struct radio *r, int32_t tick, uint32_t fi, int ring, int dst, size_t len)
{
    int rc = 0;
    if (r->cfg.loss > 0.0f && vigil_rng_unit(&r->rng) < r->cfg.loss) {
        r->st.lost++;
        return 0;
    }
    int copies = 1;
    if (r->cfg.dup > 0.0f && vigil_rng_unit(&r->rng) < r->cfg.dup) {
        copies = 2;
        r->st.duplicated++;
    }
    for (int c = 0; c < copies; c++) {
        int32_t due = tick + 1 + r->cfg.delay;
        if (r->cfg.reorder > 0.0f && vigil_rng_unit(&r->rng) < r->cfg.reorder) {
            due += 1 + (int32_t)vigil_rng_below(&r->rng, (uint32_t)r->cfg.reorder_max);
            r->st.reordered++;
        }
        if (schedule(r, due, fi, ring, dst, len) != 0)
            rc = RADIO_ERR_NOMEM;
    }
    return rc;
}

/* link_eval's verdict on a pair. */
#define LF_HEARD 1u
#define LF_OCCLUDED 2u
#define LF_FLOOR 4u
#define LF_WALLED 8u

/* Stages 1-3 of the pair i -> j at tick without a draw (shadowing is a
 * hash; with tau = 0 a draw of its own stream): LF_ flags, and the
 * received power in *p (path loss). */
static unsigned link_eval(struct radio *r, int32_t tick, int i, int j, double *p)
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
 * with its PER for a len-byte frame in *per. */
static int link_count(struct radio *r, unsigned f, double p, size_t len, float *per)
{
    *per = 0.0f;
    if (f & LF_OCCLUDED)
        r->st.occluded++;
    if (f & LF_WALLED)
        r->st.walled++;
    if (f & LF_FLOOR)
        r->st.pl_lost++;
    if (!(f & LF_HEARD))
        return 0;
    if (r->cfg.model == RADIO_MODEL_PATHLOSS)
        *per = (float)radio_pl_per_drawn(r, p, len);
    return 1;
}

/* 1 if j hears i's frame (carrier sense): no counter. */
int radio_link_heard(struct radio *r, int32_t tick, int i, int j)
{
    double p;
    return (link_eval(r, tick, i, j, &p) & LF_HEARD) != 0;
}

/* Stages 3 (the PER draw) and 4 for a pair that was heard: 1 lost, 0
 * through, or RADIO_ERR_NOMEM. */
int radio_draw_loss(struct radio *r, int32_t tick, int src, int dst, float per)
{
    if (per > 0.0f && vigil_rng_unit(&r->rng_pl) < per) {
        r->st.pl_lost++;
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

int radio_send(struct radio *r, int32_t tick, int slot, const uint8_t *buf, size_t len)
{
    if (len > RADIO_FRAME_MAX || slot < 0 || slot >= r->n)
        return RADIO_ERR_ARG;
    r->st.sent++;
    if (!r->cfg.enabled)
        return 0;
    if (r->cell_of[slot] < 0)
        return 0; /* a dead sender reaches nobody */
    int airtime = r->cfg.bitrate > 0.0;
    if (airtime && r->air_tick != tick && r->ntx > 0 && radio_flush(r, r->air_tick) != 0)
        return RADIO_ERR_NOMEM;
    uint64_t np;
    /* stages 1-3 are a function of (tick, sender, receiver) unless the
     * shadowing is drawn per frame: a sender's next frames in the tick
     * reuse its candidates and their evaluation */
    int cacheable = radio_models_any(r) &&
                    (r->cfg.model == RADIO_MODEL_DISK || !(r->cfg.sigma_db > 0.0f) ||
                     r->cfg.tau_s > 0.0f);
    int hit = cacheable && r->pc_valid && r->pc_tick == tick && r->pc_src == slot;
    int k;
    int pre = radio_node_shadow(r);
    if (hit) {
        k = r->pc_k;
        np = r->pc_np;
    } else {
        if (pre) /* nb_cap > n: all of them */
            k = radio_scan_pl(r, tick, slot, r->nb, (int)r->nb_cap, &np);
        else
            k = radio_scan(r, slot, r->nb, (int)r->nb_cap, &np);
        r->pc_valid = 0;
        if (cacheable && GROW(r->pc_p, r->pc_cap, (size_t)k + 1) == 0 &&
            GROW(r->pc_fl, r->pc_cap2, (size_t)k + 1) == 0) {
            for (int t = 0; t < k; t++)
                r->pc_fl[t] = (uint8_t)link_eval(r, tick, slot, r->nb[t], &r->pc_p[t]);
            r->pc_valid = 1;
            r->pc_tick = tick;
            r->pc_src = slot;
            r->pc_k = k;
            r->pc_np = np;
        }
    }
    r->st.pairs += np;
    int ring = radio_bucket_of(r, tick);
    struct radio_bucket *b = &r->b[ring];
    if (b->ftick != tick) {
        b->ftick = tick;
        b->nf = 0;
    }
    if (b->nf >= UINT32_MAX || GROW(b->f, b->capf, b->nf + 1) != 0 ||
        (airtime && GROW(r->tx, r->captx, r->ntx + 1) != 0)) {
        r->st.refused += (uint64_t)k;
        return RADIO_ERR_NOMEM;
    }
    uint32_t fi = (uint32_t)b->nf++;
    struct radio_frame *f = &b->f[fi];
    f->tick = tick;
    f->src = (uint16_t)slot;
    f->len = (uint16_t)len;
    memcpy(f->data, buf, len);
    int rc = 0;
    if (!radio_models_any(r)) {
        for (int t = 0; t < k; t++)
            if (radio_deliver_one(r, tick, fi, ring, r->nb[t], len) != 0)
                rc = RADIO_ERR_NOMEM;
        return rc ? rc : k;
    }
    struct radio_tx *tx = NULL;
    if (airtime) {
        r->air_tick = tick;
        tx = &r->tx[r->ntx++];
        memset(tx, 0, sizeof *tx);
        tx->fi = fi;
        tx->src = (uint16_t)slot;
        tx->len = (uint16_t)len;
        tx->rx0 = (int32_t)r->nrx;
    }
    for (int t = 0; t < k; t++) {
        int j = r->nb[t];
        float per;
        double pw;
        unsigned fl = r->pc_valid && r->pc_src == slot && r->pc_tick == tick
                          ? r->pc_fl[t]
                          : link_eval(r, tick, slot, j, &pw);
        if (r->pc_valid && r->pc_src == slot && r->pc_tick == tick)
            pw = r->pc_p[t];
        if (!link_count(r, fl, pw, len, &per))
            continue;
        if (airtime) { /* decided in radio_flush */
            if (GROW(r->rx, r->caprx, r->nrx + 1) != 0) {
                r->st.refused++;
                rc = RADIO_ERR_NOMEM;
                continue;
            }
            r->rx[r->nrx++] = (struct radio_rx){ .dst = (uint16_t)j, .per = per,
                                                 .tx = (uint32_t)(r->ntx - 1) };
            tx->nrx++;
            continue;
        }
        int lost = radio_draw_loss(r, tick, slot, j, per);
        if (lost < 0) {
            r->st.refused++;
            rc = RADIO_ERR_NOMEM;
            continue;
        }
        if (!lost && radio_deliver_one(r, tick, fi, ring, j, len) != 0)
            rc = RADIO_ERR_NOMEM;
    }
    return rc ? rc : k;
}

size_t radio_due(struct radio *r, int32_t tick, const struct radio_delivery **out)
{
    struct radio_bucket *b = &r->b[radio_bucket_of(r, tick)];
    *out = b->d;
    r->st.delivered += b->nd;
    return b->nd;
}

const uint8_t *radio_payload(struct radio *r, const struct radio_delivery *d,
                             size_t *len, int *src)
{
    const struct radio_frame *f = &r->b[d->ring].f[d->frame];
    *len = f->len;
    *src = f->src;
    if (d->nflip == 0)
        return f->data;
    memcpy(r->scratch, f->data, f->len);
    for (int i = 0; i < d->nflip; i++)
        r->scratch[d->flip[i] / 8u] ^= (uint8_t)(1u << (d->flip[i] % 8u));
    return r->scratch;
}

void radio_done(struct radio *r, int32_t tick)
{
    r->b[radio_bucket_of(r, tick)].nd = 0;
}
