/* SPDX-License-Identifier: BSD-3-Clause */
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
 *
 * Radio models (see "Radio models" below): the disk of eq. (6) is the
 * default; occlusion by buildings, log-distance path loss with log-normal
 * shadowing, Gilbert-Elliott bursty loss and airtime with collisions can
 * be switched on. Each model draws from a stream of its own, so with all
 * of them off the medium draws only the disk's numbers.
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

/* ---- Radio models ----------------------------------------------------------
 *
 * Each model is a stage a (frame, receiver) pair goes through, in this
 * order; a pair dropped by one stage draws nothing in the later ones:
 *
 *  1. Range. disk: |p_i - p_j| <= rcomm (eq. 6, 3-D). pathloss: within the
 *     candidate range R_c (radio_pl_candidate_range), the distance beyond
 *     which even a +4 sigma shadowing value leaves the received power below
 *     the floor; the spatial index uses R_c / 3 as its cell size. With the
 *     per-UAV shadowing of stage 3 a sender's reach is bounded before the
 *     search: no j is above the floor beyond R_i^2 = K B_i max_j B_j (see
 *     there), so only the cells within R_i are visited, a cell is skipped
 *     when its nearest point is beyond K B_i times the largest B_j in it,
 *     and a pair is a candidate iff max(d^2, 1) <= K B_i B_j: one multiply
 *     and compare, exact. A pair below the floor before walls is out of
 *     range, as a disk pair beyond rcomm, not a loss.
 *  2. Occlusion (occlusion = 1). A building is a prism: its footprint
 *     (a rectangle; the test is written for any footprint whose
 *     crossing interval with a 2-D segment can be computed, so polygons
 *     fit the same call) from the ground to its height h (INFINITY: taller
 *     than any flight). The 3-D segment between the antennas is clipped
 *     against the prism; if a piece of positive length lies inside, the
 *     link is occluded. disk: the frame is dropped. pathloss: each wall
 *     the segment crosses (entry and exit, 1 or 2 per building) costs
 *     wall_db. Only the buildings whose cells of a uniform grid the
 *     segment's bounding box touches are tested.
 *  3. Path loss (model = pathloss), log-distance with log-normal
 *     shadowing, as in Gazebo's RFComms (gz-sim src/systems/rf_comms/
 *     RFComms.cc, whose defaults are taken):
 *        P_rx = P_tx - L0 - 10 n log10(max(d, 1 m) / 1 m) - W wall_db + S  [dBm]
 *        gamma = 10^((P_rx - N0) / 10)          SNR per bit, linear
 *        BER = erfc(sqrt(gamma)) / 2            coherent QPSK
 *        PER = 1 - (1 - BER)^(8 len)            len bytes, independent bits
 *     and a frame with P_rx < sensitivity is lost whatever its BER. S is
 *     the shadowing, N(0, sigma^2), symmetric (i->j and j->i see the same
 *     S), the sum of a term per UAV with correlation time tau:
 *        S_ij = sigma clamp((u_i + u_j) / sqrt 2, -4, 4),
 *        u_i(t) = clamp(((1 - f) z_i,e + f z_i,e+1) / sqrt((1 - f)^2 + f^2), -4, 4),
 *     e = floor(t / tau), f = t / tau - e, z_i,e one N(0, 1) value per
 *     (seed, UAV slot, epoch) from a hash. u_i is continuous in time and
 *     exactly N(0, 1) at every instant, so S is N(0, sigma^2) (up to the
 *     clamps, which move 6e-5 of its mass). The N(0, 1) values come from
 *     a table of 4097 quantile edges of the normal truncated at +-4,
 *     interpolated linearly at the hashed uniform (a hash, not a
 *     logarithm and a cosine).
 *     Why per UAV: shadowing is the slow part of fading, and what it
 *     models here is what a UAV carries with it: its airframe and
 *     antenna pattern between it and the others, the clutter around where
 *     it flies; the buildings between two UAVs, the part that belongs to
 *     one link, are stage 2's walls. Links that share a UAV are then
 *     correlated (coefficient 1/2), links without one are independent.
 *     Measurements agree that shadowing is not independent across links:
 *     P. Agrawal, N. Patwari, "Correlated link shadow fading in multi-hop
 *     wireless networks", IEEE Trans. Wireless Commun. 8(8), 2009,
 *     measured coefficients up to 0.33 between links, so 1/2 for every
 *     pair of links that share a UAV overstates it. Why a correlation
 *     time: a link that is shadowed now is still shadowed 100 ms later;
 *     drawing it per frame would make it one more independent loss, and
 *     fixing it for the whole run would leave an unlucky UAV deaf while it
 *     moves metres. Why a sum: log-normal terms in dB add (the received
 *     power is a product of the two ends' gains), and it bounds a
 *     sender's reach: in the range test
 *        P_rx >= floor  <=>  max(d^2, 1) <= T_ij = 10^((P_tx - L0 - floor + S_ij) / (5 n))
 *     T_ij = K B_i B_j with K = 10^((P_tx - L0 - floor) / (5 n)) and
 *     B_i = 10^(sigma u_i / (sqrt 2 5 n)) (clamped to S's +-4 sigma), so
 *     the largest B_j of all UAVs (or of one index cell) bounds every
 *     receiver's T_ij before any pair is looked at (stage 1). A per-link
 *     term would need a hash for every pair within
 *     R_c (31 times the disk's pairs at N = 1000 in bench-sim) before it
 *     can dismiss one. tau = 0 draws S per (frame, receiver) from a stream
 *     of its own (RFComms' behaviour), with the R_c search.
 *     Differences from RFComms, on purpose: its BER is erfc(sqrt(gamma))
 *     without the 1/2, its PER uses the byte count as the bit count, and
 *     it passes sigma where a variance is expected (it draws with standard
 *     deviation sqrt(10) = 3.2 dB for its default sigma = 10); the default
 *     here is that 3.2 dB.
 *  4. Gilbert-Elliott (burst = 1), per directed link: a two-state Markov
 *     chain, good G and bad B, stepped once per tick; P(G -> B) = p_gb,
 *     P(B -> G) = p_bg; a frame in state G is lost with loss_good, in B
 *     with loss_bad. Stationary: pi_B = p_gb / (p_gb + p_bg); long-run loss
 *     pi_G loss_good + pi_B loss_bad; with loss_good = 0, loss_bad = 1 a
 *     burst of losses lasts 1 / p_bg frames on average (one frame a tick).
 *     The state is drawn lazily at a link's frames from the k-step
 *     transition since its last one, P(B after k | s) = pi_B + (s - pi_B)
 *     (1 - p_gb - p_bg)^k, so idle links cost nothing; a link's first
 *     frame draws from the stationary law.
 *  5. Airtime (bitrate > 0). A frame lasts 8 len / bitrate seconds. In each
 *     tick a sender's frames go back to back from an offset drawn uniformly
 *     in [0, T - its total airtime] (T the tick; draws in slot order, one
 *     seeded stream), so a tick's schedule is a function of the seed; what
 *     does not fit in the tick is dropped at the sender and counted
 *     (airtime_drop). Every frame a receiver would hear after stages 1-2
 *     occupies it for the frame's time: two that overlap at one receiver
 *     are both lost (collided, ALOHA), and one that overlaps the
 *     receiver's own transmission is lost (half-duplex). csma = 1: a sender
 *     that hears (stages 1-2) a frame in progress when it is about to send
 *     defers to that frame's end (csma_defer); if the deferred frame would
 *     end after the tick, it is not sent (csma_skip). Frames are confined
 *     to their tick, so ticks never collide with each other.
 *  6. Independent loss, duplication, reordering, corruption (the first
 *     stream, in a fixed order).
 */
enum radio_model { RADIO_MODEL_DISK = 0, RADIO_MODEL_PATHLOSS = 1 };

/* Defaults of the path-loss model: Gazebo RFComms (gz-sim
 * src/systems/rf_comms/RFComms.cc: tx_power 27 dBm, l0 40 dB,
 * fading_exponent 2.5, noise_floor -90 dBm, max_range 50 m, sigma see
 * above); sensitivity: -95 dBm, the limit measured for 2.4 GHz Wi-Fi
 * modules on small UAVs ("A study of A2A channel modeling for small
 * UAV-enabled wireless communication"); wall: 12 dB, within the 10-15 dB
 * of a concrete wall at 2.4 GHz (Airespace design notes); shadowing
 * correlation 10 s (a few metres at the urban scenario's 0.25-0.5 m/s). */
#define RADIO_PL_TX_DBM 27.0f
#define RADIO_PL_L0_DB 40.0f
#define RADIO_PL_EXPONENT 2.5f
#define RADIO_PL_SIGMA_DB 3.16f
#define RADIO_PL_NOISE_DBM (-90.0f)
#define RADIO_PL_SENS_DBM (-95.0f)
#define RADIO_PL_MAX_RANGE 50.0f
#define RADIO_PL_WALL_DB 12.0f
#define RADIO_PL_TAU_S 10.0f
#define RADIO_ZTAB 4096

/* A building for occlusion: footprint and height (INFINITY: taller than
 * any flight). kind 0 = axis-aligned rectangle (x0, y0, x1, y1). */
struct radio_building {
    int kind;
    float x0, y0, x1, y1;
    float h;
};

struct radio_cfg {
    float rcomm;
    float loss, dup, reorder, corrupt;
    int reorder_max;
    int delay;
    int enabled;  /* 0: nothing is ever delivered (non-cooperative baseline) */
    /* radio models (all zero: the disk) */
    int model;                 /* enum radio_model */
    int occlusion;             /* 1: buildings block (disk) or attenuate (pathloss) */
    const struct radio_building *bld; /* copied by radio_init */
    int n_bld;
    float tx_dbm, l0_db, exponent, sigma_db, noise_dbm, sens_dbm, max_range, wall_db;
    float tau_s;               /* shadowing correlation time, s; 0: per frame */
    int burst;                 /* 1: Gilbert-Elliott on every directed link */
    float p_gb, p_bg, loss_good, loss_bad;
    double bitrate;            /* bit/s; 0: frames take no time */
    int csma;                  /* 1: carrier sense before each frame */
    int tick_us;               /* tick length (airtime, shadowing time); 0: 100 ms */
};

struct radio;

/* The path-loss fields of c set to the defaults above. */
void radio_pl_defaults(struct radio_cfg *c);
/* PER of a len-byte frame received at p_rx dBm (formula of stage 3, the
 * sensitivity included). */
double radio_pl_per(const struct radio_cfg *c, double p_rx, size_t len);
/* Mean received power at distance d through `walls` walls, no shadowing. */
double radio_pl_rx(const struct radio_cfg *c, double d, int walls);
/* Distance at which a len-byte frame is lost with probability 1/2 with no
 * shadowing and no walls (bisection; at most max_range); *limit_sens gets 1
 * if the sensitivity, not the SNR, sets it, 2 if max_range does. */
double radio_pl_range50(const struct radio_cfg *c, size_t len, int *limit);
/* Candidate range R_c (stage 1). */
double radio_pl_candidate_range(const struct radio_cfg *c);

/* The PER the medium draws with (stage 3 through its tables: ln(1 - BER)
 * interpolated at 0.01 dB steps of SNR, 0 above 20 dB); within 1e-4 of
 * radio_pl_per. r must have been initialised with model = pathloss. */
double radio_pl_per_drawn(const struct radio *r, double p_rx, size_t len);

/* 1 if any model beyond the plain disk is on. */
int radio_models_on(const struct radio *r);
/* One line (no newline) describing the models of r, e.g. the path loss's
 * 50 % range for 32- and 255-byte frames next to rcomm; "" for the disk. */
void radio_describe(const struct radio *r, char *buf, size_t cap);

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

/* Two identities hold whenever no frame waits for radio_flush (with
 * airtime a frame's pairs are decided there), each term counted where its
 * event happens (no term is a difference):
 *   per frame:  sent = heard + unheard
 *   per (frame, receiver in range) pair:
 *     rx_pairs = rx_intact + rx_corrupt + occluded + floor + pl_drop
 *              + burst_lost + lost + collided + halfduplex + unsent + refused
 * A receiver is in range when stage 1 admits it (disk: within rcomm; path
 * loss: received power at or above the floor before walls, shadowing
 * included). A pair's outcome is its first copy's; a duplicate copy is
 * counted apart (duplicated, dup_refused). */
struct radio_stats {
    uint64_t sent;       /* frames offered to radio_send */
    uint64_t heard;      /* frames with a copy queued for at least one receiver */
    uint64_t unheard;    /* frames queued for no receiver */
    uint64_t rx_pairs;   /* (frame, receiver in range) pairs */
    uint64_t rx_intact;  /* pairs whose first copy was queued intact */
    uint64_t rx_corrupt; /* pairs whose first copy was queued with flipped bits */
    uint64_t delivered;  /* deliveries handed out by radio_due (copies included) */
    uint64_t lost;       /* pairs dropped by the independent loss draw (stage 6) */
    uint64_t duplicated; /* duplicate copies queued */
    uint64_t dup_refused; /* duplicate copies not queued: no memory */
    uint64_t reordered;  /* copies queued later than the delay */
    uint64_t corrupted;  /* copies queued with flipped bits (duplicates included) */
    uint64_t pairs;      /* distance checks made by radio_send */
    uint64_t refused;    /* pairs not queued because storage could not grow */
    /* radio models */
    uint64_t occluded;   /* disk: pairs dropped by a building */
    uint64_t floor;      /* path loss: pairs in range put below the floor by walls */
    uint64_t pl_drop;    /* path loss: pairs dropped by the PER draw */
    uint64_t burst_lost; /* pairs dropped by the Gilbert-Elliott loss draw */
    uint64_t collided;   /* pairs lost to an overlapping frame at the receiver */
    uint64_t halfduplex; /* pairs lost because the receiver was sending */
    uint64_t unsent;     /* pairs of frames the sender never put on the air */
    uint64_t csma_defer; /* frames deferred by carrier sense */
    uint64_t csma_skip;  /* frames not sent: deferred past the tick's end */
    uint64_t air_drop;   /* frames not sent: the sender's tick was full */
    uint64_t occl_tests; /* segment-building tests */
    uint64_t walled;     /* path loss: pairs attenuated by at least one wall */
};

struct radio_node { double z0, z1, u, B; };
struct radio_ge { uint32_t key; int32_t tick; uint8_t bad, used; };
struct radio_tx { double t0, t1; uint32_t fi; uint16_t src, len; int32_t rx0, nrx; uint8_t sent; };
struct radio_rx { uint16_t dst; uint8_t lost; float per; uint32_t tx; };
struct radio_rec { double t0, t1; uint32_t rx; uint16_t dst; uint8_t own; };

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
    /* radio models */
    float range;                /* stage 1 range: rcomm, or R_c */
    int ring_n;                 /* index cells are range / ring_n; scans +-ring_n cells */
    uint64_t seed;
    struct vigil_rng rng_pl, rng_ge, rng_air;
    struct radio_building *bld; /* copy of cfg.bld */
    int n_bld;
    float bx0, by0, binv;       /* building grid */
    int bgw, bgh;
    int *bcell_start, *bcell_items;
    uint32_t *bstamp, bstamp_now;
    struct radio_ge *ge;        /* open addressing, key src << 16 | dst, + 1 */
    size_t ge_cap, ge_n;
    struct radio_tx *tx;        /* airtime: frames of the tick being sent */
    size_t ntx, captx;
    struct radio_rx *rx;
    size_t nrx, caprx;
    struct radio_rec *rec;
    size_t caprec;
    uint32_t *heap;
    size_t capheap;
    double *busy;               /* csma: each slot's end of transmission */
    size_t capbusy;
    float *ztab;                /* RADIO_ZTAB + 1 quantile edges of N(0,1) on [-4, 4] */
    double *lbtab;              /* ln(1 - BER) at SNR 0 .. 20 dB, 0.01 dB steps */
    double pl_a;                /* P_tx - L0, dB */
    /* per-UAV shadowing (stage 3): the slots' terms, the cells' maxima */
    struct radio_node *nd;      /* n slots */
    size_t nd_cap;
    int nz_n;                   /* slots whose z0, z1 are drawn for epoch nz_e */
    int64_t nz_e;
    double *cellB;              /* per index cell: the largest B_j in it */
    size_t cellB_cap;
    double nBmax;               /* the largest B_j of all live slots */
    int32_t nd_tick;            /* u, B, cellB are those of nd_tick ... */
    int nd_valid;               /* ... and of the current index */
    double pl_K, pl_Kmin, pl_Kmax, pl_c; /* T = K B_i B_j in [Kmin, Kmax]; B = e^(c u) */
    uint64_t seed_mix;          /* shadowing hash key */
    int32_t sh_tick;            /* tick of the blend weights below */
    int64_t sh_e;
    double sh_w0, sh_w1;
    /* stages 1-3 of the last sender's candidates this tick (its next
     * frames in the tick reuse them: the same positions, the same S) */
    int32_t pc_tick;
    int pc_src, pc_k, pc_valid;
    uint64_t pc_np;
    double *pc_p;
    uint8_t *pc_fl;
    size_t pc_cap, pc_cap2;
    int32_t air_tick;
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

/* Airtime (bitrate > 0): the frames radio_send took at `tick` are placed
 * in time, carrier-sensed, checked for collisions, then scheduled. Call
 * once after the last radio_send of a tick; without airtime it does
 * nothing. Returns 0 or RADIO_ERR_NOMEM. */
int radio_flush(struct radio *r, int32_t tick);

/* Stage 2 on its own: the number of walls the 3-D segment a-b crosses, 1
 * or 2 per building it passes through below the roof, or 0 if no
 * building occludes it. A query: no counter, no draw (occl_tests apart). */
int radio_walls(struct radio *r, const float *a, const float *b);

/* Deliveries due at `tick`, in a deterministic order; for each one call
 * radio_payload to get the (possibly corrupted) bytes. Valid until the next
 * radio_send or radio_due. */
size_t radio_due(struct radio *r, int32_t tick, const struct radio_delivery **out);
const uint8_t *radio_payload(struct radio *r, const struct radio_delivery *d,
                             size_t *len, int *src);

/* Forget what was delivered at `tick` (call after consuming radio_due). */
void radio_done(struct radio *r, int32_t tick);

/* The first tick in from .. to (from > the last tick sent) with a
 * delivery already scheduled, or -1 if none. A query. */
int32_t radio_next_due(const struct radio *r, int32_t from, int32_t to);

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
