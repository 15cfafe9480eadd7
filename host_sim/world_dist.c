/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/world_dist.c - the world's side of the lockstep protocol with
 * vigil-node processes (lockstep.h, docs/design/distributed.md): HELLOs
 * admit UAVs to shards (one node process, one nonce, many UAVs), then each
 * tick one VIGIL_RX batch per shard and one clock with a block per shard
 * go out, one DONE per shard comes back; a shard that does not answer in
 * time loses its UAVs. The rules are control.c's.
 */
#include <limits.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "world.h"
#include "control_lcm.h"
#include "qemu_bridge.h"
#include "vigil_event_t.h"

/* Frame k of what UAV slot sent this tick, staged for the radio (step 5);
 * the store grows as needed. */
void world_stage_tx(struct world *w, int slot, int k, const uint8_t *data, int len)
{
    struct wuav *u = &w->u[slot];
    if (k >= u->capstx) {
        int cap = u->capstx ? 2 * u->capstx : 8;
        while (cap <= k)
            cap *= 2;
        u->stx = realloc(u->stx, (size_t)cap * sizeof *u->stx);
        if (!u->stx)
            abort();
        memset(u->stx + u->capstx, 0, (size_t)(cap - u->capstx) * sizeof *u->stx);
        u->capstx = cap;
    }
    u->stx[k][0] = (uint8_t)len;
    memcpy(&u->stx[k][1], data, (size_t)len);
    if (k >= u->nstx)
        u->nstx = k + 1;
    u->gotstx++;
}

/* A refused message: counted against the UAV it names, or the run's. */
static void refuse(struct world *w, int slot, int kind)
{
    ctl_count(slot >= 0 ? &w->u[slot].ref : &w->refused, kind);
}

static int slot_of_id(const struct world *w, int32_t id)
{
    return id >= 1 && id <= 65534 ? w->slot_of[id] : -1;
}

/* The first slot a message names, for counting a refusal of the whole. */
static int first_slot(const struct world *w, const int32_t *ids, int n)
{
    return n > 0 ? slot_of_id(w, ids[0]) : -1;
}

#define GROW(p, cap, need)                                                       \
    ((need) <= (cap) ? 0 : grow_to((void **)&(p), &(cap), (need), sizeof *(p)))
static int grow_to(void **p, int *cap, int need, size_t el)
{
    int c = *cap ? *cap : 16;
    while (c < need)
        c *= 2;
    void *q = realloc(*p, (size_t)c * el);
    if (!q)
        abort(); /* the harness's own memory: nothing sensible to do */
    *p = q;
    *cap = c;
    return 0;
}

/* "1-3,5" of a HELLO's ids, cut to fit. */
static void fmt_ids(char *out, size_t cap, const int32_t *id, int n)
{
    size_t o = 0;
    out[0] = 0;
    for (int k = 0; k < n && o + 1 < cap;) {
        int j = k;
        while (j + 1 < n && id[j + 1] == id[j] + 1)
            j++;
        int r = j > k ? snprintf(out + o, cap - o, "%s%d-%d", o ? "," : "", (int)id[k], (int)id[j])
                      : snprintf(out + o, cap - o, "%s%d", o ? "," : "", (int)id[k]);
        if (r < 0 || (size_t)r >= cap - o) {
            out[o] = 0;
            break;
        }
        o += (size_t)r;
        k = j + 1;
    }
}

/* The shard of a nonce, created on its first admission. */
static int shard_of(struct world *w, int64_t nonce, const int32_t *ids, int n)
{
    for (int k = 0; k < w->n_sh; k++)
        if (w->sh[k].nonce == nonce)
            return k;
    GROW(w->sh, w->cap_sh, w->n_sh + 1);
    struct wshard *s = &w->sh[w->n_sh];
    memset(s, 0, sizeof *s);
    s->nonce = nonce;
    fmt_ids(s->uavs, sizeof s->uavs, ids, n);
    s->first = w->n;
    for (int k = 0; k < n; k++) {
        int slot = slot_of_id(w, ids[k]);
        if (slot >= 0 && slot < s->first)
            s->first = slot;
    }
    return w->n_sh++;
}

static void on_hello(const lcm_recv_buf_t *rb, const char *chan, void *user)
{
    (void)chan;
    struct world *w = user;
    static vigil_hello_t m;
    int t = ctl_dec_hello(rb, &w->ckey, &m, &w->cscratch);
    if (t <= 0) {
        refuse(w, -1, t < 0 ? CTL_MALFORMED : CTL_TAG);
        return;
    }
    /* admission is per UAV: each one it names is taken or refused alone */
    for (int k = 0; k < m.n; k++) {
        int slot = slot_of_id(w, m.id[k]);
        if (slot < 0) {
            refuse(w, -1, CTL_SLOT);
            continue;
        }
        struct wuav *u = &w->u[slot];
        /* a UAV whose emulator was lost rejoins by its restart, not by a new node */
        struct ctl_slot cs = { .live = world_is_live(u), .lost = u->lost && !u->emu_lost,
                               .started = w->started, .nonce = u->nonce };
        int a = ctl_world_hello(&cs, w->run_id, w->cfg_hash, m.run_id, m.cfg_hash, m.nonce);
        if (a < 0) {
            refuse(w, slot, -1 - a);
            if (-1 - a == CTL_HASH && !w->started)
                w->bad_hello = m.id[k]; /* named if that slot never starts */
            continue;
        }
        if (a == CTL_ADMIT) {
            u->nonce = m.nonce;
            u->shard = shard_of(w, m.nonce, m.id, m.n);
            u->has_hello = 1;
            w->sh_dirty = 1;
            if (w->started) /* its node was lost; a new one rejoins */
                u->rejoin = 1;
        }
    }
    vigil_hello_t_decode_cleanup(&m);
}

/* The tick of the window (0: its first) from which DONE m says the node
 * lost the emulator of UAV slot (no entry of it from then on), or INT_MAX. */
static int lost_from(const struct world *w, const vigil_done_t *m, int slot)
{
    for (int j = 0; j < m->nlost; j++)
        if (slot_of_id(w, m->lost_id[j]) == slot)
            return m->lost_tick[j] - w->win_start;
    return INT_MAX;
}

/* Does DONE m step UAV slot at tick t of the window? */
static int steps(const struct world *w, const vigil_done_t *m, int slot, int t)
{
    return world_is_live(&w->u[slot]) && t < lost_from(w, m, slot);
}

/* The emulators a DONE says its node lost: emulated UAVs (--target) of
 * the shard, live, each once, at a tick of the window. -1 or a kind. */
static int lost_check(struct world *w, const struct wshard *s, const vigil_done_t *m, int *at)
{
    for (int j = 0; j < m->nlost; j++) {
        int slot = slot_of_id(w, m->lost_id[j]);
        *at = slot;
        if (slot < 0 || w->u[slot].shard != s - w->sh)
            return CTL_SLOT;
        if (!w->o.target || !qb_selected(w->o.target, m->lost_id[j]) ||
            !world_is_live(&w->u[slot]) || m->lost_tick[j] < w->win_start ||
            m->lost_tick[j] > w->win_end)
            return CTL_MALFORMED;
        for (int q = 0; q < j; q++)
            if (m->lost_id[q] == m->lost_id[j])
                return CTL_MALFORMED;
    }
    return -1;
}

/* The checks of one DONE against the shard it claims to come from: every
 * UAV the clock made active, in the clock's order, each of its boot, its
 * frames and state well-formed and plausible. Returns -1 (take it) or a
 * kind, with *at the slot it is counted against. */
static int done_check(struct world *w, const struct wshard *s, const vigil_done_t *m, int *at)
{
    int nev = w->resp.on ? w->n_in : 0, nstep = w->win_end - w->win_start + 1;
    *at = first_slot(w, m->id, m->n);
    if (m->nev != nev || m->nlife != m->n * nev || m->nstep != nstep || m->rej[0] != 0 ||
        m->nverd != s->nverd)
        return CTL_MALFORMED;
    for (int f = 0; f < m->nverd; f++)
        if (m->verd[f] > 1 || m->verd[f] < -31)
            return CTL_MALFORMED;
    for (int c = 1; c < 32; c++)
        if (m->rej[c] < 0)
            return CTL_MALFORMED;
    int lk = lost_check(w, s, m, at);
    if (lk >= 0)
        return lk;
    *at = first_slot(w, m->id, m->n);
    int nf = 0, nb = 0, k = 0;
    for (int t = 0; t < nstep; t++)
        for (int j = 0; j < s->n_slot; j++) {
            int slot = s->slot[j];
            struct wuav *u = &w->u[slot];
            if (!steps(w, m, slot, t))
                continue;
            if (k == m->n)
                return CTL_MALFORMED; /* one it was to step is missing */
            int got = slot_of_id(w, m->id[k]);
            if (got != slot) {
                *at = got;
                /* a UAV of another shard, or none */
                return got < 0 || w->u[got].shard != s - w->sh ? CTL_SLOT : CTL_MALFORMED;
            }
            *at = slot;
            if (m->boot[k] != (int32_t)u->boot)
                return CTL_BOOT;
            if (m->ntx[k] < 0 || m->ntx[k] > CTL_MAX_TX)
                return CTL_MALFORMED;
            for (int f = nf; f < nf + m->ntx[k]; f++) {
                if (f >= m->nframe || m->flen[f] < 0 || m->flen[f] > RADIO_FRAME_MAX)
                    return CTL_MALFORMED;
                nb += m->flen[f];
            }
            nf += m->ntx[k];
            float vcap = u->vmax_cap > u->vmax ? u->vmax_cap : u->vmax;
            if (ctl_world_done_state(&w->bounds, vcap, m->cx[k], m->cy[k], m->cz[k],
                                     m->speed[k], m->mode[k], m->s[k], m->a[k], m->b[k],
                                     m->vmax[k], m->dir[k]) != 0 ||
                m->rphase[k] < 0 || m->rphase[k] > 2)
                return CTL_IMPLAUSIBLE;
            for (int e = 0; e < nev; e++)
                if (m->life[k * nev + e] < -1)
                    return CTL_IMPLAUSIBLE;
            k++;
        }
    if (k != m->n) { /* more than it was to step */
        *at = slot_of_id(w, m->id[k]);
        return *at >= 0 && w->u[*at].shard != s - w->sh ? CTL_SLOT : CTL_MALFORMED;
    }
    return nf == m->nframe && nb == m->nbytes ? -1 : CTL_MALFORMED;
}

/* A DONE taken: the shard keeps it for the window's ticks (m is emptied),
 * with where each entry's frames start. */
static void take_done(struct world *w, struct wshard *s, vigil_done_t *m)
{
    s->got_done = 1;
    for (int c = 1; c < 32; c++) /* its agents' refusals, by cause, as in-process */
        w->rej_code[c] += (uint64_t)m->rej[c];
    /* the tampering medium: each delivery's verdict, counted as in-process
     * (world_deliver); a replay request the node filled is a replay made */
    for (int f = 0; f < m->nverd; f++) {
        int v = m->verd[f], kind = s->rkind[f];
        if (v == 1)
            continue; /* not delivered: no frame to replay */
        if (s->rflip[f] && v == 0)
            w->rx_corrupt_ok++;
        if (kind == TAMPER_REPLAY)
            tamper_replayed(&w->tamper);
        if (kind != TAMPER_NONE)
            tamper_result(&w->tamper, slot_of_id(w, s->rdst[f]), kind, NULL, 0, v);
    }
    for (int c = 0; c < CTL_N; c++)
        if (m->refused[c] > s->node_ref[c])
            s->node_ref[c] = m->refused[c];
    if (s->have_dm)
        vigil_done_t_decode_cleanup(&s->dm);
    s->dm = *m;
    memset(m, 0, sizeof *m);
    s->have_dm = 1;
    if (s->dm.n + 1 > s->cap_e) {
        int c = s->cap_e ? s->cap_e : 16;
        while (c < s->dm.n + 1)
            c *= 2;
        s->f0 = realloc(s->f0, (size_t)c * sizeof *s->f0);
        s->b0 = realloc(s->b0, (size_t)c * sizeof *s->b0);
        if (!s->f0 || !s->b0)
            abort();
        s->cap_e = c;
    }
    int f = 0, off = 0;
    for (int k = 0; k < s->dm.n; k++) {
        s->f0[k] = f;
        s->b0[k] = off;
        for (int j = 0; j < s->dm.ntx[k]; j++, f++)
            off += s->dm.flen[f];
    }
    /* each tick's entries (done_check's walk: fewer after a lost emulator) */
    GROW(s->tk0, s->cap_tk, s->dm.nstep + 1);
    int k = 0;
    for (int t = 0; t < s->dm.nstep; t++) {
        s->tk0[t] = k;
        for (int j = 0; j < s->n_slot; j++)
            k += steps(w, &s->dm, s->slot[j], t);
    }
    s->tk0[s->dm.nstep] = k;
}

/* Its node lost the emulator of UAV slot i: a silent failure now, as an
 * in-process emulator's loss (world_target_lost). */
static void emulator_lost(struct world *w, int i)
{
    struct wuav *u = &w->u[i];
    world_mark_lost(w, i);
    u->nstx = u->gotstx = 0;
    u->emu_lost = 1;
    fprintf(stderr, "vigil-sim: t = %.1f s: emulated UAV %d: its vigil-node lost the "
            "emulator: UAV %d lost (silent failure)\n", u->t_lost, w->sc->uav[i].id,
            w->sc->uav[i].id);
}

/* Tick t of the window (0: its first) from the shard's DONE: each UAV's
 * frames staged for the radio, its state taken, as its step in-process. */
static void play_tick(struct world *w, struct wshard *s, int t)
{
    const vigil_done_t *m = &s->dm;
    int nstep = w->win_end - w->win_start + 1, nev = m->nev;
    if (!s->have_dm || !s->got_done || m->nstep != nstep)
        return;
    for (int j = 0; j < m->nlost; j++)
        if (m->lost_tick[j] == w->tick)
            emulator_lost(w, slot_of_id(w, m->lost_id[j]));
    for (int k = s->tk0[t]; k < s->tk0[t + 1]; k++) {
        int slot = slot_of_id(w, m->id[k]);
        struct wuav *u = &w->u[slot];
        if (!world_is_live(u))
            continue;
        u->nstx = u->gotstx = 0;
        for (int j = 0, f = s->f0[k], off = s->b0[k]; j < m->ntx[k]; j++, f++) {
            world_stage_tx(w, slot, j, m->data + off, m->flen[f]);
            off += m->flen[f];
        }
        struct sim_view v = {
            .cmd = { m->cx[k], m->cy[k], m->cz[k], m->speed[k], (uint8_t)m->mode[k] },
            .s = m->s[k], .a = m->a[k], .b = m->b[k], .vmax = m->vmax[k], .dir = m->dir[k],
            .known = m->known[k], .moves = (uint32_t)m->moves[k],
            .home_moves = (uint32_t)m->home_moves[k], .rx_ok = (uint32_t)m->rx_ok[k],
            .rx_rej = (uint32_t)m->rx_rejected[k],
        };
        world_take_view(u, &v);
        struct resp_agent *rs = &u->rs;
        for (int e = 0; e < SIM_MAX_INTRUDERS; e++)
            rs->life[e] = e < nev ? m->life[k * nev + e] : -1;
        rs->phase = m->rphase[k];
        rs->ev = (uint16_t)m->rev[k];
        rs->claims = (uint32_t)m->claims[k];
        rs->resolved = (uint32_t)m->resolved[k];
        rs->yielded = (uint32_t)m->yielded[k];
    }
}

static void on_done(const lcm_recv_buf_t *rb, const char *chan, void *user)
{
    (void)chan;
    struct world *w = user;
    static vigil_done_t m;
    int t = ctl_dec_done(rb, &w->ckey, &m, &w->cscratch);
    if (t <= 0) {
        refuse(w, -1, t < 0 ? CTL_MALFORMED : CTL_TAG);
        return;
    }
    /* the key, the run, the tick, the node admitted for these UAVs, once,
     * for exactly the UAVs it was to step, well-formed, plausible:
     * anything else is refused whole and counted (a late DONE of a node
     * declared lost lands here too) */
    int kind = -1, at = first_slot(w, m.id, m.n);
    struct wshard *s = NULL;
    for (int k = 0; k < w->n_sh && !s; k++)
        if (w->sh[k].nonce == m.nonce && w->sh[k].n_slot > 0)
            s = &w->sh[k];
    if (m.run_id != w->run_id)
        kind = CTL_RUN;
    else if (m.tick != w->win_start || w->tick != w->win_start)
        kind = m.tick < w->win_start ? CTL_STALE : CTL_SEQUENCE;
    else if (!s || s->want == 0)
        kind = CTL_BOOT; /* from a node not admitted for them, or none to step */
    else if (s->got_done)
        kind = CTL_DUPLICATE;
    else
        kind = done_check(w, s, &m, &at);
    if (kind >= 0)
        refuse(w, at, kind);
    else
        take_done(w, s, &m);
    vigil_done_t_decode_cleanup(&m);
}

/* Where a DONE's setpoint may be: the area and every start, a metre
 * around; the highest altitude any UAV is given; the path's length; the
 * highest speed the scenario gives each UAV. */
static void done_bounds(struct world *w)
{
    const struct sim_scenario *sc = w->sc;
    struct ctl_bounds *b = &w->bounds;
    b->x0 = sc->area.x0;
    b->y0 = sc->area.y0;
    b->x1 = sc->area.x1;
    b->y1 = sc->area.y1;
    b->z_max = sc->a_max > sc->z ? sc->a_max : sc->z;
    for (int i = 0; i < w->n; i++) {
        float p[3];
        sim_start_pose(sc, i, &w->path, p);
        b->x0 = p[0] < b->x0 ? p[0] : b->x0;
        b->y0 = p[1] < b->y0 ? p[1] : b->y0;
        b->x1 = p[0] > b->x1 ? p[0] : b->x1;
        b->y1 = p[1] > b->y1 ? p[1] : b->y1;
        b->z_max = p[2] > b->z_max ? p[2] : b->z_max;
        b->z_max = sc->uav[i].z > b->z_max ? sc->uav[i].z : b->z_max;
        w->u[i].vmax_cap = sc->uav[i].vmax;
    }
    for (int e = 0; e < sc->n_ev; e++) {
        const struct sim_event *ev = &sc->ev[e];
        int slot = ev->kind == SIM_EV_SPEED ? slot_of_id(w, ev->uav) : -1;
        if (slot >= 0 && ev->speed > w->u[slot].vmax_cap)
            w->u[slot].vmax_cap = ev->speed;
    }
    b->x0 -= 1.0f;
    b->y0 -= 1.0f;
    b->x1 += 1.0f;
    b->y1 += 1.0f;
    b->z_max += 1.0f;
    b->path_len = w->grid ? 0.0f : vigil_path_length(&w->path);
    b->n_modes = VIGIL_CMD_DONE + 1;
}

int world_dist_open(struct world *w)
{
    const struct world_opts *o = &w->o;
    w->cfg_hash = sim_file_hash(w->sc->file);
    if (ctl_random_id(&w->run_id) != 0) {
        snprintf(w->errmsg, sizeof w->errmsg, "no random source for the run id "
                 "(/dev/urandom)");
        return -1;
    }
    if (o->control_key &&
        ctl_key_load(o->control_key, &w->ckey, w->errmsg, sizeof w->errmsg) != 0)
        return -1;
    done_bounds(w);
    /* test only: windows this many ticks longer than the range bound
     * (tests/sim/test_windows.sh shows that the outputs then differ) */
    const char *extra = getenv("VIGIL_WINDOW_EXTRA");
    w->win_extra = extra ? atoi(extra) : 0;
    w->win_local = sim_radio_gate_only(w->sc);
    w->win_start = w->win_end = -1;
    vigil_clock_t *c = &w->clk;
    size_t n = (size_t)w->n;
    c->nonce = calloc(n, sizeof *c->nonce);
    c->nrx = calloc(n, sizeof *c->nrx);
    c->first = calloc(n, sizeof *c->first);
    c->count = calloc(n, sizeof *c->count);
    c->id = calloc(n, sizeof *c->id);
    c->active = calloc(n, sizeof *c->active);
    c->boot = calloc(n, sizeof *c->boot);
    c->x = calloc(n, sizeof *c->x);
    c->y = calloc(n, sizeof *c->y);
    c->z = calloc(n, sizeof *c->z);
    c->det_id = calloc(n, sizeof *c->det_id);
    c->det_x = calloc(n, sizeof *c->det_x);
    c->det_y = calloc(n, sizeof *c->det_y);
    c->speed = calloc(n, sizeof *c->speed);
    c->leave = calloc(n, sizeof *c->leave);
    if (!c->nonce || !c->nrx || !c->first || !c->count || !c->id || !c->active || !c->boot ||
        !c->x || !c->y || !c->z || !c->det_id || !c->det_x || !c->det_y || !c->speed ||
        !c->leave) {
        snprintf(w->errmsg, sizeof w->errmsg, "out of memory (clock)");
        return -1;
    }
    lcm_subscription_t *d = lcm_subscribe(w->lcm_up, "VIGIL_DONE", on_done, w);
    lcm_subscription_t *h = lcm_subscribe(w->lcm_up, "VIGIL_HELLO", on_hello, w);
    if (!d || !h) {
        snprintf(w->errmsg, sizeof w->errmsg, "lcm_subscribe failed");
        return -1;
    }
    lcm_subscription_set_queue_capacity(d, 0);
    lcm_subscription_set_queue_capacity(h, 0);
    w->sub_done = d;
    w->sub_hello = h;
    return 0;
}

void world_dist_close(struct world *w)
{
    if (w->sub_done)
        lcm_unsubscribe(w->lcm_up, w->sub_done);
    if (w->sub_hello)
        lcm_unsubscribe(w->lcm_up, w->sub_hello);
    for (int k = 0; k < w->n_sh; k++) {
        struct wshard *s = &w->sh[k];
        free(s->slot);
        free(s->rsrc);
        free(s->rdst);
        free(s->rlen);
        free(s->rkind);
        free(s->rflip);
        free(s->rdata);
        if (s->have_dm)
            vigil_done_t_decode_cleanup(&s->dm);
        free(s->f0);
        free(s->b0);
        free(s->tk0);
    }
    free(w->sh);
    vigil_clock_t *c = &w->clk;
    void *arr[] = { c->nonce, c->nrx, c->first, c->count, c->id, c->active, c->boot, c->x,
                    c->y, c->z, c->det_id, c->det_x, c->det_y, c->speed, c->leave };
    for (size_t k = 0; k < sizeof arr / sizeof arr[0]; k++)
        free(arr[k]);
    ctl_buf_free(&w->cbuf);
    ctl_buf_free(&w->cscratch);
}

static int64_t ms_since(const struct timespec *t0)
{
    struct timespec t1;
    clock_gettime(CLOCK_MONOTONIC, &t1);
    return (int64_t)(t1.tv_sec - t0->tv_sec) * 1000 + (t1.tv_nsec - t0->tv_nsec) / 1000000;
}

/* Every UAV must be admitted to a listening node before the first clock. */
static int wait_hello(struct world *w)
{
    int fd = lcm_get_fileno(w->lcm_up);
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    const int64_t wait = sim_hello_wait_ms(w->o.nodes);
    for (;;) {
        int missing = -1;
        for (int i = 0; i < w->n && missing < 0; i++)
            if (!w->u[i].has_hello)
                missing = i;
        if (missing < 0)
            return 0;
        if (ms_since(&t0) > wait) {
            char msg[400];
            if (w->bad_hello)
                snprintf(msg, sizeof msg, "vigil-node %d did not start: the only hello for it "
                         "in %lld ms came from a node that loaded another scenario file than %s "
                         "(its hash differs)", w->sc->uav[missing].id, (long long)wait,
                         w->sc->file);
            else
                snprintf(msg, sizeof msg, "vigil-node %d did not start (no node said hello "
                         "for it in %lld ms)", w->sc->uav[missing].id, (long long)wait);
            return world_fail(w, msg, 0);
        }
        struct pollfd pfd = { fd, POLLIN, 0 };
        if (poll(&pfd, 1, 100) > 0)
            lcm_handle(w->lcm_up);
    }
}

/* A node that did not answer in time: its UAV fails silently now. */
static void node_lost(struct world *w, int i)
{
    struct wuav *u = &w->u[i];
    world_mark_lost(w, i);
    u->nstx = u->gotstx = 0;
    fprintf(stderr, "vigil-sim: t = %.1f s: the vigil-node of UAV %d did not answer in %d ms: "
            "UAV %d lost (silent failure)\n", u->t_lost, w->sc->uav[i].id,
            WORLD_NODE_WAIT_MS, w->sc->uav[i].id);
}

/* Each shard's slots after admissions changed. */
static void shard_slots(struct world *w)
{
    for (int k = 0; k < w->n_sh; k++)
        w->sh[k].n_slot = 0;
    for (int i = 0; i < w->n; i++) {
        int k = w->u[i].shard;
        if (k < 0)
            continue;
        struct wshard *s = &w->sh[k];
        GROW(s->slot, s->cap_slot, s->n_slot + 1);
        s->slot[s->n_slot++] = i;
    }
    w->sh_dirty = 0;
}

/* Each shard's frames of this tick, one VIGIL_RX message a shard. */
static int send_batches(struct world *w)
{
    static vigil_rx_t m;
    for (int k = 0; k < w->n_sh; k++) {
        struct wshard *s = &w->sh[k];
        if (s->nrx == 0)
            continue;
        m = (vigil_rx_t){ .n = s->nrx, .nbytes = s->nbytes, .run_id = w->run_id,
                          .nonce = s->nonce, .tick = w->tick,
                          .sim_us = world_tick_us(w, w->tick), .src = s->rsrc, .dst = s->rdst,
                          .len = s->rlen, .kind = s->rkind, .data = s->rdata };
        char chan[40];
        ctl_rx_channel(s->nonce, chan, sizeof chan);
        if (ctl_pub_rx(w->lcm, chan, &w->ckey, &m, &w->cbuf) != 0)
            return world_fail(w, "publish VIGIL_RX (over CTL_MSG_MAX, or the network)", 0);
    }
    return 0;
}

/* A tick inside the window: each shard's DONE plays it. A detection now
 * its node made itself (the same test); a command cannot be (events start
 * windows): one is counted (the bound would be wrong) and dropped. */
static void play_window_tick(struct world *w)
{
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        if (world_is_live(u) && (u->set_speed > 0.0f || u->do_leave))
            w->win_missed++;
        u->det_id = 0;
        u->set_speed = 0;
        u->do_leave = 0;
    }
    for (int k = 0; k < w->n_sh; k++)
        if (w->sh[k].want > 0)
            play_tick(w, &w->sh[k], w->tick - w->win_start);
}

int world_step_remote(struct world *w)
{
    if (world_in_window(w)) {
        play_window_tick(w);
        for (int i = 0; i < w->n; i++)
            if (world_is_live(&w->u[i]))
                w->frames_out += (uint64_t)w->u[i].nstx;
        return 0;
    }
    if (w->tick == 0 && wait_hello(w) != 0)
        return -1;
    if (w->sh_dirty)
        shard_slots(w);
    if (send_batches(w) != 0)
        return -1;
    int32_t nstep = world_window_len(w);
    w->win_start = w->tick;
    w->win_end = w->tick + nstep - 1;
    if (w->win_n++ == 0)
        w->win_first = nstep;
    w->win_ticks += (uint64_t)nstep;
    vigil_clock_t *m = &w->clk;
    m->sim_us = world_tick_us(w, w->tick);
    m->tick = w->tick;
    m->nstep = nstep;
    m->seed = (int64_t)w->sc->seed;
    m->cfg_hash = w->cfg_hash;
    m->run_id = w->run_id;
    m->quit = 0;
    m->tag = 0;
    int nb = 0, e = 0, waiting = 0;
    for (int k = 0; k < w->n_sh; k++) {
        struct wshard *s = &w->sh[k];
        s->want = s->got_done = 0;
        /* a shard whose node was lost (none of its UAVs live, one lost)
         * leaves the clock: its node, if it hears the clock again, starts
         * anew and rejoins */
        int live = 0, lost = 0;
        for (int j = 0; j < s->n_slot; j++) {
            live += world_is_live(&w->u[s->slot[j]]);
            lost += w->u[s->slot[j]].lost && !w->u[s->slot[j]].emu_lost;
        }
        s->nverd = 0;
        if (s->n_slot == 0 || (!live && lost)) {
            s->nrx = s->nbytes = 0;
            continue;
        }
        if (tamper_on(&w->tamper))
            s->nverd = s->nrx;
        m->nonce[nb] = s->nonce;
        m->nrx[nb] = s->nrx;
        m->first[nb] = e;
        m->count[nb] = s->n_slot;
        nb++;
        s->nrx = s->nbytes = 0;
        for (int j = 0; j < s->n_slot; j++, e++) {
            int i = s->slot[j];
            struct wuav *u = &w->u[i];
            u->nstx = u->gotstx = 0;
            m->id[e] = w->sc->uav[i].id;
            m->boot[e] = (int32_t)u->boot;
            m->active[e] = (int8_t)world_is_live(u);
            m->x[e] = u->pos[0];
            m->y[e] = u->pos[1];
            m->z[e] = u->pos[2];
            m->det_id[e] = u->det_id;
            m->det_x[e] = u->det_x;
            m->det_y[e] = u->det_y;
            m->speed[e] = u->set_speed;
            m->leave[e] = u->do_leave;
            if (!m->active[e])
                continue;
            u->det_id = 0;
            u->set_speed = 0;
            u->do_leave = 0;
            s->want++;
        }
        waiting += s->want > 0;
    }
    m->nshard = nb;
    m->nuav = e;
    if (ctl_pub_clock(w->lcm, "VIGIL_CLOCK", &w->ckey, m, &w->cbuf) != 0)
        return world_fail(w, "publish VIGIL_CLOCK (over CTL_MSG_MAX, or the network)", 0);
    w->started = 1;
    int fd = lcm_get_fileno(w->lcm_up);
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (;;) {
        int done = 0;
        for (int k = 0; k < w->n_sh; k++)
            done += w->sh[k].want > 0 && w->sh[k].got_done;
        if (done == waiting)
            break;
        int64_t left = WORLD_NODE_WAIT_MS - ms_since(&t0);
        if (left <= 0) {
            for (int k = 0; k < w->n_sh; k++) {
                struct wshard *s = &w->sh[k];
                for (int j = 0; s->want > 0 && !s->got_done && j < s->n_slot; j++)
                    if (world_is_live(&w->u[s->slot[j]]))
                        node_lost(w, s->slot[j]);
            }
            break;
        }
        struct pollfd pfd = { fd, POLLIN, 0 };
        if (poll(&pfd, 1, (int)left) > 0)
            lcm_handle(w->lcm_up);
    }
    for (int k = 0; k < w->n_sh; k++)
        if (w->sh[k].want > 0)
            play_tick(w, &w->sh[k], 0);
    for (int i = 0; i < w->n; i++)
        if (world_is_live(&w->u[i]))
            w->frames_out += (uint64_t)w->u[i].nstx;
    return 0;
}

int world_lcm_send_rx(struct world *w, int src, int dst, const uint8_t *p, size_t len,
                      int kind, int flipped)
{
    if (world_in_window(w)) { /* its node has stepped this tick already */
        if (w->win_local && w->u[src].shard == w->u[dst].shard)
            w->win_rx_local++; /* and delivered this one itself */
        else
            w->win_missed++;
        return 0;
    }
    int k = w->u[dst].shard;
    if (k < 0)
        return world_fail(w, "a frame for a UAV of no node", 0);
    if (w->sh_dirty)
        shard_slots(w);
    struct wshard *s = &w->sh[k];
    if (s->nrx == s->caprx) {
        int c = s->caprx ? 2 * s->caprx : 64;
        s->rsrc = realloc(s->rsrc, (size_t)c * sizeof *s->rsrc);
        s->rdst = realloc(s->rdst, (size_t)c * sizeof *s->rdst);
        s->rlen = realloc(s->rlen, (size_t)c * sizeof *s->rlen);
        s->rkind = realloc(s->rkind, (size_t)c * sizeof *s->rkind);
        s->rflip = realloc(s->rflip, (size_t)c * sizeof *s->rflip);
        if (!s->rsrc || !s->rdst || !s->rlen || !s->rkind || !s->rflip)
            abort();
        s->caprx = c;
    }
    GROW(s->rdata, s->capbytes, s->nbytes + (int)len);
    s->rsrc[s->nrx] = w->sc->uav[src].id;
    s->rdst[s->nrx] = w->sc->uav[dst].id;
    s->rlen[s->nrx] = (int16_t)len;
    s->rkind[s->nrx] = (int8_t)kind;
    s->rflip[s->nrx] = (uint8_t)(flipped != 0);
    memcpy(s->rdata + s->nbytes, p, len);
    s->nbytes += (int)len;
    s->nrx++;
    return 0;
}

void world_stop_nodes(struct world *w)
{
    static vigil_clock_t q;
    memset(&q, 0, sizeof q);
    q.tick = w->tick;
    q.quit = 1;
    q.run_id = w->run_id;
    q.cfg_hash = w->cfg_hash;
    for (int k = 0; k < 3; k++)
        ctl_pub_clock(w->lcm, "VIGIL_CLOCK", &w->ckey, &q, &w->cbuf);
}

/* control.txt: what the control channel refused, by kind, for the run and
 * for each UAV (the world's refusals of messages naming it), and what each
 * node process refused. A file about the run itself: the modes do not
 * compare it. */
uint64_t world_control_refused(const struct world *w)
{
    uint64_t total = ctl_total(&w->refused);
    for (int i = 0; i < w->n; i++)
        total += ctl_total(&w->u[i].ref);
    return total;
}

int world_control_report(const struct world *w, FILE *f)
{
    fprintf(f, "# control channel of the distributed run (host_sim/control.h)\n"
               "key = %s\nrefused_total = %llu\nshards = %d\nwindows = %llu\n"
            "window_ticks = %llu\nwindow_mean = %.2f\nwindow_first = %d\n"
            "window_missed = %llu\n"
            "window_rx_local = %llu\n"
            "refused_unnamed = ",
            w->ckey.on ? "on" : "off", (unsigned long long)world_control_refused(w), w->n_sh,
            (unsigned long long)w->win_n, (unsigned long long)w->win_ticks,
            w->win_n ? (double)w->win_ticks / (double)w->win_n : 0.0, (int)w->win_first,
            (unsigned long long)w->win_missed, (unsigned long long)w->win_rx_local);
    ctl_print(f, &w->refused);
    fprintf(f, "\n");
    for (int i = 0; i < w->n; i++) {
        fprintf(f, "uav_%d_world_refused = ", w->sc->uav[i].id);
        ctl_print(f, &w->u[i].ref);
        fprintf(f, "\n");
    }
    /* in the order of their UAVs, not of their HELLOs */
    int *ord = calloc((size_t)(w->n_sh > 0 ? w->n_sh : 1), sizeof *ord);
    if (!ord)
        return -1;
    for (int k = 0; k < w->n_sh; k++) {
        int j = k;
        for (; j > 0 && w->sh[ord[j - 1]].first > w->sh[k].first; j--)
            ord[j] = ord[j - 1];
        ord[j] = k;
    }
    for (int j = 0; j < w->n_sh; j++) {
        const struct wshard *s = &w->sh[ord[j]];
        struct ctl_counts nc;
        for (int c = 0; c < CTL_N; c++)
            nc.n[c] = (uint64_t)s->node_ref[c];
        fprintf(f, "shard_%d_uavs = %s\nshard_%d_node_refused = ", j + 1, s->uavs, j + 1);
        ctl_print(f, &nc);
        fprintf(f, "\n");
    }
    free(ord);
    return ferror(f) ? -1 : 0;
}
