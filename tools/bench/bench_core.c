/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * bench_core - instruction counts of the patrol core's hot paths that are
 * not frames (those are in bench_wire): one-to-one division, a contact,
 * one agent step, one agent receive of a beacon, one agent transmit.
 */
#include "vigil/agent.h"

#define BENCH_NAME "bench_core"
#include "bench_ops.h"

static struct vigil_path path;
static struct vigil_agent ag0, ag, peer;
static struct vigil_patrol pat0, pat;
static struct vigil_patrol_view va, vb;
static uint8_t beacon[VIGIL_FRAME_MAX], txbuf[VIGIL_FRAME_MAX];
static int n_beacon;
static uint32_t now;

/* A back-and-forth path of 40 vertices, like a small coverage path. */
static void bench_setup(void)
{
    struct vigil_pt pts[40];
    for (int i = 0; i < 40; i++) {
        pts[i].x = (float)((i / 2) % 2 == 0 ? (i % 2) * 40 : 40 - (i % 2) * 40);
        pts[i].y = (float)(i / 2) * 4.0f;
    }
    if (vigil_path_init(&path, pts, 40) != 0) {
        bench_die("path");
    }
    struct vigil_agent_cfg c;
    memset(&c, 0, sizeof c);
    c.id = 1;
    c.mission = VIGIL_MISSION_PATROL;
    c.vmax = 0.5f;
    c.z = 5.0f;
    c.rcomm = 2.0f;
    c.path = &path;
    c.s0 = 100.0f;
    c.dir0 = 1;
    c.beacon_ms = 1000u;
    c.info_ms = 1000u;
    c.contact_ms = 3000u;
    struct vigil_agent_cfg d = c;
    d.id = 2;
    d.s0 = 101.0f;
    d.dir0 = -1;
    struct vigil_pose p = {0.0f, 0.0f, 5.0f};
    struct vigil_cmd cmd;
    if (vigil_agent_init(&ag0, &c) != 0 || vigil_agent_init(&peer, &d) != 0 ||
        vigil_agent_step(&ag0, 0, &p, &cmd) != 0 || vigil_agent_step(&peer, 0, &p, &cmd) != 0) {
        bench_die("agents");
    }
    n_beacon = vigil_agent_tx(&peer, beacon, sizeof beacon, 0);
    if (n_beacon <= 0) {
        bench_die("beacon");
    }
    struct vigil_patrol_cfg pc = {300.0f, 0.4f, 6.0f, 0.0f, 1, VIGIL_DIV_PAPER};
    if (vigil_patrol_init(&pat0, &pc, 120.0f, 1) != 0) {
        bench_die("patrol");
    }
    pat0.me.a = 60.0f;
    pat0.me.b = 121.0f;
    va = pat0.me;
    vb = va;
    vb.id = 2;
    vb.s = 121.5f;
    vb.a = 121.0f;
    vb.b = 200.0f;
    vb.vmax = 0.3f;
    vb.dir = -1;
}

static void prep_none(void) {}
static void prep_agent(void) { ag = ag0; now += 100u; }
static void prep_patrol(void) { pat = pat0; }

NOINLINE static void op_divide(void)
{
    float a, b;
    bench_sink = vigil_patrol_divide(&va, &vb, &a, &b) + (a < b);
}
NOINLINE static void op_contact(void) { bench_sink = vigil_patrol_contact(&pat, &vb); }
NOINLINE static void op_agent_step(void)
{
    struct vigil_pose p = {12.0f, 8.3f, 5.0f};
    struct vigil_cmd cmd;
    bench_sink = vigil_agent_step(&ag, now, &p, &cmd);
}
NOINLINE static void op_agent_rx(void)
{
    bench_sink = vigil_agent_rx(&ag, beacon, (size_t)n_beacon, now);
}
NOINLINE static void op_agent_tx(void)
{
    ag.last_beacon_ms = now - 2000u;
    bench_sink = vigil_agent_tx(&ag, txbuf, sizeof txbuf, now);
}

static const struct bench_op ops[] = {
    {"divide", "patrol_divide (Algorithm 2)", prep_none, op_divide},
    {"contact", "patrol_contact: validate view, divide, motion rule", prep_patrol, op_contact},
    {"agent_step", "agent_step on a 40-vertex path", prep_agent, op_agent_step},
    {"agent_rx", "agent_rx of a BEACON (open, decode, contact)", prep_agent, op_agent_rx},
    {"agent_tx", "agent_tx of a BEACON (encode, seal)", prep_agent, op_agent_tx},
};
#define N_OPS (sizeof ops / sizeof ops[0])

#include "bench_main.h"
