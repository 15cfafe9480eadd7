/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/link.h - framing with integrity for a byte link (a UART, a pipe):
 * how a flight controller and its companion, or the harness and an
 * emulated board, exchange whole messages over a stream that can lose,
 * flip or insert bytes.
 *
 * Frame on the wire:  0x00 | COBS( len_lo len_hi | payload | crc32 ) | 0x00
 *   - COBS (Cheshire and Baker, 1999) removes every 0x00 from the body, so
 *     0x00 only ever delimits frames: a receiver that starts mid-stream or
 *     after garbage is back in step at the next 0x00.
 *   - len (16 bits, little-endian) is the payload length: a flip that moves
 *     a COBS code byte or creates a delimiter changes the decoded length
 *     and is refused even before the CRC is looked at.
 *   - crc32 is CRC-32/ISO-HDLC (the Ethernet / zlib CRC, reflected
 *     polynomial 0xEDB88320, little-endian) over len and payload. Every
 *     error of up to 3 bits in a body of up to 11450 bytes is detected
 *     (Hamming distance 4), every burst of up to 32 bits, and other errors
 *     with probability 1 - 2^-32.
 *   - An empty frame (two delimiters in a row) is not an error: senders
 *     may start every frame with a delimiter to flush a half-received one.
 *
 * Cost: at most n + n / 254 + 9 bytes on the wire for an n-byte payload
 * (VIGIL_LINK_WIRE_MAX). No state in globals, no heap: the receiver's
 * buffer is the caller's.
 */
#ifndef VIGIL_LINK_H
#define VIGIL_LINK_H

#include <stddef.h>
#include <stdint.h>
#include "vigil/config.h"
#include "vigil/port.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Largest payload of one frame (bytes); the length field is 16 bits. */
#ifndef VIGIL_LINK_MTU
#define VIGIL_LINK_MTU 8192u
#endif
VIGIL_STATIC_ASSERT(VIGIL_LINK_MTU >= 16u && VIGIL_LINK_MTU <= 65535u,
                    "VIGIL_LINK_MTU must be in [16, 65535]");

/* Decoded body size for an n-byte payload: length + payload + CRC. */
#define VIGIL_LINK_BODY(n) ((size_t)(n) + 6u)
/* Bytes on the wire for an n-byte payload, delimiters included. */
#define VIGIL_LINK_WIRE_MAX(n) (VIGIL_LINK_BODY(n) + VIGIL_LINK_BODY(n) / 254u + 3u)

/* Encode payload p[0..n) as one frame into out[0..cap). Returns the number
 * of bytes written, or VIGIL_ERR_INVAL (NULL with n > 0, out NULL),
 * VIGIL_ERR_TOOBIG (n > VIGIL_LINK_MTU), VIGIL_ERR_NOSPC (cap too small,
 * VIGIL_LINK_WIRE_MAX(n) is always enough; out is then unspecified). */
VIGIL_CHECK int vigil_link_encode(const uint8_t *p, size_t n, uint8_t *out,
                                  size_t cap);

/* Receiver state. buf is the caller's: cap >= VIGIL_LINK_WIRE_MAX(largest
 * payload expected) - 2 holds any frame up to that payload. */
struct vigil_link_rx {
    /* internal; do not touch fields */
    uint8_t *buf;
    size_t cap;
    size_t n;       /* encoded bytes of the current frame so far */
    uint8_t drop;   /* the current frame overflowed: refuse it at its end */
};

/* Start receiving into buf[0..cap). Returns 0 or VIGIL_ERR_INVAL (NULL,
 * cap < 8). */
VIGIL_CHECK int vigil_link_rx_init(struct vigil_link_rx *rx, uint8_t *buf,
                                   size_t cap);

/* Feed one byte. Returns:
 *   0                more bytes needed (or an empty frame was skipped);
 *   n > 0            a frame with an n-byte payload is complete and valid:
 *                    *payload points at it inside the receiver's buffer,
 *                    valid until the next call;
 *   VIGIL_ERR_TOOBIG the frame was longer than the buffer;
 *   VIGIL_ERR_TRUNC  shorter than a length field and a CRC;
 *   VIGIL_ERR_INVAL  a COBS code byte points past the end of the frame;
 *   VIGIL_ERR_LENGTH the length field disagrees with the decoded length;
 *   VIGIL_ERR_CRC    the CRC does not match.
 * A frame of length 0 (payload empty but framed) returns 0 like an empty
 * frame: payloads that matter are never empty. After an error the receiver
 * is ready for the next frame. */
VIGIL_CHECK int vigil_link_rx_byte(struct vigil_link_rx *rx, uint8_t b,
                                   const uint8_t **payload);

/* CRC-32/ISO-HDLC of p[0..n), continuing from crc (start with 0). */
uint32_t vigil_link_crc32(uint32_t crc, const uint8_t *p, size_t n);

#ifdef __cplusplus
}
#endif

#endif
