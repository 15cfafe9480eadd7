/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The planner in a minimal linked image, for `make size` (tools/mk/size.mk):
 * a flight firmware that plans its own coverage path on board. Built three
 * ways, linked with --gc-sections against libvigil (nano newlib, no
 * semihosting), so that only what each shape really calls is kept:
 *   PLAN_RECT=1 PLAN_POLY=0   a rectangle-only image (vigil_plan);
 *   PLAN_RECT=0 PLAN_POLY=1   a polygon-capable image (vigil_poly_plan, and
 *                             vigil_poly_plan_rects for rectangle input);
 *   PLAN_RECT=1 PLAN_POLY=1   both planners.
 * tools/scripts/size-report.sh sums, in each image, the code of the planner's
 * objects (plan*.o, poly*.o); path and libc/libm are reported apart.
 */
#include <stdint.h>
#include "vigil/err.h"
#include "vigil/path.h"
#include "vigil/plan.h"
#include "vigil/poly.h"
#include "vigil/poly_rect.h"

#ifndef PLAN_RECT
#define PLAN_RECT 1
#endif
#ifndef PLAN_POLY
#define PLAN_POLY 1
#endif

static struct vigil_path path;
static volatile float sink;
#if PLAN_RECT
static struct vigil_plan_ws plan_ws;
#endif
#if PLAN_POLY
static struct vigil_poly_ws poly_ws;
static struct vigil_poly_rects poly_rects;
#endif

#if PLAN_RECT || PLAN_POLY
/* the rectangle mission both kinds of image fly */
static const struct vigil_rect rect_ob = {40.0f, 40.0f, 60.0f, 60.0f};
static struct vigil_plan_cfg rect_cfg(float side)
{
    struct vigil_plan_cfg cfg = {
        .area = {0.0f, 0.0f, side, side}, .obst = &rect_ob, .n_obst = 1u, .z = 5.0f,
        .theta = 0.39f, .a_max = 100.0f, .method = VIGIL_PLAN_MERGED, .mode = VIGIL_PLAN_AREA,
    };
    return cfg;
}
#endif

int main(void)
{
    int rc = 0;
    /* the inputs come through a volatile so that nothing is folded away */
    volatile float side = 100.0f;
#if PLAN_RECT
    {
        struct vigil_plan_cfg cfg = rect_cfg(side);
        struct vigil_plan_stats st;
        rc |= vigil_plan(&cfg, &plan_ws, &path, &st);
        sink = st.q + (float)vigil_plan_why(&plan_ws)[0];
    }
#endif
#if PLAN_POLY
    {
        struct vigil_pt area[4] = {{0.0f, 0.0f}, {side, 0.0f}, {side, side}, {0.0f, side}};
        struct vigil_pt ob[3] = {{40.0f, 40.0f}, {60.0f, 45.0f}, {50.0f, 60.0f}};
        uint16_t obn[1] = {3u};
        struct vigil_poly_cfg cfg = {
            .area = area, .n_area = 4u, .obst = ob, .obst_n = obn, .n_obst = 1u,
            .z = 5.0f, .theta = 0.39f, .a_max = 100.0f, .speed = 5.0f, .turn_s = 3.0f,
        };
        struct vigil_poly_stats st;
        const char *why;
        rc |= vigil_poly_check(area, 4u, &why);
        rc |= vigil_poly_plan(&cfg, &poly_ws, &path, &st);
        sink = st.q + (float)vigil_poly_why(&poly_ws)[0] + (float)why[0];
    }
    { /* a rectangle mission flown by the polygon planner */
        struct vigil_plan_cfg cfg = rect_cfg(side);
        struct vigil_poly_stats st;
        rc |= vigil_poly_plan_rects(&cfg, 5.0f, 3.0f, &poly_rects, &poly_ws, &path, &st);
        sink = st.q;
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
