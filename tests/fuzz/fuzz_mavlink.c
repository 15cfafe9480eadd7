/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Fuzz target for the MAVLink parser and codec (firmware/mavlink*.c).
 * The first input byte picks how the rest is read:
 *
 *   even: raw serial bytes;
 *   odd:  a script of frames the harness builds itself, so that the CRC
 *         and the signature are right unless the script damages them:
 *         each step is [sel][len][len payload bytes], sel choosing the
 *         message (or an id not in the table), MAVLink 1 or 2, signed or
 *         not, and one damage (none, a flipped byte, a cut, a duplicate).
 *
 * The stream is then parsed four ways: without and with a key (and a
 * stream table of 3), each fed in one call and in chunks whose sizes come
 * from the input. Invariants:
 *   - the parser holds at most VIGIL_MAV_FRAME_MAX bytes and consumes
 *     only what it is given; the buffers are exactly sized for ASan;
 *   - a refused frame leaves the frame output and the whole signing state
 *     (clock, stream table) byte for byte unchanged;
 *   - an accepted frame lies inside the parser's buffer, its length is its
 *     header's, and a frame of the table decodes, re-encodes, parses again
 *     and decodes to the same struct, never longer than it came;
 *   - feeding in one call or in chunks gives the same events and the
 *     same counters; the counters add up to the events.
 *
 * Build with libFuzzer: make fuzz-mavlink. Build with
 * -DVIGIL_FUZZ_STANDALONE for a main() that runs the files named on the
 * command line, or writes the seed corpus with `--seeds DIR`.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "vigil/err.h"
#include "vigil/mavlink.h"

#define CHECK(c)                                                             \
    do {                                                                     \
        if (!(c)) {                                                          \
            fprintf(stderr, "fuzz_mavlink: invariant failed at line %d: %s\n", \
                    __LINE__, #c);                                           \
            abort();                                                         \
        }                                                                    \
    } while (0)

static const uint8_t fuzz_key[VIGIL_MAV_KEY_LEN] = {
    0x10, 0x32, 0x54, 0x76, 0x98, 0xba, 0xdc, 0xfe, 1, 2, 3, 4, 5, 6, 7, 8,
    9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24};

#define STREAM_MAX 8192u
#define EVENT_MAX 2048u

struct event {
    int rc;
    uint32_t msgid;
    uint16_t raw_len;
    uint16_t crc; /* a digest of the raw bytes */
};

struct run {
    struct event ev[EVENT_MAX];
    unsigned n;
    struct vigil_mav_counts count;
};

static void check_frame(const struct vigil_mav_rx *rx, const struct vigil_mav_frame *f, int rc)
{
    CHECK(f->raw == rx->buf);
    CHECK(f->raw_len <= rx->n && f->raw_len <= VIGIL_MAV_FRAME_MAX);
    unsigned h = f->version == 2 ? VIGIL_MAV_HDR2 : VIGIL_MAV_HDR1;
    CHECK(f->version == 1 || f->version == 2);
    CHECK(f->raw_len == h + f->len + 2u + (f->is_signed ? VIGIL_MAV_SIG_LEN : 0u));
    CHECK(f->payload == f->raw + h);
    CHECK((rc == VIGIL_MAV_FRAME) == (f->msg != NULL));
    if (f->msg == NULL) {
        return;
    }
    CHECK(f->msg->id == f->msgid);
    /* decode, re-encode, parse again, decode: the same struct */
    uint64_t a[32], b[32];
    CHECK(vigil_mav_decode(f, f->msg, a) == 0);
    uint8_t out[VIGIL_MAV_FRAME_MAX];
    struct vigil_mav_tx tx = {NULL, f->sys, f->comp, f->seq, (uint8_t)(f->version == 1)};
    int n = vigil_mav_send(&tx, f->msg, a, out, sizeof out);
    CHECK(n > 0);
    CHECK((unsigned)n <= f->raw_len - (f->is_signed ? VIGIL_MAV_SIG_LEN : 0u));
    struct vigil_mav_rx again;
    struct vigil_mav_frame g;
    size_t used;
    vigil_mav_rx_init(&again, NULL);
    CHECK(vigil_mav_parse(&again, out, (size_t)n, &used, &g) == VIGIL_MAV_FRAME);
    CHECK(used == (size_t)n && g.msg == f->msg && g.seq == f->seq);
    CHECK(vigil_mav_decode(&g, g.msg, b) == 0);
    CHECK(memcmp(a, b, f->msg->size) == 0);
}

/* Parses s in chunks (sizes from sizes[], cycled; 0 entries: one call),
 * with a key or without, recording every event. */
static void parse_stream(const uint8_t *s, size_t n, const uint8_t *sizes, size_t nsizes,
                         int keyed, struct run *r)
{
    struct vigil_mav_sign sign;
    struct vigil_mav_stream streams[3];
    memset(streams, 0, sizeof streams);
    CHECK(vigil_mav_sign_init(&sign, fuzz_key, 0, 1000u, streams, 3) == 0);
    struct vigil_mav_rx rx;
    vigil_mav_rx_init(&rx, keyed ? &sign : NULL);
    r->n = 0;
    size_t off = 0, k = 0;
    for (size_t guard = 0; guard < 4u * STREAM_MAX + 8u; guard++) {
        size_t want = n - off;
        if (nsizes > 0) {
            size_t c = (size_t)(sizes[k++ % nsizes] % 40u) + 1u;
            want = want < c ? want : c;
        }
        /* an exactly sized copy of the chunk: an overread hits a redzone */
        uint8_t *chunk = malloc(want > 0 ? want : 1);
        CHECK(chunk != NULL);
        if (want > 0) {
            memcpy(chunk, s + off, want);
        }
        struct vigil_mav_frame f, keep_f;
        memset(&f, 0xA5, sizeof f);
        keep_f = f;
        struct vigil_mav_sign keep_sign = sign;
        struct vigil_mav_stream keep_streams[3];
        memcpy(keep_streams, streams, sizeof streams);
        size_t used = (size_t)-1;
        int rc = vigil_mav_parse(&rx, chunk, want, &used, &f);
        free(chunk);
        CHECK(used <= want);
        CHECK(rx.n <= VIGIL_MAV_FRAME_MAX);
        off += used;
        if (rc < 0) {
            CHECK(memcmp(&f, &keep_f, sizeof f) == 0);
            CHECK(memcmp(&sign, &keep_sign, sizeof sign) == 0);
            CHECK(memcmp(streams, keep_streams, sizeof streams) == 0);
        } else if (rc > 0) {
            check_frame(&rx, &f, rc);
        } else {
            CHECK(used == want);
        }
        if (rc != 0) {
            CHECK(r->n < EVENT_MAX);
            struct event *e = &r->ev[r->n++];
            e->rc = rc;
            e->msgid = rc > 0 ? f.msgid : 0u;
            e->raw_len = rc > 0 ? f.raw_len : 0u;
            e->crc = rc > 0 ? vigil_mav_crc(VIGIL_MAV_CRC_INIT, f.raw, f.raw_len) : 0u;
        }
        CHECK(sign.used <= sign.cap);
        if (rc == 0 && off == n) {
            /* the end of the input: every held byte is given up or read,
             * at most one event a held byte */
            for (unsigned k2 = 0; k2 <= VIGIL_MAV_FRAME_MAX + 1u; k2++) {
                struct vigil_mav_frame g;
                int fr = vigil_mav_flush(&rx, &g);
                CHECK(rx.n <= VIGIL_MAV_FRAME_MAX);
                if (fr == 0) {
                    break;
                }
                CHECK(k2 <= VIGIL_MAV_FRAME_MAX);
                if (fr > 0) {
                    check_frame(&rx, &g, fr);
                }
                CHECK(r->n < EVENT_MAX);
                struct event *e = &r->ev[r->n++];
                e->rc = fr;
                e->msgid = fr > 0 ? g.msgid : 0u;
                e->raw_len = fr > 0 ? g.raw_len : 0u;
                e->crc = fr > 0 ? vigil_mav_crc(VIGIL_MAV_CRC_INIT, g.raw, g.raw_len) : 0u;
            }
            CHECK(rx.n == 0u);
            r->count = rx.count;
            /* the counters add up to the events */
            unsigned pos = 0, neg = 0;
            for (unsigned i = 0; i < r->n; i++) {
                pos += r->ev[i].rc > 0;
                neg += r->ev[i].rc < 0;
            }
            const struct vigil_mav_counts *c = &rx.count;
            CHECK(c->frames + c->unknown == pos);
            CHECK(c->bad_crc + c->bad_flags + c->too_short + c->too_long + c->unsigned_frames +
                      c->bad_signature + c->replay + c->old_timestamp + c->no_stream +
                      c->incomplete == neg);
            return;
        }
    }
    CHECK(!"parser made no progress");
}

/* Builds the frame stream of a script (odd first byte). */
static size_t build_script(const uint8_t *d, size_t n, uint8_t *s)
{
    struct vigil_mav_sign sign;
    struct vigil_mav_stream none[1];
    CHECK(vigil_mav_sign_init(&sign, fuzz_key, 1, 5000u, none, 0) == 0);
    size_t len = 0, i = 0;
    uint8_t seq = 0;
    while (i + 2u <= n && len + 2u * VIGIL_MAV_FRAME_MAX <= STREAM_MAX) {
        uint8_t sel = d[i], pl = d[i + 1u];
        i += 2u;
        size_t take = pl < n - i ? pl : n - i;
        uint8_t payload[VIGIL_MAV_PAYLOAD_MAX];
        memset(payload, 0, sizeof payload);
        memcpy(payload, d + i, take);
        i += take;
        unsigned which = sel % (VIGIL_MAV_MSG_COUNT + 1u);
        int v1 = (sel & 0x20u) != 0u, signd = !v1 && (sel & 0x40u) != 0u;
        struct vigil_mav_tx tx = {signd ? &sign : NULL, (uint8_t)(1u + (sel >> 7)), 1, seq++,
                                  (uint8_t)v1};
        uint8_t *out = s + len;
        int m;
        if (which < VIGIL_MAV_MSG_COUNT) {
            const struct vigil_mav_msg *msg = &vigil_mav_msgs[which];
            size_t plen = v1 ? msg->min_len : (take > 0 ? (take < msg->max_len ? take : msg->max_len) : 1u);
            m = vigil_mav_frame_write(&tx, msg->id, msg->crc_extra, payload, plen, out,
                                      VIGIL_MAV_FRAME_MAX);
        } else {
            m = vigil_mav_frame_write(&tx, v1 ? 150u : 0x10203u, 0, payload, take > 0 ? take : 1u,
                                      out, VIGIL_MAV_FRAME_MAX);
        }
        CHECK(m > 0);
        /* damage: the next byte of the script, if any */
        uint8_t dmg = i < n ? d[i++] : 0u;
        switch (dmg & 3u) {
        case 1: out[(size_t)(dmg >> 2) % (size_t)m] ^= (uint8_t)(1u << (dmg & 7u)); break;
        case 2: m -= (int)((size_t)(dmg >> 2) % (size_t)m); break;
        case 3: memcpy(out + m, out, (size_t)m); m *= 2; break; /* a replay */
        default: break;
        }
        len += (size_t)m;
    }
    return len;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1) {
        return 0;
    }
    static uint8_t stream[STREAM_MAX];
    size_t n;
    if (data[0] & 1u) {
        n = build_script(data + 1, size - 1, stream);
    } else {
        n = size - 1 < STREAM_MAX ? size - 1 : STREAM_MAX;
        memcpy(stream, data + 1, n);
    }
    static struct run whole, chunked;
    for (int keyed = 0; keyed < 2; keyed++) {
        parse_stream(stream, n, NULL, 0, keyed, &whole);
        parse_stream(stream, n, data, size, keyed, &chunked);
        CHECK(whole.n == chunked.n);
        CHECK(memcmp(whole.ev, chunked.ev, whole.n * sizeof whole.ev[0]) == 0);
        CHECK(memcmp(&whole.count, &chunked.count, sizeof whole.count) == 0);
    }
    return 0;
}

#ifdef VIGIL_FUZZ_STANDALONE
/* ---- standalone driver: run files, or write the seed corpus ------------- */

static int run_file(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) {
        perror(path);
        return 1;
    }
    static uint8_t tmp[STREAM_MAX];
    size_t n = fread(tmp, 1, sizeof tmp, fp);
    fclose(fp);
    uint8_t *buf = malloc(n > 0 ? n : 1);
    CHECK(buf != NULL);
    memcpy(buf, tmp, n);
    LLVMFuzzerTestOneInput(buf, n);
    free(buf);
    return 0;
}

static void put_seed(const char *dir, const char *name, const uint8_t *b, size_t n)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *fp = fopen(path, "wb");
    CHECK(fp != NULL);
    CHECK(fwrite(b, 1, n, fp) == n);
    fclose(fp);
}

/* Raw streams of valid frames (each message, signed and not, MAVLink 1),
 * and scripts. */
static void write_seeds(const char *dir)
{
    static uint8_t buf[STREAM_MAX];
    struct vigil_mav_sign sign;
    struct vigil_mav_stream none[1];
    CHECK(vigil_mav_sign_init(&sign, fuzz_key, 2, 90000u, none, 0) == 0);
    for (int mode = 0; mode < 3; mode++) {
        size_t len = 1;
        buf[0] = 0; /* raw */
        for (size_t i = 0; i < VIGIL_MAV_MSG_COUNT; i++) {
            const struct vigil_mav_msg *m = &vigil_mav_msgs[i];
            uint64_t msg[32];
            memset(msg, 0, sizeof msg);
            for (unsigned k = 0; k < m->size; k++) {
                ((uint8_t *)msg)[k] = (uint8_t)(k * 13u + i);
            }
            struct vigil_mav_tx tx = {mode == 1 ? &sign : NULL, 1, 1, (uint8_t)i, (uint8_t)(mode == 2)};
            int n = vigil_mav_send(&tx, m, msg, buf + len, VIGIL_MAV_FRAME_MAX);
            CHECK(n > 0);
            len += (size_t)n;
        }
        static const char *const names[3] = {"raw-v2", "raw-signed", "raw-v1"};
        put_seed(dir, names[mode], buf, len);
    }
    /* a script: every message, signed, then damaged */
    size_t len = 0;
    buf[len++] = 1;
    for (unsigned i = 0; i <= VIGIL_MAV_MSG_COUNT; i++) {
        buf[len++] = (uint8_t)(i | 0x40u);
        buf[len++] = 12;
        for (int k = 0; k < 12; k++) {
            buf[len++] = (uint8_t)(i + 3u * (unsigned)k);
        }
        buf[len++] = (uint8_t)(i % 4u == 0 ? 0 : (i * 5u) % 256u);
    }
    put_seed(dir, "script", buf, len);
}

int main(int argc, char **argv)
{
    if (argc == 3 && strcmp(argv[1], "--seeds") == 0) {
        write_seeds(argv[2]);
        return 0;
    }
    int bad = 0;
    for (int i = 1; i < argc; i++) {
        bad |= run_file(argv[i]);
    }
    return bad;
}
#endif
