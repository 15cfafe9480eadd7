/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/info.h - the information vector each UAV carries and fuses on
 * contact (seed 000, Acevedo et al. 2013, sections 4 and 8: "info_i", a
 * variable initialised to 0, set when a robot sees something, and fused on
 * contact by keeping the maximum), plus a bounded table of events.
 *
 * ---- State and fusion ----------------------------------------------------
 *
 *   v[i]  (VIGIL_INFO_LEN bytes): fused by element-wise max, a join
 *         (idempotent, commutative, associative). One INFO frame raises at
 *         most VIGIL_INFO_RAISE_MAX elements; further raises in the same
 *         frame are deferred (counted) and arrive with the sender's next
 *         pass over the vector, so a single forged frame cannot set the
 *         whole vector and an honest one still converges to the max.
 *   ev    at most VIGIL_EVENT_MAX sightings, distinct ids, in the order
 *         they entered the table, unused slots zeroed.
 *
 * Event policy (chosen against forgers, issue 8): the attacker controls
 * every field of a keyless sighting (id, by, time, place), so no ranking
 * by those fields can protect real events: "largest ids" let two forged
 * chunks evict every real event, "earliest time" would let a forged t = 0
 * move a real one. What a forger cannot choose is when we heard it, and
 * who we are. So:
 *   1. first heard wins: a sighting of an id we hold never replaces it (a
 *      real event cannot be moved), except
 *   2. a local sighting (vigil_info_note, i.e. vigil_agent_detect: the
 *      UAV's own camera) replaces a heard one of the same id;
 *   3. a heard sighting of a new id enters only if there is room; a full
 *      table refuses it, and the refusal is counted (chunk_apply returns
 *      the count; the agent adds it to stats.info_refused). Heard sightings
 *      never evict anything, so the earliest real sightings stay;
 *   4. a local sighting always enters: in a full table it takes the place
 *      of the heard entry that came last (never of an own one); only a
 *      table full of own sightings refuses it (VIGIL_ERR_NOSPC).
 * The price: fusion of event tables is a join (order-free) only while the
 * union fits and teammates agree on each id's sighting, which is the case
 * of an honest team with fewer than VIGIL_EVENT_MAX live events; beyond
 * that, UAVs may keep different subsets (each a true one). The paper's
 * information, the flag v[id mod VIGIL_INFO_LEN], still spreads by max.
 * tests/core/test_info.c checks these rules and the laws where they hold.
 *
 * ---- Event life cycle (issue 13; seed 000, sections 6 and 7.4) -------------
 *
 * Each event also carries where it stands: seen, then claimed by a
 * responder, then resolved, in one 32-bit word
 *     life = phase << 22 | gen << 16 | holder
 * (phase VIGIL_EV_SEEN 0, _CLAIMED 1, _RESOLVED 2; gen 0 .. 63, the claim's
 * generation, raised by one when a responder takes over a lapsed claim;
 * holder the responder's id, 0 while seen; a seen event has life 0). The
 * states are totally ordered by the word itself, i.e. lexicographically
 * by (phase, gen, holder), so a state only moves forward: resolved beats
 * any claim, a later generation beats an earlier one, and of two claims of
 * one generation the higher holder id wins. Fusion keeps the larger word,
 * a max over a total order, hence a join (idempotent, commutative,
 * associative); two responders that claim the same event at once end with
 * one holder on every delivery order. Why the id and not the time of the
 * claim: the clocks of two UAVs are not comparable and a forger picks any
 * time, while the id order needs no clock and gives the same winner
 * everywhere (and the join is one unsigned comparison).
 * The sighting (by, t_ms, x, y) still follows the first-heard rules above;
 * the life cycle is joined whatever rule kept the sighting.
 *
 * Bounded per frame (like v): a heard INFO chunk moves an event at most
 * one phase (seen -> claimed -> resolved); a resolution heard by a UAV
 * that has not seen the claim is taken as the claim it implies, and the
 * resolution itself arrives with the sender's next pass. So a forged frame
 * cannot close an event no one has claimed, and honest copies still reach
 * the join. vigil_info_fuse (two whole states, local) takes the full join.
 * A claim's liveness (its lease) is kept by the responders themselves, see
 * agent.h.
 *
 * ---- INFO payload (chunk) -------------------------------------------------
 *
 *   0        1   off    first element of v carried (uint8)
 *   1        1   cnt    elements of v carried; off + cnt <= VIGIL_INFO_LEN
 *   2        cnt v[off .. off + cnt)
 *   2+cnt    1   nev    events carried
 *   3+cnt    20 * nev   events, each: id u16, by u16, t_ms u32, x f32, y f32,
 *                       life u32 (holder, then phase << 6 | gen)
 *                       (little-endian, floats as binary32 bit patterns)
 *
 * Lost, duplicated or reordered chunks never corrupt a state: v only
 * rises towards the max, and events follow the rules above. Validation of a chunk (all before any change): length exactly
 * 3 + cnt + 20 nev (VIGIL_ERR_LENGTH), off + cnt <= VIGIL_INFO_LEN
 * (VIGIL_ERR_RANGE), every event's `by` a valid sender id, 1 .. 0xFFFE
 * (VIGIL_ERR_ID), every x, y finite (VIGIL_ERR_NONFINITE), every life cycle
 * well formed: 0 (seen), or phase 1 or 2 with a holder 1 .. 0xFFFE
 * (VIGIL_ERR_RANGE).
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
    uint32_t life; /* life cycle: phase << 22 | gen << 16 | holder (above) */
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

/* Fuse src into dst (see above: v by max, unbounded; events heard from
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
