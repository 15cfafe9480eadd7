/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/world_respond.c - the world's side of the responders' record
 * (respond.h): what the record is told of the run, each tick's views of
 * the agents, its disturbances recorded, and the finished runs handed to
 * its report. respond.c sees the world only through these structs.
 */
#include <string.h>

#include "world.h"
#include "qemu_bridge.h"

int world_respond_open(struct world *w)
{
    int ids[SIM_MAX_INTRUDERS];
    for (int k = 0; k < w->n_in; k++)
        ids[k] = w->in[k].id;
    struct respond_cfg cfg = {
        .sc = w->sc, .n = w->n,
        .outdir = world_vigil_files(w) ? w->o.outdir : NULL, .suffix = w->o.suffix,
        .n_in = w->n_in, .in_id = ids,
    };
    return respond_init(&w->resp, &cfg, w->errmsg, sizeof w->errmsg) != 0 ? -1 : 0;
}

void world_respond_tick(struct world *w)
{
    struct respond *R = &w->resp;
    if (!R->on)
        return;
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        /* in-process the agent is read here, an emulated one's tick reply
         * brought it, a node's DONE brought it */
        int has = world_is_live(u) && (u->ag || u->qb || w->o.remote);
        if (has && u->qb)
            qb_respond(u->qb, &u->rs);
        else if (has && u->ag)
            respond_read(u->ag, R->in_id, R->n_in, &u->rs);
        R->view[i] = (struct resp_view){ has ? &u->rs : NULL, u->pos[0], u->pos[1] };
    }
    respond_tick(R, world_tick_s(w, w->tick), w->tick % w->sample_ticks == 0);
    for (int k = 0; k < R->n_dq; k++)
        world_add_dist(w, R->dq[k].kind, R->dq[k].uav);
    R->n_dq = 0;
}

static void run_view(const struct world *w, struct resp_run *v)
{
    memset(v, 0, sizeof *v);
    v->R = &w->resp;
    v->sc = w->sc;
    v->n = w->n;
    v->t_end = (double)w->nticks * w->sc->tick_ms / 1000.0;
    v->smp = w->smp;
    v->n_smp = w->n_smp;
    v->dist = w->dist;
    v->n_dist = w->n_dist;
    v->n_in = w->n_in;
    for (int k = 0; k < w->n_in; k++)
        v->in[k] = (struct resp_intruder){ w->in[k].id, w->in[k].t_appear, w->in[k].t_detect,
                                           w->in[k].bound };
}

void world_respond_report(const struct world *c, const struct world *nc, FILE *f, FILE *r)
{
    struct resp_run rc, rn, rt;
    run_view(c, &rc);
    if (nc)
        run_view(nc, &rn);
    if (c->twin)
        run_view(c->twin, &rt);
    respond_report(&rc, nc ? &rn : NULL, c->twin ? &rt : NULL, f, r);
}

void world_respond_timeline(const struct world *c, const struct world *nc, FILE *f)
{
    struct resp_run rc, rn;
    run_view(c, &rc);
    if (nc)
        run_view(nc, &rn);
    respond_write_timeline(&rc, nc ? &rn : NULL, f);
}
