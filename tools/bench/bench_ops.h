/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tools/bench/bench_ops.h - the measuring main() shared by the instruction-count
 * benchmarks. A benchmark defines `static const struct bench_op ops[]`,
 * `N_OPS`, `BENCH_NAME` and `static void bench_setup(void)`, then includes
 * bench_ops.h first and bench_main.h last.
 *
 *   host:   NAME OP     runs OP N times; `valgrind --tool=callgrind
 *                       --toggle-collect=op_OP` over it, divided by N, gives
 *                       instructions per call.  NAME list: the op names.
 *   target: every op on QEMU mps2-an386 with -icount shift=0,sleep=off,
 *           timed with the MPS2 FPGAIO free-running counter (0x40028018),
 *           converted to instructions with a calibration loop of known
 *           length, minus the cost of an empty op with the same setup.
 */
#ifndef VIGIL_BENCH_OPS_H
#define VIGIL_BENCH_OPS_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define BENCH_CALLS 2000u
#define NOINLINE __attribute__((noinline))

struct bench_op {
    const char *name;
    const char *what;
    void (*prep)(void); /* restores what the op changes; not measured */
    void (*run)(void);
};

static volatile int bench_sink;

static void bench_die(const char *what)
{
    printf("%s: %s\n", BENCH_NAME, what);
    exit(1);
}

#endif
