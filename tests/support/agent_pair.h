/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tests/support/agent_pair.h - what the agent suites share: a straight
 * path, a patrol configuration, two agents 1 m apart that hear each other
 * (pair_setup, pump), and frames sealed under any sender id (forge).
 *
 * Header-only (static): each suite is its own executable.
 */
#ifndef VIGIL_TEST_AGENT_PAIR_H
#define VIGIL_TEST_AGENT_PAIR_H

#include "vt.h"
#include "vigil/agent.h"
#include "vigil/err.h"

static inline struct vigil_path line_path(float L)
{
    struct vigil_path p;
    struct vigil_pt pts[2] = {{0.0f, 0.0f}, {L, 0.0f}};
    assert_int_equal(vigil_path_init(&p, pts, 2), 0);
    return p;
}

static inline struct vigil_agent_cfg base_cfg(uint16_t id, const struct vigil_path *path)
{
    struct vigil_agent_cfg c;
    memset(&c, 0, sizeof c);
    c.id = id;
    c.mission = VIGIL_MISSION_PATROL;
    c.division = VIGIL_DIV_PAPER;
    c.vmax = 0.5f;
    c.z = 5.0f;
    c.rcomm = 2.0f;
    c.path = path;
    c.s0 = -1.0f;
    c.dir0 = 1;
    c.beacon_ms = 1000u;
    c.info_ms = 500u;
    c.contact_ms = 3000u;
    c.seed = 1u;
    return c;
}

/* Two agents 1 m apart on a 100 m line, facing each other. */
struct pair {
    struct vigil_path path;
    struct vigil_agent a, b;
    struct vigil_pose pa, pb;
};

static inline void pair_setup(struct pair *w, const struct vigil_wire_key *ka,
                              const struct vigil_wire_key *kb)
{
    w->path = line_path(100.0f);
    struct vigil_agent_cfg ca = base_cfg(1, &w->path), cb = base_cfg(2, &w->path);
    ca.key = ka;
    cb.key = kb;
    cb.dir0 = -1;
    cb.vmax = 0.25f;
    assert_int_equal(vigil_agent_init(&w->a, &ca), 0);
    assert_int_equal(vigil_agent_init(&w->b, &cb), 0);
    w->pa = (struct vigil_pose){40.0f, 0.0f, 5.0f};
    w->pb = (struct vigil_pose){41.0f, 0.0f, 5.0f};
    struct vigil_cmd cmd;
    assert_int_equal(vigil_agent_step(&w->a, 0, &w->pa, &cmd), 0);
    assert_int_equal(vigil_agent_step(&w->b, 0, &w->pb, &cmd), 0);
}

/* Deliver every frame x has to y; returns frames delivered. */
static inline int pump(struct vigil_agent *x, struct vigil_agent *y, uint32_t now)
{
    uint8_t buf[VIGIL_FRAME_MAX];
    int n, count = 0;
    while ((n = vigil_agent_tx(x, buf, sizeof buf, now)) > 0) {
        assert_int_equal(vigil_agent_rx(y, buf, (size_t)n, now), 0);
        count++;
        assert_true(count < 10);
    }
    assert_true(n == 0);
    return count;
}

/* Seal payload pl[0, n) as `kind` from `sender` (keyless). */
static inline int forge(uint8_t kind, uint16_t sender, uint32_t seq, const uint8_t *pl,
                        size_t n, uint8_t *out)
{
    int k = vigil_wire_seal(NULL, kind, sender, seq, pl, n, out, VIGIL_FRAME_MAX);
    assert_true(k > 0);
    return k;
}

#endif
