/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Tests for responding to events: the life cycle of events as a
 * join (info.c), and responder agents (agent.c, VIGIL_AGENT_RESPOND) that
 * claim, leave the patrol, fly along the coverage path, dwell, resolve and
 * rejoin. Everything goes through the real agents and frames; a small 2-D
 * world delivers a frame sent at one tick to every live agent within
 * Rcomm at the next tick.
 */
#include "vt.h"
#include "vigil/agent.h"
#include "vigil/err.h"
#include "vigil/plan.h"
#include "plan_cases.h"

/* ---- the life cycle is a join ---------------------------------------------- */

/* The one sighting of each id (a team without conflicting reports), with a
 * random life cycle: phase, a generation in 0..3, a holder in 1..4. */
static struct vigil_event life_event(struct vigil_rng *r, uint16_t id)
{
    struct vigil_event e = {id, (uint16_t)(1 + id % 3), 100u * id, (float)id, 1.0f, 0u};
    unsigned ph = vigil_rng_below(r, 3);
    if (ph != VIGIL_EV_SEEN) {
        e.life = VIGIL_EV_LIFE(ph, vigil_rng_below(r, 4), 1 + vigil_rng_below(r, 4));
    }
    return e;
}

/* A state over ids 0..5 (fits the table, so the sighting policy is a join
 * too; info.h). Built through the public calls: note, then life. */
static void life_state(struct vigil_rng *r, struct vigil_info *a)
{
    vigil_info_init(a);
    for (uint16_t id = 0; id < 6; id++) {
        if (vigil_rng_below(r, 3) == 0) {
            continue;
        }
        struct vigil_event e = life_event(r, id);
        struct vigil_event seen = e;
        seen.life = 0u;
        assert_int_equal(vigil_info_note(a, &seen), 1);
        if (e.life != 0u) {
            assert_int_equal(vigil_info_life(a, id, e.life), 1);
        }
    }
}

/* Same events (any table order) with the same sighting and life cycle. */
static void assert_same_events(const struct vigil_info *a, const struct vigil_info *b)
{
    assert_int_equal(a->n_ev, b->n_ev);
    for (unsigned i = 0; i < a->n_ev; i++) {
        const struct vigil_event *o = vigil_info_find(b, a->ev[i].id);
        assert_non_null(o);
        assert_memory_equal(&a->ev[i], o, sizeof *o);
    }
}

/* The order of info.h, written out field by field: phase, generation,
 * then the higher holder. */
static int life_less(const struct vigil_event *a, const struct vigil_event *b)
{
    if (VIGIL_EV_PHASE(a->life) != VIGIL_EV_PHASE(b->life)) {
        return VIGIL_EV_PHASE(a->life) < VIGIL_EV_PHASE(b->life);
    }
    if (VIGIL_EV_GEN(a->life) != VIGIL_EV_GEN(b->life)) {
        return VIGIL_EV_GEN(a->life) < VIGIL_EV_GEN(b->life);
    }
    return VIGIL_EV_HOLDER(a->life) < VIGIL_EV_HOLDER(b->life);
}

static void life_fusion_laws_random(void **state)
{
    (void)state;
    struct vigil_rng r;
    vigil_rng_seed(&r, 2013u, 13u);
    unsigned moved = 0;
    for (int it = 0; it < 1200; it++) {
        struct vigil_info a, b, c, ab, ba, abc1, abc2, bc, aa;
        life_state(&r, &a);
        life_state(&r, &b);
        life_state(&r, &c);
        aa = a;
        vigil_info_fuse(&aa, &a); /* idempotent */
        assert_same_events(&aa, &a);
        ab = a;
        vigil_info_fuse(&ab, &b);
        ba = b;
        vigil_info_fuse(&ba, &a); /* commutative */
        assert_same_events(&ab, &ba);
        abc1 = ab;
        vigil_info_fuse(&abc1, &c);
        bc = b;
        vigil_info_fuse(&bc, &c);
        abc2 = a;
        vigil_info_fuse(&abc2, &bc); /* associative */
        assert_same_events(&abc1, &abc2);
        /* the join is the larger of the two in the documented order, and
         * never below either input (a state only moves forward) */
        for (unsigned i = 0; i < ab.n_ev; i++) {
            const struct vigil_event *j = &ab.ev[i];
            const struct vigil_event *x = vigil_info_find(&a, j->id);
            const struct vigil_event *y = vigil_info_find(&b, j->id);
            const struct vigil_event *want = x == NULL ? y
                                             : y == NULL ? x
                                             : life_less(x, y) ? y : x;
            assert_int_equal(j->life, want->life);
            moved += x != NULL && y != NULL && x->life != y->life;
        }
    }
    assert_true(moved > 100); /* the draws really disagree often */
}

/* The rank of a word within its phase: generation, then holder. */
static uint32_t life_who(uint32_t life)
{
    return life & (((uint32_t)1 << 22) - 1u);
}

/* Chunks lost, duplicated and reordered move a copy up, never past the
 * join of what it heard; and once both senders have been heard often
 * enough the copy reaches a fixed point that is the join itself, except
 * for an event where a resolution ranks below a claim of the same event
 * elsewhere (a later generation still open): there the copy keeps the
 * claim until that claim's own resolution arrives (info.c, H2). */
static void life_chunks_converge_to_the_join(void **state)
{
    (void)state;
    struct vigil_rng r;
    vigil_rng_seed(&r, 77u, 1u);
    unsigned joined = 0, waiting = 0;
    for (int it = 0; it < 1000; it++) {
        struct vigil_info src[2], d, d0, want;
        life_state(&r, &src[0]);
        life_state(&r, &src[1]);
        life_state(&r, &d);
        d0 = d;
        want = d;
        vigil_info_fuse(&want, &src[0]);
        vigil_info_fuse(&want, &src[1]);
        uint16_t cur[2] = {0, 0};
        for (int round = 0; round < 80; round++) {
            /* random loss and duplication, then a clean tail of both */
            unsigned s = round < 40 ? vigil_rng_below(&r, 2) : (unsigned)round & 1u;
            uint8_t buf[VIGIL_INFO_CHUNK_MAX];
            int n = vigil_info_chunk_encode(&src[s], &cur[s], buf, sizeof buf);
            assert_true(n > 0);
            if (round < 40 && vigil_rng_below(&r, 4) == 0) {
                continue; /* lost */
            }
            unsigned times = 1 + (round < 40 && vigil_rng_below(&r, 4) == 0);
            for (unsigned t = 0; t < times; t++) {
                struct vigil_info before = d;
                assert_true(vigil_info_chunk_apply(&d, buf, (size_t)n) >= 0);
                for (unsigned k = 0; k < before.n_ev; k++) { /* only up */
                    const struct vigil_event *o = vigil_info_find(&d, before.ev[k].id);
                    assert_non_null(o);
                    assert_true(o->life >= before.ev[k].life);
                }
            }
        }
        assert_int_equal(d.n_ev, want.n_ev);
        for (unsigned k = 0; k < want.n_ev; k++) {
            const struct vigil_event *j = &want.ev[k];
            const struct vigil_event *o = vigil_info_find(&d, j->id);
            assert_non_null(o);
            assert_true(o->life <= j->life); /* never past the join */
            /* an open claim that outranks the joined resolution? */
            int open_above = 0;
            const struct vigil_info *in[3] = {&d0, &src[0], &src[1]};
            for (unsigned m = 0; m < 3; m++) {
                const struct vigil_event *x = vigil_info_find(in[m], j->id);
                open_above |= x != NULL && VIGIL_EV_PHASE(j->life) == VIGIL_EV_RESOLVED &&
                              VIGIL_EV_PHASE(x->life) == VIGIL_EV_CLAIMED &&
                              life_who(x->life) > life_who(j->life);
            }
            if (open_above && o->life != j->life) {
                assert_int_equal(VIGIL_EV_PHASE(o->life), VIGIL_EV_CLAIMED);
                assert_true(life_who(o->life) > life_who(j->life));
                waiting++;
            } else {
                assert_int_equal(o->life, j->life);
                assert_memory_equal(o, j, sizeof *o);
                joined++;
            }
        }
    }
    print_message("%u events joined, %u wait for an open claim\n", joined, waiting);
    assert_true(joined > 1000 && waiting > 50);
}

/* A heard resolution of an event never claimed here moves it one phase:
 * to the claim it implies; the next frame resolves it. A malformed life
 * cycle is refused and changes nothing. */
static void life_one_phase_per_frame_and_bad_cycles_refused(void **state)
{
    (void)state;
    struct vigil_info s, d, keep;
    vigil_info_init(&s);
    vigil_info_init(&d);
    const struct vigil_event e = {4, 2, 10u, 3.0f, 3.0f, 0u};
    assert_int_equal(vigil_info_note(&s, &e), 1);
    assert_int_equal(vigil_info_life(&s, 4, VIGIL_EV_LIFE(VIGIL_EV_RESOLVED, 2u, 7u)), 1);
    uint8_t buf[VIGIL_INFO_CHUNK_MAX];
    uint16_t cur = 0;
    int n = vigil_info_chunk_encode(&s, &cur, buf, sizeof buf);
    /* one generation a frame, and a resolution only over the claim it
     * resolves: seen -> claimed in generation 1 -> the claim in generation
     * 2 -> resolved */
    static const uint32_t steps[3] = {VIGIL_EV_LIFE(VIGIL_EV_CLAIMED, 1u, 7u),
                                      VIGIL_EV_LIFE(VIGIL_EV_CLAIMED, 2u, 7u),
                                      VIGIL_EV_LIFE(VIGIL_EV_RESOLVED, 2u, 7u)};
    for (unsigned k = 0; k < 3; k++) {
        assert_int_equal(vigil_info_chunk_apply(&d, buf, (size_t)n), 0);
        assert_int_equal(d.ev[0].life, steps[k]);
    }
    /* the last event's life word is the chunk's last 4 bytes (LE: holder,
     * then phase << 6 | gen, then 0) */
    keep = d;
    uint8_t bad[VIGIL_INFO_CHUNK_MAX];
    const struct { uint8_t h0, h1, s0, s1; int rc; } cases[] = {
        {7, 0, 0xC0, 0, VIGIL_ERR_RANGE},  /* phase 3 */
        {7, 0, 0x00, 1, VIGIL_ERR_RANGE},  /* st beyond 0xBF */
        {7, 0, 0x00, 0, VIGIL_ERR_RANGE},  /* seen with a holder */
        {0, 0, 0x00, 0, 0},                /* seen, no holder: fine */
        {0, 0, 0x41, 0, VIGIL_ERR_RANGE},  /* claimed by nobody */
        {0xFF, 0xFF, 0x80, 0, VIGIL_ERR_RANGE}, /* resolved by the broadcast id */
    };
    for (unsigned k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        memcpy(bad, buf, (size_t)n);
        bad[n - 4] = cases[k].h0;
        bad[n - 3] = cases[k].h1;
        bad[n - 2] = cases[k].s0;
        bad[n - 1] = cases[k].s1;
        assert_int_equal(vigil_info_chunk_apply(&d, bad, (size_t)n), cases[k].rc);
        assert_memory_equal(&d, &keep, sizeof d);
    }
    assert_int_equal(vigil_info_life(&d, 99, VIGIL_EV_LIFE(1u, 0u, 3u)), VIGIL_ERR_RANGE);
    assert_int_equal(vigil_info_life(&d, 4, VIGIL_EV_LIFE(1u, 0u, 0u)), VIGIL_ERR_RANGE);
    assert_int_equal(vigil_info_life(&d, 4, VIGIL_EV_LIFE(1u, 5u, 3u)), 0); /* below: no move */
    assert_memory_equal(&d, &keep, sizeof d);
}

/* A real sighting heard first keeps its position whatever claim or
 * resolution a later frame carries for the same id; the life cycle is
 * joined all the same. */
static void forged_claim_keeps_the_first_sighting(void **state)
{
    (void)state;
    struct vigil_info a, real, forged;
    vigil_info_init(&a);
    vigil_info_init(&real);
    vigil_info_init(&forged);
    const struct vigil_event ev = {5, 2, 70000u, 12.0f, 4.0f, 0u};
    assert_int_equal(vigil_info_note(&real, &ev), 1);
    const struct vigil_event moved = {5, 9, 0u, -999.0f, -999.0f, 0u};
    assert_int_equal(vigil_info_note(&forged, &moved), 1);
    assert_int_equal(vigil_info_life(&forged, 5, VIGIL_EV_LIFE(VIGIL_EV_CLAIMED, 3u, 9u)), 1);
    uint8_t buf[VIGIL_INFO_CHUNK_MAX];
    uint16_t c1 = 0, c2 = 0;
    int n = vigil_info_chunk_encode(&real, &c1, buf, sizeof buf);
    assert_int_equal(vigil_info_chunk_apply(&a, buf, (size_t)n), 0);
    n = vigil_info_chunk_encode(&forged, &c2, buf, sizeof buf);
    assert_int_equal(vigil_info_chunk_apply(&a, buf, (size_t)n), 0);
    const struct vigil_event *e = vigil_info_find(&a, 5);
    assert_non_null(e);
    assert_true(e->x == 12.0f && e->y == 4.0f);
    assert_int_equal(e->by, 2);
    assert_int_equal(e->t_ms, 70000u);
    assert_int_equal(e->life, VIGIL_EV_LIFE(VIGIL_EV_CLAIMED, 1u, 9u)); /* one generation */
}

/* A heard frame lifts the generation by one at most, so the last one (63)
 * takes 63 frames, and the result never passes the sender's word; a claim
 * held by `self` takes no heard resolution (not even one naming self),
 * while its holder's own resolution goes through. */
static void heard_generation_one_per_frame_and_holder_resolves(void **state)
{
    (void)state;
    struct vigil_info s, d;
    vigil_info_init(&s);
    vigil_info_init(&d);
    const struct vigil_event e = {6, 3, 10u, 1.0f, 2.0f, 0u};
    assert_int_equal(vigil_info_note(&s, &e), 1);
    const uint32_t top = 0x7FFFFEu; /* claimed, generation 63, holder 65534 */
    assert_int_equal(top, VIGIL_EV_LIFE(VIGIL_EV_CLAIMED, VIGIL_EV_GEN_MAX, 65534u));
    assert_int_equal(vigil_info_life(&s, 6, top), 1);
    uint8_t buf[VIGIL_INFO_CHUNK_MAX];
    uint16_t cur = 0;
    int n = vigil_info_chunk_encode(&s, &cur, buf, sizeof buf);
    for (unsigned k = 1; k <= VIGIL_EV_GEN_MAX + 3u; k++) {
        assert_int_equal(vigil_info_chunk_apply(&d, buf, (size_t)n), 0);
        unsigned g = k < VIGIL_EV_GEN_MAX ? k : VIGIL_EV_GEN_MAX;
        assert_int_equal(d.ev[0].life, VIGIL_EV_LIFE(VIGIL_EV_CLAIMED, g, 65534u));
    }
    /* d responds as UAV 5 and holds generation 63's claim... */
    d.self = 5u;
    assert_int_equal(vigil_info_life(&d, 6, VIGIL_EV_LIFE(VIGIL_EV_CLAIMED, 63u, 5u)), 0);
    vigil_info_init(&d);
    d.self = 5u;
    assert_int_equal(vigil_info_chunk_apply(&d, buf, (size_t)n), 0);
    assert_int_equal(vigil_info_life(&d, 6, VIGIL_EV_LIFE(VIGIL_EV_CLAIMED, 1u, 5u)), 0);
    vigil_info_init(&d);
    d.self = 5u;
    const struct vigil_event mine = {6, 5, 10u, 1.0f, 2.0f, 0u};
    assert_int_equal(vigil_info_note(&d, &mine), 1);
    assert_int_equal(vigil_info_life(&d, 6, VIGIL_EV_LIFE(VIGIL_EV_CLAIMED, 4u, 5u)), 1);
    /* ...heard resolutions of its own claim, and of a lower one, change
     * nothing; a heard one of another holder above it is a claim */
    static const uint32_t forged[] = {
        VIGIL_EV_LIFE(VIGIL_EV_RESOLVED, 4u, 5u), VIGIL_EV_LIFE(VIGIL_EV_RESOLVED, 4u, 2u),
        VIGIL_EV_LIFE(VIGIL_EV_RESOLVED, 3u, 65534u), VIGIL_EV_LIFE(VIGIL_EV_RESOLVED, 4u, 9u)};
    static const uint32_t want[] = {
        VIGIL_EV_LIFE(VIGIL_EV_CLAIMED, 4u, 5u), VIGIL_EV_LIFE(VIGIL_EV_CLAIMED, 4u, 5u),
        VIGIL_EV_LIFE(VIGIL_EV_CLAIMED, 4u, 5u), VIGIL_EV_LIFE(VIGIL_EV_CLAIMED, 4u, 9u)};
    for (unsigned k = 0; k < 4; k++) {
        struct vigil_info f;
        vigil_info_init(&f);
        assert_int_equal(vigil_info_note(&f, &e), 1);
        assert_int_equal(vigil_info_life(&f, 6, forged[k]), 1);
        cur = 0;
        n = vigil_info_chunk_encode(&f, &cur, buf, sizeof buf);
        struct vigil_info t = d;
        assert_int_equal(vigil_info_chunk_apply(&t, buf, (size_t)n), 0);
        assert_int_equal(t.ev[0].life, want[k]);
        /* a relay (self 0) takes the resolution of the claim it knows in
         * one frame; any other as the claim it implies */
        t = d;
        t.self = 0u;
        assert_int_equal(vigil_info_chunk_apply(&t, buf, (size_t)n), 0);
        uint32_t implied = forged[k] - ((uint32_t)1 << 22);
        assert_int_equal(t.ev[0].life,
                         k == 0 ? forged[k] : implied > d.ev[0].life ? implied : d.ev[0].life);
    }
    /* the holder resolves its own claim locally */
    assert_int_equal(vigil_info_life(&d, 6, VIGIL_EV_LIFE(VIGIL_EV_RESOLVED, 4u, 5u)), 1);
}

/* ---- a small 2-D team world ------------------------------------------------ */

#define TW_MAX 5
#define TW_QUEUE 96
#define TW_DT_MS 200u

struct tw_frame {
    uint8_t from, len;
    uint8_t bytes[VIGIL_FRAME_MAX];
};

struct tw {
    struct vigil_path path;
    float rcomm;
    uint32_t now;
    int n;
    struct vigil_agent ag[TW_MAX];
    float x[TW_MAX], y[TW_MAX];
    int alive[TW_MAX];
    int radio[TW_MAX];  /* 0: deaf and mute (its frames are dropped) */
    struct tw_frame q[TW_QUEUE];
    int nq;
    uint32_t dropped;   /* frames the queue had no room for */
    uint32_t rejected;  /* frames an agent refused */
};

static struct tw W; /* large (5 agents with their paths): not on the stack */

static void tw_init(struct tw *w, const struct vigil_pt *pts, uint16_t n)
{
    memset(w, 0, sizeof *w);
    w->rcomm = 2.0f;
    assert_int_equal(vigil_path_init(&w->path, pts, n), 0);
}

static void tw_add(struct tw *w, float v, float s, int8_t dir, int respond, uint32_t lease_ms)
{
    int i = w->n++;
    struct vigil_agent_cfg c;
    memset(&c, 0, sizeof c);
    c.id = (uint16_t)(i + 1);
    c.mission = VIGIL_MISSION_PATROL;
    c.division = VIGIL_DIV_PAPER;
    c.vmax = v;
    c.z = 5.0f;
    c.rcomm = w->rcomm;
    c.path = &w->path;
    c.s0 = s;
    c.dir0 = dir;
    c.beacon_ms = 1000u;
    c.info_ms = 1000u;
    c.contact_ms = 2500u;
    c.seed = (uint64_t)i;
    c.caps = respond ? VIGIL_CAP_RESPOND : 0u;
    c.dwell_ms = 20000u;
    c.lease_ms = lease_ms;
    assert_int_equal(vigil_agent_init(&w->ag[i], &c), 0);
    struct vigil_pt p = vigil_path_at(&w->path, s);
    w->x[i] = p.x;
    w->y[i] = p.y;
    w->alive[i] = 1;
    w->radio[i] = 1;
}

static void tw_tick(struct tw *w)
{
    for (int k = 0; k < w->nq; k++) {
        const struct tw_frame *f = &w->q[k];
        for (int i = 0; i < w->n; i++) {
            if (i == f->from || !w->alive[i] || !w->radio[i] ||
                hypotf(w->x[i] - w->x[f->from], w->y[i] - w->y[f->from]) > w->rcomm) {
                continue;
            }
            w->rejected += vigil_agent_rx(&w->ag[i], f->bytes, f->len, w->now) < 0;
        }
    }
    w->nq = 0;
    float dt = (float)TW_DT_MS * 0.001f;
    for (int i = 0; i < w->n; i++) {
        if (!w->alive[i]) {
            continue;
        }
        struct vigil_pose pose = {w->x[i], w->y[i], 5.0f};
        struct vigil_cmd cmd;
        assert_int_equal(vigil_agent_step(&w->ag[i], w->now, &pose, &cmd), 0);
        float dx = cmd.x - w->x[i], dy = cmd.y - w->y[i], d = hypotf(dx, dy);
        float step = cmd.speed * dt;
        if (d <= step) {
            w->x[i] = cmd.x;
            w->y[i] = cmd.y;
        } else {
            w->x[i] += dx * step / d;
            w->y[i] += dy * step / d;
        }
        int len;
        uint8_t tmp[VIGIL_FRAME_MAX];
        while ((len = vigil_agent_tx(&w->ag[i], tmp, sizeof tmp, w->now)) > 0) {
            if (!w->radio[i]) {
                continue;
            }
            if (w->nq == TW_QUEUE) {
                w->dropped++;
                continue;
            }
            w->q[w->nq].from = (uint8_t)i;
            w->q[w->nq].len = (uint8_t)len;
            memcpy(w->q[w->nq].bytes, tmp, (size_t)len);
            w->nq++;
        }
    }
    w->now += TW_DT_MS;
}

static const struct vigil_event *tw_event(const struct tw *w, int i, uint16_t id)
{
    return vigil_info_find(vigil_agent_info(&w->ag[i]), id);
}

/* ---- two responders, one event --------------------------------------------- */

/* Responders 1 and 2 both see event 5 and claim it at once. Whatever the
 * order their INFO frames arrive in (1's first, 2's first, both in the
 * same tick, replayed), UAV 2 (the higher id) holds it in both tables and
 * UAV 1 returns to the patrol. */
static void two_responders_one_outcome_on_every_order(void **state)
{
    (void)state;
    static const struct vigil_pt line[2] = {{0.0f, 0.0f}, {100.0f, 0.0f}};
    for (int order = 0; order < 4; order++) {
        struct tw *w = &W;
        tw_init(w, line, 2);
        tw_add(w, 0.5f, 40.0f, 1, 1, 0u);
        tw_add(w, 0.5f, 41.0f, -1, 1, 0u);
        /* both start and each claims the event it saw itself */
        w->radio[0] = w->radio[1] = 0;
        tw_tick(w);
        assert_int_equal(vigil_agent_detect(&w->ag[0], 5, 60.0f, 0.0f, w->now), 1);
        assert_int_equal(vigil_agent_detect(&w->ag[1], 5, 60.0f, 0.0f, w->now), 1);
        tw_tick(w);
        for (int i = 0; i < 2; i++) {
            assert_int_equal(vigil_agent_responding(&w->ag[i], NULL), VIGIL_RESP_GOING);
            assert_int_equal(VIGIL_EV_HOLDER(tw_event(w, i, 5)->life), i + 1);
        }
        /* radios back on, in the chosen order */
        if (order == 0 || order == 2) {
            w->radio[0] = 1;
        }
        if (order == 1 || order == 2) {
            w->radio[1] = 1;
        }
        for (int k = 0; k < 20; k++) {
            tw_tick(w);
        }
        w->radio[0] = w->radio[1] = 1;
        if (order == 3) {
            /* duplicated and reordered: replay each of the last frames twice */
            for (int k = 0; k < 10; k++) {
                int nq = w->nq;
                for (int j = 0; j < nq && w->nq < TW_QUEUE; j++) {
                    w->q[w->nq++] = w->q[j];
                }
                tw_tick(w);
            }
        }
        for (int k = 0; k < 50; k++) {
            tw_tick(w);
        }
        for (int i = 0; i < 2; i++) {
            const struct vigil_event *e = tw_event(w, i, 5);
            assert_int_equal(e->life, VIGIL_EV_LIFE(VIGIL_EV_CLAIMED, 0u, 2u));
        }
        assert_int_equal(vigil_agent_responding(&w->ag[1], NULL), VIGIL_RESP_GOING);
        assert_int_equal(vigil_agent_responding(&w->ag[0], NULL), VIGIL_RESP_IDLE);
        assert_int_equal(vigil_agent_stats(&w->ag[0])->yielded, 1);
        assert_int_equal(vigil_agent_stats(&w->ag[1])->yielded, 0);
        /* UAV 1 patrols again: not leaving, a segment of its own again */
        assert_int_equal(vigil_agent_view(&w->ag[0])->flags & VIGIL_PATROL_LEAVING, 0);
    }
}

/* ---- claim expiry after a silent failure ----------------------------------- */

/* Responder 1 claims event 3 and fails silently on its way. Responder 2
 * heard the claim: it leaves the event alone for the lease, then takes it
 * over in generation 1, goes, dwells and resolves it. A holder that keeps
 * sending its claim is never taken over. */
static void claim_expires_after_a_silent_failure(void **state)
{
    (void)state;
    static const struct vigil_pt line[2] = {{0.0f, 0.0f}, {200.0f, 0.0f}};
    const uint32_t lease = 900000u; /* longer than the response: 260 s + dwell */
    for (int fails = 0; fails < 2; fails++) {
        struct tw *w = &W;
        tw_init(w, line, 2);
        tw_add(w, 0.5f, 20.0f, 1, 1, lease);
        tw_add(w, 0.5f, 20.5f, -1, 1, lease);
        tw_tick(w);
        assert_int_equal(vigil_agent_detect(&w->ag[0], 3, 150.0f, 0.0f, w->now), 1);
        /* 1 claims it and leaves towards it; 2 heard the claim while they
         * were in range, and patrols the other way */
        for (int k = 0; k < 5; k++) {
            tw_tick(w);
        }
        assert_int_equal(vigil_agent_responding(&w->ag[0], NULL), VIGIL_RESP_GOING);
        assert_int_equal(VIGIL_EV_HOLDER(tw_event(w, 1, 3)->life), 1);
        assert_int_equal(vigil_agent_responding(&w->ag[1], NULL), VIGIL_RESP_IDLE);
        uint32_t t_fail = w->now;
        if (fails) {
            w->alive[0] = 0; /* silent: no frame ever again */
        }
        uint32_t t_take = 0;
        while (w->now - t_fail < 8u * lease) {
            tw_tick(w);
            if (t_take == 0 && vigil_agent_stats(&w->ag[1])->takeovers > 0) {
                t_take = w->now;
            }
        }
        if (!fails) {
            /* the live holder arrived, dwelt and resolved; no takeover */
            assert_int_equal(vigil_agent_stats(&w->ag[1])->takeovers, 0);
            assert_int_equal(vigil_agent_stats(&w->ag[0])->resolved, 1);
            assert_int_equal(tw_event(w, 1, 3)->life, VIGIL_EV_LIFE(VIGIL_EV_RESOLVED, 0u, 1u));
            continue;
        }
        /* one lease after 2 last heard the claim (at most 1 s after the
         * detection: they flew apart at 1 m/s from 0.5 m), not before */
        assert_true(t_take + 2000u >= t_fail + lease);
        assert_true(t_take <= t_fail + lease + 2000u);
        print_message("claim lapsed %.1f s after the failure (lease %.0f s)\n",
                      (double)(t_take - t_fail) * 0.001, (double)lease * 0.001);
        const struct vigil_event *e = tw_event(w, 1, 3);
        assert_int_equal(e->life, VIGIL_EV_LIFE(VIGIL_EV_RESOLVED, 1u, 2u));
        assert_int_equal(vigil_agent_stats(&w->ag[1])->resolved, 1);
        assert_int_equal(vigil_agent_responding(&w->ag[1], NULL), VIGIL_RESP_IDLE);
    }
}

/* ---- forged claims and resolutions in a keyless team ---------------------- */

/* A forger's INFO frame, sent as `sender`, that carries event `id` at
 * (x, y) with the life word `life` (any holder, any generation). */
static int forge_info(uint16_t sender, uint32_t seq, uint16_t id, float x, float y,
                      uint32_t life, uint8_t *out)
{
    struct vigil_info f;
    vigil_info_init(&f);
    const struct vigil_event e = {id, sender, 0u, x, y, 0u};
    assert_int_equal(vigil_info_note(&f, &e), 1);
    if (life != 0u) {
        assert_int_equal(vigil_info_life(&f, id, life), 1);
    }
    uint8_t pl[VIGIL_INFO_CHUNK_MAX];
    uint16_t cur = 0;
    int n = vigil_info_chunk_encode(&f, &cur, pl, sizeof pl);
    assert_true(n > 0);
    int len = vigil_wire_seal(NULL, VIGIL_FRAME_INFO, sender, seq, pl, (size_t)n, out,
                              VIGIL_FRAME_MAX);
    assert_true(len > 0);
    return len;
}

/* Hand the forged frames to every live agent, as a forger in range of all. */
static void forge_to_all(struct tw *w, uint16_t sender, uint32_t seq0, unsigned count,
                         uint16_t id, uint32_t life)
{
    for (unsigned k = 0; k < count; k++) {
        uint8_t f[VIGIL_FRAME_MAX];
        int n = forge_info(sender, seq0 + k, id, 150.0f, 0.0f, life, f);
        for (int i = 0; i < w->n; i++) {
            if (w->alive[i]) {
                assert_int_equal(vigil_agent_rx(&w->ag[i], f, (size_t)n, w->now), 0);
            }
        }
    }
}

/* UAV 1 patrols (no responder), UAV 2 responds, both in range of each
 * other all along. Before either has seen event 3, forged frames tell
 * both that it is claimed: by an id no one ever heard, at the last
 * generation in one frame; by UAV 1 itself, whose own INFO frames then
 * carry the claim; by UAV 1 at generation 63, reached frame by frame; by
 * id 65534 at generation 63. Each claim lapses one lease after the last
 * forged frame, UAV 2 takes the event over, goes and resolves it once. */
static void forged_claims_lapse_after_one_lease(void **state)
{
    (void)state;
    static const struct vigil_pt line[2] = {{0.0f, 0.0f}, {200.0f, 0.0f}};
    const uint32_t lease = 300000u;
    static const struct { uint32_t life; unsigned frames; uint32_t want; } cases[] = {
        {0x7FFFFEu, 1u, VIGIL_EV_LIFE(VIGIL_EV_RESOLVED, 2u, 2u)},
        {VIGIL_EV_LIFE(VIGIL_EV_CLAIMED, 0u, 1u), 1u, VIGIL_EV_LIFE(VIGIL_EV_RESOLVED, 1u, 2u)},
        {VIGIL_EV_LIFE(VIGIL_EV_CLAIMED, 63u, 1u), 63u, VIGIL_EV_LIFE(VIGIL_EV_RESOLVED, 63u, 2u)},
        {0x7FFFFEu, 63u, 0x7FFFFEu + ((uint32_t)1 << 22)}, /* on 65534's behalf */
    };
    for (unsigned c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        struct tw *w = &W;
        tw_init(w, line, 2);
        w->rcomm = 500.0f;
        tw_add(w, 0.5f, 20.0f, 1, 0, lease);
        tw_add(w, 0.5f, 20.5f, -1, 1, lease);
        tw_tick(w);
        forge_to_all(w, 9u, 1u, cases[c].frames, 3u, cases[c].life);
        uint32_t t_forged = w->now, t_take = 0;
        assert_int_equal(VIGIL_EV_PHASE(tw_event(w, 1, 3)->life), VIGIL_EV_CLAIMED);
        while (w->now - t_forged < 4u * lease) {
            tw_tick(w);
            if (t_take == 0 && vigil_agent_stats(&w->ag[1])->takeovers > 0) {
                t_take = w->now;
            }
        }
        print_message("case %u: taken over %.1f s after the forgery (lease %.0f s)\n", c,
                      (double)(t_take - t_forged) * 0.001, (double)lease * 0.001);
        assert_true(t_take >= t_forged + lease);
        assert_true(t_take <= t_forged + lease + 2000u);
        for (int i = 0; i < 2; i++) {
            assert_int_equal(tw_event(w, i, 3)->life, cases[c].want);
        }
        assert_int_equal(vigil_agent_stats(&w->ag[1])->resolved, 1);
        assert_int_equal(vigil_agent_responding(&w->ag[1], NULL), VIGIL_RESP_IDLE);
    }
}

/* Responder 2 holds its claim on event 3 and flies to it. A forged
 * resolution of that claim (its own holder and generation, or another
 * holder's below it) does not make it give up: it arrives, dwells and
 * resolves the event itself, once. A forged resolution above its claim
 * (another holder, the same generation) is read as that holder's claim:
 * UAV 2 yields, takes the event over one lease later and resolves it. */
static void forged_resolution_does_not_stop_the_holder(void **state)
{
    (void)state;
    static const struct vigil_pt line[2] = {{0.0f, 0.0f}, {200.0f, 0.0f}};
    const uint32_t lease = 900000u;
    static const uint32_t forged[] = {
        VIGIL_EV_LIFE(VIGIL_EV_RESOLVED, 0u, 2u), VIGIL_EV_LIFE(VIGIL_EV_RESOLVED, 0u, 1u),
        VIGIL_EV_LIFE(VIGIL_EV_RESOLVED, 0u, 65534u)};
    uint32_t t_res[4];
    for (unsigned c = 0; c < 4; c++) {
        struct tw *w = &W;
        tw_init(w, line, 2);
        w->rcomm = 500.0f;
        tw_add(w, 0.5f, 20.0f, 1, 0, lease);
        tw_add(w, 0.5f, 20.5f, -1, 1, lease);
        tw_tick(w);
        assert_int_equal(vigil_agent_detect(&w->ag[1], 3, 150.0f, 0.0f, w->now), 1);
        for (int k = 0; k < 50; k++) {
            tw_tick(w);
        }
        assert_int_equal(vigil_agent_responding(&w->ag[1], NULL), VIGIL_RESP_GOING);
        uint32_t t0 = w->now;
        if (c > 0) {
            forge_to_all(w, 9u, 1u, 1u, 3u, forged[c - 1]);
        }
        t_res[c] = 0;
        while (w->now - t0 < 3u * lease && t_res[c] == 0) {
            tw_tick(w);
            if (vigil_agent_stats(&w->ag[1])->resolved > 0) {
                t_res[c] = w->now;
            }
        }
        assert_true(t_res[c] != 0);
        const struct vigil_agent_stats *st = vigil_agent_stats(&w->ag[1]);
        assert_int_equal(st->yielded, c == 3 ? 1 : 0);
        assert_int_equal(st->takeovers, c == 3 ? 1 : 0);
        for (int k = 0; k < 20; k++) {
            tw_tick(w);
        }
        assert_int_equal(st->resolved, 1);
        assert_int_equal(VIGIL_EV_PHASE(tw_event(w, 1, 3)->life), VIGIL_EV_RESOLVED);
        assert_int_equal(VIGIL_EV_PHASE(tw_event(w, 0, 3)->life), VIGIL_EV_RESOLVED);
        print_message("forgery %u: resolved %.1f s after it\n", c,
                      (double)(t_res[c] - t0) * 0.001);
    }
    for (unsigned c = 1; c < 3; c++) {
        assert_int_equal(t_res[c], t_res[0]); /* not delayed at all */
    }
    /* one lease, then the way back to the event (at most L / v) */
    assert_true(t_res[3] <= t_res[0] + lease + 400000u + 2000u);
}

/* ---- the route never enters an obstacle ------------------------------------ */

static int inside(const struct vigil_rect *o, int n, float x, float y)
{
    for (int k = 0; k < n; k++) {
        if (x > o[k].x0 && x < o[k].x1 && y > o[k].y0 && y < o[k].y1) {
            return 1;
        }
    }
    return 0;
}

/* The urban block of the default scenario: a responder at a random point
 * of the path goes to events at random free points; every pose on the way
 * and at the event is outside every building, and each event is reached
 * and resolved. */
static void route_never_enters_an_obstacle(void **state)
{
    (void)state;
    static const struct vigil_rect obst[6] = {
        {5, 5, 12, 14}, {18, 4, 25, 11}, {30, 6, 36, 16},
        {5, 21, 13, 30}, {19, 18, 26, 27}, {29, 24, 36, 35}};
    static struct vigil_plan_ws ws;
    static struct vigil_path path;
    struct plan_rcfg pc = {
        .area = {0, 0, 40, 40}, .obst = obst, .n_obst = 6, .z = 5.0f,
        .theta = 0.39269908f, .a_max = 10.0f, .method = VIGIL_PLAN_MERGED,
        .mode = VIGIL_PLAN_AREA};
    struct vigil_plan_stats st;
    assert_int_equal(plan_rect(&pc, &ws, &path, &st), 0);
    struct vigil_rng r;
    vigil_rng_seed(&r, 5u, 5u);
    for (int trial = 0; trial < 6; trial++) {
        struct tw *w = &W;
        memset(w, 0, sizeof *w);
        w->rcomm = 2.0f;
        w->path = path;
        tw_add(w, 0.5f, vigil_rng_unit(&r) * path.length, 1, 1, 0u);
        tw_tick(w);
        float ex, ey;
        do {
            ex = 40.0f * vigil_rng_unit(&r);
            ey = 40.0f * vigil_rng_unit(&r);
        } while (inside(obst, 6, ex, ey));
        assert_int_equal(vigil_agent_detect(&w->ag[0], 1, ex, ey, w->now), 1);
        int arrived = 0;
        for (int k = 0; k < 20000 && vigil_agent_stats(&w->ag[0])->resolved == 0; k++) {
            tw_tick(w);
            assert_false(inside(obst, 6, w->x[0], w->y[0]));
            arrived |= vigil_agent_responding(&w->ag[0], NULL) == VIGIL_RESP_DWELL;
        }
        assert_true(arrived);
        assert_int_equal(vigil_agent_stats(&w->ag[0])->resolved, 1);
        /* it waited at the point of the path nearest the event */
        struct vigil_pt g = vigil_path_at(&path, vigil_path_locate(&path, (struct vigil_pt){ex, ey}));
        assert_true(hypotf(w->x[0] - g.x, w->y[0] - g.y) < 1.0f);
    }
}

/* ---- rejoin restores the partition ----------------------------------------- */

/* Worst gap or overlap between the sorted segments of the live agents and
 * [0, L], as a fraction of L. */
static float partition_error(const struct tw *w, float L)
{
    float a[TW_MAX] = {0}, b[TW_MAX] = {0};
    int m = 0;
    for (int i = 0; i < w->n; i++) {
        if (!w->alive[i]) {
            continue;
        }
        const struct vigil_patrol_view *v = vigil_agent_view(&w->ag[i]);
        a[m] = v->a;
        b[m] = v->b;
        for (int j = m; j > 0 && a[j] < a[j - 1]; j--) {
            float t = a[j]; a[j] = a[j - 1]; a[j - 1] = t;
            t = b[j]; b[j] = b[j - 1]; b[j - 1] = t;
        }
        m++;
    }
    assert_true(m > 0);
    float err = fmaxf(fabsf(a[0]), fabsf(L - b[m - 1]));
    for (int j = 1; j < m; j++) {
        err = fmaxf(err, fabsf(a[j] - b[j - 1]));
    }
    return err / L;
}

/* Four UAVs patrol a 200 m line; UAV 3 responds to an event 60 m away,
 * leaving with an announced leave; the others take its segment while it is
 * away (the partition of [0, L] among the three stays whole); it dwells,
 * resolves, rejoins as a joining UAV would, and the four-way partition of
 * [0, L] is restored, each segment near L v_i / sum v (eq. 13). */
static void responder_rejoins_and_partition_is_restored(void **state)
{
    (void)state;
    static const struct vigil_pt line[2] = {{0.0f, 0.0f}, {200.0f, 0.0f}};
    struct tw *w = &W;
    tw_init(w, line, 2);
    const float v[4] = {0.3f, 0.4f, 0.5f, 0.4f};
    for (int i = 0; i < 4; i++) {
        tw_add(w, v[i], 25.0f + 50.0f * (float)i, i % 2 ? 1 : -1, i == 2, 0u);
    }
    float L = w->path.length;
    while (w->now < 3000000u) { /* 3000 s: converge first */
        tw_tick(w);
    }
    assert_true(partition_error(w, L) < 0.02f);
    struct vigil_pt p = vigil_path_at(&w->path, vigil_agent_view(&w->ag[2])->s + 60.0f);
    assert_int_equal(vigil_agent_detect(&w->ag[2], 9, p.x, p.y, w->now), 1);
    int was_away = 0, rejoined = 0;
    uint32_t t_back = 0;
    while (w->now < 9000000u) {
        tw_tick(w);
        int r = vigil_agent_responding(&w->ag[2], NULL);
        was_away |= r != VIGIL_RESP_IDLE;
        if (was_away && !rejoined && r == VIGIL_RESP_IDLE) {
            rejoined = 1;
            t_back = w->now;
            /* a joining UAV: empty segment where it is, no side known */
            const struct vigil_patrol_view *me = vigil_agent_view(&w->ag[2]);
            assert_true(me->b - me->a < 1.0f);
            assert_int_equal(me->flags & VIGIL_PATROL_LEAVING, 0);
        }
        if (rejoined && w->now - t_back > 3000000u) {
            break;
        }
    }
    assert_true(rejoined);
    print_message("responder back at %.1f s (event at 3000 s), partition error %.4f of L "
                  "3000 s later\n", (double)t_back * 0.001, (double)partition_error(w, L));
    assert_int_equal(vigil_agent_stats(&w->ag[2])->resolved, 1);
    for (int i = 0; i < 4; i++) {
        assert_int_equal(tw_event(w, i, 9)->life, VIGIL_EV_LIFE(VIGIL_EV_RESOLVED, 0u, 3u));
    }
    assert_true(partition_error(w, L) < 0.02f);
    float sum = v[0] + v[1] + v[2] + v[3];
    for (int i = 0; i < 4; i++) {
        const struct vigil_patrol_view *me = vigil_agent_view(&w->ag[i]);
        assert_near(me->b - me->a, L * v[i] / sum, 0.05f * L);
    }
    assert_int_equal(w->dropped, 0u);
    assert_int_equal(w->rejected, 0u);
}

/* The capability travels in the beacon (flag 8), and a config asking for
 * it where it cannot be honoured is refused. */
static void capability_in_beacon_and_config_checked(void **state)
{
    (void)state;
    static const struct vigil_pt line[2] = {{0.0f, 0.0f}, {100.0f, 0.0f}};
    struct tw *w = &W;
    tw_init(w, line, 2);
    tw_add(w, 0.5f, 10.0f, 1, 1, 0u);
    tw_add(w, 0.5f, 11.0f, 1, 0, 0u);
    tw_tick(w);
    for (int i = 0; i < 2; i++) {
        uint8_t f[VIGIL_FRAME_MAX];
        /* the first frame due after the start is a beacon */
        int n = vigil_agent_tx(&w->ag[i], f, sizeof f, w->now + 5000u);
        assert_true(n > 0);
        struct vigil_frame_hdr h;
        const uint8_t *pl;
        assert_int_equal(vigil_wire_open(NULL, f, (size_t)n, &h, &pl), (int)VIGIL_BEACON_LEN);
        assert_int_equal(h.kind, VIGIL_FRAME_BEACON);
        struct vigil_beacon b;
        assert_int_equal(vigil_beacon_decode(pl, VIGIL_BEACON_LEN, &b), 0);
        assert_int_equal((b.flags & VIGIL_BEACON_RESPONDER) != 0, i == 0);
    }
    struct vigil_agent_cfg c = w->ag[0].cfg;
    c.path = &w->path;
    c.caps = 2u; /* unknown capability */
    static struct vigil_agent spare;
    assert_int_equal(vigil_agent_init(&spare, &c), VIGIL_ERR_RANGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(life_fusion_laws_random),
        cmocka_unit_test(life_chunks_converge_to_the_join),
        cmocka_unit_test(life_one_phase_per_frame_and_bad_cycles_refused),
        cmocka_unit_test(forged_claim_keeps_the_first_sighting),
        cmocka_unit_test(heard_generation_one_per_frame_and_holder_resolves),
        cmocka_unit_test(two_responders_one_outcome_on_every_order),
        cmocka_unit_test(claim_expires_after_a_silent_failure),
        cmocka_unit_test(forged_claims_lapse_after_one_lease),
        cmocka_unit_test(forged_resolution_does_not_stop_the_holder),
        cmocka_unit_test(route_never_enters_an_obstacle),
        cmocka_unit_test(responder_rejoins_and_partition_is_restored),
        cmocka_unit_test(capability_in_beacon_and_config_checked),
    };
    return cmocka_run_group_tests_name("respond", tests, NULL, NULL);
}
