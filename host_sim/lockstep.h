/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/lockstep.h - the lockstep protocol between the world
 * (vigil-sim --distributed, world_lcm.c) and its vigil-node processes.
 *
 * Two LCM instances, so no process hears traffic it does not need: "down"
 * (the --lcm URL) world -> nodes: VIGIL_RX_<id> (frame_t, one per
 * delivery) then VIGIL_CLOCK (clock_t: active slots, poses, frames to
 * expect, detections, speed / leave commands, boot counts, the seed and
 * the scenario file's hash); "up" (the same URL with port + 1,
 * sim_up_url) nodes -> world: VIGIL_DONE (done_t: setpoint, state, up to
 * 4 of its frames inline, the frame count), VIGIL_TX (frame_t, the 5th
 * frame of a tick and later, dst = index in the tick) and VIGIL_HELLO (a
 * node process started). The world waits for every active node's DONE
 * and frames before the radio gates the tick's frames, so a distributed
 * run computes exactly what the in-process run computes, and logs frames
 * in slot order.
 *
 * Every message carries the run's id (and, with --control-key, a tag);
 * which ones are taken is decided by the rules of control.h, described
 * with the threat model in docs/design/distributed.md.
 *
 * A node that has not answered WORLD_NODE_WAIT_MS after a clock is lost:
 * that UAV fails silently at that tick (a disturbance, reported as lost in
 * the summary) and the run goes on. A node process started later says
 * hello and rejoins at the next tick with a fresh agent (boot count + 1).
 * A node that hears no clock for NODE_WORLD_GONE_S (vigil_node.c) exits 1
 * with a message: the world has gone.
 */
#ifndef HOST_SIM_LOCKSTEP_H
#define HOST_SIM_LOCKSTEP_H

#include <stddef.h>
#include <stdint.h>

#define WORLD_NODE_WAIT_MS 4000   /* a node silent this long after a clock is lost */
#define WORLD_HELLO_WAIT_MS 10000 /* every node must say hello before tick 0 */

/* The "up" URL (nodes -> world) for a --lcm URL: the same with port + 1
 * (7668 when none is given). Returns 0 or -1. */
int sim_up_url(const char *url, char *out, size_t cap);
/* FNV-1a 64 of a file's bytes (the scenario both sides loaded); 0 on error. */
int64_t sim_file_hash(const char *path);

#endif
