/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/wire.h - radio frames: envelope, integrity (CRC-32C),
 * authentication (SipHash-2-4 tag under a 128-bit team key), replay filter
 * and the BEACON payload.
 *
 * A frame is version, kind, flags, payload length n, sender id (1 ..
 * 0xFFFE), a 32-bit sequence number, the payload, an optional 8-byte tag
 * and a CRC-32C: 14 + n bytes (+ 8 with a tag), at most VIGIL_FRAME_MAX,
 * little-endian, floats as IEEE 754 binary32 bit patterns. A keyed
 * receiver accepts only tagged frames, a keyless one only untagged frames.
 * Everything is encoded into and decoded from caller buffers; nothing here
 * keeps a pointer after it returns, allocates, or holds global state; a
 * decoder that fails changes nothing.
 *
 * Byte layouts, the order of the checks and their error codes, the
 * authentication and replay policies: docs/design/wire.md.
 */
#ifndef VIGIL_WIRE_H
#define VIGIL_WIRE_H

#include <stddef.h>
#include <stdint.h>
#include "vigil/config.h"
#include "vigil/err.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Wire format version, the first byte of every frame: the envelope above
 * (header fields, tag, CRC, the meaning of the flags). It changes only when
 * the envelope changes; a receiver refuses a frame of any other version
 * (VIGIL_ERR_VERSION) without reading its payload. */
#define VIGIL_WIRE_VERSION 1u

/* Protocol version, the low 16 bits of VIGIL_BUILD_ID in every BEACON,
 * GRID and INTENT payload: major << 8 | minor. It changes whenever two
 * builds would read the same payload differently (a field of BEACON, INFO,
 * GRID or INTENT added, removed or given another meaning, or another rule
 * for accepting one), with the envelope unchanged; the major byte changes
 * when old and new builds cannot read each other's payloads at all.
 * Teammates with different protocol versions refuse each other's beacons
 * and grid payloads (VIGIL_ERR_MISMATCH). It is not the release version
 * (vigil/version.h), which changes without it. */
#define VIGIL_PROTO_VERSION 0x0200u

/* Fingerprint of the compile-time limits that change what a frame means
 * or whether a teammate accepts it: FNV-1a-style mixing of each value,
 * folded to 16 bits. Two builds with the same VIGIL_BUILD_ID agree on every
 * one of them. A constant expression: it costs no code. */
#define VIGIL_FP_(h, x) ((((h) ^ (uint32_t)(x)) * 16777619u) & 0xFFFFFFFFu)
#define VIGIL_LIMITS_HASH \
    VIGIL_FP_(VIGIL_FP_(VIGIL_FP_(VIGIL_FP_(VIGIL_FP_(VIGIL_FP_(VIGIL_FP_(            \
    VIGIL_FP_(VIGIL_FP_(VIGIL_FP_(VIGIL_FP_(VIGIL_FP_(VIGIL_FP_(2166136261u,         \
    VIGIL_INFO_LEN), VIGIL_EVENT_MAX), VIGIL_TEAM_MAX), VIGIL_FRAME_MAX),            \
    VIGIL_INFO_RAISE_MAX), VIGIL_GRID_MAX_W), VIGIL_GRID_MAX_H),                     \
    VIGIL_GRID_MAX_UAVS), VIGIL_GRID_PAYLOAD_MAX), VIGIL_REPLAY_WINDOW),             \
    (uint32_t)(VIGIL_SPEED_MAX)), (uint32_t)(VIGIL_BEACON_TOL_ABS * 1e6f)),          \
    (uint32_t)(VIGIL_BEACON_TOL_REL * 1e9f))
#define VIGIL_BUILD_ID \
    ((uint32_t)VIGIL_PROTO_VERSION | ((VIGIL_LIMITS_HASH ^ (VIGIL_LIMITS_HASH >> 16)) << 16))

#define VIGIL_FRAME_BEACON 1u
#define VIGIL_FRAME_INFO 2u
#define VIGIL_FRAME_GRID 3u
#define VIGIL_FRAME_INTENT 4u

#define VIGIL_WIRE_F_MAC 1u /* flags bit 0: a SipHash-2-4 tag is present */

#define VIGIL_WIRE_HDR 10u /* version .. seq */
#define VIGIL_WIRE_TAG 8u  /* MAC tag */
#define VIGIL_WIRE_CRC 4u  /* CRC-32C */
/* Envelope overhead with a tag, i.e. the worst case. */
#define VIGIL_WIRE_OVERHEAD (VIGIL_WIRE_HDR + VIGIL_WIRE_TAG + VIGIL_WIRE_CRC)
/* Largest payload that fits one frame whether or not a key is used. */
#define VIGIL_WIRE_PAYLOAD_MAX (VIGIL_FRAME_MAX - VIGIL_WIRE_OVERHEAD)

#define VIGIL_SENDER_NONE 0u        /* reserved sender ids */
#define VIGIL_SENDER_BROADCAST 0xFFFFu

/* 128-bit team key (raw bytes, k0 = bytes 0..7 LE, k1 = bytes 8..15 LE, as
 * in the SipHash paper). Caller-owned; copy it wherever it is needed. */
struct vigil_wire_key {
    uint8_t k[16];
};

/* Envelope fields of a frame that opened successfully. */
struct vigil_frame_hdr {
    uint8_t version; /* VIGIL_WIRE_VERSION */
    uint8_t kind;    /* VIGIL_FRAME_* */
    uint8_t flags;   /* VIGIL_WIRE_F_* */
    uint8_t len;     /* payload length, bytes */
    uint16_t sender; /* 1 .. 0xFFFE */
    uint32_t seq;    /* sender's sequence number */
};

/* Build a frame into out[0, cap): header, a copy of payload[0, n), a tag if
 * key is non-NULL, the CRC. payload may be NULL only when n == 0; it may
 * not overlap out. Returns the frame length (14 + n, or 22 + n with a key)
 * or VIGIL_ERR_INVAL (NULL out), _KIND, _ID (reserved sender), _TOOBIG
 * (frame would exceed VIGIL_FRAME_MAX), _LENGTH (n wrong for the kind),
 * _NOSPC (cap too small; out untouched). Whatever seal() accepts, open()
 * with the same key accepts and returns unchanged. */
VIGIL_CHECK int vigil_wire_seal(const struct vigil_wire_key *key, uint8_t kind,
                                uint16_t sender, uint32_t seq,
                                const uint8_t *payload, size_t n, uint8_t *out,
                                size_t cap);

/* Check a received frame[0, len) (checks in the order of docs/design/
 * wire.md: TRUNC, TOOBIG, VERSION, CRC, KIND, ID, AUTH, LENGTH; the first
 * failure wins). On success writes
 * *hdr, points *payload into frame (valid as long as frame is) and returns
 * the payload length (>= 0); on failure returns the negative code and
 * leaves *hdr and *payload untouched. Reads only frame[0, len). key: the
 * team key, or NULL for an open team. */
VIGIL_CHECK int vigil_wire_open(const struct vigil_wire_key *key,
                                const uint8_t *frame, size_t len,
                                struct vigil_frame_hdr *hdr,
                                const uint8_t **payload);

/* Little-endian 32-bit store and load, shared by the payload codecs. */
void vigil_le32_put(uint8_t *p, uint32_t x);
uint32_t vigil_le32_get(const uint8_t *p);

/* CRC-32C of m[0, n) (check value: "123456789" -> 0xE3069283). */
uint32_t vigil_crc32c(const uint8_t *m, size_t n);

/* SipHash-2-4 of m[0, n) under key (Aumasson & Bernstein 2012). */
uint64_t vigil_siphash24(const struct vigil_wire_key *key, const uint8_t *m,
                         size_t n);

/* ---- replay filter --------------------------------------------------------
 *
 * Per sender, the highest sequence number accepted (top) and a bit window
 * of the VIGIL_REPLAY_WINDOW numbers at and below it (bit k: top - k seen).
 * A seq is fresh if it is ahead of top (wrap-safe: by 1 .. 2^31 - 1), or
 * behind by less than the window and not yet seen; a sender not in the
 * table is fresh with any seq. Up to VIGIL_REPLAY_PEERS senders are
 * remembered; committing a new one when full forgets the least recently
 * committed. Limits, by design: a forgotten sender's old frames are fresh
 * again, and a sender that restarts its counter is refused until it passes
 * its old top, so senders must keep seq monotonic across reboots (persist
 * it, or put a boot count in the high bits).
 */
struct vigil_replay_peer {
    uint16_t sender; /* 0: slot unused */
    uint32_t top;    /* highest seq committed */
    uint32_t seen;   /* bit k: top - k committed */
    uint32_t stamp;  /* commit clock at the last commit, for LRU */
};

struct vigil_replay {
    /* internal; do not touch fields but `keyless` */
    struct vigil_replay_peer peer[VIGIL_REPLAY_PEERS];
    uint32_t clock;
    /* 0 (after init): strict, for keyed teams. 1: keyless receiver, where
     * anyone can send any (sender, seq): only duplicates within the window
     * are refused, and a seq behind the window (a reboot, a stale frame)
     * is fresh and restarts the window there, so no frame can lock a
     * sender out. */
    uint8_t keyless;
};

/* Forget every sender. */
void vigil_replay_init(struct vigil_replay *r);

/* 0 if (sender, seq) would be accepted now, VIGIL_ERR_REPLAY if it is a
 * duplicate or older than the window, VIGIL_ERR_ID for a reserved sender,
 * VIGIL_ERR_INVAL for NULL. Pure: r is not modified. */
VIGIL_CHECK int vigil_replay_check(const struct vigil_replay *r,
                                   uint16_t sender, uint32_t seq);

/* Record (sender, seq) as seen. Call only after the whole frame and its
 * payload validated. Returns what vigil_replay_check() would, and changes
 * nothing unless that is 0. */
VIGIL_CHECK int vigil_replay_commit(struct vigil_replay *r, uint16_t sender,
                                    uint32_t seq);

/* ---- BEACON payload -------------------------------------------------------- */

#define VIGIL_BEACON_LEN 50u

#define VIGIL_BEACON_LEAVING 1u     /* sender is leaving the mission */
#define VIGIL_BEACON_KNOWN_LEFT 2u  /* vl, nl are meaningful */
#define VIGIL_BEACON_KNOWN_RIGHT 4u /* vr, nr are meaningful */
#define VIGIL_BEACON_RESPONDER 8u   /* sender has VIGIL_CAP_RESPOND (agent.h) */
#define VIGIL_BEACON_FLAGS_ALL 15u

#ifndef VIGIL_BEACON_TOL_ABS
#define VIGIL_BEACON_TOL_ABS 1e-3f /* m */
#endif
#ifndef VIGIL_BEACON_TOL_REL
#define VIGIL_BEACON_TOL_REL 1e-5f /* of the path length */
#endif

/* Fields in wire order; s .. nr have the layout of the same fields of
 * struct vigil_patrol_view (asserted where both are used). */
struct vigil_beacon {
    float x, y, z;  /* pose, m */
    float path_len; /* sender's path length L, m */
    float s;        /* position along the path, m */
    float a, b;     /* own segment, m */
    float vmax;     /* sender's max speed, m/s */
    float vl, vr;   /* sums of max speeds known left / right, m/s */
    uint16_t nl, nr; /* robot counts known left / right */
    int8_t dir;     /* +1 / -1 */
    uint8_t flags;  /* VIGIL_BEACON_* */
};

VIGIL_STATIC_ASSERT(offsetof(struct vigil_beacon, vr) - offsetof(struct vigil_beacon, x) ==
                        9 * sizeof(float), "beacon floats x .. vr must be contiguous");

/* The beacon checks alone, on a struct: 0 with s, a, b clamped in place
 * (as decode would), or VIGIL_ERR_INVAL / _NONFINITE / _RANGE with *b
 * untouched. The one validator of a teammate's view: encode, decode and
 * vigil_patrol_contact() all use it. */
VIGIL_CHECK int vigil_beacon_validate(struct vigil_beacon *b);

/* Write b as VIGIL_BEACON_LEN bytes into buf. Returns VIGIL_BEACON_LEN, or
 * VIGIL_ERR_INVAL, _NOSPC, _NONFINITE, _RANGE (b fails the checks decode
 * makes; buf untouched). */
VIGIL_CHECK int vigil_beacon_encode(const struct vigil_beacon *b, uint8_t *buf,
                                    size_t cap);

/* Parse and validate payload[0, n). Returns 0 and writes *out on success;
 * VIGIL_ERR_INVAL, _LENGTH (n != VIGIL_BEACON_LEN), _MISMATCH (another
 * VIGIL_BUILD_ID, checked first), _NONFINITE or _RANGE otherwise, with
 * *out untouched. */
VIGIL_CHECK int vigil_beacon_decode(const uint8_t *payload, size_t n,
                                    struct vigil_beacon *out);

VIGIL_STATIC_ASSERT(VIGIL_WIRE_PAYLOAD_MAX >= VIGIL_BEACON_LEN,
                    "VIGIL_FRAME_MAX too small for a beacon");

#ifdef __cplusplus
}
#endif

#endif
