/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tests/support/plan_bits.h - the planner's outputs reduced to hashes of
 * their bits, shared by tests/support/plan_bits_gen.c (run on the host at
 * build time, it writes the expected hashes into the build directory) and
 * tests/core/test_plan_bits.c (which plans the same inputs on the host and
 * on the Cortex-M4 and compares).
 *
 * The inputs: the named rectangle cases of plan_cases.h with the methods
 * paper, merged and sweep, seeded random rectangle layouts, the named and
 * seeded random polygon cases of poly_cases.h. The polygon cases are built
 * with the C library's sine and cosine (turned boxes), which may round
 * differently on the two targets, so their vertices are snapped to 1/256 m
 * (roundf is exact everywhere) and the input is hashed too: a difference
 * there is the input's, not the planner's.
 *
 * Each hash is FNV-1a (64 bits) over the bit patterns: the return code,
 * the path's vertices and length, and the statistics L, Q, T, c, A, the
 * sweep direction and spacing.
 */
#ifndef PLAN_BITS_H
#define PLAN_BITS_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include "plan_cases.h"
#include "poly_cases.h"
#include "vigil/plan.h"

#define PB_RECT_RANDOM 12u /* random rectangle layouts, paper and merged */
#define PB_RECT_RANDOM_SWEEP 4u /* of those, also planned with sweep */
#define PB_POLY_RANDOM 12u
#define PB_N_CASES                                                                     \
    (3u * (uint32_t)PLAN_N_CASES + 2u * PB_RECT_RANDOM + PB_RECT_RANDOM_SWEEP +        \
     (uint32_t)PC_NAMED + PB_POLY_RANDOM)

struct pb_hash {
    uint64_t in, out;
};

static inline void pb_mix(uint64_t *h, const void *p, size_t n)
{
    const unsigned char *b = (const unsigned char *)p;
    for (size_t i = 0; i < n; i++) {
        *h = (*h ^ b[i]) * 1099511628211u;
    }
}

static inline void pb_mix_f(uint64_t *h, float v)
{
    uint32_t u;
    memcpy(&u, &v, sizeof u);
    pb_mix(h, &u, sizeof u);
}

#define PB_SEED 14695981039346656037u

static inline uint64_t pb_out_hash(int rc, const struct vigil_path *p,
                                   const struct vigil_plan_stats *st)
{
    uint64_t h = PB_SEED;
    int32_t r = (int32_t)rc;
    pb_mix(&h, &r, sizeof r);
    if (rc != 0) {
        return h;
    }
    pb_mix(&h, &p->n, sizeof p->n);
    for (uint16_t i = 0; i < p->n; i++) {
        pb_mix_f(&h, p->pt[i].x);
        pb_mix_f(&h, p->pt[i].y);
    }
    pb_mix_f(&h, vigil_path_length(p));
    const float s[] = {st->length, st->q, st->time, st->c, st->a_free, st->angle, st->spacing};
    for (size_t i = 0; i < sizeof s / sizeof s[0]; i++) {
        pb_mix_f(&h, s[i]);
    }
    return h;
}

static inline float pb_snap(float v)
{
    return roundf(v * 256.0f) / 256.0f;
}

/* Case k (< PB_N_CASES): its name into name[32], its input hashed and
 * planned; both hashes into *hv. Returns the planner's return code. */
static inline int pb_case(uint32_t k, struct vigil_plan_ws *ws, struct vigil_path *path,
                           char *name, struct pb_hash *hv)
{
    static struct vigil_rect obst[VIGIL_PLAN_MAX_OBST];
    static struct poly_case pc;
    static const uint8_t methods[3] = {VIGIL_PLAN_PAPER, VIGIL_PLAN_MERGED, VIGIL_PLAN_SWEEP};
    static const char *const mname[3] = {"paper", "merged", "sweep"};
    struct vigil_plan_stats st;
    memset(&st, 0, sizeof st);
    hv->in = PB_SEED;
    int rc;
    const uint32_t n_named = 3u * (uint32_t)PLAN_N_CASES;
    const uint32_t n_rect = n_named + 2u * PB_RECT_RANDOM + PB_RECT_RANDOM_SWEEP;
    if (k < n_rect) {
        struct plan_rcfg rcfg;
        uint32_t m;
        if (k < n_named) {
            const struct plan_case *c = &plan_cases[k / 3u];
            m = k % 3u;
            rcfg = plan_case_cfg(c, methods[m]);
            snprintf(name, 32, "%s/%s", c->name, mname[m]);
        } else {
            uint32_t j = k - n_named;
            uint32_t lay = j < 2u * PB_RECT_RANDOM ? j / 2u : j - 2u * PB_RECT_RANDOM;
            m = j < 2u * PB_RECT_RANDOM ? j % 2u : 2u;
            plan_random_layout(lay, &rcfg, obst);
            rcfg.method = methods[m];
            snprintf(name, 32, "rect-random-%u/%s", (unsigned)lay, mname[m]);
        }
        if (m == 2u) {
            rcfg.speed = PC_SPEED;
            rcfg.turn_s = PC_TURN_S;
        }
        pb_mix(&hv->in, &rcfg.area, sizeof rcfg.area);
        pb_mix(&hv->in, rcfg.obst, rcfg.n_obst * sizeof rcfg.obst[0]);
        pb_mix_f(&hv->in, rcfg.z);
        pb_mix_f(&hv->in, rcfg.theta);
        rc = plan_rect(&rcfg, ws, path, &st);
    } else {
        uint32_t j = k - n_rect;
        if (j < (uint32_t)PC_NAMED) {
            pc_named((int)j, &pc);
            snprintf(name, 32, "poly-%s", pc.name);
        } else {
            pc_random(j - (uint32_t)PC_NAMED, &pc);
            snprintf(name, 32, "poly-random-%u", (unsigned)(j - (uint32_t)PC_NAMED));
        }
        uint16_t nv = 0;
        for (uint16_t i = 0; i < pc.n_obst; i++) {
            nv = (uint16_t)(nv + pc.obst_n[i]);
        }
        for (uint16_t i = 0; i < pc.n_area; i++) {
            pc.area[i].x = pb_snap(pc.area[i].x);
            pc.area[i].y = pb_snap(pc.area[i].y);
            pb_mix_f(&hv->in, pc.area[i].x);
            pb_mix_f(&hv->in, pc.area[i].y);
        }
        for (uint16_t i = 0; i < nv; i++) {
            pc.obst[i].x = pb_snap(pc.obst[i].x);
            pc.obst[i].y = pb_snap(pc.obst[i].y);
            pb_mix_f(&hv->in, pc.obst[i].x);
            pb_mix_f(&hv->in, pc.obst[i].y);
        }
        pb_mix(&hv->in, pc.obst_n, pc.n_obst * sizeof pc.obst_n[0]);
        pb_mix_f(&hv->in, pc.z);
        pb_mix_f(&hv->in, pc.theta);
        struct vigil_plan_cfg cfg = pc_cfg(&pc);
        rc = poly_plan(&cfg, ws, path, &st);
    }
    hv->out = pb_out_hash(rc, path, &st);
    return rc;
}

#endif
