/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/radio_burst.c - Gilbert-Elliott bursty loss (radio.h, stage 4):
 * a two-state chain per directed link, kept in an open-addressing table
 * and stepped lazily at the link's frames.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "radio_int.h"

/* Gilbert-Elliott state of the directed link src -> dst at tick, stepped
 * from its last frame (stage 4). Returns 1 bad, 0 good, or RADIO_ERR_NOMEM. */
int radio_ge_state(struct radio *r, int32_t tick, int src, int dst)
{
    if (r->ge_n + 1 > r->ge_cap / 2) {
        size_t nc = r->ge_cap ? r->ge_cap * 2 : 1024;
        struct radio_ge *ng = calloc(nc, sizeof *ng);
        if (!ng)
            return RADIO_ERR_NOMEM;
        for (size_t k = 0; k < r->ge_cap; k++)
            if (r->ge[k].used) {
                size_t h = (size_t)radio_mix64(r->ge[k].key) & (nc - 1);
                while (ng[h].used)
                    h = (h + 1) & (nc - 1);
                ng[h] = r->ge[k];
            }
        free(r->ge);
        r->ge = ng;
        r->ge_cap = nc;
    }
    uint32_t key = (uint32_t)src << 16 | (uint32_t)dst;
    size_t h = (size_t)radio_mix64(key) & (r->ge_cap - 1);
    while (r->ge[h].used && r->ge[h].key != key)
        h = (h + 1) & (r->ge_cap - 1);
    struct radio_ge *e = &r->ge[h];
    double sum = (double)r->cfg.p_gb + (double)r->cfg.p_bg;
    double pib = sum > 0.0 ? (double)r->cfg.p_gb / sum : 0.0;
    if (!e->used) {
        e->used = 1;
        e->key = key;
        e->bad = (uint8_t)((double)vigil_rng_unit(&r->rng_ge) < pib);
        e->tick = tick;
        r->ge_n++;
    } else if (tick != e->tick) {
        /* P(B after k | s) = pi_B + (s - pi_B) (1 - p_gb - p_bg)^k */
        double k = (double)tick - (double)e->tick;
        double pb = pib + ((double)e->bad - pib) * pow(1.0 - sum, k);
        e->bad = (uint8_t)((double)vigil_rng_unit(&r->rng_ge) < pb);
        e->tick = tick;
    }
    return e->bad;
}

