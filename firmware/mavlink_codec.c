/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The generic MAVLink codec: a typed struct to and from its payload, driven
 * by the field list of the message table (the typed senders and decoders
 * of vigil/mavlink.h call these).
 */
#include <string.h>
#include "vigil/err.h"
#include "vigil/mavlink.h"

/* 1 on a little-endian machine (a constant once compiled). */
static int little_endian(void)
{
    const uint16_t one = 1;
    uint8_t b;
    memcpy(&b, &one, 1);
    return b == 1u;
}

/* n elements of size bytes from s to d, one byte order to the other (the
 * wire's little-endian and the struct's native order): a plain copy on a
 * little-endian machine, each element reversed on a big-endian one. */
static void copy_elems(uint8_t *d, const uint8_t *s, unsigned size, unsigned n)
{
    if (little_endian()) {
        memcpy(d, s, (size_t)size * n);
        return;
    }
    for (unsigned k = 0; k < size * n; k += size) {
        for (unsigned i = 0; i < size; i++) {
            d[k + i] = s[k + size - 1u - i];
        }
    }
}

int vigil_mav_pack(const struct vigil_mav_msg *m, const void *msg,
                   uint8_t payload[VIGIL_MAV_PAYLOAD_MAX])
{
    if (m == NULL || msg == NULL || payload == NULL) {
        return VIGIL_ERR_INVAL;
    }
    const uint8_t *s = msg;
    for (unsigned i = 0; i < m->nfields; i++) {
        const struct vigil_mav_field *f = &m->fields[i];
        unsigned size = vigil_mav_type_size(f->type);
        unsigned count = f->count > 0u ? f->count : 1u;
        copy_elems(payload + f->wire, s + f->offset, size, count);
    }
    return m->max_len;
}

int vigil_mav_unpack(const struct vigil_mav_msg *m, const uint8_t *payload, size_t len,
                     void *msg)
{
    if (m == NULL || msg == NULL || (len > 0u && payload == NULL)) {
        return VIGIL_ERR_INVAL;
    }
    uint8_t full[VIGIL_MAV_PAYLOAD_MAX];
    size_t have = len < m->max_len ? len : m->max_len;
    memset(full, 0, m->max_len);
    if (have > 0u) {
        memcpy(full, payload, have);
    }
    uint8_t *s = msg;
    memset(s, 0, m->size);
    for (unsigned i = 0; i < m->nfields; i++) {
        const struct vigil_mav_field *f = &m->fields[i];
        unsigned size = vigil_mav_type_size(f->type);
        unsigned count = f->count > 0u ? f->count : 1u;
        copy_elems(s + f->offset, full + f->wire, size, count);
    }
    return VIGIL_OK;
}

int vigil_mav_send(struct vigil_mav_tx *tx, const struct vigil_mav_msg *m, const void *msg,
                   uint8_t *out, size_t cap)
{
    if (tx == NULL || m == NULL || msg == NULL || out == NULL) {
        return VIGIL_ERR_INVAL;
    }
    /* packed in place, where vigil_mav_frame_write puts the payload */
    size_t h = tx->v1 ? VIGIL_MAV_HDR1 : VIGIL_MAV_HDR2;
    if (cap < h + m->max_len) {
        return VIGIL_ERR_NOSPC;
    }
    int n = vigil_mav_pack(m, msg, out + h);
    size_t len = tx->v1 ? m->min_len : (size_t)n;
    return vigil_mav_frame_write(tx, m->id, m->crc_extra, out + h, len, out, cap);
}

int vigil_mav_decode(const struct vigil_mav_frame *f, const struct vigil_mav_msg *m, void *msg)
{
    if (f == NULL || m == NULL || msg == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (f->msgid != m->id) {
        return VIGIL_ERR_KIND;
    }
    return vigil_mav_unpack(m, f->payload, f->len, msg);
}
