/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * MAVLink framing: the CRC, the byte-at-a-time parser with its resync, the
 * MAVLink 2 signature and its timestamp rules, and the frame writer.
 * docs/design/mavlink.md gives the rules and where they come from.
 */
#include <string.h>
#include "vigil/err.h"
#include "vigil/mavlink.h"
#include "vigil/sha256.h"

#define TAG_LEN 6u

uint16_t vigil_mav_crc(uint16_t crc, const uint8_t *p, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        uint8_t t = (uint8_t)(p[i] ^ (uint8_t)crc);
        t = (uint8_t)(t ^ (uint8_t)(t << 4));
        crc = (uint16_t)((crc >> 8) ^ ((uint16_t)t << 8) ^ ((uint16_t)t << 3) ^ (t >> 4));
    }
    return crc;
}

/* ---- signing -------------------------------------------------------------- */

int vigil_mav_sign_init(struct vigil_mav_sign *s, const uint8_t key[VIGIL_MAV_KEY_LEN],
                        uint8_t link_id, uint64_t timestamp,
                        struct vigil_mav_stream *streams, uint16_t cap)
{
    if (s == NULL || key == NULL || (cap > 0u && streams == NULL)) {
        return VIGIL_ERR_INVAL;
    }
    if (timestamp > VIGIL_MAV_TS_MAX) {
        return VIGIL_ERR_RANGE;
    }
    memcpy(s->key, key, VIGIL_MAV_KEY_LEN);
    s->timestamp = timestamp;
    s->streams = streams;
    s->cap = cap;
    s->used = 0;
    s->link_id = link_id;
    return VIGIL_OK;
}

void vigil_mav_sign_clock(struct vigil_mav_sign *s, uint64_t now)
{
    if (s != NULL && now > s->timestamp && now <= VIGIL_MAV_TS_MAX) {
        s->timestamp = now;
    }
}

/* The tag of a frame whose signature starts at sig: the first 6 bytes of
 * SHA-256(key || frame[0 .. sig) || link id || timestamp). */
static void sign_tag(const uint8_t key[VIGIL_MAV_KEY_LEN], const uint8_t *frame, size_t sig,
                     uint8_t tag[TAG_LEN])
{
    struct vigil_sha256 h;
    uint8_t d[VIGIL_SHA256_LEN];
    vigil_sha256_init(&h);
    vigil_sha256_update(&h, key, VIGIL_MAV_KEY_LEN);
    vigil_sha256_update(&h, frame, sig + 7u);
    vigil_sha256_final(&h, d);
    memcpy(tag, d, TAG_LEN);
}

static uint64_t get48(const uint8_t *p)
{
    uint64_t v = 0;
    for (unsigned i = 6u; i-- > 0u;) {
        v = (v << 8) | p[i];
    }
    return v;
}

/* Checks the signature at frame[sig] and the stream's timestamp rules;
 * on success records the stream and raises the clock. On failure nothing
 * of s changes. */
static int sign_accept(struct vigil_mav_sign *s, const uint8_t *frame, size_t sig, uint8_t sys,
                       uint8_t comp)
{
    uint8_t tag[TAG_LEN], diff = 0;
    sign_tag(s->key, frame, sig, tag);
    for (unsigned i = 0; i < TAG_LEN; i++) {
        diff = (uint8_t)(diff | (tag[i] ^ frame[sig + 7u + i]));
    }
    if (diff != 0u) {
        return VIGIL_ERR_AUTH;
    }
    uint8_t link = frame[sig];
    uint64_t ts = get48(frame + sig + 1u);
    uint16_t i = 0;
    while (i < s->used && !(s->streams[i].sys == sys && s->streams[i].comp == comp &&
                            s->streams[i].link == link)) {
        i++;
    }
    if (i < s->used) {
        if (ts <= s->streams[i].timestamp) {
            return VIGIL_ERR_REPLAY;
        }
    } else {
        if (ts + VIGIL_MAV_TS_WINDOW < s->timestamp) {
            return VIGIL_ERR_STALE;
        }
        if (s->used >= s->cap) {
            return VIGIL_ERR_NOSPC;
        }
        s->used++;
        s->streams[i].sys = sys;
        s->streams[i].comp = comp;
        s->streams[i].link = link;
    }
    s->streams[i].timestamp = ts;
    if (ts > s->timestamp) {
        s->timestamp = ts;
    }
    return VIGIL_OK;
}

/* ---- receiving ------------------------------------------------------------ */

void vigil_mav_rx_init(struct vigil_mav_rx *rx, struct vigil_mav_sign *sign)
{
    if (rx == NULL) {
        return;
    }
    memset(rx, 0, sizeof *rx);
    rx->sign = sign;
}

static int is_stx(uint8_t b)
{
    return b == VIGIL_MAV_STX1 || b == VIGIL_MAV_STX2;
}

/* Drops the first k bytes held. */
static void rx_shift(struct vigil_mav_rx *rx, uint16_t k)
{
    memmove(rx->buf, rx->buf + k, (size_t)(rx->n - k));
    rx->n = (uint16_t)(rx->n - k);
    rx->shadow = rx->shadow > k ? (uint16_t)(rx->shadow - k) : 0u;
}

/* Drops bytes from index from up to the next start byte (the bytes skipped
 * past from are garbage). */
static void rx_resync(struct vigil_mav_rx *rx, uint16_t from)
{
    uint16_t i = from;
    while (i < rx->n && !is_stx(rx->buf[i])) {
        i++;
    }
    /* bytes inside a returned unknown-id frame are not garbage */
    uint16_t g0 = from > rx->shadow ? from : rx->shadow;
    rx->count.garbage += i > g0 ? (uint32_t)(i - g0) : 0u;
    rx_shift(rx, i);
}

/* Counts a refusal of kind rc. */
static int refused(struct vigil_mav_counts *c, int rc)
{
    switch (rc) {
    case VIGIL_ERR_CRC: c->bad_crc++; break;
    case VIGIL_ERR_FLAGS: c->bad_flags++; break;
    case VIGIL_ERR_TRUNC: c->too_short++; break;
    case VIGIL_ERR_TOOBIG: c->too_long++; break;
    case VIGIL_ERR_UNSIGNED: c->unsigned_frames++; break;
    case VIGIL_ERR_AUTH: c->bad_signature++; break;
    case VIGIL_ERR_REPLAY: c->replay++; break;
    case VIGIL_ERR_STALE: c->old_timestamp++; break;
    default: c->no_stream++; break;
    }
    return rc;
}

/* Checks the complete frame of total bytes at the start of buf; out is
 * written only for a frame returned. Inside the shadow an unknown id is
 * 0 (skipped, nothing checked or changed). */
static int rx_check(struct vigil_mav_rx *rx, uint16_t total, struct vigil_mav_frame *out)
{
    const uint8_t *f = rx->buf;
    int v2 = f[0] == VIGIL_MAV_STX2;
    uint16_t h = v2 ? VIGIL_MAV_HDR2 : VIGIL_MAV_HDR1;
    uint8_t len = f[1];
    uint32_t id = v2 ? (uint32_t)f[7] | ((uint32_t)f[8] << 8) | ((uint32_t)f[9] << 16) : f[5];
    uint8_t sys = v2 ? f[5] : f[3], comp = v2 ? f[6] : f[4];
    int is_signed = v2 && (f[2] & VIGIL_MAV_IFLAG_SIGNED) != 0u;
    size_t end = (size_t)h + len; /* the CRC's position */
    const struct vigil_mav_msg *m = vigil_mav_msg_by_id(id);
    if (m == NULL && rx->shadow > 0u) {
        return 0;
    }
    if (m != NULL) {
        uint16_t crc = vigil_mav_crc(VIGIL_MAV_CRC_INIT, f + 1, end - 1u);
        crc = vigil_mav_crc(crc, &m->crc_extra, 1);
        if (crc != (uint16_t)(f[end] | (f[end + 1u] << 8))) {
            return VIGIL_ERR_CRC;
        }
        if (v2 ? len == 0u : len < m->min_len) {
            return VIGIL_ERR_TRUNC;
        }
        if (!v2 && len > m->min_len) {
            return VIGIL_ERR_TOOBIG;
        }
    }
    if (rx->sign != NULL) {
        if (!is_signed) {
            return VIGIL_ERR_UNSIGNED;
        }
        int rc = sign_accept(rx->sign, f, end + 2u, sys, comp);
        if (rc < 0) {
            return rc;
        }
    }
    out->raw = f;
    out->raw_len = total;
    out->payload = f + h;
    out->msg = m;
    out->msgid = id;
    out->version = v2 ? 2u : 1u;
    out->len = len;
    out->incompat = v2 ? f[2] : 0u;
    out->compat = v2 ? f[3] : 0u;
    out->seq = v2 ? f[4] : f[2];
    out->sys = sys;
    out->comp = comp;
    out->is_signed = (uint8_t)is_signed;
    out->link_id = is_signed ? f[end + 2u] : 0u;
    out->timestamp = is_signed ? get48(f + end + 3u) : 0u;
    return m != NULL ? VIGIL_MAV_FRAME : VIGIL_MAV_UNKNOWN;
}

/* One step on the bytes held (buf starts with a start byte, or n = 0):
 * 0 while the frame at buf is incomplete (then n < VIGIL_MAV_FRAME_MAX),
 * else an event. A frame of an id not in the table is returned, then its
 * bytes after the start byte are rescanned (its length is only trusted,
 * as its CRC cannot be checked): inside it (the shadow) only frames of the
 * table are returned; anything else found there is skipped as garbage, so
 * a real unknown frame is returned once and a fake header hides nothing. */
static int rx_eval(struct vigil_mav_rx *rx, struct vigil_mav_frame *out)
{
    /* each pass returns or drops at least one byte */
    for (uint16_t pass = 0; pass <= VIGIL_MAV_FRAME_MAX; pass++) {
        if (rx->n < 3u) {
            return 0;
        }
        int inside = rx->shadow > 0u, v2 = rx->buf[0] == VIGIL_MAV_STX2, rc;
        uint16_t total = 0;
        if (v2 && (rx->buf[2] & (uint8_t)~VIGIL_MAV_IFLAG_SIGNED) != 0u) {
            rc = VIGIL_ERR_FLAGS;
        } else {
            total = (uint16_t)((v2 ? VIGIL_MAV_HDR2 : VIGIL_MAV_HDR1) + rx->buf[1] + 2u);
            if (v2 && (rx->buf[2] & VIGIL_MAV_IFLAG_SIGNED) != 0u) {
                total = (uint16_t)(total + VIGIL_MAV_SIG_LEN);
            }
            if (rx->n < total) {
                return 0;
            }
            rc = rx_check(rx, total, out);
        }
        if (rc == VIGIL_MAV_FRAME) {
            rx->drop = total;
            rx->count.frames++;
            return rc;
        }
        if (rc == VIGIL_MAV_UNKNOWN) { /* never inside: rx_check gives 0 there */
            rx->drop = 1u;
            rx->shadow = total;
            rx->count.unknown++;
            return rc;
        }
        rx_resync(rx, 1);
        if (!inside) {
            return refused(&rx->count, rc);
        }
    }
    return 0;
}

int vigil_mav_parse(struct vigil_mav_rx *rx, const uint8_t *in, size_t n, size_t *used,
                    struct vigil_mav_frame *out)
{
    if (rx == NULL || used == NULL || out == NULL || (n > 0u && in == NULL)) {
        return VIGIL_ERR_INVAL;
    }
    size_t u = 0;
    if (rx->drop > 0u) {
        rx_shift(rx, rx->drop);
        rx->drop = 0;
        rx_resync(rx, 0);
    }
    /* each pass either returns or consumes one byte of in */
    for (size_t pass = 0; pass <= n; pass++) {
        int rc = rx_eval(rx, out);
        if (rc != 0 || u == n) {
            *used = u;
            return rc;
        }
        rx->buf[rx->n++] = in[u++];
        if (rx->n == 1u && !is_stx(rx->buf[0])) {
            rx->n = 0;
            rx->count.garbage++;
        }
    }
    *used = u;
    return 0;
}

int vigil_mav_flush(struct vigil_mav_rx *rx, struct vigil_mav_frame *out)
{
    if (rx == NULL || out == NULL) {
        return VIGIL_ERR_INVAL;
    }
    size_t used;
    int rc = vigil_mav_parse(rx, NULL, 0u, &used, out);
    if (rc != 0 || rx->n == 0u) {
        return rc;
    }
    rx->count.incomplete++;
    rx_resync(rx, 1u);
    return VIGIL_ERR_EOF;
}

const char *vigil_mav_reason(int rc)
{
    switch (rc) {
    case VIGIL_ERR_CRC: return "bad-crc";
    case VIGIL_ERR_FLAGS: return "bad-incompat-flags";
    case VIGIL_ERR_TRUNC: return "too-short";
    case VIGIL_ERR_TOOBIG: return "too-long";
    case VIGIL_ERR_UNSIGNED: return "unsigned";
    case VIGIL_ERR_AUTH: return "bad-signature";
    case VIGIL_ERR_REPLAY: return "replay";
    case VIGIL_ERR_STALE: return "old-timestamp";
    case VIGIL_ERR_NOSPC: return "no-stream";
    case VIGIL_ERR_EOF: return "incomplete";
    default: return "error";
    }
}

/* ---- sending -------------------------------------------------------------- */

int vigil_mav_frame_write(struct vigil_mav_tx *tx, uint32_t msgid, uint8_t crc_extra,
                          const uint8_t *payload, size_t len, uint8_t *out, size_t cap)
{
    if (tx == NULL || out == NULL || (len > 0u && payload == NULL) ||
        len > VIGIL_MAV_PAYLOAD_MAX || (tx->v1 && tx->sign != NULL) || (!tx->v1 && len == 0u)) {
        return VIGIL_ERR_INVAL;
    }
    if (msgid > (tx->v1 ? 0xFFu : 0xFFFFFFu) ||
        (tx->sign != NULL && tx->sign->timestamp > VIGIL_MAV_TS_MAX)) {
        return VIGIL_ERR_RANGE;
    }
    if (!tx->v1) {
        while (len > 1u && payload[len - 1u] == 0u) {
            len--;
        }
    }
    size_t h = tx->v1 ? VIGIL_MAV_HDR1 : VIGIL_MAV_HDR2;
    size_t total = h + len + 2u + (tx->sign != NULL ? VIGIL_MAV_SIG_LEN : 0u);
    if (cap < total) {
        return VIGIL_ERR_NOSPC;
    }
    out[1] = (uint8_t)len;
    if (tx->v1) {
        out[0] = VIGIL_MAV_STX1;
        out[2] = tx->seq;
        out[3] = tx->sys;
        out[4] = tx->comp;
        out[5] = (uint8_t)msgid;
    } else {
        out[0] = VIGIL_MAV_STX2;
        out[2] = tx->sign != NULL ? VIGIL_MAV_IFLAG_SIGNED : 0u;
        out[3] = 0;
        out[4] = tx->seq;
        out[5] = tx->sys;
        out[6] = tx->comp;
        out[7] = (uint8_t)msgid;
        out[8] = (uint8_t)(msgid >> 8);
        out[9] = (uint8_t)(msgid >> 16);
    }
    if (len > 0u) {
        memmove(out + h, payload, len);
    }
    uint16_t crc = vigil_mav_crc(VIGIL_MAV_CRC_INIT, out + 1, h + len - 1u);
    crc = vigil_mav_crc(crc, &crc_extra, 1);
    out[h + len] = (uint8_t)crc;
    out[h + len + 1u] = (uint8_t)(crc >> 8);
    if (tx->sign != NULL) {
        size_t sig = h + len + 2u;
        uint64_t ts = tx->sign->timestamp;
        out[sig] = tx->sign->link_id;
        for (unsigned i = 0; i < 6u; i++) {
            out[sig + 1u + i] = (uint8_t)(ts >> (8u * i));
        }
        sign_tag(tx->sign->key, out, sig, out + sig + 7u);
        tx->sign->timestamp = ts + 1u;
    }
    tx->seq++;
    return (int)total;
}
