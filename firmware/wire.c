/*
 * wire.c - frame envelope, CRC-32C, SipHash-2-4, replay window, BEACON.
 *
 * The layout and the order of checks are documented in vigil/wire.h.
 *
 * SipHash-2-4, from the paper (Aumasson & Bernstein, "SipHash: a fast
 * short-input PRF", 2012): key k = k0 || k1 (two 64-bit little-endian
 * words); state
 *   v0 = k0 ^ 0x736f6d6570736575   v1 = k1 ^ 0x646f72616e646f6d
 *   v2 = k0 ^ 0x6c7967656e657261   v3 = k1 ^ 0x7465646279746573;
 * the message is cut into 64-bit little-endian words m_i, the last one
 * holding the remaining 0..7 bytes and (n mod 256) in its top byte; for each
 * word: v3 ^= m_i, two SipRounds, v0 ^= m_i; then v2 ^= 0xff, four
 * SipRounds, and the result is v0 ^ v1 ^ v2 ^ v3. A SipRound is
 *   v0 += v1; v1 <<<= 13; v1 ^= v0; v0 <<<= 32;
 *   v2 += v3; v3 <<<= 16; v3 ^= v2;
 *   v0 += v3; v3 <<<= 21; v3 ^= v0;
 *   v2 += v1; v1 <<<= 17; v1 ^= v2; v2 <<<= 32.
 * Checked against the paper's appendix vector in tests/test_wire.c.
 *
 * CRC-32C is computed four bits at a time from a 16-entry const table
 * (64 bytes of flash, two lookups per byte): a compromise between the
 * 1 KB byte table and eight shifts per byte.
 */
#include <math.h>
#include <string.h>
#include "vigil/wire.h"

static const uint32_t crc_nibble[16] = {
    0x00000000u, 0x105EC76Fu, 0x20BD8EDEu, 0x30E349B1u,
    0x417B1DBCu, 0x5125DAD3u, 0x61C69362u, 0x7198540Du,
    0x82F63B78u, 0x92A8FC17u, 0xA24BB5A6u, 0xB21572C9u,
    0xC38D26C4u, 0xD3D3E1ABu, 0xE330A81Au, 0xF36E6F75u,
};

uint32_t vigil_crc32c(const uint8_t *m, size_t n)
{
    uint32_t c = 0xFFFFFFFFu;
    for (size_t i = 0; i < n; i++) {
        c ^= m[i];
        c = (c >> 4) ^ crc_nibble[c & 0xFu];
        c = (c >> 4) ^ crc_nibble[c & 0xFu];
    }
    return c ^ 0xFFFFFFFFu;
}

static uint64_t get64(const uint8_t *p)
{
    uint64_t w = 0;
    for (unsigned i = 8; i-- > 0;) {
        w = (w << 8) | p[i];
    }
    return w;
}

static uint64_t rotl(uint64_t x, unsigned r)
{
    return (x << r) | (x >> (64u - r));
}

static void sipround(uint64_t v[4], unsigned rounds)
{
    for (unsigned i = 0; i < rounds; i++) {
        v[0] += v[1]; v[1] = rotl(v[1], 13); v[1] ^= v[0]; v[0] = rotl(v[0], 32);
        v[2] += v[3]; v[3] = rotl(v[3], 16); v[3] ^= v[2];
        v[0] += v[3]; v[3] = rotl(v[3], 21); v[3] ^= v[0];
        v[2] += v[1]; v[1] = rotl(v[1], 17); v[1] ^= v[2]; v[2] = rotl(v[2], 32);
    }
}

uint64_t vigil_siphash24(const struct vigil_wire_key *key, const uint8_t *m,
                         size_t n)
{
    uint64_t k0 = get64(key->k), k1 = get64(key->k + 8);
    uint64_t v[4] = {k0 ^ 0x736f6d6570736575u, k1 ^ 0x646f72616e646f6du,
                     k0 ^ 0x6c7967656e657261u, k1 ^ 0x7465646279746573u};
    size_t full = n & ~(size_t)7;
    /* i <= full makes the final, padded word one more trip of the loop */
    for (size_t i = 0; i <= full; i += 8) {
        uint64_t w;
        if (i < full) {
            w = get64(m + i);
        } else {
            w = (uint64_t)(n & 0xFFu) << 56;
            for (size_t j = n - full; j-- > 0;) {
                w |= (uint64_t)m[i + j] << (8u * j);
            }
        }
        v[3] ^= w;
        sipround(v, 2);
        v[0] ^= w;
    }
    v[2] ^= 0xFFu;
    sipround(v, 4);
    return v[0] ^ v[1] ^ v[2] ^ v[3];
}

static void put16(uint8_t *p, uint16_t x)
{
    p[0] = (uint8_t)x;
    p[1] = (uint8_t)(x >> 8);
}

static void put32(uint8_t *p, uint32_t x)
{
    for (unsigned i = 0; i < 4; i++) {
        p[i] = (uint8_t)(x >> (8u * i));
    }
}

static uint16_t get16(const uint8_t *p)
{
    return (uint16_t)(p[0] | (p[1] << 8));
}

static uint32_t get32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) |
           ((uint32_t)p[3] << 24);
}

static void put_tag(uint8_t *p, uint64_t t)
{
    put32(p, (uint32_t)t);
    put32(p + 4, (uint32_t)(t >> 32));
}

static int sender_ok(uint16_t id)
{
    return id != VIGIL_SENDER_NONE && id != VIGIL_SENDER_BROADCAST;
}

/* Payload length rule per kind; 0 or VIGIL_ERR_KIND / _LENGTH. */
static int kind_len(unsigned kind, size_t n)
{
    switch (kind) {
    case VIGIL_FRAME_BEACON:
        return n == VIGIL_BEACON_LEN ? 0 : VIGIL_ERR_LENGTH;
    case VIGIL_FRAME_INFO:
        return n >= 3u ? 0 : VIGIL_ERR_LENGTH;
    case VIGIL_FRAME_GRID:
    case VIGIL_FRAME_INTENT:
        return 0;
    default:
        return VIGIL_ERR_KIND;
    }
}

int vigil_wire_seal(const struct vigil_wire_key *key, uint8_t kind,
                    uint16_t sender, uint32_t seq, const uint8_t *payload,
                    size_t n, uint8_t *out, size_t cap)
{
    if (out == NULL || (payload == NULL && n > 0)) {
        return VIGIL_ERR_INVAL;
    }
    int rc = kind_len(kind, 0);
    if (rc == VIGIL_ERR_KIND) {
        return rc;
    }
    if (!sender_ok(sender)) {
        return VIGIL_ERR_ID;
    }
    size_t tag = key != NULL ? VIGIL_WIRE_TAG : 0u;
    if (n > VIGIL_FRAME_MAX - VIGIL_WIRE_HDR - VIGIL_WIRE_CRC - tag) {
        return VIGIL_ERR_TOOBIG;
    }
    rc = kind_len(kind, n);
    if (rc != 0) {
        return rc;
    }
    size_t total = VIGIL_WIRE_HDR + n + tag + VIGIL_WIRE_CRC;
    if (cap < total) {
        return VIGIL_ERR_NOSPC;
    }
    out[0] = VIGIL_WIRE_VERSION;
    out[1] = kind;
    out[2] = key != NULL ? VIGIL_WIRE_F_MAC : 0u;
    out[3] = (uint8_t)n;
    put16(out + 4, sender);
    put32(out + 6, seq);
    if (n > 0) {
        memcpy(out + VIGIL_WIRE_HDR, payload, n);
    }
    size_t end = VIGIL_WIRE_HDR + n;
    if (key != NULL) {
        put_tag(out + end, vigil_siphash24(key, out, end));
        end += VIGIL_WIRE_TAG;
    }
    put32(out + end, vigil_crc32c(out, end));
    return (int)total;
}

int vigil_wire_open(const struct vigil_wire_key *key, const uint8_t *frame,
                    size_t len, struct vigil_frame_hdr *hdr,
                    const uint8_t **payload)
{
    if (frame == NULL || hdr == NULL || payload == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (len < VIGIL_WIRE_HDR + VIGIL_WIRE_CRC) {
        return VIGIL_ERR_TRUNC;
    }
    if (len > VIGIL_FRAME_MAX) {
        return VIGIL_ERR_TOOBIG;
    }
    uint8_t flags = frame[2];
    if (frame[0] != VIGIL_WIRE_VERSION || (flags & ~VIGIL_WIRE_F_MAC) != 0) {
        return VIGIL_ERR_VERSION;
    }
    size_t n = frame[3];
    size_t tag = (flags & VIGIL_WIRE_F_MAC) != 0 ? VIGIL_WIRE_TAG : 0u;
    size_t end = VIGIL_WIRE_HDR + n + tag;
    if (len < end + VIGIL_WIRE_CRC) {
        return VIGIL_ERR_TRUNC;
    }
    if (len > end + VIGIL_WIRE_CRC) {
        return VIGIL_ERR_TOOBIG;
    }
    if (get32(frame + end) != vigil_crc32c(frame, end)) {
        return VIGIL_ERR_CRC;
    }
    int rc = kind_len(frame[1], 0);
    if (rc == VIGIL_ERR_KIND) {
        return rc;
    }
    uint16_t sender = get16(frame + 4);
    if (!sender_ok(sender)) {
        return VIGIL_ERR_ID;
    }
    if ((key != NULL) != (tag != 0)) {
        return VIGIL_ERR_AUTH;
    }
    if (key != NULL) {
        uint8_t want[VIGIL_WIRE_TAG];
        put_tag(want, vigil_siphash24(key, frame, VIGIL_WIRE_HDR + n));
        /* constant-time compare: no early exit on the first wrong byte */
        uint8_t diff = 0;
        for (unsigned i = 0; i < VIGIL_WIRE_TAG; i++) {
            diff |= (uint8_t)(want[i] ^ frame[VIGIL_WIRE_HDR + n + i]);
        }
        if (diff != 0) {
            return VIGIL_ERR_AUTH;
        }
    }
    rc = kind_len(frame[1], n);
    if (rc != 0) {
        return rc;
    }
    hdr->version = frame[0];
    hdr->kind = frame[1];
    hdr->flags = flags;
    hdr->len = (uint8_t)n;
    hdr->sender = sender;
    hdr->seq = get32(frame + 6);
    *payload = frame + VIGIL_WIRE_HDR;
    return (int)n;
}

/* ---- replay ---------------------------------------------------------------- */

void vigil_replay_init(struct vigil_replay *r)
{
    memset(r, 0, sizeof *r);
}

static const struct vigil_replay_peer *replay_find(const struct vigil_replay *r,
                                                   uint16_t sender)
{
    for (unsigned i = 0; i < VIGIL_REPLAY_PEERS; i++) {
        if (r->peer[i].sender == sender) {
            return &r->peer[i];
        }
    }
    return NULL;
}

/* 0 fresh, VIGIL_ERR_REPLAY otherwise, for a known peer. */
static int replay_fresh(const struct vigil_replay_peer *p, uint32_t seq)
{
    uint32_t ahead = seq - p->top;
    if (ahead != 0 && ahead < 0x80000000u) {
        return 0;
    }
    uint32_t behind = p->top - seq;
    if (behind >= VIGIL_REPLAY_WINDOW || ((p->seen >> behind) & 1u) != 0) {
        return VIGIL_ERR_REPLAY;
    }
    return 0;
}

int vigil_replay_check(const struct vigil_replay *r, uint16_t sender,
                       uint32_t seq)
{
    if (r == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (!sender_ok(sender)) {
        return VIGIL_ERR_ID;
    }
    const struct vigil_replay_peer *p = replay_find(r, sender);
    return p != NULL ? replay_fresh(p, seq) : 0;
}

int vigil_replay_commit(struct vigil_replay *r, uint16_t sender, uint32_t seq)
{
    int rc = vigil_replay_check(r, sender, seq);
    if (rc != 0) {
        return rc;
    }
    struct vigil_replay_peer *p =
        (struct vigil_replay_peer *)(uintptr_t)replay_find(r, sender);
    if (p == NULL) {
        /* a free slot (sender 0) or else the least recently committed */
        p = &r->peer[0];
        for (unsigned i = 0; i < VIGIL_REPLAY_PEERS && p->sender != 0; i++) {
            struct vigil_replay_peer *q = &r->peer[i];
            if (q->sender == 0 || r->clock - q->stamp > r->clock - p->stamp) {
                p = q;
            }
        }
        p->sender = sender;
        p->top = seq;
        p->seen = 1u;
    } else {
        uint32_t ahead = seq - p->top;
        if (ahead != 0 && ahead < 0x80000000u) {
            p->seen = ahead < 32u ? (p->seen << ahead) | 1u : 1u;
            p->top = seq;
        } else {
            p->seen |= 1u << (p->top - seq);
        }
    }
    p->stamp = r->clock++;
    return 0;
}

/* ---- beacon ---------------------------------------------------------------- */

static void put_f32(uint8_t *p, float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    put32(p, u);
}

static float get_f32(const uint8_t *p)
{
    uint32_t u = get32(p);
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

/* Validate b in place; clamps the path coordinates within tolerance. */
static int beacon_check(struct vigil_beacon *b)
{
    const float fl[10] = {b->x, b->y, b->z, b->s, b->a,
                          b->b, b->path_len, b->vmax, b->vl, b->vr};
    for (unsigned i = 0; i < 10u; i++) {
        if (!isfinite(fl[i])) {
            return VIGIL_ERR_NONFINITE;
        }
    }
    float L = b->path_len;
    float tol = VIGIL_BEACON_TOL_ABS + VIGIL_BEACON_TOL_REL * L;
    if (!(L > 0.0f) || b->a < -tol || b->a > b->b + tol || b->b > L + tol ||
        b->s < -tol || b->s > L + tol || !(b->vmax > 0.0f) ||
        b->vmax > VIGIL_BEACON_VMAX || b->vl < 0.0f || b->vr < 0.0f ||
        (b->dir != 1 && b->dir != -1) ||
        (b->flags & ~VIGIL_BEACON_FLAGS_ALL) != 0) {
        return VIGIL_ERR_RANGE;
    }
    b->s = fminf(fmaxf(b->s, 0.0f), L);
    b->a = fminf(fmaxf(b->a, 0.0f), L);
    b->b = fminf(fmaxf(b->b, 0.0f), L);
    b->a = fminf(b->a, b->b);
    return 0;
}

int vigil_beacon_encode(const struct vigil_beacon *b, uint8_t *buf, size_t cap)
{
    if (b == NULL || buf == NULL) {
        return VIGIL_ERR_INVAL;
    }
    struct vigil_beacon c = *b;
    int rc = beacon_check(&c);
    if (rc != 0) {
        return rc;
    }
    if (cap < VIGIL_BEACON_LEN) {
        return VIGIL_ERR_NOSPC;
    }
    const float fl[10] = {c.x, c.y, c.z, c.s, c.a,
                          c.b, c.path_len, c.vmax, c.vl, c.vr};
    for (unsigned i = 0; i < 10u; i++) {
        put_f32(buf + 4u * i, fl[i]);
    }
    put16(buf + 40, c.nl);
    put16(buf + 42, c.nr);
    buf[44] = (uint8_t)c.dir;
    buf[45] = c.flags;
    return (int)VIGIL_BEACON_LEN;
}

int vigil_beacon_decode(const uint8_t *payload, size_t n,
                        struct vigil_beacon *out)
{
    if (payload == NULL || out == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (n != VIGIL_BEACON_LEN) {
        return VIGIL_ERR_LENGTH;
    }
    struct vigil_beacon c;
    float *fl[10] = {&c.x, &c.y, &c.z, &c.s, &c.a,
                     &c.b, &c.path_len, &c.vmax, &c.vl, &c.vr};
    for (unsigned i = 0; i < 10u; i++) {
        *fl[i] = get_f32(payload + 4u * i);
    }
    c.nl = get16(payload + 40);
    c.nr = get16(payload + 42);
    c.dir = (int8_t)(payload[44] == 0xFFu ? -1 : payload[44] == 1u ? 1 : 0);
    c.flags = payload[45];
    int rc = beacon_check(&c);
    if (rc != 0) {
        return rc;
    }
    *out = c;
    return 0;
}
