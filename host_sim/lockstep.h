/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/lockstep.h - the lockstep protocol between the world
 * (vigil-sim --distributed, world_lcm.c) and its vigil-node processes.
 *
 * A vigil-node process hosts a shard: one or more UAVs, one nonce. The
 * world grants ticks in windows (K ticks a clock, world_window.c; K = 1 is
 * a clock a tick). Two LCM instances, so no process hears traffic it does
 * not need: "down" (the --lcm URL) world -> nodes: VIGIL_RX_<nonce> (rx_t:
 * the frames the radio delivers to one shard's UAVs at the window's first
 * tick) then VIGIL_CLOCK (clock_t: the window, a block per shard with, per
 * UAV, whether to step it, its pose, detection, speed / leave commands and
 * boot count; the seed and the scenario file's hash); "up" (the same URL
 * with port + 1, sim_up_url) nodes -> world: VIGIL_DONE (done_t: one per
 * shard, every UAV it stepped, each tick of the window, with its setpoint,
 * state, frames of the tick and responder state) and VIGIL_HELLO (a node
 * process started, naming its UAVs). The world waits for every shard's
 * DONE, then plays the window's ticks one by one from them (the radio
 * gates each tick's frames), so a distributed run computes exactly what
 * the in-process run computes, and logs frames in slot order, whatever
 * the split into shards.
 *
 * Every message carries the run's id (and, with --control-key, a tag);
 * which ones are taken is decided by the rules of control.h, described
 * with the threat model in docs/design/distributed.md.
 *
 * A node that has not answered WORLD_NODE_WAIT_MS after a clock is lost:
 * its UAVs fail silently at that tick (disturbances, reported as lost in
 * the summary) and the run goes on. A node process started later for them
 * says hello and they rejoin at the next window with fresh agents (boot
 * count + 1).
 * A node that hears no clock for NODE_WORLD_GONE_S (vigil_node.c) exits 1
 * with a message: the world has gone.
 */
#ifndef HOST_SIM_LOCKSTEP_H
#define HOST_SIM_LOCKSTEP_H

#include <stddef.h>
#include <stdint.h>

#define WORLD_NODE_WAIT_MS 4000   /* a node silent this long after a clock is lost */
#define WORLD_HELLO_WAIT_MS 10000 /* every node must say hello before tick 0 */
/* and this much more for each node the world starts itself (a thousand
 * processes load the scenario and plan the path on a few cores); a node
 * it starts waits as long for its first clock, plus NODE_FIRST_CLOCK_S */
#define WORLD_HELLO_PER_NODE_MS 100
#define NODE_FIRST_CLOCK_S 30  /* a node: no clock at all this long, no world */
/* The hello wait for a world that starts `nodes` nodes, ms. */
static inline int64_t sim_hello_wait_ms(int nodes)
{
    return WORLD_HELLO_WAIT_MS + (int64_t)WORLD_HELLO_PER_NODE_MS * (nodes > 0 ? nodes : 0);
}

/* The "up" URL (nodes -> world) for a --lcm URL: the same with port + 1
 * (7668 when none is given). Returns 0 or -1. */
int sim_up_url(const char *url, char *out, size_t cap);
/* FNV-1a 64 of a file's bytes (the scenario both sides loaded); 0 on error. */
int64_t sim_file_hash(const char *path);

#endif
