/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tests/support/lcm_forge.c - `lcm-forge --lcm URL [--keyed] [--seed N]`: a
 * second process on a distributed run's channels that tries to steer it
 * (tests/sim/test_control.sh).
 * It listens to the world's clocks and the
 * nodes' DONEs and HELLOs and, on each new tick of the world:
 *   - repeats the clock, and replays the one of 64 ticks before;
 *   - sends quits: a stranger's (another run id and file hash), one with
 *     the run's hash and another run id, and clocks with the run's id and
 *     another file's hash;
 *   - sends, for each shard with UAVs to step, a DONE with its nonce, the
 *     run's id, tick and boots, and for UAV 2 a setpoint far outside the
 *     area (for the others, every 10th tick, a speed no UAV has); and a
 *     plausible DONE with one shard's nonce for a UAV of another shard;
 *   - sends HELLOs for every UAV with the run's file hash (live ones, the
 *     one the scenario failed, one not yet joined);
 *   - once, floods the VIGIL_RX channel of UAV 2's shard with 5000 batches
 *     stamped tick INT32_MAX; sends batches of the next tick stamped with
 *     another run id; and clocks and DONEs whose counts claim more than the
 *     message holds.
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

#include "control_lcm.h"
#include "lockstep.h"
#include "vigil_clock_t.h"
#include "vigil_done_t.h"
#include "vigil_hello_t.h"
#include "vigil_rx_t.h"

#define HIST 64
#define SHARDS 64
#define FORGED 0x40000000 /* known[] of its own DONEs */

struct forge {
    lcm_t *down, *up;
    int keyed;
    uint64_t rng;
    int32_t max_tick;
    int have;
    vigil_clock_t *hist[HIST]; /* the world's clocks by tick % HIST (copies) */
    vigil_done_t *last_done[SHARDS]; /* each shard's last genuine DONE (copies) */
    vigil_hello_t *last_hello;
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

/* A message whose first dynamic count (after the type hash) claims far more
 * than the message holds. */
static void pub_bad_count(struct forge *f, lcm_t *lcm, const char *chan, uint8_t *enc, int n)
{
    if (n < 16)
        return;
    enc[8] = 0x7f;
    enc[9] = enc[10] = enc[11] = 0xff;
    lcm_publish(lcm, chan, enc, (unsigned)n);
    f->sent++;
}

/* A DONE with shard k's nonce for its active UAVs, or (uav_other > 0) for
 * that UAV of another shard alone. */
static void forge_done(struct forge *f, const vigil_clock_t *m, int k, int uav_other)
{
    enum { MAXN = 4096 };
    static int32_t id[MAXN], boot[MAXN], z32[MAXN], mark[MAXN];
    static float cx[MAXN], cy[MAXN], cz[MAXN], sp[MAXN], fz[MAXN], vm[MAXN];
    static int8_t mode[MAXN], dir[MAXN], z8[MAXN];
    static int16_t z16[MAXN];
    int n = 0, t = m->tick, implausible = 0, nstep = m->nstep > 0 ? m->nstep : 1;
    /* an entry per tick of the clock's window and UAV, as a node's */
    for (int e = m->first[k], j = 0; j < nstep && n < MAXN; e++) {
        if (e == m->first[k] + m->count[k]) {
            e = m->first[k] - 1;
            j++;
            continue;
        }
        if (!m->active[e])
            continue;
        int two = m->id[e] == 2 && !uav_other;
        id[n] = uav_other > 0 ? uav_other : m->id[e];
        boot[n] = m->boot[e];
        cx[n] = two ? 1995.0f : m->x[e]; /* the others: where they are */
        cy[n] = two ? 2002.0f : m->y[e];
        cz[n] = m->z[e];
        sp[n] = !uav_other && t % 10 == 3 ? 500.0f : 0.0f;
        implausible |= two || sp[n] > 1.0f;
        mode[n] = 1;
        dir[n] = 1;
        vm[n] = 0.0f;
        fz[n] = 0.0f;
        mark[n] = FORGED;
        n++;
        if (uav_other > 0)
            break;
    }
    if (n == 0 || (!uav_other && !implausible))
        return;
    vigil_done_t d = { .n = n, .tick = t, .nstep = nstep,
                       .run_id = m->run_id, .nonce = m->nonce[k],
                       .id = id, .boot = boot, .ntx = z16, .cx = cx, .cy = cy, .cz = cz,
                       .speed = sp, .mode = mode, .s = fz, .a = fz, .b = fz, .vmax = vm,
                       .dir = dir, .known = mark, .rx_ok = z32, .rx_rejected = z32,
                       .moves = z32, .home_moves = z32, .rphase = z8, .rev = z16,
                       .claims = z32, .resolved = z32, .yielded = z32 };
    pub_done(f, &d);
}

/* The block of the shard hosting UAV id, or -1. */
static int block_of(const vigil_clock_t *m, int id)
{
    for (int k = 0; k < m->nshard; k++)
        for (int e = m->first[k]; e < m->first[k] + m->count[k]; e++)
            if (m->id[e] == id)
                return k;
    return -1;
}

static void attack(struct forge *f, const vigil_clock_t *m)
{
    int32_t t = m->tick;
    /* repeated, and replayed from 64 ticks before */
    pub_clock(f, m);
    const vigil_clock_t *old = t >= HIST ? f->hist[(t - HIST + 1) % HIST] : NULL;
    if (t % 50 == 0 && old && old->tick == t - HIST + 1)
        pub_clock(f, old);
    if (t % 100 == 7) {
        vigil_clock_t c = *m; /* shallow: the arrays are the world's clock's */
        c.quit = 1;
        c.run_id = (int64_t)(rnd(f) >> 1);
        c.cfg_hash = (int64_t)rnd(f);
        pub_clock(f, &c); /* a stranger's quit */
        c.cfg_hash = m->cfg_hash;
        pub_clock(f, &c); /* the run's file, another run */
        c = *m;
        c.cfg_hash ^= 1;
        pub_clock(f, &c); /* the run's id, another file */
        c.quit = 1;
        pub_clock(f, &c);
    }
    /* DONEs no UAV can send; and one for a UAV of another shard */
    for (int k = 0; k < m->nshard; k++)
        forge_done(f, m, k, 0);
    int k2 = block_of(m, 2);
    if (m->nshard >= 2 && t % 10 == 4 && k2 >= 0)
        forge_done(f, m, k2 == 0 ? 1 : 0, 2);
    /* HELLOs for every UAV: flying, failed by the scenario, not joined */
    if (t % 100 == 11)
        for (int e = 0; e < m->nuav; e++) {
            int32_t id = m->id[e];
            vigil_hello_t h = { .n = 1, .cfg_hash = m->cfg_hash,
                                .run_id = (t / 100) % 2 ? m->run_id : 0,
                                .nonce = (int64_t)(rnd(f) >> 1) | 1, .id = &id };
            vigil_hello_t_publish(f->up, "VIGIL_HELLO", &h);
            f->sent++;
        }
    if (k2 >= 0) {
        char chan[40];
        snprintf(chan, sizeof chan, "VIGIL_RX_%016llx", (unsigned long long)m->nonce[k2]);
        static int32_t src = 1, dst = 2;
        static int16_t len = 16;
        static int8_t kind = 0;
        static uint8_t data[16];
        vigil_rx_t b = { .n = 1, .nbytes = 16, .run_id = m->run_id, .nonce = m->nonce[k2],
                         .tick = INT32_MAX, .src = &src, .dst = &dst, .len = &len,
                         .kind = &kind, .data = data };
        /* batches from the far future, and of another run */
        if (!f->flooded && t >= 100) {
            for (int k = 0; k < 5000; k++) {
                data[0] = (uint8_t)k;
                vigil_rx_t_publish(f->down, chan, &b);
                if (k % 500 == 499) { /* let the receivers drain */
                    struct timespec ts = { 0, 2000000 };
                    nanosleep(&ts, NULL);
                }
            }
            f->sent += 5000;
            f->flooded = 1;
        }
        if (t % 20 == 5) {
            b.run_id = m->run_id ^ 0x5a5a;
            b.tick = t + 1;
            vigil_rx_t_publish(f->down, chan, &b);
            f->sent++;
        }
    }
    /* counts that claim more than the message holds */
    if (t % 100 == 17) {
        static uint8_t enc[1 << 16];
        int n = vigil_clock_t_encode(enc, 0, sizeof enc, m);
        if (n > 0)
            pub_bad_count(f, f->down, "VIGIL_CLOCK", enc, n);
        const vigil_done_t *d = f->last_done[0];
        n = d ? vigil_done_t_encode(enc, 0, sizeof enc, d) : -1;
        if (n > 0)
            pub_bad_count(f, f->up, "VIGIL_DONE", enc, n);
    }
    if (!f->keyed)
        return;
    /* keyed run: copies of its own messages, fields changed, tags kept */
    vigil_clock_t c = *m;
    c.tick = t + 1;
    c.sim_us += 100000;
    pub_clock(f, &c);
    c = *m;
    c.quit = 1;
    pub_clock(f, &c);
    for (int k = 0; k < SHARDS; k++)
        if (f->last_done[k] && t % 5 == 0 && f->last_done[k]->n > 0) {
            vigil_done_t *d = f->last_done[k];
            int32_t tick0 = d->tick;
            float cx0 = d->cx[0];
            d->tick = t;
            d->cx[0] += 3.0f;
            pub_done(f, d);
            d->tick = tick0;
            d->cx[0] = cx0;
        }
    if (f->last_hello && t % 100 == 13) {
        vigil_hello_t h = *f->last_hello;
        h.nonce ^= 0x77;
        vigil_hello_t_publish(f->up, "VIGIL_HELLO", &h);
        f->sent++;
    }
}

static void on_clock(const vigil_clock_t *m, struct forge *f)
{
    const vigil_clock_t *last = f->hist[f->max_tick % HIST];
    /* its own copies (keyed: they carry the tag of the clock copied) */
    int own = f->keyed && f->have && m->tag == f->copy_tag;
    f->heard = time(NULL);
    if (m->quit)
        return;
    if (own || m->tick < 0 ||
        (f->have && last && (m->run_id != last->run_id || m->tick <= f->max_tick)))
        return;
    f->max_tick = m->tick;
    f->have = 1;
    if (f->hist[m->tick % HIST])
        vigil_clock_t_destroy(f->hist[m->tick % HIST]);
    f->hist[m->tick % HIST] = vigil_clock_t_copy(m);
    f->copy_tag = m->tag;
    attack(f, m);
}

static void on_done(const vigil_done_t *m, struct forge *f)
{
    /* the genuine ones, not its own */
    for (int k = 0; k < m->n; k++)
        if (m->known[k] == FORGED)
            return;
    int slot = -1;
    for (int k = 0; k < SHARDS && slot < 0; k++)
        if (!f->last_done[k] || f->last_done[k]->nonce == m->nonce)
            slot = k;
    if (slot < 0)
        return;
    if (f->last_done[slot])
        vigil_done_t_destroy(f->last_done[slot]);
    f->last_done[slot] = vigil_done_t_copy(m);
}

static void on_hello(const vigil_hello_t *m, struct forge *f)
{
    if (f->last_hello)
        vigil_hello_t_destroy(f->last_hello);
    f->last_hello = vigil_hello_t_copy(m);
}

/* Its own forged counts reach it too: decoded only after the size check
 * of control_lcm.h, as the world and the nodes do (LCM's generated decoder
 * would allocate what the count claims). */
#define RAW(T, fn)                                                                         \
    static void raw_##fn(const lcm_recv_buf_t *rb, const char *ch, void *u)                \
    {                                                                                      \
        (void)ch;                                                                          \
        static const struct ctl_key none;                                                  \
        static struct ctl_buf scratch;                                                     \
        static T m;                                                                        \
        if (ctl_dec_##fn(rb, &none, &m, &scratch) == 1) {                                  \
            on_##fn(&m, u);                                                                \
            T##_decode_cleanup(&m);                                                        \
        }                                                                                  \
    }
RAW(vigil_clock_t, clock)
RAW(vigil_done_t, done)
RAW(vigil_hello_t, hello)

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
    lcm_subscription_set_queue_capacity(lcm_subscribe(f.down, "VIGIL_CLOCK", raw_clock, &f), 0);
    lcm_subscription_set_queue_capacity(lcm_subscribe(f.up, "VIGIL_DONE", raw_done, &f), 0);
    lcm_subscription_set_queue_capacity(lcm_subscribe(f.up, "VIGIL_HELLO", raw_hello, &f), 0);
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
