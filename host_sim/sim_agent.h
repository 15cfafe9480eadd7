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

/* The configuration sim_agent_boot gives a patrol agent (seq0 left 0), for
 * a driver that boots the agent elsewhere (qemu_bridge.c: the flight image
 * on an emulated MCU). Returns 0, or VIGIL_ERR_INVAL for a grid mission. */
int sim_agent_patrol_cfg(const struct sim_scenario *sc, int slot,
                         const struct vigil_path *path, struct vigil_wire_key *key,
                         struct vigil_agent_cfg *cfg);

/* Commands of this tick: leave (1: announce), speed (> 0: new vmax).
 * Returns 0 or a negative code. */
int sim_agent_cmds(struct vigil_agent *ag, int leave, float speed);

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
