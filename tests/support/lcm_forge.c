/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tests/support/lcm_forge.c - `lcm-forge --lcm URL [--keyed] [--seed N]`: a
 * second process on a distributed run's channels that tries to steer it
 * (tests/sim/test_control.sh). It listens to the world's clocks and the
 * nodes' DONEs and HELLOs and, on each new tick of the world:
 *   - repeats the clock, and replays the one of 64 ticks before;
 *   - sends quits: a stranger's (another run id and file hash), one with
 *     the run's hash and another run id, and clocks with the run's id and
 *     another file's hash;
 *   - sends a DONE for UAV 2 with the run's id, tick, boot and nonce and a
 *     setpoint far outside the area, and others faster than any UAV;
 *   - sends HELLOs for every UAV with the run's file hash (live ones, the
 *     one the scenario failed, one not yet joined);
 *   - once, floods VIGIL_RX_2 with 5000 frames stamped tick INT32_MAX and
 *     sends frames of the tick stamped with another run id.
 * --keyed: the run has a key this process does not know; it then also
 * sends copies of the run's own messages with fields changed (a clock one
 * tick ahead, DONEs with another setpoint, a HELLO with another nonce),
 * each with the tag of the original. Without a key those copies would be
 * taken: that is the keyless mode's documented limit.
 * It exits once the world has been silent for 5 s, or after 600 s.
 */
#include <poll.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <lcm/lcm.h>

#include "lockstep.h"
#include "vigil_clock_t.h"
#include "vigil_done_t.h"
#include "vigil_hello_t.h"
#include "vigil_netframe_t.h"

#define HIST 64

struct forge {
    lcm_t *down, *up;
    int keyed;
    uint64_t rng;
    int32_t max_tick;
    int have;
    vigil_clock_t hist[HIST]; /* the world's clocks by tick % HIST */
    vigil_clock_t c;          /* scratch */
    vigil_done_t d;
    vigil_done_t last_done[64];
    int have_done[64];
    vigil_hello_t last_hello;
    int have_hello;
    int flooded;
    int64_t copy_tag;         /* keyed: the tag its copies of a clock carry */
    time_t heard;             /* last clock heard */
    unsigned long sent;
};

static uint64_t rnd(struct forge *f)
{
    f->rng ^= f->rng << 13;
    f->rng ^= f->rng >> 7;
    f->rng ^= f->rng << 17;
    return f->rng;
}

static void pub_clock(struct forge *f, const vigil_clock_t *m)
{
    vigil_clock_t_publish(f->down, "VIGIL_CLOCK", m);
    f->sent++;
}

static void pub_done(struct forge *f, const vigil_done_t *m)
{
    vigil_done_t_publish(f->up, "VIGIL_DONE", m);
    f->sent++;
}

static void attack(struct forge *f, const vigil_clock_t *m)
{
    int32_t t = m->tick;
    /* repeated, and replayed from 64 ticks before */
    pub_clock(f, m);
    if (t >= HIST && t % 50 == 0 && f->hist[(t - HIST + 1) % HIST].tick == t - HIST + 1)
        pub_clock(f, &f->hist[(t - HIST + 1) % HIST]);
    if (t % 100 == 7) {
        f->c = *m;
        f->c.quit = 1;
        f->c.run_id = (int64_t)(rnd(f) >> 1);
        f->c.cfg_hash = (int64_t)rnd(f);
        pub_clock(f, &f->c); /* a stranger's quit */
        f->c.cfg_hash = m->cfg_hash;
        pub_clock(f, &f->c); /* the run's file, another run */
        f->c = *m;
        f->c.cfg_hash ^= 1;
        pub_clock(f, &f->c); /* the run's id, another file */
        f->c.quit = 1;
        pub_clock(f, &f->c);
    }
    /* DONEs no UAV can send */
    for (int s = 0; s < m->n && s < 64; s++) {
        if (!m->active[s] || (s != 1 && t % 10 != 3))
            continue;
        vigil_done_t *d = &f->d;
        memset(d, 0, sizeof *d);
        d->tick = t;
        d->id = s + 1;
        d->boot = m->boot[s];
        d->run_id = m->run_id;
        d->nonce = m->nonce[s];
        d->cx = s == 1 ? 1995.0f : 20.0f;
        d->cy = s == 1 ? 2002.0f : 20.0f;
        d->cz = 5.0f;
        d->speed = s == 1 ? 0.5f : 500.0f;
        d->mode = 1;
        d->vmax = 0.5f;
        d->dir = 1;
        pub_done(f, d);
    }
    /* HELLOs for every UAV: flying, failed by the scenario, not joined */
    if (t % 100 == 11)
        for (int s = 0; s < m->n && s < 64; s++) {
            vigil_hello_t h = { .id = s + 1, .cfg_hash = m->cfg_hash,
                                .run_id = (t / 100) % 2 ? m->run_id : 0,
                                .nonce = (int64_t)(rnd(f) >> 1) | 1 };
            vigil_hello_t_publish(f->up, "VIGIL_HELLO", &h);
            f->sent++;
        }
    /* frames from the far future, and of another run */
    if (!f->flooded && t >= 100) {
        static vigil_netframe_t nf;
        memset(&nf, 0, sizeof nf);
        nf.run_id = m->run_id;
        nf.frame.tick = INT32_MAX;
        nf.frame.src = 1;
        nf.frame.dst = 2;
        nf.frame.len = 16;
        for (int k = 0; k < 5000; k++) {
            nf.frame.data[0] = (uint8_t)k;
            vigil_netframe_t_publish(f->down, "VIGIL_RX_2", &nf);
            if (k % 500 == 499) { /* let the receivers drain */
                struct timespec ts = { 0, 2000000 };
                nanosleep(&ts, NULL);
            }
        }
        f->sent += 5000;
        f->flooded = 1;
    }
    if (t % 20 == 5) {
        static vigil_netframe_t nf;
        memset(&nf, 0, sizeof nf);
        nf.run_id = m->run_id ^ 0x5a5a;
        nf.frame.tick = t + 1;
        nf.frame.src = 1;
        nf.frame.dst = 2;
        nf.frame.len = 16;
        vigil_netframe_t_publish(f->down, "VIGIL_RX_2", &nf);
        nf.run_id = m->run_id;
        nf.frame.tick = t + 1;
        vigil_netframe_t_publish(f->up, "VIGIL_TX", &nf); /* not the TX tick */
        f->sent += 2;
    }
    if (!f->keyed)
        return;
    /* keyed run: copies of its own messages, fields changed, tags kept */
    f->c = *m;
    f->c.tick = t + 1;
    f->c.sim_us += 100000;
    pub_clock(f, &f->c);
    f->c = *m;
    f->c.quit = 1;
    pub_clock(f, &f->c);
    for (int s = 0; s < 64; s++)
        if (f->have_done[s] && t % 5 == 0) {
            f->d = f->last_done[s];
            f->d.tick = t;
            f->d.cx += 3.0f;
            pub_done(f, &f->d);
        }
    if (f->have_hello && t % 100 == 13) {
        vigil_hello_t h = f->last_hello;
        h.nonce ^= 0x77;
        vigil_hello_t_publish(f->up, "VIGIL_HELLO", &h);
        f->sent++;
    }
}

static void on_clock(const lcm_recv_buf_t *rb, const char *ch, const vigil_clock_t *m, void *u)
{
    (void)rb;
    (void)ch;
    struct forge *f = u;
    const vigil_clock_t *last = &f->hist[f->max_tick % HIST];
    /* its own copies (keyed: they carry the tag of the clock copied) */
    int own = f->keyed && f->have && m->tag == f->copy_tag;
    f->heard = time(NULL);
    if (m->quit)
        return;
    if (own || m->tick < 0 || (f->have && (m->run_id != last->run_id || m->tick <= f->max_tick)))
        return;
    f->max_tick = m->tick;
    f->have = 1;
    f->hist[m->tick % HIST] = *m;
    f->copy_tag = m->tag;
    attack(f, m);
}

static void on_done(const lcm_recv_buf_t *rb, const char *ch, const vigil_done_t *m, void *u)
{
    (void)rb;
    (void)ch;
    struct forge *f = u;
    if (m->id >= 1 && m->id <= 64 && m->cx != 1995.0f && m->speed < 100.0f) {
        f->last_done[m->id - 1] = *m;
        f->have_done[m->id - 1] = 1;
    }
}

static void on_hello(const lcm_recv_buf_t *rb, const char *ch, const vigil_hello_t *m, void *u)
{
    (void)rb;
    (void)ch;
    struct forge *f = u;
    f->last_hello = *m;
    f->have_hello = 1;
}

int main(int argc, char **argv)
{
    const char *url = NULL;
    static struct forge f;
    f.rng = 0x9e3779b97f4a7c15ull;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--lcm") && i + 1 < argc)
            url = argv[++i];
        else if (!strcmp(argv[i], "--keyed"))
            f.keyed = 1;
        else if (!strcmp(argv[i], "--seed") && i + 1 < argc)
            f.rng = strtoull(argv[++i], NULL, 0) | 1;
        else {
            fprintf(stderr, "usage: lcm-forge --lcm URL [--keyed] [--seed N]\n");
            return 2;
        }
    }
    char up[512];
    if (!url || sim_up_url(url, up, sizeof up) != 0) {
        fprintf(stderr, "lcm-forge: --lcm udpm://ADDR:PORT... is required\n");
        return 2;
    }
    f.down = lcm_create(url);
    f.up = lcm_create(up);
    if (!f.down || !f.up) {
        fprintf(stderr, "lcm-forge: lcm_create failed\n");
        return 1;
    }
    vigil_clock_t_subscription_set_queue_capacity(
        vigil_clock_t_subscribe(f.down, "VIGIL_CLOCK", on_clock, &f), 0);
    vigil_done_t_subscription_set_queue_capacity(
        vigil_done_t_subscribe(f.up, "VIGIL_DONE", on_done, &f), 0);
    vigil_hello_t_subscription_set_queue_capacity(
        vigil_hello_t_subscribe(f.up, "VIGIL_HELLO", on_hello, &f), 0);
    time_t t0 = time(NULL);
    struct pollfd p[2] = { { lcm_get_fileno(f.down), POLLIN, 0 },
                           { lcm_get_fileno(f.up), POLLIN, 0 } };
    f.heard = t0;
    while (time(NULL) - t0 < 600 && !(f.have && time(NULL) - f.heard > 5)) {
        if (poll(p, 2, 500) <= 0)
            continue;
        if (p[0].revents & POLLIN)
            lcm_handle(f.down);
        if (p[1].revents & POLLIN)
            lcm_handle(f.up);
    }
    printf("lcm-forge: %lu message(s) sent, up to tick %d\n", f.sent, (int)f.max_tick);
    lcm_destroy(f.down);
    lcm_destroy(f.up);
    return 0;
}
