/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/info.h - the information vector each UAV carries and fuses on
 * contact (Acevedo et al. 2013, sections 4 and 8: "info_i", fused by
 * keeping the maximum), plus a bounded table of events with a life cycle.
 *
 * v (VIGIL_INFO_LEN bytes) fuses by element-wise max; one INFO chunk
 * raises at most VIGIL_INFO_RAISE_MAX elements (the rest are deferred and
 * counted). The event table (at most VIGIL_EVENT_MAX sightings, distinct
 * ids) follows four rules against forgers:
 *   1. first heard wins: a held id is never replaced by a heard sighting;
 *   2. a local sighting (vigil_info_note) replaces a heard one of its id;
 *   3. a heard sighting of a new id enters only if there is room, else it
 *      is refused and counted; heard sightings never evict;
 *   4. a local sighting always enters, in a full table in place of the
 *      heard entry that came last (VIGIL_ERR_NOSPC only when every entry
 *      is an own sighting).
 * Life cycle: life = phase << 22 | gen << 16 | holder, joined by max. A
 * heard chunk moves an event one phase and one generation at most, and a
 * claim held by `self` takes no heard resolution (only its holder resolves
 * it), so a heard chunk moves an entry up to, never past, the join.
 *
 * Method, the chunk layout and its validation: docs/design/info.md.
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
    uint32_t life; /* life cycle: phase << 22 | gen << 16 | holder (top) */
};

#define VIGIL_EV_SEEN 0u
#define VIGIL_EV_CLAIMED 1u
#define VIGIL_EV_RESOLVED 2u
#define VIGIL_EV_GEN_MAX 63u
#define VIGIL_EV_LIFE(phase, gen, holder) \
    (((uint32_t)(phase) << 22) | ((uint32_t)(gen) << 16) | (uint32_t)(holder))
#define VIGIL_EV_PHASE(life) ((unsigned)((life) >> 22))
#define VIGIL_EV_GEN(life) ((unsigned)((life) >> 16) & 63u)
#define VIGIL_EV_HOLDER(life) ((uint16_t)(life))

struct vigil_info {
    uint8_t v[VIGIL_INFO_LEN];             /* the information vector */
    struct vigil_event ev[VIGIL_EVENT_MAX]; /* sorted by id, ev[n_ev..] zero */
    uint8_t n_ev;                          /* events in ev */
    uint16_t self; /* this UAV's id if it responds to events, else 0 (init):
                      a heard resolution never closes a claim it holds */
};

#define VIGIL_INFO_EVENT_BYTES 20u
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

/* Fuse src into dst (v by max, unbounded; events heard from
 * src under rules 1 and 3). dst == src is allowed (no change). */
void vigil_info_fuse(struct vigil_info *dst, const struct vigil_info *src);

/* Add one local sighting (rules 2 and 4; e->by is this UAV). Returns 1 if
 * the id was not in the table and now is, 0 if it was already known (a
 * heard entry of that id is replaced by this one), VIGIL_ERR_NOSPC if the
 * table holds only own sightings (info unchanged), VIGIL_ERR_INVAL (NULL),
 * _ID (bad `by`), _NONFINITE (x or y). */
VIGIL_CHECK int vigil_info_note(struct vigil_info *info,
                                const struct vigil_event *e);

/* 1 if event_id is in the table, else 0. */
int vigil_info_knows(const struct vigil_info *info, uint16_t event_id);

/* The entry of event_id, or NULL. */
const struct vigil_event *vigil_info_find(const struct vigil_info *info,
                                          uint16_t event_id);

/* A local step of the life cycle (a claim or a resolution by this UAV):
 * join `life` into event_id's entry. Returns 1 if the entry moved forward,
 * 0 if it already stood there or beyond (unchanged), VIGIL_ERR_RANGE
 * (unknown event, or life malformed), with info untouched. */
VIGIL_CHECK int vigil_info_life(struct vigil_info *info, uint16_t event_id,
                                uint32_t life);

/* Write the next chunk of info into buf[0, cap), cap >=
 * VIGIL_INFO_CHUNK_MAX. *cursor (start it at 0; opaque: low byte the next
 * element of v, high byte the next event) walks round-robin over v and the
 * events, so successive calls cover the whole state. Returns the chunk
 * length, or VIGIL_ERR_INVAL / _NOSPC (nothing written, cursor kept). */
VIGIL_CHECK int vigil_info_chunk_encode(const struct vigil_info *info,
                                        uint16_t *cursor, uint8_t *buf,
                                        size_t cap);

/* Validate the chunk payload[0, len) completely, then fuse it into info
 * (rules above). Returns the number of raises deferred and sightings
 * refused (>= 0; 0 when everything was taken), or a negative code with
 * info untouched. */
VIGIL_CHECK int vigil_info_chunk_apply(struct vigil_info *info,
                                       const uint8_t *payload, size_t len);

#ifdef __cplusplus
}
#endif

#endif
