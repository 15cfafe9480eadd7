/* SPDX-License-Identifier: BSD-3-Clause */
/* host_sim/control_lcm.c - control messages on the wire: size-checked
 * decoding and tags over the encoding (control_lcm.h). */
#include "control_lcm.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenario.h"

void ctl_buf_free(struct ctl_buf *b)
{
    free(b->p);
    b->p = NULL;
    b->cap = 0;
}

static int reserve(struct ctl_buf *b, size_t n)
{
    if (n <= b->cap)
        return 0;
    size_t cap = b->cap ? b->cap : 4096;
    while (cap < n)
        cap *= 2;
    uint8_t *p = realloc(b->p, cap);
    if (!p)
        return -1;
    b->p = p;
    b->cap = cap;
    return 0;
}

static uint64_t be64(const uint8_t *p)
{
    uint64_t v = 0;
    for (int i = 0; i < 8; i++)
        v = v << 8 | p[i];
    return v;
}

static void put_be64(uint8_t *p, uint64_t v)
{
    for (int i = 7; i >= 0; i--, v >>= 8)
        p[i] = (uint8_t)v;
}

static int32_t be32(const uint8_t *p)
{
    return (int32_t)((uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3]);
}

/* The encoding in b (n bytes, tag field zero): tag it, publish it. */
static int publish(lcm_t *lcm, const char *chan, const struct ctl_key *k, struct ctl_buf *b,
                   int n, int64_t *tag)
{
    if (n < 16 || n > CTL_MSG_MAX)
        return -1;
    if (k->on) {
        *tag = ctl_tag(k, b->p, (size_t)n);
        put_be64(b->p + n - 8, (uint64_t)*tag);
    }
    return lcm_publish(lcm, chan, b->p, (unsigned)n) == 0 ? 0 : -2;
}

#define PUB(name, T)                                                                       \
    int name(lcm_t *lcm, const char *chan, const struct ctl_key *k, T *m, struct ctl_buf *b) \
    {                                                                                      \
        m->tag = 0;                                                                        \
        int n = T##_encoded_size(m);                                                       \
        if (n <= 0 || n > CTL_MSG_MAX || reserve(b, (size_t)n) != 0 ||                     \
            T##_encode(b->p, 0, n, m) != n)                                                \
            return -1;                                                                     \
        return publish(lcm, chan, k, b, n, &m->tag);                                       \
    }
PUB(ctl_pub_clock, vigil_clock_t)
PUB(ctl_pub_done, vigil_done_t)
PUB(ctl_pub_hello, vigil_hello_t)
PUB(ctl_pub_rx, vigil_rx_t)

/* The first nc counts after the type hash, each in 0 .. len; 0 or -1. */
static int counts(const lcm_recv_buf_t *rb, int nc, int32_t *c)
{
    const uint8_t *p = rb->data;
    if (rb->data_size < 8u + 4u * (unsigned)nc + 8u || rb->data_size > CTL_MSG_MAX)
        return -1;
    for (int i = 0; i < nc; i++) {
        c[i] = be32(p + 8 + 4 * i);
        if (c[i] < 0 || (uint32_t)c[i] > rb->data_size)
            return -1;
    }
    return 0;
}

/* The tag over the received bytes with the last 8 zeroed: 1 right (or no
 * key), 0 wrong. */
static int tag_ok(const lcm_recv_buf_t *rb, const struct ctl_key *k, struct ctl_buf *s)
{
    if (!k->on)
        return 1;
    size_t n = rb->data_size;
    if (reserve(s, n) != 0)
        return 0;
    memcpy(s->p, rb->data, n);
    memset(s->p + n - 8, 0, 8);
    return (uint64_t)ctl_tag(k, s->p, n) == be64((const uint8_t *)rb->data + n - 8);
}

#define DEC(name, T, NC, SET)                                                              \
    int name(const lcm_recv_buf_t *rb, const struct ctl_key *k, T *out,                    \
             struct ctl_buf *scratch)                                                      \
    {                                                                                      \
        int32_t c[NC];                                                                     \
        T z;                                                                               \
        memset(&z, 0, sizeof z);                                                           \
        if (rb->data_size < 16 || rb->data_size > CTL_MSG_MAX)                             \
            return -1;                                                                     \
        if (!tag_ok(rb, k, scratch)) /* under a key, before anything else */              \
            return 0;                                                                      \
        if (counts(rb, NC, c) != 0)                                                        \
            return -1;                                                                     \
        SET;                                                                               \
        if (T##_encoded_size(&z) != (int)rb->data_size)                                    \
            return -1;                                                                     \
        if (T##_decode(rb->data, 0, (int)rb->data_size, out) != (int)rb->data_size)        \
            return -1;                                                                     \
        return 1;                                                                          \
    }
DEC(ctl_dec_clock, vigil_clock_t, 2, (z.nshard = c[0], z.nuav = c[1]))
DEC(ctl_dec_done, vigil_done_t, 6,
    (z.n = c[0], z.nframe = c[1], z.nbytes = c[2], z.nlife = c[3], z.nverd = c[4],
     z.nlost = c[5]))
DEC(ctl_dec_hello, vigil_hello_t, 1, (z.n = c[0]))
DEC(ctl_dec_rx, vigil_rx_t, 2, (z.n = c[0], z.nbytes = c[1]))

void ctl_rx_channel(int64_t nonce, char *out, size_t cap)
{
    snprintf(out, cap, "VIGIL_RX_%016llx", (unsigned long long)nonce);
}

/* vigil-node --sizes; see control_lcm.h. */
int ctl_print_sizes(FILE *f)
{
    vigil_clock_t c = { 0 };
    vigil_done_t d = { 0 };
    vigil_rx_t r = { 0 };
    vigil_hello_t h = { 0 };
    int c0 = vigil_clock_t_encoded_size(&c), d0 = vigil_done_t_encoded_size(&d);
    int r0 = vigil_rx_t_encoded_size(&r), h0 = vigil_hello_t_encoded_size(&h);
    c.nuav = 1;
    int cu = vigil_clock_t_encoded_size(&c) - c0;
    c.nuav = 0;
    c.nshard = 1;
    int cs = vigil_clock_t_encoded_size(&c) - c0;
    d.n = 1;
    int du = vigil_done_t_encoded_size(&d) - d0;
    d.n = 0;
    d.nframe = 1;
    int df = vigil_done_t_encoded_size(&d) - d0;
    r.n = 1;
    int rf = vigil_rx_t_encoded_size(&r) - r0;
    h.n = 1;
    int hu = vigil_hello_t_encoded_size(&h) - h0;
    /* a UAV at its most: CTL_MAX_TX frames of 255 bytes, every intruder's life word */
    int worst = du + CTL_MAX_TX * (df + 255) + SIM_MAX_INTRUDERS * 4;
    fprintf(f, "message budget CTL_MSG_MAX = %d bytes\n", CTL_MSG_MAX);
    fprintf(f, "clock_t: %d + %d a shard + %d a UAV\n", c0, cs, cu);
    fprintf(f, "done_t: %d + %d an entry (a UAV's tick of the window) + (%d + length) a frame + "
           "4 an intruder of an entry (responders)\n", d0, du, df);
    fprintf(f, "rx_t: %d + (%d + length) a frame\n", r0, rf);
    fprintf(f, "hello_t: %d + %d a UAV\n", h0, hu);
    fprintf(f, "largest shard, every UAV at %d frames of 255 bytes in a tick: %d UAVs\n",
           CTL_MAX_TX, (CTL_MSG_MAX - d0) / worst);
    fprintf(f, "largest window of a shard of N UAVs: %d / N ticks (at most CTL_WIN_MAX = %d; "
           "the world grants no more)\n", (CTL_MSG_MAX - d0) / worst, CTL_WIN_MAX);
    fprintf(f, "largest shard, every UAV at one 64-byte frame a tick: %d UAVs\n",
           (CTL_MSG_MAX - d0) / (du + df + 64));
    fprintf(f, "VIGIL_RX batch of 1000 UAVs with 20 deliveries of 64 bytes each: %d bytes\n",
           r0 + 1000 * 20 * (rf + 64));
    fprintf(f, "largest run in one clock: %d UAVs (the [uav] id space: %d)\n",
           (CTL_MSG_MAX - c0 - cs) / (cu + cs), SIM_MAX_UAV);
    return fflush(f) == 0 && !ferror(f) ? 0 : -1;
}
