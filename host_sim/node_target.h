/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/node_target.h - a vigil-node's emulated UAVs (vigil-sim
 * --distributed --target): its options, the check of the flight image, and
 * the emulators' statistics at its exit. The node owns one bridge
 * (qemu_bridge.h) per selected UAV it hosts, as the in-process world does.
 */
#ifndef HOST_SIM_NODE_TARGET_H
#define HOST_SIM_NODE_TARGET_H

#include <stddef.h>

#include "qemu_bridge.h"
#include "scenario.h"

struct node_target {
    struct qb_opts o;
    const char *spec;                  /* --target SPEC, or NULL: no emulated UAV */
    const char *out;                   /* --target-out DIR: logs and target.txt, or NULL */
    const char *fault[QB_MAX_FAULTS];  /* --target-fault SPEC... */
    int n_fault;
};

/* Defaults: qemu-system-arm, build/arm/uav.elf, -icount shift 6 (vigil-sim's). */
void node_target_init(struct node_target *t);

/* argv[*i] one of --target, --target-image, --qemu, --target-icount,
 * --target-fault, --target-out with its value: taken (*i moves past the
 * value), returns 1; not one of them, 0; one without a value or with a bad
 * one, -1 with a message on stderr. */
int node_target_arg(struct node_target *t, int argc, char **argv, int *i);

/* Once the scenario is loaded: the selection and the faults parsed, the
 * image checked (an ELF file). 0, or -1 with a message in err. */
int node_target_setup(struct node_target *t, const struct sim_scenario *sc, char *err,
                      size_t cap);

/* Close the bridges qb[0 .. n - 1] (NULL ones skipped); with report and
 * --target-out, their blocks (qb_close) are appended to DIR/target.txt in
 * one write, so that the nodes of a run can share the file. 0 or -1. */
int node_target_close(const struct node_target *t, struct qb **qb, int n, int tick_ms,
                      int report);

#endif
