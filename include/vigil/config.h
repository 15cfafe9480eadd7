/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/config.h - compile-time limits of the core.
 *
 * Every state struct of the core has a size fixed by these limits, so a
 * flight firmware can place it in .bss and know its RAM at link time. Each
 * limit can be overridden with -DVIGIL_... (or a header included before any
 * vigil header); the static asserts at the bottom reject impossible values
 * at compile time rather than at run time.
 */
#ifndef VIGIL_CONFIG_H
#define VIGIL_CONFIG_H

#include "vigil/port.h"

/* An installed library pins the limits it was built with: the flags of its
 * package (pkg-config, CMake) define VIGIL_INSTALLED, and a consumer that
 * sets another value of a limit stops here with an #error naming it. */
#ifdef VIGIL_INSTALLED
#include "vigil/limits_installed.h"
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ---- vehicles ------------------------------------------------------------ */

/* Largest max speed a UAV may have or announce (m/s); also bounds the sums
 * of speeds in the coordination variables (count x this). */
#ifndef VIGIL_SPEED_MAX
#define VIGIL_SPEED_MAX 100.0f
#endif

/* Largest team: robots a UAV may count on its two sides plus itself
 * (coordination variables n_l + n_r + 1). */
#ifndef VIGIL_TEAM_MAX
#define VIGIL_TEAM_MAX 16384
#endif

/* ---- radio frames (wire) ------------------------------------------------ */

/* Largest frame on the radio, header and trailer included (bytes). 255 lets
 * the length fit one byte and matches common sub-GHz / 802.15.4-class links;
 * state larger than one frame is sent in chunks. */
#ifndef VIGIL_FRAME_MAX
#define VIGIL_FRAME_MAX 255
#endif

/* Number of distinct senders whose sequence numbers the replay filter
 * remembers. When full, the least recently heard sender is forgotten. */
#ifndef VIGIL_REPLAY_PEERS
#define VIGIL_REPLAY_PEERS 16
#endif

/* Width of the per-sender replay window (sequence numbers, <= 32). */
#ifndef VIGIL_REPLAY_WINDOW
#define VIGIL_REPLAY_WINDOW 32
#endif

/* ---- information vector (info) ----------------------------------------- */

/* Elements of the information vector (Acevedo et al., "info_i"), one byte each. */
#ifndef VIGIL_INFO_LEN
#define VIGIL_INFO_LEN 32
#endif

/* Entries in the bounded event table (event id, where, when, by whom).
 * When it is full, heard sightings are refused (counted) and own ones take
 * the place of the heard entry that came last (see info.h). */
#ifndef VIGIL_EVENT_MAX
#define VIGIL_EVENT_MAX 8
#endif

/* Elements of the information vector one INFO frame may raise. More
 * raises in one frame are deferred to the sender's next pass over the
 * vector (counted as refused): a single forged frame cannot set the whole
 * vector, and an honest one still gets through in a few passes. */
#ifndef VIGIL_INFO_RAISE_MAX
#define VIGIL_INFO_RAISE_MAX 4
#endif

/* Largest INFO chunk: elements of the vector and events per frame. With
 * the defaults one chunk carries the whole vector and half the table
 * (99 bytes of payload); info.h asserts that a chunk fits one frame. */
#ifndef VIGIL_INFO_CHUNK_BYTES
#define VIGIL_INFO_CHUNK_BYTES 64
#endif
#ifndef VIGIL_INFO_CHUNK_EVENTS
#define VIGIL_INFO_CHUNK_EVENTS 4
#endif
#if VIGIL_INFO_CHUNK_BYTES < 1 || VIGIL_INFO_CHUNK_BYTES > 255
#error "VIGIL_INFO_CHUNK_BYTES must be in [1, 255]"
#endif
#if VIGIL_INFO_CHUNK_EVENTS < 1 || VIGIL_INFO_CHUNK_EVENTS > 14
#error "VIGIL_INFO_CHUNK_EVENTS must be in [1, 14]"
#endif

/* ---- path (patrol, plan) ------------------------------------------------- */

/* Vertices of the closed path the team patrols (polyline, metres). */
#ifndef VIGIL_PATH_MAX_PTS
#define VIGIL_PATH_MAX_PTS 512
#endif

/* ---- coverage planner (plan) ------------------------------------------- */

/* Methods a build carries behind vigil_plan(): 1 (the default) carries
 * paper and merged, resp. sweep; 0 leaves that code out of an image linked
 * with --gc-sections, and vigil_plan() refuses the method
 * (VIGIL_ERR_RANGE). make size links the planner each way. */
#ifndef VIGIL_PLAN_WITH_RECT
#define VIGIL_PLAN_WITH_RECT 1
#endif
#ifndef VIGIL_PLAN_WITH_SWEEP
#define VIGIL_PLAN_WITH_SWEEP 1
#endif
#if (VIGIL_PLAN_WITH_RECT != 0 && VIGIL_PLAN_WITH_RECT != 1) || \
    (VIGIL_PLAN_WITH_SWEEP != 0 && VIGIL_PLAN_WITH_SWEEP != 1)
#error "VIGIL_PLAN_WITH_RECT and VIGIL_PLAN_WITH_SWEEP must be 0 or 1"
#endif

/* Rectangular obstacles accepted by the planner. */
#ifndef VIGIL_PLAN_MAX_OBST
#define VIGIL_PLAN_MAX_OBST 16
#endif

/* Obstacle-free rectangles (cells) of the decomposition. */
#ifndef VIGIL_PLAN_MAX_CELLS
#define VIGIL_PLAN_MAX_CELLS 96
#endif

/* Geometric tolerance of the planner, in millionths of the area's larger
 * side (10 = 0.4 mm on a 40 m block): walls are touchable, not crossable. */
#ifndef VIGIL_PLAN_TOL_PPM
#define VIGIL_PLAN_TOL_PPM 10
#endif

/* Free strips thinner than this (millionths of the larger side) are gaps,
 * not cells. (Obstacles thinner than twice the tolerance are thickened to
 * four times it, see vigil/plan.h.) */
#ifndef VIGIL_PLAN_GAP_PPM
#define VIGIL_PLAN_GAP_PPM 100
#endif

/* Largest area side and coverage radius c(z) the planner accepts, in km
 * (1000 = 1000 km). Larger inputs are refused (VIGIL_ERR_RANGE): areas,
 * squared distances and lane counts then stay far from float overflow. */
#ifndef VIGIL_PLAN_MAX_KM
#define VIGIL_PLAN_MAX_KM 1000
#endif

#if VIGIL_PLAN_MAX_KM < 1 || VIGIL_PLAN_MAX_KM > 1000000
#error "VIGIL_PLAN_MAX_KM must be in [1, 1000000]"
#endif
#if VIGIL_PLAN_TOL_PPM < 1 || VIGIL_PLAN_TOL_PPM > 1000
#error "VIGIL_PLAN_TOL_PPM must be in [1, 1000]"
#endif
#if VIGIL_PLAN_GAP_PPM < 2 * VIGIL_PLAN_TOL_PPM || VIGIL_PLAN_GAP_PPM > 10000
#error "VIGIL_PLAN_GAP_PPM must be in [2 * VIGIL_PLAN_TOL_PPM, 10000]"
#endif

/* ---- polygon coverage planner (poly) ------------------------------------ */

/* Vertices of one polygon (the area or one obstacle) the polygon planner
 * accepts. */
#ifndef VIGIL_POLY_MAX_VERTS
#define VIGIL_POLY_MAX_VERTS 32
#endif

/* Obstacle polygons the polygon planner accepts. */
#ifndef VIGIL_POLY_MAX_OBST
#define VIGIL_POLY_MAX_OBST 16
#endif

/* Vertices of all polygons together (area plus obstacles); sizes the
 * planner's copies of the input and its per-lane scratch. */
#ifndef VIGIL_POLY_MAX_TOTAL
#define VIGIL_POLY_MAX_TOTAL 160
#endif

/* Vertices of a polygon plan (closing one included); at most
 * VIGIL_PATH_MAX_PTS, since the plan is returned as a struct vigil_path. */
#ifndef VIGIL_POLY_MAX_PTS
#define VIGIL_POLY_MAX_PTS VIGIL_PATH_MAX_PTS
#endif

/* Lane pieces (one lane line clipped to the open space) of one sweep. */
#ifndef VIGIL_POLY_MAX_LANES
#define VIGIL_POLY_MAX_LANES 384
#endif

/* Corner nodes of the routing graph (vertices where the open space bulges:
 * convex corners of obstacles, reflex corners of the area). */
#ifndef VIGIL_POLY_MAX_NODES
#define VIGIL_POLY_MAX_NODES 96
#endif

/* Sweep directions tried: the distinct edge directions of the polygons
 * plus VIGIL_POLY_FIXED_ANGLES evenly spaced ones, at most this many in
 * all (directions past it are counted in the stats, not tried). */
#ifndef VIGIL_POLY_MAX_ANGLES
#define VIGIL_POLY_MAX_ANGLES 48
#endif
#ifndef VIGIL_POLY_FIXED_ANGLES
#define VIGIL_POLY_FIXED_ANGLES 8
#endif

#if VIGIL_POLY_MAX_VERTS < 3 || VIGIL_POLY_MAX_VERTS > 255
#error "VIGIL_POLY_MAX_VERTS must be in [3, 255]"
#endif
#if VIGIL_POLY_MAX_OBST < 0 || VIGIL_POLY_MAX_OBST > 255
#error "VIGIL_POLY_MAX_OBST must be in [0, 255]"
#endif
#if VIGIL_POLY_MAX_TOTAL < VIGIL_POLY_MAX_VERTS || VIGIL_POLY_MAX_TOTAL > 4096
#error "VIGIL_POLY_MAX_TOTAL must be in [VIGIL_POLY_MAX_VERTS, 4096]"
#endif
#if VIGIL_POLY_MAX_PTS < 8 || VIGIL_POLY_MAX_PTS > VIGIL_PATH_MAX_PTS
#error "VIGIL_POLY_MAX_PTS must be in [8, VIGIL_PATH_MAX_PTS]"
#endif
#if VIGIL_POLY_MAX_LANES < 1 || VIGIL_POLY_MAX_LANES > 65000
#error "VIGIL_POLY_MAX_LANES must be in [1, 65000]"
#endif
#if VIGIL_POLY_MAX_NODES < 1 || VIGIL_POLY_MAX_NODES > 1024
#error "VIGIL_POLY_MAX_NODES must be in [1, 1024]"
#endif
#if VIGIL_POLY_FIXED_ANGLES < 1 || VIGIL_POLY_FIXED_ANGLES > VIGIL_POLY_MAX_ANGLES
#error "VIGIL_POLY_FIXED_ANGLES must be in [1, VIGIL_POLY_MAX_ANGLES]"
#endif
#if VIGIL_POLY_MAX_ANGLES > 360
#error "VIGIL_POLY_MAX_ANGLES must be in [VIGIL_POLY_FIXED_ANGLES, 360]"
#endif

/* ---- grid search (grid) -------------------------------------------------- */

/* Largest grid, in cells along x and y, each 2..255: GRID and INTENT
 * payloads carry W and H in one byte each, and cell indices are u16 with
 * 0xFFFE and 0xFFFF reserved, which 255 x 255 = 65025 cells leaves free.
 * RAM grows with W x H (grid.h gives the formula): about 12.6 KB at 32 x 32,
 * 780 KB at 255 x 255, plus a workspace of 4 bytes per cell. Raise both
 * with -DVIGIL_GRID_MAX_W=.. -DVIGIL_GRID_MAX_H=.. on every file that
 * includes a vigil header (make EXTRA_CFLAGS="..." does that). */
#ifndef VIGIL_GRID_MAX_W
#define VIGIL_GRID_MAX_W 32
#endif
#ifndef VIGIL_GRID_MAX_H
#define VIGIL_GRID_MAX_H 32
#endif
#define VIGIL_GRID_MAX_CELLS (VIGIL_GRID_MAX_W * VIGIL_GRID_MAX_H)

/* UAV ids a grid state knows about (0 .. VIGIL_GRID_MAX_UAVS - 1): each copy
 * keeps the last announced cell and claimed target of every teammate. */
#ifndef VIGIL_GRID_MAX_UAVS
#define VIGIL_GRID_MAX_UAVS 16
#endif

/* Grid state layout. 0: the full layout, every chooser, u and the extra
 * counters in 16 bits (about 12 bytes a cell plus a 4.25-byte workspace).
 * 1: the compact layout for Node Count, LRTA*, Random Walk and the
 * partition chooser: u in 8 bits saturating at 255, one 16-bit word a cell
 * (LRTA* u*, else the distance from the start), the BFS layers in 2 bits
 * (3.1 bytes a cell plus a 2.5-byte workspace: 64 x 64 in 24 KiB). Edge
 * Counting, PatrolGRAPH* and the frontier chooser are refused there
 * (docs/design/grid.md, "Storage"). Both lay out GRID and INTENT payloads
 * alike. */
#ifndef VIGIL_GRID_COMPACT
#define VIGIL_GRID_COMPACT 0
#endif

/* Largest D (visits required per cell) a grid config may ask for. */
#ifndef VIGIL_GRID_MAX_D
#define VIGIL_GRID_MAX_D 1000
#endif

/* Largest GRID / INTENT payload (bytes) the grid module writes or accepts;
 * it sits inside one wire frame next to a ~30-byte envelope. */
#ifndef VIGIL_GRID_PAYLOAD_MAX
#define VIGIL_GRID_PAYLOAD_MAX 200
#endif

/* ---- agent ---------------------------------------------------------------- */

/* 1: the agent also runs grid-search missions; 0: patrol only, which leaves
 * the grid glue out of flash and the grid state out of struct vigil_agent
 * (a patrol-only firmware's RAM and flash; see `make size`). */
#ifndef VIGIL_AGENT_GRID
#define VIGIL_AGENT_GRID 1
#endif

/* 1: a UAV configured with VIGIL_CAP_RESPOND leaves the patrol to reach,
 * dwell at and resolve the events the team sees (agent.h); 0:
 * detect and relay only (the life cycle of events is fused and relayed in
 * every build), which keeps the responder code out of a patrol-only
 * firmware's flash (`make size` prints both). */
#ifndef VIGIL_AGENT_RESPOND
#define VIGIL_AGENT_RESPOND 1
#endif

/* Default claim lease (ms), when vigil_agent_cfg.lease_ms is 0: a
 * responder treats another's claim as abandoned once the claim has neither
 * moved forward nor been sent by its holder for this long, and may take
 * it over (agent.h). It must exceed the longest response (flight along
 * the path, dwell) plus the time the resolution needs to come back
 * (eq. 18 bound), or a live claim may be taken over and flown twice. */
#ifndef VIGIL_CLAIM_LEASE_MS
#define VIGIL_CLAIM_LEASE_MS 1800000
#endif

/* ---- checks ------------------------------------------------------------- */

/* Integer limits are checked by the preprocessor, so an out-of-range value
 * stops the build with "#error VIGIL_X must be in [lo, hi]" naming the limit
 * (override them with plain integer constants: -DVIGIL_GRID_MAX_W=64). The
 * speed limit is a float, which the preprocessor cannot compare: out of
 * range, the compiler reports that the size of the array named
 * VIGIL_SPEED_MAX_must_be_in_1_to_1000_m_s is negative. */
typedef char VIGIL_SPEED_MAX_must_be_in_1_to_1000_m_s
    [((int)VIGIL_SPEED_MAX >= 1 && (int)VIGIL_SPEED_MAX <= 1000) ? 1 : -1];
#if VIGIL_TEAM_MAX < 2 || VIGIL_TEAM_MAX > 65535
#error "VIGIL_TEAM_MAX must be in [2, 65535]"
#endif
#if VIGIL_FRAME_MAX < 64 || VIGIL_FRAME_MAX > 255
#error "VIGIL_FRAME_MAX must be in [64, 255]"
#endif
#if VIGIL_REPLAY_PEERS < 1 || VIGIL_REPLAY_PEERS > 1024
#error "VIGIL_REPLAY_PEERS must be in [1, 1024]"
#endif
#if VIGIL_REPLAY_WINDOW < 1 || VIGIL_REPLAY_WINDOW > 32
#error "VIGIL_REPLAY_WINDOW must be in [1, 32]"
#endif
#if VIGIL_INFO_LEN < 1 || VIGIL_INFO_LEN > 255
#error "VIGIL_INFO_LEN must be in [1, 255]"
#endif
#if VIGIL_EVENT_MAX < 1 || VIGIL_EVENT_MAX > 255
#error "VIGIL_EVENT_MAX must be in [1, 255]"
#endif
#if VIGIL_INFO_RAISE_MAX < 1 || VIGIL_INFO_RAISE_MAX > 255
#error "VIGIL_INFO_RAISE_MAX must be in [1, 255]"
#endif
#if VIGIL_PATH_MAX_PTS < 4 || VIGIL_PATH_MAX_PTS > 65535
#error "VIGIL_PATH_MAX_PTS must be in [4, 65535]"
#endif
#if VIGIL_PLAN_MAX_OBST < 1 || VIGIL_PLAN_MAX_OBST > 255
#error "VIGIL_PLAN_MAX_OBST must be in [1, 255]"
#endif
#if VIGIL_PLAN_MAX_CELLS < 1 || VIGIL_PLAN_MAX_CELLS > 4096
#error "VIGIL_PLAN_MAX_CELLS must be in [1, 4096]"
#endif
#if VIGIL_GRID_MAX_W < 2 || VIGIL_GRID_MAX_W > 255
#error "VIGIL_GRID_MAX_W must be in [2, 255]"
#endif
#if VIGIL_GRID_MAX_H < 2 || VIGIL_GRID_MAX_H > 255
#error "VIGIL_GRID_MAX_H must be in [2, 255]"
#endif
#if VIGIL_GRID_MAX_UAVS < 1 || VIGIL_GRID_MAX_UAVS > 255
#error "VIGIL_GRID_MAX_UAVS must be in [1, 255]"
#endif
#if VIGIL_GRID_COMPACT != 0 && VIGIL_GRID_COMPACT != 1
#error "VIGIL_GRID_COMPACT must be 0 or 1"
#endif
#if VIGIL_GRID_MAX_D < 1 || VIGIL_GRID_MAX_D > 10000
#error "VIGIL_GRID_MAX_D must be in [1, 10000]"
#endif
#if VIGIL_GRID_PAYLOAD_MAX < 32 || VIGIL_GRID_PAYLOAD_MAX > VIGIL_FRAME_MAX
#error "VIGIL_GRID_PAYLOAD_MAX must be in [32, VIGIL_FRAME_MAX]"
#endif
#if VIGIL_AGENT_GRID != 0 && VIGIL_AGENT_GRID != 1
#error "VIGIL_AGENT_GRID must be 0 or 1"
#endif
#if VIGIL_AGENT_RESPOND != 0 && VIGIL_AGENT_RESPOND != 1
#error "VIGIL_AGENT_RESPOND must be 0 or 1"
#endif
#if VIGIL_CLAIM_LEASE_MS < 1000 || VIGIL_CLAIM_LEASE_MS > 86400000
#error "VIGIL_CLAIM_LEASE_MS must be in [1000, 86400000]"
#endif

#ifdef __cplusplus
}
#endif

#endif
