/* SPDX-License-Identifier: BSD-3-Clause */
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
 * Checked against the paper's appendix vector in tests/core/test_wire.c.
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

/* A 64-bit little-endian word. */
static uint64_t le64(const uint8_t *p)
{
    return (uint64_t)vigil_le32_get(p) | ((uint64_t)vigil_le32_get(p + 4) << 32);
}

uint64_t vigil_siphash24(const struct vigil_wire_key *key, const uint8_t *m,
                         size_t n)
{
    uint64_t k0 = le64(key->k), k1 = le64(key->k + 8);
    uint64_t v[4] = {k0 ^ 0x736f6d6570736575u, k1 ^ 0x646f72616e646f6du,
                     k0 ^ 0x6c7967656e657261u, k1 ^ 0x7465646279746573u};
    /* The message goes through an 8-byte block, padded with zeros to the
     * last byte of a word, which carries n mod 256. One loop over the
     * padded length: smaller on a 32-bit core than separate full-word and
     * tail paths. */
    size_t total = (n | 7u) + 1u;
    uint8_t blk[8];
    for (size_t i = 0; i < total; i++) {
        blk[i & 7u] = i < n ? m[i] : i + 1u == total ? (uint8_t)n : 0u;
        if ((i & 7u) == 7u) {
            uint64_t w = le64(blk);
            v[3] ^= w;
            sipround(v, 2);
            v[0] ^= w;
        }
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

void vigil_le32_put(uint8_t *p, uint32_t x)
{
    for (unsigned i = 0; i < 4; i++) {
        p[i] = (uint8_t)(x >> (8u * i));
    }
}

static uint16_t get16(const uint8_t *p)
{
    return (uint16_t)(p[0] | (p[1] << 8));
}

uint32_t vigil_le32_get(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) |
           ((uint32_t)p[3] << 24);
}

static void put_tag(uint8_t *p, uint64_t t)
{
    vigil_le32_put(p, (uint32_t)t);
    vigil_le32_put(p + 4, (uint32_t)(t >> 32));
}

static int sender_ok(uint16_t id)
{
    return id != VIGIL_SENDER_NONE && id != VIGIL_SENDER_BROADCAST;
}

/* Payload length rule per kind; 0 or VIGIL_ERR_KIND / _LENGTH. */
static int kind_len(unsigned kind, size_t n)
{
    if (kind == VIGIL_FRAME_BEACON) {
        return n == VIGIL_BEACON_LEN ? 0 : VIGIL_ERR_LENGTH;
    }
    if (kind == VIGIL_FRAME_INFO) {
        return n >= 3u ? 0 : VIGIL_ERR_LENGTH;
    }
    /* GRID and INTENT: any length that fits */
    return kind == VIGIL_FRAME_GRID || kind == VIGIL_FRAME_INTENT ? 0 : VIGIL_ERR_KIND;
}

int vigil_wire_seal(const struct vigil_wire_key *key, uint8_t kind,
                    uint16_t sender, uint32_t seq, const uint8_t *payload,
                    size_t n, uint8_t *out, size_t cap)
{
    if (out == NULL || (payload == NULL && n > 0)) {
        return VIGIL_ERR_INVAL;
    }
    int rc = kind_len(kind, n); /* KIND first, LENGTH after TOOBIG */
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
    vigil_le32_put(out + 6, seq);
    if (n > 0) {
        memcpy(out + VIGIL_WIRE_HDR, payload, n);
    }
    size_t end = VIGIL_WIRE_HDR + n;
    if (key != NULL) {
        put_tag(out + end, vigil_siphash24(key, out, end));
        end += VIGIL_WIRE_TAG;
    }
    vigil_le32_put(out + end, vigil_crc32c(out, end));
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
    if (vigil_le32_get(frame + end) != vigil_crc32c(frame, end)) {
        return VIGIL_ERR_CRC;
    }
    int rc = kind_len(frame[1], n); /* KIND here, LENGTH last */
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
        const uint8_t *t = frame + VIGIL_WIRE_HDR + n;
        uint64_t d = vigil_siphash24(key, frame, VIGIL_WIRE_HDR + n);
        /* fold the difference first: no early exit on a matching half */
        uint32_t diff = ((uint32_t)d ^ vigil_le32_get(t)) | ((uint32_t)(d >> 32) ^ vigil_le32_get(t + 4));
        if (diff != 0) {
            return VIGIL_ERR_AUTH;
        }
    }
    if (rc != 0) {
        return rc;
    }
    hdr->version = frame[0];
    hdr->kind = frame[1];
    hdr->flags = flags;
    hdr->len = (uint8_t)n;
    hdr->sender = sender;
    hdr->seq = vigil_le32_get(frame + 6);
    *payload = frame + VIGIL_WIRE_HDR;
    return (int)n;
}

/* ---- replay ---------------------------------------------------------------- */

void vigil_replay_init(struct vigil_replay *r)
{
    VIGIL_ASSERT(r != NULL);
    memset(r, 0, sizeof *r);
}

/* Slot holding sender, or VIGIL_REPLAY_PEERS if none (free slots hold the
 * reserved id 0, which no valid sender matches). */
static unsigned replay_find(const struct vigil_replay *r, uint16_t sender)
{
    unsigned i = 0;
    while (i < VIGIL_REPLAY_PEERS && r->peer[i].sender != sender) {
        i++;
    }
    return i;
}

/* 0 fresh, VIGIL_ERR_REPLAY otherwise, for a known peer. */
static int replay_fresh(const struct vigil_replay_peer *p, uint32_t seq, unsigned keyless)
{
    uint32_t ahead = seq - p->top;
    if (ahead != 0 && ahead < 0x80000000u) {
        return 0;
    }
    uint32_t behind = p->top - seq;
    if (behind >= VIGIL_REPLAY_WINDOW) {
        return keyless ? 0 : VIGIL_ERR_REPLAY;
    }
    return ((p->seen >> behind) & 1u) != 0 ? VIGIL_ERR_REPLAY : 0;
}

/* Check (commit = 0) or check and record (commit = 1) one pair. */
static int replay_op(struct vigil_replay *r, uint16_t sender, uint32_t seq, int commit)
{
    if (r == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (!sender_ok(sender)) {
        return VIGIL_ERR_ID;
    }
    unsigned i = replay_find(r, sender);
    struct vigil_replay_peer *p = &r->peer[i < VIGIL_REPLAY_PEERS ? i : 0];
    if (i < VIGIL_REPLAY_PEERS) {
        int rc = replay_fresh(p, seq, r->keyless);
        if (rc != 0 || !commit) {
            return rc;
        }
        uint32_t ahead = seq - p->top, behind = p->top - seq;
        if (ahead != 0 && ahead < 0x80000000u) {
            p->seen = ahead < 32u ? (p->seen << ahead) | 1u : 1u;
            p->top = seq;
        } else if (behind < VIGIL_REPLAY_WINDOW) {
            p->seen |= 1u << behind;
        } else {
            /* keyless only: far behind (a reboot, a stale frame) restarts
             * the window there */
            p->top = seq;
            p->seen = 1u;
        }
    } else {
        if (!commit) {
            return 0;
        }
        /* a free slot, else the least recently committed (largest age) */
        for (i = 1; i < VIGIL_REPLAY_PEERS && p->sender != 0; i++) {
            struct vigil_replay_peer *q = &r->peer[i];
            if (q->sender == 0 || r->clock - q->stamp > r->clock - p->stamp) {
                p = q;
            }
        }
        p->sender = sender;
        p->top = seq;
        p->seen = 1u;
    }
    p->stamp = r->clock++;
    return 0;
}

int vigil_replay_check(const struct vigil_replay *r, uint16_t sender, uint32_t seq)
{
    /* commit = 0 never writes through the pointer */
    return replay_op((struct vigil_replay *)(uintptr_t)r, sender, seq, 0);
}

int vigil_replay_commit(struct vigil_replay *r, uint16_t sender, uint32_t seq)
{
    return replay_op(r, sender, seq, 1);
}

/* ---- beacon ---------------------------------------------------------------- */

/* The ten floats of a beacon in wire order: struct vigil_beacon holds them
 * in that order from x to vr (asserted in wire.h), so they move as one
 * block. */
enum { BF_X, BF_Y, BF_Z, BF_L, BF_S, BF_A, BF_B, BF_VMAX, BF_VL, BF_VR, BF_N };

static float clamp(float x, float lo, float hi)
{
    return x < lo ? lo : x > hi ? hi : x;
}

/* Validate f, dir, flags and the counts; clamps s, a, b within tolerance.
 * A sum of speeds is at most count x VIGIL_SPEED_MAX: anything larger is
 * garbage that would squeeze the receiver's fast-mode segment to nothing. */
static int beacon_check(float f[BF_N], int dir, unsigned flags, unsigned nl, unsigned nr)
{
    for (unsigned i = 0; i < BF_N; i++) {
        if (!isfinite(f[i])) {
            return VIGIL_ERR_NONFINITE;
        }
    }
    float L = f[BF_L];
    float tol = VIGIL_BEACON_TOL_ABS + VIGIL_BEACON_TOL_REL * L;
    if (!(L > 0.0f) || f[BF_A] > f[BF_B] + tol || !(f[BF_VMAX] > 0.0f) ||
        f[BF_VMAX] > VIGIL_SPEED_MAX || f[BF_VL] < 0.0f || f[BF_VR] < 0.0f ||
        f[BF_VL] > (float)nl * VIGIL_SPEED_MAX || f[BF_VR] > (float)nr * VIGIL_SPEED_MAX ||
        nl + nr >= VIGIL_TEAM_MAX ||
        (dir != 1 && dir != -1) || (flags & ~VIGIL_BEACON_FLAGS_ALL) != 0) {
        return VIGIL_ERR_RANGE;
    }
    for (unsigned i = BF_S; i <= BF_B; i++) {
        if (f[i] < -tol || f[i] > L + tol) {
            return VIGIL_ERR_RANGE;
        }
        f[i] = clamp(f[i], 0.0f, L);
    }
    if (f[BF_A] > f[BF_B]) {
        f[BF_A] = f[BF_B];
    }
    return 0;
}

static void put_f32(uint8_t *p, float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    vigil_le32_put(p, u);
}

int vigil_beacon_validate(struct vigil_beacon *b)
{
    if (b == NULL) {
        return VIGIL_ERR_INVAL;
    }
    float f[BF_N];
    memcpy(f, &b->x, sizeof f);
    int rc = beacon_check(f, b->dir, b->flags, b->nl, b->nr);
    if (rc == 0) {
        memcpy(&b->x, f, sizeof f);
    }
    return rc;
}

int vigil_beacon_encode(const struct vigil_beacon *b, uint8_t *buf, size_t cap)
{
    if (b == NULL || buf == NULL) {
        return VIGIL_ERR_INVAL;
    }
    float f[BF_N];
    memcpy(f, &b->x, sizeof f);
    int rc = beacon_check(f, b->dir, b->flags, b->nl, b->nr);
    if (rc != 0) {
        return rc;
    }
    if (cap < VIGIL_BEACON_LEN) {
        return VIGIL_ERR_NOSPC;
    }
    for (unsigned i = 0; i < BF_N; i++) {
        put_f32(buf + 4u * i, f[i]);
    }
    put16(buf + 40, b->nl);
    put16(buf + 42, b->nr);
    buf[44] = (uint8_t)b->dir;
    buf[45] = b->flags;
    vigil_le32_put(buf + 46, VIGIL_BUILD_ID);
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
    if (vigil_le32_get(payload + 46) != VIGIL_BUILD_ID) {
        return VIGIL_ERR_MISMATCH;
    }
    float f[BF_N];
    for (unsigned i = 0; i < BF_N; i++) {
        uint32_t u = vigil_le32_get(payload + 4u * i);
        memcpy(&f[i], &u, sizeof u);
    }
    /* int8 from the byte without implementation-defined conversions */
    int dir = payload[44] == 0xFFu ? -1 : payload[44];
    int rc = beacon_check(f, dir, payload[45], get16(payload + 40), get16(payload + 42));
    if (rc != 0) {
        return rc;
    }
    memcpy(&out->x, f, sizeof f);
    out->nl = get16(payload + 40);
    out->nr = get16(payload + 42);
    out->dir = (int8_t)dir;
    out->flags = payload[45];
    return 0;
}
