/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tests/install/consumer.c - a program built outside the tree against the
 * Vigil core (installed, or built from source by vigil.mk or CMake): it
 * plans the coverage path of a rectangle with one obstacle and checks the
 * result. Prints the version and "consumer: ok", exits 0; else 1.
 */
#include <stdio.h>

#include "vigil/path.h"
#include "vigil/plan.h"
#include "vigil/version.h"
#include "vigil/wire.h"

int main(void)
{
    static struct vigil_plan_ws ws;
    static struct vigil_path path;
    static struct vigil_plan_rects rects;
    const struct vigil_rect area = { 0.0f, 0.0f, 100.0f, 60.0f };
    const struct vigil_rect obst = { 40.0f, 20.0f, 60.0f, 40.0f };
    struct vigil_plan_cfg cfg = { 0 };
    cfg.z = 20.0f;
    cfg.theta = 0.5f;
    cfg.a_max = 100.0f;
    cfg.method = VIGIL_PLAN_MERGED;
    cfg.mode = VIGIL_PLAN_AREA;
    struct vigil_plan_stats st;
    int rc = vigil_plan_rects(&cfg, &rects, &area, &obst, 1);
    if (rc == VIGIL_OK)
        rc = vigil_plan(&cfg, &ws, &path, &st);
    printf("vigil %s (protocol %u.%u, build id 0x%08lx)\n", VIGIL_VERSION_STRING,
           (unsigned)(VIGIL_PROTO_VERSION >> 8), (unsigned)(VIGIL_PROTO_VERSION & 0xFFu),
           (unsigned long)VIGIL_BUILD_ID);
    if (rc != VIGIL_OK) {
        printf("consumer: vigil_plan failed: %d (%s)\n", rc, vigil_plan_why(&ws));
        return 1;
    }
    float len = vigil_path_length(&path);
    printf("plan: %u cells, %u points, L = %.1f m, q = %.3f\n", (unsigned)st.cells,
           (unsigned)st.points, (double)len, (double)st.q);
    float d = len - st.length;
    if (st.points < 4 || !(len > 0.0f) || d > 0.01f || d < -0.01f || !(st.q > 0.5f) ||
        !(st.q <= 1.0f)) {
        printf("consumer: unexpected plan\n");
        return 1;
    }
    printf("consumer: ok\n");
    return 0;
}
