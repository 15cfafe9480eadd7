/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tools/bench/bench_main.h - the measuring main() of the instruction-count
 * benchmarks (see bench_ops.h). Include last, after `ops[]`, N_OPS and
 * bench_setup() are defined.
 */
#if defined(__arm__)
#define FPGAIO_COUNTER (*(volatile uint32_t *)0x40028018u)

NOINLINE static void bench_empty(void) { bench_sink = 0; }

NOINLINE static void bench_spin(uint32_t n)
{
    /* two instructions per iteration: subs, bne */
    __asm volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
}

static uint32_t bench_ticks(void (*prep)(void), void (*run)(void))
{
    uint32_t t0 = FPGAIO_COUNTER;
    for (unsigned i = 0; i < BENCH_CALLS; i++) {
        prep();
        run();
    }
    return FPGAIO_COUNTER - t0;
}

int main(void)
{
    bench_setup();
    const uint32_t calib_iter = 1000000u;
    uint32_t t0 = FPGAIO_COUNTER;
    bench_spin(calib_iter);
    uint32_t calib = FPGAIO_COUNTER - t0;
    if (calib == 0) {
        bench_die("FPGAIO counter does not move (run QEMU with -icount)");
    }
    double ipt = 2.0 * calib_iter / (double)calib;
#ifdef BENCH_BANNER
    BENCH_BANNER();
#endif
    printf("target (Cortex-M4, -Os core, QEMU -icount): %.2f instructions per counter tick\n",
           ipt);
    for (unsigned k = 0; k < N_OPS; k++) {
        uint32_t base = bench_ticks(ops[k].prep, bench_empty);
        uint32_t t = bench_ticks(ops[k].prep, ops[k].run);
        double per = ((double)t - (double)base) * ipt / BENCH_CALLS;
        printf("target %-15s %8.0f  %s\n", ops[k].name, per, ops[k].what);
    }
    return 0;
}
#else
int main(int argc, char **argv)
{
    bench_setup();
    if (argc == 2 && strcmp(argv[1], "list") == 0) {
#ifdef BENCH_BANNER
        BENCH_BANNER();
#endif
        for (unsigned k = 0; k < N_OPS; k++) {
            printf("%s\t%s\n", ops[k].name, ops[k].what);
        }
        return 0;
    }
    for (unsigned k = 0; k < N_OPS; k++) {
        if (argc == 2 && strcmp(argv[1], ops[k].name) == 0) {
            for (unsigned i = 0; i < BENCH_CALLS; i++) {
                ops[k].prep();
                ops[k].run();
            }
            printf("%u\n", BENCH_CALLS);
            return 0;
        }
    }
    printf("usage: %s list | OP\n", BENCH_NAME);
    return 2;
}
#endif

