/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Fuzz target for the whole agent (firmware/agent.c and everything it
 * drives): an input is a mission choice and a script of operations on a
 * victim UAV (id 1) flying with an honest teammate (id 2):
 *
 *   byte 0     mission: patrol with paper or fast division, or a grid
 *              search with one of the choosers; bit 7: keyed team
 *   then ops   hostile BEACON built from fields, hostile INFO / GRID /
 *              INTENT / BEACON payload of any bytes, raw frame bytes (no
 *              seal), time steps (step + tx, frames exchanged with the
 *              honest teammate), detections, speed changes.
 *
 * Hostile frames are sealed as a key holder would (keyed runs) or as
 * anyone in range (keyless). In a keyed team a compromised key holder can
 * impersonate any id, so keyed hostile frames never use the honest
 * teammate's id (docs/security.md says why).
 *
 * Invariants checked after every operation (abort on violation); each is a
 * guarantee of docs/security.md:
 *   I1 a refused frame changes nothing but the rejection counters;
 *   I2 patrol: 0 <= a <= b <= L, 0 <= s <= L, and the own view is always
 *      encodable as a beacon (counts and sums within what a beacon
 *      carries);
 *   I3 whenever a beacon period has passed, the next tx yields a valid
 *      BEACON (patrol) or GRID/INTENT (grid) frame; tx never fails;
 *   I4 the setpoint lies on the path (patrol) or on the centre of a free
 *      cell (grid);
 *   I5 an own detection is recorded (unless the table is full of own
 *      sightings), raises its flag, and stays in the table;
 *   I6 grid: an accepted frame never lifts the sum of the visit counts
 *      above the documented merge bound (agent.h);
 *   I7 at the end, the honest teammate placed next to the victim divides
 *      with it at their next meeting (both ways), within
 *      VIGIL_REPLAY_WINDOW + 1 beacons.
 *
 * Build with libFuzzer: clang -fsanitize=fuzzer,address,undefined (make
 * fuzz); -DVIGIL_FUZZ_STANDALONE gives a main() that runs the files named
 * on the command line or writes seeds with `--seeds DIR`.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "vigil/agent.h"
#include "vigil/err.h"

#define CHECK(c)                                                              \
    do {                                                                      \
        if (!(c)) {                                                           \
            fprintf(stderr, "fuzz_agent: invariant failed at line %d: %s\n",  \
                    __LINE__, #c);                                            \
            abort();                                                          \
        }                                                                     \
    } while (0)

static const struct vigil_wire_key team_key = {
    {9, 8, 7, 6, 5, 4, 3, 2, 1, 0, 1, 2, 3, 4, 5, 6}};

#define BEACON_MS 1000u
#define GRID_W 8
#define GRID_H 6
#define CELL 5.0f
#define VMAX 2.0f

struct world {
    struct vigil_path path;
    struct vigil_agent_grid at;
    uint8_t blocked[GRID_W * GRID_H];
    struct vigil_agent a, b; /* victim, honest teammate */
    struct vigil_pose pa, pb;
    struct vigil_cmd ca, cb;
    uint32_t now;
    uint32_t last_beacon; /* when the victim last sent its periodic frame */
    int grid, keyed;
    uint32_t hostile_seq;
    struct vigil_agent_cfg cfg; /* the teammate's */
};

/* Bytes of the input, read front to back; zeros when exhausted. */
struct rd {
    const uint8_t *p;
    size_t n;
};

static uint8_t u8(struct rd *r)
{
    if (r->n == 0) {
        return 0;
    }
    r->n--;
    return *r->p++;
}

static uint16_t u16(struct rd *r)
{
    uint16_t lo = u8(r);
    return (uint16_t)(lo | (u8(r) << 8));
}

/* A float from one byte: mostly in [lo, hi], sometimes just outside or
 * extreme, so that range and tolerance checks are exercised. */
static float fbyte(struct rd *r, float lo, float hi)
{
    uint8_t b = u8(r);
    if (b == 255) {
        return 1e30f;
    }
    if (b == 254) {
        return -1e-3f;
    }
    return lo + (hi - lo) * (float)b / 250.0f;
}

static float path_len(const struct world *w)
{
    return vigil_path_length(&w->path);
}

static void world_init(struct world *w, uint8_t sel)
{
    memset(w, 0, sizeof *w);
    w->keyed = (sel & 0x80u) != 0;
    unsigned m = (sel & 0x7Fu) % (2u + VIGIL_GRID_ALG_COUNT);
    w->grid = m >= 2u;
    const struct vigil_pt sq[5] = {{0, 0}, {30, 0}, {30, 20}, {0, 20}, {0, 0}};
    CHECK(vigil_path_init(&w->path, sq, 5) == 0);
    w->blocked[9] = w->blocked[10] = w->blocked[20] = 1;
    w->at.grid.w = GRID_W;
    w->at.grid.h = GRID_H;
    w->at.grid.blocked = w->blocked;
    w->at.grid.start = 0;
    w->at.grid.d = 2;
    w->at.grid.alg = (uint8_t)(w->grid ? m - 2u : 0u);
    w->at.grid.seed = 7u;
    w->at.cell = CELL;
    struct vigil_agent_cfg c;
    memset(&c, 0, sizeof c);
    c.mission = w->grid ? VIGIL_MISSION_GRID : VIGIL_MISSION_PATROL;
    c.division = m == 1u ? VIGIL_DIV_FAST : VIGIL_DIV_PAPER;
    c.vmax = VMAX;
    c.z = 10.0f;
    c.rcomm = 10.0f;
    c.path = &w->path;
    c.grid = &w->at;
    c.s0 = -1.0f;
    c.beacon_ms = BEACON_MS;
    c.info_ms = 500u;
    c.contact_ms = 3000u;
    c.key = w->keyed ? &team_key : NULL;
    c.seed = 3u;
    c.id = 1;
    c.dir0 = 1;
    CHECK(vigil_agent_init(&w->a, &c) == 0);
    c.id = 2;
    c.dir0 = -1;
    c.seed = 4u;
    CHECK(vigil_agent_init(&w->b, &c) == 0);
    w->cfg = c;
    if (w->grid) {
        w->pa = (struct vigil_pose){0.5f * CELL, 0.5f * CELL, 10.0f};
        w->pb = w->pa;
    } else {
        w->pa = (struct vigil_pose){10.0f, 0.0f, 10.0f};
        w->pb = (struct vigil_pose){14.0f, 0.0f, 10.0f};
    }
    w->hostile_seq = 1u;
}

/* Bytes [from, to) of two objects equal; a plain loop kept out of the
 * fuzzer's comparison tracing (a traced 17 KB memcmp per frame would cost
 * most of the run), eight bytes at a time (a byte loop was 7 % of the run). */
#if defined(__clang__)
__attribute__((no_sanitize("coverage")))
#endif
static int same_bytes(const void *x, const void *y, size_t from, size_t to)
{
    const unsigned char *p = x, *q = y;
    uint64_t diff = 0;
    size_t i = from;
    for (; i + 8u <= to; i += 8u) {
        uint64_t u, v;
        memcpy(&u, p + i, 8);
        memcpy(&v, q + i, 8);
        diff |= u ^ v;
    }
    for (; i < to; i++) {
        diff |= (uint64_t)(p[i] ^ q[i]);
    }
    return diff == 0;
}

/* Everything but the statistics. */
static int same_state(const struct vigil_agent *x, const struct vigil_agent *y)
{
    size_t st = offsetof(struct vigil_agent, stats);
    size_t end = st + sizeof x->stats;
    return same_bytes(x, y, 0, st) && same_bytes(x, y, end, sizeof *x);
}

static void check_view(const struct world *w)
{
    if (w->grid) {
        return;
    }
    const struct vigil_patrol_view *v = vigil_agent_view(&w->a);
    if (v == NULL) {
        return;
    }
    float L = path_len(w);
    CHECK(v->a >= 0.0f && v->a <= v->b && v->b <= L);        /* I2 */
    CHECK(v->s >= 0.0f && v->s <= L);
    struct vigil_beacon b = {.s = v->s, .a = v->a, .b = v->b, .path_len = L,
                             .vmax = v->vmax, .vl = v->vl, .vr = v->vr, .nl = v->nl,
                             .nr = v->nr, .dir = v->dir, .flags = v->flags};
    uint8_t pl[VIGIL_BEACON_LEN];
    CHECK(vigil_beacon_encode(&b, pl, sizeof pl) == (int)VIGIL_BEACON_LEN);
}

static void check_cmd(const struct world *w, const struct vigil_cmd *cmd)
{
    CHECK(isfinite(cmd->x) && isfinite(cmd->y) && isfinite(cmd->z) &&
          isfinite(cmd->speed));
    if (cmd->mode == VIGIL_CMD_HOLD) {
        return;
    }
    if (w->grid) {                                               /* I4 */
        float fx = cmd->x / CELL - 0.5f, fy = cmd->y / CELL - 0.5f;
        int cx = (int)lrintf(fx), cy = (int)lrintf(fy);
        CHECK(fabsf(fx - (float)cx) < 1e-4f && fabsf(fy - (float)cy) < 1e-4f);
        CHECK(cx >= 0 && cx < GRID_W && cy >= 0 && cy < GRID_H);
        CHECK(vigil_grid_is_free(vigil_agent_grid(&w->a), (uint16_t)(cy * GRID_W + cx)));
    } else {
        struct vigil_pt q = {cmd->x, cmd->y};
        float s = vigil_path_locate(&w->path, q);
        struct vigil_pt on = vigil_path_at(&w->path, s);
        CHECK(hypotf(on.x - q.x, on.y - q.y) < 1e-3f);
    }
}

/* Sum of the victim's visit counts (vigil_grid_visits for every cell,
 * read straight from the grid and kept out of the coverage tracing: through
 * the accessor it was 10 % of the run). */
#if defined(__clang__)
__attribute__((no_sanitize("coverage")))
#endif
static uint32_t visit_sum(const struct world *w)
{
    const struct vigil_grid *g = vigil_agent_grid(&w->a);
    uint32_t sum = 0;
    for (uint16_t c = 0; c < g->ncells; c++) {
        sum += g->u[c];
    }
    return sum;
}

/* The merge bound of agent.h for the largest team: counts summed over the
 * cells never exceed 1 + n (1 + t x 2 vmax / cell) through merges, t the
 * time since the victim's first step (at 100 ms). */
static float merge_bound(const struct world *w)
{
    float t = (float)(w->now - 100u) * 0.001f;
    return 1.0f + ((float)VIGIL_GRID_MAX_UAVS + 1.0f) * (1.0f + t * 2.0f * VMAX / CELL);
}

static int victim_rx(struct world *w, const uint8_t *f, size_t n)
{
    static struct vigil_agent before;
    before = w->a;
    uint32_t sum = w->grid ? visit_sum(w) : 0u;
    int rc = vigil_agent_rx(&w->a, f, n, w->now);
    if (rc < 0) {
        CHECK(same_state(&w->a, &before));                       /* I1 */
        CHECK(w->a.stats.rx_rejected == before.stats.rx_rejected + 1u);
    } else if (w->grid) {
        float after = (float)visit_sum(w);                       /* I6 */
        CHECK(after <= (float)sum || after <= merge_bound(w) + 1.0f);
    }
    check_view(w);
    return rc;
}

static void hostile(struct world *w, uint8_t kind, uint16_t sender, const uint8_t *pl,
                    size_t n)
{
    if (w->keyed && sender == 2u) {
        sender = 3u;
    }
    uint8_t f[VIGIL_FRAME_MAX];
    int k = vigil_wire_seal(w->keyed ? &team_key : NULL, kind, sender, w->hostile_seq++,
                            pl, n, f, sizeof f);
    if (k > 0) {
        (void)victim_rx(w, f, (size_t)k);
    }
}

/* Drain the victim's frames (to the honest teammate); I3. */
static void victim_tx(struct world *w)
{
    uint8_t f[VIGIL_FRAME_MAX];
    int due = w->a.started && (uint32_t)(w->now - w->last_beacon) >= BEACON_MS;
    int periodic = 0, n, count = 0;
    while ((n = vigil_agent_tx(&w->a, f, sizeof f, w->now)) > 0) {
        struct vigil_frame_hdr h;
        const uint8_t *p;
        int m = vigil_wire_open(w->keyed ? &team_key : NULL, f, (size_t)n, &h, &p);
        CHECK(m >= 0);
        if (h.kind == VIGIL_FRAME_BEACON) {
            struct vigil_beacon b;
            CHECK(vigil_beacon_decode(p, (size_t)m, &b) == 0);
            periodic = 1;
        } else if (h.kind == VIGIL_FRAME_GRID) {
            periodic = 1;
        }
        (void)vigil_agent_rx(&w->b, f, (size_t)n, w->now);
        CHECK(++count < 8);
    }
    CHECK(n == 0);                                               /* tx never fails */
    if (due) {
        CHECK(periodic);                                         /* I3 */
    }
    if (periodic) {
        w->last_beacon = w->now;
    }
}

static void teammate_tx(struct world *w)
{
    uint8_t f[VIGIL_FRAME_MAX];
    int n;
    while ((n = vigil_agent_tx(&w->b, f, sizeof f, w->now)) > 0) {
        (void)victim_rx(w, f, (size_t)n);
    }
}

static void fly(struct vigil_pose *p, const struct vigil_cmd *c, float dt)
{
    float dx = c->x - p->x, dy = c->y - p->y, d = hypotf(dx, dy);
    float step = c->speed * dt;
    if (d <= step || d == 0.0f) {
        p->x = c->x;
        p->y = c->y;
    } else {
        p->x += dx / d * step;
        p->y += dy / d * step;
    }
}

static void step(struct world *w, uint32_t dt_ms)
{
    w->now += dt_ms;
    CHECK(vigil_agent_step(&w->a, w->now, &w->pa, &w->ca) == 0);
    check_cmd(w, &w->ca);
    check_view(w);
    CHECK(vigil_agent_step(&w->b, w->now, &w->pb, &w->cb) == 0);
    victim_tx(w);
    teammate_tx(w);
    float dt = (float)dt_ms * 0.001f;
    fly(&w->pa, &w->ca, dt);
    fly(&w->pb, &w->cb, dt);
}

/* A hostile beacon from fields, in range for the path most of the time. */
static void op_beacon(struct world *w, struct rd *r)
{
    float L = path_len(w);
    struct vigil_beacon b;
    b.x = fbyte(r, -5, 35);
    b.y = fbyte(r, -5, 25);
    b.z = 10.0f;
    b.s = fbyte(r, 0, L);
    b.a = fbyte(r, 0, L);
    b.b = fbyte(r, b.a, L);
    b.path_len = u8(r) < 240 ? L : fbyte(r, 1, 200);
    b.vmax = fbyte(r, 0.01f, VIGIL_SPEED_MAX);
    uint8_t c = u8(r);
    b.nl = c & 1 ? (uint16_t)(VIGIL_TEAM_MAX - 1u - (c >> 4)) : (uint16_t)(c >> 1);
    c = u8(r);
    b.nr = c & 1 ? (uint16_t)(VIGIL_TEAM_MAX - 1u - b.nl - (c >> 4 > 0)) : (uint16_t)(c >> 1);
    if ((unsigned)b.nl + b.nr >= VIGIL_TEAM_MAX) {
        b.nr = (uint16_t)(VIGIL_TEAM_MAX - 1u - b.nl);
    }
    b.vl = (float)b.nl * VIGIL_SPEED_MAX * (float)u8(r) / 255.0f;
    b.vr = (float)b.nr * VIGIL_SPEED_MAX * (float)u8(r) / 255.0f;
    b.dir = u8(r) & 1 ? 1 : -1;
    b.flags = u8(r) & 7u;
    uint16_t sender = (uint16_t)(1u + u8(r) % 6u);
    uint8_t pl[VIGIL_BEACON_LEN];
    if (vigil_beacon_encode(&b, pl, sizeof pl) == (int)VIGIL_BEACON_LEN) {
        hostile(w, VIGIL_FRAME_BEACON, sender, pl, sizeof pl);
    }
}

/* A hostile payload: for grid kinds, a valid header from the victim's own
 * grid with the rest from the input, so the counters get exercised. */
static void op_payload(struct world *w, struct rd *r)
{
    static const uint8_t kinds[4] = {VIGIL_FRAME_BEACON, VIGIL_FRAME_INFO,
                                     VIGIL_FRAME_GRID, VIGIL_FRAME_INTENT};
    uint8_t kind = kinds[u8(r) & 3u];
    uint16_t sender = (uint16_t)(1u + u8(r) % 6u);
    size_t n = u8(r);
    uint8_t pl[VIGIL_FRAME_MAX];
    memset(pl, 0, sizeof pl);
    size_t hdr = 0;
    if (w->grid && (kind == VIGIL_FRAME_GRID || kind == VIGIL_FRAME_INTENT)) {
        const struct vigil_grid *g = vigil_agent_grid(&w->a);
        int m = kind == VIGIL_FRAME_GRID
                    ? vigil_grid_chunk_encode(g, (uint16_t)(u8(r) % vigil_grid_chunk_count(g)),
                                              pl, sizeof pl)
                    : vigil_grid_intent_encode(g, pl, sizeof pl);
        CHECK(m > 0);
        pl[VIGIL_GRID_AT_ID] = (uint8_t)(sender - 1u); /* speaks for its sender */
        hdr = kind == VIGIL_FRAME_GRID ? VIGIL_GRID_CHUNK_HDR : VIGIL_GRID_HDR;
        n = (size_t)m;
    } else if (kind == VIGIL_FRAME_BEACON) {
        n = VIGIL_BEACON_LEN;
    } else if (kind == VIGIL_FRAME_INFO) {
        n = 3u + (n % 80u);
    }
    if (n > VIGIL_GRID_PAYLOAD_MAX) {
        n = VIGIL_GRID_PAYLOAD_MAX;
    }
    for (size_t i = hdr; i < n; i++) {
        pl[i] = u8(r);
    }
    if (kind == VIGIL_FRAME_INFO && n >= 3) { /* keep the length consistent */
        size_t cnt = pl[1] % (n - 2);
        pl[1] = (uint8_t)cnt;
        pl[2 + cnt] = (uint8_t)((n - 3 - cnt) / 16u);
        n = 3 + cnt + 16u * pl[2 + cnt];
    }
    if (kind == VIGIL_FRAME_BEACON) {
        uint32_t id = VIGIL_BUILD_ID; /* mostly our build */
        if ((pl[0] & 15u) != 0u) {
            for (int i = 0; i < 4; i++) {
                pl[46 + i] = (uint8_t)(id >> (8 * i));
            }
        }
    }
    hostile(w, kind, sender, pl, n);
}

static void op_raw(struct world *w, struct rd *r)
{
    size_t n = u8(r) % (VIGIL_FRAME_MAX + 8u);
    uint8_t f[VIGIL_FRAME_MAX + 8];
    for (size_t i = 0; i < n; i++) {
        f[i] = u8(r);
    }
    (void)victim_rx(w, f, n);
}

static void op_detect(struct world *w, struct rd *r)
{
    uint16_t id = u16(r);
    int known = vigil_info_knows(vigil_agent_info(&w->a), id);
    int rc = vigil_agent_detect(&w->a, id, w->pa.x, w->pa.y, w->now);
    const struct vigil_info *in = vigil_agent_info(&w->a);
    unsigned own = 0;
    for (unsigned i = 0; i < in->n_ev; i++) {
        own += in->ev[i].by == 1u;
    }
    if (rc == VIGIL_ERR_NOSPC) {
        CHECK(own == VIGIL_EVENT_MAX);                           /* I5 */
        return;
    }
    CHECK(rc == (known ? 0 : 1));
    CHECK(vigil_info_knows(in, id));
    CHECK(in->v[id % VIGIL_INFO_LEN] >= 1u);
    for (unsigned i = 0; i < in->n_ev; i++) {
        if (in->ev[i].id == id) {
            CHECK(in->ev[i].by == 1u);
        }
    }
}

/* I7: an honest teammate (id 2, rebooted next to the victim with a boot
 * count in its sequence numbers) divides with it at their next meeting,
 * both ways, within VIGIL_REPLAY_WINDOW + 1 beacons. */
static void check_teammate_divides(struct world *w)
{
    if (w->grid || vigil_agent_view(&w->a) == NULL) {
        return;
    }
    struct vigil_agent_cfg c = w->cfg;
    c.s0 = vigil_agent_view(&w->a)->s;
    c.seq0 = 0x40000000u;
    CHECK(vigil_agent_init(&w->b, &c) == 0);
    w->pb = w->pa;
    uint32_t div_a = w->a.stats.divisions;
    for (int k = 0; k <= VIGIL_REPLAY_WINDOW + 1 &&
                    (w->a.stats.divisions == div_a || w->b.stats.divisions == 0u);
         k++) {
        w->now += BEACON_MS;
        CHECK(vigil_agent_step(&w->a, w->now, &w->pa, &w->ca) == 0);
        CHECK(vigil_agent_step(&w->b, w->now, &w->pa, &w->cb) == 0);
        victim_tx(w);
        teammate_tx(w);
    }
    CHECK(w->a.stats.divisions > div_a);
    CHECK(w->b.stats.divisions > 0u);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* The world after init and a first step, built once per mission and
     * key mode and restored by copy for every input (the agents point into
     * w, so the copy is taken of and restored into w itself). */
    static struct world w;
    static struct world snap[2][2u + VIGIL_GRID_ALG_COUNT];
    static uint8_t have[2][2u + VIGIL_GRID_ALG_COUNT];
    struct rd r = {data, size};
    if (size == 0) {
        return 0;
    }
    uint8_t sel = u8(&r);
    unsigned keyed = (sel & 0x80u) != 0u, m = (sel & 0x7Fu) % (2u + VIGIL_GRID_ALG_COUNT);
    if (!have[keyed][m]) {
        world_init(&w, (uint8_t)((keyed << 7) | m));
        step(&w, 100);
        snap[keyed][m] = w;
        have[keyed][m] = 1;
    } else {
        w = snap[keyed][m];
    }
    for (unsigned ops = 0; r.n > 0 && ops < 96; ops++) {
        uint8_t op = u8(&r);
        switch (op % 8u) {
        case 0: op_beacon(&w, &r); break;
        case 1: case 2: op_payload(&w, &r); break;
        case 3: op_raw(&w, &r); break;
        case 4: case 5: step(&w, 50u + 10u * (uint32_t)u8(&r)); break;
        case 6: op_detect(&w, &r); break;
        default:
            if ((op & 0x80u) != 0u) {
                float v = fbyte(&r, 0.1f, 3.0f);
                int rc = vigil_agent_set_speed(&w.a, v);
                CHECK(rc == 0 || rc == VIGIL_ERR_RANGE);
            } else {
                step(&w, (uint32_t)BEACON_MS * (1u + (op >> 3 & 7u)));
            }
            break;
        }
    }
    check_teammate_divides(&w);
    return 0;
}

#ifdef VIGIL_FUZZ_STANDALONE
static int run_file(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) {
        perror(path);
        return 1;
    }
    static uint8_t tmp[1 << 16];
    size_t n = fread(tmp, 1, sizeof tmp, fp);
    fclose(fp);
    uint8_t *buf = malloc(n > 0 ? n : 1);
    CHECK(buf != NULL);
    memcpy(buf, tmp, n);
    LLVMFuzzerTestOneInput(buf, n);
    free(buf);
    return 0;
}

/* One seed per mission and key mode: a few steps, each kind of op. */
static void write_seeds(const char *dir)
{
    for (unsigned m = 0; m < 2u + VIGIL_GRID_ALG_COUNT; m++) {
        for (unsigned keyed = 0; keyed < 2; keyed++) {
            uint8_t s[64];
            size_t n = 0;
            s[n++] = (uint8_t)(m | (keyed << 7));
            s[n++] = 4; s[n++] = 20;               /* step */
            s[n++] = 0;                            /* beacon */
            for (int i = 0; i < 13; i++) {
                s[n++] = (uint8_t)(37 * i + 11);
            }
            s[n++] = 5; s[n++] = 90;               /* step */
            s[n++] = 1; s[n++] = (uint8_t)(1 + m % 3); s[n++] = 3; s[n++] = 40; s[n++] = 0;
            for (int i = 0; i < 12; i++) {
                s[n++] = (uint8_t)(0xFF - i);
            }
            s[n++] = 6; s[n++] = 9; s[n++] = 0;    /* detect id 9 */
            s[n++] = 7 | (2 << 3);                 /* 3 beacon periods */
            char path[1024];
            snprintf(path, sizeof path, "%s/agent-%u-%s", dir, m, keyed ? "keyed" : "keyless");
            FILE *fp = fopen(path, "wb");
            CHECK(fp != NULL);
            CHECK(fwrite(s, 1, n, fp) == n);
            fclose(fp);
        }
    }
}

int main(int argc, char **argv)
{
    if (argc == 3 && strcmp(argv[1], "--seeds") == 0) {
        write_seeds(argv[2]);
        return 0;
    }
    int bad = 0;
    for (int i = 1; i < argc; i++) {
        bad |= run_file(argv[i]);
    }
    printf("fuzz_agent: %d input(s) checked\n", argc - 1);
    return bad;
}
#endif
