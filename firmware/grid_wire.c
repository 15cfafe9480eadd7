/* SPDX-License-Identifier: BSD-3-Clause */
/* Grid fusion (join, teammate table) and the GRID / INTENT payloads;
 * docs/design/grid.md gives the layouts and the fusion rules. */
#include "grid_int.h"

#include <string.h>

#include "vigil/err.h"

/* raise_u for a received value, within *credit visits (NULL: unbounded);
 * a raise cut short counts in *clipped. */
static int merge_u(struct vigil_grid *g, uint16_t c, uint16_t v, uint32_t *credit,
                   uint32_t *clipped)
{
#if VIGIL_GRID_COMPACT
    if (v > VIGIL_GRID_U_MAX) {
        v = VIGIL_GRID_U_MAX; /* a full-layout sender's count, saturated here */
    }
#endif
    if (credit != NULL && v > g->u[c] && (uint32_t)(v - g->u[c]) > *credit) {
        v = (uint16_t)(g->u[c] + *credit);
        (*clipped)++;
    }
    if (credit != NULL && v > g->u[c]) {
        *credit -= (uint32_t)(v - g->u[c]);
    }
    return raise_u(g, c, v);
}

/* ---- fusion -------------------------------------------------------------- */

/* Last-writer-wins on step for a teammate's (cell, target, phase); equal
 * steps resolve to the larger tuple so the join stays commutative. */
static void merge_peer(struct vigil_grid *g, int j, uint32_t step1, uint16_t cell,
                       uint16_t target, uint8_t phase)
{
    if (j == (int)g->id) {
        return;
    }
    uint64_t mine = ((uint64_t)g->peer_cell[j] << 24) |
                    ((uint64_t)g->peer_target[j] << 8) | g->peer_phase[j];
    uint64_t theirs = ((uint64_t)cell << 24) | ((uint64_t)target << 8) | phase;
    if (step1 > g->peer_step[j] || (step1 == g->peer_step[j] && theirs > mine)) {
        g->peer_step[j] = step1;
        g->peer_cell[j] = cell;
        g->peer_target[j] = target;
        g->peer_phase[j] = phase;
    }
}

int vigil_grid_join(struct vigil_grid *dst, const struct vigil_grid *src)
{
    if (dst == NULL || src == NULL || dst->w != src->w || dst->h != src->h ||
        dst->alg != src->alg || dst->d != src->d ||
        memcmp(dst->blocked, src->blocked, sizeof(dst->blocked)) != 0) {
        return VIGIL_ERR_INVAL;
    }
    int nx = naux(dst->alg);
    for (uint16_t c = 0u; c < dst->ncells; c++) {
        (void)raise_u(dst, c, src->u[c]);
        for (int k = 0; k < nx; k++) {
            (void)raise_x(dst, c, k, gi_x(src, c, k));
        }
    }
    for (int j = 0; j < VIGIL_GRID_MAX_UAVS; j++) {
        if (src->peer_step[j] != 0u) {
            merge_peer(dst, j, src->peer_step[j], src->peer_cell[j],
                       src->peer_target[j], src->peer_phase[j]);
        }
    }
    /* src's own position is news about teammate src->id. */
    merge_peer(dst, src->id, src->moves + src->home_moves + 1u, src->cur,
               src->target, src->phase);
    return VIGIL_OK;
}

bool vigil_grid_same_counters(const struct vigil_grid *a, const struct vigil_grid *b)
{
    if (a->ncells != b->ncells || a->alg != b->alg) {
        return false;
    }
    if (memcmp(a->u, b->u, sizeof(a->u[0]) * a->ncells) != 0) {
        return false;
    }
    int nx = naux(a->alg);
    for (uint16_t c = 0u; c < a->ncells; c++) {
        for (int k = 0; k < nx; k++) {
            if (gi_x(a, c, k) != gi_x(b, c, k)) {
                return false;
            }
        }
    }
    return true;
}

/* ---- payloads -------------------------------------------------------------- */

static uint16_t per_chunk(uint8_t alg)
{
    unsigned rec = 2u + 2u * (unsigned)naux(alg);
    unsigned per = (VIGIL_GRID_PAYLOAD_MAX - VIGIL_GRID_CHUNK_HDR) / rec;
    return (uint16_t)(per > 255u ? 255u : per);
}

uint16_t vigil_grid_chunk_count(const struct vigil_grid *g)
{
    VIGIL_ASSERT(g != NULL);
    uint16_t per = per_chunk(g->alg);
    return (uint16_t)((g->ncells + per - 1u) / per);
}

static void put_header(const struct vigil_grid *g, uint8_t *buf)
{
    wr32(buf + VIGIL_GRID_AT_BUILD, VIGIL_BUILD_ID);
    buf[VIGIL_GRID_AT_ALG] = g->alg;
    buf[VIGIL_GRID_AT_W] = (uint8_t)g->w;
    buf[VIGIL_GRID_AT_H] = (uint8_t)g->h;
    buf[VIGIL_GRID_AT_ID] = g->id;
}

/* The build id first: it sits at byte 0 in every layout, so a payload of
 * another build is named as such, whatever its length, before any field is
 * read with our layout. */
static int check_build(const uint8_t *buf, size_t len)
{
    if (len < 4u) {
        return VIGIL_ERR_LENGTH;
    }
    return rd32(buf + VIGIL_GRID_AT_BUILD) == VIGIL_BUILD_ID ? VIGIL_OK
                                                             : VIGIL_ERR_MISMATCH;
}

static int check_header(const struct vigil_grid *g, const uint8_t *buf)
{
    if (buf[VIGIL_GRID_AT_ALG] != g->alg || buf[VIGIL_GRID_AT_W] != (uint8_t)g->w ||
        buf[VIGIL_GRID_AT_H] != (uint8_t)g->h) {
        return VIGIL_ERR_KIND;
    }
    if (buf[VIGIL_GRID_AT_ID] >= VIGIL_GRID_MAX_UAVS) {
        return VIGIL_ERR_ID;
    }
    return VIGIL_OK;
}

int vigil_grid_chunk_encode(const struct vigil_grid *g, uint16_t index,
                            uint8_t *buf, size_t cap)
{
    if (g == NULL || buf == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (index >= vigil_grid_chunk_count(g)) {
        return VIGIL_ERR_RANGE;
    }
    uint16_t per = per_chunk(g->alg);
    uint16_t first = (uint16_t)(index * per);
    uint16_t n = (uint16_t)(g->ncells - first < per ? g->ncells - first : per);
    int nx = naux(g->alg);
    size_t len = VIGIL_GRID_CHUNK_HDR + (size_t)n * (2u + 2u * (size_t)nx);
    if (cap < len) {
        return VIGIL_ERR_NOSPC;
    }
    put_header(g, buf);
    wr16(buf + VIGIL_GRID_HDR, first);
    buf[VIGIL_GRID_HDR + 2] = (uint8_t)n;
    uint8_t *q = buf + VIGIL_GRID_CHUNK_HDR;
    for (uint16_t i = 0u; i < n; i++) {
        uint16_t c = (uint16_t)(first + i);
        wr16(q, g->u[c]);
        q += 2;
        for (int k = 0; k < nx; k++) {
            wr16(q, gi_x(g, c, k));
            q += 2;
        }
    }
    return (int)len;
}

uint16_t vigil_grid_sync_next(struct vigil_grid *g)
{
    VIGIL_ASSERT(g != NULL);
    uint16_t n = vigil_grid_chunk_count(g);
    uint16_t i = (uint16_t)(g->sync_next % n);
    g->sync_next = (uint16_t)((i + 1u) % n);
    return i;
}

int vigil_grid_chunk_decode(struct vigil_grid *g, const uint8_t *buf, size_t len)
{
    return vigil_grid_chunk_merge(g, buf, len, NULL, NULL);
}

int vigil_grid_chunk_merge(struct vigil_grid *g, const uint8_t *buf, size_t len,
                           uint32_t *credit, uint32_t *clipped)
{
    if (g == NULL || buf == NULL) {
        return VIGIL_ERR_INVAL;
    }
    int rc = check_build(buf, len);
    if (rc != VIGIL_OK) {
        return rc;
    }
    if (len < VIGIL_GRID_CHUNK_HDR || len > VIGIL_GRID_PAYLOAD_MAX) {
        return VIGIL_ERR_LENGTH;
    }
    rc = check_header(g, buf);
    if (rc != VIGIL_OK) {
        return rc;
    }
    uint16_t first = rd16(buf + VIGIL_GRID_HDR);
    uint16_t n = buf[VIGIL_GRID_HDR + 2];
    int nx = naux(g->alg);
    size_t rec = 2u + 2u * (size_t)nx;
    if (len != VIGIL_GRID_CHUNK_HDR + (size_t)n * rec) {
        return VIGIL_ERR_LENGTH;
    }
    if ((uint32_t)first + n > g->ncells) {
        return VIGIL_ERR_RANGE;
    }
    const uint8_t *q = buf + VIGIL_GRID_CHUNK_HDR;
    for (uint16_t i = 0u; i < n; i++) {
        uint16_t c = (uint16_t)(first + i);
        for (int k = 0; k <= nx; k++) {
            uint16_t v = rd16(q + rec * i + 2u * (size_t)k);
            bool closed = k > 0 && nx == 4 &&
                          gi_nb(g, c, k - 1) == VIGIL_GRID_NONE;
            if (v != 0u && (blocked_bit(g, c) || closed)) {
                return VIGIL_ERR_RANGE;
            }
        }
    }
    int raised = 0;
    for (uint16_t i = 0u; i < n; i++) {
        uint16_t c = (uint16_t)(first + i);
        raised += merge_u(g, c, rd16(q), credit, clipped);
        q += 2;
        for (int k = 0; k < nx; k++) {
            raised += raise_x(g, c, k, rd16(q));
            q += 2;
        }
    }
    return raised;
}

int vigil_grid_intent_encode(const struct vigil_grid *g, uint8_t *buf, size_t cap)
{
    if (g == NULL || buf == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (cap < VIGIL_GRID_INTENT_LEN) {
        return VIGIL_ERR_NOSPC;
    }
    int nx = naux(g->alg);
    uint16_t aux = 0u;
    if (nx == 1) {
        aux = gi_x(g, g->last_from, 0);
    } else if (nx == 4 && g->last_dir < 4u) {
        aux = gi_x(g, g->last_from, g->last_dir);
    }
    put_header(g, buf);
    uint8_t *q = buf + VIGIL_GRID_HDR;
    q[0] = g->phase;
    wr32(q + 1, g->moves + g->home_moves);
    wr16(q + 5, g->last_from);
    wr16(q + 7, g->cur);
    wr16(q + 9, g->u[g->cur]);
    q[11] = g->last_dir;
    wr16(q + 12, aux);
    wr16(q + 14, g->target);
    return (int)VIGIL_GRID_INTENT_LEN;
}

int vigil_grid_intent_decode(struct vigil_grid *g, const uint8_t *buf, size_t len)
{
    int rc = vigil_grid_intent_merge(g, buf, len, NULL, NULL);
    return rc < 0 ? rc : VIGIL_OK;
}

int vigil_grid_intent_merge(struct vigil_grid *g, const uint8_t *buf, size_t len,
                            uint32_t *credit, uint32_t *clipped)
{
    if (g == NULL || buf == NULL) {
        return VIGIL_ERR_INVAL;
    }
    int rc = check_build(buf, len);
    if (rc != VIGIL_OK) {
        return rc;
    }
    if (len != VIGIL_GRID_INTENT_LEN) {
        return VIGIL_ERR_LENGTH;
    }
    rc = check_header(g, buf);
    if (rc != VIGIL_OK) {
        return rc;
    }
    const uint8_t *q = buf + VIGIL_GRID_HDR;
    uint8_t phase = q[0];
    uint32_t step = rd32(q + 1);
    uint16_t from = rd16(q + 5), to = rd16(q + 7), uto = rd16(q + 9);
    uint8_t dir = q[11];
    uint16_t aux = rd16(q + 12), target = rd16(q + 14);
    int nx = naux(g->alg);
    if (phase > VIGIL_GRID_DONE || step == 0xFFFFFFFFu ||
        !gi_free(g, from) || !gi_free(g, to) ||
        (target != VIGIL_GRID_NONE && !gi_free(g, target))) {
        return VIGIL_ERR_RANGE;
    }
    if (dir == DIR_NONE ? to != from
                        : (dir > 3u || gi_nb(g, from, dir) != to)) {
        return VIGIL_ERR_RANGE;
    }
    if ((nx == 0 && aux != 0u) || (nx == 4 && dir == DIR_NONE && aux != 0u)) {
        return VIGIL_ERR_RANGE;
    }
    int raised = merge_u(g, to, uto, credit, clipped);
    if (nx == 1) {
        (void)raise_x(g, from, 0, aux);
    } else if (nx == 4 && dir != DIR_NONE) {
        (void)raise_x(g, from, dir, aux);
    }
    merge_peer(g, buf[VIGIL_GRID_AT_ID], step + 1u, to, target, phase);
    return raised;
}

unsigned vigil_grid_team(const struct vigil_grid *g)
{
    VIGIL_ASSERT(g != NULL);
    unsigned n = 1u;
    for (int j = 0; j < VIGIL_GRID_MAX_UAVS; j++) {
        n += j != (int)g->id && g->peer_step[j] != 0u;
    }
    return n;
}
