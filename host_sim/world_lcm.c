/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/world_lcm.c - the world's LCM transport: the instances and
 * subscriptions, the in-process frames (VIGIL_TXB over memq:// or a
 * network provider); the distributed mode's exchanges are world_dist.c's.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "world.h"
#include "vigil_batch_t.h"

#define REMOTE_TIMEOUT_MS 10000 /* --lcm in-process: own messages must come back */

static void stage_tx(struct world *w, int slot, const uint8_t *data, int len)
{
    world_stage_tx(w, slot, w->u[slot].nstx, data, len);
}

/* VIGIL_TXB (in-process: up to 32 frames of the tick a message). */
static void on_batch(const lcm_recv_buf_t *rb, const char *chan, const vigil_batch_t *m,
                     void *user)
{
    (void)rb;
    (void)chan;
    struct world *w = user;
    w->memq_handled++;
    if (m->tick != w->tick || m->n < 0 || m->n > 32)
        return;
    for (int k = 0; k < m->n; k++) {
        if (m->src[k] < 1 || m->src[k] > 65534 || m->len[k] < 0 ||
            m->len[k] > RADIO_FRAME_MAX || w->slot_of[m->src[k]] < 0)
            continue;
        stage_tx(w, w->slot_of[m->src[k]], m->data[k], m->len[k]);
    }
}

int world_lcm_open(struct world *w)
{
    const struct world_opts *o = &w->o;
    const char *url = o->lcm_url ? o->lcm_url : "memq://";
    w->memq = strncmp(url, "memq://", 7) == 0;
    if (o->remote && w->memq) {
        snprintf(w->errmsg, sizeof w->errmsg,
                 "a distributed run needs a network provider (--lcm udpm://...)");
        return -1;
    }
    w->lcm = lcm_create(url);
    char up[512];
    if (w->lcm && o->remote) {
        if (sim_up_url(url, up, sizeof up) != 0) {
            snprintf(w->errmsg, sizeof w->errmsg, "--lcm %s: cannot derive the nodes' URL "
                     "(expected udpm://ADDR:PORT...)", url);
            return -1;
        }
        w->lcm_up = lcm_create(up);
    }
    if (!w->lcm || (o->remote && !w->lcm_up)) {
        snprintf(w->errmsg, sizeof w->errmsg,
                 "lcm_create(%s) failed (udpm needs a multicast route: run it in "
                 "a network namespace, see host_sim/scripts/netns.sh)", w->lcm ? up : url);
        return -1;
    }
    if (o->remote) {
        if (world_dist_open(w) != 0)
            return -1;
    } else {
        vigil_batch_t_subscription_t *sb = vigil_batch_t_subscribe(w->lcm, "VIGIL_TXB", on_batch, w);
        vigil_batch_t_subscription_set_queue_capacity(sb, 0);
        w->sub_txb = sb;
    }
    return 0;
}

void world_lcm_close(struct world *w)
{
    if (w->lcm_up) {
        world_dist_close(w);
        lcm_destroy(w->lcm_up);
    }
    if (w->lcm) {
        if (w->sub_txb)
            vigil_batch_t_unsubscribe(w->lcm, w->sub_txb);
        lcm_destroy(w->lcm);
    }
}

/* The tick's batch of in-process frames onto VIGIL_TXB. */
static int flush_batch(struct world *w)
{
    vigil_batch_t *b = &w->batch;
    if (b->n == 0)
        return 0;
    uint64_t p0 = w->o.prof ? prof_now() : 0;
    if (vigil_batch_t_publish(w->lcm, "VIGIL_TXB", b) != 0)
        return world_fail(w, "publish VIGIL_TXB", 0);
    if (w->o.prof) {
        w->prof.lcm += prof_now() - p0;
        w->prof.n_lcm++;
    }
    w->memq_pub++;
    b->n = 0;
    return 0;
}

int world_emit_local(void *user, const uint8_t *frame, int len)
{
    struct world_emit *e = user;
    vigil_batch_t *b = &e->w->batch;
    if (b->n == 32 && flush_batch(e->w) != 0)
        return -1;
    memcpy(b->data[b->n], frame, (size_t)len);
    /* unused bytes zero: the log and the wire carry no stale data */
    memset(b->data[b->n] + len, 0, sizeof b->data[b->n] - (size_t)len);
    b->src[b->n] = e->w->sc->uav[e->slot].id;
    b->len[b->n] = (int16_t)len;
    b->n++;
    e->w->frames_out++;
    return 0;
}

int world_lcm_flush(struct world *w)
{
    if (flush_batch(w) != 0)
        return -1;
    /* memq delivers one message per handle, in publish order; handling
     * exactly what was published avoids a select() per call */
    if (w->memq) {
        uint64_t p0 = w->o.prof ? prof_now() : 0;
        for (uint64_t k = w->memq_handled; k < w->memq_pub; k++)
            if (lcm_handle(w->lcm) != 0)
                return world_fail(w, "lcm_handle", 0);
        if (w->o.prof) {
            w->prof.lcm += prof_now() - p0;
            w->prof.n_lcm++;
        }
        return 0;
    }
    /* another provider (--lcm udpm://...): our own messages come back
     * through the network stack; wait for them, but not forever */
    while (w->memq_handled < w->memq_pub) {
        int rc = lcm_handle_timeout(w->lcm, REMOTE_TIMEOUT_MS);
        if (rc <= 0)
            return world_fail(w, "own LCM messages did not come back (lost or no loopback)", 0);
    }
    return 0;
}

