/* SPDX-License-Identifier: BSD-3-Clause */
/* host_sim/tamper.c - rewrite, forge, replay; see tamper.h. */
#include "tamper.h"

#include <stdlib.h>
#include <string.h>
#include "vigil/err.h"
#include "vigil/info.h"
#include "vigil/wire.h"

static float unit(struct tamper *t) { return vigil_rng_unit(&t->rng); }

static uint16_t team_id(struct tamper *t)
{
    const struct tamper_cfg *c = &t->cfg;
    return (uint16_t)(c->n > 0 ? c->ids[vigil_rng_below(&t->rng, (uint32_t)c->n)] : 1);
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

/* One BEACON field changed to another value in its valid range, through
 * the core's own codec (wire.h): decoded, changed, encoded again, so the
 * payload keeps today's layout and build id. 0, or -1 if the payload does
 * not decode (then it is left alone). */
static int rewrite_beacon(struct tamper *t, uint8_t *p)
{
    struct vigil_beacon b;
    if (vigil_beacon_decode(p, VIGIL_BEACON_LEN, &b) != 0)
        return -1;
    float L = b.path_len;
    switch (vigil_rng_below(&t->rng, 5)) {
    case 0: /* position along the path */
        b.s = unit(t) * L;
        break;
    case 1: { /* own segment: anywhere, any size */
        float a = unit(t) * L, c = unit(t) * L;
        b.a = a < c ? a : c;
        b.b = a < c ? c : a;
        break;
    }
    case 2: /* max speed, (0, 100] */
        b.vmax = 0.01f + unit(t) * 99.99f;
        break;
    case 3: { /* a side: count and speed sum within count x 100 */
        uint16_t n = (uint16_t)vigil_rng_below(&t->rng, 64);
        float v = unit(t) * (float)n * 100.0f;
        if (vigil_rng_below(&t->rng, 2)) {
            b.vl = v;
            b.nl = n;
            b.flags |= VIGIL_BEACON_KNOWN_LEFT;
        } else {
            b.vr = v;
            b.nr = n;
            b.flags |= VIGIL_BEACON_KNOWN_RIGHT;
        }
        break;
    }
    default: /* direction */
        b.dir = (int8_t)(b.dir == 1 ? -1 : 1);
        break;
    }
    return vigil_beacon_encode(&b, p, VIGIL_BEACON_LEN) == (int)VIGIL_BEACON_LEN ? 0 : -1;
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
    if (frame[1] != VIGIL_FRAME_BEACON || n != VIGIL_BEACON_LEN || rewrite_beacon(t, p) != 0)
        p[vigil_rng_below(&t->rng, (uint32_t)n)] ^= (uint8_t)(1u + vigil_rng_below(&t->rng, 255));
    reseal_crc(t->buf, len);
    *kind = TAMPER_REWRITE;
    t->st.made[TAMPER_REWRITE]++;
    return t->buf;
}

/* A BEACON in a teammate's name with plausible in-range values, built by
 * the core's encoder. */
static int forge_beacon(struct tamper *t, uint8_t *p)
{
    const struct tamper_cfg *c = &t->cfg;
    struct vigil_beacon b;
    memset(&b, 0, sizeof b);
    float a = unit(t) * c->L, e = unit(t) * c->L;
    b.x = c->x0 + unit(t) * (c->x1 - c->x0);
    b.y = c->y0 + unit(t) * (c->y1 - c->y0);
    b.z = 1.0f + unit(t) * 10.0f;
    b.path_len = c->L;
    b.s = unit(t) * c->L;
    b.a = a < e ? a : e;
    b.b = a < e ? e : a;
    b.vmax = 0.05f + unit(t) * 2.0f;
    b.dir = (int8_t)(vigil_rng_below(&t->rng, 2) ? 1 : -1);
    return vigil_beacon_encode(&b, p, VIGIL_BEACON_LEN);
}

/* An INFO chunk about an event that has appeared by now_ms, with the
 * sighting copied from the air (its real place) and a forged life cycle:
 * a claim or a resolution in any generation (0 .. 63), naming a teammate,
 * the last id (65534) or any id. Built by the core's encoder (info.h). */
static int forge_info(struct tamper *t, uint64_t now_ms, uint8_t *p, size_t cap)
{
    const struct tamper_cfg *c = &t->cfg;
    uint32_t seen = 0;
    for (int k = 0; k < c->n_ev; k++)
        seen += c->ev[k].t_ms <= now_ms;
    if (seen == 0)
        return 0;
    uint32_t pick = vigil_rng_below(&t->rng, seen);
    const struct tamper_event *te = c->ev;
    for (int k = 0; k < c->n_ev; k++) {
        if (c->ev[k].t_ms <= now_ms && pick-- == 0) {
            te = &c->ev[k];
            break;
        }
    }
    uint32_t r = vigil_rng_below(&t->rng, 3);
    uint16_t holder = r == 0 ? team_id(t) : r == 1 ? 65534u
                      : (uint16_t)(1u + vigil_rng_below(&t->rng, 65534u));
    uint32_t phase = vigil_rng_below(&t->rng, 2) ? VIGIL_EV_CLAIMED : VIGIL_EV_RESOLVED;
    uint32_t gen = vigil_rng_below(&t->rng, VIGIL_EV_GEN_MAX + 1u);
    struct vigil_info f;
    vigil_info_init(&f);
    /* the sighting's time on a flight clock: ms, wrapping at 2^32 */
    const struct vigil_event e = {te->id, team_id(t), (uint32_t)te->t_ms, te->x, te->y, 0u};
    uint16_t cur = 0;
    if (vigil_info_note(&f, &e) != 1 ||
        vigil_info_life(&f, te->id, VIGIL_EV_LIFE(phase, gen, holder)) != 1)
        return -1;
    return vigil_info_chunk_encode(&f, &cur, p, cap);
}

static size_t forge(struct tamper *t, uint64_t now_ms, int *info)
{
    uint8_t p[VIGIL_WIRE_PAYLOAD_MAX];
    int n = 0;
    *info = t->cfg.n_ev > 0 && vigil_rng_below(&t->rng, 2);
    if (*info)
        n = forge_info(t, now_ms, p, sizeof p);
    if (n <= 0) {
        *info = 0;
        n = forge_beacon(t, p);
    }
    if (n <= 0)
        return 0;
    int len = vigil_wire_seal(NULL, *info ? VIGIL_FRAME_INFO : VIGIL_FRAME_BEACON, team_id(t),
                              vigil_rng_next(&t->rng), p, (size_t)n, t->buf, sizeof t->buf);
    return len > 0 ? (size_t)len : 0;
}

/* The draws of one injection; req: a replay is a request the receiver's
 * side fills. */
static size_t inject(struct tamper *t, int dst, uint64_t now_ms, const uint8_t **out,
                     int *kind, int req)
{
    *out = t->buf;
    if (t->cfg.forge > 0.0f && unit(t) < t->cfg.forge && now_ms >= t->cfg.forge_from_ms &&
        (t->cfg.forge_max == 0 || t->st.made[TAMPER_FORGE] < t->cfg.forge_max)) {
        int info;
        size_t len = forge(t, now_ms, &info);
        if (len) {
            *kind = TAMPER_FORGE;
            t->st.made[TAMPER_FORGE]++;
            t->st.forged_info += (uint64_t)info;
            return len;
        }
    }
    if (t->cfg.replay > 0.0f && unit(t) < t->cfg.replay) {
        if (req) {
            *kind = TAMPER_REPLAY;
            return 0;
        }
        if (t->last && dst >= 0 && dst < t->cfg.n && t->last[dst][0]) {
            size_t len = t->last[dst][0];
            memcpy(t->buf, &t->last[dst][1], len);
            *kind = TAMPER_REPLAY;
            t->st.made[TAMPER_REPLAY]++;
            return len;
        }
    }
    *kind = TAMPER_NONE;
    return 0;
}

size_t tamper_inject(struct tamper *t, int dst, uint64_t now_ms, const uint8_t **out,
                     int *kind)
{
    return inject(t, dst, now_ms, out, kind, 0);
}

size_t tamper_inject_req(struct tamper *t, int dst, uint64_t now_ms, const uint8_t **out,
                         int *kind)
{
    return inject(t, dst, now_ms, out, kind, 1);
}

void tamper_replayed(struct tamper *t)
{
    t->st.made[TAMPER_REPLAY]++;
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
    else if (tamper_layout_error(rc))
        t->st.rej_layout[kind]++;
    else if (rc == VIGIL_ERR_AUTH)
        t->st.rej_auth++;
    else if (rc == VIGIL_ERR_REPLAY)
        t->st.rej_replay++;
    else
        t->st.rej_other++;
}

int tamper_layout_error(int rc)
{
    return rc == VIGIL_ERR_TRUNC || rc == VIGIL_ERR_TOOBIG || rc == VIGIL_ERR_VERSION ||
           rc == VIGIL_ERR_KIND || rc == VIGIL_ERR_LENGTH || rc == VIGIL_ERR_MISMATCH;
}
