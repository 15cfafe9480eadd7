/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * info.c - information vector, event table, and their chunked transport.
 *
 * The join and the full-table policy are defined and argued in
 * vigil/info.h. fuse() and chunk_apply() both reduce to "join one event
 * into the table" applied event by event, which equals the join with the
 * whole set because the join is associative and commutative; that keeps
 * the work in place (no scratch table on the stack) at O(VIGIL_EVENT_MAX)
 * moves per event.
 */
#include <stddef.h>
#include <string.h>
#include "vigil/info.h"

void vigil_info_init(struct vigil_info *info)
{
    VIGIL_ASSERT(info != NULL);
    memset(info, 0, sizeof *info);
}

/* Slot of event_id, or VIGIL_EVENT_MAX. */
static unsigned ev_slot(const struct vigil_info *info, uint16_t event_id)
{
    VIGIL_ASSERT(info != NULL);
    unsigned i = 0;
    while (i < info->n_ev && i < VIGIL_EVENT_MAX && info->ev[i].id != event_id) {
        i++;
    }
    return i < info->n_ev ? i : VIGIL_EVENT_MAX;
}

/* Join the life cycle l into d's (info.h: the larger word). heard (a
 * received chunk) applies the three rules of a heard word, each of which
 * only lowers l, so the result stays between d and the join:
 *   H1 at most one generation above d's;
 *   H2 a resolution is taken only over the claim it resolves (the same
 *      generation and holder); over a seen entry or another claim it is
 *      read as the claim it implies, so closing takes two frames unless
 *      the claim was already known;
 *   H3 a claim held by `self` (info.h) takes no heard resolution at all:
 *      only its holder resolves it. */
static void life_join(struct vigil_event *d, uint32_t l, int heard, uint16_t self)
{
    if (heard) {
        const uint32_t d0 = d->life, gen = (uint32_t)63u << 16;
        const uint32_t cap = (d0 & gen) + ((uint32_t)1 << 16);
        if ((l & gen) > cap) {
            l = (l & ~gen) | cap;
        }
        /* l resolved (bit 23: phase 2), d0 not; d0 seen is 0, whose
         * generation and holder differ from any claim's */
        uint32_t other = (l ^ d0) & (((uint32_t)1 << 22) - 1u);
#if VIGIL_AGENT_RESPOND
        other |= VIGIL_EV_HOLDER(d0) == self; /* self 0 matches only d0 seen */
#else
        (void)self;
#endif
        if ((l & ~d0 & ((uint32_t)1 << 23)) != 0u && other != 0u) {
            l -= (uint32_t)1 << 22; /* resolved -> claimed */
        }
    }
    if (l > d->life) {
        d->life = l;
    }
}

/* Add one sighting to the table (policy in info.h): 1 new id stored, 0 id
 * known (a local sighting replaces a teammate's), or VIGIL_ERR_NOSPC (full;
 * unchanged). A local sighting in a full table takes the place of the
 * teammate's entry heard last; heard ones never evict anything. The life
 * cycle is joined in every case (heard: see life_join). */
static int ev_join(struct vigil_info *info, const struct vigil_event *e, int local,
                   int heard)
{
    unsigned n = info->n_ev;
    for (unsigned i = 0; i < n; i++) {
        struct vigil_event *d = &info->ev[i];
        if (d->id == e->id) {
            uint32_t l = d->life;
            if (local && d->by != e->by) {
                *d = *e;
                d->life = l;
            }
            life_join(d, e->life, heard, info->self);
            return 0;
        }
    }
    if (n >= VIGIL_EVENT_MAX) {
        unsigned k = n;
        while (local && k > 0 && info->ev[k - 1].by == e->by) {
            k--;
        }
        if (!local || k == 0) {
            return VIGIL_ERR_NOSPC;
        }
        n--;
        memmove(&info->ev[k - 1], &info->ev[k], (n - (k - 1)) * sizeof info->ev[0]);
    }
    struct vigil_event *d = &info->ev[n];
    *d = *e;
    d->life = 0u;
    life_join(d, e->life, heard, info->self);
    info->n_ev = (uint8_t)(n + 1);
    return 1;
}

void vigil_info_fuse(struct vigil_info *dst, const struct vigil_info *src)
{
    VIGIL_ASSERT(dst != NULL && src != NULL);
    if (dst == src) {
        return;
    }
    for (unsigned i = 0; i < VIGIL_INFO_LEN; i++) {
        if (src->v[i] > dst->v[i]) {
            dst->v[i] = src->v[i];
        }
    }
    unsigned n = src->n_ev < VIGIL_EVENT_MAX ? src->n_ev : VIGIL_EVENT_MAX;
    for (unsigned k = 0; k < n; k++) {
        (void)ev_join(dst, &src->ev[k], 0, 0);
    }
}

static int id_bad(uint16_t id)
{
    return id == VIGIL_SENDER_NONE || id == VIGIL_SENDER_BROADCAST;
}

/* A well-formed life cycle (info.h): 0, or phase 1 or 2 with a valid
 * holder. life - (1 << 22) wraps for 0, so one unsigned test checks the
 * phase; id_bad the holder. */
static int life_bad(uint32_t life)
{
    return life != 0u && ((life - ((uint32_t)1 << 22)) >= ((uint32_t)2 << 22) ||
                          id_bad(VIGIL_EV_HOLDER(life)));
}

static int ev_valid(const struct vigil_event *e)
{
    if (id_bad(e->by)) {
        return VIGIL_ERR_ID;
    }
    if (life_bad(e->life)) {
        return VIGIL_ERR_RANGE;
    }
    uint32_t bx, by;
    memcpy(&bx, &e->x, sizeof bx);
    memcpy(&by, &e->y, sizeof by);
    if ((~bx & 0x7F800000u) == 0u || (~by & 0x7F800000u) == 0u) { /* exponent all ones */
        return VIGIL_ERR_NONFINITE;
    }
    return 0;
}

int vigil_info_note(struct vigil_info *info, const struct vigil_event *e)
{
    if (info == NULL || e == NULL) {
        return VIGIL_ERR_INVAL;
    }
    int rc = ev_valid(e);
    return rc != 0 ? rc : ev_join(info, e, 1, 0);
}

const struct vigil_event *vigil_info_find(const struct vigil_info *info,
                                          uint16_t event_id)
{
    unsigned i = ev_slot(info, event_id);
    return i < VIGIL_EVENT_MAX ? &info->ev[i] : NULL;
}

int vigil_info_knows(const struct vigil_info *info, uint16_t event_id)
{
    return vigil_info_find(info, event_id) != NULL;
}

int vigil_info_life(struct vigil_info *info, uint16_t event_id, uint32_t life)
{
    VIGIL_ASSERT(info != NULL);
    unsigned i = ev_slot(info, event_id);
    if (i >= VIGIL_EVENT_MAX || life_bad(life)) {
        return VIGIL_ERR_RANGE;
    }
    struct vigil_event *d = &info->ev[i];
    if (life <= d->life) {
        return 0;
    }
    d->life = life;
    return 1;
}

/* ---- chunks ---------------------------------------------------------------- */

/* An event on the wire is its five 32-bit words in little-endian order
 * (info.h). On a little-endian machine whose struct has exactly that
 * layout (checked below) that is a plain copy, which saves the flash of
 * the word-by-word codec; elsewhere the portable codec runs. */
#if defined(__BYTE_ORDER__) && defined(__ORDER_LITTLE_ENDIAN__) && \
    __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
VIGIL_STATIC_ASSERT(sizeof(struct vigil_event) == VIGIL_INFO_EVENT_BYTES &&
                        offsetof(struct vigil_event, by) == 2 &&
                        offsetof(struct vigil_event, t_ms) == 4 &&
                        offsetof(struct vigil_event, x) == 8 &&
                        offsetof(struct vigil_event, y) == 12 &&
                        offsetof(struct vigil_event, life) == 16,
                    "struct vigil_event must have the wire layout");
static void ev_put(uint8_t *p, const struct vigil_event *e)
{
    memcpy(p, e, VIGIL_INFO_EVENT_BYTES);
}

static void ev_get(const uint8_t *p, struct vigil_event *e)
{
    memcpy(e, p, VIGIL_INFO_EVENT_BYTES);
}
#else
static uint32_t f32_bits(float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

static void ev_put(uint8_t *p, const struct vigil_event *e)
{
    vigil_le32_put(p, (uint32_t)e->id | ((uint32_t)e->by << 16));
    vigil_le32_put(p + 4, e->t_ms);
    vigil_le32_put(p + 8, f32_bits(e->x));
    vigil_le32_put(p + 12, f32_bits(e->y));
    vigil_le32_put(p + 16, e->life);
}

static void ev_get(const uint8_t *p, struct vigil_event *e)
{
    uint32_t w = vigil_le32_get(p);
    e->id = (uint16_t)w;
    e->by = (uint16_t)(w >> 16);
    e->t_ms = vigil_le32_get(p + 4);
    w = vigil_le32_get(p + 8);
    memcpy(&e->x, &w, sizeof w);
    w = vigil_le32_get(p + 12);
    memcpy(&e->y, &w, sizeof w);
    e->life = vigil_le32_get(p + 16);
}
#endif

int vigil_info_chunk_encode(const struct vigil_info *info, uint16_t *cursor,
                            uint8_t *buf, size_t cap)
{
    if (info == NULL || cursor == NULL || buf == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (cap < VIGIL_INFO_CHUNK_MAX) {
        return VIGIL_ERR_NOSPC;
    }
    unsigned off = *cursor & 0xFFu, e0 = *cursor >> 8;
    unsigned n_ev = info->n_ev < VIGIL_EVENT_MAX ? info->n_ev : VIGIL_EVENT_MAX;
    if (off >= VIGIL_INFO_LEN) {
        off = 0;
    }
    if (e0 >= n_ev) {
        e0 = 0;
    }
    unsigned cnt = VIGIL_INFO_LEN - off;
    if (cnt > VIGIL_INFO_CHUNK_V) {
        cnt = VIGIL_INFO_CHUNK_V;
    }
    unsigned nev = n_ev < VIGIL_INFO_CHUNK_EVENTS ? n_ev : VIGIL_INFO_CHUNK_EVENTS;
    buf[0] = (uint8_t)off;
    buf[1] = (uint8_t)cnt;
    memcpy(buf + 2, info->v + off, cnt);
    uint8_t *p = buf + 2 + cnt;
    *p++ = (uint8_t)nev;
    unsigned e = e0;
    for (unsigned k = 0; k < nev; k++) {
        ev_put(p, &info->ev[e]);
        p += VIGIL_INFO_EVENT_BYTES;
        e = e + 1 < n_ev ? e + 1 : 0;
    }
    off += cnt;
    if (off >= VIGIL_INFO_LEN) {
        off = 0;
    }
    *cursor = (uint16_t)(off | (e << 8));
    return (int)(p - buf);
}

int vigil_info_chunk_apply(struct vigil_info *info, const uint8_t *payload,
                           size_t len)
{
    if (info == NULL || payload == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (len < 3) {
        return VIGIL_ERR_LENGTH;
    }
    size_t off = payload[0], cnt = payload[1];
    if (len < 3 + cnt) {
        return VIGIL_ERR_LENGTH;
    }
    size_t nev = payload[2 + cnt];
    if (len != 3 + cnt + VIGIL_INFO_EVENT_BYTES * nev) {
        return VIGIL_ERR_LENGTH;
    }
    if (off + cnt > VIGIL_INFO_LEN) {
        return VIGIL_ERR_RANGE;
    }
    const uint8_t *evp = payload + 3 + cnt;
    struct vigil_event e;
    int refused = 0, raises = 0;
    /* pass 0 validates every event (nothing changes if one is bad), pass 1
     * joins them */
    for (unsigned pass = 0; pass < 2; pass++) {
        for (size_t k = 0; k < nev; k++) {
            ev_get(evp + VIGIL_INFO_EVENT_BYTES * k, &e);
            if (pass) {
                refused += ev_join(info, &e, 0, 1) < 0;
                continue;
            }
            int rc = ev_valid(&e);
            if (rc != 0) {
                return rc;
            }
        }
    }
    for (size_t i = 0; i < cnt; i++) {
        if (payload[2 + i] > info->v[off + i]) {
            if (raises < VIGIL_INFO_RAISE_MAX) {
                info->v[off + i] = payload[2 + i];
                raises++;
            } else {
                refused++; /* deferred: the sender's next pass carries it */
            }
        }
    }
    return refused;
}
