/* SPDX-License-Identifier: BSD-3-Clause */
/* tests/support/poly_cases.h - named polygon layouts and seeded random ones, shared
 * by tests/core/test_poly.c, tools/bench/bench_poly.c and tools/baselines/poly_baseline.c, and
 * the planner configuration the test and the benchmark plan them with.
 * Header-only (static), float coordinates in metres. */
#ifndef POLY_CASES_H
#define POLY_CASES_H

#include <math.h>
#include <stdint.h>
#include <string.h>
#include "vigil/path.h"
#include "vigil/plan.h"

#define PC_MAX_OBST 12
#define PC_MAX_V 16

struct poly_case {
    const char *name;
    uint16_t n_area;
    struct vigil_pt area[PC_MAX_V];
    uint16_t n_obst;
    uint16_t obst_n[PC_MAX_OBST];
    struct vigil_pt obst[PC_MAX_OBST * PC_MAX_V];
    float z, theta, clearance, overlap;
};

/* The time-cost parameters every case is planned with: T = L / v + k x
 * turns, v = 5 m/s, k = 3 s per turn (struct vigil_plan_cfg). */
#define PC_SPEED 5.0f
#define PC_TURN_S 3.0f

/* The planner configuration of case c (a_max 100 m); c keeps the storage. */
/* vigil_plan() with method sweep on cfg (cfg NULL: on a NULL cfg). */
static inline int poly_plan(const struct vigil_plan_cfg *cfg, struct vigil_plan_ws *ws,
                            struct vigil_path *out, struct vigil_plan_stats *st)
{
    if (cfg == NULL) {
        return vigil_plan(NULL, ws, out, st);
    }
    struct vigil_plan_cfg c = *cfg;
    c.method = VIGIL_PLAN_SWEEP;
    return vigil_plan(&c, ws, out, st);
}

static inline struct vigil_plan_cfg pc_cfg(const struct poly_case *c)
{
    struct vigil_plan_cfg cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.area = c->area;
    cfg.n_area = c->n_area;
    cfg.obst = c->obst;
    cfg.obst_n = c->obst_n;
    cfg.n_obst = c->n_obst;
    cfg.z = c->z;
    cfg.theta = c->theta;
    cfg.a_max = 100.0f;
    cfg.overlap = c->overlap;
    cfg.clearance = c->clearance;
    cfg.speed = PC_SPEED;
    cfg.turn_s = PC_TURN_S;
    return cfg;
}

/* Rectangle w x h centred at (cx, cy), turned by a (rad), appended. */
static inline void pc_add_box(struct poly_case *c, float cx, float cy, float w,
                              float h, float a)
{
    uint16_t at = 0;
    for (uint16_t i = 0; i < c->n_obst; i++) {
        at = (uint16_t)(at + c->obst_n[i]);
    }
    float ca = cosf(a), sa = sinf(a);
    const float sx[4] = {-0.5f, 0.5f, 0.5f, -0.5f}, sy[4] = {-0.5f, -0.5f, 0.5f, 0.5f};
    for (int k = 0; k < 4; k++) {
        float x = sx[k] * w, y = sy[k] * h;
        c->obst[at + k].x = cx + x * ca - y * sa;
        c->obst[at + k].y = cy + x * sa + y * ca;
    }
    c->obst_n[c->n_obst++] = 4;
}

static inline void pc_add_poly(struct poly_case *c, const float *xy, uint16_t n)
{
    uint16_t at = 0;
    for (uint16_t i = 0; i < c->n_obst; i++) {
        at = (uint16_t)(at + c->obst_n[i]);
    }
    for (uint16_t k = 0; k < n; k++) {
        c->obst[at + k].x = xy[2 * k];
        c->obst[at + k].y = xy[2 * k + 1];
    }
    c->obst_n[c->n_obst++] = n;
}

static inline void pc_set_area(struct poly_case *c, const float *xy, uint16_t n)
{
    for (uint16_t k = 0; k < n; k++) {
        c->area[k].x = xy[2 * k];
        c->area[k].y = xy[2 * k + 1];
    }
    c->n_area = n;
}

/* The named cases: 0 city block, 1 L-field with pond, 2 star, 3 the
 * polygon urban block of host_sim/scenarios/urban6-poly.ini. */
#define PC_NAMED 4
static inline void pc_named(int k, struct poly_case *c)
{
    memset(c, 0, sizeof *c);
    c->z = 10.0f;
    c->theta = 0.5f;
    c->clearance = 1.0f;
    c->overlap = 0.0f;
    if (k == 0) {
        /* a city block (200 m x 150 m, cut corner) with rotated buildings */
        static const float a[] = {0, 0, 200, 0, 200, 120, 170, 150, 0, 150};
        pc_set_area(c, a, 5);
        c->name = "cityblock";
        pc_add_box(c, 40, 35, 40, 22, 0.35f);
        pc_add_box(c, 110, 30, 50, 18, -0.2f);
        pc_add_box(c, 165, 45, 24, 40, 0.6f);
        pc_add_box(c, 45, 105, 30, 30, 0.8f);
        pc_add_box(c, 115, 100, 60, 20, 0.1f);
        static const float l[] = {150, 90, 185, 80, 190, 110, 172, 128, 160, 112};
        pc_add_poly(c, l, 5);
    } else if (k == 1) {
        /* an L-shaped field with a pond (octagon) */
        static const float a[] = {0, 0, 300, 0, 300, 120, 130, 120, 130, 260, 0, 260};
        pc_set_area(c, a, 6);
        c->name = "lfield";
        c->z = 12.0f;
        float p[16];
        for (int i = 0; i < 8; i++) {
            float t = 6.2831853f * (float)i / 8.0f + 0.2f;
            p[2 * i] = 70.0f + 28.0f * cosf(t);
            p[2 * i + 1] = 80.0f + 18.0f * sinf(t);
        }
        pc_add_poly(c, p, 8);
    } else if (k == 3) {
        /* urban6-poly: 40 m block with a cut corner, six turned buildings;
         * z = 5 m, theta = pi/8 (c = 2.07 m), clearance 0 (the scenario's) */
        static const float a[] = {0, 0, 40, 0, 40, 32, 34, 40, 0, 40};
        static const float b[6][8] = {
            {6.69f, 4.70f, 12.71f, 6.56f, 10.31f, 14.30f, 4.29f, 12.44f},
            {17.37f, 5.83f, 23.17f, 3.37f, 25.63f, 9.17f, 19.83f, 11.63f},
            {32.79f, 5.76f, 37.53f, 8.35f, 33.21f, 16.24f, 28.47f, 13.65f},
            {6.28f, 20.82f, 13.33f, 22.25f, 11.72f, 30.18f, 4.67f, 28.75f},
            {18.45f, 19.36f, 24.55f, 17.80f, 26.55f, 25.64f, 20.45f, 27.20f},
            {32.70f, 23.64f, 37.89f, 27.19f, 32.30f, 35.36f, 27.11f, 31.81f}};
        pc_set_area(c, a, 5);
        c->name = "urban6poly";
        for (int i = 0; i < 6; i++) {
            pc_add_poly(c, b[i], 4);
        }
        c->z = 5.0f;
        c->theta = 0.39269908f;
        c->clearance = 0.0f;
    } else {
        /* a five-pointed star, 120 m tip radius */
        float a[20];
        for (int i = 0; i < 10; i++) {
            float t = 6.2831853f * (float)i / 10.0f + 0.3f;
            float r = (i & 1) ? 50.0f : 120.0f;
            a[2 * i] = 150.0f + r * cosf(t);
            a[2 * i + 1] = 150.0f + r * sinf(t);
        }
        pc_set_area(c, a, 10);
        c->name = "star";
        pc_add_box(c, 150, 150, 16, 16, 0.4f);
    }
}

/* Seeded random layout k: a star-shaped area (sorted angles, random radii)
 * with 0..5 rotated boxes, some crossing the edge or overlapping. */
static inline uint32_t pc_rand(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}
static inline float pc_unif(uint32_t *s, float lo, float hi)
{
    return lo + (hi - lo) * (float)pc_rand(s) / 16777216.0f;
}
static inline void pc_random(uint32_t k, struct poly_case *c)
{
    uint32_t s = 0x9E3779B9u ^ (k * 2654435761u);
    memset(c, 0, sizeof *c);
    c->name = "random";
    c->z = pc_unif(&s, 6.0f, 14.0f);
    c->theta = 0.5f;
    c->clearance = pc_unif(&s, 0.0f, 2.0f);
    c->overlap = (k % 4u == 3u) ? 0.2f : 0.0f;
    uint16_t n = (uint16_t)(5u + pc_rand(&s) % 8u);
    float r0 = pc_unif(&s, 60.0f, 140.0f);
    for (uint16_t i = 0; i < n; i++) {
        float t = 6.2831853f * ((float)i + pc_unif(&s, 0.1f, 0.9f)) / (float)n;
        float r = r0 * pc_unif(&s, 0.55f, 1.0f);
        c->area[i].x = roundf(200.0f + r * cosf(t));
        c->area[i].y = roundf(200.0f + r * sinf(t));
    }
    c->n_area = n;
    uint16_t m = (uint16_t)(pc_rand(&s) % 6u);
    for (uint16_t i = 0; i < m; i++) {
        float t = pc_unif(&s, 0.0f, 6.2831853f), r = r0 * pc_unif(&s, 0.0f, 0.7f);
        /* one draw per statement: the order of a call's arguments is
         * unspecified, and compilers for two targets pick differently */
        float a = pc_unif(&s, 0.0f, 3.1415926f);
        float h = pc_unif(&s, 8.0f, 30.0f);
        float w = pc_unif(&s, 8.0f, 40.0f);
        pc_add_box(c, 200.0f + r * cosf(t), 200.0f + r * sinf(t), w, h, a);
    }
}

#endif
