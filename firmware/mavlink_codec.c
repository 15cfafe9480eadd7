/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The generic MAVLink codec: a typed struct to and from its payload, driven
 * by the field list of the message table (the typed senders and decoders
 * of vigil/mavlink.h call these).
 */
#include <string.h>
#include "vigil/err.h"
#include "vigil/mavlink.h"

/* One element of size bytes, little-endian on the wire, native in the
 * struct. Going through an integer of the element's width keeps this
 * independent of the host's byte order. */
static void put_elem(uint8_t *w, const uint8_t *s, unsigned size)
{
    uint64_t v = 0;
    switch (size) {
    case 1: v = *s; break;
    case 2: { uint16_t x; memcpy(&x, s, 2); v = x; } break;
    case 4: { uint32_t x; memcpy(&x, s, 4); v = x; } break;
    default: memcpy(&v, s, 8); break;
    }
    for (unsigned i = 0; i < size; i++) {
        w[i] = (uint8_t)(v >> (8u * i));
    }
}

static void get_elem(uint8_t *s, const uint8_t *w, unsigned size)
{
    uint64_t v = 0;
    for (unsigned i = size; i-- > 0u;) {
        v = (v << 8) | w[i];
    }
    switch (size) {
    case 1: *s = (uint8_t)v; break;
    case 2: { uint16_t x = (uint16_t)v; memcpy(s, &x, 2); } break;
    case 4: { uint32_t x = (uint32_t)v; memcpy(s, &x, 4); } break;
    default: memcpy(s, &v, 8); break;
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
        for (unsigned k = 0; k < count; k++) {
            put_elem(payload + f->wire + k * size, s + f->offset + k * size, size);
        }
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
        for (unsigned k = 0; k < count; k++) {
            get_elem(s + f->offset + k * size, full + f->wire + k * size, size);
        }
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
