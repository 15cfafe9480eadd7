/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Tests for the MAVLink parser (firmware/mavlink.c): resynchronisation
 * inside a bad frame, every refusal and its counter, unknown ids, the
 * feeding contract (byte by byte and in one call agree), and MAVLink 2
 * signing: a good frame, a tampered one, a replay, an old timestamp, a
 * full stream table, unsigned frames with a key; refusals change no
 * signing state.
 */
#include <string.h>
#include "vt.h"
#include "vigil/err.h"
#include "vigil/mavlink.h"

static const uint8_t key_a[32] = {0x42, 0x13, 0x37, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13,
                                  14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29};

struct signer {
    struct vigil_mav_sign sign;
    struct vigil_mav_stream streams[4];
};

static void signer_init(struct signer *s, const uint8_t *key, uint8_t link, uint64_t ts,
                        uint16_t cap)
{
    assert_int_equal(vigil_mav_sign_init(&s->sign, key, link, ts, s->streams, cap), 0);
}

/* A MAVLink 2 HEARTBEAT frame with custom_mode = mode, from sys/comp. */
static size_t heartbeat(uint8_t *out, uint8_t sys, uint8_t comp, uint32_t mode,
                        struct vigil_mav_sign *sign, int v1)
{
    struct vigil_mav_heartbeat hb = {2, 12, 0x81, mode, 4, 3};
    struct vigil_mav_tx tx = {sign, sys, comp, 0, (uint8_t)v1};
    int n = vigil_mav_heartbeat_send(&tx, &hb, out, VIGIL_MAV_FRAME_MAX);
    assert_true(n > 0);
    return (size_t)n;
}

#define EV_MAX 64
struct events {
    int rc[EV_MAX];
    uint32_t msgid[EV_MAX];
    uint32_t mode[EV_MAX];
    int n;
};

/* Feeds in, chunk bytes per call (0: all at once), recording each event. */
static void feed(struct vigil_mav_rx *rx, const uint8_t *in, size_t n, size_t chunk,
                 struct events *ev)
{
    size_t off = 0;
    for (int guard = 0; guard < 100000; guard++) {
        size_t want = chunk == 0 ? n - off : (n - off < chunk ? n - off : chunk);
        size_t used = 0;
        struct vigil_mav_frame f;
        int rc = vigil_mav_parse(rx, in + off, want, &used, &f);
        assert_true(used <= want);
        off += used;
        assert_true(rx->n <= VIGIL_MAV_FRAME_MAX);
        if (rc == 0) {
            assert_int_equal(used, want);
            if (off == n) {
                return;
            }
            continue;
        }
        assert_true(ev->n < EV_MAX);
        ev->rc[ev->n] = rc;
        ev->msgid[ev->n] = rc > 0 ? f.msgid : 0xFFFFFFFFu;
        ev->mode[ev->n] = 0;
        if (rc == VIGIL_MAV_FRAME && f.msgid == 0) {
            struct vigil_mav_heartbeat hb;
            assert_int_equal(vigil_mav_heartbeat_decode(&f, &hb), 0);
            ev->mode[ev->n] = hb.custom_mode;
        }
        ev->n++;
    }
    fail_msg("parser did not finish");
}

/* A frame that starts inside a bad one is found: the bad frame's header
 * claims 60 bytes, and a whole HEARTBEAT lies within them. */
static void resync_inside_bad_frame(void **state)
{
    (void)state;
    uint8_t s[512], hb[VIGIL_MAV_FRAME_MAX];
    size_t n = 0;
    size_t h = heartbeat(hb, 1, 1, 111, NULL, 0);
    /* garbage, then a COMMAND_LONG header with a wrong CRC to come */
    s[n++] = 0x00;
    s[n++] = 0x55;
    static const uint8_t bad[] = {0xFD, 40, 0, 0, 3, 1, 1, 76, 0, 0, 0xAA, 0xBB};
    memcpy(s + n, bad, sizeof bad);
    n += sizeof bad;
    memcpy(s + n, hb, h); /* inside the 52 bytes the bad header claims */
    n += h;
    memset(s + n, 0x33, 40); /* the rest of the bad frame and beyond */
    n += 40;
    h = heartbeat(hb, 1, 1, 222, NULL, 0);
    memcpy(s + n, hb, h); /* a frame after it */
    n += h;
    static const size_t chunks[4] = {0, 1, 7, 64};
    for (int c = 0; c < 4; c++) {
        struct vigil_mav_rx rx;
        struct events ev = {{0}, {0}, {0}, 0};
        vigil_mav_rx_init(&rx, NULL);
        feed(&rx, s, n, chunks[c], &ev);
        assert_int_equal(ev.n, 3);
        assert_int_equal(ev.rc[0], VIGIL_ERR_CRC);
        assert_int_equal(ev.rc[1], VIGIL_MAV_FRAME);
        assert_int_equal(ev.mode[1], 111);
        assert_int_equal(ev.rc[2], VIGIL_MAV_FRAME);
        assert_int_equal(ev.mode[2], 222);
        assert_int_equal(rx.count.frames, 2);
        assert_int_equal(rx.count.bad_crc, 1);
        assert_true(rx.count.garbage >= 2u + 40u);
    }
}

/* The input ends inside a frame whose header claims more bytes than came:
 * vigil_mav_flush names it and still returns the whole frame inside it,
 * then a second cut one; nothing is held after. */
static void flush_at_end_of_input(void **state)
{
    (void)state;
    uint8_t s[256], hb[VIGIL_MAV_FRAME_MAX];
    size_t n = 0;
    static const uint8_t cut[] = {0xFD, 200, 0, 0, 3, 1, 1, 76, 0, 0};
    memcpy(s + n, cut, sizeof cut); /* claims 212 bytes, gets far fewer */
    n += sizeof cut;
    size_t h = heartbeat(hb, 1, 1, 333, NULL, 0);
    memcpy(s + n, hb, h);
    n += h;
    memcpy(s + n, hb, 5); /* the start of another, cut short */
    n += 5;
    struct vigil_mav_rx rx;
    struct events ev = {{0}, {0}, {0}, 0};
    vigil_mav_rx_init(&rx, NULL);
    feed(&rx, s, n, 0, &ev);
    assert_int_equal(ev.n, 0); /* all held: the first header waits */
    assert_true(rx.n > 0u);
    int got[8], k = 0;
    uint32_t mode = 0;
    struct vigil_mav_frame f;
    for (int guard = 0; guard < 8; guard++) {
        int rc = vigil_mav_flush(&rx, &f);
        if (rc == 0) {
            break;
        }
        got[k++] = rc;
        if (rc == VIGIL_MAV_FRAME) {
            struct vigil_mav_heartbeat m;
            assert_int_equal(vigil_mav_heartbeat_decode(&f, &m), 0);
            mode = m.custom_mode;
        }
    }
    assert_int_equal(k, 3);
    assert_int_equal(got[0], VIGIL_ERR_EOF);
    assert_int_equal(got[1], VIGIL_MAV_FRAME);
    assert_int_equal(mode, 333);
    assert_int_equal(got[2], VIGIL_ERR_EOF);
    assert_int_equal(rx.count.incomplete, 2);
    assert_int_equal(rx.count.frames, 1);
    assert_int_equal(rx.n, 0);
    assert_int_equal(vigil_mav_flush(&rx, &f), 0);
    assert_int_equal(vigil_mav_flush(NULL, &f), VIGIL_ERR_INVAL);
    assert_string_equal(vigil_mav_reason(VIGIL_ERR_EOF), "incomplete");
}

/* Three frames back to back inside a bad one's length, then false
 * MAVLink 1 starts of a known id (each refused and rescanned): nothing
 * valid is lost. */
static void resync_two_frames_inside(void **state)
{
    (void)state;
    uint8_t s[700], hb[VIGIL_MAV_FRAME_MAX];
    size_t n = 0;
    static const uint8_t bad[] = {0xFE, 200, 0, 1, 1, 0}; /* v1 HEARTBEAT claiming 200 bytes */
    memcpy(s, bad, sizeof bad);
    n += sizeof bad;
    for (uint32_t k = 1; k <= 3; k++) {
        size_t h = heartbeat(hb, 1, 1, k, NULL, k == 2);
        memcpy(s + n, hb, h);
        n += h;
    }
    for (int k = 0; k < 40; k++) { /* a v1 HEARTBEAT header claiming 5 bytes */
        static const uint8_t false_start[6] = {0xFE, 5, 0x11, 0, 0, 0};
        memcpy(s + n, false_start, 6);
        n += 6;
    }
    size_t h = heartbeat(hb, 9, 9, 4, NULL, 0);
    memcpy(s + n, hb, h);
    n += h;
    struct vigil_mav_rx rx;
    struct events ev = {{0}, {0}, {0}, 0};
    vigil_mav_rx_init(&rx, NULL);
    feed(&rx, s, n, 1, &ev);
    int got = 0;
    for (int i = 0; i < ev.n; i++) {
        if (ev.rc[i] == VIGIL_MAV_FRAME) {
            got++;
            assert_int_equal(ev.mode[i], (uint32_t)got);
        } else {
            assert_true(ev.rc[i] < 0);
        }
    }
    assert_int_equal(got, 4);
    assert_int_equal(rx.count.frames, 4);
}

/* Refusals, each counted, each followed by a good frame found. */
static void refusals_are_counted(void **state)
{
    (void)state;
    struct vigil_mav_rx rx;
    struct vigil_mav_frame f;
    uint8_t fr[VIGIL_MAV_FRAME_MAX];
    size_t used;
    vigil_mav_rx_init(&rx, NULL);
    /* an unknown incompat flag: refused as soon as the flags arrive */
    size_t n = heartbeat(fr, 1, 1, 5, NULL, 0);
    fr[2] = 0x02;
    assert_int_equal(vigil_mav_parse(&rx, fr, n, &used, &f), VIGIL_ERR_FLAGS);
    assert_int_equal(used, 3);
    assert_int_equal(rx.count.bad_flags, 1);
    assert_int_equal(vigil_mav_parse(&rx, fr + used, n - used, &used, &f), 0);
    /* a bad CRC */
    n = heartbeat(fr, 1, 1, 5, NULL, 0);
    fr[n - 1] ^= 0x01;
    assert_int_equal(vigil_mav_parse(&rx, fr, n, &used, &f), VIGIL_ERR_CRC);
    assert_int_equal(rx.count.bad_crc, 1);
    assert_int_equal(vigil_mav_parse(&rx, fr + used, n - used, &used, &f), 0);
    /* MAVLink 1 frames of the wrong length, with a valid CRC */
    struct vigil_mav_tx tx = {NULL, 1, 1, 0, 1};
    uint8_t pl[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
    int k = vigil_mav_frame_write(&tx, 0, 50, pl, 8, fr, sizeof fr);
    assert_int_equal(vigil_mav_parse(&rx, fr, (size_t)k, &used, &f), VIGIL_ERR_TRUNC);
    assert_int_equal(vigil_mav_parse(&rx, fr + used, (size_t)k - used, &used, &f), 0);
    k = vigil_mav_frame_write(&tx, 47, 153, pl, 4, fr, sizeof fr); /* MISSION_ACK base is 3 */
    assert_int_equal(vigil_mav_parse(&rx, fr, (size_t)k, &used, &f), VIGIL_ERR_TOOBIG);
    assert_int_equal(vigil_mav_parse(&rx, fr + used, (size_t)k - used, &used, &f), 0);
    /* a MAVLink 2 payload of 0 bytes (a sender always keeps one) */
    static const uint8_t empty_hdr[] = {0xFD, 0, 0, 0, 0, 1, 1, 0, 0, 0};
    memcpy(fr, empty_hdr, sizeof empty_hdr);
    uint16_t c = vigil_mav_crc(VIGIL_MAV_CRC_INIT, fr + 1, 9);
    const uint8_t extra = 50;
    c = vigil_mav_crc(c, &extra, 1);
    fr[10] = (uint8_t)c;
    fr[11] = (uint8_t)(c >> 8);
    assert_int_equal(vigil_mav_parse(&rx, fr, 12, &used, &f), VIGIL_ERR_TRUNC);
    assert_int_equal(vigil_mav_parse(&rx, fr + used, 12 - used, &used, &f), 0);
    assert_int_equal(rx.count.too_short, 2);
    assert_int_equal(rx.count.too_long, 1);
    assert_int_equal(rx.count.frames, 0);
    /* and a good frame after them all */
    n = heartbeat(fr, 1, 1, 5, NULL, 0);
    assert_int_equal(vigil_mav_parse(&rx, fr, n, &used, &f), VIGIL_MAV_FRAME);
    assert_int_equal(rx.count.frames, 1);
    /* a refusal leaves *out as it was */
    struct vigil_mav_frame keep;
    memset(&f, 0x77, sizeof f);
    keep = f;
    n = heartbeat(fr, 1, 1, 5, NULL, 0);
    fr[12] ^= 0xFF;
    assert_int_equal(vigil_mav_parse(&rx, fr, n, &used, &f), VIGIL_ERR_CRC);
    assert_memory_equal(&f, &keep, sizeof f);
    assert_int_equal(vigil_mav_parse(&rx, NULL, 1, &used, &f), VIGIL_ERR_INVAL);
    assert_string_equal(vigil_mav_reason(VIGIL_ERR_CRC), "bad-crc");
    assert_string_equal(vigil_mav_reason(VIGIL_ERR_FLAGS), "bad-incompat-flags");
    assert_string_equal(vigil_mav_reason(VIGIL_ERR_STALE), "old-timestamp");
    assert_string_equal(vigil_mav_reason(-99), "error");
}

/* An id not in the table: handed over whole (a router may forward it),
 * counted apart. */
static void unknown_id_is_given_raw(void **state)
{
    (void)state;
    uint8_t fr[VIGIL_MAV_FRAME_MAX];
    uint8_t pl[5] = {9, 8, 7, 6, 5};
    struct vigil_mav_tx tx = {NULL, 3, 4, 17, 0};
    int n = vigil_mav_frame_write(&tx, 12345u, 99, pl, sizeof pl, fr, sizeof fr);
    assert_int_equal(n, 10 + 5 + 2);
    struct vigil_mav_rx rx;
    struct vigil_mav_frame f;
    size_t used;
    vigil_mav_rx_init(&rx, NULL);
    assert_int_equal(vigil_mav_parse(&rx, fr, (size_t)n, &used, &f), VIGIL_MAV_UNKNOWN);
    assert_null(f.msg);
    assert_int_equal(f.msgid, 12345u);
    assert_int_equal(f.raw_len, n);
    assert_memory_equal(f.raw, fr, (size_t)n);
    assert_memory_equal(f.payload, pl, sizeof pl);
    assert_int_equal(f.seq, 17);
    assert_int_equal(rx.count.unknown, 1);
    assert_int_equal(rx.count.frames, 0);
    struct vigil_mav_heartbeat hb;
    assert_int_equal(vigil_mav_heartbeat_decode(&f, &hb), VIGIL_ERR_KIND);
}

/* The length of a frame whose id is not in the table cannot be checked
 * (its CRC needs the CRC_EXTRA), so after it is returned its bytes are
 * rescanned for frames of the table: garbage that looks like such a header
 * hides nothing. With a key such a header fails its signature instead. */
static void unknown_header_hides_no_frame(void **state)
{
    (void)state;
    uint8_t s[300], hb[VIGIL_MAV_FRAME_MAX];
    static const uint8_t fake[6] = {0xFE, 20, 0, 1, 1, 200}; /* id 200, unknown */
    memcpy(s, fake, 6);
    size_t h = heartbeat(hb, 1, 1, 1, NULL, 0);
    memcpy(s + 6, hb, h);
    memset(s + 6 + h, 0, 40);
    struct vigil_mav_rx rx;
    struct events ev = {{0}, {0}, {0}, 0};
    for (size_t step = 1; step <= 300; step += 299) { /* byte by byte, and whole */
        vigil_mav_rx_init(&rx, NULL);
        ev.n = 0;
        feed(&rx, s, 6 + h + 40, step, &ev);
        assert_int_equal(ev.n, 2);
        assert_int_equal(ev.rc[0], VIGIL_MAV_UNKNOWN);
        assert_int_equal(ev.msgid[0], 200);
        assert_int_equal(ev.rc[1], VIGIL_MAV_FRAME);
        assert_int_equal(ev.msgid[1], 0);
        assert_int_equal(rx.count.unknown, 1);
        assert_int_equal(rx.count.frames, 1);
    }

    struct signer rxs;
    uint8_t sg[VIGIL_MAV_FRAME_MAX];
    signer_init(&rxs, key_a, 0, 0, 2);
    h = heartbeat(sg, 1, 1, 2, &rxs.sign, 0);
    memcpy(s + 6, sg, h);
    memset(s + 6 + h, 0, 40);
    rxs.sign.timestamp = 0;
    vigil_mav_rx_init(&rx, &rxs.sign);
    ev.n = 0;
    feed(&rx, s, 6 + h + 40, 1, &ev);
    assert_int_equal(ev.n, 2);
    assert_int_equal(ev.rc[0], VIGIL_ERR_UNSIGNED);
    assert_int_equal(ev.rc[1], VIGIL_MAV_FRAME);
    assert_int_equal(ev.mode[1], 2);
}

/* ---- signing ----------------------------------------------------------------- */


/* Copies of the receiver's signing state, to show a refusal left it. */
struct snapshot {
    struct vigil_mav_sign sign;
    struct vigil_mav_stream streams[4];
};
static void snap(const struct signer *s, struct snapshot *o)
{
    memcpy(&o->sign, &s->sign, sizeof o->sign);
    memcpy(o->streams, s->streams, sizeof o->streams);
}
static void same(const struct signer *s, const struct snapshot *o)
{
    assert_memory_equal(&o->sign, &s->sign, sizeof o->sign);
    assert_memory_equal(o->streams, s->streams, sizeof o->streams);
}

static int parse_all(struct vigil_mav_rx *rx, const uint8_t *fr, size_t n, struct vigil_mav_frame *f)
{
    size_t used;
    int rc = vigil_mav_parse(rx, fr, n, &used, f);
    size_t more;
    struct vigil_mav_frame g;
    /* whatever the verdict, the rest is consumed without another event */
    assert_int_equal(vigil_mav_parse(rx, fr + used, n - used, &more, &g), 0);
    return rc;
}

static void signing_good_tampered_replayed_old(void **state)
{
    (void)state;
    struct signer tx, rxs;
    uint64_t t0 = 50000000u; /* 500 s after the 2015 epoch */
    signer_init(&tx, key_a, 3, t0, 0);
    signer_init(&rxs, key_a, 0, t0, 2);
    struct vigil_mav_rx rx;
    struct vigil_mav_frame f;
    struct snapshot sn;
    vigil_mav_rx_init(&rx, &rxs.sign);
    uint8_t fr[VIGIL_MAV_FRAME_MAX], again[VIGIL_MAV_FRAME_MAX];

    /* good: accepted, the stream recorded */
    size_t n = heartbeat(fr, 1, 1, 1, &tx.sign, 0);
    assert_int_equal(n, 10 + 9 + 2 + 13);
    assert_int_equal(fr[2], VIGIL_MAV_IFLAG_SIGNED);
    memcpy(again, fr, n);
    assert_int_equal(parse_all(&rx, fr, n, &f), VIGIL_MAV_FRAME);
    assert_true(f.is_signed);
    assert_int_equal(f.link_id, 3);
    assert_int_equal(f.timestamp, t0);
    assert_int_equal(rxs.sign.used, 1);
    assert_int_equal(rxs.streams[0].timestamp, t0);

    /* replayed: the same bytes again */
    snap(&rxs, &sn);
    assert_int_equal(parse_all(&rx, again, n, &f), VIGIL_ERR_REPLAY);
    same(&rxs, &sn);
    assert_int_equal(rx.count.replay, 1);

    /* tampered payload with its CRC made good again: the tag fails */
    n = heartbeat(fr, 1, 1, 2, &tx.sign, 0);
    fr[10] ^= 0x40;
    uint16_t c = vigil_mav_crc(VIGIL_MAV_CRC_INIT, fr + 1, 18);
    const uint8_t extra = 50;
    c = vigil_mav_crc(c, &extra, 1);
    fr[19] = (uint8_t)c;
    fr[20] = (uint8_t)(c >> 8);
    assert_int_equal(parse_all(&rx, fr, n, &f), VIGIL_ERR_AUTH);
    /* tampered timestamp, tag or link id */
    for (size_t at = 21; at < n; at++) {
        n = heartbeat(fr, 1, 1, 2, &tx.sign, 0);
        fr[at] ^= 0x01;
        assert_int_equal(parse_all(&rx, fr, n, &f), VIGIL_ERR_AUTH);
    }
    same(&rxs, &sn);
    assert_int_equal(rx.count.bad_signature, 1 + 13);

    /* another key */
    struct signer other;
    uint8_t key_b[32];
    memcpy(key_b, key_a, 32);
    key_b[31] ^= 0x80;
    signer_init(&other, key_b, 3, t0 + 100u, 0);
    n = heartbeat(fr, 1, 1, 2, &other.sign, 0);
    assert_int_equal(parse_all(&rx, fr, n, &f), VIGIL_ERR_AUTH);

    /* unsigned, MAVLink 2 and 1 */
    n = heartbeat(fr, 1, 1, 2, NULL, 0);
    assert_int_equal(parse_all(&rx, fr, n, &f), VIGIL_ERR_UNSIGNED);
    n = heartbeat(fr, 1, 1, 2, NULL, 1);
    assert_int_equal(parse_all(&rx, fr, n, &f), VIGIL_ERR_UNSIGNED);
    assert_int_equal(rx.count.unsigned_frames, 2);
    same(&rxs, &sn);

    /* later timestamp on the same stream: accepted, the clock raised */
    tx.sign.timestamp = t0 + 700000000u;
    n = heartbeat(fr, 1, 1, 3, &tx.sign, 0);
    assert_int_equal(parse_all(&rx, fr, n, &f), VIGIL_MAV_FRAME);
    assert_int_equal(rxs.sign.timestamp, t0 + 700000000u);
    assert_int_equal(rxs.sign.used, 1);

    /* a new stream (another component) more than a minute behind: old */
    struct signer late;
    signer_init(&late, key_a, 3, t0 + 700000000u - VIGIL_MAV_TS_WINDOW - 1u, 0);
    snap(&rxs, &sn);
    n = heartbeat(fr, 1, 2, 4, &late.sign, 0);
    assert_int_equal(parse_all(&rx, fr, n, &f), VIGIL_ERR_STALE);
    same(&rxs, &sn);
    assert_int_equal(rx.count.old_timestamp, 1);
    /* exactly a minute behind: a new stream, accepted */
    late.sign.timestamp = t0 + 700000000u - VIGIL_MAV_TS_WINDOW;
    n = heartbeat(fr, 1, 2, 4, &late.sign, 0);
    assert_int_equal(parse_all(&rx, fr, n, &f), VIGIL_MAV_FRAME);
    assert_int_equal(rxs.sign.used, 2);
    /* the old stream's timestamp does not matter to a new link id */
    /* a third stream: the table (2) is full */
    late.sign.link_id = 9;
    snap(&rxs, &sn);
    n = heartbeat(fr, 1, 2, 4, &late.sign, 0);
    assert_int_equal(parse_all(&rx, fr, n, &f), VIGIL_ERR_NOSPC);
    same(&rxs, &sn);
    assert_int_equal(rx.count.no_stream, 1);
    assert_int_equal(rx.count.frames, 3);
}

/* Without a key, signed frames are accepted unchecked (the tag is not the
 * receiver's business), and the signing clock only rises. */
static void signed_without_key_and_clock(void **state)
{
    (void)state;
    struct signer tx;
    signer_init(&tx, key_a, 1, 10, 0);
    uint8_t fr[VIGIL_MAV_FRAME_MAX];
    size_t n = heartbeat(fr, 1, 1, 1, &tx.sign, 0);
    fr[n - 1] ^= 0xFF; /* a bad tag, unchecked */
    struct vigil_mav_rx rx;
    struct vigil_mav_frame f;
    vigil_mav_rx_init(&rx, NULL);
    assert_int_equal(parse_all(&rx, fr, n, &f), VIGIL_MAV_FRAME);
    assert_true(f.is_signed);
    vigil_mav_sign_clock(&tx.sign, 5);
    assert_int_equal(tx.sign.timestamp, 11);
    vigil_mav_sign_clock(&tx.sign, 1000);
    assert_int_equal(tx.sign.timestamp, 1000);
    vigil_mav_sign_clock(&tx.sign, VIGIL_MAV_TS_MAX + 1u);
    assert_int_equal(tx.sign.timestamp, 1000);
}

/* A real frame of an id not in the table whose payload holds start bytes
 * (and header-like runs of bytes) is returned once; nothing inside it is
 * returned or counted as garbage, and the frame after it is found once the
 * line has carried as many bytes as the last header-like run inside
 * claims (here a MAVLink 1 header claiming 40 bytes; the line goes on with
 * 60 bytes of idle zeros). */
static void unknown_frame_with_start_bytes_inside(void **state)
{
    (void)state;
    uint8_t s[400], hb[VIGIL_MAV_FRAME_MAX];
    /* MAVLink 2, id 0x012345 (not in the table), 30 payload bytes */
    uint8_t u[10 + 30 + 2] = {0xFD, 30, 0, 0, 7, 1, 1, 0x45, 0x23, 0x01};
    for (int k = 0; k < 30; k++) {
        u[10 + k] = (uint8_t)(k % 3 == 0 ? 0xFD : k % 3 == 1 ? 0xFE : 40);
    }
    u[40] = 0x12;
    u[41] = 0x34; /* its CRC: unknowable here, so anything */
    memcpy(s, u, sizeof u);
    size_t h = heartbeat(hb, 1, 1, 9, NULL, 0);
    memcpy(s + sizeof u, hb, h);
    memset(s + sizeof u + h, 0, 60);
    struct vigil_mav_rx rx;
    struct events ev = {{0}, {0}, {0}, 0};
    for (size_t step = 1; step <= 400; step += 399) {
        vigil_mav_rx_init(&rx, NULL);
        ev.n = 0;
        feed(&rx, s, sizeof u + h + 60, step, &ev);
        assert_int_equal(ev.n, 2);
        assert_int_equal(ev.rc[0], VIGIL_MAV_UNKNOWN);
        assert_int_equal(ev.msgid[0], 0x012345);
        assert_int_equal(ev.rc[1], VIGIL_MAV_FRAME);
        assert_int_equal(rx.count.garbage, 60); /* the idle zeros, nothing inside */
        assert_int_equal(rx.count.bad_crc + rx.count.too_short + rx.count.bad_flags, 0);
    }
}

/* An unknown id under a key: its signature is checked like any other. */
static void unknown_id_signed(void **state)
{
    (void)state;
    struct signer tx, rxs;
    signer_init(&tx, key_a, 1, 777, 0);
    signer_init(&rxs, key_a, 0, 0, 4);
    uint8_t fr[VIGIL_MAV_FRAME_MAX], pl[3] = {1, 2, 3};
    struct vigil_mav_tx t = {&tx.sign, 5, 5, 0, 0};
    int n = vigil_mav_frame_write(&t, 400, 0, pl, 3, fr, sizeof fr);
    struct vigil_mav_rx rx;
    struct vigil_mav_frame f;
    vigil_mav_rx_init(&rx, &rxs.sign);
    assert_int_equal(parse_all(&rx, fr, (size_t)n, &f), VIGIL_MAV_UNKNOWN);
    assert_int_equal(f.timestamp, 777);
    n = vigil_mav_frame_write(&t, 400, 0, pl, 3, fr, sizeof fr);
    fr[11] ^= 1;
    assert_int_equal(parse_all(&rx, fr, (size_t)n, &f), VIGIL_ERR_AUTH);
    t.sign = NULL;
    n = vigil_mav_frame_write(&t, 400, 0, pl, 3, fr, sizeof fr);
    assert_int_equal(parse_all(&rx, fr, (size_t)n, &f), VIGIL_ERR_UNSIGNED);
    assert_int_equal(rx.count.unknown, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(resync_inside_bad_frame),
        cmocka_unit_test(resync_two_frames_inside),
        cmocka_unit_test(flush_at_end_of_input),
        cmocka_unit_test(refusals_are_counted),
        cmocka_unit_test(unknown_id_is_given_raw),
        cmocka_unit_test(unknown_header_hides_no_frame),
        cmocka_unit_test(unknown_frame_with_start_bytes_inside),
        cmocka_unit_test(signing_good_tampered_replayed_old),
        cmocka_unit_test(signed_without_key_and_clock),
        cmocka_unit_test(unknown_id_signed),
    };
    return cmocka_run_group_tests_name("mavlink_rx", tests, NULL, NULL);
}
