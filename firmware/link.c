/* SPDX-License-Identifier: BSD-3-Clause */
/* COBS + length + CRC-32 framing; see vigil/link.h. */
#include "vigil/link.h"
#include "vigil/err.h"

uint32_t vigil_link_crc32(uint32_t crc, const uint8_t *p, size_t n)
{
    uint32_t c = ~crc;
    for (size_t i = 0; i < n; i++) {
        c ^= p[i];
        for (unsigned k = 0; k < 8u; k++) {
            c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
        }
    }
    return ~c;
}

/* Writer that COBS-encodes a byte stream into out; code_at is where the
 * pending code byte goes. */
struct cobs_w {
    uint8_t *out;
    size_t cap;
    size_t pos;
    size_t code_at;
    uint8_t code;
    uint8_t full;
};

static void cobs_put(struct cobs_w *w, uint8_t b)
{
    if (w->full) {
        return;
    }
    if (b != 0u) {
        if (w->pos >= w->cap) {
            w->full = 1u;
            return;
        }
        w->out[w->pos++] = b;
        w->code++;
    }
    if (b == 0u || w->code == 0xFFu) {
        w->out[w->code_at] = w->code;
        if (w->pos >= w->cap) {
            w->full = 1u;
            return;
        }
        w->code_at = w->pos++;
        w->code = 1u;
    }
}

int vigil_link_encode(const uint8_t *p, size_t n, uint8_t *out, size_t cap)
{
    if ((p == NULL && n > 0u) || out == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (n > VIGIL_LINK_MTU) {
        return VIGIL_ERR_TOOBIG;
    }
    if (cap < 3u) {
        return VIGIL_ERR_NOSPC;
    }
    uint8_t head[2] = {(uint8_t)(n & 0xFFu), (uint8_t)(n >> 8)};
    uint32_t crc = vigil_link_crc32(vigil_link_crc32(0u, head, 2u), p, n);
    uint8_t tail[4] = {(uint8_t)crc, (uint8_t)(crc >> 8), (uint8_t)(crc >> 16),
                       (uint8_t)(crc >> 24)};
    out[0] = 0u;
    struct cobs_w w = {out, cap - 1u, 2u, 1u, 1u, 0u};
    cobs_put(&w, head[0]);
    cobs_put(&w, head[1]);
    for (size_t i = 0; i < n; i++) {
        cobs_put(&w, p[i]);
    }
    for (unsigned i = 0; i < 4u; i++) {
        cobs_put(&w, tail[i]);
    }
    if (w.full) {
        return VIGIL_ERR_NOSPC;
    }
    out[w.code_at] = w.code;
    out[w.pos++] = 0u;
    return (int)w.pos;
}

int vigil_link_rx_init(struct vigil_link_rx *rx, uint8_t *buf, size_t cap)
{
    if (rx == NULL || buf == NULL || cap < 8u) {
        return VIGIL_ERR_INVAL;
    }
    rx->buf = buf;
    rx->cap = cap;
    rx->n = 0u;
    rx->drop = 0u;
    return 0;
}

/* Decode buf[0..n) in place (the decoded body is never longer). Returns
 * the decoded length or VIGIL_ERR_INVAL. */
static int cobs_decode(uint8_t *buf, size_t n, size_t *out_len)
{
    size_t in = 0u, out = 0u;
    while (in < n) {
        uint8_t code = buf[in++];
        if (code == 0u || in + (size_t)code - 1u > n) {
            return VIGIL_ERR_INVAL;
        }
        for (uint8_t k = 1u; k < code; k++) {
            buf[out++] = buf[in++];
        }
        if (code != 0xFFu && in < n) {
            buf[out++] = 0u;
        }
    }
    *out_len = out;
    return 0;
}

static int frame_end(struct vigil_link_rx *rx, const uint8_t **payload)
{
    size_t n = rx->n;
    uint8_t drop = rx->drop;
    rx->n = 0u;
    rx->drop = 0u;
    if (drop != 0u) {
        return VIGIL_ERR_TOOBIG;
    }
    if (n == 0u) {
        return 0;
    }
    size_t len;
    if (cobs_decode(rx->buf, n, &len) != 0) {
        return VIGIL_ERR_INVAL;
    }
    if (len < 6u) {
        return VIGIL_ERR_TRUNC;
    }
    size_t plen = (size_t)rx->buf[0] | ((size_t)rx->buf[1] << 8);
    if (plen + 6u != len) {
        return VIGIL_ERR_LENGTH;
    }
    const uint8_t *t = rx->buf + len - 4u;
    uint32_t crc = (uint32_t)t[0] | ((uint32_t)t[1] << 8) | ((uint32_t)t[2] << 16) |
                   ((uint32_t)t[3] << 24);
    if (vigil_link_crc32(0u, rx->buf, len - 4u) != crc) {
        return VIGIL_ERR_CRC;
    }
    if (plen == 0u) {
        return 0;
    }
    *payload = rx->buf + 2;
    return (int)plen;
}

int vigil_link_rx_byte(struct vigil_link_rx *rx, uint8_t b, const uint8_t **payload)
{
    VIGIL_ASSERT(rx != NULL && payload != NULL);
    if (b == 0u) {
        return frame_end(rx, payload);
    }
    if (rx->n >= rx->cap) {
        rx->drop = 1u;
        return 0;
    }
    rx->buf[rx->n++] = b;
    return 0;
}
