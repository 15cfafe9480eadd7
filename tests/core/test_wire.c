/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Tests for firmware/wire.c: CRC-32C and SipHash-2-4 known answers, golden
 * frames of every kind, single-bit flips, distinct error codes with no
 * state change, authentication, replay window, beacon validation.
 *
 * The golden frames below were assembled field by field from the layout in
 * vigil/wire.h (struct-packing the values shown next to them), with CRC-32C
 * (bit-serial) and SipHash-2-4 computed by a separate reference
 * implementation, itself checked against the CRC check value and the
 * SipHash paper's vector. They are the same bytes on host and target.
 */
#include "vt.h"
#include "vigil/info.h"
#include "vigil/rng.h"
#include "vigil/wire.h"

static const struct vigil_wire_key key16 = {
    {0x00, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07,
     0x08, 0x09, 0x0a, 0x0b, 0x0c, 0x0d, 0x0e, 0x0f}};
static const struct vigil_wire_key other_key = {
    {0x00, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07,
     0x08, 0x09, 0x0a, 0x0b, 0x0c, 0x0d, 0x0e, 0x0e}};

/* sender 0x0102, seq 0x01020304, no key; beacon below, build id 0x40af0200
 * (VIGIL_PROTO_VERSION 2.0 and the fingerprint of the default limits) */
static const uint8_t gold_beacon[64] = {
    0x01, 0x01, 0x00, 0x32, 0x02, 0x01, 0x04, 0x03, 0x02, 0x01, 0x00, 0x00,
    0xc0, 0x3f, 0x00, 0x00, 0x10, 0xc0, 0x00, 0x00, 0x20, 0x41, 0x00, 0x00,
    0x96, 0x43, 0x00, 0x00, 0x48, 0x41, 0x00, 0x00, 0x20, 0x41, 0x00, 0x00,
    0xa0, 0x41, 0x00, 0x00, 0x00, 0x3f, 0x00, 0x00, 0x40, 0x3f, 0x00, 0x00,
    0x80, 0x3e, 0x02, 0x00, 0x01, 0x00, 0xff, 0x06, 0x00, 0x02, 0xaf, 0x40,
    0x17, 0x82, 0x0e, 0x7b,
};
/* same beacon, seq 0x01020305, key 00..0f */
static const uint8_t gold_beacon_mac[72] = {
    0x01, 0x01, 0x01, 0x32, 0x02, 0x01, 0x05, 0x03, 0x02, 0x01, 0x00, 0x00,
    0xc0, 0x3f, 0x00, 0x00, 0x10, 0xc0, 0x00, 0x00, 0x20, 0x41, 0x00, 0x00,
    0x96, 0x43, 0x00, 0x00, 0x48, 0x41, 0x00, 0x00, 0x20, 0x41, 0x00, 0x00,
    0xa0, 0x41, 0x00, 0x00, 0x00, 0x3f, 0x00, 0x00, 0x40, 0x3f, 0x00, 0x00,
    0x80, 0x3e, 0x02, 0x00, 0x01, 0x00, 0xff, 0x06, 0x00, 0x02, 0xaf, 0x40,
    0xaf, 0xa9, 0x2d, 0xa4, 0xef, 0x38, 0x8b, 0xf4, 0xe2, 0x12, 0x1d, 0x2a,
};
/* INFO, sender 7, seq 42, no key: v[0] = 1, v[5] = 7, v[31] = 255, events
 * (3, by 0x0102, 2000 ms, 4.5, -1, seen) and (9, by 7, 123456 ms, 100.25,
 * 50, claimed by 5 in generation 1: life 0x00410005) */
static const uint8_t gold_info[89] = {
    0x01, 0x02, 0x00, 0x4b, 0x07, 0x00, 0x2a, 0x00, 0x00, 0x00, 0x00, 0x20,
    0x01, 0x00, 0x00, 0x00, 0x00, 0x07, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xff, 0x02, 0x03, 0x00, 0x02,
    0x01, 0xd0, 0x07, 0x00, 0x00, 0x00, 0x00, 0x90, 0x40, 0x00, 0x00, 0x80,
    0xbf, 0x00, 0x00, 0x00, 0x00, 0x09, 0x00, 0x07, 0x00, 0x40, 0xe2, 0x01,
    0x00, 0x00, 0x80, 0xc8, 0x42, 0x00, 0x00, 0x48, 0x42, 0x05, 0x00, 0x41,
    0x00, 0x64, 0x73, 0x2c, 0xec,
};
/* GRID, sender 0xFFFE, seq 0xFFFFFFFF, key 00..0f, payload de ad be ef */
static const uint8_t gold_grid_mac[26] = {
    0x01, 0x03, 0x01, 0x04, 0xfe, 0xff, 0xff, 0xff, 0xff, 0xff, 0xde, 0xad,
    0xbe, 0xef, 0xe0, 0x47, 0x56, 0xe1, 0xc5, 0x07, 0xdb, 0x22, 0x8e, 0x74,
    0xd0, 0x0b,
};
/* INTENT, sender 1, seq 0, no key, payload 11 22 33 */
static const uint8_t gold_intent[17] = {
    0x01, 0x04, 0x00, 0x03, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x11, 0x22,
    0x33, 0x4a, 0x67, 0xf8, 0x4b,
};
/* GRID, sender 1, seq 7, no key, empty payload */
static const uint8_t gold_empty_grid[14] = {
    0x01, 0x03, 0x00, 0x00, 0x01, 0x00, 0x07, 0x00, 0x00, 0x00, 0x34, 0x54,
    0x14, 0xc7,
};

static const struct vigil_beacon gold_b = {
    .x = 1.5f, .y = -2.25f, .z = 10.0f, .s = 12.5f, .a = 10.0f, .b = 20.0f,
    .path_len = 300.0f, .vmax = 0.5f, .vl = 0.75f, .vr = 0.25f, .nl = 2, .nr = 1,
    .dir = -1, .flags = VIGIL_BEACON_KNOWN_LEFT | VIGIL_BEACON_KNOWN_RIGHT};

struct gold {
    const uint8_t *bytes;
    size_t len;
    const struct vigil_wire_key *key;
    uint8_t kind;
    uint16_t sender;
    uint32_t seq;
};

static const struct gold golds[] = {
    {gold_beacon, sizeof gold_beacon, NULL, VIGIL_FRAME_BEACON, 0x0102, 0x01020304u},
    {gold_beacon_mac, sizeof gold_beacon_mac, &key16, VIGIL_FRAME_BEACON, 0x0102,
     0x01020305u},
    {gold_info, sizeof gold_info, NULL, VIGIL_FRAME_INFO, 7, 42},
    {gold_grid_mac, sizeof gold_grid_mac, &key16, VIGIL_FRAME_GRID, 0xFFFE,
     0xFFFFFFFFu},
    {gold_intent, sizeof gold_intent, NULL, VIGIL_FRAME_INTENT, 1, 0},
    {gold_empty_grid, sizeof gold_empty_grid, NULL, VIGIL_FRAME_GRID, 1, 7},
};
#define NGOLD (sizeof golds / sizeof golds[0])

static void gold_info_state(struct vigil_info *in)
{
    vigil_info_init(in);
    in->v[0] = 1;
    in->v[5] = 7;
    in->v[31] = 255;
    const struct vigil_event e1 = {3, 0x0102, 2000, 4.5f, -1.0f, 0u};
    const struct vigil_event e2 = {9, 7, 123456, 100.25f, 50.0f, 0u};
    assert_int_equal(vigil_info_note(in, &e1), 1); /* the table keeps the */
    assert_int_equal(vigil_info_note(in, &e2), 1); /* order heard */
    assert_int_equal(vigil_info_life(in, 9, VIGIL_EV_LIFE(VIGIL_EV_CLAIMED, 1u, 5u)), 1);
}

/* The receive pipeline a caller runs: replay check, open, payload parse,
 * commit last. Outputs (hdr, beacon, info, replay) change only on success. */
struct rx_state {
    struct vigil_replay replay;
    struct vigil_frame_hdr hdr;
    const uint8_t *payload;
    struct vigil_beacon beacon;
    struct vigil_info info;
};

static int rx(const struct vigil_wire_key *key, struct rx_state *st,
              const uint8_t *frame, size_t len)
{
    struct vigil_frame_hdr h;
    const uint8_t *p;
    int n = vigil_wire_open(key, frame, len, &h, &p);
    if (n < 0) {
        return n;
    }
    int rc = vigil_replay_check(&st->replay, h.sender, h.seq);
    if (rc != 0) {
        return rc;
    }
    struct vigil_beacon b;
    if (h.kind == VIGIL_FRAME_BEACON) {
        rc = vigil_beacon_decode(p, (size_t)n, &b);
    } else if (h.kind == VIGIL_FRAME_INFO) {
        rc = vigil_info_chunk_apply(&st->info, p, (size_t)n);
    }
    if (rc != 0) {
        return rc;
    }
    assert_int_equal(vigil_replay_commit(&st->replay, h.sender, h.seq), 0);
    if (h.kind == VIGIL_FRAME_BEACON) {
        st->beacon = b;
    }
    st->hdr = h;
    st->payload = p;
    return n;
}

static void rx_init(struct rx_state *st)
{
    memset(st, 0xA5, sizeof *st);
    vigil_replay_init(&st->replay);
    vigil_info_init(&st->info);
}

/* Feed a bad frame; assert the code (want == 0: any error) and that
 * nothing changed. */
static void rx_reject(const struct vigil_wire_key *key, struct rx_state *st,
                      const uint8_t *frame, size_t len, int want)
{
    struct rx_state before;
    memcpy(&before, st, sizeof before);
    int rc = rx(key, st, frame, len);
    if (want == 0 ? rc >= 0 : rc != want) {
        fail_msg("frame rejected with %d (%s), expected %d (%s)", rc,
                 vigil_strerror(rc), want, vigil_strerror(want));
    }
    assert_memory_equal(&before, st, sizeof before);
}

/* Recompute the CRC of a frame after a deliberate edit. */
static void fix_crc(uint8_t *f, size_t len)
{
    uint32_t c = vigil_crc32c(f, len - 4);
    for (unsigned i = 0; i < 4; i++) {
        f[len - 4 + i] = (uint8_t)(c >> (8 * i));
    }
}

/* ---- primitives ---------------------------------------------------------- */

static void crc32c_known_answers(void **state)
{
    (void)state;
    assert_int_equal(vigil_crc32c((const uint8_t *)"123456789", 9), 0xE3069283u);
    assert_int_equal(vigil_crc32c(NULL, 0), 0u);
    uint8_t zeros[32] = {0};
    /* RFC 3720 (iSCSI) appendix B.4: 32 bytes of zeros */
    assert_int_equal(vigil_crc32c(zeros, 32), 0x8A9136AAu);
}

static void siphash_paper_vector(void **state)
{
    (void)state;
    uint8_t m[64];
    for (unsigned i = 0; i < sizeof m; i++) {
        m[i] = (uint8_t)i;
    }
    /* Aumasson & Bernstein 2012, appendix A: key 00..0f, message 00..0e */
    assert_true(vigil_siphash24(&key16, m, 15) == 0xa129ca6149be45e5ull);
    /* first entries of the reference vector table (message 00 .. n-1) */
    assert_true(vigil_siphash24(&key16, m, 0) == 0x726fdb47dd0e0e31ull);
    assert_true(vigil_siphash24(&key16, m, 7) == 0xab0200f58b01d137ull);
    assert_true(vigil_siphash24(&key16, m, 8) == 0x93f5f5799a932462ull);
    assert_true(vigil_siphash24(&key16, m, 9) == 0x9e0082df0ba9e4b0ull);
    assert_true(vigil_siphash24(&key16, m, 16) == 0x3f2acc7f57c29bdbull);
    assert_true(vigil_siphash24(&key16, m, 63) == 0x958a324ceb064572ull);
    assert_true(vigil_siphash24(&other_key, m, 15) != 0xa129ca6149be45e5ull);
}

/* ---- golden frames ------------------------------------------------------- */

static void golden_frames_seal_and_open(void **state)
{
    (void)state;
    uint8_t pl[VIGIL_FRAME_MAX], out[VIGIL_FRAME_MAX];
    for (unsigned g = 0; g < NGOLD; g++) {
        const struct gold *gd = &golds[g];
        struct vigil_frame_hdr h;
        const uint8_t *p = NULL;
        int n = vigil_wire_open(gd->key, gd->bytes, gd->len, &h, &p);
        assert_int_equal(n, (int)gd->len - 14 - (gd->key ? 8 : 0));
        assert_int_equal(h.version, VIGIL_WIRE_VERSION);
        assert_int_equal(h.kind, gd->kind);
        assert_int_equal(h.flags, gd->key ? VIGIL_WIRE_F_MAC : 0);
        assert_int_equal(h.len, n);
        assert_int_equal(h.sender, gd->sender);
        assert_int_equal(h.seq, gd->seq);
        assert_ptr_equal(p, gd->bytes + VIGIL_WIRE_HDR);
        memcpy(pl, p, (size_t)n);
        memset(out, 0, sizeof out);
        int m = vigil_wire_seal(gd->key, gd->kind, gd->sender, gd->seq, pl,
                                (size_t)n, out, sizeof out);
        assert_int_equal(m, (int)gd->len);
        assert_memory_equal(out, gd->bytes, gd->len);
    }
}

static void golden_beacon_payload(void **state)
{
    (void)state;
    uint8_t pl[VIGIL_BEACON_LEN + 4], out[VIGIL_FRAME_MAX];
    assert_int_equal(vigil_beacon_encode(&gold_b, pl, sizeof pl), VIGIL_BEACON_LEN);
    assert_memory_equal(pl, gold_beacon + VIGIL_WIRE_HDR, VIGIL_BEACON_LEN);
    assert_int_equal(vigil_wire_seal(&key16, VIGIL_FRAME_BEACON, 0x0102, 0x01020305u,
                                     pl, VIGIL_BEACON_LEN, out, sizeof out),
                     (int)sizeof gold_beacon_mac);
    assert_memory_equal(out, gold_beacon_mac, sizeof gold_beacon_mac);
    struct vigil_beacon b;
    assert_int_equal(vigil_beacon_decode(gold_beacon + VIGIL_WIRE_HDR,
                                         VIGIL_BEACON_LEN, &b), 0);
    assert_memory_equal(&b.x, &gold_b.x, 10 * sizeof(float));
    assert_int_equal(b.nl, 2);
    assert_int_equal(b.nr, 1);
    assert_int_equal(b.dir, -1);
    assert_int_equal(b.flags, 6);
}

static void golden_info_payload(void **state)
{
    (void)state;
    struct vigil_info in, got;
    gold_info_state(&in);
    uint8_t pl[VIGIL_INFO_CHUNK_MAX], out[VIGIL_FRAME_MAX];
    uint16_t cur = 0;
    int n = vigil_info_chunk_encode(&in, &cur, pl, sizeof pl);
    assert_int_equal(n, 75);
    assert_int_equal(cur, 0); /* whole state in one chunk: back to the start */
    assert_memory_equal(pl, gold_info + VIGIL_WIRE_HDR, 75);
    assert_int_equal(vigil_wire_seal(NULL, VIGIL_FRAME_INFO, 7, 42, pl, (size_t)n,
                                     out, sizeof out), (int)sizeof gold_info);
    assert_memory_equal(out, gold_info, sizeof gold_info);
    vigil_info_init(&got);
    assert_int_equal(vigil_info_chunk_apply(&got, gold_info + VIGIL_WIRE_HDR, 75), 0);
    assert_memory_equal(&got, &in, sizeof in);
}

/* ---- rejection ------------------------------------------------------------- */

static void every_single_bit_flip_rejected(void **state)
{
    (void)state;
    uint8_t f[VIGIL_FRAME_MAX];
    unsigned flips = 0;
    for (unsigned g = 0; g < NGOLD; g++) {
        const struct gold *gd = &golds[g];
        for (unsigned k = 0; k < 2; k++) {
            /* the frame's own mode, and a receiver holding the key for a
             * keyless frame (or the keyless one for a keyed frame) */
            const struct vigil_wire_key *key =
                k == 0 ? gd->key : (gd->key ? NULL : &key16);
            for (unsigned bit = 0; bit < 8 * gd->len; bit++) {
                memcpy(f, gd->bytes, gd->len);
                f[bit / 8] ^= (uint8_t)(1u << (bit % 8));
                struct rx_state st;
                rx_init(&st);
                rx_reject(key, &st, f, gd->len, 0);
                flips++;
            }
        }
    }
    assert_int_equal(flips, 2 * 8 * (64 + 72 + 89 + 26 + 17 + 14));
}

static void truncated_oversized_version_kind_id(void **state)
{
    (void)state;
    uint8_t f[VIGIL_FRAME_MAX + 8];
    struct rx_state st;
    rx_init(&st);
    /* the pipeline accepts the golden frame once, which fills all outputs */
    assert_int_equal(rx(NULL, &st, gold_beacon, sizeof gold_beacon), VIGIL_BEACON_LEN);
    size_t L = sizeof gold_beacon;

    for (size_t n = 0; n < L; n++) {
        memcpy(f, gold_beacon, L);
        rx_reject(NULL, &st, f, n, VIGIL_ERR_TRUNC);
    }
    memcpy(f, gold_beacon, L);
    f[L] = 0;
    rx_reject(NULL, &st, f, L + 1, VIGIL_ERR_TOOBIG); /* trailing byte */
    memset(f, 0, sizeof f);
    rx_reject(NULL, &st, f, VIGIL_FRAME_MAX + 1, VIGIL_ERR_TOOBIG);

    memcpy(f, gold_beacon, L);
    f[0] = 2;
    fix_crc(f, L);
    rx_reject(NULL, &st, f, L, VIGIL_ERR_VERSION);
    memcpy(f, gold_beacon, L);
    f[2] = 0x80; /* reserved flag */
    fix_crc(f, L);
    rx_reject(NULL, &st, f, L, VIGIL_ERR_VERSION);

    memcpy(f, gold_beacon, L);
    f[L - 1] ^= 0x40;
    rx_reject(NULL, &st, f, L, VIGIL_ERR_CRC);

    const uint8_t kinds[] = {0, 5, 0xFF};
    for (unsigned i = 0; i < sizeof kinds; i++) {
        memcpy(f, gold_beacon, L);
        f[1] = kinds[i];
        fix_crc(f, L);
        rx_reject(NULL, &st, f, L, VIGIL_ERR_KIND);
    }
    const uint16_t ids[] = {0, 0xFFFF};
    for (unsigned i = 0; i < 2; i++) {
        memcpy(f, gold_beacon, L);
        f[4] = (uint8_t)ids[i];
        f[5] = (uint8_t)(ids[i] >> 8);
        fix_crc(f, L);
        rx_reject(NULL, &st, f, L, VIGIL_ERR_ID);
    }
    /* a BEACON one byte short, with a consistent header and CRC */
    memcpy(f, gold_beacon, L);
    f[3] = VIGIL_BEACON_LEN - 1;
    memmove(f + 10 + 45, f + 10 + 46, 4);
    fix_crc(f, L - 1);
    rx_reject(NULL, &st, f, L - 1, VIGIL_ERR_LENGTH);
    /* an INFO shorter than its fixed part */
    memcpy(f, gold_intent, sizeof gold_intent);
    f[1] = VIGIL_FRAME_INFO;
    fix_crc(f, sizeof gold_intent);
    assert_int_equal(vigil_wire_open(NULL, f, sizeof gold_intent, &st.hdr,
                                     &st.payload), 0 + 3);
    f[3] = 2;
    memmove(f + 12, f + 13, 4);
    fix_crc(f, sizeof gold_intent - 1);
    rx_reject(NULL, &st, f, sizeof gold_intent - 1, VIGIL_ERR_LENGTH);

    /* every code above is distinct from the others */
    const int codes[] = {VIGIL_ERR_TRUNC, VIGIL_ERR_TOOBIG, VIGIL_ERR_VERSION,
                         VIGIL_ERR_KIND, VIGIL_ERR_CRC, VIGIL_ERR_AUTH,
                         VIGIL_ERR_LENGTH, VIGIL_ERR_ID, VIGIL_ERR_RANGE,
                         VIGIL_ERR_NONFINITE, VIGIL_ERR_REPLAY};
    for (unsigned i = 0; i < sizeof codes / sizeof codes[0]; i++) {
        for (unsigned j = 0; j < i; j++) {
            assert_true(codes[i] != codes[j]);
        }
    }
}

/* Seal an edited beacon payload as a fresh frame (seq above the golden one). */
static size_t beacon_frame(uint8_t *f, const uint8_t *pl)
{
    int n = vigil_wire_seal(NULL, VIGIL_FRAME_BEACON, 0x0102, 0x01020400u, pl,
                            VIGIL_BEACON_LEN, f, VIGIL_FRAME_MAX);
    assert_int_equal(n, 64);
    return (size_t)n;
}

static void beacon_nonfinite_and_range(void **state)
{
    (void)state;
    struct rx_state st;
    rx_init(&st);
    assert_int_equal(rx(NULL, &st, gold_beacon, sizeof gold_beacon), VIGIL_BEACON_LEN);
    uint8_t pl[VIGIL_BEACON_LEN], f[VIGIL_FRAME_MAX];
    const uint32_t bad[] = {0x7FC00000u, 0xFFC00001u, 0x7F800000u, 0xFF800000u};
    for (unsigned fld = 0; fld < 10; fld++) {
        for (unsigned k = 0; k < 4; k++) {
            memcpy(pl, gold_beacon + 10, sizeof pl);
            for (unsigned i = 0; i < 4; i++) {
                pl[4 * fld + i] = (uint8_t)(bad[k] >> (8 * i));
            }
            struct vigil_beacon out;
            memset(&out, 0x5A, sizeof out);
            struct vigil_beacon keep = out;
            assert_int_equal(vigil_beacon_decode(pl, sizeof pl, &out),
                             VIGIL_ERR_NONFINITE);
            assert_memory_equal(&out, &keep, sizeof out);
            rx_reject(NULL, &st, f, beacon_frame(f, pl), VIGIL_ERR_NONFINITE);
        }
    }
    /* out-of-range fields, one at a time, from the golden beacon */
    struct vigil_beacon cases[24];
    unsigned nc = 0;
    struct vigil_beacon b = gold_b;
    b.dir = 0; cases[nc++] = b; b = gold_b;
    b.dir = 2; cases[nc++] = b; b = gold_b;
    b.flags = 16; cases[nc++] = b; b = gold_b; /* 8 is VIGIL_BEACON_RESPONDER */
    b.flags = 0x80; cases[nc++] = b; b = gold_b;
    b.vmax = 0.0f; cases[nc++] = b; b = gold_b;
    b.vmax = -0.5f; cases[nc++] = b; b = gold_b;
    b.vmax = 100.5f; cases[nc++] = b; b = gold_b;
    b.vl = -0.01f; cases[nc++] = b; b = gold_b;
    b.vr = -1.0f; cases[nc++] = b; b = gold_b;
    /* a sum of speeds larger than its count allows */
    b.vr = (float)b.nr * VIGIL_SPEED_MAX + 1.0f; cases[nc++] = b; b = gold_b;
    b.nl = 0; b.vl = 0.5f; cases[nc++] = b; b = gold_b;
    b.nl = VIGIL_TEAM_MAX / 2u; b.nr = VIGIL_TEAM_MAX / 2u; cases[nc++] = b; b = gold_b; /* too many */
    b.path_len = 0.0f; b.a = 0; b.b = 0; b.s = 0; cases[nc++] = b; b = gold_b;
    b.a = 21.0f; cases[nc++] = b; b = gold_b;          /* a > b */
    b.b = 301.0f; cases[nc++] = b; b = gold_b;         /* b > L */
    b.a = -0.5f; cases[nc++] = b; b = gold_b;
    b.s = -0.1f; cases[nc++] = b; b = gold_b;
    b.s = 300.1f; cases[nc++] = b; b = gold_b;
    b.path_len = 15.0f; cases[nc++] = b; b = gold_b;   /* b > L */
    for (unsigned c = 0; c < nc; c++) {
        /* encode refuses it; the same bytes forged by hand fail decode */
        assert_int_equal(vigil_beacon_encode(&cases[c], pl, sizeof pl), VIGIL_ERR_RANGE);
        const struct vigil_beacon *q = &cases[c];
        const float fl[10] = {q->x, q->y, q->z, q->path_len, q->s,
                              q->a, q->b, q->vmax, q->vl, q->vr};
        memcpy(pl, gold_beacon + 10, sizeof pl);
        for (unsigned i = 0; i < 10; i++) {
            uint32_t u;
            memcpy(&u, &fl[i], 4);
            for (unsigned j = 0; j < 4; j++) {
                pl[4 * i + j] = (uint8_t)(u >> (8 * j));
            }
        }
        pl[40] = (uint8_t)q->nl;
        pl[41] = (uint8_t)(q->nl >> 8);
        pl[42] = (uint8_t)q->nr;
        pl[43] = (uint8_t)(q->nr >> 8);
        pl[44] = (uint8_t)q->dir;
        pl[45] = q->flags;
        rx_reject(NULL, &st, f, beacon_frame(f, pl), VIGIL_ERR_RANGE);
    }
    assert_int_equal(vigil_beacon_decode(pl, VIGIL_BEACON_LEN - 1, &st.beacon),
                     VIGIL_ERR_LENGTH);
    /* another build (protocol version or limits): its own code, before any
     * field check, and nothing changes */
    for (unsigned byte = 46; byte < 50; byte++) {
        memcpy(pl, gold_beacon + 10, sizeof pl);
        pl[byte] ^= 0x10;
        struct vigil_beacon out = gold_b;
        assert_int_equal(vigil_beacon_decode(pl, sizeof pl, &out), VIGIL_ERR_MISMATCH);
        assert_memory_equal(&out, &gold_b, sizeof out);
        rx_reject(NULL, &st, f, beacon_frame(f, pl), VIGIL_ERR_MISMATCH);
    }
    assert_int_equal(vigil_le32_get(gold_beacon + 56), VIGIL_BUILD_ID);
}

static void beacon_tolerance_clamps(void **state)
{
    (void)state;
    uint8_t pl[VIGIL_BEACON_LEN];
    struct vigil_beacon b = gold_b, out;
    b.s = -0.0005f;   /* within 1 mm + 10 ppm of 300 m = 4 mm */
    b.a = -0.003f;
    b.b = 300.003f;
    assert_int_equal(vigil_beacon_encode(&b, pl, sizeof pl), VIGIL_BEACON_LEN);
    assert_int_equal(vigil_beacon_decode(pl, sizeof pl, &out), 0);
    assert_true(out.s == 0.0f && out.a == 0.0f && out.b == 300.0f);
    b = gold_b;
    b.a = 20.002f; /* a > b by less than tol: a becomes b */
    assert_int_equal(vigil_beacon_encode(&b, pl, sizeof pl), VIGIL_BEACON_LEN);
    assert_int_equal(vigil_beacon_decode(pl, sizeof pl, &out), 0);
    assert_true(out.a == 20.0f && out.b == 20.0f);
    b.a = 20.005f;
    assert_int_equal(vigil_beacon_encode(&b, pl, sizeof pl), VIGIL_ERR_RANGE);
    assert_int_equal(vigil_beacon_encode(&gold_b, pl, VIGIL_BEACON_LEN - 1),
                     VIGIL_ERR_NOSPC);
    assert_int_equal(vigil_beacon_encode(NULL, pl, sizeof pl), VIGIL_ERR_INVAL);
}

static void beacon_random_round_trip(void **state)
{
    (void)state;
    struct vigil_rng r;
    vigil_rng_seed(&r, 2026u, 2u);
    uint8_t pl[VIGIL_BEACON_LEN], pl2[VIGIL_BEACON_LEN];
    for (int i = 0; i < 1000; i++) {
        struct vigil_beacon b, out;
        b.path_len = 1.0f + 5000.0f * vigil_rng_unit(&r);
        b.a = b.path_len * vigil_rng_unit(&r);
        b.b = b.a + (b.path_len - b.a) * vigil_rng_unit(&r);
        b.s = b.path_len * vigil_rng_unit(&r);
        b.x = 1000.0f * (vigil_rng_unit(&r) - 0.5f);
        b.y = 1000.0f * (vigil_rng_unit(&r) - 0.5f);
        b.z = 50.0f * vigil_rng_unit(&r);
        b.vmax = 100.0f * (1.0f - vigil_rng_unit(&r));
        b.vl = 10.0f * vigil_rng_unit(&r);
        b.vr = 10.0f * vigil_rng_unit(&r);
        /* counts within a team (n_l + n_r < VIGIL_TEAM_MAX), at least one
         * robot behind each sum of speeds */
        b.nl = (uint16_t)(1u + vigil_rng_below(&r, VIGIL_TEAM_MAX / 2u - 1u));
        b.nr = (uint16_t)(1u + vigil_rng_below(&r, VIGIL_TEAM_MAX / 2u - 1u));
        b.dir = vigil_rng_below(&r, 2) ? 1 : -1;
        b.flags = (uint8_t)vigil_rng_below(&r, 8);
        assert_int_equal(vigil_beacon_encode(&b, pl, sizeof pl), VIGIL_BEACON_LEN);
        assert_int_equal(vigil_beacon_decode(pl, sizeof pl, &out), 0);
        assert_memory_equal(&out.x, &b.x, 10 * sizeof(float));
        assert_true(out.nl == b.nl && out.nr == b.nr && out.dir == b.dir &&
                    out.flags == b.flags);
        assert_int_equal(vigil_beacon_encode(&out, pl2, sizeof pl2), VIGIL_BEACON_LEN);
        assert_memory_equal(pl, pl2, sizeof pl);
    }
}

/* ---- authentication and replay -------------------------------------------- */

static void keyed_forged_tampered_replayed(void **state)
{
    (void)state;
    uint8_t f[VIGIL_FRAME_MAX];
    size_t L = sizeof gold_beacon_mac;
    struct rx_state st;
    rx_init(&st);
    /* keyed receiver, unauthenticated frame; keyless receiver, tagged frame */
    rx_reject(&key16, &st, gold_beacon, sizeof gold_beacon, VIGIL_ERR_AUTH);
    rx_reject(NULL, &st, gold_beacon_mac, L, VIGIL_ERR_AUTH);
    /* forged: a valid frame under another key */
    uint8_t pl[VIGIL_BEACON_LEN];
    memcpy(pl, gold_beacon_mac + 10, sizeof pl);
    assert_int_equal(vigil_wire_seal(&other_key, VIGIL_FRAME_BEACON, 0x0102, 9, pl,
                                     sizeof pl, f, sizeof f), (int)L);
    rx_reject(&key16, &st, f, L, VIGIL_ERR_AUTH);
    /* forged: random tags (CRC made valid, as an attacker would) */
    struct vigil_rng r;
    vigil_rng_seed(&r, 5u, 5u);
    for (int i = 0; i < 200; i++) {
        memcpy(f, gold_beacon_mac, L);
        for (unsigned j = 0; j < 8; j++) {
            f[56 + j] = (uint8_t)vigil_rng_next(&r);
        }
        fix_crc(f, L);
        rx_reject(&key16, &st, f, L, VIGIL_ERR_AUTH);
    }
    /* tampered: any byte of header or payload changed, CRC fixed up */
    for (unsigned at = 0; at < 56; at++) {
        if (at == 0 || at == 2 || at == 3) {
            continue; /* version, flags, length: caught before the MAC */
        }
        memcpy(f, gold_beacon_mac, L);
        f[at] ^= 0x01;
        if (at == 1) {
            f[1] = VIGIL_FRAME_INTENT; /* a valid kind, so the MAC decides */
        }
        if (at == 4) {
            f[4] = 0x03; /* sender 0x0103, still valid */
        }
        fix_crc(f, L);
        rx_reject(&key16, &st, f, L, VIGIL_ERR_AUTH);
    }
    /* the genuine frame passes once, then is a replay */
    assert_int_equal(rx(&key16, &st, gold_beacon_mac, L), VIGIL_BEACON_LEN);
    assert_memory_equal(&st.beacon.x, &gold_b.x, 10 * sizeof(float));
    rx_reject(&key16, &st, gold_beacon_mac, L, VIGIL_ERR_REPLAY);
    /* a fresh seq from the same sender is fine; the old one still is not */
    assert_int_equal(vigil_wire_seal(&key16, VIGIL_FRAME_BEACON, 0x0102, 0x01020306u,
                                     pl, sizeof pl, f, sizeof f), (int)L);
    assert_int_equal(rx(&key16, &st, f, L), VIGIL_BEACON_LEN);
    rx_reject(&key16, &st, gold_beacon_mac, L, VIGIL_ERR_REPLAY);
    rx_reject(&key16, &st, f, L, VIGIL_ERR_REPLAY);
}

static void replay_window(void **state)
{
    (void)state;
    struct vigil_replay r, snap;
    vigil_replay_init(&r);
    assert_int_equal(vigil_replay_check(&r, 0, 1), VIGIL_ERR_ID);
    assert_int_equal(vigil_replay_check(&r, 0xFFFF, 1), VIGIL_ERR_ID);
    assert_int_equal(vigil_replay_commit(&r, 0, 1), VIGIL_ERR_ID);
    assert_int_equal(vigil_replay_check(NULL, 1, 1), VIGIL_ERR_INVAL);
    /* wrap: top near 2^32, then across zero */
    uint32_t base = 0xFFFFFFF0u;
    assert_int_equal(vigil_replay_commit(&r, 5, base), 0);
    for (uint32_t k = 2; k < 40; k += 2) {
        assert_int_equal(vigil_replay_commit(&r, 5, base + k), 0);
    }
    uint32_t top = base + 38; /* = 0x16, wrapped */
    assert_true(top == 0x16u);
    memcpy(&snap, &r, sizeof r);
    for (uint32_t back = 0; back < 40; back++) {
        int want = (back >= VIGIL_REPLAY_WINDOW || back % 2 == 0) ? VIGIL_ERR_REPLAY : 0;
        assert_int_equal(vigil_replay_check(&r, 5, top - back), want);
    }
    assert_memory_equal(&snap, &r, sizeof r); /* check is pure */
    /* out of order within the window: accepted once */
    assert_int_equal(vigil_replay_commit(&r, 5, top - 3), 0);
    assert_int_equal(vigil_replay_commit(&r, 5, top - 3), VIGIL_ERR_REPLAY);
    /* half the sequence space ahead counts as behind (ambiguous, refused) */
    assert_int_equal(vigil_replay_check(&r, 5, top + 0x80000000u), VIGIL_ERR_REPLAY);
    assert_int_equal(vigil_replay_check(&r, 5, top + 0x7FFFFFFFu), 0);
    /* a big jump clears the window */
    assert_int_equal(vigil_replay_commit(&r, 5, top + 1000), 0);
    assert_int_equal(vigil_replay_check(&r, 5, top + 999), 0);
    assert_int_equal(vigil_replay_check(&r, 5, top), VIGIL_ERR_REPLAY);
    /* a failed commit changes nothing */
    memcpy(&snap, &r, sizeof r);
    assert_int_equal(vigil_replay_commit(&r, 5, top + 1000), VIGIL_ERR_REPLAY);
    assert_memory_equal(&snap, &r, sizeof r);
}

/* Keyless receivers: duplicates within the window are refused,
 * anything behind the window is fresh and restarts the window there, so a
 * forged far-ahead seq cannot lock the real sender out. */
static void replay_window_keyless(void **state)
{
    (void)state;
    struct vigil_replay r;
    vigil_replay_init(&r);
    r.keyless = 1u;
    assert_int_equal(vigil_replay_commit(&r, 5, 100), 0);
    assert_int_equal(vigil_replay_check(&r, 5, 100), VIGIL_ERR_REPLAY);
    assert_int_equal(vigil_replay_commit(&r, 5, 99), 0);
    assert_int_equal(vigil_replay_check(&r, 5, 99), VIGIL_ERR_REPLAY);
    /* a forger jumps far ahead under sender 5 */
    assert_int_equal(vigil_replay_commit(&r, 5, 100 + 0x70000000u), 0);
    /* the real sender's next frame is far behind: fresh, and a restart */
    assert_int_equal(vigil_replay_commit(&r, 5, 101), 0);
    assert_int_equal(vigil_replay_check(&r, 5, 101), VIGIL_ERR_REPLAY);
    assert_int_equal(vigil_replay_commit(&r, 5, 102), 0);
    /* a reboot (seq from 1) is heard at once */
    assert_int_equal(vigil_replay_commit(&r, 5, 1), 0);
    assert_int_equal(vigil_replay_commit(&r, 5, 2), 0);
    assert_int_equal(vigil_replay_check(&r, 5, 2), VIGIL_ERR_REPLAY);
    /* strict (keyed) receivers still refuse the far-behind seq */
    r.keyless = 0u;
    assert_int_equal(vigil_replay_commit(&r, 5, 100 + 0x70000000u), 0);
    assert_int_equal(vigil_replay_check(&r, 5, 3), VIGIL_ERR_REPLAY);
}

static void replay_lru_eviction(void **state)
{
    (void)state;
    struct vigil_replay r;
    vigil_replay_init(&r);
    for (uint16_t s = 1; s <= VIGIL_REPLAY_PEERS; s++) {
        assert_int_equal(vigil_replay_commit(&r, s, 100), 0);
    }
    /* refresh sender 1 so sender 2 is the least recently heard */
    assert_int_equal(vigil_replay_commit(&r, 1, 101), 0);
    for (uint16_t s = 1; s <= VIGIL_REPLAY_PEERS; s++) {
        assert_int_equal(vigil_replay_check(&r, s, 100), VIGIL_ERR_REPLAY);
    }
    assert_int_equal(vigil_replay_commit(&r, 1000, 5), 0);
    assert_int_equal(vigil_replay_check(&r, 1000, 5), VIGIL_ERR_REPLAY);
    assert_int_equal(vigil_replay_check(&r, 1, 101), VIGIL_ERR_REPLAY);
#if VIGIL_REPLAY_PEERS >= 2
    assert_int_equal(vigil_replay_check(&r, 2, 100), 0); /* forgotten */
    for (uint16_t s = 3; s <= VIGIL_REPLAY_PEERS; s++) {
        assert_int_equal(vigil_replay_check(&r, s, 100), VIGIL_ERR_REPLAY);
    }
#endif
}

static void seal_errors(void **state)
{
    (void)state;
    uint8_t pl[VIGIL_FRAME_MAX] = {0}, out[VIGIL_FRAME_MAX], keep[VIGIL_FRAME_MAX];
    memset(out, 0x3C, sizeof out);
    memcpy(keep, out, sizeof out);
    const size_t nmax_open = VIGIL_FRAME_MAX - 14, nmax_key = VIGIL_FRAME_MAX - 22;
    assert_int_equal(vigil_wire_seal(NULL, VIGIL_FRAME_GRID, 1, 0, pl, nmax_open + 1,
                                     out, sizeof out), VIGIL_ERR_TOOBIG);
    assert_int_equal(vigil_wire_seal(&key16, VIGIL_FRAME_GRID, 1, 0, pl, nmax_key + 1,
                                     out, sizeof out), VIGIL_ERR_TOOBIG);
    assert_int_equal(vigil_wire_seal(NULL, 0, 1, 0, pl, 4, out, sizeof out),
                     VIGIL_ERR_KIND);
    assert_int_equal(vigil_wire_seal(NULL, 5, 1, 0, pl, 4, out, sizeof out),
                     VIGIL_ERR_KIND);
    assert_int_equal(vigil_wire_seal(NULL, VIGIL_FRAME_GRID, 0, 0, pl, 4, out,
                                     sizeof out), VIGIL_ERR_ID);
    assert_int_equal(vigil_wire_seal(NULL, VIGIL_FRAME_GRID, 0xFFFF, 0, pl, 4, out,
                                     sizeof out), VIGIL_ERR_ID);
    assert_int_equal(vigil_wire_seal(NULL, VIGIL_FRAME_BEACON, 1, 0, pl, 45, out,
                                     sizeof out), VIGIL_ERR_LENGTH);
    assert_int_equal(vigil_wire_seal(NULL, VIGIL_FRAME_INFO, 1, 0, pl, 2, out,
                                     sizeof out), VIGIL_ERR_LENGTH);
    assert_int_equal(vigil_wire_seal(NULL, VIGIL_FRAME_GRID, 1, 0, pl, 4, out, 17),
                     VIGIL_ERR_NOSPC);
    assert_int_equal(vigil_wire_seal(NULL, VIGIL_FRAME_GRID, 1, 0, NULL, 4, out,
                                     sizeof out), VIGIL_ERR_INVAL);
    assert_memory_equal(out, keep, sizeof out);
    /* the largest frames, both modes, open again */
    for (unsigned k = 0; k < 2; k++) {
        const struct vigil_wire_key *key = k ? &key16 : NULL;
        size_t n = k ? nmax_key : nmax_open;
        for (size_t i = 0; i < n; i++) {
            pl[i] = (uint8_t)(i * 7u);
        }
        assert_int_equal(vigil_wire_seal(key, VIGIL_FRAME_INTENT, 3, 4, pl, n, out,
                                         VIGIL_FRAME_MAX), VIGIL_FRAME_MAX);
        struct vigil_frame_hdr h;
        const uint8_t *p;
        assert_int_equal(vigil_wire_open(key, out, VIGIL_FRAME_MAX, &h, &p), (int)n);
        assert_memory_equal(p, pl, n);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(crc32c_known_answers),
        cmocka_unit_test(siphash_paper_vector),
        cmocka_unit_test(golden_frames_seal_and_open),
        cmocka_unit_test(golden_beacon_payload),
        cmocka_unit_test(golden_info_payload),
        cmocka_unit_test(every_single_bit_flip_rejected),
        cmocka_unit_test(truncated_oversized_version_kind_id),
        cmocka_unit_test(beacon_nonfinite_and_range),
        cmocka_unit_test(beacon_tolerance_clamps),
        cmocka_unit_test(beacon_random_round_trip),
        cmocka_unit_test(keyed_forged_tampered_replayed),
        cmocka_unit_test(replay_window_keyless),
        cmocka_unit_test(replay_window),
        cmocka_unit_test(replay_lru_eviction),
        cmocka_unit_test(seal_errors),
    };
    return cmocka_run_group_tests_name("wire", tests, NULL, NULL);
}
