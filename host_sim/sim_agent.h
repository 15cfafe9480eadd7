/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/sim_agent.h - the one agent driver of the harness: the world
 * (in-process agents) and vigil-node (one agent per process) both boot,
 * command and step agents through these functions only, so the two modes
 * cannot drift apart. Per tick and agent, in this order:
 *     sim_agent_cmds    announced leave, speed change (scenario events)
 *     vigil_agent_rx    each frame delivered this tick, radio order
 *     sim_agent_step    detection, step, frames out, view for the world
 */
#ifndef HOST_SIM_SIM_AGENT_H
#define HOST_SIM_SIM_AGENT_H

#include <math.h>

#include "scenario.h"
#include "vigil/agent.h"
#include "vigil/path.h"

/* Build the patrol path (planner, perimeter or inline points). Returns 0 or
 * -1 with a message naming the scenario file in err. */
int sim_build_path(const struct sim_scenario *sc, struct vigil_path *path,
                   float *q, char *err, size_t errcap);

/* Coverage radius c(z) = z tan(theta) (eq. 3). */
float sim_radius(const struct sim_scenario *sc, float z);

/* Start pose of a slot (on the path at its s, or its start point). */
void sim_start_pose(const struct sim_scenario *sc, int slot,
                    const struct vigil_path *path, float pos[3]);

/* Boot (or reboot, with all state lost) the agent of `slot`. The seed is
 * sc->seed (vigil-node takes it from the world's clock); boot is the UAV's
 * persisted boot count, 0 at the first start: seq0 = boot << 20, so the
 * frames of a rebooted UAV are ahead of what its keyed teammates' replay
 * windows saw before (2^20 frames per boot, 29 h of 10 Hz beacons).
 * Returns 0 or a negative VIGIL_ERR_*. */
#define SIM_BOOT_SEQ_SHIFT 20
int sim_agent_boot(struct vigil_agent *ag, const struct sim_scenario *sc, int slot,
                   const struct vigil_path *path, struct vigil_wire_key *key,
                   uint32_t boot);

/* sim_agent_boot for a UAV that boots again in flight: its start on the
 * path is the nearest point to its first pose (s0 < 0). */
int sim_agent_boot_here(struct vigil_agent *ag, const struct sim_scenario *sc, int slot,
                        const struct vigil_path *path, struct vigil_wire_key *key,
                        uint32_t boot);

/* What a grid agent's configuration points at until vigil_agent_init has
 * copied it. */
struct sim_grid_scratch {
    struct vigil_agent_grid ag;
    uint8_t blocked[64 * 64];
};

/* The configuration sim_agent_boot gives the agent of slot (seq0 left 0),
 * for a driver that boots the agent elsewhere (qemu_bridge.c: the flight
 * image on an emulated MCU); a grid mission's points into *gs. */
void sim_agent_cfg(const struct sim_scenario *sc, int slot, const struct vigil_path *path,
                   struct vigil_wire_key *key, struct sim_grid_scratch *gs,
                   struct vigil_agent_cfg *cfg);

/* Commands of this tick: leave (1: announce), speed (> 0: new vmax).
 * Returns 0 or a negative code. */
int sim_agent_cmds(struct vigil_agent *ag, int leave, float speed);

/* One tick of a vehicle's flight (step 6 of world.h) toward its setpoint
 * in VIGIL_CMD_FLY mode at min(cmd speed, vmax) m/s for dt s: the world
 * flies every UAV with it, and a vigil-node its shard's inside a window
 * (docs/design/distributed.md), so both compute the same positions. */
static inline void sim_fly(float pos[3], const struct vigil_cmd *cmd, float vmax, float dt)
{
    if (cmd->mode != VIGIL_CMD_FLY)
        return;
    float v = cmd->speed < vmax ? cmd->speed : vmax;
    if (!(v > 0.0f))
        return;
    float dx = cmd->x - pos[0], dy = cmd->y - pos[1], dz = cmd->z - pos[2];
    float d = sqrtf(dx * dx + dy * dy + dz * dz), step = v * dt;
    if (d <= step) {
        pos[0] = cmd->x;
        pos[1] = cmd->y;
        pos[2] = cmd->z;
    } else {
        pos[0] += dx / d * step;
        pos[1] += dy / d * step;
        pos[2] += dz / d * step;
    }
}

/* 1 when the scenario's radio delivers a frame sent at tick k from i to j
 * exactly when |p_j - p_i| <= rcomm at tick k (the disk, radio.h stage 1,
 * in its float arithmetic), at tick k + 1 + delay, with no random draw and
 * no model on top: then a vigil-node delivers the frames between its own
 * UAVs inside a window as the world's radio would (sim_in_range). */
static inline int sim_radio_gate_only(const struct sim_scenario *sc)
{
    const struct sim_radio *r = &sc->radio;
    return r->model == 0 && !r->occlusion && !r->burst && !(r->bitrate > 0.0) &&
           !(r->loss > 0.0f) && !(r->dup > 0.0f) && !(r->reorder > 0.0f) &&
           !(r->corrupt > 0.0f) && !(r->tamper > 0.0f) && !(r->forge > 0.0f) &&
           !(r->replay > 0.0f);
}

/* The disk's range test of radio_scan (radio_index.c), the same float
 * operations: receiver at q, sender at p. */
static inline int sim_in_range(const float q[3], const float p[3], float rcomm)
{
    float dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
    return dx * dx + dy * dy + dz * dz <= rcomm * rcomm;
}

/* What the world needs of an agent after its step. */
struct sim_view {
    struct vigil_cmd cmd;
    float s, a, b, vmax;   /* patrol view (vmax: the UAV's own if none) */
    int8_t dir;
    int32_t known;         /* sim_known_mask */
    uint32_t moves, home_moves;
    uint32_t rx_ok, rx_rej;
};

/* A frame the agent sent: len bytes; returns 0, or -1 to stop. */
typedef int (*sim_emit_fn)(void *user, const uint8_t *frame, int len);

/* Detection (det_id > 0: intruder det_id seen at det_x, det_y), step with
 * the pose, every frame out through emit (at most 64 a tick), view.
 * Returns 0, or a negative code with *what naming the failing call. */
int sim_agent_step(struct vigil_agent *ag, uint32_t now_ms,
                   const struct vigil_pose *pose, int det_id, float det_x,
                   float det_y, sim_emit_fn emit, void *user,
                   struct sim_view *out, const char **what);

/* Bit e (1..31) set when the agent's info holds intruder e. */
int32_t sim_known_mask(const struct vigil_agent *ag);

#endif
