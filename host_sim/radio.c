/* host_sim/radio.c - distance-gated radio medium; see radio.h. */
#include "radio.h"

#include <math.h>
#include <stdint.h>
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
    return 0;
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
    float cell = r->cfg.rcomm;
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
        if (dcell < (double)r->cfg.rcomm)
            dcell = (double)r->cfg.rcomm;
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
    float rr = r->cfg.rcomm * r->cfg.rcomm;
    const float *p = r->pos[i];
    uint64_t np = 0;
    for (int y = cy - 1; y <= cy + 1; y++) {
        if (y < 0 || y >= r->gh)
            continue;
        for (int x = cx - 1; x <= cx + 1; x++) {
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

int radio_send(struct radio *r, int32_t tick, int slot, const uint8_t *buf, size_t len)
{
    if (len > RADIO_FRAME_MAX || slot < 0 || slot >= r->n)
        return RADIO_ERR_ARG;
    r->st.sent++;
    if (!r->cfg.enabled)
        return 0;
    if (r->cell_of[slot] < 0)
        return 0; /* a dead sender reaches nobody */
    uint64_t np;
    int k = scan(r, slot, r->nb, (int)r->nb_cap, &np); /* nb_cap > n: all of them */
    r->st.pairs += np;
    int ring = bucket_of(r, tick);
    struct radio_bucket *b = &r->b[ring];
    if (b->ftick != tick) {
        b->ftick = tick;
        b->nf = 0;
    }
    if (b->nf >= UINT32_MAX || GROW(b->f, b->capf, b->nf + 1) != 0) {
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
    for (int t = 0; t < k; t++) {
        if (r->cfg.loss > 0.0f && vigil_rng_unit(&r->rng) < r->cfg.loss) {
            r->st.lost++;
            continue;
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
            if (schedule(r, due, fi, ring, r->nb[t], len) != 0)
                rc = RADIO_ERR_NOMEM;
        }
    }
    return rc ? rc : k;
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
