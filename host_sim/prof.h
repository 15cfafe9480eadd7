/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/prof.h - a cheap cycle counter for bench-sim's time split (core
 * against harness). On x86-64 it reads the time-stamp counter (constant
 * rate on every CPU this harness runs on; bench-sim calibrates it against
 * CLOCK_MONOTONIC and measures the cost of a read to correct for it);
 * elsewhere it falls back to CLOCK_MONOTONIC in nanoseconds.
 */
#ifndef HOST_SIM_PROF_H
#define HOST_SIM_PROF_H

#include <stdint.h>
#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
static inline uint64_t prof_now(void)
{
    return (uint64_t)__rdtsc();
}
#else
#include <time.h>
static inline uint64_t prof_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}
#endif

/* Counters of one run (units of prof_now). core: inside vigil_agent_rx,
 * _step, _tx, _detect (n_core intervals); lcm: publish and handle; radio:
 * index, gating and fault draws; metrics: measure(); tick: whole ticks. */
struct world_prof {
    uint64_t core, n_core, lcm, n_lcm, radio, metrics, tick, n_tick;
};

#endif
