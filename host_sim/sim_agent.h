/*
 * host_sim/sim_agent.h - what the world and vigil-node share about the
 * firmware agent: the patrol path of a scenario, an agent's configuration
 * and the intruder-knowledge bit mask. Both sides build agents through
 * these functions so in-process and distributed runs start identically.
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

/* Agent configuration for UAV slot `slot` (cfg->path points at path). */
void sim_agent_cfg(const struct sim_scenario *sc, int slot,
                   const struct vigil_path *path, struct vigil_wire_key *key,
                   struct vigil_agent_cfg *cfg);

/* Start pose of a slot (on the path at its s, or its start point). */
void sim_start_pose(const struct sim_scenario *sc, int slot,
                    const struct vigil_path *path, float pos[3]);

/* Bit e (1..31) set when the agent's info holds intruder e. */
int32_t sim_known_mask(const struct vigil_agent *ag);

#endif
