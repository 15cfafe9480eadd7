/*
 * host_sim/radio.h - the radio medium: distance gating (eq. 6: i hears j
 * iff |p_i - p_j| <= Rcomm, 3-D) with faults, and a uniform-grid spatial
 * index so a tick costs O(N + deliveries), not O(N^2).
 *
 * Timing: a frame sent at tick k is delivered at tick k + 1 + delay
 * (+ 1..reorder_max more ticks for a reordered copy). Loss, duplication,
 * reordering and corruption are drawn per (frame, receiver) from one seeded
 * vigil_rng, in a fixed order, so a run is a pure function of its inputs.
 * Corruption flips 1..3 random bits of the delivered copy.
 *
 * Usage per tick k:
 *     radio_index(r, pos, live, n)         positions at send time
 *     radio_send(r, k, slot, buf, len)     for every frame sent at tick k
 *     radio_due(r, k+1, &list, &count)     deliveries of tick k+1, in order
 *
 * Limits: at most RADIO_MAX_SLOTS slots (the wire's id space; slots are
 * stored in 16 bits). There is no other cap: every receiver in range gets
 * its delivery, whatever the density. The storage (frames, deliveries, the
 * index, the neighbour list) belongs to struct radio and grows as needed; a
 * growth that fails (or would overflow size_t) is refused with
 * RADIO_ERR_NOMEM and counted in st.refused, never dropped in silence.
 * Any finite positions are indexed: a swarm spread over 1e30 m gets bigger
 * cells, not a bigger grid. A non-finite position is refused.
 */
#ifndef HOST_SIM_RADIO_H
#define HOST_SIM_RADIO_H

#include <stddef.h>
#include <stdint.h>
#include "vigil/rng.h"

#define RADIO_FRAME_MAX 255
#define RADIO_MAX_SLOTS 65535

/* Errors (negative, apart from the core's vigil_err codes). */
#define RADIO_ERR_ARG (-1)       /* bad argument: slot, length, n */
#define RADIO_ERR_NOMEM (-2)     /* storage could not grow; counted in st.refused */
#define RADIO_ERR_NONFINITE (-3) /* a live slot's position is NaN or infinite */
#define RADIO_ERR_NOSPC (-4)     /* radio_neighbours: more neighbours than cap */

struct radio_cfg {
    float rcomm;
    float loss, dup, reorder, corrupt;
    int reorder_max;
    int delay;
    int enabled;  /* 0: nothing is ever delivered (non-cooperative baseline) */
};

struct radio_frame {
    int32_t tick;   /* tick sent */
    uint16_t src;   /* sender slot */
    uint16_t len;
    uint8_t data[RADIO_FRAME_MAX];
};

struct radio_delivery {
    uint32_t frame; /* index into the send tick's frame store */
    uint16_t ring;  /* ring slot of the send tick */
    uint16_t dst;   /* receiver slot */
    uint8_t nflip;
    uint16_t flip[3]; /* bit positions to flip */
};

struct radio_stats {
    uint64_t sent;       /* frames sent */
    uint64_t delivered;  /* deliveries handed out (copies included) */
    uint64_t lost;
    uint64_t duplicated;
    uint64_t reordered;
    uint64_t corrupted;  /* deliveries with flipped bits */
    uint64_t pairs;      /* distance checks made by radio_send */
    uint64_t refused;    /* deliveries refused because storage could not grow */
};

struct radio_bucket {
    struct radio_frame *f;
    size_t nf, capf;
    int32_t ftick;              /* send tick the frames belong to */
    struct radio_delivery *d;
    size_t nd, capd;
};

struct radio {
    struct radio_cfg cfg;
    struct vigil_rng rng;
    int ring;                   /* buckets: max delay + 2 */
    struct radio_bucket *b;     /* frames by send tick, deliveries by due tick */
    /* spatial index */
    int n;
    const float (*pos)[3];
    const uint8_t *live;
    float cx0, cy0, inv;
    int wide;                   /* 1: cells from double arithmetic (huge extent) */
    double dx0, dy0, dinv;
    int gw, gh;
    int *cell_start;            /* gw * gh + 1 */
    int *cell_items;            /* n */
    size_t cells_cap;
    int *cell_of;               /* n */
    size_t n_cap;
    int *nb;                    /* neighbours of the sender (n entries) */
    size_t nb_cap;
    struct radio_stats st;
    uint8_t scratch[RADIO_FRAME_MAX];
};

/* r is caller-owned; the radio allocates what it needs until radio_free.
 * Returns 0, or RADIO_ERR_ARG (rcomm <= 0, negative delay) or
 * RADIO_ERR_NOMEM. */
int radio_init(struct radio *r, const struct radio_cfg *cfg, uint64_t seed);
void radio_free(struct radio *r);

/* Positions (pos[i] = x, y, z, metres) and liveness of the n slots, as the
 * senders of this tick stand; pointers are kept until the next call.
 * Returns 0, RADIO_ERR_ARG (n outside 0 .. RADIO_MAX_SLOTS),
 * RADIO_ERR_NONFINITE or RADIO_ERR_NOMEM; on an error no frame can be sent
 * until a call succeeds. */
int radio_index(struct radio *r, const float (*pos)[3], const uint8_t *live, int n);

/* A frame sent by `slot` at `tick`: gated, faulted and scheduled. Returns
 * the number of receivers in range (>= 0), or RADIO_ERR_ARG (slot outside
 * the index, len > RADIO_FRAME_MAX, no valid index) or RADIO_ERR_NOMEM
 * (the deliveries not scheduled are counted in st.refused). */
int radio_send(struct radio *r, int32_t tick, int slot, const uint8_t *buf,
               size_t len);

/* Deliveries due at `tick`, in a deterministic order; for each one call
 * radio_payload to get the (possibly corrupted) bytes. Valid until the next
 * radio_send or radio_due. */
size_t radio_due(struct radio *r, int32_t tick, const struct radio_delivery **out);
const uint8_t *radio_payload(struct radio *r, const struct radio_delivery *d,
                             size_t *len, int *src);

/* Forget what was delivered at `tick` (call after consuming radio_due). */
void radio_done(struct radio *r, int32_t tick);

/* Slots within range of slot i (i excluded), in index order, written to
 * out (cap entries). Returns their number, or RADIO_ERR_NOSPC when there
 * are more than cap (out then holds the first cap). A query: it changes no
 * counter and no random draw. */
int radio_neighbours(const struct radio *r, int i, int *out, int cap);

/* 1 if another live slot is within d metres (3-D) of slot i, at the
 * positions of the last radio_index; 0 otherwise. Any d >= 0. A query: it
 * changes no counter and no random draw. */
int radio_any_within(const struct radio *r, int i, float d);

#endif
