/* SPDX-License-Identifier: BSD-3-Clause */
/* Team simulation over the grid module; see gridsim.h. */
#include "gridsim.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vigil/grid.h"

static int in_range(const struct gridsim_cfg *c, uint16_t a, uint16_t b)
{
    if (c->rcomm <= 0) {
        return 1;
    }
    double dx = (double)(a % c->w) - (double)(b % c->w);
    double dy = (double)(a / c->w) - (double)(b / c->w);
    return dx * dx + dy * dy <= c->rcomm * c->rcomm;
}

#define ENVELOPE 14 /* header and CRC of a keyless frame (vigil/wire.h) */

/* Is the delivery src -> dst lost? ge: the Gilbert-Elliott states. */
static int lost(const struct gridsim_cfg *c, struct vigil_rng *rng,
                uint8_t ge[GRIDSIM_MAX_UAVS][GRIDSIM_MAX_UAVS], int src, int dst)
{
    if (c->loss == 1) {
        return (double)vigil_rng_unit(rng) < c->loss_p;
    }
    if (c->loss == 2) {
        uint8_t *st = &ge[src][dst];
        double flip = *st ? c->ge_bg : c->ge_gb;
        if ((double)vigil_rng_unit(rng) < flip) {
            *st = (uint8_t)!*st;
        }
        return (double)vigil_rng_unit(rng) < (*st ? c->ge_lb : c->ge_lg);
    }
    return 0;
}

int gridsim_run(const struct gridsim_cfg *c, struct gridsim_result *r)
{
    if (c->m < 1 || c->m > GRIDSIM_MAX_UAVS) {
        return -1;
    }
    struct vigil_grid *g = calloc((size_t)c->m, sizeof *g);
    struct vigil_grid_ws *ws = malloc(sizeof *ws);
    int ncells = c->w * c->h;
    long *truth = calloc((size_t)ncells, sizeof(long));
    int rc = 0;
    if (g == NULL || ws == NULL || truth == NULL) {
        rc = -1;
        goto out;
    }
    memset(r, 0, sizeof *r);
    struct vigil_rng lrng;
    vigil_rng_seed(&lrng, c->seed ^ 0x6c6f7373u, 0x6c6f7373u);
    static uint8_t ge[GRIDSIM_MAX_UAVS][GRIDSIM_MAX_UAVS];
    memset(ge, 0, sizeof ge);
    for (int i = 0; i < c->m; i++) {
        struct vigil_grid_config gc = {c->w, c->h, c->blocked, c->start, c->d,
                                       (uint8_t)c->alg, (uint8_t)i, c->seed, c->p};
        rc = vigil_grid_init(&g[i], &gc, ws);
        if (rc != 0) {
            goto out;
        }
    }
    int under = 0;
    for (int k = 0; k < ncells; k++) {
        if (c->blocked == NULL || c->blocked[k] == 0) {
            truth[k] = (k == c->start) ? 1 : 0;
            under += truth[k] < c->d;
        }
    }
    long maxt = c->max_ticks > 0 ? c->max_ticks : 200000L + 400L * ncells * c->d;
    int done[GRIDSIM_MAX_UAVS] = {0}, ndone = 0;
    uint8_t buf[VIGIL_GRID_PAYLOAD_MAX];
    r->cover_tick = under == 0 ? 0 : -1;
    long t;
    for (t = 1; t <= maxt && ndone < c->m; t++) {
        for (int i = 0; i < c->m; i++) {
            if (done[i]) {
                continue;
            }
            uint16_t cell;
            int phase = vigil_grid_phase(&g[i]);
            int s = vigil_grid_next(&g[i], ws, &cell);
            if (s < 0) {
                rc = s;
                goto out;
            }
            if (s == 1) {
                done[i] = 1;
                ndone++;
            } else {
                r->decisions++;
                if (truth[cell] + 1 == c->d) {
                    under--;
                }
                truth[cell]++;
                if (under == 0 && r->cover_tick < 0) {
                    r->cover_tick = t;
                }
            }
            (void)phase;
            int n = vigil_grid_intent_encode(&g[i], buf, sizeof buf);
            r->frames += n > 0;
            r->bytes += n > 0 ? n + ENVELOPE : 0;
            for (int j = 0; j < c->m && n > 0; j++) {
                if (j != i && in_range(c, vigil_grid_cell(&g[i]), vigil_grid_cell(&g[j])) &&
                    !lost(c, &lrng, ge, i, j)) {
                    if (vigil_grid_intent_decode(&g[j], buf, (size_t)n) != 0) {
                        rc = -2;
                        goto out;
                    }
                }
            }
        }
        if (c->chunks) {
            for (int i = 0; i < c->m; i++) {
                if (done[i]) {
                    continue;
                }
                int n = vigil_grid_chunk_encode(&g[i], vigil_grid_sync_next(&g[i]), buf,
                                                sizeof buf);
                r->frames += n > 0;
                r->bytes += n > 0 ? n + ENVELOPE : 0;
                for (int j = 0; j < c->m && n > 0; j++) {
                    if (j != i && in_range(c, vigil_grid_cell(&g[i]), vigil_grid_cell(&g[j])) &&
                        !lost(c, &lrng, ge, i, j)) {
                        if (vigil_grid_chunk_decode(&g[j], buf, (size_t)n) < 0) {
                            rc = -2;
                            goto out;
                        }
                    }
                }
            }
        }
    }
    r->end_tick = t - 1;
    r->completed = ndone == c->m && under == 0;
    double mean = 0;
    for (int i = 0; i < c->m; i++) {
        r->l[i] = (long)vigil_grid_moves(&g[i]);
        r->home[i] = (long)vigil_grid_home_moves(&g[i]);
        r->sum_l += r->l[i];
        if (r->l[i] > r->max_l) {
            r->max_l = r->l[i];
        }
    }
    mean = (double)r->sum_l / c->m;
    for (int i = 0; i < c->m; i++) {
        r->sigma += (r->l[i] - mean) * (r->l[i] - mean);
    }
    r->sigma = sqrt(r->sigma / c->m);
out:
    free(g);
    free(ws);
    free(truth);
    return rc;
}
