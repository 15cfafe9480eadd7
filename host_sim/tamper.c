/* SPDX-License-Identifier: BSD-3-Clause */
/* host_sim/tamper.c - rewrite, forge, replay; see tamper.h. */
#include "tamper.h"

#include <stdlib.h>
#include <string.h>
#include "vigil/err.h"
#include "vigil/wire.h"

static float unit(struct tamper *t) { return vigil_rng_unit(&t->rng); }

static void put_f32(uint8_t *p, float v)
{
    uint32_t u;
    memcpy(&u, &v, 4);
    p[0] = (uint8_t)u;
    p[1] = (uint8_t)(u >> 8);
    p[2] = (uint8_t)(u >> 16);
    p[3] = (uint8_t)(u >> 24);
}

static float get_f32(const uint8_t *p)
{
    uint32_t u = (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 |
                 (uint32_t)p[3] << 24;
    float v;
    memcpy(&v, &u, 4);
    return v;
}

int tamper_init(struct tamper *t, const struct tamper_cfg *cfg, uint64_t seed)
{
    memset(t, 0, sizeof *t);
    t->cfg = *cfg;
    vigil_rng_seed(&t->rng, seed, 0x7a3bu);
    if (cfg->replay > 0.0f) {
        t->last = calloc((size_t)(cfg->n > 0 ? cfg->n : 1), sizeof *t->last);
        if (!t->last)
            return -1;
    }
    return 0;
}

void tamper_free(struct tamper *t)
{
    free(t->last);
    t->last = NULL;
}

int tamper_on(const struct tamper *t)
{
    return t->cfg.tamper > 0.0f || t->cfg.forge > 0.0f || t->cfg.replay > 0.0f;
}

static void reseal_crc(uint8_t *f, size_t len)
{
    uint32_t c = vigil_crc32c(f, len - VIGIL_WIRE_CRC);
    for (int k = 0; k < 4; k++)
        f[len - VIGIL_WIRE_CRC + (size_t)k] = (uint8_t)(c >> (8 * k));
}

/* One BEACON field changed to another value in its valid range. */
static void rewrite_beacon(struct tamper *t, uint8_t *p)
{
    float L = get_f32(p + 24);
    switch (vigil_rng_below(&t->rng, 5)) {
    case 0: /* position along the path */
        put_f32(p + 12, unit(t) * L);
        break;
    case 1: { /* own segment: anywhere, any size */
        float a = unit(t) * L, b = unit(t) * L;
        put_f32(p + 16, a < b ? a : b);
        put_f32(p + 20, a < b ? b : a);
        break;
    }
    case 2: /* max speed, (0, 100] */
        put_f32(p + 28, 0.01f + unit(t) * 99.99f);
        break;
    case 3: { /* a side: count and speed sum within count x 100 */
        uint16_t n = (uint16_t)vigil_rng_below(&t->rng, 64);
        int off = vigil_rng_below(&t->rng, 2) ? 32 : 36;
        put_f32(p + off, unit(t) * (float)n * 100.0f);
        p[off == 32 ? 40 : 42] = (uint8_t)n;
        p[off == 32 ? 41 : 43] = (uint8_t)(n >> 8);
        break;
    }
    default: /* direction */
        p[44] = (uint8_t)(int8_t)(p[44] == 1 ? -1 : 1);
        break;
    }
}

const uint8_t *tamper_rewrite(struct tamper *t, const uint8_t *frame, size_t len,
                              size_t *olen, int *kind)
{
    *kind = TAMPER_NONE;
    *olen = len;
    if (!(t->cfg.tamper > 0.0f) || unit(t) >= t->cfg.tamper ||
        len < VIGIL_WIRE_HDR + VIGIL_WIRE_CRC || len > sizeof t->buf)
        return frame;
    size_t n = frame[3];
    if (VIGIL_WIRE_HDR + n + VIGIL_WIRE_CRC > len || n == 0)
        return frame;
    memcpy(t->buf, frame, len);
    uint8_t *p = t->buf + VIGIL_WIRE_HDR;
    if (frame[1] == VIGIL_FRAME_BEACON && n == VIGIL_BEACON_LEN)
        rewrite_beacon(t, p);
    else
        p[vigil_rng_below(&t->rng, (uint32_t)n)] ^= (uint8_t)(1u + vigil_rng_below(&t->rng, 255));
    reseal_crc(t->buf, len);
    *kind = TAMPER_REWRITE;
    t->st.made[TAMPER_REWRITE]++;
    return t->buf;
}

static size_t forge(struct tamper *t)
{
    const struct tamper_cfg *c = &t->cfg;
    uint8_t p[VIGIL_BEACON_LEN];
    memset(p, 0, sizeof p);
    float a = unit(t) * c->L, b = unit(t) * c->L;
    put_f32(p + 0, c->x0 + unit(t) * (c->x1 - c->x0));
    put_f32(p + 4, c->y0 + unit(t) * (c->y1 - c->y0));
    put_f32(p + 8, 1.0f + unit(t) * 10.0f);
    put_f32(p + 12, unit(t) * c->L);
    put_f32(p + 16, a < b ? a : b);
    put_f32(p + 20, a < b ? b : a);
    put_f32(p + 24, c->L);
    put_f32(p + 28, 0.05f + unit(t) * 2.0f);
    p[44] = (uint8_t)(int8_t)(vigil_rng_below(&t->rng, 2) ? 1 : -1);
    uint16_t sender = (uint16_t)(c->n > 0 ? c->ids[vigil_rng_below(&t->rng, (uint32_t)c->n)]
                                          : 1);
    int len = vigil_wire_seal(NULL, VIGIL_FRAME_BEACON, sender, vigil_rng_next(&t->rng),
                              p, sizeof p, t->buf, sizeof t->buf);
    return len > 0 ? (size_t)len : 0;
}

size_t tamper_inject(struct tamper *t, int dst, const uint8_t **out, int *kind)
{
    *out = t->buf;
    if (t->cfg.forge > 0.0f && unit(t) < t->cfg.forge) {
        size_t len = forge(t);
        if (len) {
            *kind = TAMPER_FORGE;
            t->st.made[TAMPER_FORGE]++;
            return len;
        }
    }
    if (t->cfg.replay > 0.0f && unit(t) < t->cfg.replay && t->last && dst >= 0 &&
        dst < t->cfg.n && t->last[dst][0]) {
        size_t len = t->last[dst][0];
        memcpy(t->buf, &t->last[dst][1], len);
        *kind = TAMPER_REPLAY;
        t->st.made[TAMPER_REPLAY]++;
        return len;
    }
    *kind = TAMPER_NONE;
    return 0;
}

void tamper_result(struct tamper *t, int dst, int kind, const uint8_t *frame,
                   size_t len, int rc)
{
    if (kind == TAMPER_NONE) {
        if (rc == 0 && t->last && dst >= 0 && dst < t->cfg.n && len <= RADIO_FRAME_MAX) {
            t->last[dst][0] = (uint8_t)len;
            memcpy(&t->last[dst][1], frame, len);
        }
        return;
    }
    if (rc == 0)
        t->st.accepted[kind]++;
    else if (rc == VIGIL_ERR_AUTH)
        t->st.rej_auth++;
    else if (rc == VIGIL_ERR_REPLAY)
        t->st.rej_replay++;
    else
        t->st.rej_other++;
}
