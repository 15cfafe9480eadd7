/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/apps/vigil_node.c - `vigil-node SCENARIO --id N [--lcm URL]`: one UAV's
 * firmware agent as its own process, stepped by the world (vigil-sim
 * --distributed) through the lockstep protocol of lockstep.h. It builds its
 * agent exactly as the in-process world does (sim_agent.h), so the
 * distributed run computes the same thing. Its seed comes from the world's
 * clock. It exits 0 when the world says quit, 1 with a message when the
 * world goes silent for NODE_WORLD_GONE_S or never shows up.
 */
#include <poll.h>
#include <signal.h>
#include <unistd.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "scenario.h"
#include "sim_agent.h"
#include "vigil/err.h"
#include "vigil/version.h"
#include "vigil_clock_t.h"
#include "vigil_done_t.h"
#include "vigil_frame_t.h"
#include "vigil_hello_t.h"
#include "vigil_netframe_t.h"
#include "control_lcm.h"
#include "lockstep.h" /* sim_up_url, sim_file_hash, WORLD_NODE_WAIT_MS */

#define RX_MAX 4096            /* frames waiting for their tick */
/* No clock this long after one: the world is gone. Well above the world's
 * WORLD_NODE_WAIT_MS (lockstep.h): while the world waits out a lost node, the
 * others hear no clock, and must not take that for the world's death. */
#define NODE_WORLD_GONE_S 10
_Static_assert(NODE_WORLD_GONE_S * 1000 >= 2 * WORLD_NODE_WAIT_MS,
               "nodes must outwait the world's wait for a lost node");
#define NODE_FIRST_CLOCK_S 30  /* no clock at all this long: no world */
#define NODE_HELLO_MS 100      /* hello period until the world steps us */

struct node {
    struct sim_scenario *sc;
    int slot, id;
    struct vigil_path path;
    struct vigil_agent ag;
    struct vigil_wire_key key;
    int started;
    uint32_t boot;
    int stepped;         /* the world has stepped this node at least once */
    lcm_t *lcm;          /* world -> nodes */
    lcm_t *up;           /* nodes -> world */
    int64_t cfg_hash;
    vigil_frame_t *rx;   /* frames received, waiting for their tick */
    int nrx;
    struct ctl_node ctl; /* which clocks and frames it takes (control.h) */
    struct ctl_key ckey; /* --control-key */
    struct ctl_counts refused;
    int other_hash;      /* heard clocks of a world with another scenario file */
    vigil_clock_t clk;   /* the clock being waited on */
    int have_clk;
    int any_clk;
    int quit;
    int err;
    vigil_done_t done;   /* the answer being built */
    vigil_netframe_t f;  /* a frame beyond the inline ones */
    float last_vmax;     /* vmax without a patrol view (grid search) */
};

static void on_rx(const lcm_recv_buf_t *rb, const char *chan, const vigil_netframe_t *nm,
                  void *user)
{
    (void)rb;
    (void)chan;
    struct node *n = user;
    const vigil_frame_t *m = &nm->frame;
    int kind = -1;
    if (!CTL_TAG_OK(&n->ckey, ctl_tag_netframe, nm))
        kind = CTL_TAG;
    else if (m->dst != n->id)
        kind = CTL_SLOT;
    else if (m->len < 0 || m->len > 255)
        kind = CTL_MALFORMED;
    else {
        int rc = ctl_node_frame(&n->ctl, nm->run_id, m->tick);
        if (rc < 0)
            kind = -1 - rc;
        else if (n->nrx >= RX_MAX)
            kind = CTL_FULL;
    }
    if (kind >= 0) {
        ctl_count(&n->refused, kind);
        return;
    }
    n->rx[n->nrx++] = *m;
}

static void on_clock(const lcm_recv_buf_t *rb, const char *chan, const vigil_clock_t *m,
                     void *user)
{
    (void)rb;
    (void)chan;
    struct node *n = user;
    if (!CTL_TAG_OK(&n->ckey, ctl_tag_clock, m)) {
        ctl_count(&n->refused, CTL_TAG);
        return;
    }
    int s = n->slot, in = s < m->n && m->n <= 64;
    int a = ctl_node_clock(&n->ctl, m->run_id, m->cfg_hash, m->tick, in && m->active[s],
                           in ? m->boot[s] : 0, in ? m->nonce[s] : 0, m->quit);
    if (a < 0) {
        ctl_count(&n->refused, -1 - a);
        if (-1 - a == CTL_HASH)
            n->other_hash = 1;
        return;
    }
    n->any_clk = 1; /* a clock of its world: the world is alive */
    if (a == CTL_EXIT) {
        n->quit = 1;
        return;
    }
    if (a == CTL_STEP) {
        n->clk = *m;
        n->have_clk = 1;
    }
}

static int emit(void *user, const uint8_t *frame, int len)
{
    struct node *n = user;
    vigil_done_t *d = &n->done;
    if (d->ntx >= CTL_MAX_TX) {
        fprintf(stderr, "vigil-node %d: more than %d frames in one tick (CTL_MAX_TX)\n",
                n->id, CTL_MAX_TX);
        n->err = 1;
        return -1;
    }
    if (d->nin < 4) {
        memcpy(d->in[d->nin], frame, (size_t)len);
        d->inlen[d->nin++] = (int16_t)len;
    } else {
        vigil_netframe_t *nf = &n->f;
        vigil_frame_t *f = &nf->frame;
        memset(nf, 0, sizeof *nf);
        nf->run_id = n->ctl.run;
        f->sim_us = n->clk.sim_us;
        f->tick = n->clk.tick;
        f->src = n->id;
        f->dst = d->ntx; /* index of the frame in its tick */
        f->len = len;
        memcpy(f->data, frame, (size_t)len);
        if (n->ckey.on)
            nf->tag = ctl_tag_netframe(&n->ckey, nf);
        if (vigil_netframe_t_publish(n->up, "VIGIL_TX", nf) != 0)
            return -1;
    }
    d->ntx++;
    return 0;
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
    if (!n->started || (uint32_t)c->boot[s] != n->boot) {
        /* the world is the one source of configuration: its seed */
        n->sc->seed = (uint64_t)c->seed;
        n->boot = (uint32_t)c->boot[s];
        n->last_vmax = n->sc->uav[s].vmax;
        int rc = sim_agent_boot(&n->ag, n->sc, s, &n->path, &n->key, n->boot);
        if (rc != 0) {
            fprintf(stderr, "vigil-node %d: init: %s\n", n->id, vigil_strerror(rc));
            n->err = 1;
            return 1;
        }
        n->started = 1;
    }
    if (sim_agent_cmds(&n->ag, c->leave[s], c->speed[s]) != 0) {
        fprintf(stderr, "vigil-node %d: speed %g refused\n", n->id, (double)c->speed[s]);
        n->err = 1;
        return 1;
    }
    int keep = 0;
    for (int i = 0; i < n->nrx; i++) {
        if (n->rx[i].tick == c->tick && n->rx[i].len >= 0 && n->rx[i].len <= 255) {
            int rrc = vigil_agent_rx(&n->ag, n->rx[i].data, (size_t)n->rx[i].len, now);
            (void)rrc; /* rejections are counted in the agent's stats */
        } else if (n->rx[i].tick > c->tick) {
            n->rx[keep++] = n->rx[i];
        }
    }
    n->nrx = keep;
    vigil_done_t *d = &n->done;
    memset(d, 0, sizeof *d);
    d->tick = c->tick;
    d->id = n->id;
    d->boot = (int32_t)n->boot;
    struct vigil_pose pose = { c->x[s], c->y[s], c->z[s] };
    struct sim_view v = { .vmax = c->speed[s] > 0.0f ? c->speed[s] : n->last_vmax };
    const char *what = "";
    int rc = sim_agent_step(&n->ag, now, &pose, c->det_id[s], c->det_x[s], c->det_y[s],
                            emit, n, &v, &what);
    if (rc != 0) {
        fprintf(stderr, "vigil-node %d: %s: %s\n", n->id, what, vigil_strerror(rc));
        n->err = 1;
        return 1;
    }
    n->last_vmax = v.vmax;
    d->cx = v.cmd.x;
    d->cy = v.cmd.y;
    d->cz = v.cmd.z;
    d->speed = v.cmd.speed;
    d->mode = (int8_t)v.cmd.mode;
    d->s = v.s;
    d->a = v.a;
    d->b = v.b;
    d->vmax = v.vmax;
    d->dir = v.dir;
    d->known = v.known;
    d->rx_ok = (int32_t)v.rx_ok;
    d->rx_rejected = (int32_t)v.rx_rej;
    d->moves = (int32_t)v.moves;
    d->home_moves = (int32_t)v.home_moves;
    d->run_id = n->ctl.run;
    d->nonce = n->ctl.nonce;
    for (int k = 0; k < CTL_N; k++)
        d->refused[k] = (int64_t)n->refused.n[k];
    if (n->ckey.on)
        d->tag = ctl_tag_done(&n->ckey, d);
    ctl_node_stepped(&n->ctl, c->tick, c->boot[s]);
    if (vigil_done_t_publish(n->up, "VIGIL_DONE", d) != 0) {
        fprintf(stderr, "vigil-node %d: publish VIGIL_DONE failed\n", n->id);
        n->err = 1;
    }
    n->stepped = 1;
    return 1;
}

/* The world has gone quiet: say so and exit 1 (async-signal-safe: write
 * and _exit only; the message is built before any signal can come). */
static char gone_msg[160];
static size_t gone_len;

static void on_gone(int sig)
{
    (void)sig;
    if (write(2, gone_msg, gone_len) < 0)
        _exit(1);
    _exit(1);
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

/* The usage on f; --help prints it to stdout and exits 0, a wrong command
 * line to stderr (after a message naming what is wrong) and exits 2. */
static void usage(FILE *f, int status)
{
    fprintf(f, "usage: vigil-node SCENARIO --id N --lcm URL (or LCM_DEFAULT_URL) "
               "[--control-key FILE]\n"
               "       vigil-node --help | --version\n");
    exit(status);
}

int main(int argc, char **argv)
{
    const char *file = NULL, *url = NULL, *keyfile = NULL;
    int id = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h"))
            usage(stdout, 0);
        else if (!strcmp(argv[i], "--version")) {
            printf("vigil-node %s\n", VIGIL_VERSION_STRING);
            return 0;
        } else if (!strcmp(argv[i], "--id") && i + 1 < argc) {
            char *e;
            const char *s = argv[++i];
            long v = strtol(s, &e, 10);
            if (*s == '\0' || *e != '\0' || v < 1 || v > 65534) {
                fprintf(stderr, "vigil-node: --id '%s': expected a UAV id in 1 .. 65534\n", s);
                usage(stderr, 2);
            }
            id = (int)v;
        }
        else if (!strcmp(argv[i], "--lcm") && i + 1 < argc)
            url = argv[++i];
        else if (!strcmp(argv[i], "--control-key") && i + 1 < argc)
            keyfile = argv[++i];
        else if (!file && argv[i][0] != '-')
            file = argv[i];
        else {
            if (!strcmp(argv[i], "--id") || !strcmp(argv[i], "--lcm") ||
                !strcmp(argv[i], "--control-key"))
                fprintf(stderr, "vigil-node: option '%s' needs a value\n", argv[i]);
            else if (argv[i][0] == '-')
                fprintf(stderr, "vigil-node: unknown option '%s'\n", argv[i]);
            else
                fprintf(stderr, "vigil-node: '%s': one scenario only\n", argv[i]);
            usage(stderr, 2);
        }
    }
    /* --lcm, or LCM_DEFAULT_URL: a udpm URL (the nodes' replies go to port + 1) */
    if (!url)
        url = getenv("LCM_DEFAULT_URL");
    if (!file || id <= 0 || !url) {
        fprintf(stderr, "vigil-node: %s\n", !file ? "no scenario file given"
                : id <= 0 ? "--id N (N >= 1) is required" : "no --lcm URL and no LCM_DEFAULT_URL");
        usage(stderr, 2);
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
    if (n.slot >= SIM_MAX_NODES) {
        fprintf(stderr, "vigil-node: %s: UAV %d is slot %d; a distributed run takes the "
                "first %d\n", file, id, n.slot, SIM_MAX_NODES);
        return 1;
    }
    n.last_vmax = sc.uav[n.slot].vmax;
    float q;
    if (sim_build_path(&sc, &n.path, &q, err, sizeof err) != 0) {
        fprintf(stderr, "vigil-node: %s\n", err);
        return 1;
    }
    n.cfg_hash = sim_file_hash(file);
    int64_t nonce;
    if (ctl_random_id(&nonce) != 0) {
        fprintf(stderr, "vigil-node %d: no random source for its nonce (/dev/urandom)\n", id);
        return 1;
    }
    ctl_node_init(&n.ctl, n.cfg_hash, nonce);
    if (keyfile && ctl_key_load(keyfile, &n.ckey, err, sizeof err) != 0) {
        fprintf(stderr, "vigil-node %d: %s\n", id, err);
        return 2;
    }
    char upurl[512];
    if (sim_up_url(url, upurl, sizeof upurl) != 0) {
        fprintf(stderr, "vigil-node %d: --lcm %s: expected udpm://ADDR:PORT...\n", id, url);
        return 2;
    }
    n.rx = calloc(RX_MAX, sizeof *n.rx);
    n.lcm = lcm_create(url);
    n.up = lcm_create(upurl);
    if (!n.rx || !n.lcm || !n.up) {
        fprintf(stderr, "vigil-node %d: lcm_create(%s) failed\n", id, n.lcm ? upurl : url);
        return 1;
    }
    char chan[32];
    snprintf(chan, sizeof chan, "VIGIL_RX_%d", id);
    vigil_netframe_t_subscription_set_queue_capacity(
        vigil_netframe_t_subscribe(n.lcm, chan, on_rx, &n), 0);
    vigil_clock_t_subscription_set_queue_capacity(
        vigil_clock_t_subscribe(n.lcm, "VIGIL_CLOCK", on_clock, &n), 0);
    int fd = lcm_get_fileno(n.lcm);
    double start = now_s(), last = start, hello = 0, armed = 0;
    vigil_hello_t h = { .id = id, .cfg_hash = n.cfg_hash, .nonce = nonce };
    if (n.ckey.on)
        h.tag = ctl_tag_hello(&n.ckey, &h);
    snprintf(gone_msg, sizeof gone_msg, "vigil-node %d: no clock from the world for %d s: "
             "the world has stopped; exiting\n", id, NODE_WORLD_GONE_S);
    gone_len = strlen(gone_msg);
    signal(SIGALRM, on_gone);
    while (!n.quit && !n.err) {
        double t = now_s();
        if (n.stepped) {
            /* lockstep: block in LCM (no poll per tick); a watchdog re-armed
             * once a second while messages come ends us when they stop */
            if (t - armed >= 1.0) {
                alarm(NODE_WORLD_GONE_S + 1); /* >= NODE_WORLD_GONE_S of silence */
                armed = t;
            }
            if (lcm_handle(n.lcm) != 0) {
                fprintf(stderr, "vigil-node %d: lcm_handle failed\n", id);
                n.err = 1;
            }
        } else {
            if (t - hello >= NODE_HELLO_MS / 1000.0) {
                vigil_hello_t_publish(n.up, "VIGIL_HELLO", &h);
                hello = t;
            }
            struct pollfd p = { fd, POLLIN, 0 };
            if (poll(&p, 1, NODE_HELLO_MS) > 0) {
                lcm_handle(n.lcm);
                if (n.any_clk)
                    last = now_s();
            } else if (n.any_clk && t - last > NODE_WORLD_GONE_S) {
                on_gone(0);
            } else if (!n.any_clk && t - start > NODE_FIRST_CLOCK_S) {
                if (n.other_hash)
                    fprintf(stderr, "vigil-node %d: in %d s only a world that loaded another "
                            "scenario file than %s was heard (its hash differs); exiting\n",
                            id, NODE_FIRST_CLOCK_S, file);
                else
                    fprintf(stderr, "vigil-node %d: no world clock in %d s (is vigil-sim "
                            "--distributed running on %s?); exiting\n", id,
                            NODE_FIRST_CLOCK_S, url);
                n.err = 1;
            }
        }
        if (n.have_clk && !n.err && try_step(&n))
            n.have_clk = 0;
    }
    alarm(0);
    if (ctl_total(&n.refused) > 0) {
        fprintf(stderr, "vigil-node %d: refused ", id);
        ctl_print(stderr, &n.refused);
        fprintf(stderr, "\n");
    }
    lcm_destroy(n.up);
    lcm_destroy(n.lcm);
    free(n.rx);
    return n.err ? 1 : 0;
}
