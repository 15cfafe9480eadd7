/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/radio.c - the radio medium (radio.h): set-up, the send loop
 * that takes a frame to the receivers in range and through the models'
 * stages, and the delivery queue handed out per tick. A pair's stages are
 * in radio_link.c; the index, the models and airtime in radio_index.c,
 * radio_pathloss.c, radio_occlusion.c, radio_burst.c and radio_airtime.c.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "radio_int.h"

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

int radio_send(struct radio *r, int32_t tick, int slot, const uint8_t *buf, size_t len)
{
    if (len > RADIO_FRAME_MAX || slot < 0 || slot >= r->n)
        return RADIO_ERR_ARG;
    r->st.sent++;
    if (!r->cfg.enabled || r->cell_of[slot] < 0) {
        r->st.unheard++; /* no radio, or a dead sender: nobody */
        return 0;
    }
    int airtime = r->cfg.bitrate > 0.0;
    if (airtime && r->air_tick != tick && r->ntx > 0 && radio_flush(r, r->air_tick) != 0) {
        r->st.unheard++;
        return RADIO_ERR_NOMEM;
    }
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
                r->pc_fl[t] = (uint8_t)radio_link_eval(r, tick, slot, r->nb[t], &r->pc_p[t]);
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
        /* the frame is refused whole: its candidates count as pairs in range */
        r->st.rx_pairs += (uint64_t)k;
        r->st.refused += (uint64_t)k;
        r->st.unheard++;
        return RADIO_ERR_NOMEM;
    }
    uint32_t fi = (uint32_t)b->nf++;
    struct radio_frame *f = &b->f[fi];
    f->tick = tick;
    f->src = (uint16_t)slot;
    f->len = (uint16_t)len;
    memcpy(f->data, buf, len);
    int rc = 0, got = 0;
    if (!radio_models_any(r)) {
        for (int t = 0; t < k; t++) {
            r->st.rx_pairs++;
            int q;
            if (radio_deliver_one(r, tick, fi, ring, r->nb[t], len, &q) != 0)
                rc = RADIO_ERR_NOMEM;
            got += q;
        }
        if (got)
            r->st.heard++;
        else
            r->st.unheard++;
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
                          : radio_link_eval(r, tick, slot, j, &pw);
        if (r->pc_valid && r->pc_src == slot && r->pc_tick == tick)
            pw = r->pc_p[t];
        if (!radio_link_count(r, fl, pw, len, &per))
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
        if (lost)
            continue;
        int q;
        if (radio_deliver_one(r, tick, fi, ring, j, len, &q) != 0)
            rc = RADIO_ERR_NOMEM;
        got += q;
    }
    if (!airtime) { /* an airtime frame is heard or not in radio_flush */
        if (got)
            r->st.heard++;
        else
            r->st.unheard++;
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

int32_t radio_next_due(const struct radio *r, int32_t from, int32_t to)
{
    /* deliveries are scheduled at most delay + reorder_max + 1 ticks after
     * their send tick, inside the ring: later buckets hold none yet */
    if (to - from > r->ring - 2)
        to = from + r->ring - 2;
    for (int32_t t = from; t <= to; t++)
        if (r->b[radio_bucket_of(r, t)].nd > 0)
            return t;
    return -1;
}
