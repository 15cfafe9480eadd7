/*
 * vigil/info.h - the information vector each UAV carries and fuses on
 * contact (seed 000, Acevedo et al. 2013, sections 4 and 8: "info_i", a
 * variable initialised to 0, set when a robot sees something, and fused on
 * contact by keeping the maximum), plus a bounded table of events.
 *
 * ---- State and its join ----------------------------------------------------
 *
 * The state is an element of a join-semilattice, so fusion can be applied
 * to any copies in any order, any number of times:
 *
 *   v[i]  (VIGIL_INFO_LEN bytes): join is the element-wise max.
 *   ev    a map id -> event with at most VIGIL_EVENT_MAX ids, kept sorted
 *         by id ascending, unused slots zeroed (so equal states are equal
 *         byte for byte). Join:
 *         1. per id, the winner of all sightings under the total order
 *            "earliest t_ms, then smallest by, then smallest bit pattern of
 *            x, then of y" (t_ms compared as a plain uint32: a wrap-safe
 *            comparison is not transitive, so it cannot pick a winner);
 *         2. if more than VIGIL_EVENT_MAX ids remain, keep the
 *            VIGIL_EVENT_MAX largest ids and forget the others.
 *
 * Why this is a join (idempotent, commutative, associative): per id, step 1
 * is the min of a total order. Step 2 ranks ids by the id alone, which no
 * merge can change, and the ids kept from A u B u C are the largest of the
 * union, hence also among the largest of any part, so an intermediate
 * truncation never drops an id (or a sighting of one) the final result
 * keeps. Ranking by time would break this: the winner's time of an id
 * changes as sightings merge. tests/test_info.c checks the three laws on
 * random states, including full tables.
 *
 * Policy when full, in words: the table holds the VIGIL_EVENT_MAX largest
 * event ids anyone has seen; with ids allocated in increasing order by the
 * monitoring module, the oldest events are the ones forgotten, and every
 * UAV forgets the same ones.
 *
 * ---- INFO payload (chunk) -------------------------------------------------
 *
 *   0        1   off    first element of v carried (uint8)
 *   1        1   cnt    elements of v carried; off + cnt <= VIGIL_INFO_LEN
 *   2        cnt v[off .. off + cnt)
 *   2+cnt    1   nev    events carried
 *   3+cnt    16 * nev   events, each: id u16, by u16, t_ms u32, x f32, y f32
 *                       (little-endian, floats as binary32 bit patterns)
 *
 * A chunk is itself a (partial) state, and applying it is a join, so lost,
 * duplicated or reordered chunks never corrupt a state: they only delay
 * it. Validation of a chunk (all before any change): length exactly
 * 3 + cnt + 16 nev (VIGIL_ERR_LENGTH), off + cnt <= VIGIL_INFO_LEN
 * (VIGIL_ERR_RANGE), every event's `by` a valid sender id, 1 .. 0xFFFE
 * (VIGIL_ERR_ID), every x, y finite (VIGIL_ERR_NONFINITE).
 */
#ifndef VIGIL_INFO_H
#define VIGIL_INFO_H

#include <stddef.h>
#include <stdint.h>
#include "vigil/config.h"
#include "vigil/err.h"
#include "vigil/wire.h"

#ifdef __cplusplus
extern "C" {
#endif

struct vigil_event {
    uint16_t id;   /* event id from the monitoring module */
    uint16_t by;   /* who first saw it (sender id, 1 .. 0xFFFE) */
    uint32_t t_ms; /* when first seen, ms, sender's clock origin */
    float x, y;    /* where, m, mission frame */
};

struct vigil_info {
    uint8_t v[VIGIL_INFO_LEN];             /* the information vector */
    struct vigil_event ev[VIGIL_EVENT_MAX]; /* sorted by id, ev[n_ev..] zero */
    uint8_t n_ev;                          /* events in ev */
};

#define VIGIL_INFO_EVENT_BYTES 16u
/* Largest chunk vigil_info_chunk_encode() writes; its cap must be at least
 * this. */
#define VIGIL_INFO_CHUNK_V \
    (VIGIL_INFO_CHUNK_BYTES < VIGIL_INFO_LEN ? VIGIL_INFO_CHUNK_BYTES : VIGIL_INFO_LEN)
#define VIGIL_INFO_CHUNK_MAX \
    (3u + VIGIL_INFO_CHUNK_V + VIGIL_INFO_EVENT_BYTES * VIGIL_INFO_CHUNK_EVENTS)

VIGIL_STATIC_ASSERT(VIGIL_INFO_CHUNK_MAX <= VIGIL_WIRE_PAYLOAD_MAX,
                    "an info chunk must fit one frame: lower "
                    "VIGIL_INFO_CHUNK_BYTES or VIGIL_INFO_CHUNK_EVENTS");

/* Empty state: v all zero, no events. */
void vigil_info_init(struct vigil_info *info);

/* dst := dst join src (see above). dst == src is allowed (no change). */
void vigil_info_fuse(struct vigil_info *dst, const struct vigil_info *src);

/* Join one local sighting into the table. Returns 1 if the id was not in
 * the table and now is, 0 if it was already known (its entry may still
 * change to the earlier sighting), VIGIL_ERR_NOSPC if the table is full of
 * larger ids (the policy forgets this one at once; info unchanged),
 * VIGIL_ERR_INVAL (NULL), _ID (bad `by`), _NONFINITE (x or y). */
VIGIL_CHECK int vigil_info_note(struct vigil_info *info,
                                const struct vigil_event *e);

/* 1 if event_id is in the table, else 0. */
int vigil_info_knows(const struct vigil_info *info, uint16_t event_id);

/* Write the next chunk of info into buf[0, cap), cap >=
 * VIGIL_INFO_CHUNK_MAX. *cursor (start it at 0; opaque: low byte the next
 * element of v, high byte the next event) walks round-robin over v and the
 * events, so successive calls cover the whole state. Returns the chunk
 * length, or VIGIL_ERR_INVAL / _NOSPC (nothing written, cursor kept). */
VIGIL_CHECK int vigil_info_chunk_encode(const struct vigil_info *info,
                                        uint16_t *cursor, uint8_t *buf,
                                        size_t cap);

/* Validate the chunk payload[0, len) completely, then join it into info.
 * Returns 0, or a negative code with info untouched. */
VIGIL_CHECK int vigil_info_chunk_apply(struct vigil_info *info,
                                       const uint8_t *payload, size_t len);

#ifdef __cplusplus
}
#endif

#endif
