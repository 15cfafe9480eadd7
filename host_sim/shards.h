/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/shards.h - vigil-sim --distributed --shards K: the split of a
 * scenario's UAVs into K contiguous ranges (in [uav] order) and the
 * vigil-node processes that host them (lockstep.h).
 */
#ifndef HOST_SIM_SHARDS_H
#define HOST_SIM_SHARDS_H
#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

#include "scenario.h"

/* The default K: one shard per online CPU but the one the world keeps (at
 * least 1), at most one per UAV. The lockstep is bound by LCM's wake-ups,
 * and every node hears every shard's messages on the group: on 2 CPUs one
 * shard runs urban6 in a third of the time of two (make bench-dist). */
int sim_shards_default(const struct sim_scenario *sc);

/* Shard j of k (0-based): the --uavs list of its UAVs, e.g. "1-3" or
 * "1-3,7" (the ids of slots j*n/k .. (j+1)*n/k - 1). Returns 0, or -1 when
 * out does not hold it. */
int sim_shard_list(const struct sim_scenario *sc, int k, int j, char *out, size_t cap);

/* A --uavs list ("1-3,7,9-12", ids 1 to 65534) into sel[id] = 1 (sel holds
 * 65535 entries). Returns the number of ids it names, or -1 when it is
 * malformed. */
int sim_shard_parse(const char *s, uint8_t *sel);

/* Start k vigil-nodes (the program `node`) on the scenario file, URL and
 * key file (or NULL), each with the options in extra (NULL-terminated, or
 * NULL: --target and its options): pids[0..k-1]. Returns 0, or -1 with a
 * message on stderr and the ones started stopped again. */
int sim_shards_start(const char *node, const struct sim_scenario *sc, const char *url,
                     const char *key, const char *const *extra, int k, pid_t *pids);

/* Wait for them; a node still running after wait_s seconds is sent
 * SIGTERM. Returns the number that failed (exit status not 0, or killed by
 * a signal other than that SIGTERM). */
int sim_shards_wait(pid_t *pids, int k, double wait_s);

/* Stop them now (SIGTERM) and wait. */
void sim_shards_stop(pid_t *pids, int k);

#endif
