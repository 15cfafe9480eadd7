/*
 * host_sim/vigil_node.c - `vigil-node SCENARIO --id N [--lcm URL]`: one UAV's
 * firmware agent as its own process, stepped by the world (vigil-sim
 * --distributed) through the lockstep protocol of world.h. It builds its
 * agent exactly as the in-process world does (sim_agent.h), so the
 * distributed run computes the same thing.
 */
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "scenario.h"
#include "sim_agent.h"
#include "vigil/err.h"
#include "vigil_clock_t.h"
#include "vigil_done_t.h"
#include "vigil_frame_t.h"

#define RX_MAX 4096

struct node {
    const struct sim_scenario *sc;
    int slot, id;
    struct vigil_path path;
    struct vigil_agent ag;
    struct vigil_wire_key key;
    int started;
    lcm_t *lcm;
    vigil_frame_t *rx;   /* frames received, waiting for their tick */
    int nrx;
    vigil_clock_t clk;   /* the clock being waited on */
    int have_clk;
    int quit;
    int err;
};

static void on_rx(const lcm_recv_buf_t *rb, const char *chan, const vigil_frame_t *m,
                  void *user)
{
    (void)rb;
    (void)chan;
    struct node *n = user;
    if (m->dst != n->id || n->nrx >= RX_MAX)
        return;
    n->rx[n->nrx++] = *m;
}

static void on_clock(const lcm_recv_buf_t *rb, const char *chan, const vigil_clock_t *m,
                     void *user)
{
    (void)rb;
    (void)chan;
    struct node *n = user;
    if (m->quit) {
        n->quit = 1;
        return;
    }
    if (n->slot >= m->n || !m->active[n->slot])
        return;
    n->clk = *m;
    n->have_clk = 1;
}

/* Step once the clock and all its frames are in. Returns 1 if stepped. */
static int try_step(struct node *n)
{
    const vigil_clock_t *c = &n->clk;
    int s = n->slot, have = 0;
    for (int i = 0; i < n->nrx; i++)
        have += n->rx[i].tick == c->tick;
    if (have < c->nrx[s])
        return 0;
    uint32_t now = (uint32_t)(c->sim_us / 1000);
    if (!n->started) {
        struct vigil_agent_cfg cfg;
        sim_agent_cfg(n->sc, s, &n->path, &n->key, &cfg);
        int rc = vigil_agent_init(&n->ag, &cfg);
        if (rc != 0) {
            fprintf(stderr, "vigil-node %d: init: %s\n", n->id, vigil_strerror(rc));
            n->err = 1;
            return 1;
        }
        n->started = 1;
    }
    if (c->leave[s])
        vigil_agent_leave(&n->ag);
    if (c->speed[s] > 0.0f && vigil_agent_set_speed(&n->ag, c->speed[s]) != 0)
        n->err = 1;
    int keep = 0;
    for (int i = 0; i < n->nrx; i++) {
        if (n->rx[i].tick == c->tick && n->rx[i].len >= 0 && n->rx[i].len <= 255) {
            int rrc = vigil_agent_rx(&n->ag, n->rx[i].data, (size_t)n->rx[i].len, now);
            (void)rrc; /* rejections are counted in the agent's stats */
        }
        else if (n->rx[i].tick > c->tick)
            n->rx[keep++] = n->rx[i];
    }
    n->nrx = keep;
    if (c->det_id[s] > 0 &&
        vigil_agent_detect(&n->ag, (uint16_t)c->det_id[s], c->det_x[s], c->det_y[s], now) < 0)
        n->err = 1;
    struct vigil_pose pose = { c->x[s], c->y[s], c->z[s] };
    struct vigil_cmd cmd;
    int rc = vigil_agent_step(&n->ag, now, &pose, &cmd);
    if (rc != 0) {
        fprintf(stderr, "vigil-node %d: step: %s\n", n->id, vigil_strerror(rc));
        n->err = 1;
        return 1;
    }
    uint8_t buf[VIGIL_FRAME_MAX];
    int ntx = 0;
    for (int guard = 0; guard < 64; guard++) {
        int len = vigil_agent_tx(&n->ag, buf, sizeof buf, now);
        if (len <= 0)
            break;
        vigil_frame_t f;
        memset(&f, 0, sizeof f);
        f.sim_us = c->sim_us;
        f.tick = c->tick;
        f.src = n->id;
        f.len = len;
        memcpy(f.data, buf, (size_t)len);
        vigil_frame_t_publish(n->lcm, "VIGIL_TX", &f);
        ntx++;
    }
    const struct vigil_patrol_view *v = vigil_agent_view(&n->ag);
    const struct vigil_grid *g = vigil_agent_grid(&n->ag);
    const struct vigil_agent_stats *st = vigil_agent_stats(&n->ag);
    vigil_done_t d = { .tick = c->tick, .id = n->id, .ntx = ntx, .cx = cmd.x, .cy = cmd.y,
                       .cz = cmd.z, .speed = cmd.speed, .mode = (int8_t)cmd.mode,
                       .known = sim_known_mask(&n->ag), .rx_ok = (int32_t)st->rx_ok,
                       .rx_rejected = (int32_t)st->rx_rejected };
    if (v) {
        d.s = v->s;
        d.a = v->a;
        d.b = v->b;
        d.vmax = v->vmax;
        d.dir = v->dir;
    } else {
        d.vmax = n->sc->uav[n->slot].vmax;
    }
    if (g) {
        d.moves = (int32_t)vigil_grid_moves(g);
        d.home_moves = (int32_t)vigil_grid_home_moves(g);
    }
    vigil_done_t_publish(n->lcm, "VIGIL_DONE", &d);
    return 1;
}

int main(int argc, char **argv)
{
    const char *file = NULL, *url = NULL;
    int id = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--id") && i + 1 < argc)
            id = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--lcm") && i + 1 < argc)
            url = argv[++i];
        else if (!file && argv[i][0] != '-')
            file = argv[i];
        else {
            fprintf(stderr, "usage: vigil-node SCENARIO --id N [--lcm URL]\n");
            return 2;
        }
    }
    if (!file || id <= 0) {
        fprintf(stderr, "usage: vigil-node SCENARIO --id N [--lcm URL]\n");
        return 2;
    }
    static struct sim_scenario sc;
    char err[SIM_ERR_LEN];
    if (sim_scenario_load(&sc, file, err, sizeof err) != 0) {
        fprintf(stderr, "vigil-node: %s\n", err);
        return 1;
    }
    static struct node n;
    n.sc = &sc;
    n.id = id;
    n.slot = sim_scenario_slot(&sc, id);
    if (n.slot < 0) {
        fprintf(stderr, "vigil-node: %s: no [uav] with id %d\n", file, id);
        return 1;
    }
    float q;
    if (sim_build_path(&sc, &n.path, &q, err, sizeof err) != 0) {
        fprintf(stderr, "vigil-node: %s\n", err);
        return 1;
    }
    n.rx = calloc(RX_MAX, sizeof *n.rx);
    n.lcm = lcm_create(url);
    if (!n.rx || !n.lcm) {
        fprintf(stderr, "vigil-node %d: lcm_create(%s) failed\n", id, url ? url : "(default)");
        return 1;
    }
    char chan[32];
    snprintf(chan, sizeof chan, "VIGIL_RX_%d", id);
    vigil_frame_t_subscription_set_queue_capacity(
        vigil_frame_t_subscribe(n.lcm, chan, on_rx, &n), 0);
    vigil_clock_t_subscription_set_queue_capacity(
        vigil_clock_t_subscribe(n.lcm, "VIGIL_CLOCK", on_clock, &n), 0);
    int fd = lcm_get_fileno(n.lcm);
    time_t last = time(NULL);
    while (!n.quit && !n.err) {
        struct pollfd p = { fd, POLLIN, 0 };
        if (poll(&p, 1, 500) > 0) {
            lcm_handle(n.lcm);
            last = time(NULL);
        } else if (time(NULL) - last > 60) {
            fprintf(stderr, "vigil-node %d: no clock for 60 s, exiting\n", id);
            break;
        }
        if (n.have_clk && try_step(&n))
            n.have_clk = 0;
    }
    lcm_destroy(n.lcm);
    free(n.rx);
    return n.err ? 1 : 0;
}
