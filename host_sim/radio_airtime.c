/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/radio_airtime.c - airtime (radio.h, stage 5): the tick's frames
 * placed in time, carrier sense, collisions and half-duplex at the
 * receivers, then the draws of stages 3-4 and the queue for what got
 * through.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "radio_int.h"

static double air_of(const struct radio *r, size_t len)
{
    return 8.0 * (double)len / r->cfg.bitrate;
}

/* binary min-heap of tx indices by (t0, index) */
static int tx_before(const struct radio *r, uint32_t a, uint32_t b)
{
    return r->tx[a].t0 < r->tx[b].t0 || (r->tx[a].t0 == r->tx[b].t0 && a < b);
}
static void heap_push(struct radio *r, size_t *n, uint32_t v)
{
    size_t i = (*n)++;
    r->heap[i] = v;
    while (i > 0 && tx_before(r, r->heap[i], r->heap[(i - 1) / 2])) {
        uint32_t t = r->heap[i];
        r->heap[i] = r->heap[(i - 1) / 2];
        r->heap[(i - 1) / 2] = t;
        i = (i - 1) / 2;
    }
}
static uint32_t heap_pop(struct radio *r, size_t *n)
{
    uint32_t top = r->heap[0];
    r->heap[0] = r->heap[--(*n)];
    size_t i = 0;
    for (;;) {
        size_t a = 2 * i + 1, b = a + 1, m = i;
        if (a < *n && tx_before(r, r->heap[a], r->heap[m])) m = a;
        if (b < *n && tx_before(r, r->heap[b], r->heap[m])) m = b;
        if (m == i)
            break;
        uint32_t t = r->heap[i];
        r->heap[i] = r->heap[m];
        r->heap[m] = t;
        i = m;
    }
    return top;
}

static int rec_cmp(const void *pa, const void *pb)
{
    const struct radio_rec *a = pa, *b = pb;
    if (a->dst != b->dst) return a->dst < b->dst ? -1 : 1;
    if (a->t0 != b->t0) return a->t0 < b->t0 ? -1 : 1;
    if (a->own != b->own) return a->own > b->own ? -1 : 1;
    return (a->rx > b->rx) - (a->rx < b->rx);
}

/* Carrier sense: accept frames in start order; a frame whose sender hears
 * one in progress moves to that frame's end and goes back in the queue. */
static int csma(struct radio *r, int32_t tick, double T)
{
    if (GROW(r->heap, r->capheap, r->ntx) != 0 || GROW(r->busy, r->capbusy, (size_t)r->n + 1) != 0)
        return RADIO_ERR_NOMEM;
    uint32_t *acc = NULL; /* accepted, in start order: reuse the rx records' space */
    if (GROW(r->rec, r->caprec, r->ntx + 1) != 0)
        return RADIO_ERR_NOMEM;
    acc = (uint32_t *)(void *)r->rec;
    size_t nacc = 0, nh = 0;
    double maxdur = air_of(r, RADIO_FRAME_MAX);
    for (size_t t = 0; t < r->ntx; t++) {
        r->busy[r->tx[t].src] = 0.0;
        if (r->tx[t].sent)
            heap_push(r, &nh, (uint32_t)t);
    }
    uint64_t guard = 0, guard_max = (uint64_t)r->ntx * (r->ntx + 1) + 16;
    while (nh > 0 && guard++ < guard_max) {
        uint32_t x = heap_pop(r, &nh);
        struct radio_tx *f = &r->tx[x];
        double t = f->t0 > r->busy[f->src] ? f->t0 : r->busy[f->src];
        for (size_t q = nacc; q > 0; q--) {
            const struct radio_tx *g = &r->tx[acc[q - 1]];
            if (g->t0 < t - maxdur)
                break;
            if (g->t0 < t && t < g->t1 && g->src != f->src && radio_link_heard(r, tick, g->src, f->src))
                t = g->t1;
        }
        if (t > f->t0) {
            double dur = f->t1 - f->t0;
            if (t + dur > T) {
                f->sent = 0;
                r->st.csma_skip++;
                continue;
            }
            r->st.csma_defer++;
            f->t0 = t;
            f->t1 = t + dur;
            heap_push(r, &nh, x);
            continue;
        }
        acc[nacc++] = x;
        r->busy[f->src] = f->t1;
    }
    return 0;
}

int radio_flush(struct radio *r, int32_t tick)
{
    if (!(r->cfg.bitrate > 0.0) || r->ntx == 0 || r->air_tick != tick) {
        if (r->air_tick != tick) { /* frames of another tick: never on the air */
            for (size_t t = 0; t < r->ntx; t++) {
                r->st.unheard++;
                for (int32_t q = 0; q < r->tx[t].nrx; q++)
                    r->st.unsent++;
            }
            r->ntx = 0;
            r->nrx = 0;
        }
        return 0;
    }
    double T = radio_tick_s(r);
    int rc = 0;
    /* place each sender's run of frames (consecutive sends) in the tick */
    for (size_t t = 0; t < r->ntx;) {
        size_t e = t;
        double total = 0.0;
        while (e < r->ntx && r->tx[e].src == r->tx[t].src)
            total += air_of(r, r->tx[e++].len);
        double at = total < T ? (double)vigil_rng_unit(&r->rng_air) * (T - total) : 0.0;
        for (; t < e; t++) {
            double dur = air_of(r, r->tx[t].len);
            if (at + dur > T) {
                r->tx[t].sent = 0;
                r->st.air_drop++;
                continue;
            }
            r->tx[t].t0 = at;
            r->tx[t].t1 = at + dur;
            r->tx[t].sent = 1;
            at += dur;
        }
    }
    if (r->cfg.csma && csma(r, tick, T) != 0)
        rc = RADIO_ERR_NOMEM;
    /* collisions: every reception and every own transmission per receiver */
    size_t nrec = 0;
    if (rc == 0 && GROW(r->rec, r->caprec, r->nrx + r->ntx) != 0)
        rc = RADIO_ERR_NOMEM;
    if (rc == 0) {
        for (size_t t = 0; t < r->ntx; t++) {
            const struct radio_tx *f = &r->tx[t];
            if (!f->sent)
                continue;
            r->rec[nrec++] = (struct radio_rec){ f->t0, f->t1, (uint32_t)t, f->src, 1 };
            for (int32_t q = f->rx0; q < f->rx0 + f->nrx; q++)
                r->rec[nrec++] = (struct radio_rec){ f->t0, f->t1, (uint32_t)q, r->rx[q].dst, 0 };
        }
        qsort(r->rec, nrec, sizeof *r->rec, rec_cmp);
        for (size_t a = 0; a < nrec;) {
            size_t e = a;
            double end = -1.0;
            size_t hold = a;
            for (; e < nrec && r->rec[e].dst == r->rec[a].dst; e++) {
                const struct radio_rec *c = &r->rec[e];
                if (e > a && c->t0 < end) {
                    const struct radio_rec *h = &r->rec[hold];
                    if (!c->own && !r->rx[c->rx].lost)
                        r->rx[c->rx].lost = h->own ? 2 : 1;
                    if (!h->own && !r->rx[h->rx].lost)
                        r->rx[h->rx].lost = c->own ? 2 : 1;
                }
                if (c->t1 > end) {
                    end = c->t1;
                    hold = e;
                }
            }
            a = e;
        }
    }
    /* what got through: stages 3-4 draws, then stage 6, in send order */
    int ring = radio_bucket_of(r, tick);
    for (size_t t = 0; t < r->ntx; t++) {
        const struct radio_tx *f = &r->tx[t];
        int heard = 0;
        for (int32_t q = f->rx0; q < f->rx0 + f->nrx; q++) {
            const struct radio_rx *x = &r->rx[q];
            if (rc != 0) { /* the tick could not be placed: nothing of it is queued */
                r->st.refused++;
                continue;
            }
            if (!f->sent) {
                r->st.unsent++;
                continue;
            }
            if (x->lost == 1) {
                r->st.collided++;
                continue;
            }
            if (x->lost == 2) {
                r->st.halfduplex++;
                continue;
            }
            int lost = radio_draw_loss(r, tick, f->src, x->dst, x->per);
            if (lost < 0) {
                r->st.refused++;
                rc = RADIO_ERR_NOMEM;
                continue;
            }
            if (lost)
                continue;
            int got;
            if (radio_deliver_one(r, tick, f->fi, ring, x->dst, f->len, &got) != 0)
                rc = RADIO_ERR_NOMEM;
            heard += got;
        }
        if (heard)
            r->st.heard++;
        else
            r->st.unheard++;
    }
    r->ntx = 0;
    r->nrx = 0;
    return rc;
}

