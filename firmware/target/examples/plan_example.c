/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The planner in a minimal linked image, for `make size` (tools/mk/size.mk):
 * a flight firmware that plans its own coverage path on board through the
 * one entry point, vigil_plan(). Built three ways (tools/mk/target.mk),
 * linked with --gc-sections against libvigil (nano newlib, no semihosting),
 * so that only what each build carries is kept:
 *   VIGIL_PLAN_WITH_RECT=1 VIGIL_PLAN_WITH_SWEEP=0   paper and merged;
 *   VIGIL_PLAN_WITH_RECT=0 VIGIL_PLAN_WITH_SWEEP=1   sweep (polygons, and
 *                                                   rectangles through
 *                                                   vigil_plan_rects);
 *   VIGIL_PLAN_WITH_RECT=1 VIGIL_PLAN_WITH_SWEEP=1   all three.
 * tools/scripts/size-report.sh sums, in each image, the code of the planner's
 * objects (plan*.o, poly*.o); path and libc/libm are reported apart.
 */
#include <stdint.h>
#include "vigil/err.h"
#include "vigil/path.h"
#include "vigil/plan.h"

static struct vigil_path path;
static volatile float sink;
static struct vigil_plan_ws plan_ws;
static struct vigil_plan_rects rects;

/* the rectangle mission every image flies */
static const struct vigil_rect rect_ob = {40.0f, 40.0f, 60.0f, 60.0f};

static float plan_once(const struct vigil_plan_cfg *cfg, int *rc)
{
    struct vigil_plan_stats st;
    *rc |= vigil_plan(cfg, &plan_ws, &path, &st);
    return st.q + (float)vigil_plan_why(&plan_ws)[0];
}

int main(void)
{
    int rc = 0;
    /* the inputs come through a volatile so that nothing is folded away */
    volatile float side = 100.0f;
    struct vigil_rect area = {0.0f, 0.0f, side, side};
    struct vigil_plan_cfg cfg = {
        .z = 5.0f, .theta = 0.39f, .a_max = 100.0f, .speed = 5.0f, .turn_s = 3.0f,
    };
    rc |= vigil_plan_rects(&cfg, &rects, &area, &rect_ob, 1u);
#if VIGIL_PLAN_WITH_RECT
    cfg.method = VIGIL_PLAN_MERGED;
    sink = plan_once(&cfg, &rc);
#endif
#if VIGIL_PLAN_WITH_SWEEP
    cfg.method = VIGIL_PLAN_SWEEP; /* a rectangle mission flown by sweep */
    sink = plan_once(&cfg, &rc);
    {
        struct vigil_pt poly[4] = {{0.0f, 0.0f}, {side, 0.0f}, {side, side}, {0.0f, side}};
        struct vigil_pt ob[3] = {{40.0f, 40.0f}, {60.0f, 45.0f}, {50.0f, 60.0f}};
        uint16_t obn[1] = {3u};
        const char *why;
        cfg.area = poly;
        cfg.n_area = 4u;
        cfg.obst = ob;
        cfg.obst_n = obn;
        rc |= vigil_plan_check_poly(poly, 4u, &why);
        sink = plan_once(&cfg, &rc) + (float)why[0];
    }
#endif
    sink = vigil_path_length(&path);
    return rc;
}

/* Nothing from the C runtime is needed but an entry point and a stack. */
extern uint32_t __stack;
void plan_reset(void);
void plan_reset(void)
{
    (void)main();
    for (;;) {
    }
}
__attribute__((section(".vectors"), used))
static const void *const plan_vectors[2] = {&__stack, (const void *)plan_reset};
