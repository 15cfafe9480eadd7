/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/grid.h - real-time search coverage of a grid graph (Nattero,
 * Recchiuto, Sgorbissa, Wanderlingh): each UAV picks its next cell from
 * counters it shares with its team until every free cell has been visited
 * D times, then flies home. Choosers: Node Count, LRTA*, Edge Counting,
 * PatrolGRAPH*, Random Walk, and two choosers beyond the paper (frontier,
 * partition).
 *
 * Grid: W x H cells, row-major index c = y * W + x, row 0 on top, edges
 * listed per cell in the order N, E, S, W. Counters are grow-only and fuse
 * by element-wise maximum, so lost, repeated or reordered GRID and INTENT
 * payloads (little-endian, no floats) never corrupt a copy; decoders
 * validate everything and change nothing on failure.
 *
 * Storage: struct vigil_grid and struct vigil_grid_ws are caller-owned,
 * sized by VIGIL_GRID_MAX_W/H and VIGIL_GRID_MAX_UAVS (config.h);
 * `make size` and `make grid-sizeof` print their sizes.
 *
 * Method (the algorithms reconstructed, the frontier chooser, fusion, the
 * payload layouts): docs/design/grid.md.
 */
#ifndef VIGIL_GRID_H
#define VIGIL_GRID_H

#include <stddef.h>
#include <stdint.h>
#include <stdbool.h>
#include "vigil/config.h"
#include "vigil/port.h"
#include "vigil/rng.h"
#include "vigil/wire.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Cell indices are u16 and BFS distances share them with two sentinels
 * (0xFFFE blocked, 0xFFFF unseen), so cells must stay below 0xFFFE; config.h
 * keeps W and H within 255, which guarantees it (255 x 255 = 65025). */
#if VIGIL_GRID_MAX_W * VIGIL_GRID_MAX_H > 65533
#error "VIGIL_GRID_MAX_W * VIGIL_GRID_MAX_H must be at most 65533 (u16 cell indices)"
#endif

#define VIGIL_GRID_NONE 0xFFFFu /* "no cell" */
/* Largest visit count a copy holds: counts saturate there (grid.md,
 * "Storage"). The compact layout holds D <= VIGIL_GRID_U_MAX only. */
#if VIGIL_GRID_COMPACT
#define VIGIL_GRID_U_MAX 255u
#else
#define VIGIL_GRID_U_MAX 0xFFFFu
#endif
#define VIGIL_GRID_P_ONE 32768u /* p_ij fixed point: 32768 = 1.0 */
/* Payload header, common to GRID and INTENT (docs/design/grid.md): the
 * sender's VIGIL_BUILD_ID (u32) at byte 0, then alg, W, H, grid id. */
#define VIGIL_GRID_AT_BUILD 0u
#define VIGIL_GRID_AT_ALG 4u
#define VIGIL_GRID_AT_W 5u
#define VIGIL_GRID_AT_H 6u
#define VIGIL_GRID_AT_ID 7u
#define VIGIL_GRID_HDR 8u
#define VIGIL_GRID_INTENT_LEN (VIGIL_GRID_HDR + 16u)
#define VIGIL_GRID_CHUNK_HDR (VIGIL_GRID_HDR + 3u)

enum vigil_grid_alg {
    VIGIL_GRID_NC = 0,       /* Node Count, Alg. 2 */
    VIGIL_GRID_LRTA = 1,     /* LRTA*, Alg. 3 */
    VIGIL_GRID_EC = 2,       /* Edge Counting, Alg. 4 */
    VIGIL_GRID_PG = 3,       /* PatrolGRAPH*, Alg. 5 */
    VIGIL_GRID_RW = 4,       /* Random Walk */
    VIGIL_GRID_FRONTIER = 5, /* beyond the paper (grid.md) */
    VIGIL_GRID_PART = 6,     /* partition by nearest UAV, beyond the paper */
    VIGIL_GRID_ALG_COUNT = 7
};

enum vigil_grid_phase {
    VIGIL_GRID_SEARCH = 0, /* while min u < D */
    VIGIL_GRID_HOME = 1,   /* flying back to the start */
    VIGIL_GRID_DONE = 2    /* at the start, finished */
};

/* Directions, the per-vertex edge order. */
enum { VIGIL_GRID_N = 0, VIGIL_GRID_E = 1, VIGIL_GRID_S = 2, VIGIL_GRID_W = 3 };

struct vigil_grid_config {
    uint16_t w, h;          /* cells, 1..VIGIL_GRID_MAX_W / _H */
    const uint8_t *blocked; /* w*h bytes row-major, nonzero = blocked; NULL = none.
                               Read during init only. */
    uint16_t start;         /* start cell index, not blocked */
    uint16_t d;             /* visits required per cell, 1..VIGIL_GRID_MAX_D */
    uint8_t alg;            /* enum vigil_grid_alg */
    uint8_t id;             /* this UAV, 0..VIGIL_GRID_MAX_UAVS-1 */
    uint64_t seed;          /* team seed, the same in every UAV of a team:
                               tie-break stream (seed, id), EC edge order */
    const uint16_t *p;      /* PatrolGRAPH* only: 4*w*h entries, p_ij of cell c
                               towards dir k at [4c + k], VIGIL_GRID_P_ONE = 1;
                               0 for closed directions, each open cell's sum
                               within 4 of VIGIL_GRID_P_ONE. NULL = uniform.
                               Must stay valid while the state is used. */
};

/* A grid state: one UAV's copy of the counters plus its own position.
 * Internal; read through the functions below. */
struct vigil_grid {
    uint16_t w, h, ncells, nfree;
    uint16_t start, d, cur, target;
    uint16_t nunder;        /* open cells with u < d in this copy */
    uint16_t hd_max;        /* largest BFS distance from the start */
    uint16_t sync_next;     /* next chunk to send (round-robin) */
    uint8_t alg, id, phase, last_dir;
    uint8_t target_held;    /* PART: target taken although a teammate claims it */
    uint16_t last_from;
    uint32_t moves;         /* search moves (edges) of this UAV */
    uint32_t home_moves;    /* moves of the trip home */
    uint32_t team_key;      /* from the team seed: EC's per-vertex edge order */
    const uint16_t *p;
    struct vigil_rng rng;
    uint32_t peer_step[VIGIL_GRID_MAX_UAVS]; /* 0 = never heard */
    uint16_t peer_cell[VIGIL_GRID_MAX_UAVS];
    uint16_t peer_target[VIGIL_GRID_MAX_UAVS];
    uint8_t peer_phase[VIGIL_GRID_MAX_UAVS];
    uint8_t blocked[(VIGIL_GRID_MAX_CELLS + 7) / 8];
#if VIGIL_GRID_COMPACT
    uint8_t u[VIGIL_GRID_MAX_CELLS];     /* saturating at VIGIL_GRID_U_MAX */
    uint16_t aux[VIGIL_GRID_MAX_CELLS];  /* LRTA*: u*; the others: BFS
                                            distance from the start */
#else
    uint16_t u[VIGIL_GRID_MAX_CELLS];
    uint16_t hd[VIGIL_GRID_MAX_CELLS];   /* BFS distance from the start */
    uint16_t x[VIGIL_GRID_MAX_CELLS][4]; /* LRTA*: x[c][0] = u*; EC: x[c][0] =
                                            sw; PG*: x[c][k] = k(a_c,k) */
#endif
};

/* Caller-owned scratch for the BFS; contents are meaningless between calls.
 * The compact layout keeps a BFS layer modulo 3 (2 bits a cell, 3 = not
 * reached): neighbours lie at most one layer apart, which is all a walk
 * down the layers needs; searches count the layers themselves. */
struct vigil_grid_ws {
    uint16_t queue[VIGIL_GRID_MAX_CELLS];
#if VIGIL_GRID_COMPACT
    uint8_t lay[(VIGIL_GRID_MAX_CELLS + 3) / 4];
#else
    uint16_t dist[VIGIL_GRID_MAX_CELLS];
#endif
    uint8_t mine[(VIGIL_GRID_MAX_CELLS + 7) / 8];  /* PART: cells we own */
    uint8_t claim[(VIGIL_GRID_MAX_CELLS + 7) / 8]; /* PART: teammates' targets */
};

/* Initialise g from cfg: checks ranges, that every free cell is reachable
 * from start (4-connected) and the p table; u(start) = 1. Returns 0, or
 * VIGIL_ERR_INVAL / _RANGE / _LIMIT / _INFEASIBLE (disconnected) leaving g
 * untouched. ws is scratch. In the compact layout (VIGIL_GRID_COMPACT)
 * Edge Counting, PatrolGRAPH* and the frontier chooser, and D above
 * VIGIL_GRID_U_MAX, are VIGIL_ERR_LIMIT: their counters need the full
 * layout. */
VIGIL_CHECK int vigil_grid_init(struct vigil_grid *g,
                                const struct vigil_grid_config *cfg,
                                struct vigil_grid_ws *ws);

/* One step of Algorithm 1 (or of the trip home). On success *next is the
 * cell to fly to, already committed (u raised, counters updated, INTENT
 * ready), and g's current cell becomes *next. Returns 0 = a move, 1 = done
 * (at the start, *next = start), negative on error (VIGIL_ERR_INFEASIBLE:
 * the current cell has no edge). */
VIGIL_CHECK int vigil_grid_next(struct vigil_grid *g, struct vigil_grid_ws *ws,
                                uint16_t *next);

/* Accessors. */
int vigil_grid_phase(const struct vigil_grid *g);
uint16_t vigil_grid_cell(const struct vigil_grid *g);        /* current cell */
uint32_t vigil_grid_moves(const struct vigil_grid *g);       /* search moves */
uint32_t vigil_grid_home_moves(const struct vigil_grid *g);  /* trip home */
uint16_t vigil_grid_visits(const struct vigil_grid *g, uint16_t cell); /* u */
uint16_t vigil_grid_counter(const struct vigil_grid *g, uint16_t cell, int k);
uint16_t vigil_grid_under(const struct vigil_grid *g); /* cells with u < D */
uint16_t vigil_grid_target(const struct vigil_grid *g); /* FRONTIER claim */
bool vigil_grid_is_free(const struct vigil_grid *g, uint16_t cell);
/* Neighbour of cell towards dir, or VIGIL_GRID_NONE (edge, blocked). */
uint16_t vigil_grid_neighbor(const struct vigil_grid *g, uint16_t cell, int dir);

/* BFS distance in edges between two free cells (>= 0), VIGIL_ERR_RANGE if
 * either is not a free cell, VIGIL_ERR_INFEASIBLE if no path joins them.
 * ws is scratch. */
VIGIL_CHECK int vigil_grid_distance(const struct vigil_grid *g, struct vigil_grid_ws *ws,
                        uint16_t from, uint16_t to);

/* Join (element-wise max, teammate table by step) of src into dst, the
 * same operation decoders apply. Both must share W, H, blocked cells and
 * algorithm; returns 0, or VIGIL_ERR_INVAL leaving dst untouched. */
VIGIL_CHECK int vigil_grid_join(struct vigil_grid *dst,
                                const struct vigil_grid *src);

/* True if the counters (u and the extra ones) of a and b are equal. */
bool vigil_grid_same_counters(const struct vigil_grid *a,
                              const struct vigil_grid *b);

/* ---- payloads ---- */

/* Chunks needed to carry all counters with cap = VIGIL_GRID_PAYLOAD_MAX. */
uint16_t vigil_grid_chunk_count(const struct vigil_grid *g);

/* Encode chunk `index` (0 .. chunk_count - 1) into buf (cap bytes). Returns
 * the length written, or VIGIL_ERR_RANGE (index) / VIGIL_ERR_NOSPC. */
VIGIL_CHECK int vigil_grid_chunk_encode(const struct vigil_grid *g,
                                        uint16_t index, uint8_t *buf,
                                        size_t cap);

/* Index of the next chunk to send, advancing the round-robin pointer. */
uint16_t vigil_grid_sync_next(struct vigil_grid *g);

/* Validate a received GRID payload and merge it. Returns the number of
 * counters it raised (>= 0), or VIGIL_ERR_LENGTH / _MISMATCH (another
 * VIGIL_BUILD_ID, checked right after the header length) / _KIND (other
 * algorithm or grid shape) / _ID / _RANGE, leaving g untouched. */
VIGIL_CHECK int vigil_grid_chunk_decode(struct vigil_grid *g,
                                        const uint8_t *buf, size_t len);

/* Encode the INTENT of g's last decision (VIGIL_GRID_INTENT_LEN bytes).
 * Returns the length, or VIGIL_ERR_NOSPC. */
VIGIL_CHECK int vigil_grid_intent_encode(const struct vigil_grid *g,
                                         uint8_t *buf, size_t cap);

/* Validate and merge a teammate's INTENT. Returns 0 or a negative code as
 * for chunks, leaving g untouched on failure. A UAV's own intents (same id)
 * are accepted and are no-ops. */
VIGIL_CHECK int vigil_grid_intent_decode(struct vigil_grid *g,
                                         const uint8_t *buf, size_t len);

/* The decoders above with a merge credit: the visit counts u a frame may
 * raise, in visits summed over its cells. A received u above ours is cut
 * to what *credit leaves (each cut counted in *clipped) and *credit is
 * reduced by the raise applied; credit == NULL: unbounded, as the
 * decoders. The extra counters (u*, sw, k) only steer the choice and are
 * not charged. Validation, return values and "untouched on failure" as
 * the decoders, but intent_merge returns 1 if it raised u, else 0. */
VIGIL_CHECK int vigil_grid_chunk_merge(struct vigil_grid *g, const uint8_t *buf,
                                       size_t len, uint32_t *credit,
                                       uint32_t *clipped);
VIGIL_CHECK int vigil_grid_intent_merge(struct vigil_grid *g, const uint8_t *buf,
                                        size_t len, uint32_t *credit,
                                        uint32_t *clipped);

/* UAVs this copy knows of: itself and every teammate heard from. */
unsigned vigil_grid_team(const struct vigil_grid *g);

#if VIGIL_GRID_PAYLOAD_MAX > VIGIL_WIRE_PAYLOAD_MAX
#error "VIGIL_GRID_PAYLOAD_MAX must fit one frame (<= VIGIL_FRAME_MAX - 22): lower it or raise VIGIL_FRAME_MAX"
#endif

#ifdef __cplusplus
}
#endif

#endif
