/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tools/bench/m4_ticks.h - the MPS2 FPGAIO free-running counter (25 MHz of
 * virtual time) and its calibration into instructions, for the target
 * builds of tools/bench/bench_plan.c and tools/bench/bench_poly.c (QEMU mps2-an386
 * with -icount).
 */
#ifndef VIGIL_TOOLS_M4_TICKS_H
#define VIGIL_TOOLS_M4_TICKS_H

#include <stdint.h>

#define FPGAIO_COUNTER (*(volatile uint32_t *)0x40028018u)

/* Instructions per counter tick: a loop of 4 000 000 iterations of two
 * instructions (subs, bne) over the ticks it takes. */
static inline double m4_instr_per_tick(void)
{
    uint32_t n = 4000000u;
    uint32_t t0 = FPGAIO_COUNTER;
    __asm volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
    uint32_t t1 = FPGAIO_COUNTER;
    return 8000000.0 / (double)(t1 - t0);
}

#endif
