/* SPDX-License-Identifier: BSD-3-Clause */
/* host_sim/radio.c - distance-gated radio medium; see radio.h. */
#include "radio.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Grow *p to hold `need` elements (doubling). On failure (no memory, or a
 * size that would overflow size_t) *p and *cap are unchanged and
 * RADIO_ERR_NOMEM is returned. */
#define GROW(p, cap, need) grow((void **)&(p), &(cap), (need), sizeof *(p))
static int grow(void **p, size_t *cap, size_t need, size_t elem)
{
    if (need <= *cap)
        return 0;
    size_t c = *cap ? *cap : 64;
    while (c < need) {
        if (c > SIZE_MAX / 2)
            return RADIO_ERR_NOMEM;
        c *= 2;
    }
    if (c > SIZE_MAX / elem)
        return RADIO_ERR_NOMEM;
    void *q = realloc(*p, c * elem);
    if (!q)
        return RADIO_ERR_NOMEM;
    *p = q;
    *cap = c;
    return 0;
}

/* ---- radio models: path-loss formulas, buildings (see radio.h) ---- */

static double tick_s(const struct radio *r)
{
    return (r->cfg.tick_us > 0 ? r->cfg.tick_us : 100000) * 1e-6;
}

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

/* The receiver locks on a frame only at P_rx >= max(sensitivity, N0),
 * i.e. SNR >= 0 dB too (a 16-byte frame at 0 dB is lost with probability
 * 1 - 3e-5 by the BER anyway); this bounds the candidate range. */
static double pl_floor(const struct radio_cfg *c)
{
    return c->sens_dbm > c->noise_dbm ? (double)c->sens_dbm : (double)c->noise_dbm;
}

/* gamma = 10^((P_rx - N0)/10); BER = erfc(sqrt(gamma))/2; PER = 1 - (1 - BER)^(8 len) */
double radio_pl_per(const struct radio_cfg *c, double p_rx, size_t len)
{
    if (!(p_rx >= pl_floor(c)))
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
    double e = ((double)c->tx_dbm - (double)c->l0_db - pl_floor(c) + 4.0 * (double)c->sigma_db) /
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
    if (p - pl_floor(c) < 0.01 && p - pl_floor(c) > -0.01)
        *limit = 1;
    return 0.5 * (lo + hi);
}

static uint64_t mix64(uint64_t z)
{
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/* One N(0, 1) value truncated at +-4 per (seed, link, epoch): the hashed
 * uniform through the quantile table. */
static inline double hash_normal(const struct radio *r, uint32_t link, int64_t epoch)
{
    uint64_t h = mix64(r->seed_mix ^ ((uint64_t)link << 32) ^ (uint64_t)(uint32_t)epoch);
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
    if (!(p_rx >= pl_floor(&r->cfg)))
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
    double x = (double)tick * tick_s(r) / (double)r->cfg.tau_s;
    double e = floor(x), f = x - e, nrm = sqrt((1.0 - f) * (1.0 - f) + f * f);
    r->sh_tick = tick;
    r->sh_e = (int64_t)e;
    r->sh_w0 = (1.0 - f) / nrm;
    r->sh_w1 = f / nrm;
}

/* Shadowing drawn per frame (tau = 0, RFComms' way) or none (sigma = 0),
 * dB; the per-UAV terms with a correlation time are nodes_update's, summed in
 * link_eval. */
static double shadow_frame(struct radio *r)
{
    if (!(r->cfg.sigma_db > 0.0f))
        return 0.0;
    return (double)r->cfg.sigma_db * rng_normal(&r->rng_pl);
}

/* Walls of building b the 3-D segment a-q crosses below its roof: 0 if the
 * segment has no piece of positive length inside the prism, else the
 * surfaces crossed (1 or 2; 1 if it lies wholly inside). Rectangles:
 * Liang-Barsky clipping of the segment's parameter t in [0, 1] by the x and
 * y slabs, then by z < h. A polygon footprint would give its [t0, t1]
 * from its edges the same way. */
static int seg_prism(const struct radio_building *b, const float *a, const float *q)
{
    double t0 = 0.0, t1 = 1.0;
    double o[3] = { a[0], a[1], a[2] }, d[3] = { (double)q[0] - a[0], (double)q[1] - a[1],
                                                 (double)q[2] - a[2] };
    double lo[2] = { b->x0, b->y0 }, hi[2] = { b->x1, b->y1 };
    for (int k = 0; k < 2; k++) {
        double pp[2] = { -d[k], d[k] }, qq[2] = { o[k] - lo[k], hi[k] - o[k] };
        for (int s = 0; s < 2; s++) {
            if (pp[s] == 0.0) {
                if (qq[s] <= 0.0) /* outside, or in the wall's plane */
                    return 0;
                continue;
            }
            double t = qq[s] / pp[s];
            if (pp[s] < 0.0) {
                if (t > t0) t0 = t;
            } else if (t < t1) {
                t1 = t;
            }
        }
    }
    if (isfinite(b->h)) {
        if (d[2] == 0.0) {
            if (!(o[2] < (double)b->h))
                return 0;
        } else {
            double tz = ((double)b->h - o[2]) / d[2];
            if (d[2] > 0.0) {
                if (tz < t1) t1 = tz;
            } else if (tz > t0) {
                t0 = tz;
            }
        }
    }
    if (!(t1 - t0 > 1e-6))
        return 0; /* grazing a wall or a roof edge is not crossing it */
    int w = (t0 > 1e-9) + (t1 < 1.0 - 1e-9);
    return w ? w : 1;
}

int radio_walls(struct radio *r, const float *a, const float *b)
{
    if (r->n_bld == 0)
        return 0;
    float x0 = a[0] < b[0] ? a[0] : b[0], x1 = a[0] < b[0] ? b[0] : a[0];
    float y0 = a[1] < b[1] ? a[1] : b[1], y1 = a[1] < b[1] ? b[1] : a[1];
    float fx0 = (x0 - r->bx0) * r->binv, fx1 = (x1 - r->bx0) * r->binv;
    float fy0 = (y0 - r->by0) * r->binv, fy1 = (y1 - r->by0) * r->binv;
    if (fx1 < 0.0f || fy1 < 0.0f || fx0 >= (float)r->bgw || fy0 >= (float)r->bgh)
        return 0;
    /* non-negative after the test above, or clamped to 0 below: (int) is floor */
    int cx0 = fx0 > 0.0f ? (int)fx0 : 0, cx1 = (int)fx1;
    int cy0 = fy0 > 0.0f ? (int)fy0 : 0, cy1 = (int)fy1;
    if (cx0 < 0) cx0 = 0;
    if (cy0 < 0) cy0 = 0;
    if (cx1 >= r->bgw) cx1 = r->bgw - 1;
    if (cy1 >= r->bgh) cy1 = r->bgh - 1;
    if (++r->bstamp_now == 0) { /* wrapped: clear the stamps */
        memset(r->bstamp, 0, (size_t)r->n_bld * sizeof *r->bstamp);
        r->bstamp_now = 1;
    }
    int walls = 0;
    for (int y = cy0; y <= cy1; y++)
        for (int x = cx0; x <= cx1; x++) {
            int c = y * r->bgw + x;
            for (int t = r->bcell_start[c]; t < r->bcell_start[c + 1]; t++) {
                int k = r->bcell_items[t];
                if (r->bstamp[k] == r->bstamp_now)
                    continue;
                r->bstamp[k] = r->bstamp_now;
                r->st.occl_tests++;
                const struct radio_building *q = &r->bld[k];
                /* bounding boxes that do not overlap (touching is grazing):
                 * no piece of the segment inside, as seg_prism would find */
                if (q->x1 <= x0 || q->x0 >= x1 || q->y1 <= y0 || q->y0 >= y1)
                    continue;
                walls += seg_prism(q, a, b);
            }
        }
    return walls;
}

/* The buildings' uniform grid: cells of the stage-1 range (a segment then
 * touches at most 2 x 2 cells), at most 64 x 64 of them (bigger cells). */
static int build_bgrid(struct radio *r)
{
    int n = r->n_bld;
    float x0 = r->bld[0].x0, y0 = r->bld[0].y0, x1 = r->bld[0].x1, y1 = r->bld[0].y1;
    for (int k = 1; k < n; k++) {
        x0 = fminf(x0, r->bld[k].x0);
        y0 = fminf(y0, r->bld[k].y0);
        x1 = fmaxf(x1, r->bld[k].x1);
        y1 = fmaxf(y1, r->bld[k].y1);
    }
    double cell = r->range > 0.0f ? (double)r->range : 1.0;
    while (((double)x1 - x0) / cell > 63.0 || ((double)y1 - y0) / cell > 63.0)
        cell *= 2.0;
    r->bx0 = x0;
    r->by0 = y0;
    r->binv = (float)(1.0 / cell);
    r->bgw = (int)(((double)x1 - x0) / cell) + 1;
    r->bgh = (int)(((double)y1 - y0) / cell) + 1;
    size_t nc = (size_t)r->bgw * (size_t)r->bgh;
    r->bcell_start = calloc(nc + 1, sizeof *r->bcell_start);
    r->bstamp = calloc((size_t)n, sizeof *r->bstamp);
    if (!r->bcell_start || !r->bstamp)
        return RADIO_ERR_NOMEM;
    size_t total = 0;
    for (int pass = 0; pass < 2; pass++) {
        if (pass == 1) {
            for (size_t c = 0; c < nc; c++)
                r->bcell_start[c + 1] += r->bcell_start[c];
            r->bcell_items = malloc((total ? total : 1) * sizeof *r->bcell_items);
            if (!r->bcell_items)
                return RADIO_ERR_NOMEM;
        }
        for (int k = 0; k < n; k++) {
            int ax = (int)floorf((r->bld[k].x0 - x0) * r->binv),
                bx = (int)floorf((r->bld[k].x1 - x0) * r->binv);
            int ay = (int)floorf((r->bld[k].y0 - y0) * r->binv),
                by = (int)floorf((r->bld[k].y1 - y0) * r->binv);
            if (bx >= r->bgw) bx = r->bgw - 1;
            if (by >= r->bgh) by = r->bgh - 1;
            for (int y = ay; y <= by; y++)
                for (int x = ax; x <= bx; x++) {
                    size_t c = (size_t)y * (size_t)r->bgw + (size_t)x;
                    if (pass == 0) {
                        r->bcell_start[c + 1]++;
                        total++;
                    } else {
                        r->bcell_items[r->bcell_start[c]++] = k;
                    }
                }
        }
    }
    for (size_t c = nc; c > 0; c--)
        r->bcell_start[c] = r->bcell_start[c - 1];
    r->bcell_start[0] = 0;
    return 0;
}

static double clamp700(double x)
{
    return x > 700.0 ? 700.0 : x < -700.0 ? -700.0 : x;
}

static int models_init(struct radio *r, uint64_t seed)
{
    const struct radio_cfg *c = &r->cfg;
    r->seed = seed;
    r->air_tick = -1;
    r->range = c->rcomm;
    r->ring_n = 1;
    if (c->model != RADIO_MODEL_DISK && c->model != RADIO_MODEL_PATHLOSS)
        return RADIO_ERR_ARG;
    if (c->model == RADIO_MODEL_PATHLOSS) {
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
        double lk = (r->pl_a - pl_floor(c)) * ln10 / e5, l4 = 4.0 * (double)c->sigma_db * ln10 / e5;
        r->pl_K = exp(clamp700(lk));
        r->pl_Kmin = exp(clamp700(lk - l4));
        r->pl_Kmax = exp(clamp700(lk + l4));
        r->pl_c = (double)c->sigma_db * 0.7071067811865476 * ln10 / e5;
        r->nd_valid = 0;
        r->nz_n = 0;
        r->seed_mix = mix64(seed ^ 0x73686164ull);
        r->sh_tick = INT32_MIN;
        if (build_ztab(r) != 0 || build_lbtab(r) != 0)
            return RADIO_ERR_NOMEM;
    }
    if (c->burst && !(c->p_gb >= 0.0f && c->p_gb <= 1.0f && c->p_bg >= 0.0f && c->p_bg <= 1.0f &&
                      c->loss_good >= 0.0f && c->loss_good <= 1.0f && c->loss_bad >= 0.0f &&
                      c->loss_bad <= 1.0f))
        return RADIO_ERR_ARG;
    if (c->bitrate < 0.0 || !isfinite(c->bitrate) || c->tick_us < 0)
        return RADIO_ERR_ARG;
    if (c->bitrate > 0.0 && (double)RADIO_FRAME_MAX * 8.0 / c->bitrate > tick_s(r))
        return RADIO_ERR_ARG; /* a longest frame must fit in a tick */
    vigil_rng_seed(&r->rng_pl, seed, 0x706cu);
    vigil_rng_seed(&r->rng_ge, seed, 0x6765u);
    vigil_rng_seed(&r->rng_air, seed, 0x6169u);
    if (c->occlusion && c->n_bld > 0) {
        if (!c->bld || c->n_bld < 0)
            return RADIO_ERR_ARG;
        r->bld = malloc((size_t)c->n_bld * sizeof *r->bld);
        if (!r->bld)
            return RADIO_ERR_NOMEM;
        memcpy(r->bld, c->bld, (size_t)c->n_bld * sizeof *r->bld);
        r->n_bld = c->n_bld;
        for (int k = 0; k < r->n_bld; k++)
            if (r->bld[k].kind != 0 || !(r->bld[k].x1 > r->bld[k].x0) ||
                !(r->bld[k].y1 > r->bld[k].y0) || !(r->bld[k].h > 0.0f))
                return RADIO_ERR_ARG;
        if (build_bgrid(r) != 0)
            return RADIO_ERR_NOMEM;
    }
    r->cfg.bld = NULL; /* the caller's array is not kept */
    return 0;
}

static int models_on(const struct radio *r)
{
    return r->cfg.model != RADIO_MODEL_DISK || r->cfg.occlusion || r->cfg.burst ||
           r->cfg.bitrate > 0.0;
}

/* 1: the shadowing is the per-UAV one with a correlation time (stage 3),
 * whose per-sender reach bounds the neighbour search */
static int node_shadow(const struct radio *r)
{
    return r->cfg.model == RADIO_MODEL_PATHLOSS && r->cfg.sigma_db > 0.0f && r->cfg.tau_s > 0.0f;
}

int radio_models_on(const struct radio *r)
{
    return models_on(r);
}

void radio_describe(const struct radio *r, char *buf, size_t cap)
{
    const struct radio_cfg *c = &r->cfg;
    size_t n = 0;
    buf[0] = '\0';
#define PUT(...) do { if (n < cap) { int k_ = snprintf(buf + n, cap - n, __VA_ARGS__); \
                      if (k_ > 0) n += (size_t)k_; } } while (0)
    if (!models_on(r))
        return;
    if (c->model == RADIO_MODEL_PATHLOSS) {
        int l1, l2;
        double a = radio_pl_range50(c, 32, &l1), b = radio_pl_range50(c, 255, &l2);
        PUT("path loss (P_tx %.1f dBm, L0 %.1f dB, n %.2f, sigma %.2f dB, tau %.1f s, "
            "N0 %.1f dBm, sensitivity %.1f dBm): 50 %% range %.2f m (32 B)%s, %.2f m (255 B)%s "
            "vs rcomm %.2f m; candidates within %.2f m", (double)c->tx_dbm, (double)c->l0_db,
            (double)c->exponent, (double)c->sigma_db, (double)c->tau_s, (double)c->noise_dbm,
            (double)c->sens_dbm, a, l1 == 2 ? " = max_range" : l1 ? " (sensitivity)" : "", b,
            l2 == 2 ? " = max_range" : l2 ? " (sensitivity)" : "", (double)c->rcomm,
            (double)r->range);
    } else {
        PUT("disk, rcomm %.2f m", (double)c->rcomm);
    }
    if (c->occlusion) {
        if (c->model == RADIO_MODEL_PATHLOSS)
            PUT("; occlusion by %d buildings, %.1f dB per wall", r->n_bld, (double)c->wall_db);
        else
            PUT("; occlusion by %d buildings (a blocked line of sight drops the frame)", r->n_bld);
    }
    if (c->burst) {
        double s = (double)c->p_gb + (double)c->p_bg, pb = s > 0 ? (double)c->p_gb / s : 0;
        PUT("; Gilbert-Elliott p_gb %.4g p_bg %.4g loss %.3g/%.3g (stationary loss %.4f)",
            (double)c->p_gb, (double)c->p_bg, (double)c->loss_good, (double)c->loss_bad,
            (1 - pb) * (double)c->loss_good + pb * (double)c->loss_bad);
    }
    if (c->bitrate > 0.0)
        PUT("; airtime at %.0f bit/s (255 B: %.2f ms)%s", c->bitrate,
            RADIO_FRAME_MAX * 8.0 / c->bitrate * 1e3, c->csma ? ", carrier sense" : ", ALOHA");
#undef PUT
}

int radio_init(struct radio *r, const struct radio_cfg *cfg, uint64_t seed)
{
    memset(r, 0, sizeof *r);
    r->cfg = *cfg;
    if (!(cfg->rcomm > 0.0f) || !isfinite(cfg->rcomm) || cfg->delay < 0 ||
        cfg->reorder_max < 0)
        return RADIO_ERR_ARG;
    if (cfg->delay > 10000 || cfg->reorder_max > 10000)
        return RADIO_ERR_ARG; /* the ring index is 16 bits */
    r->ring = cfg->delay + cfg->reorder_max + 3;
    r->b = calloc((size_t)r->ring, sizeof *r->b);
    if (!r->b)
        return RADIO_ERR_NOMEM;
    for (int i = 0; i < r->ring; i++)
        r->b[i].ftick = -1;
    vigil_rng_seed(&r->rng, seed, 0x7261646fu);
    return models_init(r, seed);
}

void radio_free(struct radio *r)
{
    if (r->b)
        for (int i = 0; i < r->ring; i++) {
            free(r->b[i].f);
            free(r->b[i].d);
        }
    free(r->b);
    free(r->cell_start);
    free(r->cell_items);
    free(r->cell_of);
    free(r->nb);
    free(r->bld);
    free(r->bcell_start);
    free(r->bcell_items);
    free(r->bstamp);
    free(r->ge);
    free(r->tx);
    free(r->rx);
    free(r->rec);
    free(r->heap);
    free(r->busy);
    free(r->ztab);
    free(r->lbtab);
    free(r->nd);
    free(r->cellB);
    free(r->pc_p);
    free(r->pc_fl);
    memset(r, 0, sizeof *r);
}

static int bucket_of(const struct radio *r, int32_t tick)
{
    return (int)(((tick % r->ring) + r->ring) % r->ring);
}

/* Cell column and row of a position (see radio_index for the two modes). */
static void cell_xy(const struct radio *r, const float *p, int *cx, int *cy)
{
    if (!r->wide) {
        *cx = (int)((p[0] - r->cx0) * r->inv);
        *cy = (int)((p[1] - r->cy0) * r->inv);
    } else {
        double fx = ((double)p[0] - r->dx0) * r->dinv;
        double fy = ((double)p[1] - r->dy0) * r->dinv;
        *cx = fx < (double)r->gw ? (int)fx : r->gw;
        *cy = fy < (double)r->gh ? (int)fy : r->gh;
    }
    if (*cx >= r->gw) *cx = r->gw - 1;
    if (*cy >= r->gh) *cy = r->gh - 1;
}

int radio_index(struct radio *r, const float (*pos)[3], const uint8_t *live, int n)
{
    r->n = 0; /* no valid index until this call succeeds */
    r->pc_valid = 0; /* new positions */
    if (n < 0 || n > RADIO_MAX_SLOTS)
        return RADIO_ERR_ARG;
    float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int any = 0;
    for (int i = 0; i < n; i++) {
        if (!live[i])
            continue;
        if (!isfinite(pos[i][0]) || !isfinite(pos[i][1]) || !isfinite(pos[i][2]))
            return RADIO_ERR_NONFINITE;
        if (!any || pos[i][0] < x0) x0 = pos[i][0];
        if (!any || pos[i][0] > x1) x1 = pos[i][0];
        if (!any || pos[i][1] < y0) y0 = pos[i][1];
        if (!any || pos[i][1] > y1) y1 = pos[i][1];
        any = 1;
    }
    double most = 4.0 * n + 16.0; /* at most ~4 cells per UAV */
    float cell = r->range / (float)r->ring_n;
    /* Sparse swarms get bigger cells (float, as the cell lookup below). */
    for (int k = 0; k < 64; k++) {
        double gw = floor((double)(x1 - x0) / cell) + 1.0;
        double gh = floor((double)(y1 - y0) / cell) + 1.0;
        if (gw * gh <= most)
            break;
        cell *= 2.0f;
    }
    r->inv = 1.0f / cell;
    r->cx0 = x0;
    r->cy0 = y0;
    double fw = (double)((x1 - x0) * r->inv) + 1.0, fh = (double)((y1 - y0) * r->inv) + 1.0;
    r->wide = !(isfinite(fw) && isfinite(fh) && fw * fh <= most);
    if (!r->wide) {
        r->gw = (int)((x1 - x0) * r->inv) + 1;
        r->gh = (int)((y1 - y0) * r->inv) + 1;
    } else {
        /* An extent the float cells cannot span (1e30 m, or float overflow
         * of x1 - x0): square cells in double, side extent / side count. */
        int side = (int)floor(sqrt(most));
        double ex = (double)x1 - (double)x0, ey = (double)y1 - (double)y0;
        double dcell = (ex > ey ? ex : ey) / side;
        if (dcell < (double)r->range / r->ring_n)
            dcell = (double)r->range / r->ring_n;
        r->dx0 = x0;
        r->dy0 = y0;
        r->dinv = 1.0 / dcell;
        r->gw = (int)(ex * r->dinv) + 1;
        r->gh = (int)(ey * r->dinv) + 1;
        if (r->gw > side + 1) r->gw = side + 1;
        if (r->gh > side + 1) r->gh = side + 1;
    }
    size_t ncell = (size_t)r->gw * (size_t)r->gh;
    size_t ncap = r->n_cap;
    if (GROW(r->cell_start, r->cells_cap, ncell + 1) != 0 ||
        GROW(r->cell_items, ncap, (size_t)n + 1) != 0)
        return RADIO_ERR_NOMEM;
    ncap = r->n_cap;
    if (GROW(r->cell_of, ncap, (size_t)n + 1) != 0 ||
        GROW(r->nb, r->nb_cap, (size_t)n + 1) != 0)
        return RADIO_ERR_NOMEM;
    r->n_cap = ncap;
    if (node_shadow(r) && (GROW(r->nd, r->nd_cap, (size_t)n + 1) != 0 ||
                           GROW(r->cellB, r->cellB_cap, ncell + 1) != 0))
        return RADIO_ERR_NOMEM;
    r->nd_valid = 0; /* new cells: the per-cell maxima are recomputed */
    memset(r->cell_start, 0, (ncell + 1) * sizeof(int));
    for (int i = 0; i < n; i++) {
        if (!live[i]) {
            r->cell_of[i] = -1;
            continue;
        }
        int cx, cy;
        cell_xy(r, pos[i], &cx, &cy);
        int c = cy * r->gw + cx;
        r->cell_of[i] = c;
        r->cell_start[c + 1]++;
    }
    for (size_t c = 0; c < ncell; c++)
        r->cell_start[c + 1] += r->cell_start[c];
    /* stable fill: cell_start[c] is used as a cursor, then restored */
    for (int i = 0; i < n; i++)
        if (r->cell_of[i] >= 0)
            r->cell_items[r->cell_start[r->cell_of[i]]++] = i;
    for (size_t c = ncell; c > 0; c--)
        r->cell_start[c] = r->cell_start[c - 1];
    r->cell_start[0] = 0;
    r->pos = pos;
    r->live = live;
    r->n = n;
    return 0;
}

/* Slots in range of i, in index order: the first `cap` go to out, the
 * count of all of them is returned; *pairs gets the distance checks. */
static int scan(const struct radio *r, int i, int *out, int cap, uint64_t *pairs)
{
    int c = r->cell_of[i], cx = c % r->gw, cy = c / r->gw, k = 0;
    float rr = r->range * r->range;
    const float *p = r->pos[i];
    uint64_t np = 0;
    int R = r->ring_n;
    for (int y = cy - R; y <= cy + R; y++) {
        if (y < 0 || y >= r->gh)
            continue;
        for (int x = cx - R; x <= cx + R; x++) {
            if (x < 0 || x >= r->gw)
                continue;
            int cc = y * r->gw + x;
            for (int t = r->cell_start[cc]; t < r->cell_start[cc + 1]; t++) {
                int j = r->cell_items[t];
                if (j == i)
                    continue;
                np++;
                float dx = r->pos[j][0] - p[0], dy = r->pos[j][1] - p[1],
                      dz = r->pos[j][2] - p[2];
                if (dx * dx + dy * dy + dz * dz <= rr) {
                    if (k < cap)
                        out[k] = j;
                    k++;
                }
            }
        }
    }
    *pairs = np;
    return k;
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
        nd[j].B = exp(clamp700(r->pl_c * u));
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

static void nodes_ensure(struct radio *r, int32_t tick)
{
    if (!r->nd_valid || r->nd_tick != tick)
        nodes_update(r, tick);
}

/* The range test of stage 3 with per-UAV shadowing: T_ij = K B_i B_j,
 * clamped to the +-4 sigma values of S; j is above the floor iff
 * max(d^2, 1 m^2) <= T_ij (d < 1 m counts as the reference 1 m). */
static inline double node_thr(const struct radio *r, double bi, double bj)
{
    double t = r->pl_K * bi * bj;
    return t > r->pl_Kmax ? r->pl_Kmax : t < r->pl_Kmin ? r->pl_Kmin : t;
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
static int scan_pl(struct radio *r, int32_t tick, int i, int *out, int cap, uint64_t *pairs)
{
    nodes_ensure(r, tick);
    int c = r->cell_of[i], cx = c % r->gw, cy = c / r->gw, k = 0;
    const float *p = r->pos[i];
    uint64_t np = 0;
    const struct radio_node *nd = r->nd;
    double bi = nd[i].B, rr = (double)r->range * (double)r->range;
    double reach = node_thr(r, bi, r->nBmax);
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
            if (e2 > 1.0 && e2 > node_thr(r, bi, r->cellB[cc]))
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
                if (!(d2 <= node_thr(r, bi, nd[j].B)))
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

int radio_neighbours(const struct radio *r, int i, int *out, int cap)
{
    if (i < 0 || i >= r->n || r->cell_of[i] < 0)
        return 0;
    uint64_t np;
    int k = scan(r, i, out, cap, &np);
    return k > cap ? RADIO_ERR_NOSPC : k;
}

static int schedule(struct radio *r, int32_t due, uint32_t frame, int ring, int dst,
                    size_t len)
{
    struct radio_bucket *b = &r->b[bucket_of(r, due)];
    if (GROW(b->d, b->capd, b->nd + 1) != 0) {
        r->st.refused++;
        return RADIO_ERR_NOMEM;
    }
    struct radio_delivery *d = &b->d[b->nd++];
    memset(d, 0, sizeof *d);
    d->frame = frame;
    d->ring = (uint16_t)ring;
    d->dst = (uint16_t)dst;
    if (r->cfg.corrupt > 0.0f && vigil_rng_unit(&r->rng) < r->cfg.corrupt && len > 0) {
        d->nflip = (uint8_t)(1u + vigil_rng_below(&r->rng, 3u));
        uint32_t bits = (uint32_t)(len * 8u);
        for (int f = 0; f < d->nflip; f++) {
            uint32_t at = vigil_rng_below(&r->rng, bits);
            /* distinct bits, so a corrupted copy always differs */
            for (int g = 0; g < f; g++)
                if (d->flip[g] == at) {
                    at = (at + 1u) % bits;
                    g = -1;
                }
            d->flip[f] = (uint16_t)at;
        }
        if (bits < d->nflip)
            d->nflip = (uint8_t)bits;
        r->st.corrupted++;
    }
    return 0;
}

/* Stage 6 and the queue: one (frame, receiver) pair that got through the
 * models, with the independent faults drawn from the medium's first stream
 * in the order they always were. */
static int deliver_one(struct radio *r, int32_t tick, uint32_t fi, int ring, int dst, size_t len)
{
    int rc = 0;
    if (r->cfg.loss > 0.0f && vigil_rng_unit(&r->rng) < r->cfg.loss) {
        r->st.lost++;
        return 0;
    }
    int copies = 1;
    if (r->cfg.dup > 0.0f && vigil_rng_unit(&r->rng) < r->cfg.dup) {
        copies = 2;
        r->st.duplicated++;
    }
    for (int c = 0; c < copies; c++) {
        int32_t due = tick + 1 + r->cfg.delay;
        if (r->cfg.reorder > 0.0f && vigil_rng_unit(&r->rng) < r->cfg.reorder) {
            due += 1 + (int32_t)vigil_rng_below(&r->rng, (uint32_t)r->cfg.reorder_max);
            r->st.reordered++;
        }
        if (schedule(r, due, fi, ring, dst, len) != 0)
            rc = RADIO_ERR_NOMEM;
    }
    return rc;
}

/* Stages 1-3 without a draw (shadowing is a hash, or a draw of its own
 * stream with tau = 0): 1 if j hears i's frame of len bytes, with its PER
 * in *per (0 for the disk); 0 if not. count: update the stage counters. */
#define LF_HEARD 1u
#define LF_OCCLUDED 2u
#define LF_FLOOR 4u
#define LF_WALLED 8u

/* Stages 1-3 of the pair i -> j at tick without a draw (shadowing is a
 * hash; with tau = 0 a draw of its own stream): LF_ flags, and the
 * received power in *p (path loss). */
static unsigned link_eval(struct radio *r, int32_t tick, int i, int j, double *p)
{
    const float *a = r->pos[i], *b = r->pos[j];
    *p = 0.0;
    if (r->cfg.model == RADIO_MODEL_DISK) {
        if (r->cfg.occlusion && radio_walls(r, a, b) > 0)
            return LF_OCCLUDED;
        return LF_HEARD;
    }
    float dx = b[0] - a[0], dy = b[1] - a[1], dz = b[2] - a[2];
    double d2 = (double)(dx * dx + dy * dy + dz * dz);
    /* P_tx - L0 - 10 n log10(max(d, 1)) = pl_a - 5 n log10(d^2) */
    double fl = pl_floor(&r->cfg);
    double S;
    int in = 0; /* 1: above the floor before walls by the product test */
    if (node_shadow(r)) {
        /* S = sigma (u_i + u_j) / sqrt 2, clamped to +-4 sigma (stage 3);
         * out of range (not a loss, as the disk's pairs beyond Rcomm)
         * unless max(d^2, 1) <= T_ij, the same test as scan_pl's */
        nodes_ensure(r, tick);
        const struct radio_node *ni = &r->nd[i], *nj = &r->nd[j];
        if (!((d2 < 1.0 ? 1.0 : d2) <= node_thr(r, ni->B, nj->B)))
            return 0;
        double z = (ni->u + nj->u) * 0.7071067811865476;
        if (z > 4.0) z = 4.0;
        if (z < -4.0) z = -4.0;
        S = (double)r->cfg.sigma_db * z;
        in = 1;
    } else {
        S = shadow_frame(r);
    }
    /* 5 n log10(d^2) = (5 n / ln 10) ln(d^2) */
    double q = r->pl_a + S - (d2 > 1.0 ? 5.0 * (double)r->cfg.exponent * 0.43429448190325176 * log(d2)
                                       : 0.0);
    if (!in && !(q >= fl))
        return 0; /* out of range: below the floor before any wall */
    unsigned f = 0;
    if (r->cfg.occlusion) {
        int w = radio_walls(r, a, b);
        q -= w * (double)r->cfg.wall_db;
        if (w > 0)
            f |= LF_WALLED;
    }
    *p = q;
    /* in range but below the floor: only through walls (in = 1 with the
     * rounding of the log next to the product test apart) */
    return f | (q >= fl ? LF_HEARD : LF_FLOOR);
}

/* The counters of one (frame, receiver) pair's stages 1-3; 1 if heard,
 * with its PER for a len-byte frame in *per. */
static int link_count(struct radio *r, unsigned f, double p, size_t len, float *per)
{
    *per = 0.0f;
    if (f & LF_OCCLUDED)
        r->st.occluded++;
    if (f & LF_WALLED)
        r->st.walled++;
    if (f & LF_FLOOR)
        r->st.pl_lost++;
    if (!(f & LF_HEARD))
        return 0;
    if (r->cfg.model == RADIO_MODEL_PATHLOSS)
        *per = (float)radio_pl_per_drawn(r, p, len);
    return 1;
}

/* 1 if j hears i's frame (carrier sense): no counter. */
static int link_heard(struct radio *r, int32_t tick, int i, int j)
{
    double p;
    return (link_eval(r, tick, i, j, &p) & LF_HEARD) != 0;
}

/* Gilbert-Elliott state of the directed link src -> dst at tick, stepped
 * from its last frame (stage 4). Returns 1 bad, 0 good, or RADIO_ERR_NOMEM. */
static int ge_state(struct radio *r, int32_t tick, int src, int dst)
{
    if (r->ge_n + 1 > r->ge_cap / 2) {
        size_t nc = r->ge_cap ? r->ge_cap * 2 : 1024;
        struct radio_ge *ng = calloc(nc, sizeof *ng);
        if (!ng)
            return RADIO_ERR_NOMEM;
        for (size_t k = 0; k < r->ge_cap; k++)
            if (r->ge[k].used) {
                size_t h = (size_t)mix64(r->ge[k].key) & (nc - 1);
                while (ng[h].used)
                    h = (h + 1) & (nc - 1);
                ng[h] = r->ge[k];
            }
        free(r->ge);
        r->ge = ng;
        r->ge_cap = nc;
    }
    uint32_t key = (uint32_t)src << 16 | (uint32_t)dst;
    size_t h = (size_t)mix64(key) & (r->ge_cap - 1);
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

/* Stages 3 (the PER draw) and 4 for a pair that was heard: 1 lost, 0
 * through, or RADIO_ERR_NOMEM. */
static int draw_loss(struct radio *r, int32_t tick, int src, int dst, float per)
{
    if (per > 0.0f && vigil_rng_unit(&r->rng_pl) < per) {
        r->st.pl_lost++;
        return 1;
    }
    if (r->cfg.burst) {
        int bad = ge_state(r, tick, src, dst);
        if (bad < 0)
            return bad;
        float l = bad ? r->cfg.loss_bad : r->cfg.loss_good;
        if (l > 0.0f && vigil_rng_unit(&r->rng_ge) < l) {
            r->st.burst_lost++;
            return 1;
        }
    }
    return 0;
}

int radio_send(struct radio *r, int32_t tick, int slot, const uint8_t *buf, size_t len)
{
    if (len > RADIO_FRAME_MAX || slot < 0 || slot >= r->n)
        return RADIO_ERR_ARG;
    r->st.sent++;
    if (!r->cfg.enabled)
        return 0;
    if (r->cell_of[slot] < 0)
        return 0; /* a dead sender reaches nobody */
    int airtime = r->cfg.bitrate > 0.0;
    if (airtime && r->air_tick != tick && r->ntx > 0 && radio_flush(r, r->air_tick) != 0)
        return RADIO_ERR_NOMEM;
    uint64_t np;
    /* stages 1-3 are a function of (tick, sender, receiver) unless the
     * shadowing is drawn per frame: a sender's next frames in the tick
     * reuse its candidates and their evaluation */
    int cacheable = models_on(r) &&
                    (r->cfg.model == RADIO_MODEL_DISK || !(r->cfg.sigma_db > 0.0f) ||
                     r->cfg.tau_s > 0.0f);
    int hit = cacheable && r->pc_valid && r->pc_tick == tick && r->pc_src == slot;
    int k;
    int pre = node_shadow(r);
    if (hit) {
        k = r->pc_k;
        np = r->pc_np;
    } else {
        if (pre) /* nb_cap > n: all of them */
            k = scan_pl(r, tick, slot, r->nb, (int)r->nb_cap, &np);
        else
            k = scan(r, slot, r->nb, (int)r->nb_cap, &np);
        r->pc_valid = 0;
        if (cacheable && GROW(r->pc_p, r->pc_cap, (size_t)k + 1) == 0 &&
            GROW(r->pc_fl, r->pc_cap2, (size_t)k + 1) == 0) {
            for (int t = 0; t < k; t++)
                r->pc_fl[t] = (uint8_t)link_eval(r, tick, slot, r->nb[t], &r->pc_p[t]);
            r->pc_valid = 1;
            r->pc_tick = tick;
            r->pc_src = slot;
            r->pc_k = k;
            r->pc_np = np;
        }
    }
    r->st.pairs += np;
    int ring = bucket_of(r, tick);
    struct radio_bucket *b = &r->b[ring];
    if (b->ftick != tick) {
        b->ftick = tick;
        b->nf = 0;
    }
    if (b->nf >= UINT32_MAX || GROW(b->f, b->capf, b->nf + 1) != 0 ||
        (airtime && GROW(r->tx, r->captx, r->ntx + 1) != 0)) {
        r->st.refused += (uint64_t)k;
        return RADIO_ERR_NOMEM;
    }
    uint32_t fi = (uint32_t)b->nf++;
    struct radio_frame *f = &b->f[fi];
    f->tick = tick;
    f->src = (uint16_t)slot;
    f->len = (uint16_t)len;
    memcpy(f->data, buf, len);
    int rc = 0;
    if (!models_on(r)) {
        for (int t = 0; t < k; t++)
            if (deliver_one(r, tick, fi, ring, r->nb[t], len) != 0)
                rc = RADIO_ERR_NOMEM;
        return rc ? rc : k;
    }
    struct radio_tx *tx = NULL;
    if (airtime) {
        r->air_tick = tick;
        tx = &r->tx[r->ntx++];
        memset(tx, 0, sizeof *tx);
        tx->fi = fi;
        tx->src = (uint16_t)slot;
        tx->len = (uint16_t)len;
        tx->rx0 = (int32_t)r->nrx;
    }
    for (int t = 0; t < k; t++) {
        int j = r->nb[t];
        float per;
        double pw;
        unsigned fl = r->pc_valid && r->pc_src == slot && r->pc_tick == tick
                          ? r->pc_fl[t]
                          : link_eval(r, tick, slot, j, &pw);
        if (r->pc_valid && r->pc_src == slot && r->pc_tick == tick)
            pw = r->pc_p[t];
        if (!link_count(r, fl, pw, len, &per))
            continue;
        if (airtime) { /* decided in radio_flush */
            if (GROW(r->rx, r->caprx, r->nrx + 1) != 0) {
                r->st.refused++;
                rc = RADIO_ERR_NOMEM;
                continue;
            }
            r->rx[r->nrx++] = (struct radio_rx){ .dst = (uint16_t)j, .per = per,
                                                 .tx = (uint32_t)(r->ntx - 1) };
            tx->nrx++;
            continue;
        }
        int lost = draw_loss(r, tick, slot, j, per);
        if (lost < 0) {
            r->st.refused++;
            rc = RADIO_ERR_NOMEM;
            continue;
        }
        if (!lost && deliver_one(r, tick, fi, ring, j, len) != 0)
            rc = RADIO_ERR_NOMEM;
    }
    return rc ? rc : k;
}

/* ---- airtime (stage 5) ---- */

static double air_of(const struct radio *r, size_t len)
{
    return 8.0 * (double)len / r->cfg.bitrate;
}

/* binary min-heap of tx indices by (t0, index) */
static int tx_before(const struct radio *r, uint32_t a, uint32_t b)
{
    return r->tx[a].t0 < r->tx[b].t0 || (r->tx[a].t0 == r->tx[b].t0 && a < b);
}
static void heap_push(struct radio *r, size_t *n, uint32_t v)
{
    size_t i = (*n)++;
    r->heap[i] = v;
    while (i > 0 && tx_before(r, r->heap[i], r->heap[(i - 1) / 2])) {
        uint32_t t = r->heap[i];
        r->heap[i] = r->heap[(i - 1) / 2];
        r->heap[(i - 1) / 2] = t;
        i = (i - 1) / 2;
    }
}
static uint32_t heap_pop(struct radio *r, size_t *n)
{
    uint32_t top = r->heap[0];
    r->heap[0] = r->heap[--(*n)];
    size_t i = 0;
    for (;;) {
        size_t a = 2 * i + 1, b = a + 1, m = i;
        if (a < *n && tx_before(r, r->heap[a], r->heap[m])) m = a;
        if (b < *n && tx_before(r, r->heap[b], r->heap[m])) m = b;
        if (m == i)
            break;
        uint32_t t = r->heap[i];
        r->heap[i] = r->heap[m];
        r->heap[m] = t;
        i = m;
    }
    return top;
}

static int rec_cmp(const void *pa, const void *pb)
{
    const struct radio_rec *a = pa, *b = pb;
    if (a->dst != b->dst) return a->dst < b->dst ? -1 : 1;
    if (a->t0 != b->t0) return a->t0 < b->t0 ? -1 : 1;
    if (a->own != b->own) return a->own > b->own ? -1 : 1;
    return (a->rx > b->rx) - (a->rx < b->rx);
}

/* Carrier sense: accept frames in start order; a frame whose sender hears
 * one in progress moves to that frame's end and goes back in the queue. */
static int csma(struct radio *r, int32_t tick, double T)
{
    if (GROW(r->heap, r->capheap, r->ntx) != 0 || GROW(r->busy, r->capbusy, (size_t)r->n + 1) != 0)
        return RADIO_ERR_NOMEM;
    uint32_t *acc = NULL; /* accepted, in start order: reuse the rx records' space */
    if (GROW(r->rec, r->caprec, r->ntx + 1) != 0)
        return RADIO_ERR_NOMEM;
    acc = (uint32_t *)(void *)r->rec;
    size_t nacc = 0, nh = 0;
    double maxdur = air_of(r, RADIO_FRAME_MAX);
    for (size_t t = 0; t < r->ntx; t++) {
        r->busy[r->tx[t].src] = 0.0;
        if (r->tx[t].sent)
            heap_push(r, &nh, (uint32_t)t);
    }
    uint64_t guard = 0, guard_max = (uint64_t)r->ntx * (r->ntx + 1) + 16;
    while (nh > 0 && guard++ < guard_max) {
        uint32_t x = heap_pop(r, &nh);
        struct radio_tx *f = &r->tx[x];
        double t = f->t0 > r->busy[f->src] ? f->t0 : r->busy[f->src];
        for (size_t q = nacc; q > 0; q--) {
            const struct radio_tx *g = &r->tx[acc[q - 1]];
            if (g->t0 < t - maxdur)
                break;
            if (g->t0 < t && t < g->t1 && g->src != f->src && link_heard(r, tick, g->src, f->src))
                t = g->t1;
        }
        if (t > f->t0) {
            double dur = f->t1 - f->t0;
            if (t + dur > T) {
                f->sent = 0;
                r->st.csma_skip++;
                continue;
            }
            r->st.csma_defer++;
            f->t0 = t;
            f->t1 = t + dur;
            heap_push(r, &nh, x);
            continue;
        }
        acc[nacc++] = x;
        r->busy[f->src] = f->t1;
    }
    return 0;
}

int radio_flush(struct radio *r, int32_t tick)
{
    if (!(r->cfg.bitrate > 0.0) || r->ntx == 0 || r->air_tick != tick) {
        if (r->air_tick != tick) {
            r->ntx = 0;
            r->nrx = 0;
        }
        return 0;
    }
    double T = tick_s(r);
    int rc = 0;
    /* place each sender's run of frames (consecutive sends) in the tick */
    for (size_t t = 0; t < r->ntx;) {
        size_t e = t;
        double total = 0.0;
        while (e < r->ntx && r->tx[e].src == r->tx[t].src)
            total += air_of(r, r->tx[e++].len);
        double at = total < T ? (double)vigil_rng_unit(&r->rng_air) * (T - total) : 0.0;
        for (; t < e; t++) {
            double dur = air_of(r, r->tx[t].len);
            if (at + dur > T) {
                r->tx[t].sent = 0;
                r->st.air_drop++;
                continue;
            }
            r->tx[t].t0 = at;
            r->tx[t].t1 = at + dur;
            r->tx[t].sent = 1;
            at += dur;
        }
    }
    if (r->cfg.csma && csma(r, tick, T) != 0)
        rc = RADIO_ERR_NOMEM;
    /* collisions: every reception and every own transmission per receiver */
    size_t nrec = 0;
    if (rc == 0 && GROW(r->rec, r->caprec, r->nrx + r->ntx) != 0)
        rc = RADIO_ERR_NOMEM;
    if (rc == 0) {
        for (size_t t = 0; t < r->ntx; t++) {
            const struct radio_tx *f = &r->tx[t];
            if (!f->sent)
                continue;
            r->rec[nrec++] = (struct radio_rec){ f->t0, f->t1, (uint32_t)t, f->src, 1 };
            for (int32_t q = f->rx0; q < f->rx0 + f->nrx; q++)
                r->rec[nrec++] = (struct radio_rec){ f->t0, f->t1, (uint32_t)q, r->rx[q].dst, 0 };
        }
        qsort(r->rec, nrec, sizeof *r->rec, rec_cmp);
        for (size_t a = 0; a < nrec;) {
            size_t e = a;
            double end = -1.0;
            size_t hold = a;
            for (; e < nrec && r->rec[e].dst == r->rec[a].dst; e++) {
                const struct radio_rec *c = &r->rec[e];
                if (e > a && c->t0 < end) {
                    const struct radio_rec *h = &r->rec[hold];
                    if (!c->own && !r->rx[c->rx].lost)
                        r->rx[c->rx].lost = h->own ? 2 : 1;
                    if (!h->own && !r->rx[h->rx].lost)
                        r->rx[h->rx].lost = c->own ? 2 : 1;
                }
                if (c->t1 > end) {
                    end = c->t1;
                    hold = e;
                }
            }
            a = e;
        }
    }
    /* what got through: stages 3-4 draws, then stage 6, in send order */
    int ring = bucket_of(r, tick);
    for (size_t t = 0; t < r->ntx; t++) {
        const struct radio_tx *f = &r->tx[t];
        if (!f->sent || rc != 0)
            continue;
        for (int32_t q = f->rx0; q < f->rx0 + f->nrx; q++) {
            const struct radio_rx *x = &r->rx[q];
            if (x->lost == 1) {
                r->st.collided++;
                continue;
            }
            if (x->lost == 2) {
                r->st.halfduplex++;
                continue;
            }
            int lost = draw_loss(r, tick, f->src, x->dst, x->per);
            if (lost < 0) {
                r->st.refused++;
                rc = RADIO_ERR_NOMEM;
                continue;
            }
            if (!lost && deliver_one(r, tick, f->fi, ring, x->dst, f->len) != 0)
                rc = RADIO_ERR_NOMEM;
        }
    }
    r->ntx = 0;
    r->nrx = 0;
    return rc;
}

size_t radio_due(struct radio *r, int32_t tick, const struct radio_delivery **out)
{
    struct radio_bucket *b = &r->b[bucket_of(r, tick)];
    *out = b->d;
    r->st.delivered += b->nd;
    return b->nd;
}

const uint8_t *radio_payload(struct radio *r, const struct radio_delivery *d,
                             size_t *len, int *src)
{
    const struct radio_frame *f = &r->b[d->ring].f[d->frame];
    *len = f->len;
    *src = f->src;
    if (d->nflip == 0)
        return f->data;
    memcpy(r->scratch, f->data, f->len);
    for (int i = 0; i < d->nflip; i++)
        r->scratch[d->flip[i] / 8u] ^= (uint8_t)(1u << (d->flip[i] % 8u));
    return r->scratch;
}

void radio_done(struct radio *r, int32_t tick)
{
    r->b[bucket_of(r, tick)].nd = 0;
}

int radio_any_within(const struct radio *r, int i, float d)
{
    if (i < 0 || i >= r->n || r->cell_of[i] < 0 || !(d >= 0.0f))
        return 0;
    double span = r->wide ? (double)d * r->dinv : (double)d * (double)r->inv;
    int ring = span < 1.0 ? 1 : (span > (double)(r->gw + r->gh) ? r->gw + r->gh
                                                                 : (int)ceil(span));
    int c = r->cell_of[i], cx = c % r->gw, cy = c / r->gw;
    float dd = d * d;
    const float *p = r->pos[i];
    for (int y = cy - ring; y <= cy + ring; y++) {
        if (y < 0 || y >= r->gh)
            continue;
        for (int x = cx - ring; x <= cx + ring; x++) {
            if (x < 0 || x >= r->gw)
                continue;
            int cc = y * r->gw + x;
            for (int t = r->cell_start[cc]; t < r->cell_start[cc + 1]; t++) {
                int j = r->cell_items[t];
                if (j == i)
                    continue;
                float dx = r->pos[j][0] - p[0], dy = r->pos[j][1] - p[1],
                      dz = r->pos[j][2] - p[2];
                if (dx * dx + dy * dy + dz * dz <= dd)
                    return 1;
            }
        }
    }
    return 0;
}
