/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/radio_pathloss.c - the log-distance path-loss model with
 * log-normal shadowing (radio.h, stage 3): the formulas, the drawn PER's
 * tables, the per-UAV shadowing terms and the bounded neighbour search
 * they allow.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "radio_int.h"

void radio_pl_defaults(struct radio_cfg *c)
{
    c->tx_dbm = RADIO_PL_TX_DBM;
    c->l0_db = RADIO_PL_L0_DB;
    c->exponent = RADIO_PL_EXPONENT;
    c->sigma_db = RADIO_PL_SIGMA_DB;
    c->noise_dbm = RADIO_PL_NOISE_DBM;
    c->sens_dbm = RADIO_PL_SENS_DBM;
    c->max_range = RADIO_PL_MAX_RANGE;
    c->wall_db = RADIO_PL_WALL_DB;
    c->tau_s = RADIO_PL_TAU_S;
}

/* P_rx = P_tx - L0 - 10 n log10(max(d, 1)) - W wall_db  (dBm, no shadowing) */
double radio_pl_rx(const struct radio_cfg *c, double d, int walls)
{
    if (d < 1.0)
        d = 1.0; /* the model's reference distance */
    return (double)c->tx_dbm - (double)c->l0_db - 10.0 * (double)c->exponent * log10(d) -
           walls * (double)c->wall_db;
}

/* gamma = 10^((P_rx - N0)/10); BER = erfc(sqrt(gamma))/2; PER = 1 - (1 - BER)^(8 len) */
double radio_pl_per(const struct radio_cfg *c, double p_rx, size_t len)
{
    if (!(p_rx >= radio_pl_floor(c)))
        return 1.0;
    double gamma = pow(10.0, (p_rx - (double)c->noise_dbm) / 10.0);
    double ber = 0.5 * erfc(sqrt(gamma));
    if (ber <= 0.0)
        return 0.0;
    return -expm1(8.0 * (double)len * log1p(-ber));
}

double radio_pl_candidate_range(const struct radio_cfg *c)
{
    /* P_rx(R_c) + 4 sigma = floor */
    double e = ((double)c->tx_dbm - (double)c->l0_db - radio_pl_floor(c) + 4.0 * (double)c->sigma_db) /
               (10.0 * (double)c->exponent);
    double d = e > 30.0 ? 1e30 : pow(10.0, e);
    if (d < 1.0)
        d = 1.0;
    return d < (double)c->max_range ? d : (double)c->max_range;
}

double radio_pl_range50(const struct radio_cfg *c, size_t len, int *limit)
{
    double lo = 0.0, hi = (double)c->max_range;
    *limit = 0;
    if (radio_pl_per(c, radio_pl_rx(c, hi, 0), len) < 0.5) {
        *limit = 2;
        return hi;
    }
    for (int k = 0; k < 200 && hi - lo > 1e-6 * (hi > 1 ? hi : 1); k++) {
        double m = 0.5 * (lo + hi);
        if (radio_pl_per(c, radio_pl_rx(c, m, 0), len) < 0.5)
            lo = m;
        else
            hi = m;
    }
    double p = radio_pl_rx(c, hi, 0);
    if (p - radio_pl_floor(c) < 0.01 && p - radio_pl_floor(c) > -0.01)
        *limit = 1;
    return 0.5 * (lo + hi);
}

/* One N(0, 1) value truncated at +-4 per (seed, link, epoch): the hashed
 * uniform through the quantile table. */
static inline double hash_normal(const struct radio *r, uint32_t link, int64_t epoch)
{
    uint64_t h = radio_mix64(r->seed_mix ^ ((uint64_t)link << 32) ^ (uint64_t)(uint32_t)epoch);
    double x = (double)(int64_t)(h >> 11) * (0x1p-53 * RADIO_ZTAB);
    int k = (int)x;
    if (k >= RADIO_ZTAB)
        k = RADIO_ZTAB - 1;
    double f = x - k;
    return (double)r->ztab[k] + f * ((double)r->ztab[k + 1] - (double)r->ztab[k]);
}

/* Edges z_k = Phi^-1(Phi(-4) + k / RADIO_ZTAB (Phi(4) - Phi(-4))), by Newton
 * steps from the previous edge; Phi(z) = erfc(-z / sqrt 2) / 2. */
static int build_ztab(struct radio *r)
{
    r->ztab = malloc((RADIO_ZTAB + 1) * sizeof *r->ztab);
    if (!r->ztab)
        return RADIO_ERR_NOMEM;
    const double s2 = 1.4142135623730951, lo = 0.5 * erfc(4.0 / s2), hi = 0.5 * erfc(-4.0 / s2);
    double z = -4.0;
    r->ztab[0] = -4.0f;
    for (int k = 1; k < RADIO_ZTAB; k++) {
        double p = lo + (hi - lo) * k / RADIO_ZTAB;
        for (int it = 0; it < 50; it++) {
            double e = 0.5 * erfc(-z / s2) - p;
            double dz = e / (0.3989422804014327 * exp(-0.5 * z * z));
            z -= dz;
            if (z > 4.0) z = 4.0;
            if (z < -4.0) z = -4.0;
            if (fabs(dz) < 1e-12)
                break;
        }
        r->ztab[k] = (float)z;
    }
    r->ztab[RADIO_ZTAB] = 4.0f;
    return 0;
}

/* ln(1 - BER) at SNR = k / 100 dB, k = 0 .. 2000 */
static int build_lbtab(struct radio *r)
{
    r->lbtab = malloc(2001 * sizeof *r->lbtab);
    if (!r->lbtab)
        return RADIO_ERR_NOMEM;
    for (int k = 0; k <= 2000; k++) {
        double gamma = pow(10.0, k / 1000.0);
        r->lbtab[k] = log1p(-0.5 * erfc(sqrt(gamma)));
    }
    return 0;
}

double radio_pl_per_drawn(const struct radio *r, double p_rx, size_t len)
{
    if (!(p_rx >= radio_pl_floor(&r->cfg)))
        return 1.0;
    double x = (p_rx - (double)r->cfg.noise_dbm) * 100.0;
    if (x >= 2000.0)
        return 0.0; /* BER < 1e-40 */
    if (x < 0.0)
        x = 0.0;
    int k = (int)x;
    double f = x - k;
    double lb = r->lbtab[k] + f * (r->lbtab[k + 1] - r->lbtab[k]);
    return -expm1(8.0 * (double)len * lb);
}

static double rng_normal(struct vigil_rng *g)
{
    for (int k = 0; k < 8; k++) {
        double u1 = ((double)vigil_rng_next(g) + 0.5) * 0x1p-32;
        double u2 = (double)vigil_rng_next(g) * 0x1p-32;
        double z = sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
        if (z <= 4.0 && z >= -4.0)
            return z;
    }
    return 0.0;
}

static void sh_weights(struct radio *r, int32_t tick)
{
    double x = (double)tick * radio_tick_s(r) / (double)r->cfg.tau_s;
    double e = floor(x), f = x - e, nrm = sqrt((1.0 - f) * (1.0 - f) + f * f);
    r->sh_tick = tick;
    r->sh_e = (int64_t)e;
    r->sh_w0 = (1.0 - f) / nrm;
    r->sh_w1 = f / nrm;
}

/* Shadowing drawn per frame (tau = 0, RFComms' way) or none (sigma = 0),
 * dB; the per-UAV terms with a correlation time are nodes_update's, summed in
 * link_eval. */
double radio_shadow_frame(struct radio *r)
{
    if (!(r->cfg.sigma_db > 0.0f))
        return 0.0;
    return (double)r->cfg.sigma_db * rng_normal(&r->rng_pl);
}

int radio_pl_setup(struct radio *r, uint64_t seed)
{
    const struct radio_cfg *c = &r->cfg;
    if (!(c->exponent > 0.0f) || !(c->sigma_db >= 0.0f) || !(c->max_range > 0.0f) ||
        !isfinite(c->max_range) || !(c->wall_db >= 0.0f) || !(c->tau_s >= 0.0f))
        return RADIO_ERR_ARG;
    r->range = (float)radio_pl_candidate_range(c);
    r->ring_n = 3; /* a wide range in cells of a third: a third fewer pairs scanned */
    r->pl_a = (double)c->tx_dbm - (double)c->l0_db;
    /* the factors of the per-UAV shadowing's range test (stage 3):
     * T = 10^((P_tx - L0 - floor + S) / (5 n)) = K B_i B_j, exponents
     * clamped to +-700 so that no product is 0 * inf */
    double e5 = 5.0 * (double)c->exponent, ln10 = 2.302585092994046;
    double lk = (r->pl_a - radio_pl_floor(c)) * ln10 / e5, l4 = 4.0 * (double)c->sigma_db * ln10 / e5;
    r->pl_K = exp(radio_clamp700(lk));
    r->pl_Kmin = exp(radio_clamp700(lk - l4));
    r->pl_Kmax = exp(radio_clamp700(lk + l4));
    r->pl_c = (double)c->sigma_db * 0.7071067811865476 * ln10 / e5;
    r->nd_valid = 0;
    r->nz_n = 0;
    r->seed_mix = radio_mix64(seed ^ 0x73686164ull);
    r->sh_tick = INT32_MIN;
    if (build_ztab(r) != 0 || build_lbtab(r) != 0)
        return RADIO_ERR_NOMEM;
    return 0;
}

/* The per-UAV shadowing terms at `tick` (stage 3): u_j = w0 z_j,e +
 * w1 z_j,e+1 clamped to +-4, B_j = 10^(sigma u_j / (sqrt 2 5 n)), and
 * the largest B_j of the live slots in each cell of the index and over
 * all of them. z_j,e is drawn (hashed) once per slot and epoch; the
 * rest costs one exp per slot and tick. Storage is grown by
 * radio_index, so this cannot fail. */
static void nodes_update(struct radio *r, int32_t tick)
{
    if (tick != r->sh_tick)
        sh_weights(r, tick);
    int n = r->n;
    struct radio_node *nd = r->nd;
    if (r->nz_n < n || r->nz_e != r->sh_e) {
        int shift = r->nz_n >= n && r->nz_e + 1 == r->sh_e; /* the next epoch: one draw a slot */
        for (int j = 0; j < n; j++) {
            nd[j].z0 = shift ? nd[j].z1 : hash_normal(r, (uint32_t)j, r->sh_e);
            nd[j].z1 = hash_normal(r, (uint32_t)j, r->sh_e + 1);
        }
        r->nz_e = r->sh_e;
        r->nz_n = n;
    }
    double w0 = r->sh_w0, w1 = r->sh_w1;
    for (int j = 0; j < n; j++) {
        double u = w0 * nd[j].z0 + w1 * nd[j].z1;
        u = u > 4.0 ? 4.0 : u < -4.0 ? -4.0 : u;
        nd[j].u = u;
        nd[j].B = exp(radio_clamp700(r->pl_c * u));
    }
    double bmax = 0.0;
    int ncell = r->gw * r->gh;
    for (int c = 0; c < ncell; c++) {
        double m = 0.0;
        for (int t = r->cell_start[c]; t < r->cell_start[c + 1]; t++) {
            double b = nd[r->cell_items[t]].B;
            m = b > m ? b : m;
        }
        r->cellB[c] = m;
        bmax = m > bmax ? m : bmax;
    }
    r->nBmax = bmax;
    r->nd_tick = tick;
    r->nd_valid = 1;
}

void radio_nodes_ensure(struct radio *r, int32_t tick)
{
    if (!r->nd_valid || r->nd_tick != tick)
        nodes_update(r, tick);
}

/* scan for a path-loss sender with per-UAV shadowing. Exact and without a
 * logarithm, a hash or a call per pair:
 *  - the sender's reach: no receiver is above the floor beyond
 *    R_i^2 = K B_i max_j B_j (and R_c), so only the cells within R_i are
 *    visited;
 *  - a cell is skipped when even its nearest point (2-D, so never farther
 *    than the 3-D distance) is beyond K B_i times the largest B_j in it;
 *  - a receiver is a candidate iff max(d^2, 1) <= T_ij = K B_i B_j
 *    (node_thr), the test link_eval applies again.
 * The cells' edges are widened against rounding in the cell lookup, and
 * the last column and row (where cell_xy clamps) are open-ended. */
int radio_scan_pl(struct radio *r, int32_t tick, int i, int *out, int cap, uint64_t *pairs)
{
    radio_nodes_ensure(r, tick);
    int c = r->cell_of[i], cx = c % r->gw, cy = c / r->gw, k = 0;
    const float *p = r->pos[i];
    uint64_t np = 0;
    const struct radio_node *nd = r->nd;
    double bi = nd[i].B, rr = (double)r->range * (double)r->range;
    double reach = radio_node_thr(r, bi, r->nBmax);
    if (reach > rr)
        reach = rr;
    if (!(reach >= 1.0)) { /* below the floor even at the reference distance */
        *pairs = 0;
        return 0;
    }
    double cw = r->wide ? 1.0 / r->dinv : 1.0 / (double)r->inv;
    double ox = r->wide ? r->dx0 : (double)r->cx0, oy = r->wide ? r->dy0 : (double)r->cy0;
    double span = sqrt(reach) / cw;
    int R = span >= (double)r->ring_n ? r->ring_n : (int)span + 1;
    /* margin against the float rounding of cell_xy: 1 % of a cell, and
     * well over 2^-23 of the coordinates and the extent (a long line of
     * UAVs has many cells) */
    double px = p[0], py = p[1];
    double m = 0.01 * cw + 1e-6 * (fabs(px) + fabs(py) + fabs(ox) + fabs(oy) +
                                   (double)(r->gw + r->gh) * cw);
    for (int y = cy - R; y <= cy + R; y++) {
        if (y < 0 || y >= r->gh)
            continue;
        double ylo = oy + y * cw - m, yhi = y == r->gh - 1 ? INFINITY : oy + (y + 1) * cw + m;
        double ey = py < ylo ? ylo - py : py > yhi ? py - yhi : 0.0;
        for (int x = cx - R; x <= cx + R; x++) {
            if (x < 0 || x >= r->gw)
                continue;
            int cc = y * r->gw + x;
            if (r->cell_start[cc] == r->cell_start[cc + 1])
                continue;
            double xlo = ox + x * cw - m, xhi = x == r->gw - 1 ? INFINITY : ox + (x + 1) * cw + m;
            double ex = px < xlo ? xlo - px : px > xhi ? px - xhi : 0.0;
            double e2 = ex * ex + ey * ey;
            if (e2 > 1.0 && e2 > radio_node_thr(r, bi, r->cellB[cc]))
                continue;
            for (int t = r->cell_start[cc]; t < r->cell_start[cc + 1]; t++) {
                int j = r->cell_items[t];
                if (j == i)
                    continue;
                np++;
                float dx = r->pos[j][0] - p[0], dy = r->pos[j][1] - p[1],
                      dz = r->pos[j][2] - p[2];
                double d2 = (double)(dx * dx + dy * dy + dz * dz);
                if (!(d2 <= rr))
                    continue;
                if (d2 < 1.0)
                    d2 = 1.0;
                if (!(d2 <= radio_node_thr(r, bi, nd[j].B)))
                    continue;
                if (k < cap)
                    out[k] = j;
                k++;
            }
        }
    }
    *pairs = np;
    return k;
}

