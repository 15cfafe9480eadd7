/* SPDX-License-Identifier: BSD-3-Clause */
/* host_sim/control.c - the control channel's rules (control.h). */
#include "control.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <string.h>

#include "siphash.h"

static const char *const kind_names[CTL_N] = {
    "tag", "run", "hash", "unadmitted", "stale", "sequence", "window", "slot", "boot",
    "duplicate", "malformed", "implausible", "hello_live", "hello_down", "quit", "full",
};

_Static_assert(CTL_N <= 16, "done_t carries refused[16]");

const char *ctl_kind_name(int kind)
{
    return kind >= 0 && kind < CTL_N ? kind_names[kind] : "?";
}

uint64_t ctl_total(const struct ctl_counts *c)
{
    uint64_t t = 0;
    for (int k = 0; k < CTL_N; k++)
        t += c->n[k];
    return t;
}

void ctl_print(FILE *f, const struct ctl_counts *c)
{
    int any = 0;
    for (int k = 0; k < CTL_N; k++)
        if (c->n[k]) {
            fprintf(f, "%s%s=%llu", any ? " " : "", kind_names[k], (unsigned long long)c->n[k]);
            any = 1;
        }
    if (!any)
        fprintf(f, "none");
}

static int hexval(int ch)
{
    if (ch >= '0' && ch <= '9')
        return ch - '0';
    ch = tolower(ch);
    return ch >= 'a' && ch <= 'f' ? ch - 'a' + 10 : -1;
}

int ctl_key_load(const char *path, struct ctl_key *key, char *err, size_t cap)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, cap, "--control-key %s: %s", path, strerror(errno));
        return -1;
    }
    char buf[128];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    int rd_err = ferror(f), more = fgetc(f) != EOF;
    fclose(f);
    if (rd_err || more) {
        snprintf(err, cap, "--control-key %s: %s", path,
                 rd_err ? "read error" : "too long: give 32 hexadecimal digits");
        return -1;
    }
    buf[n] = 0;
    size_t i = 0, d = 0;
    uint8_t k[16];
    while (i < n && isspace((unsigned char)buf[i]))
        i++;
    for (; i < n && d < 32 && hexval((unsigned char)buf[i]) >= 0; i++, d++)
        k[d / 2] = (uint8_t)(d % 2 ? (k[d / 2] << 4) | hexval((unsigned char)buf[i])
                                   : hexval((unsigned char)buf[i]));
    while (i < n && isspace((unsigned char)buf[i]))
        i++;
    if (d != 32 || i != n) {
        snprintf(err, cap, "--control-key %s: expected 32 hexadecimal digits (a 128-bit key), "
                 "found %s", path, d < 32 ? "fewer" : "more, or other characters");
        return -1;
    }
    memcpy(key->k, k, sizeof k);
    key->on = 1;
    return 0;
}

int64_t ctl_tag(const struct ctl_key *key, const uint8_t *enc, size_t len)
{
    return (int64_t)sim_siphash24(key->k, enc, len);
}

int ctl_random_id(int64_t *out)
{
    FILE *f = fopen("/dev/urandom", "rb");
    if (!f)
        return -1;
    uint64_t v = 0;
    size_t got;
    do {
        got = fread(&v, sizeof v, 1, f);
        v &= 0x7fffffffffffffffull;
    } while (got == 1 && v == 0);
    fclose(f);
    if (got != 1)
        return -1;
    *out = (int64_t)v;
    return 0;
}

void ctl_node_init(struct ctl_node *n, int64_t cfg_hash, int64_t nonce, struct ctl_uav *u,
                   int nu)
{
    memset(n, 0, sizeof *n);
    n->cfg_hash = cfg_hash;
    n->nonce = nonce;
    n->run_tick = -1;
    n->run_last = -1;
    n->n = nu;
    n->u = u;
    for (int i = 0; i < nu; i++)
        u[i] = (struct ctl_uav){ .last_tick = -1, .pending = -1 };
}

int ctl_node_block(const int32_t *mine, int n_mine, const int32_t *ids, int count, int *map)
{
    for (int k = 0; k < count; k++) {
        map[k] = -1;
        for (int i = 0; i < n_mine && map[k] < 0; i++)
            if (mine[i] == ids[k])
                map[k] = i;
        if (map[k] < 0)
            return -1 - CTL_SLOT;
        for (int j = 0; j < k; j++)
            if (map[j] == map[k])
                return -1 - CTL_MALFORMED;
    }
    return 0;
}

int ctl_node_clock(struct ctl_node *n, int64_t run, int64_t cfg_hash, int32_t tick,
                   int32_t nstep, int quit, int admitted, const struct ctl_uav_clock *c,
                   uint8_t *step)
{
    if (n->run == 0) {
        /* only the world that admitted this node's HELLO is followed */
        if (run == 0 || cfg_hash != n->cfg_hash || !admitted)
            return -1 - (quit ? CTL_QUIT : cfg_hash != n->cfg_hash ? CTL_HASH : CTL_UNADMITTED);
    } else if (run != n->run) {
        return -1 - (quit ? CTL_QUIT : CTL_RUN);
    }
    if (cfg_hash != n->cfg_hash)
        return -1 - (quit ? CTL_QUIT : CTL_HASH);
    if (quit) {
        n->run = run;
        return CTL_EXIT;
    }
    /* none of its UAVs in the clock: another node was admitted for them */
    if (!admitted)
        return -1 - CTL_UNADMITTED;
    if (nstep < 1 || nstep > CTL_WIN_MAX || tick > INT32_MAX - (nstep - 1))
        return -1 - CTL_MALFORMED;
    if (tick < 0 || tick < n->run_tick)
        return -1 - CTL_STALE;
    int any = 0;
    for (int i = 0; i < n->n; i++) {
        const struct ctl_uav *u = &n->u[i];
        if (!c[i].in || !c[i].active)
            continue;
        if (u->pending >= 0 && tick <= u->pending)
            return -1 - (tick == u->pending ? CTL_DUPLICATE : CTL_STALE);
        if (tick <= u->last_tick)
            return -1 - CTL_STALE;
        /* a live UAV is stepped every tick; it skips ahead only when the
         * world rebooted it (a failure or a departure, then a join) */
        if (u->stepped && c[i].boot == u->boot && tick != u->last_tick + 1)
            return -1 - CTL_SEQUENCE;
        any = 1;
    }
    n->run = run;
    if (tick > n->run_tick || (tick == n->run_tick && tick + nstep - 1 > n->run_last)) {
        n->run_tick = tick;
        n->run_last = tick + nstep - 1;
    }
    if (!any) /* a step still pending keeps its marks */
        return CTL_IDLE;
    for (int i = 0; i < n->n; i++) {
        step[i] = (uint8_t)(c[i].in && c[i].active);
        if (step[i])
            n->u[i].pending = tick;
    }
    return CTL_STEP;
}

void ctl_node_stepped(struct ctl_node *n, int i, int32_t tick, int32_t boot)
{
    struct ctl_uav *u = &n->u[i];
    u->last_tick = tick;
    u->boot = boot;
    u->stepped = 1;
    u->pending = -1;
}

int ctl_node_frame(const struct ctl_node *n, int64_t run, int32_t tick)
{
    if (n->run == 0)
        return -1 - CTL_UNADMITTED;
    if (run != n->run)
        return -1 - CTL_RUN;
    if (tick <= n->run_last || tick > n->run_last + CTL_RX_WINDOW)
        return -1 - CTL_WINDOW;
    return 0;
}

int ctl_world_hello(const struct ctl_slot *s, int64_t world_run, int64_t world_hash,
                    int64_t run, int64_t cfg_hash, int64_t nonce)
{
    if (run != 0 && run != world_run)
        return -1 - CTL_RUN;
    if (cfg_hash != world_hash)
        return -1 - CTL_HASH;
    if (nonce == 0)
        return -1 - CTL_MALFORMED;
    if (s->nonce == nonce)
        return CTL_REPEAT;
    if (!s->started)
        return s->nonce == 0 ? CTL_ADMIT : -1 - CTL_SLOT; /* first node of a slot wins */
    if (s->live)
        return -1 - CTL_HELLO_LIVE;
    /* only a UAV whose node stopped answering comes back through a HELLO;
     * one the scenario failed or sent away stays down */
    return s->lost ? CTL_ADMIT : -1 - CTL_HELLO_DOWN;
}

static int finite_all(const float *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

int ctl_world_done_state(const struct ctl_bounds *b, float vmax, float cx, float cy, float cz,
                         float speed, int mode, float s, float a, float bb, float v_report,
                         int dir)
{
    const float v[] = { cx, cy, cz, speed, s, a, bb, v_report };
    const float slack = 1e-3f * (vmax > 1.0f ? vmax : 1.0f);
    if (!finite_all(v, (int)(sizeof v / sizeof v[0])))
        return -1 - CTL_IMPLAUSIBLE;
    if (cx < b->x0 || cx > b->x1 || cy < b->y0 || cy > b->y1 || cz < 0.0f || cz > b->z_max)
        return -1 - CTL_IMPLAUSIBLE;
    if (speed < 0.0f || speed > vmax + slack || v_report < 0.0f || v_report > vmax + slack)
        return -1 - CTL_IMPLAUSIBLE;
    if (mode < 0 || mode >= b->n_modes || dir < -1 || dir > 1)
        return -1 - CTL_IMPLAUSIBLE;
    float lim = b->path_len + 1e-3f * (b->path_len > 1.0f ? b->path_len : 1.0f);
    if (b->path_len > 0.0f && (s < -lim || s > lim || a < -lim || a > lim || bb < -lim || bb > lim))
        return -1 - CTL_IMPLAUSIBLE;
    return 0;
}
