/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tests/support/swarm1d.h - a pure-C 1-D model of a patrolling team, for tests.
 *
 * Robots move along [0, L] at their max speed; a robot's view reaches every
 * other live robot with |s_i - s_j| <= rcomm one tick later (the beacon of
 * the previous tick). No radio, no frames: this checks the patrol rules
 * alone. The agent-level swarm test (test_swarm.c) runs the same model with
 * real frames.
 */
#ifndef VIGIL_TEST_SWARM1D_H
#define VIGIL_TEST_SWARM1D_H

#include <math.h>
#include <stdint.h>
#include <string.h>
#include "vigil/err.h"
#include "vigil/patrol.h"
#include "vigil/rng.h"

#define S1_MAX 8
#define S1_BINS 600

struct s1 {
    int n;
    float L, rcomm, dt, t;
    uint8_t mode;
    struct vigil_patrol p[S1_MAX];
    struct vigil_patrol_view prev[S1_MAX];
    int alive[S1_MAX];
    float last_visit[S1_BINS]; /* time of the last visit per 1-bin */
    float max_gap;             /* max revisit gap seen since s1_reset_gaps */
    float gap_from;            /* gaps that started before this are ignored */
    int bins;
};

static inline void s1_init(struct s1 *w, float L, float rcomm, uint8_t mode)
{
    memset(w, 0, sizeof *w);
    w->L = L;
    w->rcomm = rcomm;
    w->dt = 0.1f;
    w->mode = mode;
    w->bins = (int)L < S1_BINS ? (int)L : S1_BINS;
    for (int k = 0; k < S1_BINS; k++) {
        w->last_visit[k] = 0.0f;
    }
}

static inline int s1_add(struct s1 *w, uint16_t id, float v, float s0, int8_t dir)
{
    int i = w->n++;
    struct vigil_patrol_cfg cfg = {
        .length = w->L, .vmax = v, .contact_span = 2.0f * w->rcomm,
        .end_tol = 0.0f, .id = id, .mode = w->mode,
    };
    int rc = vigil_patrol_init(&w->p[i], &cfg, s0, dir);
    w->alive[i] = (rc == 0);
    vigil_patrol_view(&w->p[i], &w->prev[i]);
    return rc;
}

static inline void s1_step(struct s1 *w)
{
    for (int i = 0; i < w->n; i++) {
        for (int j = 0; j < w->n; j++) {
            if (i == j || !w->alive[i] || !w->alive[j]) {
                continue;
            }
            if (fabsf(w->prev[j].s - w->p[i].me.s) <= w->rcomm) {
                int rc = vigil_patrol_contact(&w->p[i], &w->prev[j]);
                (void)rc;
            }
        }
    }
    for (int i = 0; i < w->n; i++) {
        if (!w->alive[i]) {
            continue;
        }
        struct vigil_patrol *p = &w->p[i];
        int8_t d = vigil_patrol_advance(p, p->me.s);
        float s = p->me.s + (float)d * p->me.vmax * w->dt;
        s = fminf(fmaxf(s, 0.0f), w->L);
        (void)vigil_patrol_advance(p, s);
        int bin = (int)(s / w->L * (float)w->bins);
        if (bin >= w->bins) {
            bin = w->bins - 1;
        }
        float gap = w->t - w->last_visit[bin];
        if (w->last_visit[bin] >= w->gap_from && gap > w->max_gap) {
            w->max_gap = gap;
        }
        w->last_visit[bin] = w->t;
    }
    for (int i = 0; i < w->n; i++) {
        vigil_patrol_view(&w->p[i], &w->prev[i]);
    }
    w->t += w->dt;
}

/* Start measuring revisit gaps now. */
static inline void s1_reset_gaps(struct s1 *w)
{
    w->gap_from = w->t;
    w->max_gap = 0.0f;
}

/* Largest gap including still-open ones (a bin never revisited counts). */
static inline float s1_max_idleness(const struct s1 *w)
{
    float m = w->max_gap;
    for (int k = 0; k < w->bins; k++) {
        float open = w->t - fmaxf(w->last_visit[k], w->gap_from);
        if (open > m) {
            m = open;
        }
    }
    return m;
}

static inline float s1_speed_sum(const struct s1 *w)
{
    float sum = 0.0f;
    for (int i = 0; i < w->n; i++) {
        if (w->alive[i]) {
            sum += w->p[i].me.vmax;
        }
    }
    return sum;
}

/* Segment error: max_i |L_i - L v_i / sum v| / L, plus the worst gap or
 * overlap between consecutive segments (sorted by a) and at the ends. */
static inline float s1_seg_error(const struct s1 *w)
{
    float sum = s1_speed_sum(w), err = 0.0f;
    int idx[S1_MAX], m = 0;
    for (int i = 0; i < w->n; i++) {
        if (!w->alive[i]) {
            continue;
        }
        const struct vigil_patrol_view *v = &w->p[i].me;
        float e = fabsf((v->b - v->a) - w->L * v->vmax / sum) / w->L;
        err = fmaxf(err, e);
        int k = m++;
        while (k > 0 && w->p[idx[k - 1]].me.a > v->a) {
            idx[k] = idx[k - 1];
            k--;
        }
        idx[k] = i;
    }
    if (m == 0) {
        return 1.0f;
    }
    err = fmaxf(err, w->p[idx[0]].me.a / w->L);
    err = fmaxf(err, (w->L - w->p[idx[m - 1]].me.b) / w->L);
    for (int k = 0; k + 1 < m; k++) {
        err = fmaxf(err, fabsf(w->p[idx[k + 1]].me.a - w->p[idx[k]].me.b) / w->L);
    }
    return err;
}

/* Run until the segment error stays below tol for `hold` seconds; returns
 * the time it first went below (for good), or -1 if not by t_max. */
static inline float s1_converge(struct s1 *w, float tol, float hold, float t_max)
{
    float since = -1.0f;
    while (w->t < t_max) {
        s1_step(w);
        if (s1_seg_error(w) < tol) {
            if (since < 0.0f) {
                since = w->t;
            }
            if (w->t - since >= hold) {
                return since;
            }
        } else {
            since = -1.0f;
        }
    }
    return -1.0f;
}

#endif
